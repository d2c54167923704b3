#!/usr/bin/env python3
"""Invariance of cspace-build under moving, rotating and scaling a task.

For each TASK and each transform of --transforms, the task is rewritten (statics, workspace,
initial, goal and the mm fields of the uncertainty transformed; the manipulated part, in its own
frame, only scaled; phi shifted by the rotation) and built with cspace-build. The decomposition of
the transformed task must have the same number of slabs, prisms and items as the original's, and
every critical orientation must equal the original's (shifted by the rotation) within --phi-tol rad.
With --soundness, every transformed task also goes through check_cspace.py (soundness and coverage
against placement-check, the exact oracle on the placed polygons) with --per-cell/--coverage.

Transforms (comma-separated):
  move:DX:DY    translate by (DX, DY) mm; DX or DY 'max' (or '-max'): the largest offset that
                keeps every coordinate within task-check's range (+-1e5 mm), minus 1 mm
  scale:S       scale about the origin by S (skipped, with a note, if a coordinate leaves the range)
  rot90:K       rotate about the origin by K * 90 degrees (exact on an axis-aligned workspace; not
                for a full circle, whose range end stays at -pi; skipped with a note there)
  rotback:DEG   rotate every static vertex about the workspace's centre by DEG degrees and back by
                -DEG, in double precision (the workspace, the part and phi unchanged): the task as a
                task-local frame that undoes a rotation by DEG would see it, i.e. what rotating by
                an arbitrary angle leaves once the workspace may turn with the task
  rot:DEG       rotate the task about the origin by DEG degrees with its workspace: the static
                vertices, the initial and goal configurations and the phi range turn by DEG, the
                box's bounds stay and workspace.frame_deg grows by DEG (task.proto: the box in a
                turned frame). Every stage works in the workspace frame, so the artefact's critical
                orientations equal the original's (no shift) and every count must agree
A rotation by an angle other than a multiple of 90 degrees keeps the workspace box only with
workspace.frame_deg (rot:DEG); rotback measures what the rounding of the turned coordinates
leaves (rot:DEG includes it: the loader turns them back).

Python standard library only; the tasks are converted to JSON and back by fmp-pb.
Exits 1 on any difference or soundness failure, 2 on a usage error.
"""

import argparse
import concurrent.futures
import json
import math
import os
import subprocess
import sys
import tempfile

MAX_COORD = 1e5  # src/io/task.h kMaxCoordinateMm


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def load_json(bin_dir, path, work, stem):
    out = os.path.join(work, stem + ".json")
    r = run([os.path.join(bin_dir, "fmp-pb"), "convert", path, "--to", "json", "-o", out])
    if r.returncode != 0:
        raise RuntimeError(f"fmp-pb convert {path}: {r.stderr.strip()}")
    with open(out) as f:
        return json.load(f)


def points(task):
    """Every world point of the task (statics, workspace corners, initial, goal)."""
    for s in task.get("static_objects", []):
        for v in s.get("vertices", []):
            yield v.get("x", 0.0), v.get("y", 0.0)
    ws = task["workspace"]
    for x in (ws["x"].get("min", 0.0), ws["x"].get("max", 0.0)):
        for y in (ws["y"].get("min", 0.0), ws["y"].get("max", 0.0)):
            yield x, y


def largest_coordinate(task):
    return max(max(abs(x), abs(y)) for x, y in points(task))


class Transform:
    def __init__(self, spec, task):
        self.spec = spec
        kind, *args = spec.split(":")
        self.scale, self.quarter, self.dx, self.dy = 1.0, 0, 0.0, 0.0
        self.back = None  # rotback: (angle rad, centre)
        self.turn = 0.0   # rot: angle rad (with the workspace frame)
        size = largest_coordinate(task)
        if kind == "move":
            room = math.floor(MAX_COORD - size - 1)
            vals = [(room if a.lstrip("-") == "max" else float(a)) * (-1 if a.startswith("-max") else 1)
                    for a in args]
            self.dx, self.dy = vals
        elif kind == "scale":
            self.scale = float(args[0])
        elif kind == "rot90":
            self.quarter = int(args[0]) % 4
        elif kind == "rot":
            self.turn = math.radians(float(args[0]))
        elif kind == "rotback":
            ws = task["workspace"]
            centre = (0.5 * (ws["x"].get("min", 0.0) + ws["x"].get("max", 0.0)),
                      0.5 * (ws["y"].get("min", 0.0) + ws["y"].get("max", 0.0)))
            self.back = (math.radians(float(args[0])), centre)
        else:
            raise ValueError(f"unknown transform {spec}")
        self.name = f"{kind}{'_'.join(a.replace('-', 'm') for a in args)}"

    @property
    def theta(self):
        return self.quarter * math.pi / 2

    def turn_back(self, x, y):
        a, (cx, cy) = self.back
        for t in (a, -a):
            c, s = math.cos(t), math.sin(t)
            x, y = cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy)
        return x, y

    def turned(self, x, y):
        c, s = math.cos(self.turn), math.sin(self.turn)
        return c * x - s * y, s * x + c * y

    def world(self, x, y):
        x, y = self.scale * x, self.scale * y
        for _ in range(self.quarter):
            x, y = -y, x
        return x + self.dx, y + self.dy

    def apply(self, task):
        if self.turn:
            return self.apply_turn(task)
        t = json.loads(json.dumps(task))
        t.pop("header", None)
        for s in t.get("static_objects", []):
            for v in s.get("vertices", []):
                if self.back:
                    v["x"], v["y"] = self.turn_back(v.get("x", 0.0), v.get("y", 0.0))
                else:
                    v["x"], v["y"] = self.world(v.get("x", 0.0), v.get("y", 0.0))
        for v in t["manipulated_object"].get("vertices", []):
            v["x"], v["y"] = self.scale * v.get("x", 0.0), self.scale * v.get("y", 0.0)
        ws = t["workspace"]
        xs, ys = [], []
        for x in (ws["x"].get("min", 0.0), ws["x"].get("max", 0.0)):
            for y in (ws["y"].get("min", 0.0), ws["y"].get("max", 0.0)):
                wx, wy = self.world(x, y)
                xs.append(wx)
                ys.append(wy)
        ws["x"] = {"min": min(xs), "max": max(xs)}
        ws["y"] = {"min": min(ys), "max": max(ys)}
        phi = ws["phi"]
        for key, unit in (("min_deg", 90.0), ("max_deg", 90.0), ("min_rad", math.pi / 2), ("max_rad", math.pi / 2)):
            if key in phi:
                phi[key] = phi[key] + self.quarter * unit
        if not phi.get("full_circle") and not any(k in phi for k in ("min_deg", "max_deg", "min_rad", "max_rad")):
            phi["min_rad"] = phi.get("min_rad", 0.0)
        for key in ("initial", "goal"):
            c = t.get(key)
            if c is None:
                continue
            c["x"], c["y"] = self.world(c.get("x", 0.0), c.get("y", 0.0))
            if "phi_deg" in c:
                c["phi_deg"] = c["phi_deg"] + 90.0 * self.quarter
            else:
                c["phi_rad"] = c.get("phi_rad", 0.0) + self.theta
                if phi.get("full_circle"):
                    c["phi_rad"] = math.remainder(c["phi_rad"], 2 * math.pi)
        if "rho_mm_per_rad" in t:
            t["rho_mm_per_rad"] *= self.scale
        u = t.get("uncertainty", {})
        for key in ("eps_pr_mm", "eps_s_mm", "eps_m_mm"):
            if key in u:
                u[key] *= self.scale
        if "eps_tau_nmm" in u:
            u["eps_tau_nmm"] *= self.scale
        placement = u.get("placement", {})
        for key in ("sigma_s_mm", "sigma_m_mm"):
            if key in placement:
                placement[key] *= self.scale
        control = t.get("control", {})
        if "goal_tolerance_mm" in control:
            control["goal_tolerance_mm"] *= self.scale
        return t


    def apply_turn(self, task):
        """rot:DEG: the task and its workspace frame turned by DEG about the origin."""
        t = json.loads(json.dumps(task))
        t.pop("header", None)
        for s in t.get("static_objects", []):
            for v in s.get("vertices", []):
                v["x"], v["y"] = self.turned(v.get("x", 0.0), v.get("y", 0.0))
        ws = t["workspace"]
        deg = math.degrees(self.turn)
        ws["frame_deg"] = ws.get("frame_deg", 0.0) + deg
        phi = ws["phi"]
        if not phi.get("full_circle"):
            # JSON leaves a zero bound out: both bounds of the unit in use.
            unit, amount = ("deg", deg) if any(k in phi for k in ("min_deg", "max_deg")) else ("rad", self.turn)
            for key in ("min_" + unit, "max_" + unit):
                phi[key] = phi.get(key, 0.0) + amount
        for key in ("initial", "goal"):
            c = t.get(key)
            if c is None:
                continue
            c["x"], c["y"] = self.turned(c.get("x", 0.0), c.get("y", 0.0))
            if "phi_deg" in c:
                c["phi_deg"] = c["phi_deg"] + deg
            else:
                c["phi_rad"] = c.get("phi_rad", 0.0) + self.turn
        return t


def decomposition(bin_dir, task_path, work, stem):
    pb = os.path.join(work, stem + ".cspace.pb")
    r = run([os.path.join(bin_dir, "cspace-build"), task_path, "-o", pb, "--quiet"])
    if r.returncode != 0:
        raise RuntimeError(f"cspace-build {task_path}: exit {r.returncode}: {r.stderr.strip()}")
    js = os.path.join(work, stem + ".cspace.json")
    r = run([os.path.join(bin_dir, "fmp-pb"), "convert", pb, "--to", "json", "-o", js])
    if r.returncode != 0:
        raise RuntimeError(f"fmp-pb convert {pb}: {r.stderr.strip()}")
    with open(js) as f:
        cs = json.load(f)
    stats = cs.get("stats", {})
    return {
        "slabs": len(cs.get("slabs", [])),
        "prisms": len(cs.get("prisms", [])),
        "items": len(cs.get("items", [])),
        "critical": [c.get("phi", 0.0) for c in cs.get("critical", [])],
        "bisection": stats.get("bisection_orientations", 0),
        "rounding": stats.get("rounding_orientations", 0),
    }


def check_task(index, task_path, opts):
    """Returns (rows, failures, notes, transformed task paths)."""
    rows, failures, notes, written = [], [], [], []
    stem = os.path.basename(task_path).rsplit(".", 1)[0]
    if stem == "task":
        stem = os.path.basename(os.path.dirname(os.path.abspath(task_path)))
    stem = f"{index:03d}-{stem}"
    try:
        task = load_json(opts.bin, task_path, opts.work, stem + "-orig")
        ref = decomposition(opts.bin, task_path, opts.work, stem + "-orig")
        rows.append([stem, "original", ref["slabs"], ref["prisms"], ref["items"], len(ref["critical"]),
                     ref["bisection"], ref["rounding"], ""])
        full = bool(task["workspace"]["phi"].get("full_circle"))
        for spec in opts.transforms.split(","):
            tr = Transform(spec, task)
            if tr.quarter and full:
                notes.append(f"{stem}: {spec} skipped (full circle: the range end stays at -pi)")
                continue
            moved = tr.apply(task)
            if any(abs(c) > MAX_COORD for x, y in points(moved) for c in (x, y)):
                notes.append(f"{stem}: {spec} skipped (a coordinate leaves +-{MAX_COORD:g} mm)")
                continue
            path = os.path.join(opts.work, f"{stem}-{tr.name}.json")
            with open(path, "w") as f:
                json.dump(moved, f, indent=1)
            got = decomposition(opts.bin, path, opts.work, f"{stem}-{tr.name}")
            written.append(path)
            diffs = []
            for key in ("slabs", "prisms", "items"):
                if got[key] != ref[key]:
                    diffs.append(f"{key} {ref[key]} -> {got[key]}")
            worst = 0.0
            if len(got["critical"]) != len(ref["critical"]):
                diffs.append(f"critical orientations {len(ref['critical'])} -> {len(got['critical'])}")
            else:
                for a, b in zip(ref["critical"], got["critical"]):
                    worst = max(worst, abs(b - tr.theta - a))
                if worst > opts.phi_tol:
                    diffs.append(f"critical orientations differ by up to {worst:.3g} rad")
            rows.append([stem, spec, got["slabs"], got["prisms"], got["items"], len(got["critical"]),
                         got["bisection"], got["rounding"], f"{worst:.1e}"])
            for d in diffs:
                failures.append(f"{stem}: {spec}: {d}")
    except Exception as e:  # a tool error or a bug of the checker: a failure, reported
        failures.append(f"{stem}: {type(e).__name__}: {e}")
    return rows, failures, notes, written


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True, help="directory of cspace-build, cspace-query, fmp-pb, placement-check")
    ap.add_argument("--transforms", default="move:3000:-3000,move:-30000:30000,move:-max:max,move:max:-max,rot90:1,scale:0.01,scale:100",
                    help="comma-separated transforms (see above)")
    ap.add_argument("--phi-tol", type=float, default=1e-9, help="critical orientations agree to this (rad)")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--work", help="directory for the files (default: a temporary one)")
    ap.add_argument("--soundness", action="store_true", help="also run check_cspace.py on every transformed task")
    ap.add_argument("--per-cell", type=int, default=2)
    ap.add_argument("--coverage", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--quiet", action="store_true", help="print only failures and the summary line")
    ap.add_argument("tasks", nargs="+", metavar="TASK")
    opts = ap.parse_args()
    tmp = None
    if not opts.work:
        tmp = tempfile.TemporaryDirectory()
        opts.work = tmp.name
    os.makedirs(opts.work, exist_ok=True)
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.jobs)) as ex:
        results = list(ex.map(lambda a: check_task(a[0], a[1], opts), enumerate(opts.tasks)))
    rows = [r for res in results for r in res[0]]
    failures = [f for res in results for f in res[1]]
    notes = [n for res in results for n in res[2]]
    written = [p for res in results for p in res[3]]
    if not opts.quiet:
        header = ["task", "transform", "slabs", "prisms", "items", "critical", "bisection", "rounding", "max-dphi"]
        table = [header] + rows
        widths = [max(len(str(row[k])) for row in table) for k in range(len(header))]
        for row in table:
            print("  ".join(str(c).ljust(widths[k]) if k < 2 else str(c).rjust(widths[k]) for k, c in enumerate(row)))
        for n in notes:
            print(f"note: {n}")
    for f in failures:
        print(f"FAIL: {f}")
    sound_rc = 0
    if opts.soundness and written:
        here = os.path.dirname(os.path.abspath(__file__))
        cmd = [sys.executable, os.path.join(here, "check_cspace.py"), "--bin", opts.bin, "--per-cell", str(opts.per_cell),
               "--coverage", str(opts.coverage), "--seed", str(opts.seed), "--jobs", str(opts.jobs),
               "--work", os.path.join(opts.work, "soundness")] + written
        r = run(cmd)
        lines = r.stdout.strip().splitlines()
        shown = lines if not opts.quiet else [l for l in lines if l.startswith("FAIL") or "failures in" in l]
        print("\n".join(shown))
        if r.returncode != 0:
            sound_rc = 1
            if r.stderr.strip():
                print(r.stderr.strip())
    print(f"check_invariance.py: {len(failures)} differences over {len(rows)} decompositions of {len(opts.tasks)} tasks"
          + (", soundness " + ("failed" if sound_rc else "0 failures") if opts.soundness else ""))
    if tmp:
        tmp.cleanup()
    return 1 if failures or sound_rc else 0


if __name__ == "__main__":
    sys.exit(main())
