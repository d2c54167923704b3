#!/usr/bin/env python3
"""check_graph_svg.py SVG CSPACE_JSON GRAPH_JSON: checks a picture of `render graph` against the
cspace and graph it was drawn from (both converted with `fmp-pb convert --to json`).

The SVG must parse as XML and hold one panel (<g class="panel" data-slab=S>). It must draw one
<circle class="cf-node ..."> per Cf-node that belongs to a prism of slab S ("overlap" for the
slab-overlap nodes, "mid" for the others), at the node's (x, y) (the mapping is taken from the
first node), and one <line class="cf-arc"> per Cf-arc in a prism of slab S: the Cf-graph's arcs
are implied (graph.proto), one between every two nodes of a prism, less the pairs the graph lists
as unjoined; each line must join the drawn places of two nodes of one prism of the slab. Prints
`slab S: N nodes, K overlap, M arcs` so that the test can FileCheck it.
"""
import json
import sys
import xml.dom.minidom


def fail(message):
    print("check_graph_svg.py: error: " + message, file=sys.stderr)
    sys.exit(1)


def main():
    if len(sys.argv) != 4:
        fail("usage: check_graph_svg.py SVG CSPACE_JSON GRAPH_JSON")
    doc = xml.dom.minidom.parse(sys.argv[1])
    cspace = json.load(open(sys.argv[2]))
    graph = json.load(open(sys.argv[3]))
    panels = [g for g in doc.getElementsByTagName("g") if g.getAttribute("class") == "panel"]
    if len(panels) != 1:
        fail("expected one panel, found %d" % len(panels))
    slab = int(panels[0].getAttribute("data-slab"))
    prisms = set(cspace["slabs"][slab].get("prisms", []))
    cf = graph.get("cf", {})
    nodes = [n for n in cf.get("nodes", []) if prisms & set(n.get("cells", []))]
    overlap = [n for n in nodes if n.get("kind") == "KIND_SLAB_OVERLAP"]
    in_prism = {}
    for i, n in enumerate(cf.get("nodes", [])):
        for c in n.get("cells", []):
            if c in prisms:
                in_prism.setdefault(c, []).append(i)
    unjoined = {(u.get("cell", 0), u.get("a", 0), u.get("b", 0)) for u in cf.get("unjoined", [])}
    arcs = [(c, a, b) for c, members in in_prism.items() for k, a in enumerate(members) for b in members[k + 1:]
            if (c, a, b) not in unjoined]
    if cf.get("arcs"):
        fail("the Cf-graph writes %d arcs: only the Cc-graph has arcs along C-edges or flat" % len(cf["arcs"]))
    circles = [c for c in doc.getElementsByTagName("circle") if c.getAttribute("class").startswith("cf-node")]
    lines = [l for l in doc.getElementsByTagName("line") if l.getAttribute("class") == "cf-arc"]
    if len(circles) != len(nodes):
        fail("%d Cf-node circles, %d Cf-nodes in slab %d" % (len(circles), len(nodes), slab))
    if len(lines) != len(arcs):
        fail("%d Cf-arc lines, %d Cf-arcs in slab %d" % (len(lines), len(arcs), slab))
    drawn_overlap = sum(1 for c in circles if c.getAttribute("class") == "cf-node overlap")
    if drawn_overlap != len(overlap):
        fail("%d overlap circles, %d slab-overlap nodes" % (drawn_overlap, len(overlap)))
    if len(nodes) >= 2:
        # The page mapping (x_page = a + s x, y_page = b - s y) from two nodes apart, checked on all.
        pts = [(n.get("x", 0.0), n.get("y", 0.0), float(c.getAttribute("cx")), float(c.getAttribute("cy")))
               for n, c in zip(nodes, circles)]
        far = max(pts[1:], key=lambda p: abs(p[0] - pts[0][0]) + abs(p[1] - pts[0][1]))
        dx = far[0] - pts[0][0]
        dy = far[1] - pts[0][1]
        s = (far[2] - pts[0][2]) / dx if abs(dx) > abs(dy) else -(far[3] - pts[0][3]) / dy
        a = pts[0][2] - s * pts[0][0]
        b = pts[0][3] + s * pts[0][1]
        for x, y, px, py in pts:
            if abs(a + s * x - px) > 0.05 or abs(b - s * y - py) > 0.05:
                fail("a Cf-node at (%g, %g) is drawn at (%g, %g)" % (x, y, px, py))
        # Every line joins two nodes of one prism of the slab, at their drawn places.
        all_nodes = cf.get("nodes", [])
        place = lambda i: (a + s * all_nodes[i].get("x", 0.0), b - s * all_nodes[i].get("y", 0.0))
        pairs = [(place(u), place(v)) for _, u, v in arcs]
        for l in lines:
            ends = ((float(l.getAttribute("x1")), float(l.getAttribute("y1"))),
                    (float(l.getAttribute("x2")), float(l.getAttribute("y2"))))
            near = lambda p, q: abs(p[0] - q[0]) <= 0.05 and abs(p[1] - q[1]) <= 0.05
            if not any((near(ends[0], p) and near(ends[1], q)) or (near(ends[0], q) and near(ends[1], p)) for p, q in pairs):
                fail("a Cf-arc line from (%g, %g) to (%g, %g) joins no two nodes of one prism" % (ends[0] + ends[1]))
    print("slab %d: %d nodes, %d overlap, %d arcs" % (slab, len(nodes), len(overlap), len(arcs)))


if __name__ == "__main__":
    main()
