"""Checks a finished run of the study workflow (pipelines/Snakefile) by other means than the
workflow's own scripts:

- each margin with a bracket: plan-synth run here at the margin gives FREE or GUARANTEED, at the
  next scale tried above it neither, and the two are within the precision;
- the margins' and the execution table's success counts: execute run here on the same commands,
  all trials in one run (no shards, no merge), gives the same successes and feasible worlds;
- the plots: one plan dot and one baseline square per point of curve.csv, one point per design.

    check_study.py BIN OUT PRECISION TRIALS SEED"""
import csv
import json
import os
import re
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

bin_dir, out, precision, trials, seed = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4], sys.argv[5]


def flag(plan):
    text = subprocess.run([os.path.join(bin_dir, "fmp-pb"), "summary", plan], check=True, stdout=subprocess.PIPE,
                          text=True).stdout
    return re.search(r"^flag: PLAN_FLAG_(\w+)", text, re.M).group(1)


def plan_at(task, scale, tmp):
    plan = os.path.join(tmp, f"{os.path.basename(task)}-{scale}.pb")
    rc = subprocess.run([os.path.join(bin_dir, "plan-synth"), task, os.path.join(out, name, "cspace.pb"),
                         os.path.join(out, name, "graph.pb"), "-o", plan, "--quiet", "--uncertainty-scale", scale]).returncode
    assert rc in (0, 6), rc
    return flag(plan)


def run(commands, *options):
    text = subprocess.run([os.path.join(bin_dir, "execute"), commands, "--trials", trials, "--seed", seed, "--json",
                           "--quiet"] + list(options), check=True, stdout=subprocess.PIPE, text=True).stdout
    return json.loads(text)


def task_of(name):
    design = os.path.join(out, "designs", name + ".txtpb")
    if os.path.exists(design):
        return design
    return os.path.join(os.path.dirname(__file__), "..", "..", "..", "..", "samples", name, "task.txtpb")


with open(os.path.join(out, "tables", "margins.csv")) as f:
    margins = list(csv.DictReader(f))
assert margins, "no margin"
with tempfile.TemporaryDirectory() as tmp:
    for r in margins:
        name = r["task"]
        if r["above"]:
            below, above = plan_at(task_of(name), r["margin"], tmp), plan_at(task_of(name), r["above"], tmp)
            assert below in ("FREE", "GUARANTEED"), (name, r["margin"], below)
            assert above not in ("FREE", "GUARANTEED"), (name, r["above"], above)
            assert float(r["above"]) / float(r["margin"]) <= 1 + precision + 1e-9, (name, r["margin"], r["above"])
            assert below == r["flag"] and above == r["flag_above"], (name, below, above, r["flag"], r["flag_above"])
        commands = os.path.join(out, name, "margin", "commands.pb")
        for mode, options in (("plan", []), ("position", ["--baseline", "position"])):
            got = run(commands, *options)
            want = (int(r[f"{mode}_successes"]), int(r[f"{mode}_feasible"]))
            assert (got["successes"], got["feasible"]) == want, (name, mode, got["successes"], got["feasible"], want)
        print(f"margin {name}: x{r['margin'] or '?'} ({r['flag']}), next x{r['above'] or '-'} ({r['flag_above'] or '-'})")

# The execution table: "| sample | xS | FLAG | k/n = ... | ..." with the plan's count first.
rows = 0
with open(os.path.join(out, "tables", "execution.md")) as f:
    for line in f:
        m = re.match(r"\| ([\w.-]+) \| (x[\d.]+) \| (\w+) \| (\d+)/(\d+) = ", line)
        if not m:
            continue
        got = run(os.path.join(out, m.group(1), m.group(2), "commands.pb"))
        assert (got["successes"], got["feasible"]) == (int(m.group(4)), int(m.group(5))), (line, got)
        rows += 1
assert rows > 0, "no row in execution.md"
print(f"execution table: {rows} rows")

with open(os.path.join(out, "tables", "curve.csv")) as f:
    points = len(list(csv.DictReader(f)))
for name in os.listdir(os.path.join(out, "plots")):
    ET.parse(os.path.join(out, "plots", name))  # well-formed XML
svg = open(os.path.join(out, "plots", "success-vs-scale.svg")).read()
assert svg.count('<circle class="plan"') == points, (svg.count('<circle class="plan"'), points)
assert svg.count('<rect class="position"') == points
for sweep in {r["sweep"] for r in margins if r["sweep"]}:
    svg = open(os.path.join(out, "plots", f"margin-{sweep}.svg")).read()
    n = sum(1 for r in margins if r["sweep"] == sweep)
    assert svg.count('class="margin"') + svg.count('class="capped"') == n, sweep
print(f"plots: {points} curve points")
