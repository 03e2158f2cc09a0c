# The README's entry points. Each target installs what is missing, configures and builds first.
#   make demo       build (Release) and run sketch2graph on the samples
#   make test       build and run every test with ctest
#   make test-asan  the tests under AddressSanitizer + UndefinedBehaviorSanitizer (build/asan)
#   make bench      build and run the benchmarks, writing docs/benchmarks.md
#   make fuzz       build the libFuzzer targets (Clang) and run each FUZZ_SECONDS (default 60)
# PRESET=ci turns warnings into errors (what .ci/run uses).

PRESET ?= release
JOBS   ?= $(shell nproc)
BUILD_DIR_release := build/release
BUILD_DIR_ci      := build/release
BIN := $(BUILD_DIR_$(PRESET))/tools/sketchnav/sketchnav

.PHONY: deps configure build demo test test-asan bench fuzz clean

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake --preset $(PRESET) >/dev/null

build: configure
	@cmake --build --preset $(PRESET) -j $(JOBS)

demo: build
	@scripts/demo.sh $(BIN)

test: build
	@ctest --preset $(PRESET) -j $(JOBS)

test-asan: deps
	@cmake --preset asan >/dev/null
	@cmake --build --preset asan -j $(JOBS)
	@ctest --preset asan -j $(JOBS)

bench: deps
	@cmake --preset bench >/dev/null
	@cmake --build --preset bench -j $(JOBS)
	@scripts/bench.sh build/bench

FUZZ_SECONDS ?= 60
fuzz: deps
	@scripts/fuzz.sh $(FUZZ_SECONDS)

clean:
	rm -rf build
