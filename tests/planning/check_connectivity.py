#!/usr/bin/env python3
"""Property test of plan-synth over seeded random tasks:

  * a returned plan is collision-free: every configuration of `cspace-query path --step 0.01`
    is classified free by placement-check (the exact check on the placed polygons);
  * a NON-FEASIBLE answer is confirmed by an independent search of the free space that shares no
    code with src/cspace or src/graph: a grid over (x, y, phi) whose nodes and edges are certified
    with placement-check alone. An edge (a, b) is certified when clearance(a) + clearance(b) is at
    least the largest displacement of any point of the part along it (|dxy| + R |dphi|, R the
    part's radius): then the two clearance balls cover the motion. Uncertified edges are split at
    their middle, down to --split-depth. If the search joins initial and goal, the NON-FEASIBLE
    was false and the test fails (the search may miss narrow passages: it can only expose a false
    NON-FEASIBLE, never excuse a wrong plan);
  * no artefact (`fmp-pb dump` of cspace, graph and plan) holds a non-finite number;
  * every stage exits 0 (plan-synth 0 or 6).

Initial and goal configurations are drawn on purpose on critical orientations (parallel edge
orientations computed here from the polygons, and the ends of the phi range: slab boundaries), on
the lines of C-obstacle edges and workspace bounds at phi = 0 (where cell sides and flat sections
lie; axis-aligned rectangles make those lines exact), and at random. Each is kept only if
placement-check says free; the whole task must pass task-check.

usage: check_connectivity.py --bin BIN --count N --seed S [--jobs J] [--grid MM] [--split-depth D]
       [--keep DIR] [--corner-lines]
Deterministic for a given seed (tasks are drawn before any tool runs). Python standard library only.
"""
import argparse
import math
import multiprocessing
import os
import random
import re
import subprocess
import sys
import tempfile

GRID = 1.0 / 16.0
CORNER_LINES = False  # --corner-lines: also the "gap" kind (see main)
NONFINITE = re.compile(r"(?<![\w.])-?(nan|inf)(?![\w])", re.IGNORECASE)


def snap(v):
    return round(v / GRID) * GRID


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def rect(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def draw_geometry(rng):
    """Workspace half-width W, static polygons, the part, the phi range (deg)."""
    w = 16.0
    statics = []
    kind = rng.random()
    if kind < 0.35:
        # A wall across the workspace with one gap: narrower than the part or not.
        y0 = snap(rng.uniform(-3, 1))
        y1 = y0 + snap(rng.uniform(1, 3))
        gap_x = snap(rng.uniform(-6, 6))
        gap = snap(rng.uniform(1.0, 7.0))
        statics.append(rect(-w - 1, y0, gap_x - gap / 2, y1))
        statics.append(rect(gap_x + gap / 2, y0, w + 1, y1))
    for _ in range(rng.randint(1 if not statics else 0, 2)):
        cx, cy = snap(rng.uniform(-10, 10)), snap(rng.uniform(-10, 10))
        if rng.random() < 0.6:
            hw, hh = snap(rng.uniform(0.5, 4)), snap(rng.uniform(0.5, 4))
            statics.append(rect(cx - hw, cy - hh, cx + hw, cy + hh))
        else:
            r = rng.uniform(1.5, 4)
            a0 = rng.uniform(0, 2 * math.pi)
            pts = [(snap(cx + r * math.cos(a0 + k * 2 * math.pi / 3 + rng.uniform(-0.3, 0.3))),
                    snap(cy + r * math.sin(a0 + k * 2 * math.pi / 3 + rng.uniform(-0.3, 0.3)))) for k in range(3)]
            area = (pts[1][0] - pts[0][0]) * (pts[2][1] - pts[0][1]) - (pts[2][0] - pts[0][0]) * (pts[1][1] - pts[0][1])
            if abs(area) < 1:
                continue
            statics.append(pts if area > 0 else pts[::-1])
    if rng.random() < 0.7:
        a, b = snap(rng.uniform(0.5, 2.5)), snap(rng.uniform(0.5, 2.5))
        part = rect(-a, -b, a, b)
    else:
        part = [(snap(-1.5), snap(-1)), (snap(1.5), snap(-1)), (0.0, snap(1.5))]
    p = rng.choice([5, 10, 20, 45])
    phi = (-p, p) if rng.random() < 0.7 else (0, p)
    return w, statics, part, phi


def parallel_orientations(statics, part, phi_deg):
    """Orientations (deg) where an edge of the part is parallel to a static edge, in the range:
    phi = beta_l + pi - gamma_j with beta, gamma the outward normal angles."""
    out = []
    lo, hi = phi_deg
    for s in statics:
        for l in range(len(s)):
            dx, dy = s[(l + 1) % len(s)][0] - s[l][0], s[(l + 1) % len(s)][1] - s[l][1]
            beta = math.atan2(-dx, dy)
            for j in range(len(part)):
                ex, ey = part[(j + 1) % len(part)][0] - part[j][0], part[(j + 1) % len(part)][1] - part[j][1]
                gamma = math.atan2(-ex, ey)
                d = math.degrees(beta + math.pi - gamma)
                d = (d + 180) % 360 - 180
                if lo < d < hi:
                    out.append(d)
    return out


def candidates(rng, w, statics, part, phi_deg):
    """Configurations (kind, x, y, phi_deg): on lines between corners at one height ("gap"), on
    C-obstacle edge lines ("side"), at critical orientations ("critical"), at random; in this
    order of preference (the first two free ones are initial and goal)."""
    lo, hi = phi_deg
    crit = parallel_orientations(statics, part, phi_deg) + [float(lo), float(hi)]
    if lo <= 0 <= hi:
        crit.append(0.0)
    out = []
    # Lines of C-obstacle edges at phi = 0 for rectangles: a static rectangle grown by the part's
    # box (the Minkowski sum when the part is a rectangle too), and the workspace bounds.
    px = [p[0] for p in part]
    py = [p[1] for p in part]
    lines_x, lines_y = [-w, w], [-w, w]
    for s in statics:
        sx = [p[0] for p in s]
        sy = [p[1] for p in s]
        lines_x += [min(sx) - max(px), max(sx) - min(px)]
        lines_y += [min(sy) - max(py), max(sy) - min(py)]
    # Between two grown boxes whose tops (or bottoms) are at one height, on that line: the segment
    # joining their corners is a cell side, and at phi = 0 the prisms of one slab are flat on it
    # (peg-in-hole with the initial configuration at (0, 20, 0)).
    boxes = [(min(p[0] for p in s) - max(px), max(p[0] for p in s) - min(px),
              min(p[1] for p in s) - max(py), max(p[1] for p in s) - min(py)) for s in statics]
    if CORNER_LINES and lo <= 0 <= hi:
        for i, a in enumerate(boxes):
            for b in boxes[i + 1:]:
                left, right = (a, b) if a[1] <= b[0] else (b, a)
                if left[1] >= right[0]:
                    continue
                for y in {a[3] for _ in [0] if a[3] == b[3]} | {a[2] for _ in [0] if a[2] == b[2]}:
                    out.append(("gap", snap(rng.uniform(left[1], right[0])), y, 0.0))
    for _ in range(6):
        kind = rng.random()
        if kind < 0.3 and lo <= 0 <= hi:
            if rng.random() < 0.5:
                out.append(("side", rng.choice(lines_x), snap(rng.uniform(-w, w)), 0.0))
            else:
                out.append(("side", snap(rng.uniform(-w, w)), rng.choice(lines_y), 0.0))
        elif kind < 0.65:
            out.append(("critical", snap(rng.uniform(-w, w)), snap(rng.uniform(-w, w)), rng.choice(crit)))
        else:
            out.append(("random", rng.uniform(-w, w), rng.uniform(-w, w), rng.uniform(lo, hi)))
    return out


def task_text(name, w, statics, part, phi_deg, initial, goal):
    t = ['name: "%s"' % name]
    for i, s in enumerate(statics):
        t.append('static_objects { name: "s%d" %s }' % (i, " ".join("vertices { x: %r y: %r }" % p for p in s)))
    t.append('manipulated_object { name: "part" %s }' % " ".join("vertices { x: %r y: %r }" % p for p in part))
    t.append("workspace { x { min: %r max: %r } y { min: %r max: %r } phi { min_deg: %r max_deg: %r } }" %
             (-w, w, -w, w, float(phi_deg[0]), float(phi_deg[1])))
    t.append("initial { x: %r y: %r phi_deg: %r }" % tuple(initial[1:]))
    t.append("goal { x: %r y: %r phi_deg: %r }" % tuple(goal[1:]))
    return "\n".join(t) + "\n"


def classify(bin_dir, task, configs):
    """placement-check on (x, y, phi_rad) triples: [(class, distance)]."""
    text = "".join("%r %r %r\n" % c for c in configs)
    r = run([os.path.join(bin_dir, "placement-check"), task], input=text)
    if r.returncode != 0:
        raise RuntimeError("placement-check: " + r.stderr.strip())
    out = []
    for line in r.stdout.splitlines():
        f = line.split()
        out.append((f[-3], float(f[-1])))
    return out


def make_task(rng, index, bin_dir, work):
    """Draws tasks until one passes task-check with free initial and goal of the chosen kinds."""
    for attempt in range(200):
        w, statics, part, phi = draw_geometry(rng)
        cands = candidates(rng, w, statics, part, phi)
        path = os.path.join(work, "task-%03d.txtpb" % index)
        # A probe task whose own initial and goal are far from everything decides the candidates.
        with open(path, "w") as f:
            f.write(task_text("probe", w, statics, part, phi, ("", -w, -w, float(phi[0])), ("", -w, -w, float(phi[0]))))
        if run([os.path.join(bin_dir, "task-check"), "--quiet", path]).returncode != 0:
            continue
        cls = classify(bin_dir, path, [(c[1], c[2], c[3] * math.pi / 180) for c in cands])
        free = [c for c, (k, _) in zip(cands, cls) if k == "free"]
        if len(free) < 2:
            continue
        initial, goal = free[0], free[1]
        with open(path, "w") as f:
            f.write(task_text("prop-%03d" % index, w, statics, part, phi, initial, goal))
        if run([os.path.join(bin_dir, "task-check"), "--quiet", path]).returncode == 0:
            return path, initial[0] + "/" + goal[0], part
    raise RuntimeError("task %d: no valid task in 200 attempts" % index)


def radius(part):
    return max(math.hypot(x, y) for x, y in part)


def independent_search(bin_dir, task, part, w, phi_lo, phi_hi, initial, goal, grid, depth):
    """Whether a certified chain of placements joins initial and goal (see the module doc)."""
    R = radius(part)
    n_xy = int(round(2 * w / grid)) + 1
    dphi = grid / max(R, 1e-9)
    n_phi = max(2, int(math.ceil((phi_hi - phi_lo) / dphi)) + 1)
    xs = [-w + 2 * w * i / (n_xy - 1) for i in range(n_xy)]
    phis = [phi_lo + (phi_hi - phi_lo) * k / (n_phi - 1) for k in range(n_phi)]
    nodes = [(x, y, p) for x in xs for y in xs for p in phis] + [initial, goal]
    cls = classify(bin_dir, task, nodes)
    clear = {nodes[i]: (d if k == "free" else -1.0) for i, (k, d) in enumerate(cls)}
    parent = list(range(len(nodes)))
    index = {c: i for i, c in enumerate(nodes)}

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    def disp(a, b):
        return math.hypot(a[0] - b[0], a[1] - b[1]) + R * abs(a[2] - b[2])

    # Edges: grid neighbours, and initial/goal to the grid nodes of their cell.
    edges = []
    for i, x in enumerate(xs):
        for j, y in enumerate(xs):
            for k, p in enumerate(phis):
                a = (x, y, p)
                if clear[a] <= 0:
                    continue
                for b in ((xs[i + 1], y, p) if i + 1 < n_xy else None, (x, xs[j + 1], p) if j + 1 < n_xy else None,
                          (x, y, phis[k + 1]) if k + 1 < n_phi else None):
                    if b is not None and clear[b] > 0:
                        edges.append((a, b))
    for c in (initial, goal):
        if clear[c] <= 0:
            continue
        for a in nodes[:-2]:
            if clear[a] > 0 and abs(a[0] - c[0]) <= grid and abs(a[1] - c[1]) <= grid and abs(a[2] - c[2]) <= dphi:
                edges.append((c, a))
    # Certify, splitting the uncertified edges at their middle, level by level (one placement-check
    # call per level).
    pending = [(a, b, a, b) for a, b in edges]  # (edge ends, piece ends)
    pieces_ok = {}
    for level in range(depth + 1):
        todo, mids = [], []
        for a, b, u, v in pending:
            if clear[u] > 0 and clear[v] > 0 and clear[u] + clear[v] >= disp(u, v):
                pieces_ok.setdefault((a, b), []).append(True)
                continue
            if clear[u] <= 0 or clear[v] <= 0 or level == depth:
                pieces_ok.setdefault((a, b), []).append(False)
                continue
            m = tuple(0.5 * (s + t) for s, t in zip(u, v))
            todo.append((a, b, u, m))
            todo.append((a, b, m, v))
            if m not in clear:
                mids.append(m)
                clear[m] = None
        if mids:
            for m, (k, d) in zip(mids, classify(bin_dir, task, mids)):
                clear[m] = d if k == "free" else -1.0
        pending = todo
        if not pending:
            break
    for (a, b), oks in pieces_ok.items():
        if all(oks):
            parent[find(index[a])] = find(index[b])
    return find(index[initial]) == find(index[goal])


def check(job):
    index, task, kinds, part, bin_dir, work, grid, depth = job
    b = lambda t: os.path.join(bin_dir, t)
    base = os.path.join(work, "t%03d" % index)
    problems = []
    for cmd in ([b("cspace-build"), task, "-o", base + ".cs", "--quiet"],
                [b("graph-build"), base + ".cs", "-o", base + ".g", "--quiet"]):
        r = run(cmd)
        if r.returncode != 0:
            return index, kinds, "error", ["%s exit %d: %s" % (os.path.basename(cmd[0]), r.returncode, r.stderr.strip())]
    # The free path's connectivity is under test: --nominal (no uncertainty evaluation, so no
    # patches through contact space; check_plans.py checks the evaluated plans).
    r = run([b("plan-synth"), task, base + ".cs", base + ".g", "-o", base + ".p", "--quiet", "--nominal"])
    if r.returncode not in (0, 6):
        return index, kinds, "error", ["plan-synth exit %d: %s" % (r.returncode, r.stderr.strip())]
    verdict = "FREE" if r.returncode == 0 else "NON-FEASIBLE"
    for art in (".cs", ".g", ".p"):
        d = run([b("fmp-pb"), "dump", base + art]).stdout
        m = NONFINITE.search(d)
        if m:
            problems.append("%s holds a non-finite number: ...%s..." % (art, d[max(0, m.start() - 60):m.end()]))
    ws = run([b("placement-check"), task, "--print-workspace"]).stdout.split()
    w = float(ws[2])
    phi_lo, phi_hi = float(ws[7]), float(ws[8])
    text = open(task).read()
    ini = tuple(float(v) for v in re.search(r"initial \{ x: (\S+) y: (\S+) phi_deg: (\S+) \}", text).groups())
    goa = tuple(float(v) for v in re.search(r"goal \{ x: (\S+) y: (\S+) phi_deg: (\S+) \}", text).groups())
    ini = (ini[0], ini[1], ini[2] * math.pi / 180)
    goa = (goa[0], goa[1], goa[2] * math.pi / 180)
    if verdict == "FREE":
        path = run([b("cspace-query"), "path", base + ".p", "--step", "0.01"])
        if path.returncode != 0:
            problems.append("cspace-query path: " + path.stderr.strip())
        else:
            configs = []
            for line in path.stdout.splitlines():
                f = line.split()
                configs.append((float(f[2]), float(f[3]), float(f[4])))
            bad = [(c, k) for c, (k, _) in zip(configs, classify(bin_dir, task, configs)) if k != "free"]
            if bad:
                problems.append("plan not free at %d of %d configurations, first %r %s" % (len(bad), len(configs), bad[0][0], bad[0][1]))
    elif independent_search(bin_dir, task, part, w, phi_lo, phi_hi, ini, goa, grid, depth):
        problems.append("false NON-FEASIBLE: the independent grid search joins initial and goal")
    return index, kinds, verdict, problems


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--grid", type=float, default=1.0, help="grid spacing of the independent search, mm (default 1)")
    ap.add_argument("--split-depth", type=int, default=4, help="halvings of an uncertified edge (default 4)")
    ap.add_argument("--keep", help="keep the tasks and artefacts in this directory")
    ap.add_argument("--corner-lines", action="store_true",
                    help="also draw initial and goal between two corners at one height (the 'gap' kind); with "
                         "--count 200 --seed 15 its task 160 was a FREE plan through a zero-clearance gap that "
                         "penetrated the walls (tests/lit/plan-synth/Inputs/zero-clearance-gap.txtpb)")
    a = ap.parse_args()
    global CORNER_LINES
    CORNER_LINES = a.corner_lines
    work = a.keep or tempfile.mkdtemp(prefix="fmp-prop-")
    os.makedirs(work, exist_ok=True)
    rng = random.Random(a.seed)
    jobs = []
    for i in range(a.count):
        task, kinds, part = make_task(rng, i, a.bin, work)
        jobs.append((i, task, kinds, part, a.bin, work, a.grid, a.split_depth))
    with multiprocessing.Pool(a.jobs) as pool:
        results = sorted(pool.map(check, jobs))
    counts, failures = {}, 0
    kinds_count = {}
    for index, kinds, verdict, problems in results:
        counts[verdict] = counts.get(verdict, 0) + 1
        for k in kinds.split("/"):
            kinds_count[k] = kinds_count.get(k, 0) + 1
        if problems or verdict == "error":
            failures += 1
            print("task-%03d (%s, %s):" % (index, kinds, verdict))
            for p in problems:
                print("  " + p)
    print("%d tasks (seed %d, jobs %d, grid %g mm, split depth %d): %s; initial/goal kinds: %s; %d failed" %
          (a.count, a.seed, a.jobs, a.grid, a.split_depth,
           ", ".join("%s %d" % kv for kv in sorted(counts.items())),
           ", ".join("%s %d" % kv for kv in sorted(kinds_count.items())), failures))
    if not a.keep:
        subprocess.run(["rm", "-rf", work])
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
