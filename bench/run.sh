#!/usr/bin/env bash
# Runs the benchmarks on the tools of a build and writes their results (`make bench` calls it).
#
#   bench/run.sh BUILD_DIR [RESULTS_DIR]
#
# BUILD_DIR is a configured and built tree (make bench: build-bench, Release, FMP_BUILD_BENCH=ON);
# the tools are in BUILD_DIR/bin. RESULTS_DIR defaults to BUILD_DIR/bench-results; each
# benchmark writes its report (Markdown) and its inputs there, one subdirectory each. The
# curated results, with the machine and a reading of them, are in docs/BENCHMARKS.md: update it
# by hand from a full run.
#
# Environment (the setting; `make bench` passes them through):
#   BENCH_ONLY=name[,name]   run only these benchmarks (names below)
#   BENCH_QUICK=1            the quick variant of each (smaller sizes, fewer runs; ~3 min)
#   BENCH_FULL=1             the long setting of the issues (OMPL 30 runs x 20 s per planner and
#                            scene, cspace --large with 3 runs per task): about 3 h on 2 cores
#   (neither)                the default: well under 15 min on the 2-core benchmark machine
#                            (OMPL 3 runs x 2 s, cspace standard sizes plus the before/after
#                            benchmark cases once each; docs/BENCHMARKS.md)
#
# Benchmarks, one after the other (never two at once: the machines have 2 cores, and each
# benchmark times one process at a time). Seeds, repeats and time limits are explicit here:
#   cspace   bench/cspace_families.py: cspace-build on generated task families, the samples and
#            bench/cases (once each), the cost before (bench/cspace_before.json) beside after
#   ompl     bench/ompl/compare.py: fmp versus OMPL's sampling planners (skipped when
#            BUILD_DIR/bin/ompl-plan was not built)
#   sim      bench/sim: sim-bench (simulated peg-in-hole insertions, 20 worlds from seed 1, best of
#            5) and force-loop-report (the force loop's poles and step responses)
#   evaluation  bench/evaluation_bench.cc: Configuration- and Arc-Evaluation on the samples
#            (one thread, thread CPU time, best of 3; 1 in the quick variant)
#   execute  bench/execute_bench.py: 1,000 trials of peg-in-hole's commands (x1 and x0.1), seed 1,
#            threads 1 and 2, best of 3 (1 quick)
#   plan     bench/plan_synth_bench.py: task -> plan per sample (cspace-build, graph-build,
#            plan-synth) with the share of time in Arc-Evaluation (best of 3; 1 quick)
#   rpc      bench/robot_rpc_bench.cc: the control round trip to robot-sim over a Unix socket
#            and tcp loopback (peg-in-hole, 20 trials of 300 periods from seed 1; 3 quick)
#   budget   bench/task_to_plan_budget.py: task -> plan on bench/cases/static-drafted-800-seed1
#            and pocket-field with the default limits, CPU and peak memory per stage (quick:
#            pocket-field only; drafted-800 takes about 35 s of CPU)
#   robotexec  bench/execute_robot_bench.py: 1,000 trials of l-peg x0.1 in process and through
#            robot-sim, threads 1 and 2 (best of 3; 1 quick)
#   handoff  bench/handoff_floor.cc: what handing a period to another process and back costs on
#            the machine, with no fmp code (socket, futex, spin; 100,000 periods, 10,000 quick)
# A new benchmark is one more bench_<name> function and one more entry in BENCHMARKS.
set -uo pipefail

if [ $# -lt 1 ] || [ $# -gt 2 ] || [ "$1" = -h ] || [ "$1" = --help ]; then
  sed -n '2,44p' "$0" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")" && pwd)"
build="$(cd "$1" && pwd)" || { echo "run.sh: error: $1: no such build directory" >&2; exit 2; }
bin="$build/bin"
results="${2:-$build/bench-results}"
mkdir -p "$results"
results="$(cd "$results" && pwd)"
quick="${BENCH_QUICK:-0}"
full="${BENCH_FULL:-0}"

BENCHMARKS=(cspace ompl sim evaluation plan execute rpc budget robotexec handoff)

bench_cspace() {
  local out="$results/cspace"
  mkdir -p "$out/tasks"
  # The cost before beside the cost after: bench/cspace_before.json, an earlier version on this machine.
  local args=(--bin "$bin" --seed 1 --repeat 3 --work "$out/tasks" --out "$out/cspace-build.md"
              --before "$here/cspace_before.json" --record "$out/cspace-build.json" --verify)
  if [ "$quick" = 1 ]; then
    args+=(--quick --timeout 60 --family static --family static-drafted --family manipulated
           --family phi --family samples)
  elif [ "$full" = 1 ]; then
    args+=(--timeout 600 --large)
  else
    args+=(--timeout 600)
  fi
  python3 "$here/cspace_families.py" "${args[@]}"
}

bench_ompl() {
  if [ ! -x "$bin/ompl-plan" ] || [ ! -f "$here/ompl/compare.py" ]; then
    echo "run.sh: note: ompl: skipped ($bin/ompl-plan or bench/ompl/compare.py is missing)" >&2
    return 0
  fi
  local args=(--bin "$bin" --out "$results/ompl")
  if [ "$quick" = 1 ]; then
    args+=(--quick --runs 2 --time-limit 2)
  elif [ "$full" = 1 ]; then
    args+=(--runs 30 --time-limit 20)  # seeds 1..30 per planner and scene (~3 h)
  else
    args+=(--runs 3 --time-limit 2)  # seeds 1..3 per planner and scene
  fi
  python3 "$here/ompl/compare.py" "${args[@]}"
}

bench_sim() {
  local out="$results/sim" worlds=20
  mkdir -p "$out"
  if [ "$quick" = 1 ]; then worlds=5; fi
  "$bin/sim-bench" --worlds "$worlds" --seed 1 --repeats 5 > "$out/sim-bench.md" &&
    "$bin/force-loop-report" "$out/force-loop-step.svg" > "$out/force-loop.md"
}

bench_evaluation() {
  if [ ! -x "$bin/evaluation-bench" ]; then
    echo "run.sh: note: evaluation: skipped ($bin/evaluation-bench was not built)" >&2
    return 0
  fi
  mkdir -p "$results/evaluation"
  local repeat=3
  [ "$quick" = 1 ] && repeat=1
  "$bin/evaluation-bench" "$here/../samples" --repeat "$repeat" > "$results/evaluation/evaluation.md"
  cat "$results/evaluation/evaluation.md"
}

bench_plan() {
  mkdir -p "$results/plan"
  local repeat=3
  [ "$quick" = 1 ] && repeat=1
  python3 "$here/plan_synth_bench.py" --bin "$bin" --repeat "$repeat" "$here/../samples" > "$results/plan/plan.md"
  cat "$results/plan/plan.md"
}

bench_rpc() {
  mkdir -p "$results/rpc"
  local trials=20
  [ "$quick" = 1 ] && trials=3
  "$bin/robot-rpc-bench" "$here/../samples/peg-in-hole/task.txtpb" --trials "$trials" --seed 1 \
    > "$results/rpc/robot-rpc.md"
  cat "$results/rpc/robot-rpc.md"
}

bench_budget() {
  mkdir -p "$results/budget"
  local tasks=("$here/cases/static-drafted-800-seed1.txtpb" "$here/../samples/pocket-field/task.txtpb")
  [ "$quick" = 1 ] && tasks=("$here/../samples/pocket-field/task.txtpb")
  python3 "$here/task_to_plan_budget.py" --bin "$bin" --work "$results/budget/work" "${tasks[@]}" \
    > "$results/budget/budget.md"
  cat "$results/budget/budget.md"
}

bench_robotexec() {
  mkdir -p "$results/robotexec"
  local repeat=3
  [ "$quick" = 1 ] && repeat=1
  python3 "$here/execute_robot_bench.py" --bin "$bin" --work "$results/robotexec/work" --repeat "$repeat" \
    > "$results/robotexec/robotexec.md"
  cat "$results/robotexec/robotexec.md"
}

bench_handoff() {
  mkdir -p "$results/handoff"
  local periods=100000
  [ "$quick" = 1 ] && periods=10000
  "$bin/handoff-floor" --periods "$periods" > "$results/handoff/handoff.md"
  cat "$results/handoff/handoff.md"
}

bench_execute() {
  mkdir -p "$results/execute"
  local repeat=3
  [ "$quick" = 1 ] && repeat=1
  python3 "$here/execute_bench.py" --bin "$bin" --work "$results/execute/work" --repeat "$repeat" > "$results/execute/execute.md"
  cat "$results/execute/execute.md"
}

selected=("${BENCHMARKS[@]}")
if [ -n "${BENCH_ONLY:-}" ]; then
  IFS=, read -r -a selected <<< "$BENCH_ONLY"
fi
failed=()
for name in "${selected[@]}"; do
  if ! declare -F "bench_$name" > /dev/null; then
    echo "run.sh: error: unknown benchmark '$name' (known: ${BENCHMARKS[*]})" >&2
    exit 2
  fi
  echo "run.sh: benchmark $name" >&2
  start=$(date +%s)
  if bench_"$name"; then
    echo "run.sh: $name done in $(( $(date +%s) - start )) s" >&2
  else
    echo "run.sh: error: benchmark $name failed (exit $?)" >&2
    failed+=("$name")
  fi
done
echo "run.sh: results in $results" >&2
if [ ${#failed[@]} -gt 0 ]; then
  echo "run.sh: error: failed: ${failed[*]}" >&2
  exit 1
fi
