#!/usr/bin/env python3
"""The study's plots (docs/STUDIES.md), SVG written here (no plotting library), from the tables:

    plots.py --spec JSON    (the study's description, written by pipelines/Snakefile)

OUT/plots/success-vs-scale.svg: the success rate against the uncertainty scale (log), one colour per
sample, the plan's commands solid, the position baseline in the same worlds dashed, the Wilson 95 %
interval as a bar, the task's margin as a triangle on the top edge. OUT/plots/margin-SWEEP.svg: the
margin (log) against the design parameter of each sweep, each point labelled with its margin."""
import argparse
import json
import math
import os
from xml.sax.saxutils import escape

from common import read_csv, write_atomically

# Okabe-Ito colours (told apart with the common colour-vision deficiencies).
COLOURS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"]
FONT = 'font-family="sans-serif" font-size="12"'
TITLE_FONT = 'font-family="sans-serif" font-size="15"'


class Axes:
    """A plot area of the page: x and y maps (linear or log10) from data to page coordinates."""

    def __init__(self, left, top, width, height, x_range, y_range, x_log=False, y_log=False):
        self.left, self.top, self.width, self.height = left, top, width, height
        self.x_log, self.y_log = x_log, y_log
        self.x0, self.x1 = (math.log10(v) if x_log else v for v in x_range)
        self.y0, self.y1 = (math.log10(v) if y_log else v for v in y_range)

    def x(self, v):
        v = math.log10(v) if self.x_log else v
        return self.left + (v - self.x0) / (self.x1 - self.x0) * self.width

    def y(self, v):
        v = math.log10(v) if self.y_log else v
        return self.top + self.height - (v - self.y0) / (self.y1 - self.y0) * self.height


def svg(width, height, body, title):
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
            f'viewBox="0 0 {width} {height}">\n<title>{escape(title)}</title>\n'
            f'<rect width="{width}" height="{height}" fill="white"/>\n' + "\n".join(body) + "\n</svg>\n")


def frame(ax, x_ticks, y_ticks, x_label, y_label):
    """The axes' box, grid lines and tick labels: (value, label) pairs."""
    out = [f'<rect x="{ax.left}" y="{ax.top}" width="{ax.width}" height="{ax.height}" fill="none" stroke="#444"/>']
    for v, label in x_ticks:
        x = ax.x(v)
        out.append(f'<line x1="{x:.1f}" y1="{ax.top}" x2="{x:.1f}" y2="{ax.top + ax.height}" stroke="#ddd"/>')
        out.append(f'<text x="{x:.1f}" y="{ax.top + ax.height + 16}" text-anchor="middle" {FONT}>{escape(label)}</text>')
    for v, label in y_ticks:
        y = ax.y(v)
        out.append(f'<line x1="{ax.left}" y1="{y:.1f}" x2="{ax.left + ax.width}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{ax.left - 6}" y="{y + 4:.1f}" text-anchor="end" {FONT}>{escape(label)}</text>')
    out.append(f'<text x="{ax.left + ax.width / 2:.1f}" y="{ax.top + ax.height + 36}" text-anchor="middle" '
               f'{FONT}>{escape(x_label)}</text>')
    out.append(f'<text transform="translate({ax.left - 46},{ax.top + ax.height / 2:.1f}) rotate(-90)" '
               f'text-anchor="middle" {FONT}>{escape(y_label)}</text>')
    return out


def polyline(points, colour, dashed=False):
    if len(points) < 2:
        return []
    d = " ".join(f"{x:.1f},{y:.1f}" for x, y in points)
    dash = ' stroke-dasharray="6 4"' if dashed else ""
    return [f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="2"{dash}/>']


def success_vs_scale(spec, curve, margins):
    tasks = list(dict.fromkeys(r["task"] for r in curve))
    scales = sorted({float(r["scale"]) for r in curve})
    margin_of = {r["task"]: r for r in margins}
    lo, hi = scales[0] / 1.5, scales[-1] * 1.5
    ax = Axes(70, 56, 560, 330, (lo, hi), (0, 100), x_log=True)
    body = [f'<text x="{ax.left}" y="22" {TITLE_FONT}>Success against uncertainty scale</text>',
            f'<text x="{ax.left}" y="40" {FONT} fill="#444">the plan at each scale (solid) and the position baseline '
            f'in the same worlds (dashed), {spec["trials"] * len(spec["seeds"])} worlds per point</text>']
    body += frame(ax, [(s, f"x{s:g}") for s in scales], [(v, f"{v} %") for v in range(0, 101, 20)],
                  "uncertainty scale (every bound of the task times it; log)", "success (feasible worlds)")
    for i, task in enumerate(tasks):
        colour = COLOURS[i % len(COLOURS)]
        rows = sorted((r for r in curve if r["task"] == task), key=lambda r: float(r["scale"]))
        for mode, dashed in (("plan", False), ("position", True)):
            pts = [(ax.x(float(r["scale"])), ax.y(100 * float(r[f"{mode}_rate"]))) for r in rows]
            body += polyline(pts, colour, dashed)
            for r, (x, y) in zip(rows, pts):
                ylo, yhi = ax.y(100 * float(r[f"{mode}_lo"])), ax.y(100 * float(r[f"{mode}_hi"]))
                tip = (f"{task} x{float(r['scale']):g} {mode} ({r['flag']}): {r[f'{mode}_successes']}/"
                       f"{r[f'{mode}_feasible']}, Wilson 95 % [{100 * float(r[f'{mode}_lo']):.1f}, "
                       f"{100 * float(r[f'{mode}_hi']):.1f}] %")
                body.append(f'<line x1="{x:.1f}" y1="{ylo:.1f}" x2="{x:.1f}" y2="{yhi:.1f}" stroke="{colour}" '
                            f'stroke-opacity="0.5" stroke-width="1"/>')
                if mode == "plan":
                    body.append(f'<circle class="plan" cx="{x:.1f}" cy="{y:.1f}" r="4" fill="{colour}">'
                                f'<title>{escape(tip)}</title></circle>')
                else:
                    body.append(f'<rect class="position" x="{x - 3.5:.1f}" y="{y - 3.5:.1f}" width="7" height="7" '
                                f'fill="white" stroke="{colour}" stroke-width="1.5"><title>{escape(tip)}</title></rect>')
        m = margin_of.get(task)
        if m and m["margin"]:
            v = min(max(float(m["margin"]), lo), hi)
            x, y = ax.x(v), ax.top
            body.append(f'<path class="margin" d="M{x - 6:.1f},{y - 10 + 2 * i:.1f} L{x + 6:.1f},{y - 10 + 2 * i:.1f} '
                        f'L{x:.1f},{y + 2 * i:.1f} Z" fill="{colour}"><title>{escape(task)}: margin '
                        f'{"&gt;= " if m["capped"] == "above" else ""}x{m["margin"]} ({m["flag"]})</title></path>')
    lx, ly = ax.left + ax.width + 20, ax.top + 6
    for i, task in enumerate(tasks):
        colour = COLOURS[i % len(COLOURS)]
        y = ly + 20 * i
        body.append(f'<line x1="{lx}" y1="{y}" x2="{lx + 24}" y2="{y}" stroke="{colour}" stroke-width="2"/>')
        body.append(f'<text x="{lx + 30}" y="{y + 4}" {FONT}>{escape(task)}</text>')
    y = ly + 20 * len(tasks) + 12
    for text in ("solid, dots: the plan", "dashed, squares: position", "baseline, same worlds",
                 "bars: Wilson 95 %", "triangle: the margin"):
        body.append(f'<text x="{lx}" y="{y}" {FONT} fill="#444">{escape(text)}</text>')
        y += 16
    return svg(lx + 200, ax.top + ax.height + 50, body, "success against uncertainty scale")


def margin_vs_parameter(spec, sweep, margins):
    s = spec["sweeps"][sweep]
    rows = sorted((r for r in margins if r["sweep"] == sweep), key=lambda r: float(r["value"]))
    values = [float(r["value"]) for r in rows]
    grid = spec["margin"]["grid"]
    glo, ghi = min(grid), max(grid)
    span = (values[-1] - values[0]) or 1
    ax = Axes(70, 56, 480, 300, (values[0] - 0.08 * span, values[-1] + 0.08 * span), (glo / 1.5, ghi * 1.5), y_log=True)
    fixed = ", ".join(f"{k} {v:g}" for k, v in sorted(s["fixed"].items()))
    body = [f'<text x="{ax.left}" y="22" {TITLE_FONT}>{escape(sweep)}: the tolerance margin against '
            f'{escape(s["parameter"])}</text>',
            f'<text x="{ax.left}" y="40" {FONT} fill="#444">the largest uncertainty scale with a FREE or GUARANTEED '
            f'plan; {escape(fixed or "nothing else")} fixed</text>']
    body += frame(ax, [(v, f"{v:g}") for v in values], [(v, f"x{v:g}") for v in grid],
                  s["parameter"], "margin (log)")
    pts, start = [], len(body)
    for r in rows:
        x = ax.x(float(r["value"]))
        if r["capped"] == "below":
            y, label = ax.y(glo), f"< x{r['plan_scale']}"
        else:
            y, label = ax.y(float(r["margin"])), ("&gt;= " if r["capped"] == "above" else "") + f"x{r['margin']}"
        pts.append((x, y))
        tip = (f"{r['task']}: margin {label.replace('&gt;', '>')} ({r['flag']}); plan there {r['plan_successes']}/"
               f"{r['plan_feasible']}, position baseline {r['position_successes']}/{r['position_feasible']}")
        shape = "" if not r["capped"] else (f' transform="rotate({0 if r["capped"] == "above" else 180} {x:.1f} {y:.1f})"')
        if r["capped"]:
            body.append(f'<path class="capped" d="M{x - 6:.1f},{y + 4:.1f} L{x + 6:.1f},{y + 4:.1f} L{x:.1f},{y - 8:.1f} Z"'
                        f' fill="{COLOURS[0]}"{shape}><title>{escape(tip)}</title></path>')
        else:
            body.append(f'<circle class="margin" cx="{x:.1f}" cy="{y:.1f}" r="5" fill="{COLOURS[0]}">'
                        f'<title>{escape(tip)}</title></circle>')
        body.append(f'<text x="{x + 8:.1f}" y="{y - 8:.1f}" {FONT}>{label}</text>')
    body = body[:start] + polyline(pts, COLOURS[0]) + body[start:]  # the line under the points
    return svg(ax.left + ax.width + 140, ax.top + ax.height + 50, body, f"{sweep}: margin against {s['parameter']}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", required=True)
    spec = json.loads(ap.parse_args().spec)
    tables, plots = os.path.join(spec["out"], "tables"), os.path.join(spec["out"], "plots")
    curve, margins = read_csv(os.path.join(tables, "curve.csv")), read_csv(os.path.join(tables, "margins.csv"))
    write_atomically(os.path.join(plots, "success-vs-scale.svg"), success_vs_scale(spec, curve, margins))
    for sweep in spec["sweeps"]:
        write_atomically(os.path.join(plots, f"margin-{sweep}.svg"), margin_vs_parameter(spec, sweep, margins))


if __name__ == "__main__":
    main()
