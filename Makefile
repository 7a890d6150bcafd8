# libdof and povcompare.
#
#   make compare   render the scenes in libdof and POV-Ray, write build/report/
#   make check     build everything and run every test
#   make lib       the library alone (needs only a C compiler)
#   make all | install | dist | bench | clean | check-sanitize | fuzz
#
# Targets that need Debian packages install the missing ones first through
# scripts/deps.sh (apt-get as root or through sudo; otherwise it prints the
# command to run).

PREFIX  ?= /usr/local
DESTDIR ?=
B       ?= build

CC      ?= cc
CXX     ?= c++
OPT     ?= -O3 -fno-math-errno
WARN    := -Wall -Wextra -Werror
EXTRA   ?=
# EXTRA goes into every compile and link line (the sanitizer build uses it).

LIB_CFLAGS  = -std=c99 -pedantic $(WARN) $(OPT) -fPIC -Ilibdof/include $(EXTRA) $(CFLAGS)
TEST_CFLAGS = -std=c99 -pedantic $(WARN) $(OPT) -Ilibdof/include -Itests $(EXTRA) $(CFLAGS)

VERSION := $(shell sed -n 's/^\#define DOF_VERSION_STRING "\(.*\)"/\1/p' libdof/include/dof.h)
SOMAJOR := 0

# The camera layer, then the scene layer (its reader in a folder of its own).
# Object files mirror the folders; basenames are unique, so the archive's
# members never collide either.
LIB_SRC := $(wildcard libdof/src/camera/*.c libdof/src/scene/*.c libdof/src/scene/reader/*.c)
LIB_HDR := $(wildcard libdof/include/*.h libdof/src/*/*.h libdof/src/scene/reader/*.h)
LIB_OBJ := $(LIB_SRC:libdof/src/%.c=$(B)/obj/lib/%.o)
LIB_A   := $(B)/lib/libdof.a
LIB_SO  := $(B)/lib/libdof.so.$(VERSION)

UNIT_SRC := tests/check.c tests/test_lens.c tests/test_camera.c tests/test_sampling.c tests/test_helpers.c \
            tests/test_errors.c tests/test_scene.c tests/test_identifiers.c tests/test_trace.c
UNIT     := $(B)/tests/unit

TOOL_CFLAGS = -std=c11 $(WARN) $(OPT) -Ilibdof/include $(EXTRA) $(CFLAGS)
CXXFLAGS_PC = -std=c++17 $(WARN) $(OPT) -Ilibdof/include -Ipovcompare/src $(EXTRA) $(CXXFLAGS)
PKG_EXR    = $(shell pkg-config --cflags OpenEXR 2>/dev/null)
LIBS_EXR   = $(shell pkg-config --libs OpenEXR 2>/dev/null)
PKG_CV     = $(shell pkg-config --cflags opencv4 2>/dev/null)
LIBS_CV    = $(shell pkg-config --libs opencv4 2>/dev/null)

DOFTRACE   := $(B)/bin/doftrace
POVCOMPARE := $(B)/bin/povcompare
# povcompare/src: one file a command (compare, measure, parity, sweep, and
# report/ with its page and plots) and the modules they share; objects keep
# the folder (report/x.cpp -> $(B)/obj/pc/report/x.o), so names never collide.
PC_SRC     := $(wildcard povcompare/src/*.cpp povcompare/src/report/*.cpp)
PC_OBJ     := $(PC_SRC:povcompare/src/%.cpp=$(B)/obj/pc/%.o)
PC_HDR     := $(wildcard povcompare/src/*.hpp povcompare/src/report/*.hpp)

.PHONY: dist calibration fuzz deps-fuzz clang-check stability compare all lib tools check check-sanitize check-msan check-msan-run test test-lib bench install uninstall clean deps-check deps-tools deps-compare

all: lib tools

# The main job: every scene (and each variant its header lists) in libdof and
# POV-Ray, measured, tabled, plotted, and checked in a headless browser.
#
# JOBS=parallel (here and in make bench) runs the command as a job list
# through GNU Parallel, then merges (README, "Benchmark"): PARALLEL_JOBS
# job slots, PARALLEL_FLAGS for more of Parallel's options, e.g.
# "--sshloginfile FILE" (hosts that share this file system) or
# "--resume-failed" to finish an interrupted run from its joblog
# (DIR/jobs/joblog.txt).  Each job renders both renderers, so each ratio
# is of one host.
COMPARE_SCENES ?= $(wildcard scenes/*.pov)
COMPARE_SIZE   ?= 720x480
JOBS           ?= serial
PARALLEL_JOBS  ?= 2
PARALLEL_FLAGS ?=
ifeq ($(filter serial parallel,$(JOBS)),)
$(error JOBS is serial or parallel, not '$(JOBS)')
endif
# $(call run_jobs,COMMAND LINE,DIR): the command, serially or as a job list
ifeq ($(JOBS),parallel)
run_jobs = $(1) --emit-jobs $(2)/jobs/list.txt && \
	{ parallel -j $(PARALLEL_JOBS) --joblog $(2)/jobs/joblog.txt $(PARALLEL_FLAGS) < $(2)/jobs/list.txt; \
	  $(POVCOMPARE) merge $(2); }
else
run_jobs = $(1)
endif
compare: deps-compare
	$(MAKE) tools
	$(call run_jobs,$(POVCOMPARE) compare $(COMPARE_SCENES) --out $(B)/report --size $(COMPARE_SIZE),$(B)/report)
	$(POVCOMPARE) report $(B)/report --title "libdof and POV-Ray 3.7: depth of field compared"
	tests/report_check.sh $(B)/report
	@echo "make compare: the report is $(B)/report/index.html"

deps-compare:
	scripts/deps.sh compare browser

# The tools need OpenEXR and OpenCV (scripts/deps.sh tools installs them).
tools: deps-tools
	$(MAKE) $(DOFTRACE) $(POVCOMPARE)

deps-tools:
	scripts/deps.sh tools

# Two pkg-config names for the one library file: libdof (the camera,
# dof.h) and libdof-scene (the scene layer, dof_scene.h; it requires libdof).
PC_FILES := $(B)/lib/pkgconfig/libdof.pc $(B)/lib/pkgconfig/libdof-scene.pc

lib: $(LIB_A) $(LIB_SO) $(PC_FILES)

$(B)/obj/lib/%.o: libdof/src/%.c $(LIB_HDR)
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) -c $< -o $@

$(LIB_A): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@
	ar rcs $@ $^

$(LIB_SO): $(LIB_OBJ)
	@mkdir -p $(@D)
	$(CC) -shared -Wl,-soname,libdof.so.$(SOMAJOR) $(EXTRA) $(LDFLAGS) -o $@ $^ -lm
	ln -sf libdof.so.$(VERSION) $(B)/lib/libdof.so.$(SOMAJOR)
	ln -sf libdof.so.$(VERSION) $(B)/lib/libdof.so

# The .pc files name the install prefix; pkg-config's sysroot support finds
# a DESTDIR staging copy.
$(B)/lib/pkgconfig/%.pc: libdof/%.pc.in libdof/include/dof.h Makefile
	@mkdir -p $(@D)
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' $< > $@

# The camera as one file (build/dist/dof.h, stb-style: DOF_IMPLEMENTATION
# in one translation unit), generated from dof.h and libdof/src/camera/,
# never edited by hand.  make dist also writes a source tarball of the
# committed tree when this is a git checkout.
DIST_H := $(B)/dist/dof.h
$(DIST_H): scripts/amalgamate.sh libdof/include/dof.h $(wildcard libdof/src/camera/*.c libdof/src/camera/*.h)
	scripts/amalgamate.sh $@

dist: $(DIST_H)
	@if git rev-parse --git-dir >/dev/null 2>&1; then \
	    git archive --format=tar.gz --prefix=libdof-$(VERSION)/ -o $(B)/dist/libdof-$(VERSION).tar.gz HEAD && \
	    echo "make dist: $(DIST_H) and $(B)/dist/libdof-$(VERSION).tar.gz (HEAD)"; \
	else echo "make dist: $(DIST_H)"; fi

# ---------------------------------------------------------------- tools

# The installed tools find libdof.inc and ladder.inc in $(SHARE_DIR), fixed
# at build time, and then POV-Ray's standard includes (colors.inc, ...) in
# $(POVRAY_INC_DIR), where Debian's povray-includes puts them; the stamp holds
# both, so that another PREFIX rebuilds what uses them (doftrace and share_dir.o).
SHARE_DIR   = $(PREFIX)/share/libdof
POVRAY_INC_DIR = /usr/share/povray-3.7/include
SEARCH_DEFS = -DDOF_SHARE_DIR='"$(SHARE_DIR)"' -DDOF_POVRAY_INCLUDE_DIR='"$(POVRAY_INC_DIR)"'
SHARE_STAMP = $(B)/share-dir.txt
SHARE_FILES = scenes/libdof.inc scenes/ladder.inc $(wildcard scenes/ladder-*.pov)
$(SHARE_STAMP): FORCE
	@mkdir -p $(@D)
	@echo '$(SHARE_DIR) $(POVRAY_INC_DIR)' | cmp -s - $@ || echo '$(SHARE_DIR) $(POVRAY_INC_DIR)' > $@
FORCE:
.PHONY: FORCE

DOFTRACE_SRC := libdof/tools/doftrace.c libdof/tools/doftrace_recon.c libdof/tools/exr_write.c
$(DOFTRACE): $(DOFTRACE_SRC) libdof/tools/doftrace.h libdof/tools/exr_write.h \
             $(wildcard libdof/include/*.h) $(LIB_A) $(SHARE_STAMP)
	@mkdir -p $(@D)
	$(CC) $(TOOL_CFLAGS) $(SEARCH_DEFS) $(PKG_EXR) $(DOFTRACE_SRC) \
	    $(LIB_A) $(LIBS_EXR) -lpthread -lm $(EXTRA) -o $@

$(B)/obj/pc/%.o: povcompare/src/%.cpp $(PC_HDR) $(wildcard libdof/include/*.h)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $(PKG_EXR) -c $< -o $@

$(B)/obj/pc/share_dir.o: povcompare/src/share_dir.cpp povcompare/src/share_dir.hpp $(SHARE_STAMP)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(SEARCH_DEFS) -c $< -o $@

$(POVCOMPARE): $(PC_OBJ) $(LIB_A)
	@mkdir -p $(@D)
	$(CXX) $(PC_OBJ) $(LIB_A) $(LIBS_CV) $(LIBS_EXR) -lm $(EXTRA) -o $@

# ---------------------------------------------------------------- tests

$(UNIT): $(UNIT_SRC) tests/check.h $(LIB_HDR) $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $(UNIT_SRC) $(LIB_A) $(EXTRA) -lm -o $@

# The adaptive plan's promises on the benchmark corpus (README, "Adaptive
# sampling"); POSIX threads for two render threads.
$(B)/tests/test_adaptive: tests/test_adaptive.c $(LIB_HDR) $(LIB_A)
	@mkdir -p $(@D)
	$(CC) -std=c99 -D_POSIX_C_SOURCE=200809L $(WARN) $(OPT) -Ilibdof/include $(EXTRA) $(CFLAGS) $< $(LIB_A) -lpthread -lm -o $@

# The reconstruction's promises (README, "Reconstruction").
$(B)/tests/test_reconstruct: tests/test_reconstruct.c $(LIB_HDR) $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $< $(LIB_A) $(EXTRA) -lm -o $@

# The public headers must compile as C++ too.
$(B)/tests/header_cxx: tests/header_cxx.cpp $(wildcard libdof/include/*.h) $(LIB_A)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 -pedantic $(WARN) -Ilibdof/include $(EXTRA) $< $(LIB_A) -lm -o $@

# C++ tests of povcompare's pieces, and the exact-arithmetic oracle (CGAL).
$(B)/tests/test_estimator: tests/test_estimator.cpp tests/tally.hpp $(B)/obj/pc/kernel.o \
                          $(B)/obj/pc/lens_kernel.o $(B)/obj/pc/edgefit.o $(B)/obj/pc/synth.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $(filter-out %.hpp,$^) $(LIBS_CV) $(EXTRA) -o $@

$(B)/tests/test_measure: tests/test_measure.cpp tests/tally.hpp $(B)/obj/pc/kernel.o \
                        $(B)/obj/pc/edgefit.o $(B)/obj/pc/synth.o $(B)/obj/pc/diagnose.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $(filter-out %.hpp,$^) $(LIBS_CV) $(EXTRA) -o $@

$(B)/tests/test_povray_blur: tests/test_povray_blur.cpp tests/tally.hpp $(B)/obj/pc/povray_blur.o \
                            $(B)/obj/pc/lens_kernel.o $(B)/obj/pc/kernel.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $(filter-out %.hpp,$^) $(LIBS_CV) $(EXTRA) -o $@

# povcompare export's JSON read back: rewritten (a round trip) or rendered
# by libdof's camera from the JSON alone, for tests/export_check.sh.
$(B)/obj/tests/exr_write.o: libdof/tools/exr_write.c libdof/tools/exr_write.h
	@mkdir -p $(@D)
	$(CC) $(TOOL_CFLAGS) $(PKG_EXR) -c $< -o $@

$(B)/tests/test_exr_write: tests/test_exr_write.c $(B)/obj/tests/exr_write.o
	@mkdir -p $(@D)
	$(CC) $(TOOL_CFLAGS) $(PKG_EXR) $^ $(LIBS_EXR) $(EXTRA) -o $@

$(B)/tests/json_render: tests/json_render.cpp $(B)/obj/pc/export_json.o $(B)/obj/pc/json_read.o \
                        $(B)/obj/pc/table.o $(B)/obj/tests/exr_write.o $(LIB_A)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $^ $(LIBS_CV) $(LIBS_EXR) -lm $(EXTRA) -o $@

# Channels and attributes of an EXR, for the shell tests (tests/fallback.sh).
$(B)/tests/exr_probe: tests/exr_probe.cpp $(B)/obj/pc/exr_channels.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $(PKG_EXR) $^ $(LIBS_CV) $(LIBS_EXR) $(EXTRA) -o $@

# The fronts of povcompare corpus and their log-log read-off, on made-up points.
$(B)/tests/test_fronts: tests/test_fronts.cpp tests/tally.hpp $(B)/obj/pc/fronts.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(filter-out %.hpp,$^) $(EXTRA) -o $@

ORACLE_SRC := $(wildcard tests/oracle/*.cpp)
$(B)/tests/oracle: $(ORACLE_SRC) $(wildcard tests/oracle/*.hpp) $(LIB_A)
	@mkdir -p $(@D)
	$(CXX) -std=c++17 $(WARN) $(OPT) -Ilibdof/include $(EXTRA) $(ORACLE_SRC) $(LIB_A) \
	    -lgmp -lmpfr -lm -o $@

# Fuzzing (clang's libFuzzer): make fuzz runs each target FUZZ_SECONDS.  The
# targets also build, with a plain main(), into replays that make check runs
# on the seeds and on every input that ever broke them.
FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_FLAGS   := -std=c99 -g -O1 -fsanitize=fuzzer,address,undefined \
                -fno-sanitize-recover=undefined -Ilibdof/include
FUZZ_DIR     := $(B)/fuzz

$(FUZZ_DIR)/fuzz_scene $(FUZZ_DIR)/fuzz_camera: $(FUZZ_DIR)/%: tests/fuzz/%.c $(LIB_SRC) $(LIB_HDR)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) $< $(LIB_SRC) -lm -o $@

fuzz: deps-fuzz
	$(MAKE) $(FUZZ_DIR)/fuzz_scene $(FUZZ_DIR)/fuzz_camera
	@mkdir -p $(FUZZ_DIR)/corpus-scene $(FUZZ_DIR)/corpus-camera
	$(FUZZ_DIR)/fuzz_scene -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -max_len=65536 -dict=tests/fuzz/scene.dict -artifact_prefix=$(FUZZ_DIR)/ \
	    $(FUZZ_DIR)/corpus-scene tests/fuzz/seeds/scene $(wildcard tests/fuzz/regressions/fuzz_scene) \
	    scenes tests/scenes-good tests/scenes-bad tests/bad < /dev/null
	$(FUZZ_DIR)/fuzz_camera -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -artifact_prefix=$(FUZZ_DIR)/ $(FUZZ_DIR)/corpus-camera tests/fuzz/seeds/camera \
	    $(wildcard tests/fuzz/regressions/fuzz_camera) < /dev/null

deps-fuzz:
	scripts/deps.sh fuzz

$(B)/tests/replay_scene $(B)/tests/replay_camera: $(B)/tests/replay_%: tests/fuzz/replay.c \
        tests/fuzz/fuzz_%.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) tests/fuzz/replay.c tests/fuzz/fuzz_$*.c $(LIB_A) $(EXTRA) -lm -o $@

TEST_BINS := $(UNIT) $(B)/tests/header_cxx $(B)/tests/test_estimator $(B)/tests/test_measure $(B)/tests/test_adaptive \
             $(B)/tests/test_reconstruct \
             $(B)/tests/test_povray_blur $(B)/tests/test_fronts $(B)/tests/oracle \
             $(B)/tests/replay_scene $(B)/tests/replay_camera $(B)/tests/json_render \
             $(B)/tests/test_exr_write $(B)/tests/exr_probe

# Everything that needs only the library.
test-lib: $(UNIT) $(B)/tests/header_cxx $(DIST_H)
	$(UNIT)
	$(B)/tests/header_cxx
	EXTRA="$(EXTRA)" tests/example.sh $(B)
	EXTRA="$(EXTRA)" tests/integration.sh $(B)

# The library must build clean with clang as well as gcc.
clang-check:
	clang -std=c99 -pedantic $(WARN) -Ilibdof/include -fsyntax-only $(LIB_SRC)
	@echo "clang: the library builds clean at -std=c99 -pedantic $(WARN)"

# The scenes the adaptive plan's promises are checked on: the benchmark
# corpus with the write-up's scenes and the ladders (the sanitizer run
# checks a few of them, at the sanitizers' speed).
ADAPTIVE_SCENES ?= $(wildcard scenes/bench/*.pov) scenes/seed-cornell.pov scenes/seed-spheres.pov \
                   scenes/ladder-disk.pov scenes/ladder-square.pov scenes/ladder-wide.pov

# The whole suite (needs the Debian packages: make check installs them).
test: $(TEST_BINS) $(DOFTRACE) $(POVCOMPARE) $(DIST_H) clang-check
	$(UNIT)
	$(B)/tests/header_cxx
	EXTRA="$(EXTRA)" tests/example.sh $(B)
	EXTRA="$(EXTRA)" tests/integration.sh $(B)
	$(B)/tests/test_estimator
	$(B)/tests/test_measure
	$(B)/tests/test_povray_blur
	$(B)/tests/test_adaptive --reference-spp 2048 $(ADAPTIVE_SCENES)
	$(B)/tests/test_reconstruct
	timeout 60 $(B)/tests/test_exr_write
	$(B)/tests/test_fronts
	$(B)/tests/oracle > $(B)/tests/oracle.md
	$(B)/tests/replay_scene tests/fuzz/seeds/scene tests/fuzz/regressions/fuzz_scene < /dev/null
	$(B)/tests/replay_camera tests/fuzz/seeds/camera tests/fuzz/regressions/fuzz_camera
	tests/badinput.sh $(B)
	tests/margin.sh $(B)
	tests/fallback.sh $(B)
	tests/lang.sh $(B)
	tests/measure_cli.sh $(B)
	tests/export_check.sh $(B)
	tests/blur_metric.sh $(B)
	tests/parity.sh $(B)
	tests/calibration.sh -b $(B) -n 16 --check scenes/ladder-disk.pov
	tests/corpus_check.sh $(B)
	tests/jobs_check.sh $(B)
	$(POVCOMPARE) compare scenes/ladder-disk.pov scenes/ladder-square.pov --out $(B)/tests/report \
	    --size 640x480 --spp 16 --quiet > /dev/null
	$(POVCOMPARE) report $(B)/tests/report
	tests/report_check.sh $(B)/tests/report
	@echo "make check: all tests passed"

deps-check:
	scripts/deps.sh check browser

# The whole suite again, built with AddressSanitizer and UndefinedBehavior-
# Sanitizer (gcc), in its own build directory.  LeakSanitizer is on; leaks
# inside OpenCV's and OpenEXR's own start-up are suppressed by name
# (tests/lsan.supp), nothing of the project's.
SAN_FLAGS := -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all
check-sanitize: deps-check
	scripts/deps.sh sanitize
	ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
	$(MAKE) B=$(B)/sanitize OPT="-O1 -g -fno-math-errno" EXTRA="$(SAN_FLAGS)" \
	    ADAPTIVE_SCENES="scenes/bench/shadow-sharp.pov scenes/bench/specks.pov scenes/bench/glass-sharp.pov" test

check: deps-check
	$(MAKE) test

# The C library's own tests built with clang's MemorySanitizer, which finds
# reads of memory never written (a stats struct read before it was cleared
# reads garbage that ASan does not see).  Not the C++ tools: MemorySanitizer
# needs all the code it runs instrumented, OpenCV's and OpenEXR's too.
MSAN_FLAGS := -fsanitize=memory -fsanitize-memory-track-origins -fno-omit-frame-pointer
MSAN_BINS := $(B)/msan/tests/unit $(B)/msan/tests/test_reconstruct $(B)/msan/tests/test_adaptive \
             $(B)/msan/tests/replay_scene $(B)/msan/tests/replay_camera
# MemorySanitizer's runtime needs a memory layout some kernels do not give
# (high ASLR entropy): a probe program tells, and where it cannot run the
# target says so and checks nothing.
check-msan:
	scripts/deps.sh sanitize
	@mkdir -p $(B)/msan
	@echo 'int main(void) { return 0; }' > $(B)/msan/probe.c
	@if clang $(MSAN_FLAGS) $(B)/msan/probe.c -o $(B)/msan/probe && $(B)/msan/probe; then \
	    $(MAKE) check-msan-run; \
	else \
	    echo "make check-msan: MemorySanitizer cannot run on this machine (the probe above failed): nothing checked"; \
	fi

check-msan-run:
	$(MAKE) B=$(B)/msan CC=clang OPT="-O1 -g -fno-math-errno" EXTRA="$(MSAN_FLAGS)" $(MSAN_BINS)
	MSAN_OPTIONS=halt_on_error=1 $(B)/msan/tests/unit
	MSAN_OPTIONS=halt_on_error=1 $(B)/msan/tests/replay_scene tests/fuzz/seeds/scene tests/fuzz/regressions/fuzz_scene < /dev/null
	MSAN_OPTIONS=halt_on_error=1 $(B)/msan/tests/replay_camera tests/fuzz/seeds/camera tests/fuzz/regressions/fuzz_camera
	MSAN_OPTIONS=halt_on_error=1 $(B)/msan/tests/test_adaptive --reference-spp 2048 \
	    scenes/bench/shadow-sharp.pov scenes/bench/specks.pov scenes/bench/glass-sharp.pov
	MSAN_OPTIONS=halt_on_error=1 $(B)/msan/tests/test_reconstruct
	@echo "make check-msan: the library's tests passed under MemorySanitizer"

# ---------------------------------------------------------------- bench

$(B)/bench/bench_camera: libdof/bench/bench_camera.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) $< $(LIB_A) -lm -o $@

$(B)/bench/bench_edge_model: povcompare/bench/bench_edge_model.cpp $(B)/obj/pc/kernel.o $(B)/obj/pc/edgefit.o
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_PC) $(PKG_CV) $(filter-out %.hpp,$^) $(LIBS_CV) $(EXTRA) -o $@

# make bench: camera-ray generation alone, the edge model's cost, the corpus
# benchmark, and tracer throughput; everything lands in $(B)/bench/.
#
# The corpus benchmark (povcompare corpus, $(B)/bench/corpus/): every corpus
# scene at 640x480, and CORPUS_LARGE (scene names) again at 1280x960; libdof
# uniform and adaptive against POV-Ray's blur_samples N,N and its adaptive
# stop over a grid; fronts read at uniform libdof's 64-spp RMSE.
#
# Its budget, measured (2026-12-17, 2 cores shared with other jobs, load
# average 3-4): with these flags seed-spheres, seed-cornell and ladder-disk
# at 640x480 took 75, 179 and 76 s (references 18, 60 and 0 s: ladder-disk's
# is exact), seed-spheres at 1280x960 379 s; 12.0 min for the whole command.
# Extrapolated: ~12 scenes at the three's mean, 110 s, ~22 min, plus the
# 1280x960 scene, ~28 min on that loaded machine.  The same renders ran about
# 2x faster when it was idle (seed-spheres at 64 spp: doftrace 2.7 s alone,
# 5.8 s loaded; POV-Ray 9.7 s and 21.7 s).  Cut to fit, from the
# command's defaults: libdof's 256 spp (the fronts stop at 64), POV-Ray at
# N = 16, 64, 144 only, 4 of its 24 adaptive settings (min 4; max 64, 256;
# confidence 0.9; variance 1e-3, 1e-4), one run per time, references at
# 512 spp (8x the largest spp, not 16x), 1280x960 for seed-spheres alone, and
# the older ladder sweeps (ladder-disk is in the corpus; bench_camera,
# bench_edge_model and the throughput table stay).  The whole make bench took
# about 41 min (2026-12-24, 2 cores, with lighter work beside it) with
# reconstruct at 1, 4, 16, 64 spp and from the adaptive plan at 4, 16, 64.
CORPUS_SCENES ?= scenes/seed-spheres.pov scenes/seed-cornell.pov scenes/ladder-disk.pov \
                 $(wildcard scenes/bench/*.pov)
CORPUS_LARGE  ?= seed-spheres
CORPUS_FLAGS  ?= --spp 4,16,64 --adaptive-spp 4,16,64,256 --reconstruct-spp 1,4,16,64 \
                 --adaptive-reconstruct-spp 4,16,64 --povray-spp 16,64,144 \
                 --povray-grid min=4:max=64,256:conf=0.9:var=1e-3,1e-4 \
                 --reference-spp 512 --repeat 1 --threads 2 --extend 1
CORPUS_NOTE   ?= make bench trims this run to fit its budget of about 40 minutes on 2 cores \
                 (Makefile, CORPUS_FLAGS): libdof uniform at 4, 16 and 64 spp and adaptive at 4 to 256 \
                 (its RMSE at 64 is about that of uniform, so reading it there needs a point beyond), reconstruct at 1, 4, \
                 16 and 64 (up to 64 as uniform, so that it reads on scenes where it gains nothing; it keeps every sample: 40 bytes each, 3.1 GB at 1280 x 960 and 64 spp), reconstruct from the adaptive plan at 4, 16 and 64 (each libdof method once more at 4x its largest count where none of its renders reaches uniform'"'"'s 64-spp RMSE: --extend 1), POV-Ray at N = 16, 64, 144 \
                 and 4 of the 24 adaptive settings, one run per time, references at 512 spp, \
                 1280 x 960 for $(CORPUS_LARGE) only.
bench: deps-compare $(B)/bench/bench_camera
	$(MAKE) tools $(B)/bench/bench_edge_model
	$(B)/bench/bench_camera | tee $(B)/bench/camera.md
	$(B)/bench/bench_edge_model | tee $(B)/bench/edge_model.md
	$(call run_jobs,$(POVCOMPARE) corpus $(CORPUS_SCENES) --out $(B)/bench/corpus -L scenes \
	    --size 640x480 --size 1280x960:$(CORPUS_LARGE) $(CORPUS_FLAGS) --note '$(CORPUS_NOTE)',$(B)/bench/corpus)
	libdof/bench/throughput.sh $(B) | tee $(B)/bench/throughput.md

# The accuracy promise over 32 seeds of three ladders at 64 spp (README, "The
# accuracy promise"): per card the pass rate, the reading's mean and spread,
# and z's; tables in $(B)/calibration/.
CALIBRATION_SCENES ?= scenes/ladder-disk.pov scenes/ladder-square.pov scenes/ladder-wide.pov
calibration: tools
	@mkdir -p $(B)/calibration
	for s in $(CALIBRATION_SCENES); do \
	    tests/calibration.sh -b $(B) -n 32 $$s | tee $(B)/calibration/$$(basename $$s .pov).md || exit 1; \
	done

# The numerical-stability table (README, "Numerical stability").
stability: $(B)/tests/oracle
	@mkdir -p docs
	{ echo "# Numerical stability of libdof, against exact arithmetic"; echo; \
	  echo "Generated by \`make stability\` (tests/oracle/oracle.cpp explains every family and bound)."; \
	  echo; $(B)/tests/oracle; } > docs/stability.md

# ---------------------------------------------------------------- install

# The library, then the tools and the files scenes include, with the
# ladder scenes as examples (PREFIX/share/libdof, where the tools look).
# PREFIX/include/libdof/dof.h is the single-file drop-in (the same
# declarations and DOF_H guard as PREFIX/include/dof.h).  The closing note:
# how a program finds libdof.so.0 at run time (README, "Linking").
install: lib tools $(DIST_H)
	install -d $(DESTDIR)$(PREFIX)/include/libdof $(DESTDIR)$(PREFIX)/lib/pkgconfig \
	    $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(SHARE_DIR)
	install -m 755 $(DOFTRACE) $(POVCOMPARE) $(DESTDIR)$(PREFIX)/bin/
	install -m 644 $(SHARE_FILES) $(DESTDIR)$(SHARE_DIR)/
	install -m 644 libdof/include/dof.h libdof/include/dof_scene.h $(DESTDIR)$(PREFIX)/include/
	install -m 644 $(DIST_H) $(DESTDIR)$(PREFIX)/include/libdof/dof.h
	install -m 644 $(LIB_A) $(DESTDIR)$(PREFIX)/lib/libdof.a
	install -m 755 $(LIB_SO) $(DESTDIR)$(PREFIX)/lib/libdof.so.$(VERSION)
	ln -sf libdof.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libdof.so.$(SOMAJOR)
	ln -sf libdof.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libdof.so
	for pc in libdof libdof-scene; do \
	    sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' libdof/$$pc.pc.in \
	        > $(DESTDIR)$(PREFIX)/lib/pkgconfig/$$pc.pc || exit 1; \
	done
	@echo "libdof installed in $(DESTDIR)$(PREFIX).  A program linked with pkg-config's libdof finds"
	@echo "libdof.so.$(SOMAJOR) at run time after 'ldconfig' (as root) under a system prefix, or, under"
	@echo "any other, when linked with -Wl,-rpath,$(PREFIX)/lib; static links: README, \"Linking\"."

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/include/dof.h $(DESTDIR)$(PREFIX)/include/dof_scene.h \
	      $(DESTDIR)$(PREFIX)/include/libdof/dof.h \
	      $(DESTDIR)$(PREFIX)/lib/libdof.a $(DESTDIR)$(PREFIX)/lib/libdof.so* \
	      $(DESTDIR)$(PREFIX)/lib/pkgconfig/libdof.pc \
	      $(DESTDIR)$(PREFIX)/lib/pkgconfig/libdof-scene.pc \
	      $(DESTDIR)$(PREFIX)/bin/doftrace $(DESTDIR)$(PREFIX)/bin/povcompare \
	      $(addprefix $(DESTDIR)$(SHARE_DIR)/,$(notdir $(SHARE_FILES)))
	-rmdir $(DESTDIR)$(SHARE_DIR) 2>/dev/null
	-rmdir $(DESTDIR)$(PREFIX)/include/libdof 2>/dev/null

clean:
	rm -rf $(B)
