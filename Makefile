# The two entry points a newcomer needs: `make demo` and `make test`.
BUILD ?= build
JOBS  ?= 2

.PHONY: deps configure build demo test suite bench clean

deps:
	bash scripts/install-deps.sh

configure: deps
	bash scripts/configure.sh $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo

build: configure
	cmake --build $(BUILD) -j $(JOBS)

# The demo runs only the rigflow command (scripts/demo.sh), so only it and its libraries are
# built: 111 of the 202 source files; the tests, examples and benchmarks wait for `make test`.
demo: configure
	cmake --build $(BUILD) -j $(JOBS) --target rigflow
	bash scripts/demo.sh $(BUILD)

# The suite, 882 tests two at a time. The loader fuzzer's 60-second smoke (issue 8) runs in
# `make test-asan`, which has the sanitized clang build it needs: built inside `make test`, that
# build kept a newcomer's first `make test` waiting about five minutes longer (docs/build.md,
# "make test in a fresh clone").
test: build
	$(MAKE) --no-print-directory suite

bench: build
	bash scripts/bench.sh $(BUILD)

clean:
	rm -rf $(BUILD)

# Hardening (issue 8): the whole suite under ASan+UBSan, and the loader fuzzer.
# -O1 keeps the sanitized suite within a few times the normal run time (-O0 is ~10x slower).
SECONDS ?= 60
# The sanitized tests labelled `timing` (real time, the rig, the monitor and the browser:
# docs/hardening.md) run one at a time so they keep their margins; the others ASAN_TEST_JOBS
# at a time.
ASAN_TEST_JOBS ?= 2
ASAN_ENV = ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1
.PHONY: test-asan asan-configure asan-build asan-suite fuzz
test-asan: asan-build
	$(MAKE) --no-print-directory asan-suite
	bash scripts/fuzz.sh build-asan 60

# One sanitized build serves the suite and the fuzzer (RIGFLOW_FUZZ: the libraries carry its
# coverage counters). clang, not g++: the fuzzer needs it, and it compiles the sanitized files
# faster (docs/build.md).
asan-configure: deps
	CXX=clang++ bash scripts/configure.sh build-asan -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="-g1 -O1" \
	  -DRIGFLOW_SANITIZE=ON -DRIGFLOW_FUZZ=ON > /dev/null

asan-build: asan-configure
	cmake --build build-asan -j $(JOBS)

asan-suite:
	cd build-asan && $(ASAN_ENV) ctest --output-on-failure -LE timing -j $(ASAN_TEST_JOBS)
	cd build-asan && $(ASAN_ENV) ctest --output-on-failure -L timing -j 1

fuzz: asan-configure
	cmake --build build-asan -j $(JOBS) --target loader_fuzz
	bash scripts/fuzz.sh build-asan $(SECONDS)

suite:
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

# The fault-injected soak of the rig path (issue 8; docs/rig.md, "Soak"): emulator and
# `rigflow rt` on UDP loopback at 1 kHz for MINUTES minutes with random faults.
MINUTES ?= 10
.PHONY: soak
soak: configure
	cmake --build $(BUILD) -j $(JOBS) --target rigflow
	bash scripts/soak.sh --minutes $(MINUTES) --build $(BUILD)

# The papers' figures (issue 6): PNG, SVG and the CSV of each figure's series under figures/
# (examples/figures/README.md).
.PHONY: figures
figures: build
	bash examples/figures/make_figures.sh --build $(BUILD) --out figures
