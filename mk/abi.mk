# The configuration guard seen from an application (issue 10).
#
#   make check-abi   build the library and the POSIX port with
#                    AddressSanitizer into $(ABI_BUILD), then compile
#                    tests/abi/consumer.c against them three ways: with the
#                    library's configuration (every call must work), with
#                    other limits and with the other scalar type (every
#                    guarded call must answer SBIK_ERR_CONFIG and write
#                    nothing; AddressSanitizer stops the run on any write
#                    outside the caller's objects).
ABI_BUILD ?= build/asan
ABI_SAN := -fsanitize=address -fno-omit-frame-pointer -fno-sanitize-recover=all
ABI_MISMATCHES := "-DSBIK_MAX_JOINTS=4" "-DSBIK_USE_FLOAT" \
                  "-DSBIK_MAX_JOINTS=30 -DSBIK_MAX_TASKS=24" "-DSBIK_MAX_ENUMERATED=4"
ABI_CONSUMER_FLAGS := -std=c99 -O1 -g $(ABI_SAN) -Iinclude -Iport

.PHONY: check-abi
check-abi:
	@$(MAKE) --no-print-directory -s SBIK_REAL=double BUILD=$(ABI_BUILD) CFLAGS="$(ABI_SAN)" \
	  $(ABI_BUILD)/libsbik.a $(ABI_BUILD)/obj/port/posix/sbik_port_posix.o
	@$(CC) $(ABI_CONSUMER_FLAGS) tests/abi/consumer.c $(ABI_BUILD)/obj/port/posix/sbik_port_posix.o \
	  $(ABI_BUILD)/libsbik.a -lm -o $(ABI_BUILD)/consumer-match
	@ASAN_OPTIONS=detect_leaks=0 $(ABI_BUILD)/consumer-match
	@set -e; i=0; for f in $(ABI_MISMATCHES); do i=$$((i+1)); \
	  $(CC) $(ABI_CONSUMER_FLAGS) $$f -DSBIK_ABI_EXPECT_MISMATCH tests/abi/consumer.c \
	    $(ABI_BUILD)/obj/port/posix/sbik_port_posix.o $(ABI_BUILD)/libsbik.a -lm \
	    -o $(ABI_BUILD)/consumer-$$i; \
	  echo "consumer built with $$f against the default double archive:"; \
	  ASAN_OPTIONS=detect_leaks=0 $(ABI_BUILD)/consumer-$$i; \
	done
	@echo "check-abi: every mismatched consumer was refused, nothing written outside its objects"

# make check-build: the flags stamp, header dependencies, LDFLAGS and the
# installs (both scalar types, pkg-config and plain consumers); see
# tests/install/check_build.sh.
.PHONY: check-build
check-build:
	@MAKE="$(MAKE)" CC="$(CC)" sh tests/install/check_build.sh

# make check-cmake: tests/cmake/ (a consumer of CMakeLists.txt) configured,
# built and run with the default configuration and with float, 7 joints.
CMAKE ?= cmake
.PHONY: check-cmake
check-cmake:
	@set -e; for cfg in "default:" "float7:-DSBIK_USE_FLOAT=ON -DSBIK_MAX_JOINTS=7"; do \
	  name=$${cfg%%:*}; opts=$${cfg#*:}; dir=build/cmake-$$name; \
	  $(CMAKE) -S tests/cmake -B $$dir $$opts >$$dir.log 2>&1 || { cat $$dir.log; exit 1; }; \
	  $(CMAKE) --build $$dir -j2 >>$$dir.log 2>&1 || { cat $$dir.log; exit 1; }; \
	  $$dir/consumer > $$dir.out || { cat $$dir.out; exit 1; }; \
	  echo "cmake consumer ($$name): $$(tr '\n' ' ' < $$dir.out)"; \
	done
