# rbsreport — plain, variable-driven Makefile.
#   make            build build/rbsreport and build/librbs.a
#   make test       build and run every test (cmocka unit tests + end-to-end CLI tests)
#   make report     build and run the main job on the shipped default variant
#   make bench      performance figures (never asserted in unit tests)
#   make SANITIZE=address,undefined test    sanitizer build (objects go to build/san/)
#   make WERROR=1   warnings are errors (CI)
# Missing Debian packages are installed with apt-get when run as root (see build/config.mk).

CC       ?= cc
PREFIX   ?= /usr/local
DESTDIR  ?=
OPT      ?= -O2
CFLAGS   ?= $(OPT) -g
CPPFLAGS ?=
LDFLAGS  ?=
WARN     := -Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes -Wmissing-prototypes \
            -Wno-sign-conversion -Wno-format-truncation
ifeq ($(WERROR),1)
WARN     += -Werror
endif

BUILD    := build
ifneq ($(SANITIZE),)
BUILD    := build/san
CFLAGS   += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
LDFLAGS  += -fsanitize=$(SANITIZE)
endif
ifneq ($(NAIVE),)
BUILD    := build/naive
OPT      := -O0
endif
# MPI=1 (issue 6): the same program compiled with mpicc and -DRBS_HAVE_MPI, objects in $(BUILD)/mpi/;
# `make MPI=1` then copies the binary to build/rbsreport (see the MPI section at the end).
ifeq ($(MPI),1)
CC       := mpicc
BUILD    := $(BUILD)/mpi
override CPPFLAGS += -DRBS_HAVE_MPI
endif

# Third-party libraries (pkg-config names) and the Debian packages that provide them.
PKGS     := inih jansson lapacke fftw3 cairo pangocairo cmocka libcrypto
DEB_PKGS := pkg-config libinih-dev libjansson-dev liblapacke-dev liblapack-dev \
            libfftw3-dev libcairo2-dev libpango1.0-dev libhpdf-dev libcmocka-dev libssl-dev \
            fonts-dejavu-core
DEB_TEST := poppler-utils qpdf librsvg2-bin python3

# build/config.mk is generated (after installing what is missing); GNU make re-reads it.
ifeq ($(filter clean distclean,$(MAKECMDGOALS)),)
-include build/config.mk
endif

ALL_CPPFLAGS := -Iinclude $(PKG_CFLAGS) -DRBS_DATADIR='"$(PREFIX)/share/rbsreport"' $(CPPFLAGS)
ALL_CFLAGS   := -std=c11 -D_DEFAULT_SOURCE -fopenmp $(WARN) $(CFLAGS) -MMD -MP
LDLIBS       := $(PKG_LIBS) -lhpdf -fopenmp -lm

CORE_SRC := $(wildcard src/core/*.c)
IO_SRC   := $(wildcard src/io/*.c)
REND_SRC := $(wildcard src/render/*.c)
CLI_SRC  := $(wildcard src/cli/*.c)
LIB_SRC  := $(CORE_SRC) $(IO_SRC) $(REND_SRC) $(filter-out src/cli/main.c,$(CLI_SRC))
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
MAIN_OBJ := $(BUILD)/src/cli/main.o
TEST_SRC := $(wildcard tests/test_*.c)
TEST_BIN := $(TEST_SRC:tests/%.c=$(BUILD)/tests/%)
BENCH_SRC:= $(wildcard tests/bench_*.c)
BENCH_BIN:= $(BENCH_SRC:tests/%.c=$(BUILD)/tests/%)

.PHONY: all test unit e2e report bench clean deps install
all: $(BUILD)/rbsreport $(BUILD)/librbs.a

deps: build/config.mk

build/config.mk:
	@mkdir -p build
	@if ! command -v pkg-config >/dev/null 2>&1 || ! pkg-config --exists $(PKGS) || [ ! -f /usr/include/hpdf.h ] || \
	    [ ! -f /usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing missing build dependencies: $(DEB_PKGS)"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(DEB_PKGS) || exit 1; \
	  else echo "missing dependencies; run: sudo apt-get install -y $(DEB_PKGS)"; exit 1; fi; fi
	@echo "PKG_CFLAGS := $$(pkg-config --cflags $(PKGS))" > $@.tmp
	@echo "PKG_LIBS := $$(pkg-config --libs $(PKGS))" >> $@.tmp
	@mv $@.tmp $@

$(BUILD)/%.o: %.c | build/config.mk
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CPPFLAGS) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/librbs.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@rm -f $@   # ar would keep members of deleted sources
	$(AR) rcs $@ $^

$(BUILD)/rbsreport: $(MAIN_OBJ) $(BUILD)/librbs.a
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(BUILD)/tests/%: $(BUILD)/tests/%.o $(BUILD)/librbs.a
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

# Test tools (poppler, qpdf, rsvg) are only needed by the tests.
build/test-tools.stamp: | build/config.mk
	@if ! command -v pdftotext >/dev/null 2>&1 || ! command -v qpdf >/dev/null 2>&1 || ! command -v rsvg-convert >/dev/null 2>&1 || \
	    ! command -v python3 >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(DEB_TEST) || \
	    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(DEB_TEST); } || exit 1; \
	  else echo "missing test tools; run: sudo apt-get install -y $(DEB_TEST)"; exit 1; fi; fi
	@touch $@

test: unit e2e

unit: $(TEST_BIN)
	@fail=0; for t in $(TEST_BIN); do echo "== $$t"; $$t || fail=1; done; \
	 if [ $$fail -ne 0 ]; then echo "unit tests FAILED"; exit 1; fi

e2e: $(BUILD)/rbsreport build/test-tools.stamp
	@RBS=$(BUILD)/rbsreport bash tests/e2e.sh

report: $(BUILD)/rbsreport
	$(BUILD)/rbsreport run templates/variants/pump-default.ini

bench: $(BENCH_BIN) $(BUILD)/rbsreport
	@for b in $(BENCH_BIN); do $$b; done

# whole-program stress test: random variants inside the allowed ranges, each run under a time limit
#   make stress [STRESS_FLAGS='-n 36 -s SEED -t 60 -j 2']   (the seed is printed; CI: -n 12 -s 2385)
.PHONY: stress
stress: $(BUILD)/rbsreport
	@RBS=$(BUILD)/rbsreport bash tests/stress.sh $(STRESS_FLAGS)

# Install (Debian-like layout; DESTDIR for staged installs, PREFIX is where it runs from):
#   PREFIX/bin/rbsreport, PREFIX/share/rbsreport/*.tmpl (templates), PREFIX/share/rbsreport/variants/
#   (shipped variants and their samples), PREFIX/share/man/man1/rbsreport.1 (from man/rbsreport.1.in).
# The binary looks for templates in PREFIX/share/rbsreport (RBS_DATADIR), so the objects that use it are
# rebuilt when PREFIX changes ($(BUILD)/datadir.stamp holds the PREFIX they were built for).
TEMPLATES   := $(wildcard templates/*.tmpl)
VARIANTS    := $(wildcard templates/variants/*.ini templates/variants/*.csv)
DATADIR_OBJ := $(patsubst %.c,$(BUILD)/%.o,$(shell grep -l RBS_DATADIR $(LIB_SRC) src/cli/main.c 2>/dev/null))
$(DATADIR_OBJ) $(BUILD)/rbsreport.1: $(BUILD)/datadir.stamp
$(BUILD)/datadir.stamp: FORCE
	@mkdir -p $(dir $@)
	@[ "$$(cat $@ 2>/dev/null)" = "$(PREFIX)" ] || echo "$(PREFIX)" > $@
FORCE:
.PHONY: FORCE man uninstall

man: $(BUILD)/rbsreport.1
$(BUILD)/rbsreport.1: man/rbsreport.1.in man/mkman.sh $(BUILD)/rbsreport
	sh man/mkman.sh $(BUILD)/rbsreport man/rbsreport.1.in $(PREFIX)/share/rbsreport > $@.tmp && mv $@.tmp $@

install: $(BUILD)/rbsreport $(BUILD)/rbsreport.1
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/rbsreport/variants $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(BUILD)/rbsreport $(DESTDIR)$(PREFIX)/bin/rbsreport
	$(if $(TEMPLATES),install -m 644 $(TEMPLATES) $(DESTDIR)$(PREFIX)/share/rbsreport/)
	$(if $(VARIANTS),install -m 644 $(VARIANTS) $(DESTDIR)$(PREFIX)/share/rbsreport/variants/)
	install -m 644 $(BUILD)/rbsreport.1 $(DESTDIR)$(PREFIX)/share/man/man1/rbsreport.1

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/rbsreport $(DESTDIR)$(PREFIX)/share/man/man1/rbsreport.1
	rm -rf $(DESTDIR)$(PREFIX)/share/rbsreport

clean:
	rm -rf build

# --- fuzzing (issue 5): targets below this line are owned by the fuzzing work ---
#   make fuzz [FUZZ_SECONDS=60]  build the libFuzzer harnesses tests/fuzz/fuzz_*.c (clang, ASan + UBSan) into
#                                build/fuzz/ and run each for FUZZ_SECONDS from its seed corpus
#                                tests/fuzz/corpus/<harness>/; new corpus entries go to build/fuzz/corpus/<harness>/
#                                and crash inputs to build/fuzz/crashes/<harness>/ (never into the repo). Keep a
#                                crash as tests/fuzz/regressions/<harness>/NAME: `make unit` replays it.
#                                tests/fuzz/<harness>.dict (keys, section names, JSON fields) is used when present.
#   make fuzz FUZZ_FLAGS='-seed=N -runs=N'  extra libFuzzer flags (CI: a fixed seed, so a run repeats)
#   make fuzz-build              build only
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_FLAGS   ?=
FUZZ_DIR     := build/fuzz
FUZZ_NAMES   := fuzz_variant fuzz_samples fuzz_results
FUZZ_BIN     := $(FUZZ_NAMES:%=$(FUZZ_DIR)/%)
FUZZ_OBJ     := $(CORE_SRC:%.c=$(FUZZ_DIR)/obj/%.o) $(IO_SRC:%.c=$(FUZZ_DIR)/obj/%.o)
FUZZ_CFLAGS  := -std=c11 -D_DEFAULT_SOURCE -fopenmp -g -O1 -fno-omit-frame-pointer \
                -fsanitize=address,undefined -fno-sanitize-recover=undefined -Iinclude $(PKG_CFLAGS)
FUZZ_DEB     := clang libclang-rt-dev libomp-dev

.PHONY: fuzz fuzz-build
# clang with the libFuzzer runtime and OpenMP; installed when missing (as root)
build/fuzz-tools.stamp: | build/config.mk
	@probe='int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n); int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; (void)n; return 0; }'; \
	 if ! echo "$$probe" | $(FUZZ_CC) -x c -fsanitize=fuzzer,address,undefined -fopenmp -o build/fuzz-probe - >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then echo "installing fuzzing tools: $(FUZZ_DEB)"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(FUZZ_DEB) || \
	    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(FUZZ_DEB); } || exit 1; \
	  else echo "missing fuzzing tools; run: sudo apt-get install -y $(FUZZ_DEB)"; exit 1; fi; fi
	@rm -f build/fuzz-probe
	@touch $@

$(FUZZ_DIR)/obj/%.o: %.c | build/fuzz-tools.stamp
	@mkdir -p $(dir $@)
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer-no-link -MMD -MP -c $< -o $@

$(FUZZ_DIR)/librbs-fuzz.a: $(FUZZ_OBJ)
	@rm -f $@
	$(AR) rcs $@ $^

$(FUZZ_BIN): $(FUZZ_DIR)/%: tests/fuzz/%.c $(FUZZ_DIR)/librbs-fuzz.a | build/fuzz-tools.stamp
	$(FUZZ_CC) $(FUZZ_CFLAGS) -fsanitize=fuzzer -o $@ $< $(FUZZ_DIR)/librbs-fuzz.a $(PKG_LIBS) -lm

fuzz-build: $(FUZZ_BIN)

fuzz: $(FUZZ_BIN)
	@for f in $(FUZZ_NAMES); do \
	  mkdir -p $(FUZZ_DIR)/corpus/$$f $(FUZZ_DIR)/crashes/$$f; \
	  echo "== $$f: $(FUZZ_SECONDS) s from tests/fuzz/corpus/$$f"; \
	  dict=; [ -f tests/fuzz/$$f.dict ] && dict=-dict=tests/fuzz/$$f.dict; \
	  $(FUZZ_DIR)/$$f -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 $(FUZZ_FLAGS) $$dict \
	    -artifact_prefix=$(FUZZ_DIR)/crashes/$$f/ $(FUZZ_DIR)/corpus/$$f tests/fuzz/corpus/$$f || \
	    { echo "$$f: crash input in $(FUZZ_DIR)/crashes/$$f/"; exit 1; }; \
	  echo "$$f: corpus $$(ls $(FUZZ_DIR)/corpus/$$f | wc -l) new + $$(ls tests/fuzz/corpus/$$f | wc -l) seed inputs"; \
	done
# --- end fuzzing ---

# --- MPI (issue 6): targets below this line are owned by the MPI work ---
#   make MPI=1       build/rbsreport compiled with mpicc (OpenMPI, installed when missing); its objects and a
#                    copy of the binary live in build/mpi/. Run it with `mpirun -n N build/rbsreport sweep ...`;
#                    without mpirun it is the plain program. A later plain `make` relinks build/rbsreport.
#   make mpi-bin     only build/mpi/rbsreport (build/rbsreport untouched: the tests and benchmarks use this)
#   make bench-mpi   the default job on N = 1 and 2 ranks (both modes) and the projection to 8/64/512 ranks
MPI_DEB  := libopenmpi-dev openmpi-bin
MPI_BIN  := $(if $(filter 1,$(MPI)),$(BUILD),$(BUILD)/mpi)/rbsreport
MPIRUN   ?= mpirun --oversubscribe $(if $(filter 0,$(shell id -u)),--allow-run-as-root,)
export MPIRUN
.PHONY: mpi-bin bench-mpi mpi-force

# mpicc and mpirun (Debian's OpenMPI), installed when missing (as root), like the other dependencies
build/mpi-tools.stamp: | build/config.mk
	@if ! command -v mpicc >/dev/null 2>&1 || ! command -v mpirun >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then echo "installing MPI: $(MPI_DEB)"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(MPI_DEB) || \
	    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(MPI_DEB); } || exit 1; \
	  else echo "missing MPI; run: sudo apt-get install -y $(MPI_DEB)"; exit 1; fi; fi
	@touch $@

ifeq ($(MPI),1)
$(LIB_OBJ) $(MAIN_OBJ) $(TEST_BIN:%=%.o) $(BENCH_BIN:%=%.o): | build/mpi-tools.stamp
mpi-bin: $(BUILD)/rbsreport
ifeq ($(BUILD),build/mpi)
# the issue's build/rbsreport: a copy of the MPI binary (refreshed on every `make MPI=1`)
all: build/rbsreport
build/rbsreport: $(BUILD)/rbsreport mpi-force
	@cmp -s $< $@ || { cp $< $@.tmp && mv $@.tmp $@ && echo "build/rbsreport: MPI build (copy of $<)"; }
	@rm -f build/serial.stamp
endif
else
mpi-bin:
	@$(MAKE) --no-print-directory MPI=1 mpi-bin
ifeq ($(BUILD),build)
# after `make MPI=1` put its copy there, a plain build relinks build/rbsreport from its own objects
# (main.o is recompiled: the stamp must not reach the link line through $$^)
$(MAIN_OBJ): build/serial.stamp
build/serial.stamp:
	@mkdir -p build && touch $@
endif
endif
mpi-force:

# N = 1 and 2 ranks on the default job, both modes, then the projection from the measured per-item costs
bench-mpi: mpi-bin $(BUILD)/tests/mpi_projection
	@RBS_MPI=$(MPI_BIN) PROJ=$(BUILD)/tests/mpi_projection bash tests/bench_mpi.sh

# --- end MPI ---

-include $(shell find build -name '*.d' 2>/dev/null)
