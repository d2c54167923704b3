#!/usr/bin/env python3
"""check_commands_svg.py SVG COMMANDS_JSON: checks a picture of `render commands` against the
commands it was drawn from (COMMANDS_JSON: the artefact converted with `fmp-pb convert --to json`).

The SVG must parse as XML. It must hold one <polyline class="motion compliant|guarded
[not-guaranteed]"> per motion, in order, its class matching the motion's type and guaranteed flag;
consecutive traces join (within 0.05 px). One <circle class="tcc"> per motion, centred at the end
of its trace (0.05 px), its radius the motion's tcc radius_mm times one px/mm scale shared by all
circles (to the 0.01 px the SVG is written at). One <line class="accommodation"> per motion
with accommodation and kept contacts, starting at its trace's middle sample (0.05 px), and no
other. Prints `N motions, C compliant, G guarded, U not guaranteed, A accommodation arrows`.
"""
import json
import math
import sys
import xml.dom.minidom

from check_plan_svg import elements, near, points  # this directory


def fail(message):
    print("check_commands_svg.py: error: " + message, file=sys.stderr)
    sys.exit(1)


def main():
    if len(sys.argv) != 3:
        fail("usage: check_commands_svg.py SVG COMMANDS_JSON")
    doc = xml.dom.minidom.parse(sys.argv[1])
    motions = json.load(open(sys.argv[2])).get("motions", [])
    traces = elements(doc, "polyline", "motion")
    circles = elements(doc, "circle", "tcc")
    arrows = [e for e in doc.getElementsByTagName("line") if e.getAttribute("class") == "accommodation"]
    if len(traces) != len(motions) or len(circles) != len(motions):
        fail("%d traces and %d TCC circles for %d motions" % (len(traces), len(circles), len(motions)))
    pts = [points(t) for t in traces]
    scales = []
    with_vf = []
    for k, (t, m) in enumerate(zip(traces, motions)):
        want = "motion " + ("compliant" if m.get("type") == "TYPE_COMPLIANT" else "guarded")
        if not m.get("guaranteed", False):
            want += " not-guaranteed"
        if t.getAttribute("class") != want:
            fail("trace %d is '%s', motion %d wants '%s'" % (k, t.getAttribute("class"), k, want))
        if k + 1 < len(pts) and not near(pts[k][-1], pts[k + 1][0]):
            fail("traces %d and %d do not join: %s, %s" % (k, k + 1, pts[k][-1], pts[k + 1][0]))
        c = circles[k]
        centre = (float(c.getAttribute("cx")), float(c.getAttribute("cy")))
        if not near(centre, pts[k][-1]):
            fail("TCC circle %d at %s, its arc ends at %s" % (k, centre, pts[k][-1]))
        scales.append((float(c.getAttribute("r")), m["tcc"]["radius_mm"], k))
        if m.get("accommodation") and m.get("kept_contacts"):
            with_vf.append(k)
    r_max, mm_max, k_max = max(scales)
    for r, mm, k in scales:  # radii are written to 0.01 px
        if abs(r - mm * r_max / mm_max) > 0.01 * (1 + mm / mm_max):
            fail("TCC circle %d: %g px for %g mm, circle %d: %g px for %g mm" % (k, r, mm, k_max, r_max, mm_max))
    if len(arrows) != len(with_vf):
        fail("%d accommodation arrows for %d motions with accommodation" % (len(arrows), len(with_vf)))
    for a, k in zip(arrows, with_vf):
        start = (float(a.getAttribute("x1")), float(a.getAttribute("y1")))
        mid = pts[k][len(pts[k]) // 2]
        if not near(start, mid):
            fail("accommodation arrow at %s, motion %d's arc middle is at %s" % (start, k, mid))
    compliant = sum(1 for m in motions if m.get("type") == "TYPE_COMPLIANT")
    unguaranteed = sum(1 for m in motions if not m.get("guaranteed", False))
    print("%d motions, %d compliant, %d guarded, %d not guaranteed, %d accommodation arrows" %
          (len(motions), compliant, len(motions) - compliant, unguaranteed, len(arrows)))


if __name__ == "__main__":
    main()
