#!/usr/bin/env python3
"""fmp versus OMPL's sampling planners on peg-in-hole scenes of shrinking clearance.

    bench/ompl/compare.py --bin BIN_DIR [--runs N] [--time-limit S] [--out DIR] [--quick]

For each scene of make_scenes.py (clearance 1, 0.1, 0.01, 0.001 mm, and an enclosed goal with no
path), one scene at a time and one process at a time:
  * the fmp pipeline once (it is deterministic): cspace-build, graph-build, plan-synth, each timed
    (CPU time of the process, start-up and file i/o included; --clock wall: wall clock);
    plan-synth exit 0 is a path,
    exit 6 is NON-FEASIBLE. When `cspace-query path` exists the plan is also checked densely
    with placement-check, like the OMPL solutions;
  * N runs of each OMPL planner (rrtconnect, prm, kpiece1, bitstar) with ompl-plan, seeds 1..N,
    the time limit S each (ompl-plan --clock cpu: the planner stops after S seconds of CPU
    time, so that other jobs on the machine do not shorten its budget); the time is the
    planner's own solve time (setup included) that ompl-plan prints. Every exact solution, interpolated by ompl-plan so that consecutive states
    are at most --step (0.01 mm) apart in q, goes through `placement-check TASK`; the solution is
    "through an obstacle" if any of its states is penetrating (OMPL checks motions only at its
    validity-checking resolution).
Prints a Markdown table (and writes it to DIR/table.md); the raw rows go to DIR/results.tsv and
DIR/fmp.tsv. Times over runs count an unsolved run as longer than the time limit: a median or
95th percentile that lands on one prints as "> S".

--quick is --runs 2 --time-limit 2 (explicit --runs / --time-limit win). Python standard library
only; seeds and time limits are explicit in every command it runs (DIR/commands.log).
"""
import argparse
import math
import os
import platform
import resource
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PLANNERS = ["rrtconnect", "prm", "kpiece1", "bitstar"]
PLANNER_NAMES = {"rrtconnect": "RRTConnect", "prm": "PRM", "kpiece1": "KPIECE1",
                 "bitstar": "BIT*"}
NO_PLAN = 6  # fmp's exit code for "no plan exists" (src/common/exit_codes.h)


class Runner:
    def __init__(self, out_dir, verbose, clock):
        self.clock = clock
        self.last_wall = self.last_cpu = 0.0
        self.log = open(os.path.join(out_dir, "commands.log"), "a")
        self.verbose = verbose

    def run(self, argv, stdin_path=None, stdout_path=None, timeout=None):
        """Runs one process; returns (exit code, stdout text or '', stderr, seconds), the
        seconds of the process on self.clock: wall, or CPU (user + system, from the rusage of
        the waited-for child; one child at a time)."""
        self.log.write(" ".join(argv) + (" < " + stdin_path if stdin_path else "") +
                       (" > " + stdout_path if stdout_path else "") + "\n")
        self.log.flush()
        if self.verbose:
            sys.stderr.write("+ " + " ".join(argv) + "\n")
        fin = open(stdin_path, "rb") if stdin_path else subprocess.DEVNULL
        fout = open(stdout_path, "wb") if stdout_path else subprocess.PIPE
        t0 = time.perf_counter()
        ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        try:
            p = subprocess.run(argv, stdin=fin, stdout=fout, stderr=subprocess.PIPE,
                               timeout=timeout)
            code, out, err = p.returncode, p.stdout, p.stderr
        except subprocess.TimeoutExpired as e:
            code, out, err = "killed", e.stdout, (e.stderr or b"") + b"killed after timeout"
        wall = time.perf_counter() - t0
        ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (ru1.ru_utime - ru0.ru_utime) + (ru1.ru_stime - ru0.ru_stime)
        self.last_wall, self.last_cpu = wall, cpu
        if stdin_path:
            fin.close()
        if stdout_path:
            fout.close()
        return (code, (out or b"").decode() if not stdout_path else "",
                (err or b"").decode(errors="replace"), cpu if self.clock == "cpu" else wall)


def machine_info(bin_dir):
    info = {"nproc": str(os.cpu_count())}
    cpu = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info["cpu"] = cpu or platform.processor()
    try:
        with open("/proc/meminfo") as f:
            kb = int(f.readline().split()[1])
        info["ram"] = "%.1f GiB" % (kb / 1048576)
    except (OSError, ValueError, IndexError):
        info["ram"] = "?"
    os_name = platform.platform()
    try:
        with open("/etc/os-release") as f:
            for line in f:
                if line.startswith("PRETTY_NAME="):
                    os_name = line.split("=", 1)[1].strip().strip('"') + ", " + platform.release()
    except OSError:
        pass
    info["os"] = os_name
    compiler = "?"
    cache = os.path.join(bin_dir, os.pardir, "CMakeCache.txt")
    try:
        with open(cache) as f:
            for line in f:
                if line.startswith("CMAKE_CXX_COMPILER:"):
                    cxx = line.split("=", 1)[1].strip()
                    v = subprocess.run([cxx, "--version"], stdout=subprocess.PIPE,
                                       stderr=subprocess.DEVNULL)
                    compiler = v.stdout.decode().splitlines()[0]
                if line.startswith("CMAKE_BUILD_TYPE:"):
                    info["build_type"] = line.split("=", 1)[1].strip()
    except (OSError, IndexError):
        pass
    info["compiler"] = compiler
    return info


def count_classes(eval_path):
    """Counts placement-check's classes; returns (counts dict, largest overlap area)."""
    counts = {"free": 0, "touching": 0, "penetrating": 0, "outside": 0}
    max_overlap = 0.0
    with open(eval_path) as f:
        for line in f:
            w = line.split()
            if len(w) < 3:
                continue
            cls, area = w[-3], float(w[-2])
            counts[cls] = counts.get(cls, 0) + 1
            max_overlap = max(max_overlap, area)
    return counts, max_overlap


def check_states(runner, bin_dir, task, states_path, eval_path):
    code, _, err, _ = runner.run([os.path.join(bin_dir, "placement-check"), task],
                                 stdin_path=states_path, stdout_path=eval_path)
    if code != 0:
        raise SystemExit("compare.py: error: placement-check failed on %s: %s" % (states_path, err))
    result = count_classes(eval_path)
    os.remove(eval_path)
    return result


def run_fmp(runner, bin_dir, scene, task, work, step):
    """The fmp pipeline once; returns a dict."""
    r = {"scene": scene, "result": "n/a", "cspace_s": None, "graph_s": None, "plan_s": None,
         "total_s": None, "states": None, "penetrating": None, "touching": None, "note": ""}
    tools = ["cspace-build", "graph-build", "plan-synth"]
    missing = [t for t in tools if not os.access(os.path.join(bin_dir, t), os.X_OK)]
    if missing:
        r["note"] = "missing " + ", ".join(missing)
        return r
    c, g, p = (os.path.join(work, scene + ext) for ext in (".cspace.pb", ".graph.pb", ".plan.pb"))
    stages = [("cspace_s", [os.path.join(bin_dir, "cspace-build"), task, "-o", c]),
              ("graph_s", [os.path.join(bin_dir, "graph-build"), c, "-o", g]),
              ("plan_s", [os.path.join(bin_dir, "plan-synth"), task, c, g, "-o", p])]
    total = 0.0
    for key, argv in stages:
        code, out, err, seconds = runner.run(argv, timeout=3600)
        r[key] = seconds
        r[key.replace("_s", "_wall_s")] = runner.last_wall
        total += seconds
        if key == "plan_s" and code == NO_PLAN:
            r["result"] = "NON-FEASIBLE"
        elif code != 0:
            r["result"] = "error"
            r["note"] = "%s exit %s: %s" % (os.path.basename(argv[0]), code,
                                            err.strip().splitlines()[-1] if err.strip() else "")
            r["total_s"] = total
            return r
        else:
            r["result"] = "path"
    r["total_s"] = total
    if r["result"] == "path":
        # Check the plan densely, like the OMPL solutions, when cspace-query can print it.
        states = os.path.join(work, scene + ".fmp.states")
        code, _, err, _ = runner.run([os.path.join(bin_dir, "cspace-query"), "path", p,
                                      "--step", repr(step)], stdout_path=states)
        if code == 0:
            counts, _ = check_states(runner, bin_dir, task, states, states + ".eval")
            r["states"] = sum(counts.values())
            r["penetrating"] = counts["penetrating"]
            r["touching"] = counts["touching"]
            os.remove(states)
        else:
            r["note"] = "plan not checked (cspace-query path: %s)" % (
                err.strip().splitlines()[-1] if err.strip() else "exit %s" % code)
            if os.path.exists(states):
                os.remove(states)
    return r


def run_ompl(runner, bin_dir, scene, task, planner, seed, args, work):
    path = os.path.join(work, "%s.%s.%d.path" % (scene, planner, seed))
    argv = [os.path.join(bin_dir, "ompl-plan"), task, "--planner", planner,
            "--time-limit", repr(args.time_limit), "--clock", args.clock, "--seed", str(seed),
            "--resolution", repr(args.resolution), "--step", repr(args.step), "-o", path]
    # The wall-clock guard is generous: with --clock cpu a loaded machine stretches a run.
    code, out, err, _ = runner.run(argv, timeout=args.time_limit * 10 + 60)
    wall, cpu = runner.last_wall, runner.last_cpu
    r = {"scene": scene, "planner": planner, "seed": seed, "status": "error", "time_s": None,
         "length_q": None, "states_checked": None, "wall_s": wall, "cpu_s": cpu, "path_states": 0,
         "penetrating": 0, "touching": 0, "outside": 0, "max_overlap_mm2": 0.0}
    w = out.split()
    if code in (0, NO_PLAN) and len(w) == 5 and w[0] == planner:
        r["status"], r["time_s"], r["length_q"], r["states_checked"] = (
            w[1], float(w[2]), float(w[3]), int(w[4]))
    else:
        sys.stderr.write("compare.py: warning: %s exit %s: %s %s\n" % (
            " ".join(argv), code, out.strip(), err.strip()))
    if r["status"] == "solved":
        counts, max_overlap = check_states(runner, bin_dir, task, path, path + ".eval")
        r["path_states"] = sum(counts.values())
        r["penetrating"], r["touching"], r["outside"] = (
            counts["penetrating"], counts["touching"], counts["outside"])
        r["max_overlap_mm2"] = max_overlap
        if not (args.keep_paths and counts["penetrating"]):
            os.remove(path)
    elif os.path.exists(path):
        os.remove(path)
    return r


def censored_times(rows, limit):
    return sorted(r["time_s"] if r["status"] == "solved" else math.inf for r in rows)


def median(values):
    return statistics.median(values) if values else math.nan  # inf in the middle stays inf


def percentile_nearest_rank(values, p):
    if not values:
        return math.nan
    k = max(1, math.ceil(p / 100.0 * len(values)))
    return values[k - 1]


def fmt_time(t, limit):
    if t is None or (isinstance(t, float) and math.isnan(t)):
        return "n/a"
    if math.isinf(t):
        return "> %g" % limit
    return "%.3g" % t if t >= 0.001 else "%.2e" % t


def table(fmp_rows, ompl_rows, args, scenes):
    lines = ["| scene | planner | success | median time (s) | p95 time (s) | "
             "time ratio to fmp | through an obstacle | median states checked |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for scene in scenes:
        f = fmp_rows[scene]
        fmp_total = f["total_s"] if f["result"] in ("path", "NON-FEASIBLE") else None
        if f["result"] == "path":
            success = "1/1 (path)"
        elif f["result"] == "NON-FEASIBLE":
            success = "NON-FEASIBLE"
        else:
            success = f["result"] + (" (%s)" % f["note"] if f["note"] else "")
        through = ("%d/1" % (1 if f["penetrating"] else 0)) if f["penetrating"] is not None \
            else ("not checked" if f["result"] == "path" else "—")
        lines.append("| %s | fmp (exact) | %s | %s | %s | 1 | %s | — |" % (
            scene, success, fmt_time(fmp_total, args.time_limit),
            fmt_time(fmp_total, args.time_limit), through))
        for planner in args.planners:
            rows = [r for r in ompl_rows if r["scene"] == scene and r["planner"] == planner]
            solved = [r for r in rows if r["status"] == "solved"]
            times = censored_times(rows, args.time_limit)
            med = median(times)
            p95 = percentile_nearest_rank(times, 95)
            if fmp_total is None or f["result"] != "path":
                ratio = "—"
            elif math.isinf(med):
                ratio = "> %.3g" % (args.time_limit / fmp_total)
            else:
                ratio = "%.3g" % (med / fmp_total)
            through = "%d/%d" % (sum(1 for r in solved if r["penetrating"]), len(solved))
            checked = [r["states_checked"] for r in rows if r["states_checked"] is not None]
            lines.append("| %s | %s | %d/%d | %s | %s | %s | %s | %s |" % (
                scene, PLANNER_NAMES[planner], len(solved), len(rows),
                fmt_time(med, args.time_limit), fmt_time(p95, args.time_limit), ratio, through,
                "%d" % statistics.median(checked) if checked else "n/a"))
    return "\n".join(lines)


def fmp_table(fmp_rows, scenes):
    lines = ["| scene | cspace-build (s) | graph-build (s) | plan-synth (s) | total (s) | result | "
             "plan states checked (penetrating, touching) |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for scene in scenes:
        f = fmp_rows[scene]
        t = [("%.3f" % f[k]) if f[k] is not None else "n/a"
             for k in ("cspace_s", "graph_s", "plan_s", "total_s")]
        checked = ("%d (%d, %d)" % (f["states"], f["penetrating"], f["touching"])) \
            if f["states"] is not None else \
            (f["note"] or "—")
        lines.append("| %s | %s | %s | %s |" % (scene, " | ".join(t), f["result"], checked))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", required=True, help="directory of the fmp tools and ompl-plan")
    ap.add_argument("--runs", type=int, default=None, help="OMPL runs per planner and scene "
                    "(seeds 1..N; default 30, --quick 2)")
    ap.add_argument("--time-limit", type=float, default=None, help="seconds per OMPL run "
                    "(default 20, --quick 2)")
    ap.add_argument("--out", default="out/bench-ompl", help="output directory")
    ap.add_argument("--quick", action="store_true", help="--runs 2 --time-limit 2")
    ap.add_argument("--scenes", default="", help="comma-separated subset of the scenes")
    ap.add_argument("--planners", default=",".join(PLANNERS), help="comma-separated subset of "
                    + ", ".join(PLANNERS))
    ap.add_argument("--clock", choices=["cpu", "wall"], default="cpu", help="cpu (default): "
                    "OMPL's time limit and every time reported are CPU time (user + system) of "
                    "the process, which a shared machine does not stretch; wall: wall clock")
    ap.add_argument("--resolution", type=float, default=0.01, help="ompl-plan --resolution "
                    "(fraction of the SE2 space's maximum extent; OMPL's default 0.01)")
    ap.add_argument("--step", type=float, default=0.01, help="spacing in q (mm) of the states "
                    "checked with placement-check")
    ap.add_argument("--keep-paths", action="store_true", help="keep the OMPL solutions that go "
                    "through an obstacle in DIR/work")
    ap.add_argument("-v", "--verbose", action="store_true")
    args = ap.parse_args()
    if args.runs is None:
        args.runs = 2 if args.quick else 30
    if args.time_limit is None:
        args.time_limit = 2.0 if args.quick else 20.0
    if args.runs < 1 or not args.time_limit > 0:
        ap.error("--runs must be >= 1 and --time-limit > 0")
    args.planners = [p for p in args.planners.split(",") if p]
    for p in args.planners:
        if p not in PLANNERS:
            ap.error("unknown planner '%s' (%s)" % (p, ", ".join(PLANNERS)))
    bin_dir = os.path.abspath(args.bin)
    for tool in ("task-check", "placement-check", "ompl-plan"):
        if not os.access(os.path.join(bin_dir, tool), os.X_OK):
            sys.stderr.write("compare.py: error: %s: no %s (build with -DFMP_BUILD_BENCH=ON)\n"
                             % (bin_dir, tool))
            return 3

    out = os.path.abspath(args.out)
    scene_dir = os.path.join(out, "scenes")
    work = os.path.join(out, "work")
    os.makedirs(work, exist_ok=True)
    runner = Runner(out, args.verbose, args.clock)
    made = subprocess.run([sys.executable, os.path.join(HERE, "make_scenes.py"), scene_dir],
                          stdout=subprocess.PIPE, check=True).stdout.decode().split()
    scenes = [s for s in made if not args.scenes or s in args.scenes.split(",")]
    for scene in scenes:
        task = os.path.join(scene_dir, scene + ".txtpb")
        code, _, err, _ = runner.run([os.path.join(bin_dir, "task-check"), "--quiet", task])
        if code != 0:
            sys.stderr.write("compare.py: error: %s fails task-check: %s" % (task, err))
            return 2

    info = machine_info(bin_dir)
    started = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    sys.stderr.write("compare.py: %d scenes x %d planners x %d runs, time limit %g s, "
                     "resolution %g, step %g mm\n" % (len(scenes), len(args.planners), args.runs,
                                                       args.time_limit, args.resolution,
                                                       args.step))
    fmp_rows, ompl_rows = {}, []
    t_start = time.perf_counter()
    with open(os.path.join(out, "results.tsv"), "w") as tsv:
        cols = ["scene", "planner", "seed", "status", "time_s", "length_q", "states_checked",
                "wall_s", "cpu_s", "path_states", "penetrating", "touching", "outside", "max_overlap_mm2"]
        tsv.write("\t".join(cols) + "\n")
        for scene in scenes:
            task = os.path.join(scene_dir, scene + ".txtpb")
            f = run_fmp(runner, bin_dir, scene, task, work, args.step)
            fmp_rows[scene] = f
            sys.stderr.write("compare.py: %s: fmp %s in %s s%s\n" % (
                scene, f["result"], fmt_time(f["total_s"], args.time_limit),
                (" (" + f["note"] + ")") if f["note"] else ""))
            for planner in args.planners:
                for seed in range(1, args.runs + 1):
                    r = run_ompl(runner, bin_dir, scene, task, planner, seed, args, work)
                    ompl_rows.append(r)
                    tsv.write("\t".join(str(r[c]) for c in cols) + "\n")
                    tsv.flush()
                solved = [r for r in ompl_rows if r["scene"] == scene and r["planner"] == planner
                          and r["status"] == "solved"]
                sys.stderr.write("compare.py: %s: %s solved %d/%d (%d through an obstacle)\n" % (
                    scene, planner, len(solved), args.runs,
                    sum(1 for r in solved if r["penetrating"])))
    with open(os.path.join(out, "fmp.tsv"), "w") as f:
        keys = ["scene", "result", "cspace_s", "graph_s", "plan_s", "total_s", "cspace_wall_s",
                "graph_wall_s", "plan_wall_s", "states",
                "penetrating", "touching", "note"]
        f.write("\t".join(keys) + "\n")
        for scene in scenes:
            f.write("\t".join(str(fmp_rows[scene][k]) for k in keys) + "\n")

    elapsed = time.perf_counter() - t_start
    text = "\n".join([
        "Machine: %s cores, %s, %s RAM, %s; %s (%s build)" % (
            info["nproc"], info["cpu"], info["ram"], info["os"], info["compiler"],
            info.get("build_type", "?")),
        "Started %s; wall time %.0f s. Times are %s seconds. OMPL: %d runs per planner and "
        "scene, seeds 1..%d, time limit %g s (%s), validity-checking resolution %g of the SE2 "
        "extent; solutions checked with placement-check every %g mm in q." % (
            started, elapsed, "CPU (user + system)" if args.clock == "cpu" else "wall-clock",
            args.runs, args.runs, args.time_limit, args.clock, args.resolution, args.step),
        "",
        table(fmp_rows, ompl_rows, args, scenes),
        "",
        "fmp stages (%s time of each process, start-up and file i/o included):" % args.clock,
        "",
        fmp_table(fmp_rows, scenes),
        ""])
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write(text)
    print(text)
    if not os.listdir(work):
        shutil.rmtree(work)
    return 0


if __name__ == "__main__":
    sys.exit(main())
