# Reliability (issue 11): the tests across the exponent range, fuzzing,
# sanitizers, static analysis, coverage and the static stack bound.
#
#   make sanitize   the whole suite under ASan + UBSan (-fno-sanitize-recover=all),
#                   double and float builds, no valgrind (build/asan*/)
#   make fuzz       every libFuzzer harness tests/fuzz/fuzz_NAME.c for FUZZ_S
#                   seconds each (default 60; the two text parsers, kin and
#                   urdf, share one harness's FUZZ_S), double and float;
#                   fails on any finding
#   make analyze    cppcheck, gcc -fanalyzer and clang-tidy on src/ and port/:
#                   zero findings or the target fails
#   make coverage   gcov line and branch coverage per file of src/ (the suite, double)
#   make stack      worst-case stack of a step, a controller cycle and a parse
#                   of the chain description on the Cortex-M4 from
#                   -fstack-usage and -fcallgraph-info

TEST_EXTRA_test_svd_range := tests/la_check.c
TEST_EXTRA_test_controller_refusals := port/posix/sbik_port_posix.c
$(BUILD)/obj/tests/test_svd_range.o: tests/la_check.h

.PHONY: sanitize fuzz analyze coverage stack

# ---- sanitizers ----
SAN_CC ?= clang
# (-Wno-double-promotion: glibc's INFINITY and NAN are float constants, which
# clang flags in double expressions of the tests and gcc does not)
SAN_FLAGS := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all \
             -Wno-double-promotion
SAN_ENV := ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

sanitize:
	$(SAN_ENV) $(MAKE) --no-print-directory check SBIK_REAL=double BUILD=build/asan \
	  CC=$(SAN_CC) CFLAGS="$(SAN_FLAGS)" VALGRIND=
	$(SAN_ENV) $(MAKE) --no-print-directory check SBIK_REAL=float BUILD=build/asan-float \
	  CC=$(SAN_CC) CFLAGS="$(SAN_FLAGS)" VALGRIND=
	@echo "sanitize: every test passed under ASan + UBSan in the double and float builds"

# ---- fuzzing (libFuzzer) ----
# A harness is tests/fuzz/fuzz_NAME.c (see tests/fuzz/fuzz_check.h); its
# seeds are tests/fuzz/corpus/NAME/, its dictionary tests/fuzz/NAME.dict
# when present; sources beyond the library: FUZZ_EXTRA_NAME below.
FUZZ_CC ?= clang
FUZZ_S ?= 60
FUZZ_REALS ?= double float
FUZZ_FLAGS := -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all
FUZZ_NAMES := $(patsubst tests/fuzz/fuzz_%.c,%,$(wildcard tests/fuzz/fuzz_*.c))
# The library is compiled once per scalar type (build/fuzz-REAL/obj/, with
# the coverage instrumentation but not libFuzzer's main) into one archive
# that every harness links: a harness pulls only the members it calls, so
# the runner's rate.o and controller.o (which need a port) go only into the
# API harness, which links the virtual-time port.
FUZZ_OBJ_FLAGS := $(subst -fsanitize=fuzzer,-fsanitize=fuzzer-no-link,$(FUZZ_FLAGS))
# the framework-free test helpers (tests/support/sbik_test_common.h)
FUZZ_SUPPORT := tests/support/sbik_test_common.c
FUZZ_EXTRA_solve = $(SOLVE_SRC)
FUZZ_EXTRA_api := port/virtual/sbik_port_virtual.c
FUZZ_EXTRA_urdf = $(URDF_SRC)
# Seconds of each harness per scalar type: FUZZ_S, but the chain text
# parser (kin: sbik_chain_parse) and sbik-urdf's reader (urdf) split one
# FUZZ_S between them, so that the total stays what it was before urdf
# came (4 FUZZ_S per type; at least 1 s each).
FUZZ_S_kin = $(shell s=$$(( $(FUZZ_S) / 2 )); echo $$(( s > 0 ? s : 1 )))
FUZZ_S_urdf = $(shell s=$$(( $(FUZZ_S) - $(FUZZ_S) / 2 )); echo $$(( s > 0 ? s : 1 )))

define fuzz_build
build/fuzz-$(1)/obj/src/%.o: src/%.c $(wildcard include/sbik/*.h src/*.h)
	@mkdir -p $$(dir $$@)
	$$(FUZZ_CC) $$(FUZZ_OBJ_FLAGS) $(if $(filter float,$(1)),-DSBIK_USE_FLOAT) -Iinclude -Isrc -c $$< -o $$@
build/fuzz-$(1)/libsbik.a: $(patsubst src/%.c,build/fuzz-$(1)/obj/src/%.o,$(LIB_SRC))
	rm -f $$@
	$$(AR) rcs $$@ $$^
build/fuzz-$(1)/fuzz_%: tests/fuzz/fuzz_%.c tests/fuzz/fuzz_check.h build/fuzz-$(1)/libsbik.a $(FUZZ_SUPPORT) \
                       $$$$(FUZZ_EXTRA_$$$$*) $(wildcard include/sbik/*.h src/*.h tools/*/*.h port/*/*.h)
	@mkdir -p $$(dir $$@)
	$$(FUZZ_CC) $$(FUZZ_FLAGS) $(if $(filter float,$(1)),-DSBIK_USE_FLOAT) -Iinclude -Isrc \
	  -Itests/fuzz $$(addprefix -I,$$(sort $$(dir $$(FUZZ_EXTRA_$$*)))) -o $$@ $$< \
	  $(FUZZ_SUPPORT) $$(FUZZ_EXTRA_$$*) build/fuzz-$(1)/libsbik.a -lm
endef
$(foreach r,double float,$(eval $(call fuzz_build,$(r))))

.PHONY: fuzz-build
fuzz-build: $(foreach r,$(FUZZ_REALS),$(addprefix build/fuzz-$(r)/fuzz_,$(FUZZ_NAMES)))

# Each harness for FUZZ_S seconds per scalar type; the generated corpus is
# kept in build/fuzz-REAL/corpus/NAME (the seeds in the repository are read
# only). Any crash, sanitizer report, leak, timeout or broken check stops
# the target with the fuzzer's log; each run's executions and coverage go
# to build/fuzz-REAL/NAME.log and into the summary. A harness runs on one
# core: the scalar types are two targets (fuzz-double, fuzz-float), so
# `make -j2 fuzz` runs them side by side in half the time.
.PHONY: fuzz $(addprefix fuzz-,$(FUZZ_REALS))
fuzz: $(addprefix fuzz-,$(FUZZ_REALS))
$(addprefix fuzz-,$(FUZZ_REALS)): fuzz-%: fuzz-build
	@set -e; r=$*; for h in $(FUZZ_NAMES); do \
	  case $$h in kin) s=$(FUZZ_S_kin);; urdf) s=$(FUZZ_S_urdf);; *) s=$(FUZZ_S);; esac; \
	  mkdir -p build/fuzz-$$r/corpus/$$h; \
	  dict=; [ -f tests/fuzz/$$h.dict ] && dict=-dict=tests/fuzz/$$h.dict; \
	  log=build/fuzz-$$r/$$h.log; \
	  if ! build/fuzz-$$r/fuzz_$$h build/fuzz-$$r/corpus/$$h tests/fuzz/corpus/$$h $$dict \
	       -max_total_time=$$s -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
	       -artifact_prefix=build/fuzz-$$r/ > $$log 2>&1; then \
	    tail -60 $$log; echo "fuzz: $$h ($$r) found a problem: see $$log and build/fuzz-$$r/crash-*"; exit 1; fi; \
	  execs=$$(sed -n 's/^stat::number_of_executed_units: *//p' $$log); \
	  cov=$$(grep -o 'cov: [0-9]*' $$log | tail -1 | cut -d' ' -f2); \
	  ft=$$(grep -o 'ft: [0-9]*' $$log | tail -1 | cut -d' ' -f2); \
	  corp=$$(ls build/fuzz-$$r/corpus/$$h | wc -l); \
	  printf 'fuzz %-8s %-6s %3ss: %10s executions, coverage %s edges (%s features), corpus %s, no finding\n' \
	    $$h $$r $$s "$$execs" "$$cov" "$$ft" "$$corp"; \
	done

# ---- static analysis ----
# Checks: cppcheck's warning, style, performance and portability classes;
# gcc -fanalyzer; clang-tidy's bugprone, cert, clang-analyzer, misc,
# performance and portability groups but for two that flag the design, not
# bugs: easily-swappable-parameters (the API's (m, n) and (value, value)
# signatures, CMSIS style) and implicit-widening-of-multiplication-result
# (row * n index products, bounded by the compile-time caps). Every false
# positive left is suppressed inline with its reason. Both scalar types;
# port/cortex-m with the ARM compiler and target. Any finding fails.
ANALYZE_HOST_SRC := $(LIB_SRC) $(wildcard port/posix/*.c port/template/*.c port/virtual/*.c)
# gcc -fanalyzer takes every file of src/ (issue 20's method stage in its
# three files, method.c about 3 s a type on this machine, method_walk_any.c
# 11 s, method_walk.c with its flattened walks for 4 and 7 joints 50 s; as
# one file with the walk inlined at each call of the search it did not
# finish in 15 minutes).
ANALYZE_GCC_SRC := $(ANALYZE_HOST_SRC)
ANALYZE_ARM_SRC := $(wildcard port/cortex-m/*.c)
TIDY_CHECKS := -*,bugprone-*,cert-*,clang-analyzer-*,misc-*,performance-*,portability-*,$\
-bugprone-easily-swappable-parameters,-bugprone-implicit-widening-of-multiplication-result
ARM_TIDY_TARGET := --target=arm-none-eabi -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
                   -isystem /usr/lib/arm-none-eabi/include

analyze:
	@echo "== cppcheck"
	cppcheck --enable=warning,style,performance,portability --std=c99 --inline-suppr \
	  --error-exitcode=1 -q -Iinclude -Isrc -Iport -USBIK_USER_CONFIG src port
	cppcheck --enable=warning,style,performance,portability --std=c99 --inline-suppr \
	  --error-exitcode=1 -q -Iinclude -Isrc -Iport -USBIK_USER_CONFIG -DSBIK_USE_FLOAT src port
	@echo "== gcc -fanalyzer"
	@set -e; for f in $(ANALYZE_GCC_SRC); do for r in "" -DSBIK_USE_FLOAT; do \
	  gcc -std=c99 -O2 -fanalyzer -Wall -Wextra -Werror $$r -Iinclude -Isrc -Iport -c $$f -o /dev/null; \
	done; done
	@set -e; for f in $(ANALYZE_ARM_SRC); do \
	  $(ARM_CC) -std=c99 -O2 -fanalyzer -Wall -Wextra -Werror $(ARM_FLAGS) -DSBIK_USE_FLOAT \
	    -Iinclude -Isrc -Iport -c $$f -o /dev/null; done
	@echo "== clang-tidy"
	@mkdir -p build
	clang-tidy --quiet -checks='$(TIDY_CHECKS)' -warnings-as-errors='*' $(ANALYZE_HOST_SRC) -- \
	  -std=c99 -Iinclude -Isrc -Iport > build/analyze.log 2>&1 \
	  || { grep -v 'warnings generated' build/analyze.log; exit 1; }
	clang-tidy --quiet -checks='$(TIDY_CHECKS)' -warnings-as-errors='*' $(LIB_SRC) -- \
	  -std=c99 -DSBIK_USE_FLOAT -Iinclude -Isrc -Iport > build/analyze.log 2>&1 \
	  || { grep -v 'warnings generated' build/analyze.log; exit 1; }
	clang-tidy --quiet -checks='$(TIDY_CHECKS)' -warnings-as-errors='*' $(ANALYZE_ARM_SRC) -- \
	  -std=c99 $(ARM_TIDY_TARGET) -DSBIK_USE_FLOAT -Iinclude -Isrc -Iport > build/analyze.log 2>&1 \
	  || { grep -v 'warnings generated' build/analyze.log; exit 1; }
	@echo "analyze: cppcheck, gcc -fanalyzer and clang-tidy: no findings in src/ and port/"

# ---- coverage (gcov) ----
# The whole suite (double build, -O0 --coverage, no valgrind), then line
# and branch coverage per file of src/ and in total. The walk is measured
# in its one definition (no joint count specialised): gcov would count
# every compiled instance of it apart, and test_walk checks the instances
# against that definition bit for bit.
COV_BUILD := build/coverage
# Headers that hold a definition of their own (not the inline helpers of
# one file), as header:unit, measured in the unit that compiles them: the
# LQ's one definition, whose every-size instance is the one a coverage
# build compiles, and the method stage's walk (method_walk_any.c's).
COV_HEADERS := src/rowspace_lq.h:src/rowspace_any.c src/method_walk_def.h:src/method_walk_any.c
coverage:
	@mkdir -p $(COV_BUILD)
	@find $(COV_BUILD) -name '*.gcda' -delete
	$(MAKE) --no-print-directory check SBIK_REAL=double BUILD=$(COV_BUILD) \
	  CFLAGS="--coverage -O0 -DSBIK_SPECIALISED_JOINTS=0" VALGRIND= > $(COV_BUILD)/check.log 2>&1 \
	  || { tail -40 $(COV_BUILD)/check.log; exit 1; }
	@printf '%-18s %16s %18s\n' file lines branches
	@for p in $(foreach f,$(LIB_SRC),$(f):$(f)) $(COV_HEADERS); do \
	  f=$${p%%:*}; unit=$${p#*:}; \
	  gcov -b -n -o $(COV_BUILD)/obj/src $$unit 2>/dev/null | awk -v f=$$f ' \
	  /^File/ { on = ($$2 == "'"'"'" f "'"'"'") } \
	  on && /^Lines executed/ { split($$2, a, ":"); l = a[2]; ln = $$4 } \
	  on && /^Taken at least once/ { split($$4, b, ":"); t = b[2]; bn = $$6 } \
	  END { printf "%-18s %7s of %5s %8s of %6s\n", f, l, ln, t, bn }'; done \
	  | tee $(COV_BUILD)/summary.txt
	@awk '{ split($$2, a, "%"); L += a[1] / 100 * $$4; LN += $$4; split($$5, b, "%"); \
	        B += b[1] / 100 * $$7; BN += $$7 } \
	      END { printf "%-18s %6.2f%% of %5d %7.2f%% of %6d\n", "total", 100 * L / LN, LN, 100 * B / BN, BN }' \
	  $(COV_BUILD)/summary.txt

# ---- static stack bound (Cortex-M4F) ----
# The library compiled as `make cortex-m4` does, plus -fcallgraph-info=su;
# the frames of what the archive needs from outside (newlib, libgcc) from the
# disassembly of the linked test image (port.mk's TARGET_ELF); the longest
# path from a step and from a controller cycle
# (tools/stack/README.md).
STACK_DIR := $(ARM_BUILD)/stack
stack: $(TARGET_ELF)
	@rm -rf $(STACK_DIR) && mkdir -p $(STACK_DIR)
	@set -e; for f in $(LIB_SRC); do \
	  $(ARM_CC) $(ARM_CFLAGS) -fcallgraph-info=su -c $$f -o $(STACK_DIR)/$$(basename $$f .c).o \
	    -dumpbase $(STACK_DIR)/$$(basename $$f .c).c; done
	@$(ARM_OBJDUMP) -d $(TARGET_ELF) > $(STACK_DIR)/target.dis
	@# what the archive needs from outside (newlib, libgcc, the port), as make cortex-m4 finds it
	@$(ARM_NM) --defined-only $(ARM_BUILD)/libsbik.a | awk 'NF==3{print $$3}' | sort -u > $(STACK_DIR)/defined.txt
	@$(ARM_NM) -u $(ARM_BUILD)/libsbik.a | awk 'NF==2{print $$2}' | sort -u \
	  | comm -23 - $(STACK_DIR)/defined.txt > $(STACK_DIR)/externals.txt
	@awk -v want="$$(tr '\n' ' ' < $(STACK_DIR)/externals.txt)" -f tools/stack/frames_from_elf.awk \
	  $(STACK_DIR)/target.dis > $(STACK_DIR)/newlib.ext
	@awk -v roots="sbik_f_solver_step_abi sbik_f_controller_cycle sbik_f_chain_parse_abi" -v prefix=sbik_f_ \
	  -f tools/stack/stack_bound.awk tools/stack/pointers.ptr \
	  $(STACK_DIR)/*.ci $(STACK_DIR)/newlib.ext
	@awk -f tools/callgraph/files.awk $(STACK_DIR)/*.ci | tail -1
ARM_OBJDUMP ?= arm-none-eabi-objdump
