# Ports, the fixed-rate runner's tools and the Cortex-M4F target (issue 5).
#
#   make rt            build/sbik-rt: the gym controller live at 1 kHz (POSIX port)
#   make target-test   the test image on QEMU mps2-an386 (Cortex-M4F, hard FP)

POSIX_PORT := port/posix/sbik_port_posix.c

TEST_EXTRA_test_posix_port := $(POSIX_PORT)
TOOL_EXTRA_rt := $(POSIX_PORT) tools/gym/gym.c

.PHONY: rt
rt: $(BUILD)/sbik-rt
