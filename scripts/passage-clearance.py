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
`closed` with the lowest y reached.

    scripts/passage-clearance.py TASK --track=PHI0,PHI1,STEP --start=X,Y [--window MM] [--worst-world]
                                 [--worlds N [--seed S]]

The room along a turn: for each orientation from PHI0 to PHI1, the largest distance between M and the
static objects that M's reference point finds within --window mm of where the previous orientation's
room was largest (from X,Y at PHI0): a bounded local maximisation of the exact distance (a grid
refined down to 1e-4 mm), with the feature pairs (a vertex and an edge) within 0.01 mm of it. The
narrowest orientation of the track is the turn's bottleneck. With --worst-world the same track runs
in one world of the task's placement declaration built to close it: at the bottleneck every vertex
of those feature pairs moves toward the other part, a static vertex by sigma_s, a vertex of M by
sigma_m (an edge: both its ends), each vertex's moves summed and kept within its sigma, as the
declaration allows every corner to move (rigid placements leave the relative shape unchanged and
are left out), and each orientation is looked at within --window of its nominal best place.
`closed` at an orientation: no free place for M within the window there. With --worlds N the
track's three narrowest orientations are looked at again in N worlds drawn as the placement
declaration draws its shapes (every corner within its sigma, uniform in the disk, or on its circle
in a quarter of the worlds), and the distribution of their narrowest room is printed.
Python standard library only.
"""
import argparse
import heapq
import json
import math
import os
import random
import subprocess
import sys
import tempfile

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_task(task, fmp_pb):
    """The task as JSON (`fmp-pb convert`)."""
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "task.json")
        subprocess.run([fmp_pb, "convert", task, "--to", "json", "-o", out], check=True)
        with open(out) as f:
            return json.load(f)


def polygons(t):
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


def features(statics, m, x, y, phi, tol):
    """The vertex-edge pairs of M placed at (x, y, phi) and the static objects within tol of their
    distance: (part of the vertex 'm' or 's', static object, vertex index, edge index, unit vector
    from the vertex to the nearest point of the edge)."""
    c, s = math.cos(phi), math.sin(phi)
    placed = [(x + c * u - s * v, y + s * u + c * v) for u, v in m]
    found = []

    def pair(part, k, vi, ei, p, a, b):
        dx, dy = b[0] - a[0], b[1] - a[1]
        ll = dx * dx + dy * dy
        t = max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / ll))
        qx, qy = a[0] + t * dx - p[0], a[1] + t * dy - p[1]
        d = math.hypot(qx, qy)
        found.append((d, part, k, vi, ei, (qx / d, qy / d) if d > 0 else (0.0, 0.0)))

    for k, poly in enumerate(statics):
        for vi, p in enumerate(placed):
            for ei in range(len(poly)):
                pair("m", k, vi, ei, p, poly[ei], poly[(ei + 1) % len(poly)])
        for vi, q in enumerate(poly):
            for ei in range(len(placed)):
                pair("s", k, vi, ei, q, placed[ei], placed[(ei + 1) % len(placed)])
    low = min(f[0] for f in found)
    return sorted((f for f in found if f[0] <= low + tol), key=lambda f: f[0])


def roomiest(statics, m, phi, cx, cy, window):
    """The largest clearance of M at orientation phi with its reference point within window of
    (cx, cy): a 9 x 9 grid around the best place so far, halved until it is 1e-4 mm fine."""
    best, bx, by = clearance(statics, m, cx, cy, phi), cx, cy
    h = window / 4
    while h > 1e-4:
        moved = False
        for i in range(-4, 5):
            for j in range(-4, 5):
                x, y = bx + i * h, by + j * h
                if abs(x - cx) > window or abs(y - cy) > window:
                    continue
                c = clearance(statics, m, x, y, phi)
                if c > best:
                    best, nx, ny, moved = c, x, y, True
        if moved:
            bx, by = nx, ny
        else:
            h /= 2
    return best, bx, by


def track(statics, m, phis, start, window, centers=None):
    """The room at each orientation, looked for around the previous orientation's best place, or
    around centers[i] (x, y) where they are given."""
    rows, (x, y) = [], start
    for i, deg in enumerate(phis):
        if centers:
            x, y = centers[i]
        room, x, y = roomiest(statics, m, math.radians(deg), x, y, window)
        rows.append((deg, room, x, y))
    return rows


def print_track(statics, m, rows):
    for deg, room, x, y in rows:
        if room > 0:
            # fmp's names: s<object>v<vertex>/m<edge>, m<vertex>/s<object>e<edge>.
            pairs = " ".join(("s%dv%d/m%d" if f[1] == "s" else "m%d/s%de%d") %
                             ((f[2], f[3], f[4]) if f[1] == "s" else (f[3], f[2], f[4]))
                             for f in features(statics, m, x, y, math.radians(deg), 0.01))
            print("phi %8.3f deg: room %.4f mm at (%.4f, %.4f), nearest %s" % (deg, room, x, y, pairs))
        else:
            print("phi %8.3f deg: closed (nothing free within the window)" % deg)
    deg, room, x, y = min(rows, key=lambda r: r[1])
    print("narrowest: %.4f mm at phi %.3f deg, (%.4f, %.4f)" % (room, deg, x, y))
    return deg, room, x, y


def worst_world(statics, m, at, sigma_s, sigma_m):
    """Statics and M (its own frame) with the vertices of the bottleneck's feature pairs moved toward
    each other (see the module's text)."""
    deg, _, x, y = at
    phi = math.radians(deg)
    c, s = math.cos(phi), math.sin(phi)
    smove, mmove = {}, {}

    def add(table, key, v):
        old = table.get(key, (0.0, 0.0))
        table[key] = (old[0] + v[0], old[1] + v[1])

    for _, part, k, vi, ei, (ux, uy) in features(statics, m, x, y, phi, 0.01):
        if part == "m":  # M's vertex vi toward static edge ei of object k
            add(mmove, vi, (ux, uy))
            for e in (ei, (ei + 1) % len(statics[k])):
                add(smove, (k, e), (-ux, -uy))
        else:  # static vertex vi of object k toward M's edge ei
            add(smove, (k, vi), (ux, uy))
            for e in (ei, (ei + 1) % len(m)):
                add(mmove, e, (-ux, -uy))

    def clip(v, r):
        n = math.hypot(v[0], v[1])
        return (0.0, 0.0) if n == 0 else (v[0] * r / n, v[1] * r / n)

    new_statics = [list(p) for p in statics]
    for (k, vi), v in sorted(smove.items()):
        dx, dy = clip(v, sigma_s)
        new_statics[k][vi] = (statics[k][vi][0] + dx, statics[k][vi][1] + dy)
        x0, y0 = statics[k][vi]
        print("static object %d vertex %d (%g, %g) moves (%+.4f, %+.4f)" % (k, vi, x0, y0, dx, dy))
    new_m = list(m)
    for vi, v in sorted(mmove.items()):
        wx, wy = clip(v, sigma_m)
        dx, dy = c * wx + s * wy, -s * wx + c * wy  # into M's own frame
        new_m[vi] = (m[vi][0] + dx, m[vi][1] + dy)
        print("M vertex %d (%g, %g) moves (%+.4f, %+.4f) in its own frame" % (vi, m[vi][0], m[vi][1], dx, dy))
    return new_statics, new_m


def sampled_worlds(statics, m, rows, n, seed, sigma_s, sigma_m, window):
    rng = random.Random(seed)
    narrow = sorted(rows, key=lambda r: r[1])[:3]

    def disk(r, extreme):
        if extreme:
            t = rng.uniform(0, 2 * math.pi)
            return (r * math.cos(t), r * math.sin(t))
        while True:
            x, y = rng.uniform(-r, r), rng.uniform(-r, r)
            if x * x + y * y <= r * r:
                return (x, y)

    rooms, shut = [], 0
    for _ in range(n):
        extreme = rng.random() < 0.25
        def moved(p, r):
            dx, dy = disk(r, extreme)
            return (p[0] + dx, p[1] + dy)

        ws = [[moved(p, sigma_s) for p in poly] for poly in statics]
        wm = [moved(p, sigma_m) for p in m]
        room = min(roomiest(ws, wm, math.radians(deg), x, y, window)[0] for deg, _, x, y in narrow)
        rooms.append(room)
        shut += room <= 0
    rooms.sort()
    print("%d sampled worlds (seed %d), the narrowest room at phi %s deg: %d shut, min %.4f mm, 1 %% %.4f, "
          "5 %% %.4f, median %.4f" % (n, seed, ", ".join("%.3f" % r[0] for r in narrow), shut, rooms[0],
                                      rooms[int(0.01 * (n - 1))], rooms[int(0.05 * (n - 1))], rooms[(n - 1) // 2]))


def main_track(a, t):
    statics, m = polygons(t)
    try:
        phi0, phi1, step = [float(v) for v in a.track.split(",")]
        start = [float(v) for v in a.start.split(",")]
    except ValueError as e:
        sys.exit("passage-clearance.py: error: %s" % e)
    if len(start) != 2 or not step > 0 or phi1 < phi0 or not a.window > 0:
        sys.exit("passage-clearance.py: error: --track needs PHI0 <= PHI1 and STEP > 0, --start X,Y, --window > 0")
    phis = [phi0 + step * i for i in range(int(math.floor((phi1 - phi0) / step + 1e-9)) + 1)]
    rows = track(statics, m, phis, start, a.window)
    at = print_track(statics, m, rows)
    if not a.worst_world and not a.worlds:
        return
    pl = t.get("uncertainty", {}).get("placement")
    if pl is None:
        sys.exit("passage-clearance.py: error: %s: --worst-world and --worlds need a placement declaration" % a.task)
    sigma_s, sigma_m = float(pl.get("sigma_s_mm", 0)), float(pl.get("sigma_m_mm", 0))
    if a.worst_world:
        ws, wm = worst_world(statics, m, at, sigma_s, sigma_m)
        print("in that world:")
        print_track(ws, wm, track(ws, wm, phis, start, a.window, [(r[2], r[3]) for r in rows]))
    if a.worlds:
        sampled_worlds(statics, m, rows, a.worlds, a.seed, sigma_s, sigma_m, a.window)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("task")
    ap.add_argument("--phi-deg", help="orientations, comma-separated, degrees")
    ap.add_argument("--region", help="X0,X1,Y0,Y1 of M's reference point, mm")
    ap.add_argument("--to-y", type=float, help="the target row: y at most this, mm")
    ap.add_argument("--track", help="PHI0,PHI1,STEP: the room along a turn, degrees")
    ap.add_argument("--start", help="X,Y: where the track starts looking, mm")
    ap.add_argument("--window", type=float, default=0.3, help="how far from the last place to look, mm (default 0.3)")
    ap.add_argument("--worst-world", action="store_true", help="the track again in a world built to close it")
    ap.add_argument("--worlds", type=int, default=0, help="the narrowest orientations in N sampled worlds")
    ap.add_argument("--seed", type=int, default=1, help="the sampled worlds' seed (default 1)")
    ap.add_argument("--step", type=float, default=0.05, help="grid step, mm (default 0.05)")
    ap.add_argument("--fmp-pb", default=os.path.join(TOP, "build", "bin", "fmp-pb"))
    a = ap.parse_args()
    if a.track:
        if a.start is None:
            sys.exit("passage-clearance.py: error: --track needs --start X,Y")
        main_track(a, read_task(a.task, a.fmp_pb))
        return
    if a.phi_deg is None or a.region is None or a.to_y is None:
        sys.exit("passage-clearance.py: error: give --phi-deg, --region and --to-y, or --track and --start")
    try:
        region = [float(v) for v in a.region.split(",")]
        phis = [float(v) for v in a.phi_deg.split(",")]
    except ValueError as e:
        sys.exit("passage-clearance.py: error: %s" % e)
    if len(region) != 4 or region[0] >= region[1] or region[2] >= region[3] or not a.step > 0:
        sys.exit("passage-clearance.py: error: --region needs X0 < X1 and Y0 < Y1, --step > 0")
    statics, m = polygons(read_task(a.task, a.fmp_pb))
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
