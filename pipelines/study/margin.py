#!/usr/bin/env python3
"""The tolerance margin of a task (docs/STUDIES.md): the largest uncertainty scale at which
plan-synth finds a FREE or GUARANTEED plan, to a relative precision (1 %: the next scale above it
that was tried, at most 1 % larger, is neither).

    margin.py --bin BIN --task TASK --cspace CS --graph G --out DIR [--grid 0.01,0.1,1,10] [--precision 0.01]

The flag need not be monotone in the scale (a larger scale changes the arcs' evaluation, hence the
path Find-Path and the patches choose), so the margin is found in two steps: the flags at every
scale of the grid; then, below the largest grid scale whose flag is not FREE or GUARANTEED but whose
grid neighbour below is, bisection (geometric, scales rounded to 4 significant digits) of that
bracket, keeping the invariant "lower end FREE or GUARANTEED, upper end not". A grid scale below the
margin whose flag is neither is reported as non-monotone. When the largest grid scale is FREE or
GUARANTEED the margin is at least that (capped above); when no grid scale is, it is below the
smallest (capped below) and the plan written is the one at the smallest scale.

Writes DIR/plan.pb (the plan at the margin), DIR/plan.feasible ("feasible" or "NON_FEASIBLE") and
DIR/margin.json (the margin, the bracket, every scale tried with its flag)."""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

OK = ("FREE", "GUARANTEED")


def flag_of(bin_dir, plan):
    out = subprocess.run([os.path.join(bin_dir, "fmp-pb"), "summary", plan], check=True, stdout=subprocess.PIPE,
                         text=True).stdout
    for line in out.splitlines():
        if line.startswith("flag:"):
            return line.split()[1].replace("PLAN_FLAG_", "")
    raise RuntimeError(f"{plan}: no flag in its summary")


def scale_text(s):
    return f"{s:.4g}"


class Planner:
    """plan-synth at a scale, each scale once; the plans kept in a temporary directory."""

    def __init__(self, a, tmp):
        self.a, self.tmp, self.flags = a, tmp, {}

    def plan(self, s):
        return os.path.join(self.tmp, f"x{scale_text(s)}.pb")

    def flag(self, s):
        if s not in self.flags:
            a = self.a
            rc = subprocess.run([os.path.join(a.bin, "plan-synth"), a.task, a.cspace, a.graph, "-o", self.plan(s),
                                 "--quiet", "--uncertainty-scale", scale_text(s)]).returncode
            if rc not in (0, 6):  # 6: NON-FEASIBLE, a result (the plan is written)
                raise SystemExit(f"margin.py: error: plan-synth exited {rc} at x{scale_text(s)}")
            self.flags[s] = flag_of(a.bin, self.plan(s))
            print(f"margin.py: {os.path.basename(os.path.dirname(os.path.abspath(a.out)))} x{scale_text(s)}: "
                  f"{self.flags[s]}", file=sys.stderr, flush=True)
        return self.flags[s]


def find_margin(flag, grid, precision):
    """The margin by the method of the module's doc; flag(scale) -> flag name."""
    grid = sorted(set(grid))
    flags = [(s, flag(s)) for s in grid]
    ok = [f in OK for _, f in flags]
    result = {"grid": flags, "bisection": [], "capped": None, "above": None, "flag_above": None}
    if ok[-1]:
        lo, result["capped"] = grid[-1], "above"
    elif not any(ok):
        lo, result["capped"] = grid[0], "below"
    else:
        i = max(k for k in range(len(grid)) if ok[k])
        lo, hi = grid[i], grid[i + 1]
        while hi / lo > 1 + precision:
            m = float(scale_text(math.sqrt(lo * hi)))
            if not lo < m < hi:
                break
            f = flag(m)
            result["bisection"].append((m, f))
            if f in OK:
                lo = m
            else:
                hi = m
        result["above"], result["flag_above"] = hi, flag(hi)
    result["margin"] = None if result["capped"] == "below" else lo
    result["plan_scale"] = lo
    result["flag"] = flag(lo)
    result["non_monotone"] = [(s, f) for s, f in flags if s < lo and f not in OK]
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--task", required=True)
    ap.add_argument("--cspace", required=True)
    ap.add_argument("--graph", required=True)
    ap.add_argument("--out", required=True, help="the output directory")
    ap.add_argument("--grid", default="0.01,0.02,0.05,0.1,0.2,0.5,1,2,5,10")
    ap.add_argument("--precision", type=float, default=0.01)
    a = ap.parse_args()
    grid = [float(s) for s in a.grid.split(",")]
    if not grid or min(grid) <= 0 or not a.precision > 0:
        ap.error("--grid expects scales > 0, --precision a fraction > 0")
    os.makedirs(a.out, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=a.out) as tmp:
        planner = Planner(a, tmp)
        r = find_margin(planner.flag, grid, a.precision)
        r["plan_synth_runs"] = len(planner.flags)
        r["precision"] = a.precision
        shutil.copyfile(planner.plan(r["plan_scale"]), os.path.join(a.out, "plan.pb.tmp"))
    with open(os.path.join(a.out, "plan.feasible.tmp"), "w") as f:
        f.write("NON_FEASIBLE\n" if r["flag"] == "NON_FEASIBLE" else "feasible\n")
    with open(os.path.join(a.out, "margin.json.tmp"), "w") as f:
        json.dump(r, f, indent=1)
        f.write("\n")
    for name in ("plan.pb", "plan.feasible", "margin.json"):
        os.replace(os.path.join(a.out, name + ".tmp"), os.path.join(a.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main())
