# Makefile: build, dependencies, tests and the main job of gearrig.
#
#   make            libgearrig.a and ./gearrig (dependencies are probed first)
#   make deps       install the Debian packages of mk/deps.txt (root with apt-get)
#   make check      install missing dependencies, build, run every test; non-zero on failure
#   make asan       the same tests under AddressSanitizer and UndefinedBehaviorSanitizer
#   make check-stress  two make check at once beside a busy loop per CPU, STRESS_RUNS times
#                   (default 10) in a row, with a summary; non-zero when any run failed
#   make report     the main job: geometry of both designs, then reports/cl100/ (simulation
#                   against test for the four CL-100 setups, with the paper's claims)
#   make claims     the report, then the claims' verdicts; non-zero when one changes
#   make bench      the timing figures each issue names
#   make fuzz       the libFuzzer targets of tests/fuzz/ (clang), FUZZ_SECONDS each (default 60)
#   make rigdata    the CL-100 stand-in recordings in rigdata/ (simulation + measurement chain)
#   make install    ./gearrig into $(PREFIX)/bin
# WERROR=1 turns warnings into errors (CI does this).

VERSION  := 0.1.0
CC       ?= cc
BUILD    ?= build
PREFIX   ?= /usr/local
CFLAGS   ?= -O2 -g
WARN     := -Wall -Wextra -Wshadow -Wstrict-prototypes -Wmissing-prototypes \
            -Wcast-qual -Wwrite-strings
ifeq ($(WERROR),1)
WARN     += -Werror
endif
ifeq ($(SAN),1)
CFLAGS   := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
LDFLAGS  += -fsanitize=address,undefined
endif
GR_CPPFLAGS := -Iinclude -D_POSIX_C_SOURCE=200809L -DGR_VERSION='"$(VERSION)"'
GR_CFLAGS   := -std=c11 $(WARN) -MMD -MP
# OpenMP (gcc) for the parallel sweeps of src/solve/sweep.c: compiled and linked in.
GR_CFLAGS   += -fopenmp
LDFLAGS     += -fopenmp
# MPI=1: sweeps split their chains over MPI ranks (libopenmpi-dev; run under mpirun). Its
# objects, library and program go to build/mpi, apart from the plain build.
ifeq ($(MPI),1)
CC          := mpicc
BUILD       := build/mpi
GR_CPPFLAGS += -DGR_MPI
endif

# Link flags come from the one dependency list, so the list and the link cannot drift apart.
DEPS_LIST := mk/deps.txt
LIBS      := $(shell awk '!/^[ \t]*\#/ && NF && $$2 == "build" { for (i = 4; i <= NF; i++) \
                 if ($$i != "-") printf "%s ", $$i }' $(DEPS_LIST)) -lm
TEST_LIBS := $(shell awk '!/^[ \t]*\#/ && NF && $$2 == "test" { for (i = 4; i <= NF; i++) \
                 if ($$i != "-") printf "%s ", $$i }' $(DEPS_LIST))

LIB_SRC  := $(sort $(wildcard src/base/*.c src/model/*.c src/solve/*.c src/signal/*.c src/report/*.c))
CLI_SRC  := $(sort $(wildcard src/cli/*.c))
TEST_SRC := $(sort $(wildcard tests/test_*.c))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
CLI_OBJ  := $(CLI_SRC:%.c=$(BUILD)/%.o)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
DEPS_OK  := $(BUILD)/deps.ok

ifneq ($(filter 1,$(SAN) $(MPI)),)
PROG     := $(BUILD)/gearrig
LIBA     := $(BUILD)/libgearrig.a
else
PROG     := gearrig
LIBA     := libgearrig.a
endif

.PHONY: all deps check asan test-run report claims bench install clean rigdata fuzz \
        check-stress tests
# Keep the test objects: they are intermediates of a chained rule, which make would delete.
.SECONDARY: $(TEST_BIN:=.o)
all: $(LIBA) $(PROG)

# The probe runs once per build folder and again whenever the list changes.
$(DEPS_OK): $(DEPS_LIST) mk/check-deps.sh
	@mkdir -p $(@D)
	@sh mk/check-deps.sh $(CC)
	@touch $@

deps:
	@GR_DEPS_ROLES='build test fuzz' sh mk/check-deps.sh --install $(CC)

$(BUILD)/%.o: %.c | $(DEPS_OK)
	@mkdir -p $(@D)
	$(CC) $(GR_CPPFLAGS) $(CPPFLAGS) $(GR_CFLAGS) $(CFLAGS) -c $< -o $@

$(LIBA): $(LIB_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(PROG): $(CLI_OBJ) $(LIBA)
	$(CC) $(LDFLAGS) $(CLI_OBJ) $(LIBA) $(LIBS) -o $@

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(LIBA)
	$(CC) $(LDFLAGS) $< $(LIBA) $(TEST_LIBS) $(LIBS) -o $@

# Tests run from the repository root so that configs/ and tests/data/ resolve;
# GEARRIG names the program under test for the end-to-end tests.
test-run: $(LIBA) $(PROG) $(TEST_BIN)
	@GEARRIG=$(PROG) sh mk/run-tests.sh $(TEST_BIN)

check:
	@sh mk/check-deps.sh --install $(CC)
	@$(MAKE) --no-print-directory test-run

# The test programs alone (built, not run).
tests: $(TEST_BIN)

STRESS_RUNS ?= 10
check-stress:
	@STRESS_RUNS=$(STRESS_RUNS) BUILD=$(BUILD) MAKE='$(MAKE)' sh mk/check-stress.sh

asan:
	@sh mk/check-deps.sh --install $(CC)
	@ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 UBSAN_OPTIONS=print_stacktrace=1 \
	    LSAN_OPTIONS=suppressions=$(CURDIR)/mk/lsan.supp:print_suppressions=0 \
	    $(MAKE) --no-print-directory SAN=1 BUILD=$(BUILD)/asan test-run

report:
	@sh mk/check-deps.sh --install $(CC)
	@$(MAKE) --no-print-directory all
	./gearrig geometry configs/gmbp.ini configs/osg.ini
	./gearrig report configs/cl100.ini

# The paper's claims judged on the report's numbers; exit 1 when a verdict changes.
claims: report
	./gearrig claims configs/claims.ini

# The CL-100 stand-ins in rigdata/ (docs/rigdata.md); measured recordings there are kept.
rigdata: all
	@sh mk/rigdata.sh

bench: all
	@sh mk/bench.sh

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

install: $(PROG)
	install -d $(DESTDIR)$(PREFIX)/bin
	install -m 755 $(PROG) $(DESTDIR)$(PREFIX)/bin/gearrig

clean:
	rm -rf $(BUILD) libgearrig.a gearrig

-include $(LIB_OBJ:.o=.d) $(CLI_OBJ:.o=.d) $(TEST_BIN:=.d)
