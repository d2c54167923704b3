#!/usr/bin/env bash
# Regenerates docs/force-loop-step.svg and prints the force loop's report (docs/FORCE-LOOP.md):
#   bench/sim/regen-force-loop-svg.sh [BUILD_DIR]     (default build-bench)
# Configures BUILD_DIR with the benchmarks on if needed and builds only force-loop-report.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$root/build-bench}"
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$(dirname "$root")}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DFMP_BUILD_BENCH=ON -DFMP_BUILD_TESTS=OFF
fi
cmake --build "$build" -j2 --target force-loop-report
"$build/bin/force-loop-report" "$root/docs/force-loop-step.svg"
