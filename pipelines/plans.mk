# Every sample's plan, with make's caching (pipelines/pipeline.mk per sample): `make plans`.
#
#   make -f pipelines/plans.mk [OUT=out] [BIN=build/bin] [PLAN_OPTIONS=...]
#
# Outputs in OUT/<sample>/ (see pipeline.mk), and OUT/plans.txt: one line per sample with its flag,
# arcs and cost, and for NON-GUARANTEED or NON-FEASIBLE the explanation.
OUT ?= out
BIN ?= build/bin
PLAN_OPTIONS ?=
SAMPLES := $(notdir $(patsubst %/,%,$(dir $(wildcard samples/*/task.txtpb))))

.PHONY: all $(SAMPLES)
all: $(OUT)/plans.txt

$(SAMPLES):
	@$(MAKE) --no-print-directory -f pipelines/pipeline.mk TASK=samples/$@/task.txtpb OUT=$(OUT)/$@ \
	  BIN=$(BIN) PLAN_OPTIONS='$(PLAN_OPTIONS)'

$(OUT)/plans.txt: $(SAMPLES)
	@for s in $(SAMPLES); do \
	  awk -v s=$$s '/^flag:/ {f = substr($$2, 11)} /^arcs:/ {a = $$2} /^cost_mm:/ {c = $$2} \
	    /^explanation:/ {sub(/^explanation: /, ""); e = "\n  " $$0} \
	    END {printf "%s: %s, %s arcs, cost %s mm%s\n", s, f, a, c, e}' $(OUT)/$$s/plan.summary; \
	done > $@.tmp && mv $@.tmp $@
	@cat $@
