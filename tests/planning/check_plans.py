#!/usr/bin/env python3
"""Checks plans end to end: runs cspace-build, graph-build and plan-synth on each task and checks

  * the exit code: 0 (a path) or, for tasks listed with --infeasible, 6 (NON-FEASIBLE), and for
    those that plan-synth took at most --infeasible-factor times as long as cspace-build;
  * every configuration along the plan (cspace-query path --step), classified by placement-check (the
    exact check on the placed polygons that shares no code with the decomposition), is free;
    touching is accepted only at the goal of a task whose goal is a contact configuration;
  * the same inputs give the same plan, identical in its text dump.

usage: check_plans.py --bin BIN [--step MM] [--infeasible TASK ...] TASK ...
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--step", type=float, default=0.01, help="path sampling step in q, mm (default 0.01)")
    ap.add_argument("--infeasible", action="append", default=[], help="a task expected NON-FEASIBLE (repeatable)")
    ap.add_argument("--infeasible-factor", type=float, default=5.0)
    ap.add_argument("tasks", nargs="*")
    a = ap.parse_args()
    b = lambda t: os.path.join(a.bin, t)
    failures = 0
    print("%-28s %-13s %6s %10s %9s %8s" % ("task", "flag", "arcs", "configs", "cost_mm", "time_s"))
    with tempfile.TemporaryDirectory() as work:
        for task in a.tasks + a.infeasible:
            name = os.path.basename(os.path.dirname(task)) if task.endswith("task.txtpb") else os.path.basename(task)
            base = os.path.join(work, re.sub(r"\W", "_", name))
            t0 = time.monotonic()
            r = run([b("cspace-build"), task, "-o", base + ".cs", "--quiet"])
            t_cs = time.monotonic() - t0
            if r.returncode != 0:
                print("%s: cspace-build failed (%d): %s" % (name, r.returncode, r.stderr.strip()))
                failures += 1
                continue
            r = run([b("graph-build"), base + ".cs", "-o", base + ".g", "--quiet"])
            if r.returncode != 0:
                print("%s: graph-build failed (%d): %s" % (name, r.returncode, r.stderr.strip()))
                failures += 1
                continue
            t0 = time.monotonic()
            r = run([b("plan-synth"), task, base + ".cs", base + ".g", "-o", base + ".p", "--quiet"])
            t_plan = time.monotonic() - t0
            expect_infeasible = task in a.infeasible
            if expect_infeasible:
                ok = r.returncode == 6 and "NON-FEASIBLE" in r.stderr
                if t_plan > a.infeasible_factor * max(t_cs, 0.05):
                    print("%s: NON-FEASIBLE took %.3f s, cspace-build %.3f s" % (name, t_plan, t_cs))
                    ok = False
                print("%-28s %-13s %6s %10s %9s %8.3f" % (name, "NON-FEASIBLE" if ok else "rc=%d" % r.returncode,
                                                          "-", "-", "-", t_plan))
                if not ok:
                    print("  " + r.stderr.strip())
                    failures += 1
                continue
            if r.returncode != 0:
                print("%s: plan-synth exit %d: %s" % (name, r.returncode, r.stderr.strip()))
                failures += 1
                continue
            # Determinism: a second run gives the same text dump.
            r2 = run([b("plan-synth"), task, base + ".cs", base + ".g", "-o", base + ".p2", "--quiet"])
            d1 = run([b("fmp-pb"), "dump", base + ".p"]).stdout
            d2 = run([b("fmp-pb"), "dump", base + ".p2"]).stdout
            if r2.returncode != 0 or d1 != d2:
                print("%s: a second plan-synth run gave a different plan" % name)
                failures += 1
            path = run([b("cspace-query"), "path", base + ".p", "--step", str(a.step)])
            if path.returncode != 0:
                print("%s: cspace-query path failed: %s" % (name, path.stderr.strip()))
                failures += 1
                continue
            ev = run([b("placement-check"), task], input=path.stdout)
            lines = [l for l in path.stdout.splitlines() if l]
            evals = [l for l in ev.stdout.splitlines() if l]
            if ev.returncode != 0 or len(lines) != len(evals):
                print("%s: placement-check failed: %s" % (name, ev.stderr.strip()))
                failures += 1
                continue
            contact_goal = "goal_in_contact: true" in open(task).read()
            bad = []
            for i, (l, e) in enumerate(zip(lines, evals)):
                cls = e.split()[2]
                if cls == "free":
                    continue
                if cls == "touching" and contact_goal and i == len(lines) - 1:
                    continue
                bad.append((l, e))
            cost = re.search(r"\ncost: (\S+)", d1)
            arcs = d1.count("\narcs {")
            print("%-28s %-13s %6d %10d %9s %8.3f" % (name, "FREE" if not bad else "COLLIDES", arcs, len(lines),
                                                      cost.group(1)[:9] if cost else "?", t_plan))
            for l, e in bad[:5]:
                print("  not free: %s -> %s" % (l, e))
            failures += 1 if bad else 0
    print("%d passed, %d failed" % (len(a.tasks) + len(a.infeasible) - failures, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
