"""What the study's scripts share (docs/STUDIES.md): where the workflow's artefacts are, the
executions' reports pooled over the seeds, the Wilson interval, and how numbers are written."""
import csv
import json
import math
import os

# A flag by its initial, for the margin's grid: FREE, GUARANTEED, NON_GUARANTEED, NON_FEASIBLE.
FLAG_LETTER = {"FREE": "F", "GUARANTEED": "G", "NON_GUARANTEED": "N", "NON_FEASIBLE": "X"}
OK_FLAGS = ("FREE", "GUARANTEED")
# The 95 % Wilson score interval, as execute reports it (execute::Wilson, z = 1.96).
Z95 = 1.96


def wilson(k, n, z=Z95):
    if n <= 0:
        return 0.0, 1.0
    p, z2 = k / n, z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def report_path(out, task, point, mode, seed):
    return os.path.join(out, task, point, mode, f"s{seed}", "report.json")


def pooled(spec, task, point, mode):
    """The reports of one execution over every seed, added up: successes, feasible, causes, sites."""
    p = {"no_plan": False, "trials": 0, "feasible": 0, "infeasible": 0, "successes": 0, "completed": 0,
         "causes": {}, "sites": {}}
    for seed in spec["seeds"]:
        with open(report_path(spec["out"], task, point, mode, seed)) as f:
            r = json.load(f)
        if r.get("no_plan"):
            p["no_plan"] = True
            continue
        for key in ("trials", "feasible", "infeasible", "successes", "completed"):
            p[key] += r[key]
        for name, n in r["causes"].items():
            p["causes"][name] = p["causes"].get(name, 0) + n
        for s in r["failure_sites"]:
            site = p["sites"].setdefault(s["motion"], {"guaranteed": s["guaranteed"], "count": 0})
            site["count"] += s["count"]
    p["rate"] = p["successes"] / p["feasible"] if p["feasible"] else 0.0
    p["lo"], p["hi"] = wilson(p["successes"], p["feasible"])
    return p


def rate_text(p):
    if p["no_plan"]:
        return "no plan"
    return (f"{p['successes']}/{p['feasible']} = {100 * p['rate']:.1f} % "
            f"[{100 * p['lo']:.1f}, {100 * p['hi']:.1f}]")


def plan_flag(out, task, point):
    with open(os.path.join(out, task, point, "plan.summary")) as f:
        for line in f:
            if line.startswith("flag:"):
                return line.split()[1].replace("PLAN_FLAG_", "")
    raise ValueError(f"{out}/{task}/{point}/plan.summary: no flag")


def scale_text(s):
    return f"{float(s):.4g}"


def write_atomically(path, text):
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
