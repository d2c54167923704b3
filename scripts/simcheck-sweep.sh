#!/bin/sh
# The full check of the evaluation by simulation (docs/EVALUATION.md "The check by simulation"):
# CONFIGS seeded configurations per sample (near static features and on the plan's free arcs),
# each checked until WORLDS sampled worlds are judged (motion-eval --simulate WORLDS; at most 20
# WORLDS draws), on all five samples, in the default worlds and in worlds with every vertex deviated
# independently (per-vertex shape errors). Each line prints the worlds judged of those drawn.
# Usage: scripts/simcheck-sweep.sh [BUILD_DIR] [CONFIGS] [WORLDS]
set -eu
BUILD=${1:-build}
CONFIGS=${2:-120}
WORLDS=${3:-200}
SRC=$(cd "$(dirname "$0")/.." && pwd)
PLANS=$(mktemp -d)
trap 'rm -rf "$PLANS"' EXIT
for s in peg-in-hole chamfered-peg-in-hole l-peg block-in-corner pocket-field; do
  "$BUILD/bin/cspace-build" "$SRC/samples/$s/task.txtpb" -o "$PLANS/$s.cs" --quiet
  "$BUILD/bin/graph-build" "$PLANS/$s.cs" -o "$PLANS/$s.g" --quiet
  "$BUILD/bin/plan-synth" "$SRC/samples/$s/task.txtpb" "$PLANS/$s.cs" "$PLANS/$s.g" -o "$PLANS/$s.plan" --quiet
done
FMP_SIMCHECK_CONFIGS=$CONFIGS FMP_SIMCHECK_WORLDS=$WORLDS FMP_SIMCHECK_PLANS=$PLANS \
  "$BUILD/tests/fmp_unit_tests" --gtest_filter='Samples/SimulationNeverContradicts.*'
