# Ports, the fixed-rate runner's tools and the Cortex-M4F target (issue 5).
#
#   make rt            build/sbik-rt: the gym controller live at 1 kHz (POSIX port)
#   make target-test   the test image on QEMU mps2-an386 (Cortex-M4F, hard FP)

POSIX_PORT := port/posix/sbik_port_posix.c
# The simulated clock (port/virtual/): the tests that drive the runner
VIRTUAL_PORT := port/virtual/sbik_port_virtual.c
TEST_EXTRA_test_reentry := $(VIRTUAL_PORT)
TEST_EXTRA_test_status_table := $(VIRTUAL_PORT)
TEST_EXTRA_test_virtual_port := $(VIRTUAL_PORT)

TEST_EXTRA_test_posix_port := $(POSIX_PORT)
TOOL_EXTRA_rt := $(POSIX_PORT) $(GYM_ARM)

.PHONY: rt
rt: $(BUILD)/sbik-rt

# ---- the Cortex-M4F test image on QEMU (ARM_* come from the top Makefile) ----
QEMU ?= qemu-system-arm
TARGET_TIMEOUT ?= 150
TARGET_ELF := $(ARM_BUILD)/sbik-target.elf
TARGET_LD := port/cortex-m/mps2_an386.ld
TARGET_C := $(wildcard tests/target/*.c) tests/support/sbik_test_common.c \
            port/cortex-m/sbik_port_cortex_m.c $(GYM_ARM) \
            tools/gym/panda.c tools/bench/panda_scene.c tools/bench/panda_pinv.c \
            tools/gym/clutter.c $(CAPSULES) \
            tools/bench/bound.c tools/bench/sweep_scene.c \
            tools/bench/shape67.c tools/bench/scenarios.c
TARGET_OBJ := $(patsubst %.c,$(ARM_BUILD)/obj/%.o,$(TARGET_C)) \
              $(ARM_BUILD)/obj/port/cortex-m/startup.o
# The chain description on the target (tests/target/t_chain_text.c):
# robots/panda.chain as a C string, and the table the host's sbik-kin
# emits for it (the same text from either scalar type's tool), both
# compiled with the image's flags.
TARGET_GEN := $(ARM_BUILD)/gen/panda_text.c $(ARM_BUILD)/gen/panda_table.c
$(ARM_BUILD)/gen/panda_text.c: robots/panda.chain
	@mkdir -p $(dir $@)
	{ echo '/* robots/panda.chain as a string (mk/port.mk) */'; \
	  echo 'extern const char target_panda_text[];'; \
	  echo 'extern const unsigned long target_panda_text_len;'; \
	  echo 'const char target_panda_text[] ='; \
	  sed 's/\\/\\\\/g; s/"/\\"/g; s/^/    "/; s/$$/\\n"/' $<; echo '    ;'; \
	  echo 'const unsigned long target_panda_text_len = sizeof target_panda_text - 1;'; } > $@
$(ARM_BUILD)/gen/panda_table.c: robots/panda.chain $(BUILD)/sbik-kin
	@mkdir -p $(dir $@)
	$(BUILD)/sbik-kin --emit-c target_emitted_panda $< > $@.tmp && mv $@.tmp $@
$(ARM_BUILD)/obj/gen/%.o: $(ARM_BUILD)/gen/%.c $(TARGET_HDR)
	@mkdir -p $(dir $@)
	$(ARM_CC) $(ARM_CFLAGS) -c $< -o $@
TARGET_OBJ += $(patsubst $(ARM_BUILD)/gen/%.c,$(ARM_BUILD)/obj/gen/%.o,$(TARGET_GEN))

QEMU_RUN := $(QEMU) -M mps2-an386 -nographic -semihosting-config enable=on,target=native \
            -icount shift=0,sleep=off -kernel

TARGET_HDR := $(wildcard include/sbik/*.h port/*.h tests/target/*.h tools/gym/*.h tools/bench/*.h \
              tools/fixtures/*.h tests/support/sbik_test_common.h)
define target_compile
$(ARM_BUILD)/obj/$(1)/%.o: $(1)/%.c $(TARGET_HDR)
	@mkdir -p $$(dir $$@)
	$$(ARM_CC) $$(ARM_CFLAGS) -c $$< -o $$@
endef
$(foreach d,tests/target tests/support port/cortex-m port/template tools/gym tools/bench tools/fixtures,$(eval $(call target_compile,$(d))))

$(ARM_BUILD)/obj/port/cortex-m/startup.o: port/cortex-m/startup.S
	@mkdir -p $(dir $@)
	$(ARM_CC) $(ARM_FLAGS) -c $< -o $@

$(TARGET_ELF): $(TARGET_OBJ) $(ARM_BUILD)/libsbik.a $(TARGET_LD)
	$(ARM_CC) $(ARM_FLAGS) --specs=rdimon.specs -T $(TARGET_LD) -Wl,--gc-sections \
	  -Wl,-Map=$(ARM_BUILD)/sbik-target.map -o $@ $(TARGET_OBJ) $(ARM_BUILD)/libsbik.a -lm

.PHONY: target-test target-elf
target-elf: $(TARGET_ELF)

# The template port must compile as is (it is not linked anywhere).
TEMPLATE_OBJ := $(ARM_BUILD)/obj/port/template/sbik_port_template.o

# Runs the image; its exit status (0 all checks passed) is the target's.
# sleep=off: while the core sleeps in WFI, QEMU jumps to the next timer
# event instead of letting host time pass, so runs are deterministic.
target-test: $(TARGET_ELF) $(TEMPLATE_OBJ)
	$(ARM_SIZE) $<
	timeout $(TARGET_TIMEOUT) $(QEMU_RUN) $<
TEST_EXTRA_test_abi := $(POSIX_PORT)

# The image at a small K (docs/cycles.md: the K recommended for a 1 kHz loop
# on a 168 MHz part): for each K of TARGET_KS the whole image built with
# SBIK_MAX_ENUMERATED = K (build/cortex-m4-kK) and run, its log in
# build/cortex-m4-kK/target.log; printed: the Panda periods (typical, the
# all-active worst, and with fewer active) and the tests' tally. Checks that
# need more enumerated tasks than K skip themselves and say so.
TARGET_KS ?= 3
.PHONY: target-panda-k
target-panda-k:
	@set -e; for k in $(TARGET_KS); do \
	  mkdir -p build/cortex-m4-k$$k; log=build/cortex-m4-k$$k/target.log; \
	  if ! $(MAKE) --no-print-directory target-test TARGET_K=$$k > $$log 2>&1; then \
	    cat $$log; echo "target-panda-k: the image at K = $$k failed"; exit 1; fi; \
	  grep -E '^(sbik .*target tests|skip |measure: (panda|sizeof)|[0-9]+ tests,)' $$log; \
	done
