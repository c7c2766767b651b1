# sbik-solve (tools/solve): the reference §9 host tool. Its tests link the parser
# and runner directly (everything but main.c).
SOLVE_SRC = $(filter-out tools/solve/main.c,$(wildcard tools/solve/*.c))
TEST_EXTRA_test_solve = $(SOLVE_SRC)
