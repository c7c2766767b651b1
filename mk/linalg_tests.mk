# Tests of the linear algebra (issue 2): the shared reference helpers
# tests/la_check.c, linked into test_svd and test_pinv.
TEST_EXTRA_test_svd := tests/la_check.c
TEST_EXTRA_test_pinv := tests/la_check.c
$(BUILD)/obj/tests/test_svd.o $(BUILD)/obj/tests/test_pinv.o $(BUILD)/obj/tests/la_check.o: tests/la_check.h

# Contradictory limits must stop the build (sbik_config.h's #errors): each
# line below is compiled and must fail; the defaults must compile.
CONFIG_CONTRADICTIONS := "-DSBIK_MAX_ENUMERATED=17 -DSBIK_MAX_TASKS=32" \
    "-DSBIK_MAX_ENUMERATED=9 -DSBIK_MAX_TASKS=8" "-DSBIK_MAX_JOINTS=0" \
    "-DSBIK_MAX_TASKS=33" "-DSBIK_MAX_TASK_ROWS=0" "-DSBIK_SVD_MAX_SWEEPS=0" \
    "-DSBIK_MAX_STACK_ROWS=2 -DSBIK_MAX_TASK_ROWS=6"
.PHONY: check-config-errors
check: check-config-errors
check-config-errors:
	@echo '#include "sbik/sbik.h"' | $(CC) $(CFLAGS) -x c -fsyntax-only - || \
	  { echo "error: sbik.h does not compile with the default limits"; exit 1; }
	@for d in $(CONFIG_CONTRADICTIONS); do \
	  if echo '#include "sbik/sbik.h"' | $(CC) $(CFLAGS) $$d -x c -fsyntax-only - 2>/dev/null; then \
	    echo "error: sbik.h accepted contradictory limits $$d"; exit 1; fi; \
	done; echo "config: contradictory limits stop the build ($(SBIK_REAL))"
