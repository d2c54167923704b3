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
  {
    "$bin/fmp-pb" summary "$work/$name.cs"
    "$bin/fmp-pb" summary "$work/$name.g"
    "$bin/fmp-pb" summary "$work/$name.p"
  } > "$top/tests/lit/golden/$name.expected"
  cat > "$top/tests/lit/golden/$name.test" <<TEST
# Golden summaries of the $name sample's cspace, graph and plan. Regenerate with
# \`make goldens\` (scripts/regen-goldens.sh) and review the diff. The .explain file is the plan's
# story (plan-synth --explain).
RUN: cspace-build %samples/$name/task.txtpb -o %t.cs --quiet
RUN: graph-build %t.cs -o %t.g --quiet
RUN: plan-synth %samples/$name/task.txtpb %t.cs %t.g -o %t.p --quiet --explain > %t.explain || test \$? -eq 6
RUN: fmp-pb summary %t.cs > %t.summary
RUN: fmp-pb summary %t.g >> %t.summary
RUN: fmp-pb summary %t.p >> %t.summary
RUN: diff %S/$name.expected %t.summary
RUN: diff %S/$name.explain %t.explain
TEST
  echo "golden: tests/lit/golden/$name.expected"
done
