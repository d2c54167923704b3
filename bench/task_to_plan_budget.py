#!/usr/bin/env python3
"""task -> plan on one task with the default limits, stage by stage: cspace-build, graph-build and
plan-synth --verbose, each one process under GNU time (user + system CPU, peak RSS), the artefact
sizes and the share of plan-synth's CPU spent reading its inputs (what plan-synth --verbose
reports; a build that does not report it shows a dash). Prints a Markdown table, a row per stage
and a total per build (docs/BENCHMARKS.md, "task to plan on the largest case").

    bench/task_to_plan_budget.py --bin BIN_DIR [--label NAME] [--bin BEFORE_DIR --label NAME ...]
        [--refused-env VAR=VALUE] TASK [TASK ...]

Each --bin is a build's tools: its rows are measured in turn, in one run. A stage that fails is
reported with its exit code; with --refused-env, a plan-synth that refuses its inputs (exit 3, over
an input limit) is run once more with that variable set, so that what it would cost is shown too
(marked as not the defaults)."""
import argparse
import os
import re
import subprocess
import tempfile

TIME = "/usr/bin/time"
READ_RE = re.compile(r"reading the inputs .* ([0-9.]+) s of CPU, (\d+)% of the process")


def timed(cmd, env=None):
    """Runs cmd under GNU time; returns (exit code, CPU s, peak RSS MiB, stderr of cmd)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        p = subprocess.run([TIME, "-o", t.name, "-f", "%U %S %M"] + cmd, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True, env=env)
        fields = t.read().split()[-3:]
    user, system, rss_kib = float(fields[0]), float(fields[1]), int(fields[2])
    return p.returncode, user + system, rss_kib / 1024.0, p.stderr


def mb(path):
    return os.path.getsize(path) / 1e6 if os.path.exists(path) else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", action="append", required=True)
    ap.add_argument("--label", action="append", default=[])
    ap.add_argument("--refused-env", default=None, help="VAR=VALUE for a second try of a refused plan-synth")
    ap.add_argument("--work", default=None)
    ap.add_argument("tasks", nargs="+")
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="fmp-budget.")
    os.makedirs(work, exist_ok=True)
    print("| task | build | stage | exit | CPU s | peak RSS MiB | output MB | notes |")
    print("| --- | --- | --- | ---: | ---: | ---: | ---: | --- |")
    for task in a.tasks:
        name = os.path.basename(task).split(".")[0]
        if name == "task":  # samples/NAME/task.txtpb
            name = os.path.basename(os.path.dirname(os.path.abspath(task)))
        for k, bin_dir in enumerate(a.bin):
            label = a.label[k] if k < len(a.label) else bin_dir
            tool = lambda t: os.path.join(bin_dir, t)
            cs, g, p = (os.path.join(work, "%s.%d.%s" % (name, k, ext)) for ext in ("cspace.pb", "graph.pb", "plan.pb"))
            stages = [("cspace-build", [tool("cspace-build"), task, "-o", cs, "--quiet"], cs),
                      ("graph-build", [tool("graph-build"), cs, "-o", g, "--quiet"], g),
                      ("plan-synth", [tool("plan-synth"), task, cs, g, "-o", p, "--verbose"], p)]
            total_cpu, peak = 0.0, 0.0
            ok = True
            for stage, cmd, out in stages:
                code, used, rss, err = timed(cmd)
                notes = ""
                if stage == "graph-build" and code == 0:
                    notes = "%.2fx the cspace" % (mb(g) / mb(cs))
                if stage == "plan-synth":
                    m = READ_RE.search(err)
                    notes = ("reading %s s, %s%% of the process" % m.groups()) if m else "reading: —"
                total_cpu += used
                peak = max(peak, rss)
                print("| %s | %s | %s | %d | %.2f | %.0f | %.1f | %s |" %
                      (name, label, stage, code, used, rss, mb(out) if code == 0 else float("nan"), notes))
                if code != 0:
                    ok = False
                    if stage == "plan-synth" and code == 3 and a.refused_env:
                        var, value = a.refused_env.split("=", 1)
                        env = dict(os.environ, **{var: value})
                        code2, used2, rss2, err2 = timed(cmd, env)
                        m = READ_RE.search(err2)
                        print("| %s | %s | plan-synth with %s (not the defaults) | %d | %.2f | %.0f | %.1f | %s |" %
                              (name, label, a.refused_env, code2, used2, rss2, mb(p) if code2 == 0 else float("nan"),
                               ("reading %s s, %s%% of the process" % m.groups()) if m else "reading: —"))
                        total_cpu += used2
                        peak = max(peak, rss2)
                    break
            print("| %s | %s | **task -> plan** | %s | **%.2f** | **%.0f** | | %s |" %
                  (name, label, "0" if ok else "—", total_cpu, peak,
                   "the three stages" if ok else "did not plan with the defaults"))


if __name__ == "__main__":
    main()
