#!/usr/bin/env bash
# Regenerates the golden files of tests/lit/golden/ from the samples: the summaries (fmp-pb
# summary: counts, critical orientations at %.9f rad, plan nodes and costs at %.6f mm) of each
# sample's cspace, graph and plan, and the plan's story (plan-synth --explain). Review the diff
# before committing it.
#   scripts/regen-goldens.sh [BIN_DIR]     (make goldens)
set -euo pipefail
bin=${1:-build/bin}
top=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for dir in "$top"/samples/*/; do
  name=$(basename "$dir")
  task="$dir/task.txtpb"
  "$bin/cspace-build" "$task" -o "$work/$name.cs" --quiet
  "$bin/graph-build" "$work/$name.cs" -o "$work/$name.g" --quiet
  rc=0
  "$bin/plan-synth" "$task" "$work/$name.cs" "$work/$name.g" -o "$work/$name.p" --quiet --explain \
    > "$top/tests/lit/golden/$name.explain" || rc=$?
  [ "$rc" = 0 ] || [ "$rc" = 6 ] || { echo "regen-goldens: plan-synth failed on $name ($rc)" >&2; exit 1; }
  # The motion commands of the plan in words (cmd-gen --explain; none for a NON-FEASIBLE plan).
  commands_run=""
  if [ "$rc" = 0 ]; then
    "$bin/cmd-gen" "$work/$name.p" -o "$work/$name.c" --quiet --explain > "$top/tests/lit/golden/$name.commands"
    commands_run="RUN: cmd-gen %t.p -o %t.c --quiet --explain > %t.commands
RUN: diff %S/$name.commands %t.commands"
  fi
  {
    "$bin/fmp-pb" summary "$work/$name.cs"
    "$bin/fmp-pb" summary "$work/$name.g"
    "$bin/fmp-pb" summary "$work/$name.p"
  } > "$top/tests/lit/golden/$name.expected"
  cat > "$top/tests/lit/golden/$name.test" <<TEST
# Golden summaries of the $name sample's cspace, graph and plan. Regenerate with
# \`make goldens\` (scripts/regen-goldens.sh) and review the diff. The .explain file is the plan's
# story (plan-synth --explain), the .commands file its motion commands (cmd-gen --explain).
RUN: cspace-build %samples/$name/task.txtpb -o %t.cs --quiet
RUN: graph-build %t.cs -o %t.g --quiet
RUN: plan-synth %samples/$name/task.txtpb %t.cs %t.g -o %t.p --quiet --explain > %t.explain || test \$? -eq 6
RUN: fmp-pb summary %t.cs > %t.summary
RUN: fmp-pb summary %t.g >> %t.summary
RUN: fmp-pb summary %t.p >> %t.summary
RUN: diff %S/$name.expected %t.summary
RUN: diff %S/$name.explain %t.explain
$commands_run
TEST
  echo "golden: tests/lit/golden/$name.expected"
done
# Motion commands of plans with contact arcs and of FREE plans, at smaller uncertainty scales
# (at the samples' own uncertainties no sample plan has a contact arc).
for entry in l-peg:0.1 l-peg:0.01 peg-in-hole:0.01; do
  name=${entry%%:*}
  scale=${entry#*:}
  task="$top/samples/$name/task.txtpb"
  golden="$top/tests/lit/golden/$name-x$scale"
  "$bin/cspace-build" "$task" -o "$work/$name.cs" --quiet
  "$bin/graph-build" "$work/$name.cs" -o "$work/$name.g" --quiet
  "$bin/plan-synth" "$task" "$work/$name.cs" "$work/$name.g" -o "$work/$name.p" --quiet --uncertainty-scale "$scale"
  "$bin/cmd-gen" "$work/$name.p" -o "$work/$name.c" --quiet --explain > "$golden.commands"
  cat > "$golden.test" <<TEST
# Golden motion commands of the $name sample's plan at uncertainty scale $scale, in words
# (cmd-gen --explain). Regenerate with \`make goldens\` (scripts/regen-goldens.sh).
RUN: cspace-build %samples/$name/task.txtpb -o %t.cs --quiet
RUN: graph-build %t.cs -o %t.g --quiet
RUN: plan-synth %samples/$name/task.txtpb %t.cs %t.g -o %t.p --quiet --uncertainty-scale $scale
RUN: cmd-gen %t.p -o %t.c --quiet --explain > %t.commands
RUN: diff %S/$name-x$scale.commands %t.commands
TEST
  echo "golden: $golden.commands"
done
