#!/usr/bin/env python3
"""Tasks for the cspace-build scaling benchmark (bench/cspace_scaling.py) and the budget tests.

    bench/scaling_tasks.py squares K OUT.txtpb   K unit squares in a row the part can touch
    bench/scaling_tasks.py circle N OUT.txtpb    one convex N-gon (a circle of radius 30 mm)

Both use the 20 x 40 mm peg of samples/peg-in-hole, phi in [-30, 30] deg, initial and goal free.
Deterministic (no randomness); Python standard library only.
"""
import math
import sys

PEG = [(-10, -20), (10, -20), (10, 20), (-10, 20)]


def task(statics, xrange, yrange, initial, goal):
    out = ["name: \"scaling\""]
    for i, poly in enumerate(statics):
        out.append("static_objects {\n  name: \"s%d\"" % i)
        out += ["  vertices { x: %r y: %r }" % (x, y) for x, y in poly]
        out.append("}")
    out.append("manipulated_object {\n  name: \"peg\"")
    out += ["  vertices { x: %r y: %r }" % p for p in PEG]
    out.append("}")
    out.append("workspace {\n  x { min: %r max: %r }\n  y { min: %r max: %r }\n"
               "  phi { min_deg: -30 max_deg: 30 }\n}" % (xrange + yrange))
    out.append("initial { x: %r y: %r phi_deg: 0 }" % initial)
    out.append("goal { x: %r y: %r phi_deg: 0 }" % goal)
    return "\n".join(out) + "\n"


def squares(k):
    # Unit squares 3 mm apart on the floor y in [0, 1]; the peg moves above them.
    statics = [[(3.0 * i, 0.0), (3.0 * i + 1, 0.0), (3.0 * i + 1, 1.0), (3.0 * i, 1.0)] for i in range(k)]
    width = 3.0 * k
    return task(statics, (-25.0, width + 25.0), (1.0, 80.0), (-15.0, 60.0), (width + 15.0, 60.0))


def circle(n):
    r = 30.0
    pts = [(round(r * math.cos(2 * math.pi * i / n), 9), round(r * math.sin(2 * math.pi * i / n), 9))
           for i in range(n)]
    return task([pts], (-80.0, 80.0), (-80.0, 80.0), (-60.0, 60.0), (60.0, -60.0))


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("squares", "circle"):
        sys.exit(__doc__)
    n = int(sys.argv[2])
    with open(sys.argv[3], "w") as f:
        f.write(squares(n) if sys.argv[1] == "squares" else circle(n))


if __name__ == "__main__":
    main()
