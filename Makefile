# fmp: the two commands of the README's quick start are `make demo` and `make test`.
#
#   make demo     install missing Debian packages, build, run the pipeline on the default sample
#   make test     install missing packages, build, run every test (ctest: unit + lit)
#   make build    configure and build (Release) into $(BUILD)
#   make deps     install missing Debian packages (scripts/deps.sh)
#   make goldens  regenerate the golden files of tests/lit (review them in the diff)
#   make plans    every sample's plan in $(OUT)/<sample>/ (pipelines/plans.mk, cached by make)
#   make study    the study (pipelines/Snakefile, docs/STUDIES.md): every sample's plan run in 1,000 sampled
#                 worlds against the baselines, the tolerance margins and design sweeps, their tables
#                 and plots written into docs/; cached by Snakemake (a second run does nothing)
#   make guarantees  every FREE or GUARANTEED plan of 50 generated tasks and 20 of the placement
#                 declaration (x1, x0.1) and of the samples
#                 (x1, x0.1, x0.01) in 1,000 worlds of each kind, with the position baseline (before a merge)
#   make bench    build and run the benchmarks (installs the benchmark peers, OMPL); the default
#                 setting takes well under 15 min on 2 cores; BENCH_FULL=1 the long setting of
#                 the issues (~3 h), BENCH_QUICK=1 the quick one, BENCH_ONLY=cspace,... a subset
#                 (bench/run.sh, docs/BENCHMARKS.md)
#   make fuzz     the long fuzz run of every artefact reader and the pipeline (FUZZ_CASES damaged inputs,
#                 default 20000, FUZZ_EDITS resealed edits, 6000, FUZZ_TASKS extreme tasks, 240; docs/ROBUSTNESS.md)
#   make sanitize build with AddressSanitizer + UBSan into $(BUILD)-asan, run every test and the fuzz corpus
#   make readme-picture  the demo's plan picture, copied to docs/peg-in-hole-plan.svg (the README's)
#   make format   clang-format every C++ file in place (.clang-format: Google style, 120 columns)
#   make format-check  list the files clang-format would change (scripts/format-check.sh; exit 1 if any)
#   make lint     clang-tidy + cppcheck (the tests need neither)
BUILD ?= build
JOBS ?= $(shell nproc)
SAMPLE ?= peg-in-hole
OUT ?= out

BENCH_FULL ?= 0
BENCH_QUICK ?= 0
BENCH_ONLY ?=

FUZZ_CASES ?= 20000
FUZZ_EDITS ?= 6000
FUZZ_TASKS ?= 240
FUZZ_SEED ?= 20261215
SANITIZE_FUZZ_CASES ?= 2000
SANITIZE_FUZZ_EDITS ?= 600
SANITIZE_FUZZ_TASKS ?= 24
# UBSan's vptr check is left out: CGAL's Arrangement_2 iterators downcast a DCEL face to the
# arrangement's Face type, of which the object is only a base (CGAL's design, in every cspace-build
# run), and a runtime suppression of it makes the C-space tests hundreds of times slower (the check
# takes the slow path at every downcast). Every other check of -fsanitize=undefined is on.
SANITIZE_FLAGS = -fsanitize=address,undefined -fno-sanitize=vptr -fno-sanitize-recover=undefined \
  -fno-omit-frame-pointer
# Sanitizer reports fail the run: UBSan aborts at the first one, ASan at any error (leaks included).
SANITIZE_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

.PHONY: all deps build configure test demo readme-picture goldens plans study guarantees bench fuzz sanitize format format-check lint clean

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
	@sed -n 's/^success: /execution in sampled worlds: success /p' $(OUT)/$(SAMPLE)/execute.txt
	@sed -n 's/^success: /position baseline in the same worlds: success /p' $(OUT)/$(SAMPLE)/baseline.txt
	@echo "outputs in $(OUT)/$(SAMPLE)/ (fmp-pb dump FILE shows any .pb as text)"
	@ls $(OUT)/$(SAMPLE)/*.svg 2>/dev/null | sed 's/^/pictures: /' || echo "pictures: none (render not built)"

readme-picture: build
	@$(MAKE) --no-print-directory -f pipelines/pipeline.mk TASK=samples/peg-in-hole/task.txtpb \
	  OUT=$(OUT)/peg-in-hole BIN=$(BUILD)/bin $(OUT)/peg-in-hole/plan.svg
	@cp $(OUT)/peg-in-hole/plan.svg docs/peg-in-hole-plan.svg
	@echo "docs/peg-in-hole-plan.svg: from $(OUT)/peg-in-hole/plan.svg"

goldens: build
	@scripts/regen-goldens.sh $(BUILD)/bin

plans: build
	@$(MAKE) --no-print-directory -f pipelines/plans.mk OUT=$(OUT) BIN=$(BUILD)/bin

study: build
	@snakemake -s pipelines/Snakefile --cores $(JOBS) --config bin=$(BUILD)/bin out=$(OUT)/study

GUARANTEE_TASKS ?= 50
GUARANTEE_PLACEMENT_TASKS ?= 20
GUARANTEE_WORLDS ?= 1000
guarantees: build
	@status=0; \
	python3 tests/guarantee/check_guarantees.py --bin $(BUILD)/bin --work $(BUILD)/guarantees/generated \
	  --generate $(GUARANTEE_TASKS) --gen-seed 20261215 --scales 1,0.1 --worlds $(GUARANTEE_WORLDS) \
	  --jobs $(JOBS) || status=1; \
	python3 tests/guarantee/check_guarantees.py --bin $(BUILD)/bin --work $(BUILD)/guarantees/placement \
	  --generate $(GUARANTEE_PLACEMENT_TASKS) --gen-seed 20270107 --declarations placement --scales 1,0.1 \
	  --worlds $(GUARANTEE_WORLDS) --jobs $(JOBS) || status=1; \
	python3 tests/guarantee/check_guarantees.py --bin $(BUILD)/bin --work $(BUILD)/guarantees/samples \
	  $(foreach s,$(wildcard samples/*/task.txtpb),--task $(s)) --scales 1,0.1,0.01 --worlds $(GUARANTEE_WORLDS) \
	  --jobs $(JOBS) || status=1; \
	exit $$status

fuzz: build
	@python3 tests/fuzz/fuzz.py --bin $(BUILD)/bin --cases $(FUZZ_CASES) --edits $(FUZZ_EDITS) \
	  --tasks $(FUZZ_TASKS) --seed $(FUZZ_SEED) --jobs $(JOBS) --work $(BUILD)/fuzz

sanitize: deps
	@cmake -S . -B $(BUILD)-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFMP_MIMALLOC=OFF -DFMP_STATIC_DEPS=OFF \
	  -DCMAKE_CXX_FLAGS="$(SANITIZE_FLAGS)" -DCMAKE_EXE_LINKER_FLAGS="$(SANITIZE_FLAGS)" \
	  > $(BUILD)-asan.configure.log 2>&1 || { cat $(BUILD)-asan.configure.log; exit 1; }
	@cmake --build $(BUILD)-asan -j$(JOBS)
	@cd $(BUILD)-asan && $(SANITIZE_ENV) ctest --output-on-failure -j$(JOBS)
	@$(SANITIZE_ENV) python3 tests/fuzz/fuzz.py --bin $(BUILD)-asan/bin --cases $(SANITIZE_FUZZ_CASES) \
	  --edits $(SANITIZE_FUZZ_EDITS) --tasks $(SANITIZE_FUZZ_TASKS) --seed $(FUZZ_SEED) --jobs $(JOBS) \
	  --work $(BUILD)-asan/fuzz --memory-limit-mb 0

bench:
	@scripts/deps.sh --bench
	@cmake -S . -B $(BUILD)-bench -DCMAKE_BUILD_TYPE=Release -DFMP_BUILD_BENCH=ON -DFMP_BUILD_TESTS=OFF
	@cmake --build $(BUILD)-bench -j$(JOBS)
	@BENCH_FULL=$(BENCH_FULL) BENCH_QUICK=$(BENCH_QUICK) BENCH_ONLY=$(BENCH_ONLY) bench/run.sh $(BUILD)-bench

format:
	@clang-format --style=file -i $$(git ls-files '*.cc' '*.h')

format-check:
	@scripts/format-check.sh

lint: configure
	@clang-tidy -p $(BUILD) --quiet $$(git ls-files 'src/*.cc' 'tools/*.cc') 2>/dev/null | grep -E 'warning|error' || true
	@cppcheck --quiet --enable=warning,performance --std=c++17 -I src $$(git ls-files 'src/*.cc' 'tools/*.cc')

clean:
	rm -rf $(BUILD) $(BUILD)-bench $(BUILD)-asan $(BUILD).configure.log $(BUILD)-asan.configure.log $(OUT)
