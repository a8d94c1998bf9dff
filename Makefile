# rbsreport — plain, variable-driven Makefile.
#   make            build build/rbsreport and build/librbs.a (needs no test library)
#   make test       build and run every test (cmocka unit tests + end-to-end CLI tests)
#   make unit / e2e the unit tests alone / the end-to-end tests alone
#   make report     build and run the main job on the shipped default variant
#   make bench      performance figures (never asserted in unit tests)
#   make install / uninstall / man   see "Install" below; make fuzz, make MPI=1: their sections at the end
#   make clean      remove build/;  make distclean  also the outputs in out/ (out/.gitkeep stays)
# Variables:
#   CC CFLAGS CPPFLAGS LDFLAGS LDLIBS PREFIX DESTDIR   as usual (CFLAGS defaults to $(OPT) -g, OPT to -O2)
#   WERROR=1                    warnings are errors (CI)
#   SANITIZE=address,undefined  sanitizer build, objects and binaries in build/san/
#   NAIVE=1                     unoptimised build (-O0 -g) in build/naive/, for a debugger; not used by
#                               the tests (an explicit CFLAGS overrides its -O0)
#   MPI=1                       the MPI build in build/mpi/ (see the MPI section; CC=clang MPI=1: OpenMPI's
#                               mpicc over clang, in build/clang/mpi/)
#   CC=clang                    clang build in build/clang/ (gcc-only warning flags left out; LLVM's OpenMP
#                               runtime, libomp-dev, installed when missing); SANITIZE=thread: build/clang/tsan/
#   (combined, the folders nest: SANITIZE=address NAIVE=1 MPI=1 builds in build/san/naive/mpi/)
#   make omp-check              the OpenMP code (sweep tasks, Floquet passes, report figures) run under clang's
#                               ThreadSanitizer (with LLVM's OpenMP annotations) and AddressSanitizer
# Missing Debian packages are installed with apt-get when run as root, otherwise the command to run is
# printed: one rule, build/<set>-tools.stamp, for every set below (the libraries: build/config.mk).

.DEFAULT_GOAL := all
CC       ?= cc
PREFIX   ?= /usr/local
DESTDIR  ?=
OPT      ?= -O2
CFLAGS   ?= $(OPT) -g
CPPFLAGS ?=
LDFLAGS  ?=
LDLIBS   ?=
# the compiler family (gcc or clang): flags one of them does not know are chosen per family
CC_KIND  := $(if $(findstring clang,$(shell $(CC) --version 2>/dev/null | head -n 1)),clang,gcc)
WARN     := -Wall -Wextra -Wshadow -Wconversion -Wstrict-prototypes -Wmissing-prototypes \
            -Wno-sign-conversion
WARN_gcc := -Wno-format-truncation
WARN     += $(WARN_$(CC_KIND))
ifeq ($(WERROR),1)
WARN     += -Werror
endif

BUILD    := build
ifeq ($(CC_KIND),clang)
BUILD    := build/clang
endif
ifeq ($(SANITIZE),thread)
BUILD    := $(BUILD)/tsan
CFLAGS   += -fsanitize=thread -fno-omit-frame-pointer
LDFLAGS  += -fsanitize=thread
else ifneq ($(SANITIZE),)
BUILD    := $(BUILD)/san
CFLAGS   += -fsanitize=$(SANITIZE) -fno-omit-frame-pointer -fno-sanitize-recover=all
LDFLAGS  += -fsanitize=$(SANITIZE)
# LeakSanitizer reads the suppressions of tests/lsan.supp (fontconfig's process-wide caches) in every
# program the sanitizer build runs; options of the caller's own LSAN_OPTIONS are kept before them
export LSAN_OPTIONS := $(if $(LSAN_OPTIONS),$(LSAN_OPTIONS):)suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0
endif
ifneq ($(NAIVE),)
BUILD    := $(BUILD)/naive
OPT      := -O0
endif
# MPI=1: the same program compiled with mpicc and -DRBS_HAVE_MPI, objects and binary in $(BUILD)/mpi/
ifeq ($(MPI),1)
ifeq ($(CC_KIND),clang)
export OMPI_CC := $(CC)
endif
override CC := mpicc
BUILD    := $(BUILD)/mpi
override CPPFLAGS += -DRBS_HAVE_MPI
endif

# --- dependencies -------------------------------------------------------------------------------------
# Libraries of the program (pkg-config names) and the Debian packages that provide them; cmocka is only
# for the unit tests (build/unit-tools.stamp), so a plain `make` neither needs nor links it.
PKGS      := inih jansson lapacke fftw3 cairo pangocairo pixman-1 libcrypto zlib libpng16
DEB_PKGS  := pkg-config libinih-dev libjansson-dev liblapacke-dev liblapack-dev \
             libfftw3-dev libcairo2-dev libpixman-1-dev libpango1.0-dev libhpdf-dev libssl-dev zlib1g-dev libpng-dev fonts-dejavu-core
LIB_CHECK := command -v pkg-config && pkg-config --exists $(PKGS) && [ -f /usr/include/hpdf.h ] && \
             [ -f /usr/share/fonts/truetype/dejavu/DejaVuSansMono.ttf ]

# Tool sets: CHECK_<set> is a shell test that succeeds when the set is present, DEB_<set> its packages.
CHECK_unit     := pkg-config --exists cmocka
DEB_unit       := libcmocka-dev
CHECK_test     := command -v pdftotext && command -v qpdf && command -v rsvg-convert && command -v python3
DEB_test       := poppler-utils qpdf librsvg2-bin python3
CHECK_valgrind := command -v valgrind
DEB_valgrind   := valgrind
# clang's OpenMP: LLVM's runtime and omp.h (libomp-dev), probed by compiling and linking a program using them
CHECK_clang-omp := printf '\#include <omp.h>\nint main(void) { return omp_get_max_threads() > 0 ? 0 : 1; }\n' | \
                   $(CC) -x c -fopenmp -o build/omp-probe - && rm -f build/omp-probe
DEB_clang-omp   := libomp-dev
# (CHECK_fuzz and CHECK_mpi are defined in their sections below)

# $(call apt_need,WHAT,CHECK,PACKAGES): the one place that installs packages. When CHECK fails: as root
# apt-get install PACKAGES (after apt-get update if the first try fails), else print the command to run.
apt_need = if ! { $(2); } >/dev/null 2>&1; then \
	  if [ "$$(id -u)" = 0 ]; then echo "installing $(1): $(3)"; \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(3) >/dev/null || \
	    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $(3) >/dev/null; } || exit 1; \
	  else echo "missing $(1); run: sudo apt-get install -y $(3)"; exit 1; fi; fi

# build/config.mk holds the libraries' flags (after installing what is missing); GNU make re-reads it, and
# remakes it when this Makefile changes.
ifeq ($(filter clean distclean,$(MAKECMDGOALS)),)
-include build/config.mk
endif

build/config.mk: Makefile
	@mkdir -p build
	@$(call apt_need,build dependencies,$(LIB_CHECK),$(DEB_PKGS))
	@echo "PKG_CFLAGS := $$(pkg-config --cflags $(PKGS))" > $@.tmp
	@echo "PKG_LIBS := $$(pkg-config --libs $(PKGS))" >> $@.tmp
	@mv $@.tmp $@

build/%-tools.stamp: | build/config.mk
	@$(call apt_need,$* tools,$(CHECK_$*),$(DEB_$*))
	@touch $@

# cmocka's flags, read when a test is compiled or linked (after build/unit-tools.stamp installed it)
CMOCKA_CFLAGS = $(shell pkg-config --cflags cmocka)
CMOCKA_LIBS   = $(shell pkg-config --libs cmocka)

ALL_CPPFLAGS := -Iinclude -Isrc/include $(PKG_CFLAGS) -DRBS_DATADIR='"$(PREFIX)/share/rbsreport"' $(CPPFLAGS)
ALL_CFLAGS   := -std=c11 -D_DEFAULT_SOURCE -fopenmp $(WARN) $(CFLAGS) -MMD -MP
ALL_LDLIBS   := $(PKG_LIBS) -lhpdf -fopenmp -lm $(LDLIBS)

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
ifeq ($(CC_KIND),clang)
$(LIB_OBJ) $(MAIN_OBJ) $(TEST_BIN:%=%.o) $(BENCH_BIN:%=%.o): | build/clang-omp-tools.stamp
endif

.PHONY: all test unit e2e report bench clean distclean deps install
all: $(BUILD)/rbsreport $(BUILD)/librbs.a

deps: build/config.mk

$(BUILD)/%.o: %.c | build/config.mk
	@mkdir -p $(dir $@)
	$(CC) $(ALL_CPPFLAGS) $(TEST_CPPFLAGS) $(ALL_CFLAGS) -c $< -o $@

$(BUILD)/librbs.a: $(LIB_OBJ)
	@mkdir -p $(dir $@)
	@rm -f $@   # ar would keep members of deleted sources
	$(AR) rcs $@ $^

$(BUILD)/rbsreport: $(MAIN_OBJ) $(BUILD)/librbs.a
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(ALL_LDLIBS)

# helper programs in tests/ (bench_*.c, mpi_projection.c): the library only
$(BUILD)/tests/%: $(BUILD)/tests/%.o $(BUILD)/librbs.a
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(ALL_LDLIBS)

# the unit tests (tests/test_*.c) also link cmocka
$(TEST_BIN:%=%.o): | build/unit-tools.stamp
$(TEST_BIN:%=%.o): private TEST_CPPFLAGS = $(CMOCKA_CFLAGS)
$(TEST_BIN): $(BUILD)/tests/%: $(BUILD)/tests/%.o $(BUILD)/librbs.a | build/unit-tools.stamp
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(ALL_LDLIBS) $(CMOCKA_LIBS)

test: layers unit e2e example

# doc/example.c, one speed through the library (built against the tree; tests/e2e_install.sh builds it
# against the installed library with pkg-config)
.PHONY: example
example: $(BUILD)/doc/example
	$(BUILD)/doc/example templates/variants/pump-default.ini 600
$(BUILD)/doc/example: $(BUILD)/doc/example.o $(BUILD)/librbs.a
	$(CC) $(ALL_CFLAGS) $(LDFLAGS) -o $@ $^ $(ALL_LDLIBS)

# the pkg-config file of the installed library (a static one: its libraries are Requires, not private)
RBS_VERSION_NUM := $(shell sed -n 's/.*define RBS_VERSION "\(.*\)".*/\1/p' include/rbs/version.h)
$(BUILD)/rbs.pc: $(BUILD)/datadir.stamp include/rbs/version.h
	@mkdir -p $(dir $@)
	@printf '%s\n' 'prefix=$(PREFIX)' 'libdir=$${prefix}/lib' 'includedir=$${prefix}/include' '' \
	  'Name: rbs' 'Description: rbsreport'"'"'s library: rotor-bearing-seal dynamics of a pump (models, sweeps, results, reports)' \
	  'Version: $(RBS_VERSION_NUM)' 'Requires: $(PKGS)' 'Cflags: -I$${includedir} -fopenmp' \
	  'Libs: -L$${libdir} -lrbs -lhpdf -fopenmp -lm' > $@.tmp && mv $@.tmp $@

# the one-way layers (core < io < render < cli) over the #include lines, with proof that the check fails
.PHONY: layers
layers:
	@bash tests/layers.sh --self-test

unit: $(TEST_BIN) build/test-tools.stamp
	@fail=0; for t in $(TEST_BIN); do echo "== $$t"; $$t || fail=1; done; \
	 if [ $$fail -ne 0 ]; then echo "unit tests FAILED"; exit 1; fi

e2e: $(BUILD)/rbsreport build/test-tools.stamp
	@RBS=$(BUILD)/rbsreport bash tests/e2e.sh

report: $(BUILD)/rbsreport
	$(BUILD)/rbsreport run templates/variants/pump-default.ini

bench: $(BENCH_BIN) $(BUILD)/rbsreport
	@for b in $(BENCH_BIN); do $$b; done
	@RBS=$(BUILD)/rbsreport bash tests/bench_job.sh
	@RBS=$(BUILD)/rbsreport bash tests/bench_variants.sh
	@RBS=$(BUILD)/rbsreport bash tests/bench_figures.sh

# the OpenMP code checked (tests/omp_check.sh): races with ThreadSanitizer (clang -fsanitize=thread in
# build/clang/tsan/, LLVM's OpenMP runtime with its TSan annotations, libarcher from libomp-dev), the lifetime of
# what tasks share with AddressSanitizer's stack-use-after-return (build/clang/san/); sweeps (item and Floquet
# tasks, the methods' passes), a render (figures recorded in parallel) and a two-variant run under each
.PHONY: omp-check
# clang with its sanitizer runtimes (libclang-rt-dev) and LLVM's OpenMP: a probe linked with each sanitizer
OMP_PROBE       := echo 'int main(void) { return 0; }' | clang -x c -fopenmp -o build/omp-check-probe -
CHECK_omp-check := $(OMP_PROBE) -fsanitize=thread && $(OMP_PROBE) -fsanitize=address && rm -f build/omp-check-probe
DEB_omp-check   := clang libclang-rt-dev libomp-dev
omp-check: build/omp-check-tools.stamp
	@$(MAKE) --no-print-directory CC=clang SANITIZE=thread OPT=-O1 build/clang/tsan/rbsreport
	@$(MAKE) --no-print-directory CC=clang SANITIZE=address,undefined build/clang/san/rbsreport
	@bash tests/omp_check.sh

# whole-program stress test: random variants inside the allowed ranges, each run under a time limit
#   make stress [STRESS_FLAGS='-n 36 -s SEED -t 60 -j 2']   (the seed is printed; CI: -n 12 -s 2385)
.PHONY: stress
stress: $(BUILD)/rbsreport
	@RBS=$(BUILD)/rbsreport bash tests/stress.sh $(STRESS_FLAGS)

# Install (Debian-like layout; DESTDIR for staged installs, PREFIX is where it runs from):
#   PREFIX/bin/rbsreport, PREFIX/share/rbsreport/*.tmpl (templates), PREFIX/share/rbsreport/variants/
#   (shipped variants and their samples), PREFIX/share/man/man1/rbsreport.1 (from man/rbsreport.1.in),
#   the library: PREFIX/lib/librbs.a, its headers PREFIX/include/rbs/*.h, PREFIX/lib/pkgconfig/rbs.pc.
#   Only the public headers (include/rbs/, umbrella rbs/rbs.h) are installed; src/include/rbs/ is private.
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

install: $(BUILD)/rbsreport $(BUILD)/rbsreport.1 $(BUILD)/librbs.a $(BUILD)/rbs.pc
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/rbsreport/variants $(DESTDIR)$(PREFIX)/share/man/man1
	install -d $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include/rbs
	install -m 644 $(BUILD)/librbs.a $(DESTDIR)$(PREFIX)/lib/librbs.a
	install -m 644 include/rbs/*.h $(DESTDIR)$(PREFIX)/include/rbs/
	install -m 644 $(BUILD)/rbs.pc $(DESTDIR)$(PREFIX)/lib/pkgconfig/rbs.pc
	install -m 755 $(BUILD)/rbsreport $(DESTDIR)$(PREFIX)/bin/rbsreport
	$(if $(TEMPLATES),install -m 644 $(TEMPLATES) $(DESTDIR)$(PREFIX)/share/rbsreport/)
	$(if $(VARIANTS),install -m 644 $(VARIANTS) $(DESTDIR)$(PREFIX)/share/rbsreport/variants/)
	install -m 644 $(BUILD)/rbsreport.1 $(DESTDIR)$(PREFIX)/share/man/man1/rbsreport.1

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/rbsreport $(DESTDIR)$(PREFIX)/share/man/man1/rbsreport.1
	rm -rf $(DESTDIR)$(PREFIX)/share/rbsreport $(DESTDIR)$(PREFIX)/include/rbs
	rm -f $(DESTDIR)$(PREFIX)/lib/librbs.a $(DESTDIR)$(PREFIX)/lib/pkgconfig/rbs.pc

clean:
	rm -rf build

# clean, and the outputs of `make report` and other runs in out/
distclean: clean
	find out -mindepth 1 -maxdepth 1 ! -name .gitkeep -exec rm -rf {} +

# --- fuzzing ---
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
FUZZ_NAMES   := fuzz_variant fuzz_samples fuzz_results fuzz_bearing_csv
FUZZ_BIN     := $(FUZZ_NAMES:%=$(FUZZ_DIR)/%)
FUZZ_OBJ     := $(CORE_SRC:%.c=$(FUZZ_DIR)/obj/%.o) $(IO_SRC:%.c=$(FUZZ_DIR)/obj/%.o)
FUZZ_CFLAGS  := -std=c11 -D_DEFAULT_SOURCE -fopenmp -g -O1 -fno-omit-frame-pointer \
                -fsanitize=address,undefined -fno-sanitize-recover=undefined -Iinclude -Isrc/include $(PKG_CFLAGS)
FUZZ_DEB     := clang libclang-rt-dev libomp-dev

.PHONY: fuzz fuzz-build
# clang with the libFuzzer runtime and OpenMP (build/fuzz-tools.stamp, installed when missing)
FUZZ_PROBE   := int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n); \
                int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n) { (void)d; (void)n; return 0; }
CHECK_fuzz   := echo '$(FUZZ_PROBE)' | $(FUZZ_CC) -x c -fsanitize=fuzzer,address,undefined -fopenmp -o build/fuzz-probe - && \
                rm -f build/fuzz-probe
DEB_fuzz     := $(FUZZ_DEB)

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

# --- MPI ---
#   make MPI=1       build $(BUILD)/mpi/rbsreport (normally build/mpi/rbsreport) with mpicc (Debian's OpenMPI,
#                    installed when missing); build/rbsreport, which the tests and benchmarks use, is left
#                    alone. Run it with `mpirun -n N build/mpi/rbsreport sweep ...`; without mpirun it is the
#                    plain program. `make MPI=1 install` installs the MPI binary as PREFIX/bin/rbsreport.
#   make mpi-bin     the same as `make MPI=1` (callable from a plain make)
#   make bench-mpi   the default job on N = 1 and 2 ranks (both modes) and the projection to 8/64/512 ranks
MPI_DEB   := libopenmpi-dev openmpi-bin
CHECK_mpi := command -v mpicc && command -v mpirun
DEB_mpi   := $(MPI_DEB)
MPI_BIN   := $(if $(filter 1,$(MPI)),$(BUILD),$(BUILD)/mpi)/rbsreport
MPIRUN    ?= mpirun --oversubscribe $(if $(filter 0,$(shell id -u)),--allow-run-as-root,)
export MPIRUN
.PHONY: mpi-bin bench-mpi

ifeq ($(MPI),1)
$(LIB_OBJ) $(MAIN_OBJ) $(TEST_BIN:%=%.o) $(BENCH_BIN:%=%.o): | build/mpi-tools.stamp
mpi-bin: $(BUILD)/rbsreport
else
mpi-bin:
	@$(MAKE) --no-print-directory MPI=1 mpi-bin
endif

# N = 1 and 2 ranks on the default job, both modes, then the projection from the measured per-item costs
bench-mpi: mpi-bin $(BUILD)/tests/mpi_projection
	@RBS_MPI=$(MPI_BIN) PROJ=$(BUILD)/tests/mpi_projection bash tests/bench_mpi.sh

# --- end MPI ---

-include $(shell find build -name '*.d' 2>/dev/null)
