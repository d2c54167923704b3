#!/usr/bin/env python3
"""task -> plan for every sample: cspace-build, graph-build and plan-synth (Path-Synthesis
with Arc-Evaluation, Find-Path's removal loop and Find-Patches) at the sample's own uncertainty,
wall time of each tool (best of --repeat runs, one process at a time), and the share of
plan-synth's time spent in Arc-Evaluation (plan-synth --verbose). Prints a Markdown table.

usage: plan_synth_bench.py --bin BIN [--repeat N] [--uncertainty-scale K] SAMPLES_DIR
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time


def timed(cmd):
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    return time.monotonic() - t0, r


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--uncertainty-scale", default="1")
    ap.add_argument("samples")
    a = ap.parse_args()
    b = lambda t: os.path.join(a.bin, t)
    print("| sample | flag | arcs | patches tried | cspace-build (s) | graph-build (s) | plan-synth (s) "
          "| of which Arc-Evaluation (s, share) | arcs evaluated / reused | task -> plan (s) |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    worst = 0.0
    with tempfile.TemporaryDirectory() as work:
        for name in sorted(os.listdir(a.samples)):
            task = os.path.join(a.samples, name, "task.txtpb")
            if not os.path.exists(task):
                continue
            cs, g, p = (os.path.join(work, name + ext) for ext in (".cs", ".g", ".p"))
            best = [float("inf")] * 3
            ev = None
            for _ in range(a.repeat):
                steps = [[b("cspace-build"), task, "-o", cs, "--quiet"], [b("graph-build"), cs, "-o", g, "--quiet"],
                         [b("plan-synth"), task, cs, g, "-o", p, "--verbose", "--uncertainty-scale",
                          a.uncertainty_scale]]
                for k, cmd in enumerate(steps):
                    t, r = timed(cmd)
                    if r.returncode not in (0, 6):
                        sys.exit("plan_synth_bench: %s failed (%d): %s" % (cmd[0], r.returncode, r.stderr))
                    if t < best[k]:
                        best[k] = t
                        if k == 2:
                            ev = r.stderr
            m = re.search(r"Arc-Evaluation ([0-9.]+) s \(([0-9]+)%\): ([0-9]+) arcs evaluated, ([0-9]+) reused", ev)
            summary = subprocess.run([b("fmp-pb"), "summary", p], capture_output=True, text=True).stdout
            flag = re.search(r"flag: PLAN_FLAG_(\w+)", summary).group(1)
            arcs = re.search(r"\narcs: (\d+)", summary).group(1)
            dump = subprocess.run([b("fmp-pb"), "dump", p], capture_output=True, text=True).stdout
            patches = len(re.findall(r"^patches \{", dump, re.M))
            total = sum(best)
            worst = max(worst, total)
            # Arc-Evaluation's share of plan-synth's own wall time (the tool's --verbose measures
            # from loading the task to the plan; the process start is not in it).
            print("| %s | %s | %s | %d | %.3f | %.3f | %.3f | %s s, %s%% | %s / %s | %.3f |" % (
                name, flag, arcs, patches, best[0], best[1], best[2], m.group(1), m.group(2), m.group(3),
                m.group(4), total))
    print("\nworst task -> plan: %.3f s" % worst)


if __name__ == "__main__":
    main()
