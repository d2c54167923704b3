#!/usr/bin/env python3
"""cspace-build benchmark: generated task families and the samples, one Markdown table each.

    bench/cspace_families.py --bin BIN_DIR [--repeat R] [--seed S] [--timeout T] [--quick]
                             [--large] [--family NAME ...] [--work DIR] [--out FILE]
                             [--before FILE] [--record FILE]

Families (DESIGN.md section 7), each varying one parameter with the others fixed:
  static          static vertices 10, 25, 50, 100, 200 (--quick: 10, 25, 50; --large adds 400,
                  800): one pocketed floor (an axis-aligned comb: random pockets, V-notches,
                  half-chamfered pockets and one chamfered goal pocket, drawn with --seed), a
                  10 x 6 mm block, phi range [-15, 15] deg; the floor grows wider with n;
  static-drafted  the same sizes, the walls of the random pockets leaning by up to 10 deg: their
                  parallel orientations with the block spread over the phi range (in the comb
                  they all fall on phi = 0), so the number of slabs grows with n;
  manipulated     manipulated vertices 4, 6, 8, 12, 16 (--quick: 4, 6, 8; --large adds 24, 32):
                  a convex polygon with its vertices on an ellipse (5.5 x 4 mm semi-axes) at
                  jittered angles, over a fixed pocketed floor of 20 vertices, phi [-15, 15] deg;
  phi             phi range width 10, 30, 90, 180, 360 deg = full circle (--quick: 10, 30, 90),
                  centred on 0: the chamfered peg-in-hole geometry (10 static, 6 manipulated
                  vertices; samples/chamfered-peg-in-hole), no seed;
  samples         each samples/*/task.txtpb as it is;
  cases           each bench/cases/*.txtpb as it is (static-400 and static-drafted-800 of seed 1,
                  the two large benchmark cases), built --cases-repeat times
                  (default 1) whatever --repeat says, so that the default `make bench` stays short.
Every generated task is checked with task-check (initial and goal free, inside the workspace)
before it is measured; a rejected task is an error of this script.

Each task is built R times (--repeat, default 3), one cspace-build process at a time
(cspace-build is single-threaded), with -v so that the candidate-orientation counts are printed.
Per task:
  * the counts of the summary line (slabs, prisms, items, C-edges);
  * the median wall time of the R runs (process start to exit: start-up, task loading and
    artefact writing included), the median CPU time (user + system), and the median of the
    time cspace-build reports itself;
  * the peak resident memory, max over the runs: GNU time's %M when /usr/bin/time is there
    (Debian package `time`); otherwise the child's ru_maxrss from os.wait4, which Linux inflates
    to at least this Python process's own size, so such a value at or below it is printed as an
    upper bound "<= X";
  * where the time goes: from the process start to the "candidate orientations" line
    (start-up, loading, candidate enumeration) and from that line to the summary (slab
    processing, adjacency, writing), timed as the lines arrive on stderr;
  * the artefact's stats from `fmp-pb dump`: bisection orientations (events the equations
    missed), rounding orientations (structure changes within rounding of a parallel
    orientation), triangulation splits.
A run over --timeout seconds (default 600; --quick: 60) is killed and recorded as "timeout"; the
larger sizes of that family are then not run and are shown as such.

The growth of cost: k in time ~ n^k, fitted by least squares on log-log over the sizes that
finished, for the vertex families (and the phi width), on the wall time, on the CPU time, on the
prism count and on the number of contact triples tested; also over the largest 3 sizes alone.

Before and after: --record FILE writes this run's per-task results (slices computed,
slabs, prisms, wall and CPU time, peak memory) as JSON; --before FILE reads such a recording (made
with the binaries of an earlier version: bench/cspace_before.json) and prints, per
family, a table of the cost before beside the cost after with the ratios. The number of exact
slices computed is what `cspace-build -v` prints ("N exact slices computed").

With --verify (make bench sets it), every task is also built once with `cspace-build
--verify-slabs` (every slab end probed by an exact slice) and the
two decompositions must be the same (`fmp-pb dump` without the header).

Exits 1 when cspace-build fails on a task or the --verify-slabs build differs (the table shows
its exit code and message; a timeout is not a failure). Deterministic: the same --seed gives the same task files (kept with --work
DIR). Prints the report on stdout; --out FILE also writes it there. Python standard library only.
"""

import argparse
import datetime
import json
import math
import os
import platform
import random
import re
import resource
import shlex
import signal
import statistics
import subprocess
import sys
import tempfile
import textwrap
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from taskgen import (SCHEMA_LINES, configuration_line, polygon_text, snap, uncertainty_lines,  # noqa: E402
                     workspace_lines)

SIZES = {  # family: (sizes, --quick sizes, sizes --large adds)
    "static": ([10, 25, 50, 100, 200], [10, 25, 50], [400, 800]),
    "static-drafted": ([10, 25, 50, 100, 200], [10, 25, 50], [400, 800]),
    "manipulated": ([4, 6, 8, 12, 16], [4, 6, 8], [24, 32]),
    "phi": ([10, 30, 90, 180, 360], [10, 30, 90], []),
}
FAMILY_ORDER = ["static", "static-drafted", "manipulated", "phi", "samples", "cases"]
SUMMARY_RE = re.compile(
    r"cspace-build: (\d+) slabs, (\d+) prisms, (\d+) items, (\d+) C-edges, ([0-9.]+) s")
CANDIDATES_RE = re.compile(
    r"cspace-build: (\d+) candidate orientations \((\d+) parallel pairs, (\d+) triples tested, "
    r"(\d+) roots, (\d+) triple events\)")
SLICES_RE = re.compile(r"cspace-build: (\d+) exact slices computed")


# ---------------------------------------------------------------------------------------------
# Task generation.


def feature_counts(n_vertices):
    """(pockets, notches, half-chamfered pockets) so that a floor with one chamfered goal pocket
    has exactly n_vertices: 4 (ends) + 6 (goal pocket) + 4 p + 3 v + 5 h."""
    m = n_vertices - 10
    if m < 0 or m in (1, 2, 5):
        raise ValueError(f"a pocketed floor cannot have {n_vertices} vertices")
    r = m % 4
    if r == 0:
        return m // 4, 0, 0
    if r == 1:
        return (m - 5) // 4, 0, 1
    if r == 2:
        return (m - 6) // 4, 2, 0
    return (m - 3) // 4, 1, 0


GOAL_POCKET = dict(width=16.0, depth=12.0, chamfer=2.0)  # mm


def pocketed_floor(rng, n_vertices, max_draft_deg=0.0):
    """A floor, top at y = 0, bottom at y = -30, whose top carries random pockets (4 vertices),
    V-notches (3), half-chamfered pockets (5) and, in the middle, the chamfered goal pocket (6),
    separated by flat lands. With max_draft_deg > 0 the side walls of the random pockets lean by
    a random angle in [-max, max] deg (a pocket narrowing or widening downwards), so that their
    parallel orientations with the manipulated object spread over the phi range instead of all
    falling on phi = 0. Returns (vertices CCW, x range), the goal pocket centred on x = 0."""

    def lean(depth):
        if max_draft_deg <= 0:
            return 0.0
        return snap(depth * math.tan(math.radians(rng.uniform(-max_draft_deg, max_draft_deg))))

    p, v, h = feature_counts(n_vertices)
    kinds = ["pocket"] * p + ["notch"] * v + ["half"] * h
    rng.shuffle(kinds)
    kinds.insert(len(kinds) // 2, "goal")
    top = []  # the top profile, left to right
    x = 0.0
    x += snap(rng.uniform(12, 18))  # left land
    goal_x = None
    for kind in kinds:
        if kind == "goal":
            w, d, c = GOAL_POCKET["width"], GOAL_POCKET["depth"], GOAL_POCKET["chamfer"]
            top += [(x, 0), (x + c, -c), (x + c, -d), (x + w - c, -d), (x + w - c, -c), (x + w, 0)]
            goal_x = x + w / 2
        elif kind == "pocket":
            w, d = snap(rng.uniform(6, 14)), snap(rng.uniform(3, 10))
            top += [(x, 0), (x + lean(d), -d), (x + w - lean(d), -d), (x + w, 0)]
        elif kind == "half":
            w, d, c = snap(rng.uniform(8, 14)), snap(rng.uniform(4, 10)), snap(rng.uniform(1, 2.5))
            top += [(x, 0), (x + c, -c), (x + c, -d), (x + w - lean(d), -d), (x + w, 0)]
        else:  # notch
            w, d = snap(rng.uniform(4, 10)), snap(rng.uniform(2, 6))
            top += [(x, 0), (x + snap(w * rng.uniform(0.3, 0.7)), -d), (x + w, 0)]
        x += w
        x += snap(rng.uniform(4, 10))  # land
    x += snap(rng.uniform(12, 18))  # right land
    x0, x1 = 0.0, x
    # Centre the floor's goal pocket on x = 0.
    shift = -snap(goal_x)
    bottom = -30.0
    pts = [(x0, bottom), (x1, bottom), (x1, 0.0)] + list(reversed(top)) + [(x0, 0.0)]
    pts = [(a + shift, b) for a, b in pts]
    assert len(pts) == n_vertices, (len(pts), n_vertices)
    return pts, (x0 + shift, x1 + shift)


def ellipse_polygon(rng, k, rx, ry):
    """k vertices on the ellipse x^2/rx^2 + y^2/ry^2 = 1 at jittered angles: convex, CCW."""
    step = 2 * math.pi / k
    pts = []
    for i in range(k):
        a = math.pi / k + i * step + rng.uniform(-0.2, 0.2) * step
        pts.append((snap(rx * math.cos(a)), snap(ry * math.sin(a))))
    return pts


def task_text(name, comment, statics, manipulated, x_range, y_range, phi, initial, goal):
    """phi: (min_deg, max_deg) or None for the full circle."""
    lines = [f"# {line}" for line in comment] + SCHEMA_LINES + [
        f'name: "{name}"',
        f'description: "cspace-build benchmark task {name}"',
        "",
    ]
    for static_name, pts in statics:
        lines.append(polygon_text("static_objects", static_name, pts))
    lines.append(polygon_text("manipulated_object", manipulated[0], manipulated[1]))
    lines += [""] + workspace_lines(x_range, y_range, phi) + [""]
    lines += [configuration_line("initial", initial), configuration_line("goal", goal)]
    lines += [""] + uncertainty_lines(0.1, 0.1, 1, 0.5, {"mu": 0.25}) + [""]
    return "\n".join(lines)


def floor_task(name, comment, floor, x_span, manipulated, half_height):
    """A task over a pocketed floor: the manipulated object goes from above the floor's left part
    into the goal pocket (centred on x = 0), phi range [-15, 15] deg."""
    depth = GOAL_POCKET["depth"]
    x_range = (snap(x_span[0] + 6), snap(x_span[1] - 6))
    y_range = (-depth - 2, 25.0)
    initial = (snap(x_range[0] + 0.25 * (x_range[1] - x_range[0])), 15.0, 0)
    goal = (0, snap(-depth + half_height + 1), 0)  # 1 mm above the goal pocket's floor
    return task_text(name, comment, [("pocketed-floor", floor)], manipulated, x_range, y_range,
                     (-15, 15), initial, goal)


DRAFT_DEG = 10.0  # the largest lean of a pocket wall in the static-drafted family
BLOCK = [(-5, -3), (5, -3), (5, 3), (-5, 3)]  # 10 x 6 mm, reference point at its centre


def static_family_task(n, seed):
    rng = random.Random(f"static-{seed}-{n}")
    floor, span = pocketed_floor(rng, n)
    comment = [f"Generated by bench/cspace_families.py --seed {seed}: family static, {n} static "
               "vertices; do not edit."]
    return floor_task(f"static-{n}", comment, floor, span, ("block", BLOCK), 3)


def drafted_family_task(n, seed):
    rng = random.Random(f"static-drafted-{seed}-{n}")
    floor, span = pocketed_floor(rng, n, max_draft_deg=DRAFT_DEG)
    comment = [f"Generated by bench/cspace_families.py --seed {seed}: family static-drafted, {n} "
               f"static vertices, pocket walls leaning up to {DRAFT_DEG:g} deg; do not edit."]
    return floor_task(f"static-drafted-{n}", comment, floor, span, ("block", BLOCK), 3)


def manipulated_family_task(k, seed):
    floor, span = pocketed_floor(random.Random(f"manipulated-floor-{seed}"), 20)
    poly = ellipse_polygon(random.Random(f"manipulated-{seed}-{k}"), k, 5.5, 4.0)
    half_height = max(-y for _, y in poly)
    comment = [f"Generated by bench/cspace_families.py --seed {seed}: family manipulated, {k} "
               "manipulated vertices; do not edit."]
    return floor_task(f"manipulated-{k}", comment, floor, span, (f"convex-{k}", poly), half_height)


# The chamfered peg-in-hole geometry (samples/chamfered-peg-in-hole): 3 mm chamfers on the hole's
# mouth, 2 mm on the peg's bottom corners, 0.5 mm clearance a side.
PEG_BLOCK = [(-60, -40), (60, -40), (60, 0), (13.5, 0), (10.5, -3), (10.5, -30), (-10.5, -30),
             (-10.5, -3), (-13.5, 0), (-60, 0)]
PEG = [(-8, -20), (8, -20), (10, -18), (10, 20), (-10, 20), (-10, -18)]


def phi_family_task(width_deg, seed):
    comment = [f"Generated by bench/cspace_families.py --seed {seed}: family phi, range width "
               f"{width_deg} deg (the seed is not used); do not edit."]
    phi = None if width_deg >= 360 else (-width_deg / 2, width_deg / 2)
    return task_text(f"phi-{width_deg}", comment, [("block", PEG_BLOCK)], ("peg", PEG),
                     (-50, 50), (-20, 60), phi, (-25, 40, 0), (0, -9, 0))


GENERATORS = {
    "static": static_family_task,
    "static-drafted": drafted_family_task,
    "manipulated": manipulated_family_task,
    "phi": phi_family_task,
}
PARAMETER = {
    "static": "static vertices",
    "static-drafted": "static vertices",
    "manipulated": "manipulated vertices",
    "phi": "phi range (deg)",
    "samples": "sample",
    "cases": "case",
}


# ---------------------------------------------------------------------------------------------
# Measurement.


class Run:
    pass


GNU_TIME = "/usr/bin/time"


def rss_method():
    """'time' when GNU time (Debian package `time`) is there, else 'rusage'."""
    return "time" if os.access(GNU_TIME, os.X_OK) else "rusage"


def run_once(cmd, timeout_s, method, rss_file):
    """Runs cmd once; returns a Run with wall_s, maxrss_kib, maxrss_upper (the value is only an
    upper bound), exit code, timed_out and the stderr lines, each with the time (s since the
    start) it arrived.

    The peak resident set: with method 'time', GNU time's %M (its child is forked from a small
    process). With 'rusage', the child's ru_maxrss from os.wait4; Linux carries the high-water
    mark of the memory the child had before exec (a copy of this Python process) into it, so a
    value not above this process's own peak is only an upper bound of cspace-build's."""
    r = Run()
    r.lines = []
    fired = threading.Event()
    if method == "time":
        cmd = [GNU_TIME, "-f", "%M", "-o", rss_file] + cmd
    own_kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, bufsize=1,
                            start_new_session=True)

    def read():
        for line in proc.stderr:
            r.lines.append((time.perf_counter() - start, line.rstrip("\n")))

    def kill():
        fired.set()
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # GNU time and cspace-build
        except ProcessLookupError:
            pass

    reader = threading.Thread(target=read)
    reader.start()
    timer = threading.Timer(timeout_s, kill)
    timer.start()
    _, status, usage = os.wait4(proc.pid, 0)
    r.wall_s = time.perf_counter() - start
    timer.cancel()
    reader.join()
    proc.stderr.close()
    proc.returncode = os.waitstatus_to_exitcode(status)
    r.exit = proc.returncode
    r.cpu_s = usage.ru_utime + usage.ru_stime  # the child and its reaped children
    r.timed_out = fired.is_set()
    r.maxrss_upper = False
    if method == "time":
        r.maxrss_kib = None
        try:
            with open(rss_file) as f:
                last = f.read().split()
            r.maxrss_kib = int(last[-1]) if last and last[-1].isdigit() else None
        except OSError:
            pass
    else:
        r.maxrss_kib = usage.ru_maxrss  # KiB on Linux
        r.maxrss_upper = r.maxrss_kib <= own_kib
    return r


class Result:
    pass


def measure(bin_dir, task, artefact, repeat, timeout_s, method):
    res = Result()
    res.status = "ok"
    res.runs = []
    cmd = [os.path.join(bin_dir, "cspace-build"), "-v", task, "-o", artefact]
    res.command = cmd
    for _ in range(repeat):
        r = run_once(cmd, timeout_s, method, artefact + ".rss")
        res.runs.append(r)
        if r.timed_out:
            res.status = "timeout"
            return res
        if r.exit != 0:
            errors = [line for _, line in r.lines if "error:" in line]
            why = errors[-1].split("error:", 1)[1].strip() if errors else ""
            res.status = f"failed: exit {r.exit}" + (f" ({why})" if why else "")
            res.stderr = "\n".join(line for _, line in r.lines[-20:])
            return res
        summary = [(t, SUMMARY_RE.search(line)) for t, line in r.lines if SUMMARY_RE.search(line)]
        cands = [(t, CANDIDATES_RE.search(line)) for t, line in r.lines
                 if CANDIDATES_RE.search(line)]
        if not summary or not cands:
            res.status = "no summary line"
            res.stderr = "\n".join(line for _, line in r.lines[-20:])
            return res
        r.summary_t, m = summary[-1]
        r.counts = tuple(int(m.group(i)) for i in range(1, 5))
        r.build_s = float(m.group(5))
        r.cand_t, m = cands[-1]
        r.cand = tuple(int(m.group(i)) for i in range(1, 6))
        slices = [SLICES_RE.search(line) for _, line in r.lines if SLICES_RE.search(line)]
        r.slices = int(slices[-1].group(1)) if slices else None
    counts = {r.counts for r in res.runs}
    if len(counts) != 1:
        res.status = f"counts differ between runs: {sorted(counts)}"
        return res
    res.counts = res.runs[0].counts
    res.cand = res.runs[0].cand
    res.slices = res.runs[0].slices
    res.wall_s = statistics.median(r.wall_s for r in res.runs)
    res.build_s = statistics.median(r.build_s for r in res.runs)
    res.cpu_s = statistics.median(r.cpu_s for r in res.runs)
    res.to_cand_s = statistics.median(r.cand_t for r in res.runs)
    res.after_cand_s = statistics.median(r.summary_t - r.cand_t for r in res.runs)
    rss = [r.maxrss_kib for r in res.runs if r.maxrss_kib is not None]
    res.maxrss_mib = max(rss) / 1024.0 if rss else None
    res.maxrss_upper = any(r.maxrss_upper for r in res.runs)
    res.stats = artefact_stats(bin_dir, artefact, timeout_s)
    return res


def artefact_stats(bin_dir, artefact, timeout_s):
    """The stats { ... } block of `fmp-pb dump`, as a dict of ints/floats ({} if unavailable)."""
    try:
        p = subprocess.run([os.path.join(bin_dir, "fmp-pb"), "dump", artefact],
                           capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return {}
    i = p.stdout.rfind("stats {")
    if p.returncode != 0 or i < 0:
        return {}
    out = {}
    for key, value in re.findall(r"(\w+): ([0-9.eE+-]+)", p.stdout[i:]):
        out[key] = float(value)
    return out


def payload_dump(bin_dir, artefact, timeout_s):
    """`fmp-pb dump --payload` of an artefact: without its header (which records the options)."""
    p = subprocess.run([os.path.join(bin_dir, "fmp-pb"), "dump", "--payload", artefact],
                       capture_output=True, text=True, timeout=timeout_s)
    if p.returncode != 0:
        return None
    return p.stdout.splitlines()


def verify_slabs(bin_dir, task, artefact, timeout_s):
    """Builds task with --verify-slabs; "" when its decomposition equals artefact's, else why."""
    verified = artefact + ".verified.pb"
    cmd = [os.path.join(bin_dir, "cspace-build"), "--quiet", "--verify-slabs", task, "-o", verified]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        return "the --verify-slabs build timed out"
    if r.returncode != 0:
        return f"the --verify-slabs build failed: exit {r.returncode}"
    a, b = payload_dump(bin_dir, artefact, timeout_s), payload_dump(bin_dir, verified, timeout_s)
    if a is None or b is None or a != b:
        return "differs from the --verify-slabs build (an event the equations missed)"
    return ""


def check_task(bin_dir, path):
    p = subprocess.run([os.path.join(bin_dir, "task-check"), "--quiet", path],
                       capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"cspace_families.py: error: {path}: task-check rejects a generated task "
                 f"(exit {p.returncode}): {p.stderr.strip()}")


# ---------------------------------------------------------------------------------------------
# Report.


def wrap_prose(lines, width=100):
    """Wraps the prose lines of the report at width columns (tables, headings and the command
    line stay as they are); a list item's continuation lines are indented by 2."""
    out = []
    for line in lines:
        if len(line) <= width or line.startswith(("|", "#", "- command")):
            out.append(line)
            continue
        indent = "  " if line.startswith("- ") else ""
        out += textwrap.wrap(line, width, subsequent_indent=indent, break_long_words=False,
                             break_on_hyphens=False)
    return out


def fit_exponent(xs, ys):
    """Least-squares slope of log y on log x, or None with fewer than 2 usable points."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys) if x > 0 and y and y > 0]
    if len(pts) < 2:
        return None
    mx = sum(p[0] for p in pts) / len(pts)
    my = sum(p[1] for p in pts) / len(pts)
    sxx = sum((p[0] - mx) ** 2 for p in pts)
    if sxx == 0:
        return None
    return sum((p[0] - mx) * (p[1] - my) for p in pts) / sxx


def machine_text(bin_dir):
    def first(path, key):
        try:
            with open(path) as f:
                for line in f:
                    if line.startswith(key):
                        return line.split(":", 1)[1].strip() if ":" in line else line
        except OSError:
            pass
        return "?"

    cpu = first("/proc/cpuinfo", "model name")
    mem_kib = first("/proc/meminfo", "MemTotal").split()[0]
    ram = f"{int(mem_kib) / 1024 / 1024:.1f} GiB" if mem_kib.isdigit() else "?"
    os_name = "?"
    try:
        with open("/etc/os-release") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    os_name = line.split("=", 1)[1].strip().strip('"')
    except OSError:
        pass
    cache = {}
    cache_path = os.path.join(os.path.dirname(os.path.abspath(bin_dir)), "CMakeCache.txt")
    try:
        with open(cache_path) as f:
            for line in f:
                m = re.match(r"(CMAKE_CXX_COMPILER|CMAKE_BUILD_TYPE|CMAKE_CXX_FLAGS_RELEASE)"
                             r":\w+=(.*)", line)
                if m:
                    cache[m.group(1)] = m.group(2)
    except OSError:
        pass
    compiler = "?"
    if cache.get("CMAKE_CXX_COMPILER"):
        try:
            compiler = subprocess.run([cache["CMAKE_CXX_COMPILER"], "--version"],
                                      capture_output=True, text=True).stdout.splitlines()[0]
        except (OSError, IndexError):
            pass
    commit = "?"
    try:
        commit = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short=12", "HEAD"],
                                capture_output=True, text=True).stdout.strip() or "?"
        dirty = subprocess.run(["git", "-C", ROOT, "diff-index", "--quiet", "HEAD", "--"],
                               capture_output=True).returncode != 0
        if dirty:
            commit += " (with uncommitted changes in the working tree)"
    except OSError:
        pass
    return [
        f"- machine: {os.cpu_count()} logical CPUs (nproc), {cpu}, {ram} RAM, {os_name}, "
        f"kernel {platform.release()}",
        f"- compiler: {compiler}; build type {cache.get('CMAKE_BUILD_TYPE', '?')} "
        f"(CMAKE_CXX_FLAGS_RELEASE `{cache.get('CMAKE_CXX_FLAGS_RELEASE', '?')}`), "
        f"binaries in `{bin_dir}`",
        f"- source: commit {commit}",
    ]


def rss_text(res):
    if res.maxrss_mib is None:
        return "?"
    return ("<= " if res.maxrss_upper else "") + f"{res.maxrss_mib:.1f}"


def family_tables(family, rows, opts):
    """rows: list of (parameter, Result or None)."""
    out = [f"### {family}", ""]
    out.append(f"| {PARAMETER[family]} | slabs | prisms | items | C-edges | median s | "
               "CPU s | build s | max RSS MiB |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for param, res in rows:
        if res is None or res.status != "ok":
            why = "not run (a smaller size timed out)" if res is None else res.status
            if res is not None and res.status == "timeout":
                why = f"timeout (> {opts.timeout:g} s)"
            out.append(f"| {param} | {why} | | | | | | | |")
            continue
        s, p, i, e = res.counts
        out.append(f"| {param} | {s} | {p} | {i} | {e} | {res.wall_s:.3f} | {res.cpu_s:.3f} | "
                   f"{res.build_s:.3f} | "
                   f"{rss_text(res)} |")
    out.append("")
    out.append("Where the time goes (`cspace-build -v`; times are medians, s):")
    out.append("")
    out.append(f"| {PARAMETER[family]} | candidate orientations | parallel pairs | "
               "triples tested | triple roots | triple events | bisections | rounding | "
               "triangulation splits | start to candidates s | candidates to end s |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for param, res in rows:
        if res is None or res.status != "ok":
            continue
        c = res.cand
        st = res.stats
        bis = int(st.get("bisection_orientations", 0)) if st else "?"
        rnd = int(st.get("rounding_orientations", 0)) if st else "?"
        spl = int(st.get("triangulation_splits", 0)) if st else "?"
        out.append(f"| {param} | {c[0]} | {c[1]} | {c[2]} | {c[3]} | {c[4]} | {bis} | {rnd} | "
                   f"{spl} | {res.to_cand_s:.3f} | {res.after_cand_s:.3f} |")
    out.append("")
    if family in GENERATORS:
        ok = [(param, res) for param, res in rows if res is not None and res.status == "ok"]
        xs = [param for param, _ in ok]
        what = {"static": "static vertices n", "static-drafted": "static vertices n",
                "manipulated": "manipulated vertices n",
                "phi": "phi range width n (deg)"}[family]
        parts = []
        for label, ys in (("wall time", [r.wall_s for _, r in ok]),
                          ("CPU time", [r.cpu_s for _, r in ok]),
                          ("prisms", [r.counts[1] for _, r in ok]),
                          ("triples tested", [r.cand[2] for _, r in ok])):
            k = fit_exponent(xs, ys)
            k3 = fit_exponent(xs[-3:], ys[-3:]) if len(xs) > 3 else None
            if k is not None:
                text = f"{label} ~ n^{k:.2f}"
                if k3 is not None:
                    text += f" (n^{k3:.2f} over the largest 3)"
                parts.append(text)
        missing = len(rows) - len(ok)
        note = f"; {missing} size(s) without a result are left out of the fit" if missing else ""
        if parts:
            out.append(f"Growth with {what}, least squares on log-log over {len(ok)} sizes "
                       f"{xs}{note}: " + "; ".join(parts) + ".")
        else:
            out.append(f"Growth with {what}: too few sizes finished to fit an exponent{note}.")
        out.append("")
    return out


def record(report_rows):
    """{family: {parameter: {slices, slabs, prisms, wall_s, cpu_s, maxrss_mib}}} of the tasks
    that built."""
    out = {}
    for family, rows in report_rows.items():
        for param, res in rows:
            if res is None or res.status != "ok":
                continue
            out.setdefault(family, {})[str(param)] = {
                "slices": res.slices, "slabs": res.counts[0], "prisms": res.counts[1],
                "wall_s": round(res.wall_s, 4), "cpu_s": round(res.cpu_s, 4),
                "maxrss_mib": None if res.maxrss_mib is None else round(res.maxrss_mib, 1)}
    return out


def before_after_tables(before, after, families):
    """Per family: the cost before (a --record file) beside the cost after (this run)."""
    src = before.get("source", "?").replace("- source: ", "")
    out = ["### before and after", "",
           f"Before: `{before.get('command', '?')}` on {before.get('date', '?')}, {src}. After: this "
           "run. CPU s is user + system (the machine is shared; wall times move with its load); "
           "*x* is before / after.", ""]
    ratio = lambda b, a: f"{b / a:.2f}" if a and b else "?"
    num = lambda v, f="{}": "?" if v is None else f.format(v)
    for family in families:
        b_rows, a_rows = before.get("results", {}).get(family, {}), after.get(family, {})
        keys = [k for k in a_rows if k in b_rows]
        if not keys:
            continue
        out += [f"{family}:", "",
                f"| {PARAMETER[family]} | slices before | after | slabs before | after | prisms before | "
                "after | CPU s before | after | x | max RSS MiB before | after |",
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        for k in keys:
            b, a = b_rows[k], a_rows[k]
            out.append(f"| {k} | {num(b['slices'])} | {num(a['slices'])} | {b['slabs']} | {a['slabs']} | "
                       f"{b['prisms']} | {a['prisms']} | {b['cpu_s']:.3f} | {a['cpu_s']:.3f} | "
                       f"{ratio(b['cpu_s'], a['cpu_s'])} | {num(b['maxrss_mib'], '{:.1f}')} | "
                       f"{num(a['maxrss_mib'], '{:.1f}')} |")
        out.append("")
    return out


# ---------------------------------------------------------------------------------------------


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n", 2)[2])
    ap.add_argument("--bin", required=True, help="directory of cspace-build, task-check, fmp-pb")
    ap.add_argument("--repeat", type=int, default=3, help="runs per task, median (default 3)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the generated families (1)")
    ap.add_argument("--timeout", type=float, default=None,
                    help="per-run time limit, s (default 600; --quick: 60)")
    ap.add_argument("--quick", action="store_true", help="smaller sizes (the run takes < 2 min)")
    ap.add_argument("--large", action="store_true",
                    help="also the sizes beyond the standard ones (static 400, 800; "
                    "manipulated 24, 32)")
    ap.add_argument("--family", action="append", choices=FAMILY_ORDER,
                    help="run only this family (repeatable; default all)")
    ap.add_argument("--work", help="keep the task files and artefacts in this directory")
    ap.add_argument("--out", help="also write the report to this file")
    ap.add_argument("--cases-repeat", type=int, default=1,
                    help="runs per task of the 'cases' family (default 1)")
    ap.add_argument("--before", help="a --record file of an earlier build: print before and after")
    ap.add_argument("--record", help="write this run's per-task results (JSON) to this file")
    ap.add_argument("--verify", action="store_true",
                    help="also build every task once with --verify-slabs (every slab end probed "
                         "by an exact slice) and require the same decomposition")
    opts = ap.parse_args()
    if opts.repeat < 1:
        sys.exit("cspace_families.py: error: --repeat must be >= 1")
    if opts.timeout is None:
        opts.timeout = 60.0 if opts.quick else 600.0
    for tool in ("cspace-build", "task-check", "fmp-pb"):
        if not os.access(os.path.join(opts.bin, tool), os.X_OK):
            sys.exit(f"cspace_families.py: error: {opts.bin}: no executable {tool}")
    families = [f for f in FAMILY_ORDER if not opts.family or f in opts.family]
    method = rss_method()
    work = opts.work or tempfile.mkdtemp(prefix="fmp-cspace-bench-")
    os.makedirs(work, exist_ok=True)

    command = "bench/cspace_families.py " + " ".join(
        shlex.quote(a) for a in sys.argv[1:])
    started = datetime.datetime.now(datetime.timezone.utc)
    load_before = os.getloadavg()
    t_all = time.perf_counter()
    report_rows = {}
    for family in families:
        rows = []
        if family == "samples":
            sample_dir = os.path.join(ROOT, "samples")
            cases = [(name, os.path.join(sample_dir, name, "task.txtpb"))
                     for name in sorted(os.listdir(sample_dir))
                     if os.path.isfile(os.path.join(sample_dir, name, "task.txtpb"))]
        elif family == "cases":
            case_dir = os.path.join(HERE, "cases")
            cases = [(name[:-len(".txtpb")], os.path.join(case_dir, name))
                     for name in sorted(os.listdir(case_dir)) if name.endswith(".txtpb")]
        else:
            sizes = SIZES[family][1] if opts.quick else SIZES[family][0]
            if opts.large:
                sizes = sizes + SIZES[family][2]
            cases = []
            for n in sizes:
                path = os.path.join(work, f"{family}-{n}.txtpb")
                with open(path, "w") as f:
                    f.write(GENERATORS[family](n, opts.seed))
                cases.append((n, path))
        timed_out = False
        for param, path in cases:
            if timed_out:
                rows.append((param, None))
                continue
            check_task(opts.bin, path)
            artefact = os.path.join(work, f"{family}-{param}.cspace.pb")
            print(f"cspace_families.py: {family} {param} ...", file=sys.stderr, flush=True)
            repeat = opts.cases_repeat if family == "cases" else opts.repeat
            res = measure(opts.bin, path, artefact, repeat, opts.timeout, method)
            if opts.verify and res.status == "ok":
                why = verify_slabs(opts.bin, path, artefact, opts.timeout)
                if why:
                    res.status = why
            if res.status == "ok":
                print(f"cspace_families.py:   {res.counts[0]} slabs, {res.counts[1]} prisms, "
                      f"median {res.wall_s:.3f} s, {rss_text(res)} MiB", file=sys.stderr,
                      flush=True)
            else:
                print(f"cspace_families.py:   {res.status}: {' '.join(res.command)}",
                      file=sys.stderr, flush=True)
                if getattr(res, "stderr", None):
                    print(res.stderr, file=sys.stderr)
            if res.status == "timeout":
                timed_out = True
            rows.append((param, res))
        report_rows[family] = rows
    elapsed = time.perf_counter() - t_all
    load_after = os.getloadavg()

    lines = ["## cspace-build", ""]
    lines += machine_text(opts.bin)
    lines += [
        f"- date: {started.strftime('%Y-%m-%d %H:%M UTC')}; the whole run took {elapsed:.0f} s; "
        f"load average (1 min) {load_before[0]:.2f} before, {load_after[0]:.2f} after",
        f"- command: `{command}`",
        f"- settings: seed {opts.seed}, {opts.repeat} run(s) per task (median time, max RSS), "
        f"per-run time limit {opts.timeout:g} s, one cspace-build at a time "
        "(single-threaded), `cspace-build -v TASK -o CSPACE`; peak memory "
        + ("by GNU time's %M (`/usr/bin/time -f %M`)" if method == "time" else
           "by the child's ru_maxrss (os.wait4; `<=` marks a value that is only an upper "
           "bound: no /usr/bin/time on this machine)"),
        f"- task files: `{work}`" + ("" if opts.work else " (a temporary directory; keep them "
                                      "with --work DIR)"),
        "",
        "Columns: *median s* is the wall time of the process (start-up, task loading and writing "
        "the artefact included); *CPU s* its user + system time (median), which other load on "
        "the machine disturbs less; *build s* is the time cspace-build reports for the "
        "decomposition itself; *max RSS* is the peak resident set of the process. "
        "*start to candidates* is the wall time until the candidate orientations are known "
        "(start-up, loading, the enumeration of parallel pairs and contact triples); "
        "*candidates to end* is the rest (certifying and triangulating the slabs, C-items, "
        "adjacency, writing).",
        "",
    ]
    for family in families:
        lines += family_tables(family, report_rows[family], opts)
    recorded = record(report_rows)
    if opts.before:
        with open(opts.before) as f:
            before = json.load(f)
        lines += before_after_tables(before, recorded, families)
    if opts.record:
        with open(opts.record, "w") as f:
            json.dump({"command": command, "source": machine_text(opts.bin)[2],
                       "date": started.strftime('%Y-%m-%d %H:%M UTC'), "results": recorded},
                      f, indent=1, sort_keys=True)
            f.write("\n")
    text = "\n".join(wrap_prose(lines))
    print(text)
    if opts.out:
        tmp = opts.out + ".tmp"
        with open(tmp, "w") as f:
            f.write(text)
        os.replace(tmp, opts.out)
    bad = [(f, p, r) for f in families for p, r in report_rows[f]
           if r is not None and r.status not in ("ok", "timeout")]
    if bad:
        for f, p, r in bad:
            print(f"cspace_families.py: error: {f} {p}: {r.status}: "
                  f"{' '.join(shlex.quote(a) for a in r.command)}", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
