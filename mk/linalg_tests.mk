# Tests of the linear algebra (issue 2): the shared reference helpers
# tests/la_check.c, linked into test_svd and test_pinv.
TEST_EXTRA_test_svd := tests/la_check.c
TEST_EXTRA_test_pinv := tests/la_check.c
$(BUILD)/obj/tests/test_svd.o $(BUILD)/obj/tests/test_pinv.o $(BUILD)/obj/tests/la_check.o: tests/la_check.h
