#!/usr/bin/env python3
"""execute through the robot link: 1,000 trials of l-peg's x0.1 plan in process and through
robot-sim over a Unix socket, threads 1 and 2, best of --repeat by wall time; prints a Markdown
table (docs/BENCHMARKS.md, "execute through robot-sim").

    bench/execute_robot_bench.py --bin BIN_DIR [--bin BEFORE_BIN_DIR ...] [--work DIR] [--repeat 3]

Each --bin is a build's tools (several: one table row per build, each with its own pipeline). The
commands come from the pipeline, `make -f pipelines/pipeline.mk TASK=samples/l-peg/task.txtpb
OUT=... BIN=... PLAN_OPTIONS='--uncertainty-scale 0.1'` (the pipeline's own execute run too),
then `execute commands.pb --trials 1000 --seed 1 --threads T --keep 0 --quiet`, in process or with
`--robot unix:... --robot-timeout 10` against `robot-sim samples/l-peg/task.txtpb --uncertainty-scale 0.1` (the
commands' worlds). Columns: the wall time of execute, its CPU time (user + sys), robot-sim's CPU
time over the same run, and the ratios to the in-process run of the same build and thread count."""
import argparse
import os
import re
import subprocess
import tempfile
import time

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TRIALS, SEED = 1000, 1


def cpu(ru):
    return ru.ru_utime + ru.ru_stime


def run_execute(execute, commands, threads, robot=None):
    cmd = [execute, commands, "--trials", str(TRIALS), "--seed", str(SEED), "--threads", str(threads), "--keep", "0",
           "--quiet"]
    if robot:
        # A loaded machine can hold a period's answer back past the two-period timeout.
        cmd += ["--robot", robot, "--robot-timeout", "10"]
    start = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.monotonic() - start
    if status != 0:
        raise SystemExit("execute_robot_bench.py: error: %s exited with %d" % (" ".join(cmd), status))
    m = re.search(r"^success: (\d+ of \d+)", out, re.M)
    return wall, cpu(ru), m.group(1) if m else "?"


def through_robot_sim(bin_dir, task, commands, threads, work):
    sock = os.path.join(tempfile.mkdtemp(prefix="fmp-rpc-bench.", dir="/tmp"), "r.sock")
    server = subprocess.Popen([os.path.join(bin_dir, "robot-sim"), task, "--listen", "unix:" + sock,
                               "--uncertainty-scale", "0.1"], stderr=subprocess.PIPE, text=True)
    line = server.stderr.readline()
    if "listening on" not in line:
        server.kill()
        raise SystemExit("execute_robot_bench.py: error: robot-sim did not start: " + line)
    try:
        wall, used, success = run_execute(os.path.join(bin_dir, "execute"), commands, threads, "unix:" + sock)
    finally:
        server.terminate()
        _, _, ru = os.wait4(server.pid, 0)
    return wall, used, cpu(ru), success


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", action="append", required=True)
    ap.add_argument("--label", action="append", default=[], help="a name per --bin (default: the directory)")
    ap.add_argument("--work", default=None)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--repeats", default=None, help="runs per --bin, comma-separated (overrides --repeat)")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp()
    task = os.path.join(TOP, "samples/l-peg/task.txtpb")
    print("| build | robot | threads | wall time (best of %s) | execute CPU | robot-sim CPU | wall / in process | "
          "threads 1 / 2 (wall) | success |" % (a.repeats or a.repeat))
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | --- |")
    repeats = [int(r) for r in a.repeats.split(",")] if a.repeats else [a.repeat] * len(a.bin)
    for k, bin_dir in enumerate(a.bin):
        label = a.label[k] if k < len(a.label) else bin_dir
        repeat = repeats[k] if k < len(repeats) else repeats[-1]
        out = os.path.join(work, "build%d" % k)
        subprocess.run(["make", "-s", "-f", os.path.join(TOP, "pipelines/pipeline.mk"), "TASK=" + task, "OUT=" + out,
                        "BIN=" + bin_dir, "PLAN_OPTIONS=--uncertainty-scale 0.1"], check=True, cwd=TOP,
                       stdout=subprocess.DEVNULL)
        commands = os.path.join(out, "commands.pb")
        local = {}
        for robot in ("in process", "robot-sim, unix socket"):
            walls = {}
            for threads in (1, 2):
                best = None
                for _ in range(repeat):
                    if robot == "in process":
                        wall, used, success = run_execute(os.path.join(bin_dir, "execute"), commands, threads)
                        server_cpu = None
                    else:
                        wall, used, server_cpu, success = through_robot_sim(bin_dir, task, commands, threads, work)
                    if best is None or wall < best[0]:
                        best = (wall, used, server_cpu, success)
                wall, used, server_cpu, success = best
                walls[threads] = wall
                if robot == "in process":
                    local[threads] = wall
                ratio = wall / local[threads]
                speedup = ("%.2f" % (walls[1] / wall)) if threads == 2 else ""
                print("| %s | %s | %d | %.2f s | %.2f s | %s | %.2f | %s | %s |" %
                      (label, robot, threads, wall, used, "%.2f s" % server_cpu if server_cpu is not None else "—", ratio,
                       speedup, success))


if __name__ == "__main__":
    main()
