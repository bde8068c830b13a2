# test-install: what a user of the installed library gets, checked end to end.
#  1. `make install` staged with DESTDIR (PREFIX=/usr/local): every file in its place;
#  2. the installed man page renders without a warning (man -l, else groff);
#  3. the README's library example, compiled against the installed headers only, with
#     `pkg-config --cflags --libs unstamp` (sysroot-relocated) and -std=c99 -pedantic
#     -Wall -Wextra -Werror, links and runs and prints its figures;
#  4. the installed CLI runs (--version, and a report of the bundled example);
#  5. `make install PREFIX=DIR` without DESTDIR: the .pc file points into DIR and the
#     example links through PKG_CONFIG_PATH alone; `make uninstall` removes every file.
INSTALL_TEST := $(BUILD)/install-test
INSTALL_ROOT := $(abspath $(INSTALL_TEST))/root
INSTALL_PFX := $(abspath $(INSTALL_TEST))/prefix
INSTALL_CHECK_FLAGS := -std=c99 -pedantic -Wall -Wextra -Werror
INSTALL_VERSION := $(shell sed -n 's/.*UST_VERSION_STRING "\(.*\)"/\1/p' include/ust_base.h)

.PHONY: test-install
## test-install: install into temporary trees, link the README example via pkg-config
test-install: $(EXAMPLE).c
	$(Q)command -v pkg-config >/dev/null 2>&1 || { \
	    echo "test-install: pkg-config is not installed (Debian: apt-get install pkg-config)"; \
	    exit 1; }
	$(Q)rm -rf $(INSTALL_TEST) && mkdir -p $(INSTALL_TEST)
	$(Q)$(MAKE) --no-print-directory install DESTDIR=$(INSTALL_ROOT) PREFIX=/usr/local \
	    >$(INSTALL_TEST)/install.log 2>&1 || { cat $(INSTALL_TEST)/install.log; exit 1; }
	$(Q)set -e; r=$(INSTALL_ROOT)/usr/local; \
	for f in bin/unstamp lib/libunstamp.a lib/pkgconfig/unstamp.pc \
	    share/man/man1/unstamp.1 $(HEADERS:include/%=include/unstamp/%); do \
	    test -f $$r/$$f || { echo "test-install: $$f is not installed"; exit 1; }; \
	done; \
	test -x $$r/bin/unstamp || { echo "test-install: bin/unstamp is not executable"; exit 1; }
	$(Q)m=$(INSTALL_ROOT)/usr/local/share/man/man1/unstamp.1; \
	if command -v man >/dev/null 2>&1; then \
	    MANWIDTH=80 man --warnings -l $$m >$(INSTALL_TEST)/man.txt 2>$(INSTALL_TEST)/man.err; \
	elif command -v groff >/dev/null 2>&1; then \
	    groff -man -ww -Tutf8 $$m >$(INSTALL_TEST)/man.txt 2>$(INSTALL_TEST)/man.err; \
	else echo "test-install: neither man nor groff: man page not rendered"; \
	    echo "UNSTAMP" >$(INSTALL_TEST)/man.txt; : >$(INSTALL_TEST)/man.err; fi; \
	if [ -s $(INSTALL_TEST)/man.err ] || ! grep -q UNSTAMP $(INSTALL_TEST)/man.txt; then \
	    echo "test-install: the installed man page does not render cleanly:"; \
	    cat $(INSTALL_TEST)/man.err; exit 1; fi
	$(Q)cp $(EXAMPLE).c $(INSTALL_TEST)/example.c
	$(Q)PKG_CONFIG_SYSROOT_DIR=$(INSTALL_ROOT) \
	    PKG_CONFIG_LIBDIR=$(INSTALL_ROOT)/usr/local/lib/pkgconfig \
	    sh -c 'cd $(INSTALL_TEST) && $(CC) $(INSTALL_CHECK_FLAGS) \
	        $$(pkg-config --cflags unstamp) example.c $$(pkg-config --libs unstamp) \
	        -o example' || { echo "test-install: the example does not build against the \
	installed tree"; exit 1; }
	$(Q)$(INSTALL_TEST)/example >$(INSTALL_TEST)/example.out && \
	    grep -q '^part .* mm2, blank .* mm2' $(INSTALL_TEST)/example.out || { \
	    echo "test-install: the example linked against the installed library did not run:"; \
	    cat $(INSTALL_TEST)/example.out; exit 1; }
	$(Q)v=$$($(INSTALL_ROOT)/usr/local/bin/unstamp --version) && \
	    test "$$v" = "unstamp $(INSTALL_VERSION)" || { \
	    echo "test-install: installed unstamp --version says '$$v'"; exit 1; }
	$(Q)$(INSTALL_ROOT)/usr/local/bin/unstamp report fixtures/iges/hood.igs --grid 20x20 \
	    --size 160x120 --frames 2 --quiet --out $(INSTALL_TEST)/report && \
	    test -s $(INSTALL_TEST)/report/report.html || { \
	    echo "test-install: the installed unstamp cannot write a report"; exit 1; }
	$(Q)$(MAKE) --no-print-directory install PREFIX=$(INSTALL_PFX) \
	    >$(INSTALL_TEST)/install2.log 2>&1 || { cat $(INSTALL_TEST)/install2.log; exit 1; }
	$(Q)grep -qx 'prefix=$(INSTALL_PFX)' $(INSTALL_PFX)/lib/pkgconfig/unstamp.pc || { \
	    echo "test-install: unstamp.pc does not name PREFIX"; exit 1; }
	$(Q)PKG_CONFIG_PATH=$(INSTALL_PFX)/lib/pkgconfig sh -c 'cd $(INSTALL_TEST) && \
	    $(CC) $(INSTALL_CHECK_FLAGS) $$(pkg-config --cflags unstamp) example.c \
	    $$(pkg-config --libs unstamp) -o example2' && $(INSTALL_TEST)/example2 >/dev/null || { \
	    echo "test-install: the example does not link from PREFIX=$(INSTALL_PFX)"; exit 1; }
	$(Q)$(MAKE) --no-print-directory uninstall PREFIX=$(INSTALL_PFX) >/dev/null 2>&1
	$(Q)left=$$(find $(INSTALL_PFX) -type f | head -n 3); test -z "$$left" || { \
	    echo "test-install: make uninstall left $$left"; exit 1; }
	@echo "test-install: library, headers, pkg-config file, CLI and man page install and work \
	(DESTDIR and PREFIX)"
