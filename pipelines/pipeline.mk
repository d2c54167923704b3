# The fmp pipeline as make rules: every artefact lists the tool binary that makes it among its
# prerequisites, so rebuilding one tool reruns exactly the stages after it, and an unchanged
# stage is not rerun.
#
#   make -f pipelines/pipeline.mk TASK=samples/l-peg/task.txtpb [OUT=out/l-peg] [BIN=build/bin]
#
# Outputs in OUT: task-check.txt, cspace.pb, graph.pb, plan.pb, commands.pb (cmd-gen, with the
# motions in words in commands.explain; a NON-FEASIBLE plan stops the pipeline there), their text dumps (*.txt, doubles at
# 9 significant digits) and summaries (*.summary), the plan's story (plan.explain: plan-synth
# --explain), the commands run in sampled worlds (trace.pb and its report execute.txt: execute
# EXECUTE_OPTIONS, default 200 trials, seed 1, the first 3 kept), the position baseline in the same
# worlds (baseline.txt), and the pictures (*.svg: the
# slices, the plan, the trials' final positions, the first trial's animation) when `render`
# exists. PLAN_OPTIONS are passed to plan-synth
# (e.g. PLAN_OPTIONS='--uncertainty-scale 0.1'); changing them does not rerun it by itself (make
# compares files, not variables): use another OUT or delete plan.pb.
TASK ?= samples/peg-in-hole/task.txtpb
OUT ?= out/$(notdir $(patsubst %/,%,$(dir $(TASK))))
BIN ?= build/bin
PLAN_OPTIONS ?=
EXECUTE_OPTIONS ?= --trials 200 --seed 1 --keep 3

ARTEFACTS := $(OUT)/task-check.txt $(OUT)/cspace.pb $(OUT)/graph.pb $(OUT)/plan.pb $(OUT)/commands.pb \
             $(OUT)/trace.pb
TEXTS := $(OUT)/cspace.txt $(OUT)/graph.txt $(OUT)/plan.txt $(OUT)/commands.txt \
         $(OUT)/cspace.summary $(OUT)/graph.summary $(OUT)/plan.summary $(OUT)/plan.explain \
         $(OUT)/commands.explain $(OUT)/execute.txt $(OUT)/baseline.txt
PICTURES :=
ifneq ($(wildcard $(BIN)/render),)
PICTURES += $(OUT)/slices.svg $(OUT)/plan.svg $(OUT)/trials.svg $(OUT)/execution.svg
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

# The commands run in sampled worlds of the plan's uncertainty (execute, docs/EXECUTION.md): the
# trace, and the report (success rate with its Wilson interval, failure causes) from the same run.
$(OUT)/trace.pb: $(OUT)/commands.pb $(BIN)/execute
	$(BIN)/execute $< $(EXECUTE_OPTIONS) --quiet -o $@ > $(OUT)/execute.txt.tmp
	mv $(OUT)/execute.txt.tmp $(OUT)/execute.txt

$(OUT)/execute.txt: $(OUT)/trace.pb

# The position baseline in the same worlds (execute --baseline position, the same options): its report.
$(OUT)/baseline.txt: $(OUT)/commands.pb $(BIN)/execute
	$(BIN)/execute $< $(EXECUTE_OPTIONS) --baseline position --quiet > $@.tmp
	mv $@.tmp $@

$(OUT)/%.txt: $(OUT)/%.pb $(BIN)/fmp-pb
	$(BIN)/fmp-pb dump $< --precision 9 -o $@

$(OUT)/%.summary: $(OUT)/%.pb $(BIN)/fmp-pb
	$(BIN)/fmp-pb summary $< -o $@

$(OUT)/slices.svg: $(OUT)/cspace.pb $(BIN)/render
	$(BIN)/render slices $< -o $@

$(OUT)/plan.svg: $(OUT)/plan.pb $(BIN)/render
	$(BIN)/render plan $< -o $@

$(OUT)/trials.svg: $(OUT)/trace.pb $(BIN)/render
	$(BIN)/render trials $< -o $@

$(OUT)/execution.svg: $(OUT)/trace.pb $(BIN)/render
	$(BIN)/render execution $< -o $@
