# Reliability (issue 11): tests across the exponent range, fuzzing,
# sanitizers, static analysis, coverage and the static stack bound.
TEST_EXTRA_test_svd_range := tests/la_check.c
$(BUILD)/obj/tests/test_svd_range.o: tests/la_check.h
