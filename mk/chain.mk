# Serial-chain kinematics (issue 9): src/chain.c and src/chain_tasks.c are
# library sources (picked up by the top Makefile); sbik-kin is tools/kin.
#
#   make build/sbik-kin   the description tool (docs/chain.md)
#
# The tests link the description parser and the gym's planar kinematics
# (the independent reference of the planar arm).
TEST_EXTRA_test_chain = tools/kin/desc.c $(GYM_ARM)

# The Panda scenario (tools/gym/panda.c) and its run, linked into its test.
PANDA_SRC = tools/gym/panda.c tools/gym/panda_run.c tools/gym/csv.c $(GYM_ARM)
TEST_EXTRA_test_panda = $(PANDA_SRC) tools/gym/panda_figures.c tools/gym/svg.c \
                         tools/gym/figures.c tools/gym/run.c tools/bench/panda_scene.c
TEST_EXTRA_test_chain_desc := tools/kin/desc.c
