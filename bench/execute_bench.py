#!/usr/bin/env python3
"""execute's benchmark: 1,000 trials of peg-in-hole's commands, wall and CPU time per
thread count, best of --repeat (by wall time), printed as a Markdown table (docs/BENCHMARKS.md, "execute").

    bench/execute_bench.py --bin BIN_DIR [--work DIR] [--repeat 3]

The commands: samples/peg-in-hole, plan-synth at the task's uncertainty (x1) and at
--uncertainty-scale 0.1 (execute draws the worlds there). Seed 1, 1000 trials, --keep 0,
threads 1 and 2."""
import argparse
import os
import re
import resource
import subprocess
import tempfile
import time

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TRIALS, SEED = 1000, 1


def run(cmd):
    subprocess.run(cmd, check=True, stdout=subprocess.PIPE)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--work", default=None)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp()
    os.makedirs(work, exist_ok=True)
    b = lambda tool: os.path.join(a.bin, tool)
    task = os.path.join(TOP, "samples/peg-in-hole/task.txtpb")
    cs, g = os.path.join(work, "cs.pb"), os.path.join(work, "g.pb")
    run([b("cspace-build"), task, "-o", cs, "--quiet"])
    run([b("graph-build"), cs, "-o", g, "--quiet"])
    print(f"| commands | trials | threads | wall time (best of {a.repeat}) | CPU time (user + sys) | trials per second "
          "(wall) | success |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for scale in ("1", "0.1"):
        p, c = os.path.join(work, f"p{scale}.pb"), os.path.join(work, f"c{scale}.pb")
        run([b("plan-synth"), task, cs, g, "-o", p, "--quiet", "--uncertainty-scale", scale])
        run([b("cmd-gen"), p, "-o", c, "--quiet"])
        for threads in (1, 2):
            best, cpu, report = None, None, ""
            for _ in range(a.repeat):
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                start = time.monotonic()
                out = subprocess.run([b("execute"), c, "--trials", str(TRIALS), "--seed", str(SEED),
                                      "--threads", str(threads), "--keep", "0", "--quiet"],
                                     check=True, stdout=subprocess.PIPE, text=True).stdout
                t = time.monotonic() - start
                after = resource.getrusage(resource.RUSAGE_CHILDREN)
                used = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                if best is None or t < best:
                    best, cpu, report = t, used, out
            m = re.search(r"^success: (\d+ of \d+)", report, re.M)
            print(f"| peg-in-hole x{scale} | {TRIALS} | {threads} | {best:.2f} s | {cpu:.2f} s | {TRIALS / best:.0f} | "
                  f"{m.group(1) if m else '?'} |")


if __name__ == "__main__":
    main()
