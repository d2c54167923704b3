#!/usr/bin/env python3
"""Soundness and coverage check of cspace-build against the exact oracle placement-check.

For each TASK:
  1. cspace-build TASK -o WORK/<name>.cspace.pb --quiet, and again with --verify-slabs (every slab
     end probed with an exact slice): the two decompositions must be the same (`fmp-pb dump`
     without the header), else an event the equations missed was caught by the probes only
  2. soundness: `cspace-query sample PB --per-cell K --seed S` prints `free <prism-id> x y phi`
     (configurations strictly inside C-prisms) and `contact <item-id> x y phi` (configurations on
     C-items); placement-check classifies each. Every free sample must be `free`; every contact sample
     must have overlap area <= 1e-9 mm^2, distance <= 1e-6 mm and not be `outside` (its reference
     point may be outside the box by 1e-6 mm at most: a C-item on a contact face that coincides
     with a workspace bound is sampled there up to rounding).
  3. coverage: N configurations drawn uniformly in the workspace (x, y box, phi range; seeded by
     --seed and the task's file name) are classified by placement-check and located by
     `cspace-query locate PB` (answers `free <prism-id>`, `contact <item-id>`, `obstacle` or
     `outside`). Free ones farther than 1e-6 mm from every static object must be `free <id>`;
     free or touching ones within 1e-6 mm may be anything but `outside`; penetrating ones must
     not be `free` or `contact` unless their overlap area is <= 1e-9 mm^2. Configurations within
     1e-6 (mm, or rad for phi) of the workspace's bounds are not judged.
Prints a table per task (cells, samples checked, failures, times) and the first failures with the
cell id and the configuration; exits 1 on any failure, 2 on a usage error.

Python standard library only. placement-check shares no code with the decomposition (src/cspace/):
it decides on the placed polygons by exact intersection.
"""

import argparse
import concurrent.futures
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time

# Defaults of the tolerances (each can be set on the command line, and is printed in the report).
CONTACT_AREA_MM2 = 1e-9     # a contact configuration may overlap this much (rounding)
CONTACT_DISTANCE_MM = 1e-6  # ... and be this far from touching
NEAR_MM = 1e-6              # a free configuration this close to an obstacle is not judged strictly
NEAR_BOUND = 1e-6           # mm for x, y; rad for phi: too close to a workspace bound to judge


class Workspace:
    def __init__(self, line):
        w = line.split()
        # x XMIN XMAX y YMIN YMAX phi PHIMIN PHIMAX full_circle 0|1 rho RHO
        if len(w) != 13 or w[0] != "x" or w[3] != "y" or w[6] != "phi" or w[9] != "full_circle":
            raise ValueError(f"unexpected workspace line '{line.strip()}'")
        self.x = (float(w[1]), float(w[2]))
        self.y = (float(w[4]), float(w[5]))
        self.phi = (float(w[7]), float(w[8]))
        self.full_circle = w[10] == "1"

    def margin(self, x, y, phi):
        """Smallest distance to a bound of the box (mm) or of the phi range (rad)."""
        m = min(x - self.x[0], self.x[1] - x, y - self.y[0], self.y[1] - y)
        if not self.full_circle:
            m = min(m, phi - self.phi[0], self.phi[1] - phi)
        return m


class Result:
    def __init__(self, task):
        self.task = task
        self.name = os.path.basename(task)
        self.prisms = set()
        self.items = set()
        self.free_samples = 0
        self.contact_samples = 0
        self.coverage = 0
        self.coverage_free = 0          # free, beyond NEAR_MM: must be located free
        self.coverage_near = 0          # free or touching within NEAR_MM
        self.coverage_penetrating = 0
        self.penetrating_called_free = 0
        self.unknown_prisms = 0         # located in a prism that `sample` never showed (a note)
        self.failures = []
        self.build_s = 0.0
        self.total_s = 0.0
        self.notes = []
        self.ws = None

    def fail(self, message):
        self.failures.append(message)


def run(cmd, stdin_text=None):
    return subprocess.run(cmd, input=stdin_text, capture_output=True, text=True)


def tool_error(result, cmd, r):
    cmd_text = " ".join(os.path.basename(c) if i == 0 else c for i, c in enumerate(cmd))
    stderr = r.stderr.strip().splitlines()
    result.fail(f"`{cmd_text}` exited {r.returncode}" + (f": {stderr[-1]}" if stderr else ""))


def parse_config(words):
    """The last three numbers of a line, as text (to pass on unchanged) and as floats."""
    if len(words) < 3:
        return None
    try:
        values = [float(w) for w in words[-3:]]
    except ValueError:
        return None
    return words[-3:], values


def evaluate(bin_dir, task, lines):
    """placement-check on lines ('[words] x y phi'); returns the list of (class, area, distance)."""
    cmd = [os.path.join(bin_dir, "placement-check"), task]
    r = run(cmd, "".join(line + "\n" for line in lines))
    if r.returncode != 0:
        return None, (cmd, r)
    out = []
    for line in r.stdout.splitlines():
        w = line.split()
        out.append((w[-3], float(w[-2]), float(w[-1])))
    if len(out) != len(lines):
        raise RuntimeError(f"placement-check answered {len(out)} lines for {len(lines)}")
    return out, None


def config_text(values):
    return f"(x {values[0]!r}, y {values[1]!r}, phi {values[2]!r} rad)"


def check_soundness(result, opts, pb):
    cmd = [os.path.join(opts.bin, "cspace-query"), "sample", pb, "--per-cell", str(opts.per_cell),
           "--seed", str(opts.seed)]
    r = run(cmd)
    if r.returncode != 0:
        tool_error(result, cmd, r)
        return
    samples = []  # (kind, id, values)
    lines = []
    for n, line in enumerate(r.stdout.splitlines(), 1):
        w = line.split()
        if not w or w[0].startswith("#"):
            continue
        parsed = parse_config(w)
        if w[0] not in ("free", "contact") or len(w) != 5 or parsed is None:
            result.fail(f"cspace-query sample: line {n}: expected 'free|contact ID X Y PHI', "
                        f"got '{line}'")
            continue
        texts, values = parsed
        samples.append((w[0], w[1], values))
        lines.append(" ".join([w[0], w[1]] + texts))
    if not samples:
        result.fail("cspace-query sample printed no samples")
        return
    evals, err = evaluate(opts.bin, result.task, lines)
    if err:
        tool_error(result, *err)
        return
    for (kind, cell, values), (cls, area, dist) in zip(samples, evals):
        if kind == "free":
            result.prisms.add(cell)
            result.free_samples += 1
            if cls != "free":
                result.fail(f"free sample of prism {cell} at {config_text(values)} is {cls} "
                            f"(overlap {area!r} mm^2, distance {dist!r} mm)")
        else:
            result.items.add(cell)
            result.contact_samples += 1
            # A C-item may lie on a workspace bound (a contact face that coincides with it):
            # rounding may then put its samples just outside, by at most NEAR_BOUND.
            outside = cls == "outside" and result.ws.margin(*values) < -opts.near_bound
            if outside or area > opts.contact_area or dist > opts.contact_distance:
                result.fail(f"contact sample of item {cell} at {config_text(values)} is {cls} "
                            f"with overlap {area!r} mm^2 (limit {opts.contact_area}) and distance "
                            f"{dist!r} mm (limit {opts.contact_distance})")


def draw(ws, rng, n):
    out = []
    for _ in range(n):
        x = ws.x[0] + (ws.x[1] - ws.x[0]) * rng.random()
        y = ws.y[0] + (ws.y[1] - ws.y[0]) * rng.random()
        phi = ws.phi[0] + (ws.phi[1] - ws.phi[0]) * rng.random()
        out.append((min(x, ws.x[1]), min(y, ws.y[1]), min(phi, ws.phi[1])))
    return out


def check_coverage(result, opts, pb, ws):
    if opts.coverage <= 0:
        return
    rng = random.Random(f"{opts.seed}/{result.name}")
    configs = draw(ws, rng, opts.coverage)
    lines = [f"{x!r} {y!r} {phi!r}" for x, y, phi in configs]
    evals, err = evaluate(opts.bin, result.task, lines)
    if err:
        tool_error(result, *err)
        return
    cmd = [os.path.join(opts.bin, "cspace-query"), "locate", pb]
    r = run(cmd, "".join(line + "\n" for line in lines))
    if r.returncode != 0:
        tool_error(result, cmd, r)
        return
    answers = [line.split() for line in r.stdout.splitlines() if line.strip()]
    if len(answers) != len(configs):
        result.fail(f"cspace-query locate answered {len(answers)} lines for {len(configs)}")
        return
    result.coverage = len(configs)
    for values, (cls, area, dist), answer in zip(configs, evals, answers):
        kind = answer[0]
        if kind not in ("free", "contact", "obstacle", "outside") or \
                (kind in ("free", "contact")) != (len(answer) == 2):
            result.fail(f"cspace-query locate: unexpected answer '{' '.join(answer)}' for "
                        f"{config_text(values)}")
            continue
        said = " ".join(answer)
        if ws.margin(*values) <= opts.near_bound:
            continue
        if cls == "outside":
            result.fail(f"checker: drawn configuration {config_text(values)} is outside")
        elif cls in ("free", "touching"):
            if cls == "free" and dist > opts.near:
                result.coverage_free += 1
                if kind != "free":
                    result.fail(f"free configuration {config_text(values)} (distance {dist!r} mm) "
                                f"located '{said}', not in a C-prism")
                elif answer[1] not in result.prisms and result.prisms:
                    result.unknown_prisms += 1
            else:
                result.coverage_near += 1
                if kind == "outside":
                    result.fail(f"{cls} configuration {config_text(values)} (distance {dist!r} mm)"
                                f" located 'outside'")
        else:  # penetrating
            result.coverage_penetrating += 1
            if area <= opts.contact_area:
                continue
            if kind == "free":
                result.penetrating_called_free += 1
            if kind in ("free", "contact", "outside"):
                result.fail(f"penetrating configuration {config_text(values)} (overlap {area!r} "
                            f"mm^2) located '{said}'")
    if result.unknown_prisms:
        result.notes.append(f"{result.unknown_prisms} free configurations located in prisms that "
                            f"cspace-query sample never printed")


def payload_text(opts, pb):
    """The artefact as text without its header (the header records the options)."""
    r = run([os.path.join(opts.bin, "fmp-pb"), "dump", "--payload", pb])
    if r.returncode != 0:
        raise RuntimeError(f"fmp-pb dump {pb}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout.splitlines()


def check_verified(result, opts, task, pb):
    """The default build probes a slab end with an exact slice only where the equations do not
    decide; --verify-slabs probes every end. Both must give the same decomposition (an event the
    equations missed would split a slab in the verified build only)."""
    verified = pb[:-len(".cspace.pb")] + ".verified.cspace.pb"
    cmd = [os.path.join(opts.bin, "cspace-build"), task, "-o", verified, "--quiet", "--verify-slabs"]
    r = run(cmd)
    if r.returncode != 0:
        tool_error(result, cmd, r)
        return
    a, b = payload_text(opts, pb), payload_text(opts, verified)
    if a != b:
        first = next((k for k in range(min(len(a), len(b))) if a[k] != b[k]), min(len(a), len(b)))
        result.fail(f"the decomposition differs from the --verify-slabs build at line {first + 1} of "
                    f"`fmp-pb dump` (payload {len(a)} vs {len(b)} lines): an event the equations missed")


def check_task(index, task, opts, work):
    result = Result(task)
    t0 = time.monotonic()
    try:
        r = run([os.path.join(opts.bin, "placement-check"), task, "--print-workspace"])
        if r.returncode != 0:
            tool_error(result, ["placement-check", task, "--print-workspace"], r)
            return result
        ws = Workspace(r.stdout)
        result.ws = ws
        stem = result.name.rsplit(".", 1)[0]
        if stem == "task":  # samples/<name>/task.txtpb
            stem = os.path.basename(os.path.dirname(os.path.abspath(task))) or stem
            result.name = stem
        pb = os.path.join(work, f"{index:03d}-{stem}.cspace.pb")
        cmd = [os.path.join(opts.bin, "cspace-build"), task, "-o", pb, "--quiet"]
        r = run(cmd)
        result.build_s = time.monotonic() - t0
        if r.returncode != 0:
            tool_error(result, cmd, r)
            return result
        check_verified(result, opts, task, pb)
        check_soundness(result, opts, pb)
        check_coverage(result, opts, pb, ws)
    except Exception as e:  # a bug of the checker or an unexpected output: a failure, reported
        result.fail(f"checker: {type(e).__name__}: {e}")
    finally:
        result.total_s = time.monotonic() - t0
    return result


def print_table(results, shown):
    header = ["task", "prisms", "items", "free-smp", "contact-smp", "coverage", "cov-free",
              "cov-near", "cov-pen", "pen->free", "failures", "build-s", "total-s"]
    rows = [[r.name, len(r.prisms), len(r.items), r.free_samples, r.contact_samples, r.coverage,
             r.coverage_free, r.coverage_near, r.coverage_penetrating, r.penetrating_called_free,
             len(r.failures), f"{r.build_s:.2f}", f"{r.total_s:.2f}"] for r in results]
    total = ["total", sum(len(r.prisms) for r in results), sum(len(r.items) for r in results)]
    for k in range(3, 11):
        total.append(sum(row[k] for row in rows))
    total += [f"{sum(r.build_s for r in results):.2f}", f"{sum(r.total_s for r in results):.2f}"]
    table = [header] + rows + [total]
    widths = [max(len(str(row[k])) for row in table) for k in range(len(header))]
    for i, row in enumerate(table):
        cells = [str(c).ljust(widths[k]) if k == 0 else str(c).rjust(widths[k])
                 for k, c in enumerate(row)]
        print("  ".join(cells))
        if i == 0 or i == len(table) - 2:
            print("  ".join("-" * w for w in widths))
    for r in results:
        for note in r.notes:
            print(f"note: {r.name}: {note}")
        for message in r.failures[:shown]:
            print(f"FAIL: {r.name}: {message}")
        if len(r.failures) > shown:
            print(f"FAIL: {r.name}: ... and {len(r.failures) - shown} more failures")


def main():
    ap = argparse.ArgumentParser(
        description="Check cspace-build's decomposition against the exact oracle placement-check.")
    ap.add_argument("tasks", nargs="+", metavar="TASK", help="task files (text format)")
    ap.add_argument("--bin", required=True, help="directory of cspace-build, cspace-query, "
                    "placement-check")
    ap.add_argument("--per-cell", type=int, default=10, help="samples per cell (default 10)")
    ap.add_argument("--coverage", type=int, default=1000,
                    help="random configurations per task for the coverage check (default 1000)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the samples and draws (default 1)")
    ap.add_argument("--jobs", type=int, default=1, help="tasks checked at once (default 1)")
    ap.add_argument("--work", help="directory for the cspace files (default: a temporary one, "
                    "removed afterwards)")
    ap.add_argument("--contact-area", type=float, default=CONTACT_AREA_MM2, metavar="MM2",
                    help="largest overlap area of a contact sample, and of a penetrating "
                    f"configuration that may be located free or contact (default {CONTACT_AREA_MM2})")
    ap.add_argument("--contact-distance", type=float, default=CONTACT_DISTANCE_MM, metavar="MM",
                    help=f"largest distance of a contact sample (default {CONTACT_DISTANCE_MM})")
    ap.add_argument("--near", type=float, default=NEAR_MM, metavar="MM",
                    help="free configurations at most this far from an obstacle may be located "
                    f"anything but outside (default {NEAR_MM})")
    ap.add_argument("--near-bound", type=float, default=NEAR_BOUND, metavar="D",
                    help="configurations this close to a workspace bound (mm, or rad for phi) "
                    f"are not judged in the coverage check (default {NEAR_BOUND})")
    ap.add_argument("--show", type=int, default=5, help="failures shown per task (default 5)")
    opts = ap.parse_args()
    for tool in ("cspace-build", "cspace-query", "placement-check", "fmp-pb"):
        if not os.access(os.path.join(opts.bin, tool), os.X_OK):
            ap.error(f"{opts.bin}: no executable {tool}")
    for task in opts.tasks:
        if not os.path.isfile(task):
            ap.error(f"{task}: no such file")
    work = opts.work or tempfile.mkdtemp(prefix="check_cspace.")
    os.makedirs(work, exist_ok=True)
    t0 = time.monotonic()
    try:
        with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, opts.jobs)) as pool:
            results = list(pool.map(lambda it: check_task(it[0], it[1], opts, work),
                                    enumerate(opts.tasks)))
    finally:
        if not opts.work:
            shutil.rmtree(work, ignore_errors=True)
    print(f"check_cspace.py: {len(results)} tasks, --per-cell {opts.per_cell} --coverage "
          f"{opts.coverage} --seed {opts.seed}; tolerances: --contact-area {opts.contact_area} "
          f"--contact-distance {opts.contact_distance} --near {opts.near} "
          f"--near-bound {opts.near_bound}")
    print_table(results, opts.show)
    failures = sum(len(r.failures) for r in results)
    failed_tasks = sum(1 for r in results if r.failures)
    print(f"check_cspace.py: {failures} failures in {failed_tasks} of {len(results)} tasks "
          f"({time.monotonic() - t0:.1f} s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
