#!/usr/bin/env python3
"""check_plan_svg.py SVG PLAN_JSON: checks a picture of `render plan` against the plan it was
drawn from (PLAN_JSON: the plan artefact converted with `fmp-pb convert --to json`).

The SVG must parse as XML. It must hold one <polyline class="trace free|contact"> per plan arc,
in order, its class matching the arc's space; consecutive traces must join (within 0.05 px), the
first start at the initial reference point and the last end at the goal's (the two
<circle class="reference-point">); one <polygon class="node-pose"> per arc but the last and two
<polygon class="manipulated">. A NON_FEASIBLE plan draws no trace and no node. Prints
`flag F: N arcs, A free, B contact, K nodes` so that the test can FileCheck it.
"""
import json
import math
import sys
import xml.dom.minidom


def fail(message):
    print("check_plan_svg.py: error: " + message, file=sys.stderr)
    sys.exit(1)


def elements(doc, tag, prefix):
    return [e for e in doc.getElementsByTagName(tag) if e.getAttribute("class").startswith(prefix)]


def points(e):
    return [tuple(float(v) for v in p.split(",")) for p in e.getAttribute("points").split()]


def near(a, b, tol=0.05):
    return math.hypot(a[0] - b[0], a[1] - b[1]) <= tol


def main():
    if len(sys.argv) != 3:
        fail("usage: check_plan_svg.py SVG PLAN_JSON")
    doc = xml.dom.minidom.parse(sys.argv[1])
    plan = json.load(open(sys.argv[2]))
    arcs = plan.get("arcs", [])
    flag = plan.get("flag", "PLAN_FLAG_UNSPECIFIED")
    traces = elements(doc, "polyline", "trace")
    nodes = elements(doc, "polygon", "node-pose")
    manipulated = elements(doc, "polygon", "manipulated")
    refs = elements(doc, "circle", "reference-point")
    if len(manipulated) != 2 or len(refs) != 2:
        fail("expected M at the initial and goal configurations and their 2 reference points")
    if flag == "PLAN_FLAG_NON_FEASIBLE":
        if traces or nodes:
            fail("a NON_FEASIBLE plan has traces or nodes drawn")
    else:
        if len(traces) != len(arcs):
            fail("%d traces for %d arcs" % (len(traces), len(arcs)))
        if len(nodes) != max(0, len(arcs) - 1):
            fail("%d node poses for %d arcs" % (len(nodes), len(arcs)))
        for k, (t, a) in enumerate(zip(traces, arcs)):
            want = "trace free" if a.get("space") == "SPACE_FREE" else "trace contact"
            if t.getAttribute("class") != want:
                fail("trace %d is '%s', arc %d is %s" % (k, t.getAttribute("class"), k, a.get("space")))
        pts = [points(t) for t in traces]
        for k in range(len(pts) - 1):
            if not near(pts[k][-1], pts[k + 1][0]):
                fail("traces %d and %d do not join: %s, %s" % (k, k + 1, pts[k][-1], pts[k + 1][0]))
        centre = [(float(c.getAttribute("cx")), float(c.getAttribute("cy"))) for c in refs]
        if pts and not near(pts[0][0], centre[0]):
            fail("the first trace starts at %s, the initial reference point is at %s" % (pts[0][0], centre[0]))
        # The plan ends at the goal; a plan to a contact goal ends where its last arc seats M, any
        # goal configuration within the task's tolerance: the trace ends that far (in px) from the
        # goal's reference point, the scale taken from the initial and goal reference points.
        task = plan.get("task", {})
        goal, initial = task.get("goal", {}), task.get("initial", {})
        last = arcs[-1].get("to", {}) if arcs else {}
        off_mm = math.hypot(last.get("x", 0) - goal.get("x", 0), last.get("y", 0) - goal.get("y", 0))
        span_mm = math.hypot(goal.get("x", 0) - initial.get("x", 0), goal.get("y", 0) - initial.get("y", 0))
        span_px = math.hypot(centre[1][0] - centre[0][0], centre[1][1] - centre[0][1])
        if task.get("goalInContact", task.get("goal_in_contact")) and span_mm > 0:
            if off_mm > float(task.get("control", {}).get("goal_tolerance_mm", task.get("control", {}).get("goalToleranceMm", 0))) + 1e-6:
                fail("the last arc ends %.3f mm from the goal, beyond the task's goal tolerance" % off_mm)
            allowed = off_mm * span_px / span_mm
            end_off = math.hypot(pts[-1][-1][0] - centre[1][0], pts[-1][-1][1] - centre[1][1]) if pts else 0
            if pts and abs(end_off - allowed) > 0.05 + 0.01 * allowed:
                fail("the last trace ends %.2f px from the goal reference point, its arc %.2f px" % (end_off, allowed))
        elif pts and not near(pts[-1][-1], centre[1]):
            fail("the last trace ends at %s, the goal reference point is at %s" % (pts[-1][-1], centre[1]))
    free = sum(1 for a in arcs if a.get("space") == "SPACE_FREE")
    print("flag %s: %d arcs, %d free, %d contact, %d nodes" %
          (flag, len(arcs), free, len(arcs) - free, len(nodes)))


if __name__ == "__main__":
    main()
