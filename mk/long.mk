# The long randomised runs (issue 22), kept out of `make test`.
#
#   make test-long   (its part test-long-panda, mk/test_long.mk collects
#                    the parts) tests/long/panda_long.c in the double and the float
#                    build: LONG_PERIODS (10^6) periods of the Panda's smooth
#                    configuration under the controller on a virtual-time
#                    port, with random targets, obstacle jumps, failed cycles
#                    and watchdog stops; fails on any broken promise (the
#                    file's comment lists them); then a short sweep of
#                    other seeds, LONG_SWEEP_SEEDS at LONG_SWEEP_PERIODS
#                    (4 x 200,000 periods: about 6 s a type), since any
#                    change of the walk's rounding moves the random runs
#                    (seed 2 met a joint carried past its limit at period
#                    37,015 in float, where the default seed passed)
LONG_SRC := tests/long/panda_long.c tools/gym/panda.c $(GYM_ARM) tests/support/sbik_test_common.c \
            port/virtual/sbik_port_virtual.c
LONG_BIN := $(BUILD)/tests-long/panda_long
LONG_PERIODS ?= 1000000
LONG_SWEEP_SEEDS ?= 2 3 4 5
LONG_SWEEP_PERIODS ?= 200000

.PHONY: test-long-panda long-check
TEST_LONG += test-long-panda
long-check: $(LONG_BIN)
	$(LONG_BIN) $(LONG_PERIODS)
	@set -e; for seed in $(LONG_SWEEP_SEEDS); do $(LONG_BIN) $(LONG_SWEEP_PERIODS) $$seed; done

$(LONG_BIN): $(patsubst %.c,$(BUILD)/obj/%.o,$(LONG_SRC)) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) $(LDFLAGS) -o $@ $(filter %.o,$^) $(LIB) $(LDLIBS)

test-long-panda:
	$(MAKE) --no-print-directory long-check SBIK_REAL=double
	$(MAKE) --no-print-directory long-check SBIK_REAL=float
	@echo "test-long: $(LONG_PERIODS) periods and seeds $(LONG_SWEEP_SEEDS) at $(LONG_SWEEP_PERIODS) in the double and float builds, no broken promise"
