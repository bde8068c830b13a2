# unstamp: press-forming manufacturability from a NURBS surface.
# GNU make, non-recursive, out-of-tree builds. `make help` lists the targets.
# No trailing comments on assignment lines: make keeps the spaces before '#'.

# CROSS is a toolchain prefix, e.g. CROSS=arm-none-eabi-
CROSS    ?=
CC       := $(CROSS)$(if $(filter default,$(origin CC)),gcc,$(CC))
AR       := $(CROSS)ar
NM       := $(CROSS)nm
SIZE     := $(CROSS)size
# PORT is host or baremetal
PORT     ?= host
BUILD    ?= build/$(if $(CROSS),$(CROSS:-=),native)-$(PORT)
# EXEC runs cross-built tests, e.g. EXEC=qemu-mips
EXEC     ?=
OPT      ?= -O2
V        ?= 0
PREFIX   ?= /usr/local
DESTDIR  ?=

STD      := -std=c99 -pedantic
WARN     := -Wall -Wextra -Werror -Wshadow -Wundef -Wstrict-prototypes \
            -Wmissing-prototypes -Wold-style-definition -Wdouble-promotion \
            -Wvla -Wcast-qual -Wwrite-strings -Wpointer-arith -Wfloat-conversion
FP       := -ffp-contract=off
CFLAGS   ?= $(OPT) -g
ALL_CFLAGS = $(STD) $(WARN) $(FP) -fno-common -ffunction-sections -fdata-sections \
             -Iinclude -Isrc $(CPU_FLAGS) $(EXTRA_CFLAGS) $(CFLAGS) -MMD -MP
HOSTED_CFLAGS = -D_POSIX_C_SOURCE=200809L
# Tests built for a target with a C library and libm (host, qemu-user) say so.
TEST_HOST_DEFS ?= -DUSTT_HOSTED
LDFLAGS  ?=
LDLIBS   ?= -lm

ifeq ($(V),0)
Q = @
say = @printf '  %-6s %s\n' $(1) $(2);
else
Q =
say =
endif

CORE_SRC   := $(sort $(wildcard src/*.c))
SOFT_SRC   := port/soft/math_soft.c
HOST_SRC   := port/host/port_host.c $(SOFT_SRC)
CLI_SRC    := $(sort $(wildcard port/host/cli/*.c))
TEST_T_SRC := $(sort $(wildcard tests/t_*.c))
# The CLI's scene pipeline is freestanding and tested on every target through its header
# (tests/t_render.c), so the test runners link it like a support file.
TEST_SUP   := $(sort $(wildcard tests/support/*.c)) port/host/cli/cli_scene.c
BENCH_SRC  := $(sort $(wildcard tests/bench/*.c))
HEADERS    := $(sort $(wildcard include/ust_*.h)) include/unstamp.h

LIB        := $(BUILD)/libunstamp.a
CLI        := $(BUILD)/unstamp

.PHONY: all help test test-layers test-double test-float sanitize cross check-freestanding \
        bench golden-update run install uninstall clean fuzz test-embedded \
        test-arm test-mips test-riscv test-headers test-example readme-examples
.DEFAULT_GOAL := all

## all: the static library and (PORT=host) the command-line tool
all: $(LIB) $(if $(filter host,$(PORT)),$(CLI))

## help: list the targets
help:
	@grep -hE '^## ' $(MAKEFILE_LIST) | sed 's/^## /  /'

# ---- Core library ------------------------------------------------------------------

CORE_OBJ := $(CORE_SRC:%.c=$(BUILD)/obj/%.o)
PORT_OBJ := $(if $(filter host,$(PORT)),$(HOST_SRC:%.c=$(BUILD)/obj/%.o))

$(BUILD)/obj/%.o: %.c
	$(call say,CC,$<)
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(ALL_CFLAGS) $(if $(filter port/host/%,$<),$(HOSTED_CFLAGS)) -c $< -o $@

$(LIB): $(CORE_OBJ) $(PORT_OBJ)
	$(call say,AR,$@)
	$(Q)rm -f $@ && $(AR) rcs $@ $^

# ---- Command-line tool -------------------------------------------------------------

CLI_OBJ := $(CLI_SRC:%.c=$(BUILD)/obj/%.o)

$(CLI): $(CLI_OBJ) $(LIB)
	$(call say,LD,$@)
	$(Q)$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $(CLI_OBJ) $(LIB) $(LDLIBS)

# ---- Tests -------------------------------------------------------------------------
# Tests link a separate build of the core with fault injection and poisoning on.

TBUILD      = $(BUILD)/test$(TVARIANT)
TEST_DEFS   = -DUST_ARENA_FAULTS -DUST_ARENA_POISON $(TEST_EXTRA_DEFS)
TEST_CFLAGS = $(ALL_CFLAGS) $(TEST_DEFS) -Itests -I$(TBUILD)
TEST_CORE_OBJ = $(CORE_SRC:%.c=$(TBUILD)/obj/%.o)
TEST_PORT_OBJ = $(HOST_SRC:%.c=$(TBUILD)/obj/%.o)
TEST_OBJ      = $(TEST_T_SRC:%.c=$(TBUILD)/obj/%.o) $(TEST_SUP:%.c=$(TBUILD)/obj/%.o) \
                $(TBUILD)/obj/tests/runner.o
RUNNER        = $(TBUILD)/runner

# The list of tests is every `void test_NAME(ustt *t)` definition in tests/t_*.c.
# Always regenerated (the cmp guard keeps its time stamp when nothing changed), so a
# deleted test file never leaves a stale list behind.
.PHONY: FORCE
FORCE:
$(TBUILD)/list.h: FORCE
	@mkdir -p $(dir $@)
	$(Q){ printf '#define USTT_LIST(X) \\\n'; \
	  grep -ho '^void test_[a-z0-9_]*(ustt \*t)' $(TEST_T_SRC) | \
	  sed 's/^void test_\([a-z0-9_]*\)(ustt \*t)/    X(\1) \\/'; printf '\n'; } > $@.tmp
	$(Q)cmp -s $@.tmp $@ || mv $@.tmp $@; rm -f $@.tmp

$(TEST_T_SRC:%.c=$(TBUILD)/obj/%.o) $(TEST_SUP:%.c=$(TBUILD)/obj/%.o) $(TBUILD)/obj/tests/runner.o: $(TBUILD)/list.h

$(TBUILD)/obj/%.o: %.c
	$(call say,CC,$<)
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(TEST_CFLAGS) $(if $(filter port/host/% tests/%,$<),$(HOSTED_CFLAGS) $(TEST_HOST_DEFS)) \
	    -c $< -o $@

$(BUILD)/test/runner: $(TEST_OBJ) $(TEST_CORE_OBJ) $(TEST_PORT_OBJ)
	$(call say,LD,$@)
	$(Q)$(CC) $(TEST_CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/test-float/runner: $(TEST_OBJ) $(TEST_CORE_OBJ) $(TEST_PORT_OBJ)
	$(call say,LD,$@)
	$(Q)$(CC) $(TEST_CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# Each public header must compile on its own.
HDR_OBJ := $(HEADERS:include/%.h=$(BUILD)/hdr/%.o)
$(BUILD)/hdr/%.o: include/%.h
	@mkdir -p $(dir $@)
	$(Q)printf '#include "%s"\ntypedef int ust_hdr_nonempty;\n' $(notdir $<) > $(@:.o=.c)
	$(Q)$(CC) $(ALL_CFLAGS) -c $(@:.o=.c) -o $@
test-headers: $(HDR_OBJ)

# The core's modules depend one way (issue 18): no cycle through the symbols of src/*.o.
test-layers: $(CORE_OBJ)
	$(Q)sh tests/tools/module_layers.sh nm $(CORE_OBJ)

# The README's library example is extracted, compiled against the library and run.
EXAMPLE := $(BUILD)/readme-example
$(EXAMPLE).c: README.md
	@mkdir -p $(dir $@)
	$(Q)sed -n '/<!-- example:begin -->/,/<!-- example:end -->/p' README.md | \
	    sed '/^<!--/d;/^```/d' > $@
$(EXAMPLE): $(EXAMPLE).c $(LIB)
	$(call say,LD,$@)
	$(Q)$(CC) $(ALL_CFLAGS) $(HOSTED_CFLAGS) -o $@ $< $(LIB) $(LDLIBS)
test-example: $(EXAMPLE)
	$(Q)$(EXEC) ./$(EXAMPLE) > $(BUILD)/readme-example.out

test-double:
	$(Q)$(MAKE) --no-print-directory $(BUILD)/test/runner TVARIANT=
test-float:
	$(Q)$(MAKE) --no-print-directory $(BUILD)/test-float/runner TVARIANT=-float \
	    TEST_EXTRA_DEFS=-DUST_REAL_FLOAT

## test: build and run every test (double and float builds, CLI), headers, README example
# The four suites run at once (each is one process at a time); their lines are shown
# suite by suite when all have ended.
test: test-headers test-layers test-example test-double test-float $(if $(wildcard tests/cli/run.sh),$(CLI))
	@set +e; fail=0; p=0; n=0; \
	for suite in double float cli readme; do \
	  log=$(BUILD)/test-$$suite.log; rm -f $$log $$log.rc; \
	  case $$suite in \
	    double) { $(EXEC) $(BUILD)/test/runner $(T) > $$log 2>&1; echo $$? > $$log.rc; } & ;; \
	    float) { $(EXEC) $(BUILD)/test-float/runner $(T) > $$log 2>&1; echo $$? > $$log.rc; } & ;; \
	    cli) if [ -f tests/cli/run.sh ] && [ -z "$(EXEC)" ] && [ -z "$(T)" ]; then \
	           { UNSTAMP=$(CLI) sh tests/cli/run.sh > $$log 2>&1; echo $$? > $$log.rc; } & fi ;; \
	    readme) if [ -z "$(EXEC)" ] && [ -z "$(T)" ]; then \
	           { UNSTAMP=$(CLI) sh tests/readme/examples.sh --check > $$log 2>&1; \
	             echo $$? > $$log.rc; } & fi ;; \
	  esac; \
	done; wait; \
	for suite in double float cli readme; do \
	  log=$(BUILD)/test-$$suite.log; [ -f $$log.rc ] || continue; rc=$$(cat $$log.rc); \
	  grep -v '^[a-z]*:\{0,1\} *[0-9]* passed, [0-9]* failed$$' $$log | sed "s/^/$$suite: /"; \
	  last=$$(grep '[0-9]* passed, [0-9]* failed$$' $$log | tail -n1); \
	  echo "$$suite: $$(echo "$$last" | sed 's/^[a-z]*: *//')"; \
	  sp=$$(echo "$$last" | sed 's/^[a-z]*: *//' | awk '{print $$1+0}'); \
	  sn=$$(echo "$$last" | sed 's/^[a-z]*: *//' | awk '{print $$3+0}'); \
	  if [ $$rc -ne 0 ] && [ $$sn -eq 0 ]; then sn=1; fi; \
	  p=$$((p + sp)); n=$$((n + sn)); \
	done; \
	echo "$$p passed, $$n failed"; \
	[ $$n -eq 0 ]

## readme-examples: rewrite the README's example outputs from the current build
readme-examples: $(CLI)
	$(Q)UNSTAMP=$(CLI) sh tests/readme/examples.sh --update

## sanitize: the whole suite under AddressSanitizer and UndefinedBehaviorSanitizer
sanitize:
	$(Q)$(MAKE) --no-print-directory test BUILD=build/san OPT=-O1 \
	    EXTRA_CFLAGS='-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -DUST_ARENA_ASAN' \
	    LDFLAGS='-fsanitize=address,undefined'

## golden-update: regenerate fixtures/golden (reference host only; T=substring)
golden-update:
	@if [ -n "$(CROSS)" ]; then echo "golden-update runs only on the reference host"; exit 2; fi
	$(Q)$(MAKE) --no-print-directory test-double
	$(BUILD)/test/runner --update-golden golden$(T)

# ---- Cross builds and the freestanding check --------------------------------------

ARM_FLAGS   := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
RISCV_FLAGS := -march=rv64gc -mabi=lp64d -mcmodel=medany -nostdlib -fno-math-errno -DUST_HAVE_STRING_H=0
FREESTANDING := -ffreestanding -fno-builtin

## cross: the core as a static library for Cortex-M4F and bare RISC-V, symbol-checked
cross:
	$(Q)command -v arm-none-eabi-gcc >/dev/null || { echo "missing cross compiler arm-none-eabi-gcc"; exit 1; }
	$(Q)command -v riscv64-unknown-elf-gcc >/dev/null || { echo "missing cross compiler riscv64-unknown-elf-gcc"; exit 1; }
	$(Q)$(MAKE) --no-print-directory check-freestanding CROSS=arm-none-eabi- PORT=baremetal \
	    OPT=-Os CPU_FLAGS='$(ARM_FLAGS)' EXTRA_CFLAGS='$(FREESTANDING)'
	$(Q)$(MAKE) --no-print-directory check-freestanding CROSS=riscv64-unknown-elf- \
	    PORT=baremetal OPT=-O2 CPU_FLAGS='$(RISCV_FLAGS)' EXTRA_CFLAGS='$(FREESTANDING)'

# Allowed undefined symbols of the core: the mem* functions, the port, and the
# compiler runtime helpers of each target (ARM EABI and soft-float routines).
ALLOWED_UNDEF := ^(memcpy|memmove|memset|memcmp|ust_port_[a-z0-9_]+|__aeabi_[a-z0-9_]+|__[a-z]+[sdt]f[0-9]|__[a-z]+[sd]i[0-9]|__extend[a-z0-9]+|__trunc[a-z0-9]+|__float[a-z0-9]+|__fix[a-z0-9]+|__(u)?(div|mod)[sd]i3|__clz[sd]i2|__popcount[sd]i2)$$

## check-freestanding: core library symbols checked against the allowlist (CROSS=...)
check-freestanding: $(LIB)
	@$(NM) $(LIB) | awk 'NF==3 && $$2 !~ /^[Uw]$$/ {print $$3}' | LC_ALL=C sort -u > $(BUILD)/defined.txt; \
	undef=$$($(NM) -u $(LIB) | awk 'NF==2{print $$2} NF==1 && !/:$$/{print $$1}' | \
	    LC_ALL=C sort -u | LC_ALL=C comm -23 - $(BUILD)/defined.txt | grep -Ev '$(ALLOWED_UNDEF)'); \
	if [ -n "$$undef" ]; then echo "core references forbidden symbols:"; echo "$$undef"; exit 1; fi
	@data=$$($(NM) $(LIB) | awk '$$2 ~ /^[DdBbCG]$$/ {print $$3}' | sort -u); \
	if [ -n "$$data" ]; then echo "core has writable global state:"; echo "$$data"; exit 1; fi
	@echo "$(CC): core is freestanding (undefined symbols allowed, no .data/.bss)"
	@$(SIZE) -t $(LIB) | tail -n1 | awk '{printf "  size: text %s data %s bss %s bytes\n", $$1, $$2, $$3}'

# ---- Main job ----------------------------------------------------------------------

EXAMPLE_PART ?= fixtures/iges/dome_panel.igs

## run: the main job on the bundled example part, results under out/
run: $(CLI)
	$(CLI) report $(EXAMPLE_PART) --out out

## bench: speed and memory benchmarks (not part of test)
bench:
	$(Q)$(MAKE) --no-print-directory BUILD=build/bench OPT='-O2 -DNDEBUG' build/bench/bench
	build/bench/bench

BENCH_OBJ = $(BENCH_SRC:%.c=$(BUILD)/obj/%.o)
$(BUILD)/bench-list.h: $(BENCH_SRC)
	@mkdir -p $(dir $@)
	$(Q){ printf '#define USTB_LIST(X) \\\n'; \
	  grep -ho '^void bench_[a-z0-9_]*(ustb \*b)' $(BENCH_SRC) | \
	  sed 's/^void bench_\([a-z0-9_]*\)(ustb \*b)/    X(\1) \\/'; printf '\n'; } > $@
$(BUILD)/obj/tests/bench/%.o: tests/bench/%.c $(BUILD)/bench-list.h
	$(call say,CC,$<)
	@mkdir -p $(dir $@)
	$(Q)$(CC) $(ALL_CFLAGS) $(HOSTED_CFLAGS) -Itests -Itests/bench -I$(BUILD) \
	    '-DUSTB_FLAGS="$(STD) $(FP) $(OPT) $(CPU_FLAGS)"' -c $< -o $@
$(BUILD)/bench: $(BENCH_OBJ) $(LIB)
	$(Q)$(CC) $(ALL_CFLAGS) -o $@ $(BENCH_OBJ) $(LIB) $(LDLIBS)

# ---- Install -----------------------------------------------------------------------

## install: library, headers, CLI, man page and pkg-config file (PREFIX, DESTDIR)
install: $(LIB) $(CLI)
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/unstamp \
	    $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 644 $(LIB) $(DESTDIR)$(PREFIX)/lib/libunstamp.a
	install -m 644 $(HEADERS) $(DESTDIR)$(PREFIX)/include/unstamp/
	install -m 755 $(CLI) $(DESTDIR)$(PREFIX)/bin/unstamp
	install -m 644 doc/unstamp.1 $(DESTDIR)$(PREFIX)/share/man/man1/unstamp.1
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@VERSION@|$(shell sed -n 's/.*UST_VERSION_STRING "\(.*\)"/\1/p' include/ust_base.h)|g' \
	    doc/unstamp.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/unstamp.pc

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/lib/libunstamp.a $(DESTDIR)$(PREFIX)/bin/unstamp \
	    $(DESTDIR)$(PREFIX)/share/man/man1/unstamp.1 $(DESTDIR)$(PREFIX)/lib/pkgconfig/unstamp.pc
	rm -rf $(DESTDIR)$(PREFIX)/include/unstamp

## clean: remove build/ and out/
clean:
	rm -rf build out

# Module fragments: extra targets (fuzz, fixture generator, embedded runs) live in mk/.
include $(sort $(wildcard mk/*.mk))

-include $(shell find build -name '*.d' 2>/dev/null)
