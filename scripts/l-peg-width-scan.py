#!/usr/bin/env python3
"""l-peg's pocket drawn at several widths: the planner's flag and the plan's success at each.

The pocket as first drawn (tests/tasks/l-peg-tight.txtpb, its left wall at x = -16) is copied with
both vertices of the left wall moved to each x of --walls (the sample's is -17.5); each task is
planned (cspace-build, graph-build, plan-synth with its confirmation, cmd-gen) and its commands run
by execute in --trials worlds of seed --seed, with the position baseline in the same worlds.
Prints the table of docs/EVALUATION.md, "Why l-peg's pocket is 33.5 mm wide".

Usage:
  scripts/l-peg-width-scan.py [--bin build/bin] [--work out/l-peg-widths]
                              [--walls=-16,-16.5,-17,-17.5,-18,-18.5,-19,-20] [--trials 1000]
                              [--seed 1] [--jobs 2]

Exit status: 0 when every width was planned and run, 2 on a usage or pipeline error.
"""

import argparse
import concurrent.futures
import json
import os
import re
import subprocess
import sys

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIGHT = os.path.join(TOP, "tests", "tasks", "l-peg-tight.txtpb")
# The two vertices of the pocket's left wall in the first drawing.
LEFT_WALL = ("vertices { x: -16 y: -26 }", "vertices { x: -16 y: 0 }")


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 6):  # 6: no plan exists, an answer
        sys.exit("l-peg-width-scan: error: %s exited %d: %s" % (" ".join(cmd), r.returncode, r.stderr.strip()))
    return r


def task_at(wall, path):
    text = open(TIGHT).read()
    for v in LEFT_WALL:
        if text.count(v) != 1:
            sys.exit("l-peg-width-scan: error: %s: the left wall's vertex '%s' is not there once" % (TIGHT, v))
        text = text.replace(v, v.replace("x: -16 ", "x: %s " % wall))
    with open(path, "w") as f:
        f.write(text)


def scan(args, wall):
    d = os.path.join(args.work, "wall%s" % wall)
    os.makedirs(d, exist_ok=True)
    task = os.path.join(d, "task.txtpb")
    task_at(wall, task)
    b = lambda tool: os.path.join(args.bin, tool)
    run([b("cspace-build"), task, "-o", os.path.join(d, "cs.pb"), "--quiet"])
    run([b("graph-build"), os.path.join(d, "cs.pb"), "-o", os.path.join(d, "g.pb"), "--quiet"])
    plan = os.path.join(d, "plan.pb")
    rc = run([b("plan-synth"), task, os.path.join(d, "cs.pb"), os.path.join(d, "g.pb"), "-o", plan, "--quiet"])
    summary = run([b("fmp-pb"), "summary", plan]).stdout
    flag = re.search(r"^flag: PLAN_FLAG_(\w+)", summary, re.M).group(1)
    if rc.returncode == 6:
        return wall, flag, None, None
    cmd = os.path.join(d, "cmd.pb")
    run([b("cmd-gen"), plan, "-o", cmd, "--quiet"])
    ex = [b("execute"), cmd, "--trials", str(args.trials), "--seed", str(args.seed), "--threads", "1", "--json"]
    plan_run = json.loads(run(ex).stdout)
    position = json.loads(run(ex + ["--baseline", "position"]).stdout)
    return wall, flag, plan_run, position


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--bin", default=os.path.join(TOP, "build", "bin"))
    p.add_argument("--work", default=os.path.join(TOP, "out", "l-peg-widths"))
    p.add_argument("--walls", default="-16,-16.5,-17,-17.5,-18,-18.5,-19,-20")
    p.add_argument("--trials", type=int, default=1000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--jobs", type=int, default=2)
    args = p.parse_args()
    try:
        walls = [float(w) for w in args.walls.split(",")]
    except ValueError:
        sys.exit("l-peg-width-scan: error: --walls: not a list of numbers: %s" % args.walls)
    walls = ["%g" % w for w in walls]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        rows = list(pool.map(lambda w: scan(args, w), walls))

    def count(r):
        return "-" if r is None else "%d" % r["successes"]

    print("| left wall x (mm) | " + " | ".join(w for w, _, _, _ in rows) + " |")
    print("| --- |" + " --- |" * len(rows))
    print("| flag | " + " | ".join(f.replace("_", "-") for _, f, _, _ in rows) + " |")
    print("| plan, of %d | " % args.trials + " | ".join(count(r) for _, _, r, _ in rows) + " |")
    print("| position baseline, of %d | " % args.trials + " | ".join(count(r) for _, _, _, r in rows) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
