# make flash: the flash a program really links of sbik (issue 19), on the
# Cortex-M4F (float, -O2, the archive's flags), with --gc-sections: the
# bytes of the image's sections that come from libsbik.a (text, rodata,
# data), per member, read from the linker's map.
#   planar         tools/flash/planar.c, the gym's limits: init, 4 joint
#                  limits, one set task, one 2-row equality task, step
#   planar+STAGE   the same with one optional stage enabled (motion, warm,
#                  method, blocked): the difference is what enabling it costs
#                  (method: issue 20's stage, lexicographic with the search)
#   panda          tools/flash/panda.c, SBIK_MAX_JOINTS=7: the chain from
#                  its emitted table, joint limits, a clearance, position
#                  and orientation, step
#   panda+method   the same with issue 20's method stage (7 joints)
# It fails when a program that never enables a stage links any byte of it
# (motion.o, warm.o, reference.o, the method stage's method*.o, blocked.o), or
# the planar user any of the chain.
FLASH_DIR := build/flash
FLASH_LINK := $(ARM_FLAGS) -specs=nosys.specs -Wl,--gc-sections
FLASH_CFLAGS = -std=c99 -O2 $(WARN) -Werror $(ARM_REAL) $(ARM_FLAGS) -ffunction-sections \
               -fdata-sections -Iinclude -Isrc
FLASH_LIMITS_planar = $(GYM_LIMITS)
FLASH_LIMITS_panda := -DSBIK_MAX_JOINTS=7
FLASH_STAGES := motion warm method blocked
FLASH_NEVER_planar := motion.o warm.o reference.o method.o method_walk.o method_walk_any.o blocked.o chain.o chain_tasks.o chain_text.o decimal.o
FLASH_NEVER_panda := motion.o warm.o reference.o method.o method_walk.o method_walk_any.o blocked.o chain_text.o decimal.o

.PHONY: flash
flash: build/sbik-kin
	@set -e; for p in planar panda; do \
	  d=$(FLASH_DIR)/$$p; rm -rf $$d; mkdir -p $$d/obj; \
	  case $$p in planar) lim='$(FLASH_LIMITS_planar)';; panda) lim='$(FLASH_LIMITS_panda)';; esac; \
	  for f in $(LIB_SRC); do $(ARM_CC) $(FLASH_CFLAGS) $(USER_DEFINES) $$lim -c $$f \
	    -o $$d/obj/$$(basename $$f .c).o; done; \
	  $(ARM_AR) rcs $$d/libsbik.a $$d/obj/*.o; \
	done
	@build/sbik-kin --emit-c panda robots/panda.chain > $(FLASH_DIR)/panda/panda_table.c
	@set -e; link() { \
	  $(ARM_CC) $(FLASH_CFLAGS) $(USER_DEFINES) $$3 -o $(FLASH_DIR)/$$1.elf $$2 $(FLASH_DIR)/$$4/libsbik.a \
	    $(FLASH_LINK) -Wl,-Map=$(FLASH_DIR)/$$1.map -lm; \
	  awk -f tools/flash/map_bytes.awk $(FLASH_DIR)/$$1.map > $(FLASH_DIR)/$$1.bytes; }; \
	link planar tools/flash/planar.c '$(FLASH_LIMITS_planar)' planar; \
	for s in $(FLASH_STAGES); do S=$$(echo $$s | tr a-z A-Z); \
	  link planar+$$s tools/flash/planar.c "$(FLASH_LIMITS_planar) -DFLASH_STAGE_$$S" planar; done; \
	link panda "tools/flash/panda.c $(FLASH_DIR)/panda/panda_table.c" '$(FLASH_LIMITS_panda)' panda; \
	link panda+method "tools/flash/panda.c $(FLASH_DIR)/panda/panda_table.c" \
	  "$(FLASH_LIMITS_panda) -DFLASH_STAGE_METHOD" panda; \
	pbase=$$(awk '$$1 == "total" { print $$2 }' $(FLASH_DIR)/panda.bytes); \
	base=$$(awk '$$1 == "total" { print $$2 }' $(FLASH_DIR)/planar.bytes); \
	printf '%-16s %8s %8s  %s\n' profile bytes added 'largest members'; \
	for p in planar $(addprefix planar+,$(FLASH_STAGES)) panda panda+method; do \
	  t=$$(awk '$$1 == "total" { print $$2 }' $(FLASH_DIR)/$$p.bytes); \
	  case $$p in planar+*) add=$$((t - base));; panda+*) add=$$((t - pbase));; *) add=-;; esac; \
	  top=$$(grep -v '^total' $(FLASH_DIR)/$$p.bytes | sort -k2 -n -r | head -4 | awk '{ printf "%s %s, ", $$1, $$2 }'); \
	  printf '%-16s %8s %8s  %s\n' $$p $$t $$add "$${top%, }"; \
	done; \
	for p in planar panda; do \
	  case $$p in planar) never='$(FLASH_NEVER_planar)';; panda) never='$(FLASH_NEVER_panda)';; esac; \
	  for o in $$never; do \
	    if grep -q "^$$o " $(FLASH_DIR)/$$p.bytes; then \
	      echo "flash: the $$p user links $$(grep "^$$o " $(FLASH_DIR)/$$p.bytes) of a feature it never calls"; exit 1; fi; \
	  done; \
	  echo "flash: the $$p user links no byte of $$never"; \
	done
