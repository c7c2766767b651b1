# make sizes: the solver's memory for the default limits and for the gym's
# (4 joints, 7 tasks, 2 rows, K = 6), in both scalar types.
GYM_LIMITS := -DSBIK_MAX_JOINTS=4 -DSBIK_MAX_TASKS=7 -DSBIK_MAX_TASK_ROWS=2 -DSBIK_MAX_ENUMERATED=6

.PHONY: sizes
sizes:
	@$(MAKE) --no-print-directory -s build/sbik-sizes SBIK_REAL=double >/dev/null
	@$(MAKE) --no-print-directory -s build/float/sbik-sizes SBIK_REAL=float >/dev/null
	@$(MAKE) --no-print-directory -s build/gym-limits/sbik-sizes SBIK_REAL=double BUILD=build/gym-limits CFLAGS="$(GYM_LIMITS)" >/dev/null
	@$(MAKE) --no-print-directory -s build/gym-limits-float/sbik-sizes SBIK_REAL=float BUILD=build/gym-limits-float CFLAGS="$(GYM_LIMITS)" >/dev/null
	@for b in build build/float build/gym-limits build/gym-limits-float; do echo "== $$b"; $$b/sbik-sizes; done
