#!/usr/bin/env bash
# Runs the fmp pipeline on one task, for people who do not use make (pipelines/pipeline.mk runs
# the same chain with caching):
#   pipelines/run.sh TASK OUTDIR [BINDIR]
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: pipelines/run.sh TASK OUTDIR [BINDIR]" >&2; exit 1; fi
task=$1; out=$2; bin=${3:-build/bin}
mkdir -p "$out"
echo "== task-check"
"$bin/task-check" "$task" | tee "$out/task-check.txt"
echo "== cspace-build"
"$bin/cspace-build" "$task" -o "$out/cspace.pb"
echo "== graph-build"
"$bin/graph-build" "$out/cspace.pb" -o "$out/graph.pb"
echo "== plan-synth"
rc=0
"$bin/plan-synth" "$task" "$out/cspace.pb" "$out/graph.pb" -o "$out/plan.pb" || rc=$?
if [ "$rc" != 0 ] && [ "$rc" != 6 ]; then exit "$rc"; fi
for a in cspace graph plan; do
  "$bin/fmp-pb" dump "$out/$a.pb" --precision 9 -o "$out/$a.txt"
  "$bin/fmp-pb" summary "$out/$a.pb" -o "$out/$a.summary"
done
if [ "$rc" = 0 ]; then  # a NON-FEASIBLE plan (exit 6) has no motions to command
  echo "== cmd-gen"
  "$bin/cmd-gen" "$out/plan.pb" --cspace "$out/cspace.pb" -o "$out/commands.pb" --explain > "$out/commands.explain"
  echo "== execute"
  "$bin/execute" "$out/commands.pb" --trials 200 --seed 1 --keep 3 --quiet -o "$out/trace.pb" | tee "$out/execute.txt"
fi
if [ -x "$bin/render" ]; then
  echo "== render"
  "$bin/render" slices "$out/cspace.pb" -o "$out/slices.svg"
  "$bin/render" plan "$out/plan.pb" -o "$out/plan.svg"
  if [ -e "$out/trace.pb" ]; then
    "$bin/render" trials "$out/trace.pb" -o "$out/trials.svg"
    "$bin/render" execution "$out/trace.pb" -o "$out/execution.svg"
  fi
fi
echo
sed -n 's/^flag: /plan: /p; s/^cost_mm: /cost (mm): /p' "$out/plan.summary"
echo "outputs in $out/:"
ls -1 "$out" | sed 's/^/  /'
for svg in "$out"/*.svg; do [ -e "$svg" ] && echo "picture: $svg"; done
exit 0
