# sbik - top-level build. See README.md.
#
#   make            build/libsbik.a and the host tools (double)
#   make test       the whole suite under valgrind, double and float builds
#   make gym        the paper's case study (mk/gym.mk)
#   make cortex-m4  the library cross-built for a Cortex-M4F
#   make install    headers, archive and sbik.pc under $(DESTDIR)$(PREFIX)
#
# CC and CFLAGS from the command line are appended to, never replaced.
# SBIK_REAL=float selects the float build; BUILD the output folder.

CC ?= cc
AR ?= ar
PREFIX ?= /usr/local
SBIK_REAL ?= double
VALGRIND ?= valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite --quiet

ifeq ($(SBIK_REAL),float)
BUILD ?= build/float
REAL_FLAGS := -DSBIK_USE_FLOAT
else ifeq ($(SBIK_REAL),double)
BUILD ?= build
REAL_FLAGS :=
else
$(error SBIK_REAL must be double or float)
endif

WARN := -std=c99 -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wdouble-promotion \
        -Wstrict-prototypes -Wmissing-prototypes -Wcast-qual -Wundef
ifdef CI
WARN += -Werror
endif
override CFLAGS := -O2 -g $(WARN) $(REAL_FLAGS) -Iinclude $(CFLAGS)
LDLIBS := -lm

LIB_SRC := $(wildcard src/*.c)
LIB_OBJ := $(patsubst src/%.c,$(BUILD)/obj/src/%.o,$(LIB_SRC))
LIB := $(BUILD)/libsbik.a

# Host tools: every folder tools/NAME/ with a main.c becomes $(BUILD)/sbik-NAME,
# linked from all the folder's .c files and the sources TOOL_EXTRA_NAME names.
TOOL_DIRS := $(patsubst tools/%/main.c,%,$(wildcard tools/*/main.c))
TOOLS := $(addprefix $(BUILD)/sbik-,$(TOOL_DIRS))

# Tests: every tests/test_NAME.c becomes $(BUILD)/tests/test_NAME, linked
# with tests/support/*.c, the library, cmocka, and TEST_EXTRA_test_NAME
# (sources a fragment in mk/ names, e.g. a tool's non-main files).
TEST_SRC := $(wildcard tests/test_*.c)
TESTS := $(patsubst tests/%.c,$(BUILD)/tests/%,$(TEST_SRC))
TEST_SUPPORT := $(wildcard tests/support/*.c)

# Keep every object: they are intermediates of pattern rules, which make
# would otherwise delete and rebuild on every run.
.SECONDARY:

.PHONY: all lib tools test check clean install cortex-m4 help
all: lib tools
lib: $(LIB)
tools: $(TOOLS)

$(BUILD)/obj/%.o: %.c $(wildcard include/sbik/*.h src/*.h tools/*/*.h tests/support/*.h port/*.h)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -Isrc -Itests/support -c $< -o $@

$(LIB): $(LIB_OBJ)
	@mkdir -p $(dir $@)
	rm -f $@
	$(AR) rcs $@ $^

.SECONDEXPANSION:
# (no % inside the prerequisites: make would replace it by the stem)
$(BUILD)/sbik-%: $$(addsuffix .o,$$(addprefix $(BUILD)/obj/,$$(basename $$(wildcard tools/$$*/*.c) $$(TOOL_EXTRA_$$*)))) $(LIB)
	$(CC) $(CFLAGS) -o $@ $(filter %.o,$^) $(LIB) $(LDLIBS)

$(BUILD)/tests/%: $(BUILD)/obj/tests/%.o $(patsubst %.c,$(BUILD)/obj/%.o,$(TEST_SUPPORT)) \
                  $$(addsuffix .o,$$(addprefix $(BUILD)/obj/,$$(basename $$(TEST_EXTRA_$$*)))) $(LIB)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -o $@ $(filter %.o,$^) $(LIB) -lcmocka $(LDLIBS)

# Run every test of this build (one scalar type) under valgrind.
check: $(TESTS) $(TOOLS)
	@set -e; for t in $(TESTS); do \
	  echo "== $$t ($(SBIK_REAL))"; \
	  SBIK_BUILD=$(BUILD) $(VALGRIND) $$t; \
	done

# Both scalar types, from one command.
test:
	$(MAKE) --no-print-directory check SBIK_REAL=double
	$(MAKE) --no-print-directory check SBIK_REAL=float
	@echo "all tests passed in the double and float builds"

# ---- Cortex-M4F cross build (float, hard FP) ----
ARM_CC ?= arm-none-eabi-gcc
ARM_AR ?= arm-none-eabi-ar
ARM_SIZE ?= arm-none-eabi-size
ARM_NM ?= arm-none-eabi-nm
ARM_BUILD := build/cortex-m4
ARM_FLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
ARM_CFLAGS := -std=c99 -O2 -g $(WARN) -Werror -DSBIK_USE_FLOAT $(ARM_FLAGS) \
              -ffunction-sections -fdata-sections -fstack-usage -Iinclude -Isrc
ARM_OBJ := $(patsubst src/%.c,$(ARM_BUILD)/obj/src/%.o,$(LIB_SRC))

$(ARM_BUILD)/obj/src/%.o: src/%.c $(wildcard include/sbik/*.h src/*.h)
	@mkdir -p $(dir $@)
	$(ARM_CC) $(ARM_CFLAGS) -c $< -o $@

$(ARM_BUILD)/libsbik.a: $(ARM_OBJ)
	rm -f $@
	$(ARM_AR) rcs $@ $^

# The archive must stand alone on bare metal: only libm/libgcc symbols may be
# undefined, never the allocator or stdio.
cortex-m4: $(ARM_BUILD)/libsbik.a
	$(ARM_SIZE) -t $<
	@$(ARM_NM) --defined-only $< | awk 'NF==3{print $$3}' | sort -u > $(ARM_BUILD)/defined.txt; \
	 undef=$$($(ARM_NM) -u $< | awk 'NF==2{print $$2}' | sort -u | comm -23 - $(ARM_BUILD)/defined.txt); \
	 echo "symbols the archive needs from outside: $$(echo $$undef | tr '\n' ' ')"; \
	 bad=$$(echo "$$undef" | grep -E '^(malloc|calloc|realloc|free|printf|fprintf|sprintf|snprintf|puts|putchar|fwrite|fputs|_sbrk|_write|abort|exit)$$' || true); \
	 if [ -n "$$bad" ]; then echo "error: the library pulls in: $$bad"; exit 1; fi

# ---- install ----
install: $(LIB)
	install -d $(DESTDIR)$(PREFIX)/include/sbik $(DESTDIR)$(PREFIX)/lib/pkgconfig
	install -m 644 include/sbik/*.h $(DESTDIR)$(PREFIX)/include/sbik/
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/
	printf 'prefix=%s\nlibdir=$${prefix}/lib\nincludedir=$${prefix}/include\n\nName: sbik\nDescription: set-based task-priority inverse kinematics\nVersion: 0.1.0\nCflags: -I$${includedir} %s\nLibs: -L$${libdir} -lsbik -lm\n' \
	  '$(PREFIX)' '$(REAL_FLAGS)' > $(DESTDIR)$(PREFIX)/lib/pkgconfig/sbik.pc

clean:
	rm -rf build

help:
	@sed -n '3,11p' Makefile

# Feature fragments (gym, ports, bench) add their own targets here.
-include $(sort $(wildcard mk/*.mk))
