# Serial-chain kinematics (issue 9): src/chain.c and src/chain_tasks.c are
# library sources (picked up by the top Makefile); sbik-kin is tools/kin.
#
#   make build/sbik-kin   the description tool (docs/chain.md)
#
# The tests link the description parser and the gym's planar kinematics
# (the independent reference of the planar arm).
TEST_EXTRA_test_chain := tools/kin/desc.c tools/gym/gym.c
