#!/usr/bin/env python3
"""How much room a free passage leaves, at fixed orientations: for each orientation, the widest
free path of M's reference point from the top row of a rectangle of (x, y) down to a target row,
and its bottleneck: the smallest distance between M and the static objects along it, mm.

    scripts/passage-clearance.py TASK --phi-deg=-44,-45,-46 --region=X0,X1,Y0,Y1 --to-y=Y
                                 [--step MM] [--fmp-pb BIN/fmp-pb]

An independent check of what the decomposition says about a narrow passage (docs/EVALUATION.md,
"Why l-peg is NON-GUARANTEED at its own uncertainty"): it shares no code with fmp. The task is read
through `fmp-pb convert --to json`; M is placed at every point of a grid of --step mm over the region
at the orientation, and its distance to the static objects is computed exactly on the placed
polygons (0 where they overlap or M's vertex lies inside one: not free). The widest path from the top
row (y = Y1) to a point with y <= Y is a bottleneck search over the grid's 8-neighbours (a maximum
spanning path). A passage narrower than the step may be missed; halve the step to look closer.

Prints one line per orientation: the bottleneck (mm) and where the path reaches the target row, or
`closed` with the lowest y reached. Python standard library only.
"""
import argparse
import heapq
import json
import math
import os
import subprocess
import sys
import tempfile

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def polygons(task, fmp_pb):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "task.json")
        subprocess.run([fmp_pb, "convert", task, "--to", "json", "-o", out], check=True)
        with open(out) as f:
            t = json.load(f)
    pts = lambda obj: [(float(v.get("x", 0)), float(v.get("y", 0))) for v in obj["vertices"]]
    return [pts(o) for o in t["static_objects"]], pts(t["manipulated_object"])


def seg_dist(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    ll = dx * dx + dy * dy
    t = 0.0 if ll == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / ll))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def orient(p, q, r):
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def crosses(a, b, c, d):
    return orient(a, b, c) * orient(a, b, d) < 0 and orient(c, d, a) * orient(c, d, b) < 0


def inside(p, poly):
    x, y = p
    c = False
    for i in range(len(poly)):
        (x1, y1), (x2, y2) = poly[i], poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            c = not c
    return c


def clearance(statics, m, x, y, phi):
    """The distance between M placed at (x, y, phi) and the static objects; 0 when they overlap."""
    c, s = math.cos(phi), math.sin(phi)
    placed = [(x + c * u - s * v, y + s * u + c * v) for u, v in m]
    n = len(placed)
    best = math.inf
    for poly in statics:
        k = len(poly)
        for i in range(n):
            for j in range(k):
                if crosses(placed[i], placed[(i + 1) % n], poly[j], poly[(j + 1) % k]):
                    return 0.0
        if inside(placed[0], poly) or inside(poly[0], placed):
            return 0.0
        for p in placed:
            for j in range(k):
                best = min(best, seg_dist(p, poly[j], poly[(j + 1) % k]))
        for q in poly:
            for i in range(n):
                best = min(best, seg_dist(q, placed[i], placed[(i + 1) % n]))
    return best


def widest(statics, m, phi, region, step, to_y):
    x0, x1, y0, y1 = region
    xs = [x0 + step * i for i in range(int(round((x1 - x0) / step)) + 1)]
    ys = [y0 + step * j for j in range(int(round((y1 - y0) / step)) + 1)]
    free = {}
    for i, x in enumerate(xs):
        for j, y in enumerate(ys):
            c = clearance(statics, m, x, y, phi)
            if c > 0:
                free[i, j] = c
    top = len(ys) - 1
    best, heap = {}, []
    for i in range(len(xs)):
        if (i, top) in free:
            best[i, top] = free[i, top]
            heapq.heappush(heap, (-free[i, top], i, top))
    lowest = None
    while heap:
        nb, i, j = heapq.heappop(heap)
        if best.get((i, j), -1) > -nb:
            continue
        lowest = ys[j] if lowest is None else min(lowest, ys[j])
        if ys[j] <= to_y:
            return -nb, xs[i], ys[j], lowest
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                k = (i + di, j + dj)
                if k in free:
                    v = min(-nb, free[k])
                    if v > best.get(k, -1):
                        best[k] = v
                        heapq.heappush(heap, (-v, k[0], k[1]))
    return None, None, None, lowest


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("task")
    ap.add_argument("--phi-deg", required=True, help="orientations, comma-separated, degrees")
    ap.add_argument("--region", required=True, help="X0,X1,Y0,Y1 of M's reference point, mm")
    ap.add_argument("--to-y", type=float, required=True, help="the target row: y at most this, mm")
    ap.add_argument("--step", type=float, default=0.05, help="grid step, mm (default 0.05)")
    ap.add_argument("--fmp-pb", default=os.path.join(TOP, "build", "bin", "fmp-pb"))
    a = ap.parse_args()
    try:
        region = [float(v) for v in a.region.split(",")]
        phis = [float(v) for v in a.phi_deg.split(",")]
    except ValueError as e:
        sys.exit("passage-clearance.py: error: %s" % e)
    if len(region) != 4 or region[0] >= region[1] or region[2] >= region[3] or not a.step > 0:
        sys.exit("passage-clearance.py: error: --region needs X0 < X1 and Y0 < Y1, --step > 0")
    statics, m = polygons(a.task, a.fmp_pb)
    for deg in phis:
        b, x, y, lowest = widest(statics, m, math.radians(deg), region, a.step, a.to_y)
        if b is None:
            low = "nothing free in the top row" if lowest is None else "lowest y reached %.2f" % lowest
            print("phi %8.3f deg: closed (%s)" % (deg, low))
        else:
            print("phi %8.3f deg: bottleneck %.3f mm, reaches y <= %g at (%.2f, %.2f)" % (deg, b, a.to_y, x, y))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
