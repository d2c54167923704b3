# fmp: the two commands of the README's quick start are `make demo` and `make test`.
#
#   make demo     install missing Debian packages, build, run the pipeline on the default sample
#   make test     install missing packages, build, run every test (ctest: unit + lit)
#   make build    configure and build (Release) into $(BUILD)
#   make deps     install missing Debian packages (scripts/deps.sh)
#   make goldens  regenerate the golden files of tests/lit (review them in the diff)
#   make plans    every sample's plan in $(OUT)/<sample>/ (pipelines/plans.mk, cached by make)
#   make bench    build and run the benchmarks (installs the benchmark peers, OMPL)
#   make format / make lint   clang-format / clang-tidy + cppcheck (the tests do not need them)
BUILD ?= build
JOBS ?= $(shell nproc)
SAMPLE ?= peg-in-hole
OUT ?= out

.PHONY: all deps build configure test demo goldens plans bench format lint clean

all: build

deps:
	@scripts/deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=Release > $(BUILD).configure.log 2>&1 || \
	  { cat $(BUILD).configure.log; exit 1; }

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

test: build
	@cd $(BUILD) && ctest --output-on-failure -j$(JOBS)

demo: build
	@$(MAKE) --no-print-directory -f pipelines/pipeline.mk TASK=samples/$(SAMPLE)/task.txtpb \
	  OUT=$(OUT)/$(SAMPLE) BIN=$(BUILD)/bin
	@echo
	@sed -n 's/^flag: /plan: /p; s/^cost_mm: /cost (mm): /p' $(OUT)/$(SAMPLE)/plan.summary
	@echo "outputs in $(OUT)/$(SAMPLE)/ (fmp-pb dump FILE shows any .pb as text)"
	@ls $(OUT)/$(SAMPLE)/*.svg 2>/dev/null | sed 's/^/pictures: /' || echo "pictures: none (render not built)"

goldens: build
	@scripts/regen-goldens.sh $(BUILD)/bin

plans: build
	@$(MAKE) --no-print-directory -f pipelines/plans.mk OUT=$(OUT) BIN=$(BUILD)/bin

bench:
	@scripts/deps.sh --bench
	@cmake -S . -B $(BUILD)-bench -DCMAKE_BUILD_TYPE=Release -DFMP_BUILD_BENCH=ON -DFMP_BUILD_TESTS=OFF
	@cmake --build $(BUILD)-bench -j$(JOBS)
	@bench/run.sh $(BUILD)-bench

format:
	@clang-format -i $$(git ls-files '*.cc' '*.h')

lint: configure
	@clang-tidy -p $(BUILD) --quiet $$(git ls-files 'src/*.cc' 'tools/*.cc') 2>/dev/null | grep -E 'warning|error' || true
	@cppcheck --quiet --enable=warning,performance --std=c++17 -I src $$(git ls-files 'src/*.cc' 'tools/*.cc')

clean:
	rm -rf $(BUILD) $(BUILD)-bench $(BUILD).configure.log $(OUT)
