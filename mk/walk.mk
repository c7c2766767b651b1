# tests/test_walk: the solver's enumeration replaced by two copies of
# src/enumerate.c, every joint count specialised and none (tests/walk/).
TEST_EXTRA_test_walk := tests/walk/specialised.c tests/walk/generic.c
