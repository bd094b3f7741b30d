# kinescape: thin wrapper over CMake/CTest. Every target installs missing Debian packages first.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE_FLAGS ?=
PROFILE ?= standard
export PROFILE

CLI := $(BUILD)/bin/kinescape

.PHONY: all build deps configure test test-all test-slow bench demo clean

all: build

deps:
	@scripts/install-deps

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# Fast suites (labels unit and validation); a filter that selects nothing is an error.
# Tests run two at a time with two threads each: OpenMP threads must sleep, not spin, when they wait,
# or oversubscribed cores stall each other (measured: 40x slower).
test: build
	cd $(BUILD) && OMP_WAIT_POLICY=passive ctest -LE slow --no-tests=error --output-on-failure -j $(JOBS)

test-slow: build
	cd $(BUILD) && OMP_WAIT_POLICY=passive ctest -L slow --no-tests=error --output-on-failure

test-all: build
	cd $(BUILD) && OMP_WAIT_POLICY=passive ctest --no-tests=error --output-on-failure -j $(JOBS)

demo: build
	$(CLI) demo

bench: build
	scripts/bench

clean:
	rm -rf $(BUILD)
