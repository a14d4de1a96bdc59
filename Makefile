# Makefile: build, dependencies, tests, installation and the main job of gearrig.
#
#   make            libgearrig.a and ./gearrig (dependencies are probed first)
#   make deps       install the Debian packages of mk/deps.txt (root with apt-get)
#   make check      install missing dependencies, build, run every test; non-zero on failure
#                   (tests/test_install.c installs into a temporary prefix on the way)
#   make asan       the same tests under AddressSanitizer and UndefinedBehaviorSanitizer
#   make check-stress  two make check at once beside a busy loop per CPU, STRESS_RUNS times
#                   (default 10) in a row, with a summary; non-zero when any run failed
#   make report     the main job: geometry of both designs, then reports/cl100/ (simulation
#                   against test for the four CL-100 setups, with the paper's claims) and
#                   its report.pdf (mk/report-pdf.sh: headless Chromium; skipped without it),
#                   then the page's weight and height (mk/report-measure.sh)
#   make claims     the report, then the claims' verdicts; non-zero when one changes
#   make bench      the timing figures each issue names
#   make mpi-check  the MPI build's sweep and map under mpirun -np 2 against the OpenMP tables
#   make fuzz       the libFuzzer targets of tests/fuzz/ (clang), FUZZ_SECONDS each (default 60)
#   make rigdata    the CL-100 stand-in recordings in rigdata/ (simulation + measurement chain)
#   make install    PREFIX (default /usr/local), DESTDIR put before every path: bin/gearrig,
#                   lib/libgearrig.a, include/gearrig/*.h, lib/pkgconfig/gearrig.pc,
#                   share/man/man1/gearrig.1, share/bash-completion/completions/gearrig,
#                   share/gearrig/{configs,rigdata,examples}, and the list of what it wrote,
#                   share/gearrig/installed-files (mk/install.sh); BINDIR, LIBDIR, ... override
#   make uninstall  remove exactly the files that list names (same PREFIX and DESTDIR)
#   make format     clang-format -i over src, include, tests and examples
#   make format-check  the same as a dry run: non-zero when a file differs from .clang-format
#   make same-bytes REV=R  every command's outputs of revision R against the current tree's,
#                   byte for byte (mk/same-bytes.sh): for moves that must change no output
# WERROR=1 turns warnings into errors (CI does this).
#
# The program built here reads its default inputs from the source tree (its compiled-in
# data dir, src/base/datadir.c); `make install` links a copy of its own in
# $(BUILD)/install whose data dir is $(PKGDATADIR), rebuilt when a location changes.

VERSION  := 0.1.0
CC       ?= cc
BUILD    ?= build
CFLAGS   ?= -O2 -g
# Where `make install` puts things (GNU's names, upper case).
PREFIX       ?= /usr/local
BINDIR       ?= $(PREFIX)/bin
LIBDIR       ?= $(PREFIX)/lib
INCLUDEDIR   ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig
MANDIR       ?= $(PREFIX)/share/man
BASHCOMPDIR  ?= $(PREFIX)/share/bash-completion/completions
PKGDATADIR   ?= $(PREFIX)/share/gearrig
WARN     := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
            -Wcast-qual -Wwrite-strings
ifeq ($(WERROR),1)
WARN     += -Werror
endif
GR_CPPFLAGS := -Iinclude -D_POSIX_C_SOURCE=200809L -DGR_VERSION='"$(VERSION)"'
GR_CFLAGS   := -std=c11 $(WARN) -MMD -MP
# OpenMP (gcc) for the parallel sweeps of src/solve/sweep.c: compiled and linked in.
GR_CFLAGS   += -fopenmp
GR_LDFLAGS  := -fopenmp
ifeq ($(SAN),1)
CFLAGS      := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
GR_LDFLAGS  += -fsanitize=address,undefined
endif
# MPI=1: sweeps split their chains over MPI ranks (libopenmpi-dev; run under mpirun). Its
# objects, library and program go to build/mpi, apart from the plain build.
ifeq ($(MPI),1)
CC          := mpicc
BUILD       := build/mpi
GR_CPPFLAGS += -DGR_MPI
endif

# Compile and link flags come from the one dependency list, so the list and the build cannot
# drift apart: pkg-config's for the libraries listed as pc:MODULE, the flags written in the
# list for the others (SUNDIALS, which has no .pc in Debian 12). pkg-config's complaints are
# silenced here: the dependency probe that runs before any compile names the missing package.
DEPS_LIST := mk/deps.txt
deps_libs  = $(shell awk -v role=$(1) '!/^[ \t]*\#/ && NF && $$2 == role { \
                 for (i = 4; i <= NF; i++) if ($$i != "-") printf "%s ", $$i }' $(DEPS_LIST))
BUILD_DEPS := $(call deps_libs,build)
TEST_DEPS  := $(call deps_libs,test)
PC_BUILD   := $(patsubst pc:%,%,$(filter pc:%,$(BUILD_DEPS)))
PC_TEST    := $(patsubst pc:%,%,$(filter pc:%,$(TEST_DEPS)))
GR_CPPFLAGS += $(shell pkg-config --cflags $(PC_BUILD) $(PC_TEST) 2>/dev/null)
# What a link with libgearrig.a needs besides the pkg-config modules (gearrig.pc's Libs.private).
LIBS_PRIVATE := $(filter-out pc:%,$(BUILD_DEPS)) -lm $(GR_LDFLAGS)
LIBS      := $(shell pkg-config --libs $(PC_BUILD) 2>/dev/null) $(filter-out pc:%,$(BUILD_DEPS)) -lm
TEST_LIBS := $(shell pkg-config --libs $(PC_TEST) 2>/dev/null) $(filter-out pc:%,$(TEST_DEPS))

LIB_SRC  := $(sort $(wildcard src/base/*.c src/model/*.c src/solve/*.c src/signal/*.c \
                src/vsensor/*.c src/report/*.c))
CLI_SRC  := $(sort $(wildcard src/cli/*.c))
TEST_SRC := $(sort $(wildcard tests/test_*.c))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
DEPS_OK  := $(BUILD)/deps.ok
DEPS_INSTALL_OK := $(BUILD)/deps-install.ok
INST     ?= $(BUILD)/install
INST_FILES := $(addprefix $(INST)/,gearrig libgearrig.a gearrig.pc gearrig.1 gearrig.bash)

ifneq ($(filter 1,$(SAN) $(MPI)),)
PROG     := $(BUILD)/gearrig
LIBA     := $(BUILD)/libgearrig.a
else
PROG     := gearrig
LIBA     := libgearrig.a
endif

.PHONY: all deps check asan test-run report claims bench install uninstall clean rigdata fuzz \
        format format-check FORCE check-stress tests same-bytes
# Keep the test objects: they are intermediates of a chained rule, which make would delete.
.SECONDARY: $(TEST_BIN:=.o)
all: $(LIBA) $(PROG)

# The probe runs once per build folder and again whenever the list changes.
$(DEPS_OK): $(DEPS_LIST) mk/check-deps.sh
	@mkdir -p $(@D)
	@sh mk/check-deps.sh $(CC)
	@touch $@

# The tools of `make install` (help2man) are probed when it first needs them.
$(DEPS_INSTALL_OK): $(DEPS_LIST) mk/check-deps.sh
	@mkdir -p $(@D)
	@GR_DEPS_ROLES=install sh mk/check-deps.sh $(CC)
	@touch $@

deps:
	@GR_DEPS_ROLES='build test install format fuzz bench mpi browser' sh mk/check-deps.sh --install $(CC)

$(BUILD)/%.o: %.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(GR_CPPFLAGS) $(CPPFLAGS) $(GR_CFLAGS) $(CFLAGS) -c $< -o $@

# The data dir compiled in (include/gearrig/datadir.h): this build reads the source tree.
$(BUILD)/src/base/datadir.o: GR_CPPFLAGS += -DGR_DATADIR='"$(CURDIR)"'

$(LIBA): $(LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(PROG): $(CLI_OBJ) $(LIBA)
	$(CC) $(GR_LDFLAGS) $(LDFLAGS) $(CLI_OBJ) $(LIBA) $(LIBS) -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(LIBA)
	$(CC) $(GR_LDFLAGS) $(LDFLAGS) $< $(LIBA) $(TEST_LIBS) $(LIBS) -o $@

# Tests run from the repository root so that configs/ and tests/data/ resolve;
# GEARRIG names the program under test for the end-to-end tests, GEARRIG_MAKE_VARS what
# tests/test_install.c passes to its `make install` so that it installs the build under test.
test-run: $(LIBA) $(PROG) $(TEST_BIN)
	@GEARRIG=$(PROG) GEARRIG_MAKE_VARS='BUILD=$(BUILD) SAN=$(SAN) CC=$(CC) WERROR=$(WERROR)' \
	    sh mk/run-tests.sh $(TEST_BIN)

# The browser (mk/deps.txt) is installed where it can be; without it its test is skipped.
check:
	@GR_DEPS_ROLES='build test install' sh mk/check-deps.sh --install $(CC)
	@GR_DEPS_ROLES=browser sh mk/check-deps.sh --install $(CC) >/dev/null 2>&1 \
	    || echo "gearrig: no chromium: the browser test of the report is skipped" >&2
	@$(MAKE) --no-print-directory test-run

# The test programs alone (built, not run).
tests: $(TEST_BIN)

STRESS_RUNS ?= 10
check-stress:
	@STRESS_RUNS=$(STRESS_RUNS) BUILD=$(BUILD) MAKE='$(MAKE)' sh mk/check-stress.sh

asan:
	@GR_DEPS_ROLES='build test install' sh mk/check-deps.sh --install $(CC)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	    LSAN_OPTIONS=suppressions=$(CURDIR)/mk/lsan.supp:print_suppressions=0 \
	    $(MAKE) --no-print-directory SAN=1 BUILD=$(BUILD)/asan test-run

report:
	@sh mk/check-deps.sh --install $(CC)
	@$(MAKE) --no-print-directory all
	./gearrig geometry configs/gmbp.ini configs/osg.ini
	./gearrig report configs/cl100.ini
	@sh mk/report-pdf.sh reports/cl100
	@sh mk/report-measure.sh reports/cl100

# The paper's claims judged on the report's numbers; exit 1 when a verdict changes.
claims: report
	./gearrig claims configs/claims.ini

# The CL-100 stand-ins in rigdata/ (docs/rigdata.md); measured recordings there are kept.
rigdata: all $(BUILD)/runup
	@sh mk/rigdata.sh
	@$(BUILD)/runup rigdata

# The run-up stand-in's generator (mk/runup.c: a closed form, docs/rigdata.md).
$(BUILD)/runup: mk/runup.c $(LIBA)
	@mkdir -p $(@D)
	$(CC) $(GR_CPPFLAGS) $(CPPFLAGS) $(GR_CFLAGS) $(CFLAGS) $< $(GR_LDFLAGS) $(LDFLAGS) $(LIBA) $(LIBS) -o $@

# The MPI path: the MPI build's sweep and map under `mpirun -np 2` against the OpenMP tables.
mpi-check: all
	@GR_DEPS_ROLES='build mpi' sh mk/check-deps.sh --install mpicc
	@$(MAKE) --no-print-directory MPI=1
	@sh mk/mpi-check.sh

bench: all
	@GR_DEPS_ROLES='build bench' sh mk/check-deps.sh --install $(CC)
	@! command -v mpicc >/dev/null || $(MAKE) --no-print-directory MPI=1 >/dev/null
	@LIBS='$(LIBS)' sh mk/bench.sh

same-bytes:
	@test -n "$(REV)" || { echo 'usage: make same-bytes REV=<git revision>' >&2; exit 2; }
	@sh mk/same-bytes.sh $(REV)

# The parsers fuzzed (tests/fuzz/README.md): the library built again with clang's coverage and
# sanitizers in $(BUILD)/fuzz, then each target run FUZZ_SECONDS from its seed corpus.
FUZZ_SECONDS ?= 60
FUZZ_CC      ?= clang
fuzz:
	@GR_DEPS_ROLES='build fuzz' sh mk/check-deps.sh --install $(CC)
	@$(MAKE) --no-print-directory SAN=1 CC=$(FUZZ_CC) BUILD=$(BUILD)/fuzz \
	    CFLAGS='-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
	    -fno-sanitize-recover=all' $(BUILD)/fuzz/libgearrig.a
	@FUZZ_CC=$(FUZZ_CC) FUZZ_SECONDS=$(FUZZ_SECONDS) BUILD=$(BUILD)/fuzz LIBS='$(LIBS)' \
	    sh mk/fuzz.sh

# What install copies, built in $(INST) for the locations given: a second datadir.o that
# names $(PKGDATADIR), the library and program linked with it, and the files made from the
# program's help. $(INST)/paths holds the locations and changes only when they do.
$(INST)/paths: FORCE
	@mkdir -p $(@D)
	@printf '%s\n' '$(PREFIX)' '$(LIBDIR)' '$(INCLUDEDIR)' '$(PKGDATADIR)' >$@.new
	@if cmp -s $@.new $@; then rm -f $@.new; else mv $@.new $@; fi

$(INST)/datadir.o: src/base/datadir.c $(INST)/paths | $(DEPS_OK)
	$(CC) $(GR_CPPFLAGS) -DGR_DATADIR='"$(PKGDATADIR)"' $(CPPFLAGS) $(GR_CFLAGS) $(CFLAGS) \
	    -c $< -o $@

$(INST)/libgearrig.a: $(filter-out $(BUILD)/src/base/datadir.o,$(LIB_OBJ)) $(INST)/datadir.o
	@rm -f $@
	$(AR) rcs $@ $^

$(INST)/gearrig: $(CLI_OBJ) $(INST)/libgearrig.a
	$(CC) $(GR_LDFLAGS) $(LDFLAGS) $(CLI_OBJ) $(INST)/libgearrig.a $(LIBS) -o $@

$(INST)/gearrig.1: $(INST)/gearrig mk/man.sh mk/gearrig.h2m | $(DEPS_INSTALL_OK)
	sh mk/man.sh $(INST)/gearrig '$(PKGDATADIR)' $@

$(INST)/gearrig.bash: $(INST)/gearrig mk/completion.sh
	sh mk/completion.sh $(INST)/gearrig >$@.new && mv $@.new $@

# libgearrig is static: a program linked with it needs its dependencies, which
# `pkg-config --static` gives from Requires.private (the pkg-config modules) and
# Libs.private (SUNDIALS, libm, OpenMP; the sanitizers for a SAN=1 build).
pc_path = $(patsubst $(PREFIX)/%,$${prefix}/%,$(1))
$(INST)/gearrig.pc: $(INST)/paths $(DEPS_LIST) Makefile
	@printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$(call pc_path,$(LIBDIR))' \
	    'includedir=$(call pc_path,$(INCLUDEDIR))' 'pkgdatadir=$(call pc_path,$(PKGDATADIR))' '' \
	    'Name: gearrig' \
	    'Description: spur gear pair vibration on a test rig: simulation, recordings, comparison' \
	    'Version: $(VERSION)' 'Requires.private: $(PC_BUILD)' \
	    'Libs: -L$${libdir} -lgearrig' 'Libs.private: $(LIBS_PRIVATE)' \
	    'Cflags: -I$${includedir}' >$@

INSTALL_ENV = DESTDIR='$(DESTDIR)' BINDIR='$(BINDIR)' LIBDIR='$(LIBDIR)' \
    INCLUDEDIR='$(INCLUDEDIR)' PKGCONFIGDIR='$(PKGCONFIGDIR)' MANDIR='$(MANDIR)' \
    BASHCOMPDIR='$(BASHCOMPDIR)' PKGDATADIR='$(PKGDATADIR)' INST='$(INST)'

install: $(INST_FILES)
	@$(INSTALL_ENV) sh mk/install.sh install

uninstall:
	@$(INSTALL_ENV) sh mk/install.sh uninstall

# The house style (.clang-format, ../shared/STYLE.md). format rewrites the files in place;
# format-check changes nothing and fails on the first file that differs.
FORMAT_SRC = $(sort $(wildcard src/*/*.[ch] include/gearrig/*.h tests/*.[ch] tests/fuzz/*.c \
                               examples/*.c))
format: | $(BUILD)/deps-format.ok
	clang-format -i $(FORMAT_SRC)

format-check: | $(BUILD)/deps-format.ok
	clang-format --dry-run -Werror $(FORMAT_SRC)

$(BUILD)/deps-format.ok: $(DEPS_LIST) mk/check-deps.sh
	@mkdir -p $(@D)
	@GR_DEPS_ROLES=format sh mk/check-deps.sh $(CC)
	@touch $@

clean:
	rm -rf $(BUILD) libgearrig.a gearrig

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_BIN:=.d) $(INST)/datadir.d
