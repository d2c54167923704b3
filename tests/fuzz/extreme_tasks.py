"""Extreme task values through the whole pipeline: the sample task with one or more of its
uncertainty, friction, force and control values (and the planner's and executor's uncertainty
scale) set to an extreme -- negative, zero, 1e-300, just inside and just outside its range, 1e308 --
then task-check, cspace-build, graph-build, plan-synth, cmd-gen, execute, render and motion-eval on
it. Every stage either refuses (a documented exit code, nothing on stdout, no output file) or
finishes within the time limit; none crashes or stops at an internal error.

The ranges are restated here from docs/TASKS.md ("The range a task must lie in") and computed on the
task independently of fmp's code: a value inside its range must be accepted by task-check and one
outside refused (exit 2), so the test also checks the ranges themselves.
"""
import math
import re

# The limits of docs/TASKS.md's table (io/task_ranges.h), restated.
MAX_ROTATION_DEG = 90.0
MAX_GOAL_TOLERANCE_DEG = 180.0
MAX_FRICTION = 10.0
MIN_FORCE_N, MAX_FORCE_N = 1e-3, 1e4
MIN_DAMPING, MAX_DAMPING = 1e-3, 1e3
MIN_PERIOD_S, MAX_PERIOD_S = 1e-5, 10.0
MAX_SPEED_MM_S = 1e4
MAX_PERIODS_ACROSS = 1e6
MAX_STIFFNESS = 1e7
MAX_RHO = 1e6
DEFAULT_SPEED, DEFAULT_PERIOD = 5.0, 0.032
# Values are put this far (relative) inside or outside a limit: far above the rounding in which this
# computation of the task's size may differ from fmp's.
MARGIN = 1e-6


def task_size(task):
    """The task's size, mm: the diagonal of the bounding box of its workspace box and static
    objects, plus the diameter of the manipulated object about its reference point (no workspace
    frame: the samples have none)."""
    xs = [task.workspace.x.min, task.workspace.x.max]
    ys = [task.workspace.y.min, task.workspace.y.max]
    for s in task.static_objects:
        xs += [v.x for v in s.vertices]
        ys += [v.y for v in s.vertices]
    reach = max(math.sqrt(v.x * v.x + v.y * v.y) for v in task.manipulated_object.vertices)
    return math.sqrt((max(xs) - min(xs)) ** 2 + (max(ys) - min(ys)) ** 2) + 2 * reach


class Field:
    """A task value: where it is in the text form (block, field) and its range as a predicate."""

    def __init__(self, block, name, lo, hi, zero_ok=True, lo_open=False):
        self.block, self.name, self.lo, self.hi, self.zero_ok, self.lo_open = block, name, lo, hi, zero_ok, lo_open

    def valid(self, v):
        if v == 0 and self.zero_ok:
            return True
        if v < self.lo or (self.lo_open and v == self.lo):
            return False
        return v <= self.hi

    def values(self):
        out = [-1.0, 0.0, 1e-300, 1e308]
        if self.lo > 0:
            out += [self.lo * (1 + MARGIN), self.lo * (1 - MARGIN)]
        if math.isfinite(self.hi):
            out += [self.hi * (1 - MARGIN), self.hi * (1 + MARGIN)]
        return out


def fields_of(task):
    d = task_size(task)
    u = "uncertainty"
    c = "control"
    phir = "eps_phir_deg" if task.uncertainty.WhichOneof("robot_orientation") != "eps_phir_rad" else "eps_phir_rad"
    rot = MAX_ROTATION_DEG if phir.endswith("deg") else math.radians(MAX_ROTATION_DEG)
    return [
        Field(u, "eps_pr_mm", 0, d), Field(u, phir, 0, rot), Field(u, "eps_s_mm", 0, d), Field(u, "eps_m_mm", 0, d),
        Field(u, "eps_f_n", 0, MAX_FORCE_N), Field(u, "eps_tau_nmm", 0, MAX_FORCE_N * d),
        Field(u + ".friction", "mu", 0, MAX_FRICTION),
        Field(u + ".placement", "theta_s_deg", 0, MAX_ROTATION_DEG), Field(u + ".placement", "theta_m_deg", 0, MAX_ROTATION_DEG),
        Field(u + ".placement", "sigma_s_mm", 0, d), Field(u + ".placement", "sigma_m_mm", 0, d),
        Field(c, "desired_force_n", MIN_FORCE_N, MAX_FORCE_N), Field(c, "max_force_n", MIN_FORCE_N, MAX_FORCE_N),
        Field(c, "nominal_speed_mm_s", 0, MAX_SPEED_MM_S), Field(c, "control_period_s", MIN_PERIOD_S, MAX_PERIOD_S),
        Field(c, "environment_stiffness_n_mm", 0, MAX_STIFFNESS), Field(c, "goal_tolerance_mm", 0, d),
        Field(c, "goal_tolerance_deg", 0, MAX_GOAL_TOLERANCE_DEG),
        Field(c, "damping", MIN_DAMPING, MAX_DAMPING, zero_ok=False),
        Field("", "rho_mm_per_rad", 0, MAX_RHO, zero_ok=False, lo_open=True),
    ]


def set_value(text, block, name, value):
    """The task text with `name: value` in `block` (dotted: nested blocks; "" the top level), the
    first such line replaced or the field (and its blocks) inserted."""
    literal = repr(float(value)) if not isinstance(value, str) else value
    if name == "damping":  # a list: its second entry (b_y) set
        literal = "[1, %s, 1]" % literal
        if re.search(r"\bdamping: \[[^\]]*\]", text):
            return re.sub(r"\bdamping: \[[^\]]*\]", "damping: %s" % literal, text, count=1)
        return set_value(text, block, "damping_", literal).replace("damping_: ", "damping: ")
    if not block:
        if re.search(r"^%s: " % name, text, re.M):
            return re.sub(r"^%s: .*$" % name, "%s: %s" % (name, literal), text, count=1, flags=re.M)
        return re.sub(r"^initial \{", "%s: %s\ninitial {" % (name, literal), text, count=1, flags=re.M)
    parts = block.split(".")
    m = re.search(r"^%s \{" % parts[0], text, re.M)
    if not m:  # the block added at the end
        return set_value(text.rstrip("\n") + "\n%s {\n}\n" % parts[0], block, name, value)
    start = m.end()
    depth, i = 1, start
    while depth and i < len(text):
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        i += 1
    body = text[start:i - 1]
    if len(parts) > 1:
        inner = re.search(r"\b%s \{" % parts[1], body)
        if not inner:
            body = body + "\n  %s { %s: %s }\n" % (parts[1], name, literal)
            return text[:start] + body + text[i - 1:]
        j = inner.end()
        k = body.index("}", j)
        seg = body[j:k]
        seg = re.sub(r"\b%s: [^\s}]+" % name, "%s: %s" % (name, literal), seg, count=1) \
            if re.search(r"\b%s: " % name, seg) else seg + " %s: %s " % (name, literal)
        return text[:start] + body[:j] + seg + body[k:] + text[i - 1:]
    if re.search(r"\b%s: " % name, body):
        body = re.sub(r"\b%s: [^\s}]+" % name, "%s: %s" % (name, literal), body, count=1)
    else:
        body = "\n  %s: %s" % (name, literal) + body
    return text[:start] + body + text[i - 1:]


def speed_period_valid(task, values):
    """The control period and speed of the variant: a motion across the task takes at most
    MAX_PERIODS_ACROSS periods."""
    v = values.get("nominal_speed_mm_s", task.control.nominal_speed_mm_s) or DEFAULT_SPEED
    t = values.get("control_period_s", task.control.control_period_s) or DEFAULT_PERIOD
    if v <= 0 or t <= 0:
        return True  # refused by its own range
    return task_size(task) / (v * t) <= MAX_PERIODS_ACROSS


def max_scale(task):
    """The largest uncertainty scale the ranges allow: every scaled bound within its limit."""
    d = task_size(task)
    u = task.uncertainty
    phir_deg = u.eps_phir_deg if u.WhichOneof("robot_orientation") == "eps_phir_deg" else math.degrees(u.eps_phir_rad)
    bounds = [(u.eps_pr_mm, d), (phir_deg, MAX_ROTATION_DEG), (u.eps_s_mm, d), (u.eps_m_mm, d),
              (u.eps_f_n, MAX_FORCE_N), (u.eps_tau_nmm, MAX_FORCE_N * d)]
    f = u.friction
    if f.HasField("mu_min"):
        mid, half = 0.5 * (f.mu_min + f.mu_max), 0.5 * (f.mu_max - f.mu_min)
        if half > 0:
            bounds.append((half, MAX_FRICTION - mid))
    return min(hi / v for v, hi in bounds if v > 0)


class Variants:
    """Seeded extreme variants of the sample: every field at every extreme value alone, the scales
    at their limit, then random combinations of two to four fields."""

    def __init__(self, text, task, rng):
        self.text, self.task, self.rng = text, task, rng
        self.fields = fields_of(task)

    def _variant(self, choices, label):
        text, values, valid = self.text, {}, True
        for f, v in choices:
            text = set_value(text, f.block, f.name, v)
            values[f.name] = v
            valid = valid and f.valid(v)
        valid = valid and speed_period_valid(self.task, values)
        return label, text, valid, []

    def systematic(self):
        for f in self.fields:
            for v in f.values():
                yield self._variant([(f, v)], "%s=%r" % (f.name, v))
        k = max_scale(self.task)
        for factor, valid in ((1 - MARGIN, True), (1 + MARGIN, False)):
            yield "scale=%r" % (k * factor), self.text, True, [("--uncertainty-scale", repr(k * factor), valid)]

    def random(self):
        n = self.rng.randint(2, 4)
        chosen = self.rng.sample(self.fields, n)
        choices = [(f, self.rng.choice(f.values())) for f in chosen]
        return self._variant(choices, "+".join("%s=%r" % (f.name, v) for f, v in choices))
