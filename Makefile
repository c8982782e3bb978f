# The two commands of the quick start, and their parts.
#   make demo   install deps, build, render the underwater shot to out/ (frames + mp4 + report.html)
#   make test   install deps, build, run every test
BUILD ?= build
JOBS ?= $(shell nproc)
FINRAY = $(BUILD)/app/finray
# CI=true (as .ci/run is run) builds with warnings as errors.
WERROR = $(if $(filter true,$(CI)),ON,OFF)

.PHONY: all deps configure build demo test bench goldens figures clean
all: build

deps:
	scripts/install-deps

configure: deps
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release -DFINRAY_WERROR=$(WERROR)

build: configure
	cmake --build $(BUILD) -j$(JOBS)

# The demo builds the finray executable alone, not the tests and benchmarks.
demo: configure
	cmake --build $(BUILD) -j$(JOBS) --target finray
	$(FINRAY) render scenes/underwater.json --out out/underwater --video out/underwater.mp4 --overwrite
	$(FINRAY) report scenes/underwater.json

# Every test; then each skipped test with its reason (scripts/skipped-tests).
test: build
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS); status=$$?; \
	  $(CURDIR)/scripts/skipped-tests Testing/Temporary/LastTest.log; exit $$status

# Regenerates the golden-image references after a deliberate change; review
# them as an image diff before committing.
goldens: build
	$(BUILD)/tests/golden_tool

# The thesis' figures: out/figures/fig_*.png and a contact sheet (docs/figures.md).
figures: build
	$(FINRAY) figures

bench: build
	bench/run $(BUILD)

clean:
	rm -rf $(BUILD)
