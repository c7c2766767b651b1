# sbik-bench (tools/bench, issue 6) and the tests of its scenarios.
#
#   make bench   build and run $(BUILD)/sbik-bench (the build's own limits),
#                then the `wide` scenario and the 6x30 pinv from a second
#                build with room for 30 joints, $(BENCH_WIDE_BUILD), whose
#                tests/test_bench_scenarios (the wide checks) runs too
#
# The wide build is the whole library and bench again with larger limits in
# its own folder (K stays at its default), so the default build's timings
# are those of the default limits.
BENCH_WIDE_BUILD ?= $(BUILD)/bench-wide
BENCH_WIDE_FLAGS := -DSBIK_MAX_JOINTS=30 -DSBIK_MAX_TASKS=24
BENCH_ARGS ?=

TOOL_EXTRA_bench = $(GYM_ARM) tools/gym/panda.c tools/gym/clutter.c tools/gym/clutter_run.c $(CAPSULES) tools/gym/run.c tools/gym/panda_run.c tools/gym/csv.c
TEST_EXTRA_test_bench_scenarios = tools/bench/scenarios.c $(GYM_ARM)
TEST_EXTRA_test_equivalence = $(GYM_ARM)
TEST_EXTRA_test_warm = tools/bench/panda_pinv.c tools/gym/panda.c $(GYM_ARM)

# make bench-sweep: sbik-bench --sweep from a build whose limits hold every
# cell (30 joints, 24 tasks, K = 10), in its own folder.
BENCH_SWEEP_BUILD ?= $(BUILD)/bench-sweep
BENCH_SWEEP_FLAGS := -DSBIK_MAX_JOINTS=30 -DSBIK_MAX_TASKS=24 -DSBIK_MAX_ENUMERATED=10

.PHONY: bench bench-sweep
bench-sweep:
	$(MAKE) --no-print-directory BUILD=$(BENCH_SWEEP_BUILD) CFLAGS="$(BENCH_SWEEP_FLAGS)" \
	  $(BENCH_SWEEP_BUILD)/sbik-bench
	$(BENCH_SWEEP_BUILD)/sbik-bench $(BENCH_ARGS) --sweep

bench: $(BUILD)/sbik-bench
	$(BUILD)/sbik-bench $(BENCH_ARGS)
	$(MAKE) --no-print-directory BUILD=$(BENCH_WIDE_BUILD) CFLAGS="$(BENCH_WIDE_FLAGS)" \
	  $(BENCH_WIDE_BUILD)/sbik-bench $(BENCH_WIDE_BUILD)/tests/test_bench_scenarios
	$(BENCH_WIDE_BUILD)/sbik-bench --only wide,pinv-6x30 $(BENCH_ARGS)
	@$(BENCH_WIDE_BUILD)/tests/test_bench_scenarios > $(BENCH_WIDE_BUILD)/test_bench_scenarios.log 2>&1 \
	  && echo "wide build: test_bench_scenarios passed" \
	  || { cat $(BENCH_WIDE_BUILD)/test_bench_scenarios.log; exit 1; }

# make warm-drift: the warm-started task pseudoinverse against the cold one
# over 10^6 periods of the Panda's path, outside valgrind, in both scalar
# types (sbik-bench --panda-pinv ... both fails on a difference beyond the
# SVD's accuracy; about 10 s each).
.PHONY: warm-drift
warm-drift:
	$(MAKE) --no-print-directory SBIK_REAL=double build/sbik-bench
	$(MAKE) --no-print-directory SBIK_REAL=float build/float/sbik-bench
	build/sbik-bench --panda-pinv 1000000 both
	build/float/sbik-bench --panda-pinv 1000000 both
