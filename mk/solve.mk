# sbik-solve (tools/solve): the reference §9 host tool. Its tests link the parser
# and runner directly (everything but main.c).
TEST_EXTRA_test_solve = tools/solve/problem.c
