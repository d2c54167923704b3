#!/usr/bin/env bash
# Runs the fmp pipeline on one task, for people who do not use make:
#   pipelines/run.sh TASK OUTDIR [BINDIR]
# Each stage writes its artefact into OUTDIR; `make -f pipelines/pipeline.mk` runs the same chain
# with caching.
set -euo pipefail
if [ $# -lt 2 ]; then echo "usage: pipelines/run.sh TASK OUTDIR [BINDIR]" >&2; exit 1; fi
task=$1; out=$2; bin=${3:-build/bin}
mkdir -p "$out"
echo "== task-check $task"
"$bin/task-check" "$task" | tee "$out/task-check.txt"
stages_run="task-check"
if [ -x "$bin/cspace-build" ]; then
  echo "== cspace-build"
  "$bin/cspace-build" "$task" -o "$out/cspace.pb"
  "$bin/fmp-pb" dump "$out/cspace.pb" --precision 9 > "$out/cspace.txt"
  stages_run="$stages_run cspace-build"
fi
if [ -x "$bin/render" ] && [ -f "$out/cspace.pb" ]; then
  "$bin/render" slices "$out/cspace.pb" -o "$out/slices.svg"
  stages_run="$stages_run render"
fi
echo
echo "ran: $stages_run"
echo "outputs in $out/:"
ls -1 "$out" | sed 's/^/  /'
for svg in "$out"/*.svg; do [ -e "$svg" ] && echo "pictures: $svg"; done
exit 0
