#!/usr/bin/env python3
"""The execution study (issue 12, `make study`): every sample's plan at its own uncertainty and at
--uncertainty-scale 0.1, each run in 1,000 sampled worlds (execute, drawn at the plan's scale) with
the plan's commands (Estimate-parameters rigid, translation only, off) and the position baseline in the same worlds
(same seed); one Markdown table on stdout (docs/EXECUTION.md, "The study").

    pipelines/study.py --bin BIN_DIR [--out DIR] [--trials 1000] [--seed 1] [--threads 2]

The plans are made by pipelines/plans.mk (make caches them) in OUT/x1 and OUT/x0.1."""
import argparse
import json
import os
import subprocess

TOP = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCALES = (("x1", ""), ("x0.1", "--uncertainty-scale 0.1"))


def execute(bin_dir, commands, args, extra):
    out = subprocess.run([os.path.join(bin_dir, "execute"), commands, "--trials", str(args.trials), "--seed",
                          str(args.seed), "--threads", str(args.threads), "--keep", "0", "--json", "--quiet"] + extra,
                         check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(out)


def rate(r):
    lo, hi = r["wilson95"]
    return f"{r['successes']}/{r['feasible']} = {100 * r['success_rate']:.1f} % [{100 * lo:.1f}, {100 * hi:.1f}]"


def causes(r):
    parts = [f"{name} {n}" for name, n in r["causes"].items() if n]
    return ", ".join(parts) or "-"


def sites(r):
    parts = []
    for s in r["failure_sites"]:
        kind = "" if s["guaranteed"] else " NG"
        parts.append(f"m{s['motion']}{kind}: {s['count']}")
    return "; ".join(parts) or "-"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", default="out/study")
    ap.add_argument("--trials", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    samples = sorted(d for d in os.listdir(os.path.join(TOP, "samples"))
                     if os.path.exists(os.path.join(TOP, "samples", d, "task.txtpb")))
    print(f"{a.trials} trials per row, seed {a.seed}, worlds drawn at the plan's uncertainty scale; success "
          "with its Wilson 95 % interval over the feasible worlds; NG: a motion on an arc that is not guaranteed.\n")
    print("| sample | scale | plan | success (plan) | estimate: translation only | without Estimate-parameters | "
          "position baseline | every motion terminated | failure causes (plan) | failures by starting motion (plan) | "
          "infeasible |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for label, options in SCALES:
        out = os.path.join(a.out, label)
        subprocess.run(["make", "--no-print-directory", "-s", "-f", os.path.join(TOP, "pipelines/plans.mk"),
                        f"OUT={out}", f"BIN={a.bin}", f"PLAN_OPTIONS={options}"], check=True, cwd=TOP,
                       stdout=subprocess.DEVNULL)
        for s in samples:
            commands = os.path.join(out, s, "commands.pb")
            if not os.path.exists(commands):
                print(f"| {s} | {label} | NON_FEASIBLE | - | - | - | - | - | - | - | - |")
                continue
            flag = "?"
            with open(os.path.join(out, s, "plan.summary")) as f:
                for line in f:
                    if line.startswith("flag:"):
                        flag = line.split()[1].replace("PLAN_FLAG_", "")
            plan = execute(a.bin, commands, a, [])
            translation = execute(a.bin, commands, a, ["--translation-only"])
            plain = execute(a.bin, commands, a, ["--no-estimate"])
            position = execute(a.bin, commands, a, ["--baseline", "position"])
            print(f"| {s} | {label} | {flag} | {rate(plan)} | {rate(translation)} | {rate(plain)} | {rate(position)} | "
                  f"{plan['completed']}/{plan['feasible']} | {causes(plan)} | {sites(plan)} | {plan['infeasible']} |",
                  flush=True)


if __name__ == "__main__":
    main()
