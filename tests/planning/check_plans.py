#!/usr/bin/env python3
"""Checks plans end to end: runs cspace-build, graph-build and plan-synth on each task and checks

  * the exit code: 0 (a path) or, for tasks listed with --infeasible, 6 (NON-FEASIBLE), and for
    those that plan-synth took at most --infeasible-factor times as long as cspace-build;
  * every configuration along the plan (cspace-query path --step), classified by placement-check (the
    exact check on the placed polygons that shares no code with the decomposition): on a free arc
    free, touching accepted only at an end of the arc where it meets a contact arc (a move into or
    out of contact) or at the goal of a task whose goal is a contact configuration; on a contact arc
    touching without penetration (within CONTACT_DISTANCE_MM and CONTACT_OVERLAP_MM2);
  * motion-eval PLAN gives every arc the label the plan gives it;
  * the same inputs give the same plan, identical in its text dump.
Each task is planned at each --uncertainty-scale given (default 1).

usage: check_plans.py --bin BIN [--step MM] [--uncertainty-scale K ...] [--infeasible TASK ...] TASK ...
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time


# A contact configuration computed from the C-edge formulas is touching up to rounding: placement-check
# may find it this far apart (mm) or overlapping by this area (mm^2).
CONTACT_DISTANCE_MM = 1e-9
CONTACT_OVERLAP_MM2 = 1e-9


def in_contact(e):
    """placement-check's answer 'words CLASS AREA DISTANCE': touching, up to rounding."""
    cls, area, dist = e.split()[-3], float(e.split()[-2]), float(e.split()[-1])
    return (cls == "touching" or (cls == "free" and dist <= CONTACT_DISTANCE_MM)
            or (cls == "penetrating" and area <= CONTACT_OVERLAP_MM2))


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--step", type=float, default=0.01, help="path sampling step in q, mm (default 0.01)")
    ap.add_argument("--infeasible", action="append", default=[], help="a task expected NON-FEASIBLE (repeatable)")
    ap.add_argument("--infeasible-factor", type=float, default=5.0)
    ap.add_argument("--uncertainty-scale", action="append", default=[], help="plan at this scale (repeatable)")
    ap.add_argument("tasks", nargs="*")
    a = ap.parse_args()
    b = lambda t: os.path.join(a.bin, t)
    failures = 0
    print("%-34s %-16s %6s %10s %9s %8s" % ("task", "flag", "arcs", "configs", "cost_mm", "time_s"))
    scales = a.uncertainty_scale or ["1"]
    checked = 0
    with tempfile.TemporaryDirectory() as work:
        for task, scale in [(t, k) for t in a.tasks for k in scales] + [(t, "1") for t in a.infeasible]:
            checked += 1
            name = os.path.basename(os.path.dirname(task)) if task.endswith("task.txtpb") else os.path.basename(task)
            if scale != "1":
                name += " x" + scale
            scale_opt = ["--uncertainty-scale", scale]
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
            r = run([b("plan-synth"), task, base + ".cs", base + ".g", "-o", base + ".p", "--quiet"] + scale_opt)
            t_plan = time.monotonic() - t0
            expect_infeasible = task in a.infeasible
            if expect_infeasible:
                ok = r.returncode == 6 and "NON-FEASIBLE" in r.stderr
                if t_plan > a.infeasible_factor * max(t_cs, 0.05):
                    print("%s: NON-FEASIBLE took %.3f s, cspace-build %.3f s" % (name, t_plan, t_cs))
                    ok = False
                print("%-34s %-16s %6s %10s %9s %8.3f" % (name, "NON-FEASIBLE" if ok else "rc=%d" % r.returncode,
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
            r2 = run([b("plan-synth"), task, base + ".cs", base + ".g", "-o", base + ".p2", "--quiet"] + scale_opt)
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
            # Each arc's space, in order ("free" or "contact"), from cspace-query path's words.
            space = {}
            for l in lines:
                space.setdefault(int(l.split()[1]), l.split()[0])
            n_arcs = len(space)
            bad = []
            for i, (l, e) in enumerate(zip(lines, evals)):
                kind, arc = l.split()[0], int(l.split()[1])
                if kind == "contact":
                    if not in_contact(e):
                        bad.append((l, e))
                    continue
                if e.split()[2] == "free":
                    continue
                # Touching on a free arc: only at its end that meets a contact arc, or at a contact goal.
                first = i == 0 or int(lines[i - 1].split()[1]) != arc
                last = i == len(lines) - 1 or int(lines[i + 1].split()[1]) != arc
                meets = ((first and space.get(arc - 1) == "contact") or (last and space.get(arc + 1) == "contact")
                         or (last and arc == n_arcs - 1 and contact_goal))
                if meets and in_contact(e):
                    continue
                bad.append((l, e))
            # motion-eval PLAN: every arc gets the label the plan gives it.
            plan_labels = re.findall(r"\n  label: ARC_LABEL_(\w+)", d1)
            me = run([b("motion-eval"), base + ".p"] + scale_opt)
            eval_labels = [l.split()[3] for l in me.stdout.splitlines() if l.startswith("arc ")]
            if me.returncode != 0 or plan_labels != eval_labels:
                print("%s: motion-eval labels differ from the plan's: %s vs %s" % (name, eval_labels, plan_labels))
                failures += 1
            flag = re.search(r"\nflag: PLAN_FLAG_(\w+)", d1)
            cost = re.search(r"\ncost: (\S+)", d1)
            arcs = d1.count("\narcs {")
            print("%-34s %-16s %6d %10d %9s %8.3f" % (name, (flag.group(1) if flag else "?") if not bad else "COLLIDES",
                                                      arcs, len(lines),
                                                      cost.group(1)[:9] if cost else "?", t_plan))
            for l, e in bad[:5]:
                print("  not free (free arc) or not touching (contact arc): %s -> %s" % (l, e))
            failures += 1 if bad else 0
    print("%d checked, %d failures" % (checked, failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
