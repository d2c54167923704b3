#!/usr/bin/env python3
"""Random task generator for the C-space soundness tests (tests/cspace/check_cspace.py).

Writes N valid text-format fmp.v1.Task files (proto/task.proto) into DIR as task-000.txtpb ...:
1-3 static objects (convex polygons, axis-aligned rectangles and non-convex star-shaped polygons,
3-12 vertices, some with collinear vertices), a manipulated polygon (3-8 vertices, convex or not,
its reference point inside or near it), a workspace box, a phi range (width 10-360 deg, sometimes
the full circle, sometimes across +-180 deg), free initial and goal configurations (each candidate
is checked with placement-check, resampled until free) and small uncertainties. Every task is checked
with task-check before it is kept; a rejected one is drawn again.

Coordinates are multiples of 1/16 mm, so that they are exact in binary and in the text file, and
a collinear vertex inserted at the midpoint of an edge is exactly collinear.

Deterministic: the same --seed (and the same options and tools) gives the same files.

Usage: gen_tasks.py --count N --seed S --out DIR --bin BIN_DIR
"""

import argparse
import math
import os
import random
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "scripts"))
from taskgen import (GRID, SCHEMA_LINES, add_generator_arguments, configuration_line, polygon_text,  # noqa: E402
                     require_tools, snap, uncertainty_lines, workspace_lines, write_tasks)


def angles_around(rng, k):
    """k increasing angles in [0, 2pi) whose consecutive gaps are all below 0.8 pi."""
    while True:
        gaps = [rng.uniform(0.4, 1.6) for _ in range(k)]
        total = sum(gaps)
        gaps = [g / total * 2 * math.pi for g in gaps]
        if max(gaps) < 0.8 * math.pi:
            break
    start = rng.uniform(0, 2 * math.pi)
    out, a = [], start
    for g in gaps:
        out.append(a)
        a += g
    return out


def dedup(points):
    out = []
    for p in points:
        if not out or out[-1] != p:
            out.append(p)
    while len(out) > 1 and out[0] == out[-1]:
        out.pop()
    return out


def polygon(rng, kind, k, center, radius):
    """A polygon of about k vertices around center: 'convex' (on an ellipse), 'star' (random
    radii) or 'rect' (axis-aligned rectangle). Counter-clockwise, snapped to the grid."""
    cx, cy = center
    if kind == "rect":
        w = snap(rng.uniform(0.5, 1.0) * radius) or GRID * 8
        h = snap(rng.uniform(0.3, 1.0) * radius) or GRID * 8
        x0, y0 = snap(cx - w), snap(cy - h)
        pts = [(x0, y0), (x0 + 2 * w, y0), (x0 + 2 * w, y0 + 2 * h), (x0, y0 + 2 * h)]
        return pts
    angles = angles_around(rng, k)
    pts = []
    if kind == "convex":
        rx = radius
        ry = radius * rng.uniform(0.5, 1.0)
        tilt = rng.uniform(0, math.pi)
        for a in angles:
            ex, ey = rx * math.cos(a), ry * math.sin(a)
            pts.append((snap(cx + ex * math.cos(tilt) - ey * math.sin(tilt)),
                        snap(cy + ex * math.sin(tilt) + ey * math.cos(tilt))))
    else:
        for a in angles:
            r = radius * rng.uniform(0.35, 1.0)
            pts.append((snap(cx + r * math.cos(a)), snap(cy + r * math.sin(a))))
    return dedup(pts)


def add_collinear(rng, pts, max_vertices, count):
    """Inserts `count` exact edge midpoints (collinear vertices), staying within max_vertices."""
    pts = list(pts)
    for _ in range(count):
        if len(pts) >= max_vertices:
            break
        i = rng.randrange(len(pts))
        a, b = pts[i], pts[(i + 1) % len(pts)]
        m = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        if m != a and m != b:
            pts.insert(i + 1, m)
    return pts


def random_polygon(rng, min_k, max_k, center, radius, collinear_probability):
    kind = rng.choice(["convex", "convex", "star", "star", "rect"])
    k = rng.randint(min_k, max_k)
    pts = polygon(rng, kind, k, center, radius)
    if rng.random() < collinear_probability:
        pts = add_collinear(rng, pts, max_k, rng.randint(1, 2))
    return kind, pts


class Task:
    pass


def draw_task(rng, index, opts):
    t = Task()
    # Workspace box of the reference point.
    half_w = snap(rng.uniform(25, 60))
    half_h = snap(rng.uniform(25, 60))
    t.x = (-half_w, half_w)
    t.y = (-half_h, half_h)
    # Static objects: disjoint discs hold them, so they never overlap each other.
    n_static = rng.randint(1, opts.max_statics)
    discs = []
    t.statics = []
    attempts = 0
    while len(t.statics) < n_static and attempts < 200:
        attempts += 1
        r = rng.uniform(6, 25)
        c = (rng.uniform(-half_w - 5, half_w + 5), rng.uniform(-half_h - 5, half_h + 5))
        if any(math.hypot(c[0] - d[0][0], c[1] - d[0][1]) < r + d[1] + 1 for d in discs):
            continue
        discs.append((c, r))
        kind, pts = random_polygon(rng, 3, opts.max_static_vertices, c, r, 0.35)
        t.statics.append((kind, pts))
    # Manipulated object around a centre near the reference point (sometimes just outside it).
    r_m = rng.uniform(3, 12)
    off_scale = 0.3 if rng.random() < 0.8 else 1.2
    a = rng.uniform(0, 2 * math.pi)
    off = rng.uniform(0, off_scale) * r_m
    kind, pts = random_polygon(rng, 3, opts.max_manipulated_vertices,
                               (off * math.cos(a), off * math.sin(a)), r_m, 0.25)
    t.manipulated = (kind, pts)
    # Phi range.
    if rng.random() < 0.2:
        t.full_circle = True
        t.phi_deg = (-180.0, 180.0)
    else:
        width = rng.choice([rng.uniform(10, 60), rng.uniform(10, 359)])
        width = round(width * 2) / 2
        if width >= 360:
            width = 359.5
        if rng.random() < 0.1:
            lo = round(rng.uniform(180 - width, 180) * 2) / 2  # across +-180 deg
        else:
            lo = round(rng.uniform(-180, 180 - width) * 2) / 2
        t.full_circle = False
        t.phi_deg = (lo, lo + width)
    t.uncertainty = dict(
        eps_pr_mm=snap(rng.uniform(0.05, 0.2)),
        eps_phir_deg=round(rng.uniform(0.05, 0.2), 3),
        eps_s_mm=snap(rng.uniform(0.125, 1)),
        eps_m_mm=snap(rng.uniform(0.0625, 0.5)),
        friction={"mu": round(rng.uniform(0.1, 0.5), 2)},
    )
    t.name = f"random-{opts.seed}-{index:03d}"
    return t


def candidate_configs(rng, t, n):
    out = []
    for _ in range(n):
        x = snap(rng.uniform(*t.x))
        y = snap(rng.uniform(*t.y))
        lo, hi = t.phi_deg
        phi_deg = round(rng.uniform(lo, hi) * 4) / 4
        if t.full_circle and phi_deg >= 180:
            phi_deg -= 360
        out.append((x, y, phi_deg))
    return out


def phi_rad_of_deg(d):
    # As io/task.cc computes it: phi_deg * M_PI / 180 (math.radians rounds differently).
    return d * math.pi / 180


PROBE_X = 5000.0  # mm, far beyond every generated static object, within kMaxCoordinateMm


def task_text(t, initial, goal, seed, index, x_max=None):
    lines = [f"# Generated by tests/cspace/gen_tasks.py --seed {seed} (task {index}); do not edit."] + SCHEMA_LINES + [
        f'name: "{t.name}"',
        f'description: "random task: {len(t.statics)} static object(s) '
        f'({", ".join(k for k, _ in t.statics)}), {t.manipulated[0]} manipulated object"',
        "",
    ]
    for i, (kind, pts) in enumerate(t.statics):
        lines.append(polygon_text("static_objects", f"s{i}-{kind}", pts))
    lines.append(polygon_text("manipulated_object", f"m-{t.manipulated[0]}", t.manipulated[1]))
    lines.append("")
    x_range = t.x if x_max is None else (t.x[0], x_max)
    lines += workspace_lines(x_range, t.y, None if t.full_circle else t.phi_deg)
    lines.append("")
    lines += [configuration_line("initial", initial), configuration_line("goal", goal)]
    lines += [""] + uncertainty_lines(**t.uncertainty) + [""]
    return "\n".join(lines)


def run(cmd, stdin_text=None):
    return subprocess.run(cmd, input=stdin_text, capture_output=True, text=True)


def free_pair(t, rng, path, bin_dir, candidates=48):
    """Two free configurations among random candidates (checked by placement-check), or None."""
    configs = candidate_configs(rng, t, candidates)
    text = "".join(f"{x!r} {y!r} {phi_rad_of_deg(d)!r}\n" for x, y, d in configs)
    r = run([os.path.join(bin_dir, "placement-check"), path], text)
    if r.returncode != 0:
        return None, r.stderr.strip()
    classes = [line.split()[0] for line in r.stdout.splitlines()]
    free = [c for c, k in zip(configs, classes) if k == "free"]
    if len(free) < 2:
        return None, f"only {len(free)} of {candidates} candidates free"
    return (free[0], free[1]), ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_generator_arguments(ap, "directory of placement-check and task-check")
    ap.add_argument("--max-statics", type=int, default=3, help="static objects per task (1..)")
    ap.add_argument("--max-static-vertices", type=int, default=12)
    ap.add_argument("--max-manipulated-vertices", type=int, default=8)
    opts = ap.parse_args()
    require_tools("gen_tasks.py", opts.bin, ("placement-check", "task-check"))
    rng = random.Random(opts.seed)

    def attempt(index, tmp):
        t = draw_task(rng, index, opts)
        # placement-check reads the task through LoadTask, which insists that the initial and goal
        # configurations be free: probe with a copy whose box reaches far to the right and
        # whose initial and goal lie there, away from every static object. The candidates
        # are drawn in the real box, where the probe decides exactly as the real task would.
        with open(tmp, "w") as f:
            far = (PROBE_X, 0.0, t.phi_deg[0])
            f.write(task_text(t, far, far, opts.seed, index, x_max=PROBE_X))
        pair, why = free_pair(t, rng, tmp, opts.bin)
        if pair is None:
            return why
        with open(tmp, "w") as f:
            f.write(task_text(t, pair[0], pair[1], opts.seed, index))
        r = run([os.path.join(opts.bin, "task-check"), "--quiet", tmp])
        return r.stderr.strip() if r.returncode != 0 else None

    write_tasks("gen_tasks.py", opts, attempt)


if __name__ == "__main__":
    main()
