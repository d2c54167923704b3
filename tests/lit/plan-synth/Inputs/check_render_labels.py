#!/usr/bin/env python3
"""check_render_labels.py SVG PLAN_JSON: render plan colours each arc's trace by its label
(COMPLIANT #1a9641, GUARDED #e6a100, AMBIGUOUS #d7191c), dashes the contact arcs, and draws one
<polyline class="patch-halo"> under every arc of a patch. Prints 'ok: N traces, M patch arcs'."""
import sys
import xml.dom.minidom

COLORS = {"ARC_LABEL_COMPLIANT": "#1a9641", "ARC_LABEL_GUARDED": "#e6a100", "ARC_LABEL_AMBIGUOUS": "#d7191c"}


def main():
    import json
    doc = xml.dom.minidom.parse(sys.argv[1])
    plan = json.load(open(sys.argv[2]))
    arcs = plan.get("arcs", [])
    lines = doc.getElementsByTagName("polyline")
    traces = [e for e in lines if e.getAttribute("class").startswith("trace")]
    halos = [e for e in lines if e.getAttribute("class") == "patch-halo"]
    if len(traces) != len(arcs):
        sys.exit("fail: %d traces for %d arcs" % (len(traces), len(arcs)))
    for k, (t, a) in enumerate(zip(traces, arcs)):
        want = COLORS.get(a.get("label"))
        if want and t.getAttribute("stroke") != want:
            sys.exit("fail: arc %d is %s, its trace is %s" % (k, a.get("label"), t.getAttribute("stroke")))
        dashed = bool(t.getAttribute("stroke-dasharray"))
        if dashed != (a.get("space") == "SPACE_CONTACT"):
            sys.exit("fail: arc %d (%s) dashed=%s" % (k, a.get("space"), dashed))
    in_patch = sum(1 for a in arcs if "patch" in a)
    if len(halos) != in_patch:
        sys.exit("fail: %d patch halos for %d patch arcs" % (len(halos), in_patch))
    print("ok: %d traces, %d patch arcs" % (len(traces), in_patch))


if __name__ == "__main__":
    main()
