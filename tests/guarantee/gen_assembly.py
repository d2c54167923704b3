#!/usr/bin/env python3
"""Assembly-like task generator for the guarantee test (tests/guarantee/check_guarantees.py).

Writes N valid text-format fmp.v1.Task files (proto/task.proto) into DIR as task-000.txtpb ...,
each one of five kinds with random dimensions, so that the planner finds FREE and GUARANTEED plans
(the random shapes of tests/cspace/gen_tasks.py almost never give one):

- corner:   a rectangular block pushed into the corner of a floor and a wall (the wall on the left
            or on the right): a contact goal touching both, as samples/block-in-corner.
- slot:     a block into the bottom corner of a rectangular slot (0.5 to 3 mm wider than the
            block): a contact goal touching the slot's bottom and one of its walls.
- peg:      a peg into a hole (0.25 to 2 mm clearance a side), its goal free 1 mm above the
            hole's bottom, judged within the clearance (the tolerance a user would state:
            control.goal_tolerance_mm, goal_tolerance_deg).
- step:     a block onto a step: a contact goal on the step's tread against the wall beyond it.
- pocket:   an L-shaped key into an L-shaped pocket under a lip whose mouth is narrower than the
            key's foot (as samples/l-peg): it enters tilted and turns upright inside; the goal free
            1 mm above the pocket's floor, judged within the clearance.

Uncertainties are drawn per task (eps_pr, eps_phir, eps_s, eps_m, a friction range), in the
declarations --declarations names, drawn in turn as the kinds are (task i has kind i mod 5 and
declaration i mod the number named):

- per-vertex (the default): each vertex within eps_s (static) or eps_m (M) of its nominal place;
- placement: each static object translated within eps_s and turned within theta_s (0.1 to 1 deg)
  about its vertex centroid, M displaced in the gripper within eps_m and theta_m (0.1 to 0.5 deg),
  and each vertex within its shape tolerance of that rigid place, sigma_s (0.02 to 0.1 mm) and
  sigma_m (0.01 to 0.05 mm). Its tasks are named KIND-placement-SEED-INDEX.

Coordinates are multiples of 1/16 mm. Every task is checked with task-check before it is kept; a
rejected one is drawn again. Deterministic: the same --seed and --declarations (and the same
tools) give the same files; a task of the per-vertex declaration draws nothing more, so the
default gives the files it gave before the placement declaration could be drawn.

Usage: gen_assembly.py --count N --seed S --out DIR --bin BIN_DIR [--kinds corner,slot,peg,step,pocket]
                       [--declarations per-vertex,placement]
"""

import argparse
import os
import random
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "scripts"))
from taskgen import (SCHEMA_LINES, add_generator_arguments, configuration_line, fmt, polygon_text,  # noqa: E402
                     require_tools, snap, uncertainty_lines, workspace_lines, write_tasks)

KINDS = ("corner", "slot", "peg", "step", "pocket")
DECLARATIONS = ("per-vertex", "placement")


def mirrored(points):
    """The polygon mirrored in x = 0, still counter-clockwise."""
    return [(-x, y) for x, y in reversed(points)]


def block(a, b):
    """A rectangle of half sizes a, b about the reference point (counter-clockwise)."""
    return [(-a, -b), (a, -b), (a, b), (-a, b)]


def uncertainty(rng):
    mu_min = round(rng.uniform(0.1, 0.3), 2)
    return dict(
        eps_pr_mm=snap(rng.uniform(0.05, 0.125)),
        eps_phir_deg=round(rng.uniform(0.05, 0.1), 3),
        eps_s_mm=snap(rng.uniform(0.25, 1.5)),
        eps_m_mm=snap(rng.uniform(0.0625, 0.5)),
        friction={"mu_min": mu_min, "mu_max": round(mu_min + rng.uniform(0, 0.15), 2)},
    )


def placement(rng):
    """The placement model's rotations and shape tolerances (drawn after the other uncertainties)."""
    return {"theta_s_deg": round(rng.uniform(0.1, 1.0), 3), "theta_m_deg": round(rng.uniform(0.1, 0.5), 3),
            "sigma_s_mm": round(rng.uniform(0.02, 0.1), 3), "sigma_m_mm": round(rng.uniform(0.01, 0.05), 3)}


class Task:
    def __init__(self, kind):
        self.kind = kind
        self.control = {}


def draw_corner(rng):
    t = Task("corner")
    a, b = snap(rng.uniform(4, 12)), snap(rng.uniform(2.5, 8))
    floor_right = snap(rng.uniform(60, 100))
    wall = -40.0
    top = snap(rng.uniform(40, 60))
    statics = [(wall - 10, -10), (floor_right, -10), (floor_right, 0), (wall, 0), (wall, top), (wall - 10, top)]
    goal = (wall + a, b, 0.0)
    initial = (snap(goal[0] + rng.uniform(20, 40)), snap(b + rng.uniform(15, 30)), float(rng.randint(-20, 20)))
    box = ((wall + a - 5, initial[0] + 15), (b - 3, initial[1] + 15))
    if rng.random() < 0.5:  # the wall on the right
        statics = mirrored(statics)
        goal = (-goal[0], goal[1], 0.0)
        initial = (-initial[0], initial[1], -initial[2])
        box = ((-box[0][1], -box[0][0]), box[1])
    t.statics, t.manipulated, t.goal, t.initial, t.box = statics, block(a, b), goal, initial, box
    t.phi = (-45.0, 45.0)
    t.goal_in_contact = True
    t.description = f"block {2 * a:g} x {2 * b:g} mm into a corner"
    return t


def hole(half_width, depth, outer=60.0):
    """A U: the top at y = 0, the hole x in [-half_width, half_width], y in [-depth, 0]."""
    return [(-outer, -depth - 10), (outer, -depth - 10), (outer, 0), (half_width, 0), (half_width, -depth),
            (-half_width, -depth), (-half_width, 0), (-outer, 0)]


def draw_slot(rng):
    t = Task("slot")
    a, b = snap(rng.uniform(4, 10)), snap(rng.uniform(3, 8))
    clearance = snap(rng.uniform(0.5, 3))
    depth = snap(rng.uniform(1.2 * b, 3 * b))
    half = a + clearance
    left = rng.random() < 0.5
    t.statics = hole(half, depth)
    t.manipulated = block(a, b)
    t.goal = ((-half + a) if left else (half - a), -depth + b, 0.0)
    t.initial = (snap(rng.uniform(-20, 20)), snap(b + rng.uniform(10, 25)), float(rng.randint(-10, 10)))
    t.box = ((-40.0, 40.0), (-depth + b - 2, t.initial[1] + 10))
    t.phi = (-30.0, 30.0)
    t.goal_in_contact = True
    t.description = f"block {2 * a:g} x {2 * b:g} mm into the {'left' if left else 'right'} bottom corner of a slot {2 * clearance:g} mm wider"
    return t


def draw_peg(rng):
    t = Task("peg")
    a, b = snap(rng.uniform(4, 10)), snap(rng.uniform(8, 20))
    clearance = snap(rng.uniform(0.25, 2))
    depth = snap(rng.uniform(1.0 * b, 1.8 * b))
    t.statics = hole(a + clearance, depth)
    t.manipulated = block(a, b)
    t.goal = (0.0, -depth + b + 1, 0.0)
    t.initial = (snap(rng.uniform(15, 30)), snap(b + rng.uniform(10, 25)), 0.0)
    t.box = ((-40.0, 40.0), (-depth + b - 2, t.initial[1] + 10))
    t.phi = (-20.0, 20.0)
    t.goal_in_contact = False
    # Within the clearance of the goal, in position and in the tilt that clearance allows.
    t.control = dict(goal_tolerance_mm=clearance, goal_tolerance_deg=round(57.29578 * clearance / b, 3))
    t.description = f"peg {2 * a:g} x {2 * b:g} mm into a hole, {clearance:g} mm clearance a side"
    return t


def draw_step(rng):
    t = Task("step")
    a, b = snap(rng.uniform(4, 10)), snap(rng.uniform(2.5, 6))
    rise = snap(rng.uniform(3, 12))
    riser = snap(rng.uniform(-10, 10))
    # The floor at y = 0 left of the riser, the tread at y = rise right of it up to a wall: the goal
    # on the tread against the wall, reached over the step's edge.
    wall = snap(riser + 2 * a + rng.uniform(10, 30))
    t.statics = [(-60, -10), (wall + 10, -10), (wall + 10, rise + 40), (wall, rise + 40), (wall, rise), (riser, rise),
                 (riser, 0), (-60, 0)]
    t.manipulated = block(a, b)
    t.goal = (wall - a, rise + b, 0.0)
    t.initial = (snap(riser - a - rng.uniform(5, 20)), snap(rise + b + rng.uniform(10, 25)), float(rng.randint(-15, 15)))
    t.box = ((-50.0, wall - a + 5), (b - 2, t.initial[1] + 10))
    t.phi = (-40.0, 40.0)
    t.goal_in_contact = True
    t.description = f"block {2 * a:g} x {2 * b:g} mm onto a {rise:g} mm step, against the wall beyond it"
    return t


def draw_pocket(rng):
    """An L-shaped key into an L-shaped pocket whose mouth is narrower than the key's foot (as
    samples/l-peg): the key enters tilted under the lip and turns upright inside."""
    t = Task("pocket")
    half = snap(rng.uniform(14, 17))            # the pocket x in [-half, half]
    floor = -snap(rng.uniform(8 + 14, 8 + 22))  # its floor; the lip's underside at y = -8
    mouth = snap(rng.uniform(2, 6))             # the mouth x in [-half, mouth], under y = 0
    clearance = snap(rng.uniform(1, 2.5))
    foot = half - clearance                     # the key's foot x in [-foot, foot]
    height = snap(rng.uniform(6, 9))
    stem = snap(rng.uniform(0.4, 0.55) * 2 * foot)
    t.statics = [(-half - 24, floor - 14), (half + 24, floor - 14), (half + 24, 0), (mouth, 0), (mouth, -8), (half, -8),
                 (half, floor), (-half, floor), (-half, 0), (-half - 24, 0)]
    t.manipulated = [(-foot, 0), (foot, 0), (foot, height), (-foot + stem, height), (-foot + stem, 32), (-foot, 32)]
    t.goal = (0.0, floor + 1, 0.0)
    t.initial = (0.0, 30.0, 0.0)
    t.box = ((-half - 14, half + 14), (floor, 60.0))
    t.phi = (-70.0, 10.0)
    t.goal_in_contact = False
    t.control = dict(goal_tolerance_mm=clearance, goal_tolerance_deg=round(57.29578 * clearance / (2 * foot), 3))
    t.description = (f"L key (foot {2 * foot:g} mm) into a pocket {2 * half:g} mm wide under a lip, mouth "
                     f"{mouth + half:g} mm, {clearance:g} mm clearance a side")
    return t


DRAW = {"corner": draw_corner, "slot": draw_slot, "peg": draw_peg, "step": draw_step, "pocket": draw_pocket}


def task_text(t, name, args, index):
    box = ((snap(t.box[0][0]), snap(t.box[0][1])), (snap(t.box[1][0]), snap(t.box[1][1])))
    lines = [f"# Generated by tests/guarantee/gen_assembly.py {args} (task {index}); do not edit."]
    lines += SCHEMA_LINES + [
        f'name: "{name}"',
        f'description: "{t.kind}: {t.description}"',
        "",
        polygon_text("static_objects", t.kind, t.statics),
        polygon_text("manipulated_object", "part", t.manipulated),
        "",
    ]
    lines += workspace_lines(box[0], box[1], t.phi)
    lines += ["", configuration_line("initial", t.initial), configuration_line("goal", t.goal)]
    if t.goal_in_contact:
        lines.append("goal_in_contact: true")
    lines += [""] + uncertainty_lines(**t.uncertainty)
    if t.control:
        lines += ["", "control {"] + [f"  {k}: {fmt(v)}" for k, v in t.control.items()] + ["}"]
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_generator_arguments(ap, "directory of task-check")
    ap.add_argument("--kinds", default=",".join(KINDS), help="comma-separated kinds, drawn in turn")
    ap.add_argument("--declarations", default="per-vertex",
                    help="comma-separated uncertainty declarations, drawn in turn (per-vertex, placement)")
    opts = ap.parse_args()
    kinds = [k for k in opts.kinds.split(",") if k]
    for k in kinds:
        if k not in DRAW:
            sys.exit(f"gen_assembly.py: error: unknown kind '{k}' (kinds: {', '.join(KINDS)})")
    declarations = [d for d in opts.declarations.split(",") if d]
    if not declarations:
        sys.exit("gen_assembly.py: error: --declarations names none (declarations: per-vertex, placement)")
    for d in declarations:
        if d not in DECLARATIONS:
            sys.exit(f"gen_assembly.py: error: unknown declaration '{d}' (declarations: {', '.join(DECLARATIONS)})")
    require_tools("gen_assembly.py", opts.bin, ("task-check",))
    check = os.path.join(opts.bin, "task-check")
    rng = random.Random(opts.seed)
    args = f"--seed {opts.seed}" + ("" if declarations == ["per-vertex"] else f" --declarations {','.join(declarations)}")

    def attempt(index, tmp):
        kind = kinds[index % len(kinds)]
        t = DRAW[kind](rng)
        t.uncertainty = uncertainty(rng)
        name = f"{kind}-{opts.seed}-{index:03d}"
        if declarations[index % len(declarations)] == "placement":
            t.uncertainty["placement"] = placement(rng)
            name = f"{kind}-placement-{opts.seed}-{index:03d}"
        with open(tmp, "w") as f:
            f.write(task_text(t, name, args, index))
        r = subprocess.run([check, "--quiet", tmp], capture_output=True, text=True)
        return None if r.returncode == 0 else r.stderr.strip()

    write_tasks("gen_assembly.py", opts, attempt)


if __name__ == "__main__":
    main()
