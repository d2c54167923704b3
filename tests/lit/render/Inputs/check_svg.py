#!/usr/bin/env python3
"""check_svg.py SVG CSPACE_JSON [--phi-deg D ...]: checks a picture of `render slice` or
`render slices` against the decomposition it was drawn from (CSPACE_JSON: the cspace artefact
converted with `fmp-pb convert --to json`).

The SVG must parse as XML. Each panel (<g class="panel" data-slab=S data-phi-rad=P>) must hold
exactly one <polygon class="prism"> per C-prism of slab S and one <line class="item"> per C-item
of it, slab S must hold P (within 1e-9 rad; the slab after a boundary), and with --phi-deg the
panels' orientations must be those given, in order (they must increase in any case); with
--on-boundary each panel's phi must be the beginning of its slab (the slab after a boundary);
with --all-slabs there must be one panel per slab. Prints one line per panel:
`panel K: slab S, N prisms, M items` so that the test can FileCheck it.
"""
import argparse
import json
import math
import sys
import xml.dom.minidom


def fail(message):
    print("check_svg.py: error: " + message, file=sys.stderr)
    sys.exit(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("svg")
    ap.add_argument("cspace_json")
    ap.add_argument("--phi-deg", type=float, action="append", default=[])
    ap.add_argument("--all-slabs", action="store_true", help="one panel per slab")
    ap.add_argument("--on-boundary", action="store_true",
                    help="each panel's phi is the beginning of its slab, not the first slab's")
    args = ap.parse_args()

    doc = xml.dom.minidom.parse(args.svg)
    with open(args.cspace_json) as f:
        cs = json.load(f)
    slabs = cs.get("slabs", [])

    panels = [g for g in doc.getElementsByTagName("g") if g.getAttribute("class") == "panel"]
    if not panels:
        fail("no panel in " + args.svg)
    if args.all_slabs and len(panels) != len(slabs):
        fail("%d panels, expected one per slab (%d)" % (len(panels), len(slabs)))
    if args.phi_deg and len(args.phi_deg) != len(panels):
        fail("%d panels, expected %d" % (len(panels), len(args.phi_deg)))
    for k, g in enumerate(panels):
        s = int(g.getAttribute("data-slab"))
        phi = float(g.getAttribute("data-phi-rad"))
        if not 0 <= s < len(slabs):
            fail("panel %d: slab %d does not exist (%d slabs)" % (k, s, len(slabs)))
        slab = slabs[s]
        begin, end = slab.get("phi_begin", 0.0), slab.get("phi_end", 0.0)
        if not begin - 1e-9 <= phi <= end + 1e-9:
            fail("panel %d: phi %r is outside slab %d [%r, %r]" % (k, phi, s, begin, end))
        if args.on_boundary and not (s > 0 and abs(phi - begin) <= 1e-9):
            fail("panel %d: phi %r is not the boundary at the beginning of slab %d" % (k, phi, s))
        if k > 0 and not phi > float(panels[k - 1].getAttribute("data-phi-rad")):
            fail("panel %d: phi %r does not increase" % (k, phi))
        if args.phi_deg:
            want = math.radians(args.phi_deg[k])
            if cs.get("full_circle"):
                want = math.remainder(want, 2 * math.pi)
                if want >= math.pi:
                    want -= 2 * math.pi
            if abs(want - phi) > 1e-12:
                fail("panel %d: phi %r, expected %r" % (k, phi, want))
        prisms = [p for p in g.getElementsByTagName("polygon") if p.getAttribute("class") == "prism"]
        items = [l for l in g.getElementsByTagName("line") if l.getAttribute("class") == "item"]
        n_prisms, n_items = len(slab.get("prisms", [])), len(slab.get("items", []))
        if len(prisms) != n_prisms:
            fail("panel %d: %d prism polygons, slab %d has %d prisms" % (k, len(prisms), s, n_prisms))
        if len(items) != n_items:
            fail("panel %d: %d item lines, slab %d has %d items" % (k, len(items), s, n_items))
        print("panel %d: slab %d, %d prisms, %d items" % (k, s, n_prisms, n_items))


if __name__ == "__main__":
    main()
