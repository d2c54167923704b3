# The fmp pipeline as make rules: every artefact lists the tool binary that makes it among its
# prerequisites, so rebuilding one tool reruns exactly the stages after it, and an unchanged
# stage is not rerun.
#
#   make -f pipelines/pipeline.mk TASK=samples/l-peg/task.txtpb [OUT=out/l-peg] [BIN=build/bin]
#
# Outputs in OUT: task-check.txt, cspace.pb, graph.pb, plan.pb, commands.pb (cmd-gen, with the
# motions in words in commands.explain; a NON-FEASIBLE plan stops the pipeline there), their text dumps (*.txt, doubles at
# 9 significant digits) and summaries (*.summary), the plan's story (plan.explain: plan-synth
# --explain), and the pictures (*.svg) when `render` exists. PLAN_OPTIONS are passed to plan-synth
# (e.g. PLAN_OPTIONS='--uncertainty-scale 0.1'); changing them does not rerun it by itself (make
# compares files, not variables): use another OUT or delete plan.pb.
TASK ?= samples/peg-in-hole/task.txtpb
OUT ?= out/$(notdir $(patsubst %/,%,$(dir $(TASK))))
BIN ?= build/bin
PLAN_OPTIONS ?=

ARTEFACTS := $(OUT)/task-check.txt $(OUT)/cspace.pb $(OUT)/graph.pb $(OUT)/plan.pb $(OUT)/commands.pb
TEXTS := $(OUT)/cspace.txt $(OUT)/graph.txt $(OUT)/plan.txt $(OUT)/commands.txt \
         $(OUT)/cspace.summary $(OUT)/graph.summary $(OUT)/plan.summary $(OUT)/plan.explain \
         $(OUT)/commands.explain
PICTURES :=
ifneq ($(wildcard $(BIN)/render),)
PICTURES += $(OUT)/slices.svg $(OUT)/plan.svg
endif

.PHONY: all pictures
all: $(ARTEFACTS) $(TEXTS) $(PICTURES)
pictures: $(PICTURES)

$(OUT):
	@mkdir -p $@

$(OUT)/task-check.txt: $(TASK) $(BIN)/task-check | $(OUT)
	$(BIN)/task-check $(TASK) > $@.tmp && mv $@.tmp $@

$(OUT)/cspace.pb: $(TASK) $(BIN)/cspace-build $(OUT)/task-check.txt
	$(BIN)/cspace-build $(TASK) -o $@

$(OUT)/graph.pb: $(OUT)/cspace.pb $(BIN)/graph-build
	$(BIN)/graph-build $< -o $@

# plan-synth exits 6 when no path exists: that is a result (the plan says NON_FEASIBLE), not a
# failure of the pipeline. The plan's story is written by the same run.
$(OUT)/plan.pb: $(TASK) $(OUT)/cspace.pb $(OUT)/graph.pb $(BIN)/plan-synth
	$(BIN)/plan-synth $(TASK) $(OUT)/cspace.pb $(OUT)/graph.pb -o $@ --explain $(PLAN_OPTIONS) \
	  > $(OUT)/plan.explain.tmp || test $$? -eq 6
	mv $(OUT)/plan.explain.tmp $(OUT)/plan.explain

$(OUT)/plan.explain: $(OUT)/plan.pb

# The motion commands, and the motions in words from the same run. cmd-gen refuses a NON-FEASIBLE
# plan (exit 2: no arcs to command), so the pipeline stops there for such a task.
$(OUT)/commands.pb: $(OUT)/plan.pb $(OUT)/cspace.pb $(BIN)/cmd-gen
	$(BIN)/cmd-gen $< --cspace $(OUT)/cspace.pb -o $@ --explain > $(OUT)/commands.explain.tmp
	mv $(OUT)/commands.explain.tmp $(OUT)/commands.explain

$(OUT)/commands.explain: $(OUT)/commands.pb

$(OUT)/%.txt: $(OUT)/%.pb $(BIN)/fmp-pb
	$(BIN)/fmp-pb dump $< --precision 9 -o $@

$(OUT)/%.summary: $(OUT)/%.pb $(BIN)/fmp-pb
	$(BIN)/fmp-pb summary $< -o $@

$(OUT)/slices.svg: $(OUT)/cspace.pb $(BIN)/render
	$(BIN)/render slices $< -o $@

$(OUT)/plan.svg: $(OUT)/plan.pb $(BIN)/render
	$(BIN)/render plan $< -o $@
