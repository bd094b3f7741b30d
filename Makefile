# kinescape: thin wrapper over CMake/CTest. Every target installs missing Debian packages first.
BUILD   ?= build
JOBS    ?= $(shell nproc)
CMAKE_FLAGS ?=
PROFILE ?= standard
export PROFILE

CLI := $(BUILD)/bin/kinescape

.PHONY: all build deps configure test test-all test-slow bench demo clean cli figures validate paper table

all: build

deps:
	@scripts/install-deps

$(BUILD)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD) $(CMAKE_FLAGS)

configure: $(BUILD)/CMakeCache.txt

build: deps configure
	cmake --build $(BUILD) -j $(JOBS)

# Fast suites (labels unit and validation); a filter that selects nothing is an error.
test: build
	cd $(BUILD) && ctest -LE slow --no-tests=error --output-on-failure -j $(JOBS)

test-slow: build
	cd $(BUILD) && ctest -L slow --no-tests=error --output-on-failure

test-all: build
	cd $(BUILD) && ctest --no-tests=error --output-on-failure -j $(JOBS)

demo: build
	$(CLI) demo

bench: build
	scripts/bench

clean:
	rm -rf $(BUILD)

# Paper figures: figures/figN/figure.ini declares one; scripts/figure does the work.
#   make figN         run the cases (cached in data/cache/<key>), plot, check the claims
#   make figN-run     only the runs;  make figN-plot  only the plot (never runs a simulation)
#   make figN-check   only the checks (exit 1 when a claim fails);  make figN-status  which runs are done, in
#                     progress (their last progress line) or not started
# PROFILE=quick|standard|paper (default standard), FORCE=1 recomputes cached runs.
FORCE ?= 0
FIGURES := $(sort $(patsubst figures/%/figure.ini,%,$(wildcard figures/*/figure.ini)))
FIGURE = BUILD=$(BUILD) JOBS=$(JOBS) PROFILE=$(PROFILE) FORCE=$(FORCE) scripts/figure

cli: deps configure
	cmake --build $(BUILD) -j $(JOBS) --target kinescape_cli

fig%-run: cli
	$(FIGURE) fig$* run

fig%-plot: cli
	$(FIGURE) fig$* plot

fig%-check: cli
	$(FIGURE) fig$* check

fig%-status:
	$(FIGURE) fig$* status

fig%: cli
	$(FIGURE) fig$* all

figures: $(FIGURES)

# The escape-rate table data/escape_table/table.dat that `kinescape body` reads (standard profile).
table: cli
	BUILD=$(BUILD) JOBS=$(JOBS) scripts/escape-table

# Refresh the generated tables of paper.md from the figure outputs (never runs a simulation); BLOCKS=bench,timing
# refreshes only those kinds of block.
paper:
	scripts/paper paper.md $(BLOCKS)

validate: $(FIGURES:%=%-check)
