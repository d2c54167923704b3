"""Checks `render trials` / `render execution` pictures against the trace itself (as JSON, from
`fmp-pb convert --to json`), independently of the renderer's code:

  check_trace_svg.py trials SVG TRACE.json
      the SVG parses as XML; one <circle class="trial OUTCOME"> per trial, in trial order, each of
      the outcome of its trial, the counts by class equal to the trace's counts by outcome; the
      circles' centres are one map (x, y) -> (ox + s x, oy - s y) of the trials' final_real (a
      trial not run: its world goal; fitted on two trials, checked on all); one world-goal cross
      per trial.
  check_trace_svg.py execution SVG TRACE.json K
      the SVG parses; M's group <g class="object"> animates translate and rotate with one key frame
      per sample of kept trial K; the translations are one world -> page map of the real (x, y), the
      rotations -real_phi in degrees; the force arrow's four <animate> have one value per sample;
      the plot polylines (force, distance) have one point per sample, x increasing with t and y an
      affine image of |(fx, fy)| and of |real - world_goal|; one motion boundary per motion change.
Prints a summary line; exits 1 with a message on the first mismatch.
"""
import json
import math
import sys
import xml.etree.ElementTree as ET

NS = "{http://www.w3.org/2000/svg}"
CLASSES = {
    "TRIAL_OUTCOME_SUCCESS": "success", "TRIAL_OUTCOME_OFF_GOAL": "off-goal",
    "TRIAL_OUTCOME_JAMMED": "jammed", "TRIAL_OUTCOME_UNEXPECTED_CONTACT": "unexpected-contact",
    "TRIAL_OUTCOME_EXCESSIVE_FORCE": "excessive-force", "TRIAL_OUTCOME_TIMEOUT": "timeout",
    "TRIAL_OUTCOME_LEFT_WORKSPACE": "left-workspace", "TRIAL_OUTCOME_ROBOT_FAILURE": "robot-failure",
    "TRIAL_OUTCOME_INFEASIBLE": "infeasible",
}
PX = 0.02  # the SVG writes page px with 2 decimals: allowed error of a mapped point, px


def fail(message):
    print("check_trace_svg: " + message, file=sys.stderr)
    sys.exit(1)


def classes(e):
    return e.attrib.get("class", "").split()


def fit_map(world, page):
    """The map (x, y) -> (ox + s x, oy - s y) nearest the points (least squares)."""
    n = len(world)
    mx, my = sum(w[0] for w in world) / n, sum(w[1] for w in world) / n
    px, py = sum(p[0] for p in page) / n, sum(p[1] for p in page) / n
    den = sum((w[0] - mx) ** 2 + (w[1] - my) ** 2 for w in world)
    if den < 1e-12:
        fail("the points do not spread")
    s = sum((w[0] - mx) * (p[0] - px) - (w[1] - my) * (p[1] - py) for w, p in zip(world, page)) / den
    return s, px - s * mx, py + s * my


def check_map(world, page, what, tol=PX):
    s, ox, oy = fit_map(world, page)
    if not s > 0:
        fail(what + ": the scale is %g, not > 0" % s)
    for k, (w, p) in enumerate(zip(world, page)):
        q = (ox + s * w[0], oy - s * w[1])
        if math.hypot(q[0] - p[0], q[1] - p[1]) > tol + 1e-9 * s:
            fail("%s %d: drawn at (%g, %g), expected (%g, %g)" % (what, k, p[0], p[1], q[0], q[1]))


def check_affine(xs, ys, what):
    """ys = a + b xs (b <= 0: the page's y grows down), within PX."""
    i = min(range(len(xs)), key=lambda k: xs[k])
    j = max(range(len(xs)), key=lambda k: xs[k])
    if xs[j] - xs[i] < 1e-12:
        return
    b = (ys[j] - ys[i]) / (xs[j] - xs[i])
    if not b < 0:
        fail(what + ": slope %g, not < 0" % b)
    for k, (x, y) in enumerate(zip(xs, ys)):
        if abs(ys[i] + b * (x - xs[i]) - y) > 2 * PX:
            fail("%s point %d: y %g, expected %g" % (what, k, y, ys[i] + b * (x - xs[i])))


def trials(root, trace):
    circles = [e for e in root.iter(NS + "circle") if "trial" in classes(e)]
    summaries = trace.get("trials", [])
    if len(circles) != len(summaries):
        fail("%d trial circles, the trace has %d trials" % (len(circles), len(summaries)))
    counts = {}
    for k, (c, s) in enumerate(zip(circles, summaries)):
        want = CLASSES[s["outcome"]]
        if want not in classes(c):
            fail("trial %d: class '%s', its outcome is %s" % (k, c.attrib.get("class"), s["outcome"]))
        counts[want] = counts.get(want, 0) + 1
    goal = trace["task"]["goal"]
    world = []
    for s in summaries:  # a trial not run has no final_real: drawn at its world goal, or the task's
        at = s.get("final_real", s.get("world_goal", goal))
        world.append((at.get("x", 0), at.get("y", 0)))
    page = [(float(c.attrib["cx"]), float(c.attrib["cy"])) for c in circles]
    check_map(world, page, "trial")
    crosses = [e for e in root.iter(NS + "g") if "world-goal" in classes(e)]
    if len(crosses) != len(summaries):
        fail("%d world-goal crosses, %d trials" % (len(crosses), len(summaries)))
    print("trials: %d circles, %s" % (len(circles), ", ".join("%s %d" % kv for kv in sorted(counts.items()))))


def values(e):
    return [v for v in e.attrib["values"].split(";")]


def execution(root, trace, k):
    series = [s for s in trace.get("series", []) if s.get("trial", 0) == k]
    if len(series) != 1:
        fail("trial %d is not kept in the trace" % k)
    samples = series[0]["samples"]
    n = len(samples)
    goal = trace["trials"][k]["world_goal"]
    groups = [e for e in root.iter(NS + "g") if "object" in classes(e)]
    if len(groups) != 1:
        fail("%d object groups, not 1" % len(groups))
    anims = groups[0].findall(NS + "animateTransform")
    kinds = [a.attrib["type"] for a in anims]
    if kinds != ["translate", "rotate"]:
        fail("the object animates %s, not translate then rotate" % kinds)
    for a in anims:
        if len(values(a)) != n or len(a.attrib["keyTimes"].split(";")) != n:
            fail("%s: %d values, %d key times, %d samples" % (a.attrib["type"], len(values(a)),
                                                             len(a.attrib["keyTimes"].split(";")), n))
    page = [tuple(float(x) for x in v.split()) for v in values(anims[0])]
    world = [(s.get("real_x_mm", 0), s.get("real_y_mm", 0)) for s in samples]
    check_map(world, page, "key frame")
    for j, (v, s) in enumerate(zip(values(anims[1]), samples)):
        if abs(float(v) + math.degrees(s.get("real_phi_rad", 0))) > 1e-4 * (1 + abs(float(v))):
            fail("key frame %d: rotate %s, real phi %g rad" % (j, v, s.get("real_phi_rad", 0)))
    arrows = [e for e in root.iter(NS + "line") if "force-arrow" in classes(e)]
    if len(arrows) != 1 or [len(values(a)) for a in arrows[0].findall(NS + "animate")] != [n] * 4:
        fail("the force arrow does not animate x1, y1, x2, y2 with %d values each" % n)
    t = [s.get("t_s", 0) for s in samples]
    force = [math.hypot(s.get("fx_n", 0), s.get("fy_n", 0)) for s in samples]
    dist = [math.hypot(s.get("real_x_mm", 0) - goal.get("x", 0), s.get("real_y_mm", 0) - goal.get("y", 0))
            for s in samples]
    for name, want in (("force", force), ("distance", dist)):
        lines = [e for e in root.iter(NS + "polyline") if classes(e) == ["plot", name]]
        if len(lines) != 1:
            fail("%d plot %s polylines, not 1" % (len(lines), name))
        pts = [tuple(float(x) for x in p.split(",")) for p in lines[0].attrib["points"].split()]
        if len(pts) != n:
            fail("plot %s: %d points, %d samples" % (name, len(pts), n))
        for j in range(n):  # x: t mapped linearly onto the plot's width
            x = pts[0][0] + (pts[-1][0] - pts[0][0]) * (t[j] - t[0]) / max(t[-1] - t[0], 1e-12)
            if abs(pts[j][0] - x) > 2 * PX:
                fail("plot %s point %d: x %g, expected %g (t %g s)" % (name, j, pts[j][0], x, t[j]))
        check_affine(want, [p[1] for p in pts], "plot " + name)
    changes = sum(1 for j in range(1, n) if samples[j].get("motion", 0) != samples[j - 1].get("motion", 0))
    bounds = [e for e in root.iter(NS + "line") if "motion-boundary" in classes(e)]
    if len(bounds) != changes:
        fail("%d motion boundaries, the samples change motion %d times" % (len(bounds), changes))
    print("execution: trial %d, %d key frames, %d plot points, %d motion boundaries" % (k, n, n, changes))


def main():
    what, svg, trace_path = sys.argv[1:4]
    try:
        root = ET.parse(svg).getroot()
    except ET.ParseError as e:
        fail("%s is not well-formed XML: %s" % (svg, e))
    trace = json.load(open(trace_path))
    if what == "trials":
        trials(root, trace)
    else:
        execution(root, trace, int(sys.argv[4]))


if __name__ == "__main__":
    main()
