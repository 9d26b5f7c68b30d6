# quatrot: rotate 3D assets from the command line.
#
#	make			install missing Debian packages, build ./quatrot
#	make check		unit and CLI tests: normal, ASan+UBSan, scalar-only
#	make test-memcheck	CLI and corpus tests under valgrind (CI runs it)
#	make bench		kernel throughput against memcpy
#	make demo		run quatrot on the samples in data/ (and draw
#				data/preview.png)
#	make install		PREFIX (/usr/local) and DESTDIR honoured
#	make uninstall, make clean
#
# CFLAGS, CPPFLAGS and LDFLAGS belong to the user; the project's own flags
# are kept apart so that overriding CFLAGS keeps the warnings.

CC	?= cc
CXX	?= c++
CXXFLAGS ?= -O2 -g
PREFIX	?= /usr/local
BINDIR	 = $(PREFIX)/bin
MANDIR	 = $(PREFIX)/share/man/man1
CFLAGS	?= -O2 -g

# VARIANT selects the build: release, asan (AddressSanitizer and UBSan)
# or scalar (no SIMD kernel built).  Each builds into its own folder.
VARIANT	?= release
OUT	 = build/$(VARIANT)

WARN	 = -Wall -Wextra -Wpedantic -Wshadow -Wcast-qual -Wstrict-prototypes \
	   -Wmissing-prototypes -Wundef -Wpointer-arith -Wvla -Wformat=2 \
	   -Winit-self -Wwrite-strings -Wredundant-decls -Wswitch-enum \
	   -Wdouble-promotion -Wfloat-conversion
ifeq ($(CI),true)
WARN	+= -Werror
WERROR	 = -Werror
endif

QR_CPPFLAGS = $(QR_INCLUDES) -D_GNU_SOURCE
QR_CFLAGS   = -std=c11 $(WARN) -ffp-contract=off -fno-math-errno
QR_CXXFLAGS = -std=c++17 -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off
QR_LDLIBS   = $(QR_LIBS) $(QR_MESH_LIBS)

ifeq ($(VARIANT),asan)
SANITIZE    = -O1 -g -fno-omit-frame-pointer \
	      -fsanitize=address,undefined -fno-sanitize-recover=undefined
QR_CFLAGS  += $(SANITIZE)
QR_CXXFLAGS += $(SANITIZE)
QR_LDFLAGS += -fsanitize=address,undefined
endif

include src/sources.mk

ARCH	:= $(shell $(CC) -dumpmachine 2>/dev/null | cut -d- -f1)
ifeq ($(VARIANT),scalar)
QR_CPPFLAGS += -DQR_SCALAR_ONLY
ISA_C	 =
else ifeq ($(ARCH),x86_64)
ISA_C	 = $(QR_KERNEL_ISA_C)
endif

CORE_SRC = $(addprefix src/,$(QR_CORE_ALL_C) $(ISA_C))
CORE_CXX = $(addprefix src/,$(QR_CORE_CXX))
GLTF_SRC = $(addprefix src/,$(QR_GLTF_CXX) $(QR_MESH_CXX))
CORE_OBJ = $(CORE_SRC:src/%.c=$(OUT)/%.o) $(CORE_CXX:src/%.cpp=$(OUT)/%.o) \
	   $(GLTF_SRC:src/%.cpp=$(OUT)/%.o)

UNIT_TESTS = test_quat test_kernel test_parse test_formats test_json_splice \
	     test_gltf_load test_preview test_mesh
UNIT_BIN   = $(UNIT_TESTS:%=$(OUT)/%)

# Debian packages the build and the tests need, each found by pkg-config
# (libraries) or by its command (tools); see the deps target.
SUDO	:= $(shell [ "$$(id -u)" = 0 ] || echo sudo)

.PHONY: all deps deps-python deps-node check test test-unit test-cli \
	test-corpus test-gltf test-install test-faults test-memcheck \
	test-convert \
	deps-valgrind deps-clang fuzz-short \
	lint-man bench demo install uninstall clean

all: deps quatrot

# Checks each dependency (pkg-config for libraries, the command for tools)
# and installs, in one apt-get call, whatever is missing.
deps:
	@missing=; \
	command -v pkg-config >/dev/null || missing="$$missing pkg-config"; \
	pkg-config --exists cmocka 2>/dev/null || missing="$$missing libcmocka-dev"; \
	pkg-config --exists tinygltf 2>/dev/null || missing="$$missing libtinygltf-dev"; \
	pkg-config --exists nlohmann_json 2>/dev/null || missing="$$missing nlohmann-json3-dev"; \
	pkg-config --exists draco 2>/dev/null || missing="$$missing libdraco-dev"; \
	pkg-config --exists openmesh 2>/dev/null || missing="$$missing libopenmesh-dev"; \
	pkg-config --exists stb 2>/dev/null || missing="$$missing libstb-dev"; \
	[ -f /usr/include/meshoptimizer.h ] || missing="$$missing libmeshoptimizer-dev"; \
	command -v mandoc >/dev/null || missing="$$missing mandoc"; \
	command -v python3 >/dev/null || missing="$$missing python3 python3-pip"; \
	if [ -n "$$missing" ]; then \
		echo "make: installing Debian packages:$$missing"; \
		$(SUDO) apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq \
		    --no-install-recommends $$missing >/dev/null || exit 1; \
	fi

# The glTF harness runs the Khronos glTF-Validator, pinned in
# tests/gltf/package-lock.json, under Node; glTF-Transform with its Draco
# encoder (pinned there too) writes one of the synthetic assets.
deps-node: deps
	@command -v node >/dev/null && command -v npm >/dev/null || { \
		echo "make: installing Debian packages: nodejs npm"; \
		$(SUDO) apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq \
		    --no-install-recommends nodejs npm >/dev/null || exit 1; }
	@[ -d tests/gltf/node_modules/gltf-validator ] && \
	    [ -d tests/gltf/node_modules/draco3dgltf ] && \
	    [ -d tests/gltf/node_modules/@gltf-transform/extensions ] || \
		(cd tests/gltf && npm ci --no-audit --no-fund --loglevel=error)

# The corpus checker's one dependency, numpy, from PyPI when missing.
deps-python: deps
	@python3 -c 'import numpy' 2>/dev/null || { \
		echo "make: installing numpy with pip"; \
		python3 -m pip install -q numpy || exit 1; }
	@python3 -c 'import trimesh, plyfile' 2>/dev/null || { \
		echo "make: installing trimesh and plyfile with pip (the conversion check reads with them)"; \
		python3 -m pip install -q trimesh plyfile || exit 1; }
	@python3 -c 'import DracoPy' 2>/dev/null || { \
		echo "make: installing DracoPy with pip (the glTF harness decodes Draco with it)"; \
		python3 -m pip install -q DracoPy || exit 1; }

quatrot: $(OUT)/quatrot
	cp $(OUT)/quatrot $@

CLI_OBJ = $(QR_CLI_C:%.c=$(OUT)/%.o)

$(OUT)/quatrot: $(CLI_OBJ) $(CORE_OBJ)
	$(CXX) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ $(QR_LDLIBS) $(LDLIBS)


$(OUT)/%.o: src/%.c | $(OUT)
	@mkdir -p $(@D)
	$(CC) $(QR_CPPFLAGS) $(CPPFLAGS) $(QR_CFLAGS) \
	    $(ISA_FLAGS_$(notdir $*)) $(CFLAGS) -MMD -MP -c -o $@ $<

$(OUT)/%.o: src/%.cpp | $(OUT)
	@mkdir -p $(@D)
	$(CXX) $(QR_CPPFLAGS) $(CPPFLAGS) $(QR_CXXFLAGS) $(WERROR) $(CXXFLAGS) \
	    -MMD -MP -c -o $@ $<

$(OUT)/tests/%.o: tests/%.cpp | $(OUT)
	$(CXX) $(QR_CPPFLAGS) $(CPPFLAGS) $(QR_CXXFLAGS) $(WERROR) $(CXXFLAGS) \
	    $$(pkg-config --cflags cmocka) -MMD -MP -c -o $@ $<

# The glTF loader, with libdraco linked beside it: a Draco GLB and a plain
# GLB load in one process, and no plain tinygltf symbol may be linked in.
$(OUT)/test_gltf_load: $(OUT)/tests/test_gltf_load.o $(CORE_OBJ)
	$(CXX) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ \
	    $$(pkg-config --libs cmocka draco) $(QR_LDLIBS) $(LDLIBS)
	@if nm -C $@ | grep -q ' [TWVtwv] tinygltf::' || \
	    ldd $@ | grep -q libtinygltf; then \
		echo "$@: plain tinygltf linked in"; rm -f $@; exit 1; fi

# The in-place JSON editor the glTF writer uses, tested on its own.
$(OUT)/test_json_splice: $(OUT)/tests/test_json_splice.o \
    $(OUT)/gltf/write/json_splice.o
	$(CXX) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ $$(pkg-config --libs cmocka) \
	    $(LDLIBS)

$(OUT)/tests/%.o: tests/%.c | $(OUT)
	$(CC) $(QR_CPPFLAGS) $(CPPFLAGS) $(QR_CFLAGS) $(CFLAGS) \
	    $$(pkg-config --cflags cmocka) -MMD -MP -c -o $@ $<

$(OUT)/test_%: $(OUT)/tests/test_%.o $(CORE_OBJ)
	$(CXX) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ $$(pkg-config --libs cmocka) \
	    $(QR_LDLIBS) $(LDLIBS)

$(OUT)/bench_e2e: $(OUT)/tests/bench_e2e.o
	$(CC) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(OUT)/bench_floor: $(OUT)/tests/bench_floor.o
	$(CXX) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ $(LDLIBS)

$(OUT)/bench_kernel: $(OUT)/tests/bench_kernel.o $(CORE_OBJ)
	$(CXX) $(QR_LDFLAGS) $(LDFLAGS) -o $@ $^ $(QR_LDLIBS) $(LDLIBS)

$(OUT):
	mkdir -p $(OUT)/tests

# The full suite: the release, sanitizer and scalar-only builds, each
# running every unit and CLI test, the glTF harness on the first two, the
# fuzz corpus replay and an install into a scratch folder.  The builds go
# side by side on every core (JOBS), then the suites do, each suite's
# output printed whole when it ends; a failed suite fails the check, and
# the last line says how many suites passed and how many were skipped.
JOBS	?= $(shell nproc 2>/dev/null || echo 2)
VARIANTS = release asan scalar
SUITES	 = $(VARIANTS:%=suite-%) suite-gltf-release suite-gltf-asan \
	   suite-fuzz suite-faults suite-install
PARALLEL = $(MAKE) --no-print-directory -j$(JOBS) --output-sync=target

check: deps deps-python deps-node lint-man
	@echo "== corpus checker self-test"
	@python3 tests/corpus/check.py --self-test
	@echo "== glTF harness self-test"
	@cd tests/gltf && python3 -B -m unittest -q test_harness
	@echo "== building $(VARIANTS) on $(JOBS) jobs"
	@t0=$$(date +%s); $(PARALLEL) $(VARIANTS:%=build-%) && \
	echo "builds: done in $$(( $$(date +%s) - t0 )) s"
	@rm -rf build/suites && mkdir -p build/suites
	@$(PARALLEL) -k $(SUITES); status=$$?; \
	passed=$$(ls build/suites | grep -c '\.passed$$'); \
	failed=$$(ls build/suites | grep -c '\.failed$$'); \
	echo "suites: $$passed passed, $$failed failed"; \
	[ -d "$(CORPUS)" ] || echo "make check: 5 corpus suites skipped" \
	    "(corpus check x3, glTF corpus x2): $(CORPUS) absent"; \
	[ $$status = 0 ] && [ $$failed = 0 ]

.PHONY: $(VARIANTS:%=build-%) $(SUITES)

# Everything a variant's suites run, built before any suite starts.
$(VARIANTS:%=build-%): build-%: deps
	@$(MAKE) --no-print-directory VARIANT=$* build/$*/quatrot \
	    $(UNIT_TESTS:%=build/$*/%)

# Each suite leaves build/suites/NAME.passed or NAME.failed behind and
# says how long it took (CI has a time budget; this shows where it goes).
SUITE_START  = t0=$$(date +%s);
SUITE_RESULT = && { touch build/suites/$@.passed; \
	echo "$@: passed in $$(( $$(date +%s) - t0 )) s"; } || \
	{ touch build/suites/$@.failed; \
	echo "$@: FAILED after $$(( $$(date +%s) - t0 )) s"; exit 1; }
# The scalar-only build differs from the release build in its kernel
# alone: its suite leaves out the conversion check, which turns meshes
# through the same kernels the CLI cases and the corpus check exercise.
SUITE_TESTS_scalar = test-unit test-cli test-corpus
$(VARIANTS:%=suite-%): suite-%:
	@$(SUITE_START) $(MAKE) --no-print-directory VARIANT=$* \
	    $(or $(SUITE_TESTS_$*),test) $(SUITE_RESULT)
suite-gltf-release suite-gltf-asan: suite-gltf-%:
	@$(SUITE_START) $(MAKE) --no-print-directory VARIANT=$* test-gltf $(SUITE_RESULT)
suite-fuzz:
	@echo "== fuzz corpus replay (gcc, ASan+UBSan)"
	@$(SUITE_START) $(MAKE) --no-print-directory -s -f tests/fuzz/Makefile.fuzz \
	    replay-gcc $(SUITE_RESULT)
suite-install:
	@$(SUITE_START) $(MAKE) --no-print-directory test-install $(SUITE_RESULT)
suite-faults:
	@$(SUITE_START) $(MAKE) --no-print-directory VARIANT=release test-faults $(SUITE_RESULT)

# A disk that fills in the middle of a write (a small tmpfs, mounted when
# run as root) and SIGKILL in the middle of one.
test-faults: $(OUT)/quatrot
	@echo "== fault tests ($(VARIANT))"
	@QUATROT=$(OUT)/quatrot sh tests/faults/run.sh

# The CLI cases and the corpus check once more, each run of quatrot under
# valgrind's memcheck: no memory error and no definite leak.  The cases
# run on every core; each corpus file is rotated three ways (identity,
# general with --verify, quarter-turn) rather than seven.  On CI's two
# cores it took 1492 s before both (820 s of it the cases on one core),
# so .ci/run runs it after make check rather than make check itself.
test-memcheck: $(OUT)/quatrot deps-valgrind
	@echo "== CLI tests and corpus check under memcheck ($(VARIANT))"
	@QUATROT_UNDER_MEMCHECK=$$(pwd)/$(OUT)/quatrot \
	    QUATROT=tests/faults/memcheck.sh CLI_MEMCHECK=1 CLI_JOBS=$(JOBS) \
	    sh tests/cli/run.sh
	@QUATROT_UNDER_MEMCHECK=$$(pwd)/$(OUT)/quatrot python3 \
	    tests/corpus/check.py tests/faults/memcheck.sh --corpus $(CORPUS) \
	    --fewer-runs -j $(JOBS)

deps-valgrind:
	@command -v valgrind >/dev/null || { \
		echo "make: installing Debian packages: valgrind"; \
		$(SUDO) apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq \
		    --no-install-recommends valgrind >/dev/null || exit 1; }

# clang with its libFuzzer and sanitizer runtimes (Debian 12: clang-14;
# libclang-rt-dev holds the runtimes), for tests/fuzz/Makefile.fuzz:
# checked by linking an empty fuzz target.
deps-clang:
	@echo 'int LLVMFuzzerTestOneInput(void) { return 0; }' | \
	    clang -fsanitize=fuzzer,address -x c -o /dev/null - \
	    2>/dev/null || { \
		echo "make: installing Debian packages: clang libclang-rt-dev"; \
		$(SUDO) apt-get update -qq && \
		DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq \
		    --no-install-recommends clang libclang-rt-dev >/dev/null || \
		    exit 1; }

# Each fuzz harness for FUZZ_SHORT seconds (default 30), one line of
# figures each: a crash, a leak or a broken invariant fails.  .ci/run
# runs it, so that a regression in a parser shows at the next push.
FUZZ_SHORT ?= 30
fuzz-short: deps deps-clang
	@echo "== fuzz harnesses, $(FUZZ_SHORT) s each"
	@mkdir -p build
	@$(MAKE) --no-print-directory -f tests/fuzz/Makefile.fuzz -j$(JOBS) all \
	    >build/fuzz-build.log 2>&1 || { tail -n 20 build/fuzz-build.log; \
	    exit 1; }
	@$(MAKE) --no-print-directory -f tests/fuzz/Makefile.fuzz fuzz-short \
	    FUZZ_SHORT=$(FUZZ_SHORT)

# install and uninstall into a scratch DESTDIR, checking what lands where.
test-install: all
	@echo "== install and uninstall (DESTDIR, PREFIX)"
	@d=$$(mktemp -d /tmp/quatrot-install.XXXXXX); \
	$(MAKE) --no-print-directory -s install DESTDIR=$$d PREFIX=/opt/qr && \
	test -x $$d/opt/qr/bin/quatrot && \
	test -f $$d/opt/qr/share/man/man1/quatrot.1 && \
	$$d/opt/qr/bin/quatrot -V >/dev/null && \
	$(MAKE) --no-print-directory -s uninstall DESTDIR=$$d PREFIX=/opt/qr && \
	test ! -e $$d/opt/qr/bin/quatrot && \
	test ! -e $$d/opt/qr/share/man/man1/quatrot.1; \
	status=$$?; rm -rf $$d; \
	if [ $$status = 0 ]; then echo "install: 1 passed, 0 failed"; \
	else echo "install: 0 passed, 1 failed"; fi; exit $$status

test: test-unit test-cli test-corpus test-convert

test-unit: $(UNIT_BIN)
	@set -e; for t in $(UNIT_BIN); do echo "== $$t"; $$t; done

test-cli: $(OUT)/quatrot deps-python
	@echo "== CLI tests ($(VARIANT))"
	@QUATROT=$(OUT)/quatrot sh tests/cli/run.sh
	@QUATROT=$(OUT)/quatrot sh tests/man_examples.sh man/quatrot.1

# Conversions between OBJ, PLY, OFF, STL and GLB of the samples of data/,
# of meshes trimesh writes and of the small OBJ and PLY files of the
# corpus (skipped, with a message, where it is absent), each output read back by plyfile, trimesh
# or the checker's own parsing and compared with numpy's rotation; each GLB
# through the Khronos validator.
test-convert: $(OUT)/quatrot deps-python
	@echo "== conversion check ($(VARIANT))"
	@python3 tests/convert/check.py $(OUT)/quatrot $(CORPUS)

# Every file of ../shared/corpus/obj and ply rotated and checked by an
# independent reader, and every file of bad/ refused; skipped, with a
# message, where the corpus is absent.
CORPUS	?= ../shared/corpus
test-corpus: $(OUT)/quatrot
	@echo "== corpus check ($(VARIANT))"
	@python3 tests/corpus/check.py $(OUT)/quatrot --corpus $(CORPUS)

# The glTF harness over ../shared/corpus/gltf (every valid asset in bake,
# root and local mode, every bad one refused) and over the synthetic
# assets of tests/gltf/synthetic.py (the rules no corpus asset exercises):
# validator, world-space and JSON-diff checks; make check runs it on the
# release and sanitizer builds.
GLTF_CHECK_FLAGS ?= -j 2
test-gltf: $(OUT)/quatrot deps-node deps-python
	@echo "== glTF check ($(VARIANT))"
	@python3 tests/gltf/check.py $(OUT)/quatrot --corpus $(CORPUS) \
	    $(GLTF_CHECK_FLAGS)
	@echo "== glTF check, synthetic assets ($(VARIANT))"
	@d=$$(mktemp -d /tmp/quatrot-synthetic.XXXXXX) && \
	python3 tests/gltf/synthetic.py $$d && \
	python3 tests/gltf/check.py $(OUT)/quatrot --corpus $$d \
	    $(GLTF_CHECK_FLAGS); status=$$?; rm -rf $$d; exit $$status

lint-man:
	@echo "== man page lint"
	@mandoc -Tlint -W warning man/quatrot.1
	@echo "man/quatrot.1: mandoc -Tlint clean"
	@echo "== README Layout against the tree"
	@python3 tests/layout.py README.md

# Kernel throughput, then whole files against cp(1).  The meshes are
# written to BENCH_DIR (default: a fresh folder under /tmp) and removed.
bench: deps deps-python $(OUT)/bench_kernel $(OUT)/bench_e2e $(OUT)/bench_floor \
    $(OUT)/quatrot
	$(OUT)/bench_kernel
	@dir=$${BENCH_DIR:-$$(mktemp -d /tmp/quatrot-bench.XXXXXX)}; \
	$(OUT)/bench_e2e $(OUT)/quatrot "$$dir" $(OUT)/bench_floor; \
	status=$$?; \
	[ -n "$$BENCH_DIR" ] || rm -rf "$$dir"; exit $$status

# Planted bugs (tests/mutate/bugs.txt), one at a time in a scratch copy
# of the tree, each against the fastest suite that should catch it: a
# table of bug -> caught by / SURVIVED.  Slow; not part of make check.
# MUTATE=REGEX picks bugs by name.
.PHONY: mutate
mutate: deps deps-python deps-node
	@sh tests/mutate/run.sh $(MUTATE)

demo: all
	sh tests/demo.sh ./quatrot

install: all
	install -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(MANDIR)
	install -m 755 quatrot $(DESTDIR)$(BINDIR)/quatrot
	install -m 644 man/quatrot.1 $(DESTDIR)$(MANDIR)/quatrot.1

uninstall:
	rm -f $(DESTDIR)$(BINDIR)/quatrot $(DESTDIR)$(MANDIR)/quatrot.1

clean:
	rm -rf build quatrot

-include $(shell find build -name '*.d' 2>/dev/null)
