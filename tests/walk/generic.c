/*
 * walk/generic.c - a copy of src/enumerate.c with no joint count
 * specialised (SBIK_SPECIALISED_JOINTS 0), under its own name, for
 * tests/test_walk.c (which says why).
 */
#define SBIK_SPECIALISED_JOINTS 0
#define sbik_enumerate walk_test_generic_enumerate
#define sbik_enumeration_work walk_test_generic_enumeration_work
#include "../../src/enumerate.c"
