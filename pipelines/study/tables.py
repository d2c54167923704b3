#!/usr/bin/env python3
"""The study's tables (docs/STUDIES.md), from the workflow's reports, plan summaries and margins:

    tables.py --spec JSON    (the study's description, written by pipelines/Snakefile)

Writes OUT/tables/: execution.md (docs/EXECUTION.md's table: every sample's plan at the execution
scales, run with each mode), curve.csv (success of the plan and of the position baseline against the
uncertainty scale), margins.csv and margins.md (each task's tolerance margin, with the success of
the plan there and of the position baseline in the same worlds), sweeps.md (the margin per design)."""
import argparse
import csv
import io
import json
import os

from common import FLAG_LETTER, plan_flag, pooled, rate_text, scale_text, write_atomically

MODE_TITLES = {"plan": "success (plan)", "translation-only": "estimate: translation only",
               "no-estimate": "without Estimate-parameters", "position": "position baseline"}


def seeds_text(spec):
    seeds = spec["seeds"]
    return f"seed {seeds[0]}" if len(seeds) == 1 else "seeds " + ", ".join(map(str, seeds))


def execution_table(spec):
    modes = spec["execution"]["modes"]
    out = [f"{spec['trials']} trials per row and seed ({seeds_text(spec)}), worlds drawn at the plan's uncertainty "
           "scale; success with its Wilson 95 % interval over the feasible worlds; NG: a motion on an arc that is not "
           "guaranteed.", ""]
    head = ["sample", "scale", "plan"] + [MODE_TITLES.get(m, m) for m in modes] + [
        "every motion terminated", "failure causes (plan)", "failures by starting motion (plan)", "infeasible"]
    out.append("| " + " | ".join(head) + " |")
    out.append("|" + " --- |" * len(head))
    for point in spec["execution"]["points"]:
        for task in spec["samples"]:
            flag = plan_flag(spec["out"], task, point)
            runs = {m: pooled(spec, task, point, m) for m in modes}
            p = runs[modes[0]]
            causes = ", ".join(f"{name} {n}" for name, n in sorted(p["causes"].items()) if n) or "-"
            sites = "; ".join(f"m{m}{'' if s['guaranteed'] else ' NG'}: {s['count']}"
                              for m, s in sorted(p["sites"].items())) or "-"
            completed = "-" if p["no_plan"] else f"{p['completed']}/{p['feasible']}"
            row = [task, point, flag] + [rate_text(runs[m]) for m in modes] + [
                completed, causes, sites, str(p["infeasible"])]
            out.append("| " + " | ".join(row) + " |")
    return "\n".join(out) + "\n"


def curve_rows(spec):
    rows = []
    for task in spec["samples"]:
        for point in spec["curve"]["points"]:
            row = {"task": task, "scale": point[1:], "flag": plan_flag(spec["out"], task, point)}
            for mode in ("plan", "position"):
                p = pooled(spec, task, point, mode)
                row.update({f"{mode}_successes": p["successes"], f"{mode}_feasible": p["feasible"],
                            f"{mode}_rate": f"{p['rate']:.6g}", f"{mode}_lo": f"{p['lo']:.6g}",
                            f"{mode}_hi": f"{p['hi']:.6g}"})
            rows.append(row)
    return rows


def margin_rows(spec):
    designs = {name: (sweep, value) for sweep, s in spec["sweeps"].items() for name, value in s["designs"]}
    rows = []
    for task in spec["samples"] + list(designs):
        with open(os.path.join(spec["out"], task, "margin", "margin.json")) as f:
            m = json.load(f)
        plan, position = pooled(spec, task, "margin", "plan"), pooled(spec, task, "margin", "position")
        sweep, value = designs.get(task, ("", ""))
        rows.append({
            "task": task, "sweep": sweep, "parameter": spec["sweeps"][sweep]["parameter"] if sweep else "",
            "value": value, "margin": "" if m["margin"] is None else scale_text(m["margin"]),
            "capped": m["capped"] or "", "flag": m["flag"],
            "above": "" if m["above"] is None else scale_text(m["above"]), "flag_above": m["flag_above"] or "",
            "plan_scale": scale_text(m["plan_scale"]),
            "plan_successes": plan["successes"], "plan_feasible": plan["feasible"], "plan_rate": f"{plan['rate']:.6g}",
            "plan_lo": f"{plan['lo']:.6g}", "plan_hi": f"{plan['hi']:.6g}",
            "position_successes": position["successes"], "position_feasible": position["feasible"],
            "position_rate": f"{position['rate']:.6g}", "position_lo": f"{position['lo']:.6g}",
            "position_hi": f"{position['hi']:.6g}",
            "grid": " ".join(f"{scale_text(s)}:{FLAG_LETTER.get(f, f)}" for s, f in m["grid"]),
            "non_monotone": " ".join(f"{scale_text(s)}:{FLAG_LETTER.get(f, f)}" for s, f in m["non_monotone"]),
            "plan_synth_runs": m["plan_synth_runs"],
            "_plan": plan, "_position": position,
        })
    return rows


def margin_text(r):
    if r["capped"] == "below":
        return f"< x{r['plan_scale']}"
    if r["capped"] == "above":
        return f">= x{r['margin']}"
    return f"x{r['margin']}"


def margins_table(spec, rows):
    out = [f"The largest uncertainty scale at which plan-synth finds a FREE or GUARANTEED plan (bisection to "
           f"{100 * spec['margin']['precision']:g} %: the next scale tried above it, in brackets, is neither), and that "
           f"plan run in {spec['trials']} worlds per seed ({seeds_text(spec)}) drawn at the margin, with the position "
           "baseline in the same worlds. Grid: plan-synth's flag at each scale of the grid (F FREE, G GUARANTEED, "
           "N NON-GUARANTEED, X NON-FEASIBLE); non-monotone: grid scales below the margin whose flag is neither.", "",
           "| task | margin | flag there | next scale tried | plan at the margin | position baseline | grid | "
           "non-monotone |", "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        above = f"x{r['above']} ({r['flag_above']})" if r["above"] else "-"
        out.append(f"| {r['task']} | {margin_text(r)} | {r['flag']} | {above} | {rate_text(r['_plan'])} | "
                   f"{rate_text(r['_position'])} | {r['grid']} | {r['non_monotone'] or '-'} |")
    return "\n".join(out) + "\n"


def sweeps_table(spec, rows):
    out = []
    for sweep, s in spec["sweeps"].items():
        fixed = ", ".join(f"{k} = {v:g}" for k, v in sorted(s["fixed"].items()))
        out += [f"**{sweep}** ({s['parameter']}; {fixed or 'nothing else'} fixed):", "",
                f"| {s['parameter']} | margin | flag there | plan at the margin | position baseline |",
                "| --- | --- | --- | --- | --- |"]
        for r in rows:
            if r["sweep"] == sweep:
                out.append(f"| {r['value']:g} | {margin_text(r)} | {r['flag']} | {rate_text(r['_plan'])} | "
                           f"{rate_text(r['_position'])} |")
        out.append("")
    return "\n".join(out)


def csv_text(rows):
    rows = [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows]
    f = io.StringIO()
    if rows:
        w = csv.DictWriter(f, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    return f.getvalue()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", required=True)
    spec = json.loads(ap.parse_args().spec)
    tables = os.path.join(spec["out"], "tables")
    write_atomically(os.path.join(tables, "execution.md"), execution_table(spec))
    write_atomically(os.path.join(tables, "curve.csv"), csv_text(curve_rows(spec)))
    rows = margin_rows(spec)
    write_atomically(os.path.join(tables, "margins.csv"), csv_text(rows))
    write_atomically(os.path.join(tables, "margins.md"), margins_table(spec, rows))
    write_atomically(os.path.join(tables, "sweeps.md"), sweeps_table(spec, rows))


if __name__ == "__main__":
    main()
