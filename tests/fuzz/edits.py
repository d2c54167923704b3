"""Resealed hand edits of every artefact kind (cspace, graph, plan, commands, trace, and the task in
binary form): one integer or number field of the text form set to another value, or one field line
deleted, then resealed with `fmp-pb reseal` so that the digest is valid. What a reader must do with
one: refuse it (a precise message, exit 2) or handle it (its meaning is the editor's) -- never crash,
hang, or stop at an internal error (exit 7).

Targeted edits: every index field and every coordinate-like number field of every kind, at its
first, middle and last occurrence in the text form, set to each value of a list (out of range,
negative, huge, and the in-range changes of meaning: the neighbouring index, a coordinate moved by a
millimetre or a rounding). Random edits: a random field, occurrence and value, or a deleted line.
"""
import os
import re
import subprocess

# Integer fields of the text forms that are indices, counts or references, per kind.
INDEX_FIELDS = {
    "task": [],
    "cspace": ["contact_a", "contact_b", "slab", "prisms", "items", "cedges", "side_items", "side_bounds",
               "contact", "prism", "a", "b", "static_object", "static_vertex", "static_edge",
               "manipulated_vertex", "manipulated_edge", "contacts", "free_components"],
    "graph": ["from", "to", "cell", "cells", "cedge", "flat_item", "flat_contacts"],
    "plan": ["cell", "graph_arc", "contact_a", "contact_b", "first_arc", "last_arc", "cf_nodes", "patch",
             "initial_cell", "goal_cell", "entry_item", "exit_item", "cspace_prisms", "cspace_items",
             "cspace_cedges", "flat_contacts", "path_graph_arcs", "removed_graph_arcs"],
    "commands": ["plan_arc", "contact_a", "contact_b", "contact"],
    "trace": ["trial", "motion", "plan_arc", "periods", "motions", "estimates"],
}
# Number (double) fields: coordinates, cell points, angles, and the values a stage divides or
# multiplies by.
NUMBER_FIELDS = {
    "task": ["x", "y", "phi_deg", "min_deg", "max_deg", "min", "max", "eps_s_mm", "eps_pr_mm", "mu",
             "nominal_speed_mm_s", "control_period_s", "desired_force_n"],
    "cspace": ["phi_begin", "phi_end", "phi", "x", "y", "phi_min", "phi_max", "rho_mm_per_rad"],
    "graph": ["x", "y", "phi", "alpha", "beta", "cost", "rho_mm_per_rad"],
    "plan": ["x", "y", "phi_rad", "alpha", "beta", "phi", "cost", "rho_mm_per_rad", "uncertainty_scale"],
    "commands": ["x", "y", "phi_rad", "alpha", "beta", "phi", "speed_mm_s", "desired_force_n", "radius_mm",
                 "half_height_rad", "min_force_n", "eps_f_n", "identify_radius_mm", "control_period_s", "mu",
                 "damping", "rho_mm_per_rad", "uncertainty_scale"],
    "trace": ["t_s", "x_mm", "y_mm", "phi_rad", "fx_n", "fy_n", "tau_nmm", "real_x_mm", "real_y_mm",
              "real_phi_rad", "force_n", "time_s", "peak_force_n", "goal_error_mm", "x", "y",
              "uncertainty_scale", "goal_tolerance_mm", "max_force_n"],
}
# Absolute values, and changes of the value found (in range: a change of meaning).
INDEX_VALUES = ["-2", "-1000", "1000000", "2147483647", "0", "+1", "-1"]
NUMBER_VALUES = ["1e308", "-1e20", "1e6", "-1", "0", "0.5", "+1", "*1.001", "+1e-7"]


def _value(old, spec, integer):
    """The edited value: spec itself, or old changed by it (+d: added, *f: multiplied)."""
    if spec.startswith("+"):
        return str(int(old) + int(spec[1:])) if integer else repr(float(old) + float(spec[1:]))
    if spec.startswith("*"):
        return repr(float(old) * float(spec[1:]))
    return spec


def occurrences(text, field, integer):
    number = r"-?\d+" if integer else r"-?[0-9.]+(?:e[-+]?\d+)?|-?inf|nan"
    return list(re.finditer(r"^(\s*)%s: (%s)$" % (re.escape(field), number), text, re.M))


def apply(text, match, field, new):
    if new is None:  # the line deleted
        return text[: match.start()] + text[match.end() + 1:]
    return text[: match.start()] + "%s%s: %s" % (match.group(1), field, new) + text[match.end():]


class EditCorpus:
    """Resealed edits of the text forms in `texts` (kind -> text)."""

    def __init__(self, texts, rng):
        self.texts = texts
        self.rng = rng
        self.matches = {}

    def _occurrences(self, kind, field, integer):
        key = (kind, field, integer)
        if key not in self.matches:
            self.matches[key] = occurrences(self.texts[kind], field, integer)
        return self.matches[key]

    def _edited(self, kind, field, integer, which, spec):
        """(label, text) of one edit, or None when the field has no such occurrence."""
        text = self.texts[kind]
        matches = self._occurrences(kind, field, integer)
        if not matches:
            return None
        index = {"first": 0, "middle": len(matches) // 2, "last": len(matches) - 1}.get(which, which)
        m = matches[index]
        if spec == "delete":
            return "delete-%s@%s" % (field, which), apply(text, m, field, None)
        try:
            new = _value(m.group(2), spec, integer)
        except ValueError:
            return None
        return "edit-%s@%s=%s" % (field, which, spec), apply(text, m, field, new)

    def targeted(self):
        """Every (kind, field, first/middle/last, value) edit, in a fixed order."""
        for kind in sorted(self.texts):
            for integer, fields, values in ((True, INDEX_FIELDS[kind], INDEX_VALUES),
                                            (False, NUMBER_FIELDS[kind], NUMBER_VALUES)):
                for field in fields:
                    for which in ("first", "middle", "last"):
                        for spec in values + ["delete"]:
                            e = self._edited(kind, field, integer, which, spec)
                            if e is not None:
                                yield kind, e[0], e[1]

    def random(self):
        """One random edit: a random kind, field, occurrence and value (or a deleted line)."""
        while True:
            kind = self.rng.choice(sorted(self.texts))
            integer = self.rng.random() < 0.5 and bool(INDEX_FIELDS[kind])
            field = self.rng.choice(INDEX_FIELDS[kind] if integer else NUMBER_FIELDS[kind])
            matches = self._occurrences(kind, field, integer)
            if not matches:
                continue
            which = self.rng.randrange(len(matches))
            r = self.rng.random()
            if r < 0.15:
                spec = "delete"
            elif r < 0.3:
                spec = "+%d" % self.rng.randint(1, 5) if integer else "+%g" % self.rng.uniform(-5, 5)
            else:
                spec = self.rng.choice(INDEX_VALUES if integer else NUMBER_VALUES)
            e = self._edited(kind, field, integer, which, spec)
            if e is not None:
                return kind, "random-" + e[0], e[1]


def reseal(bin_dir, path):
    """Reseals the edited text at path in place; False when fmp-pb refuses to (the text does not
    parse: a value out of its field's type, a line of a message's syntax deleted)."""
    r = subprocess.run([os.path.join(bin_dir, "fmp-pb"), "reseal", path], cwd=os.path.dirname(path),
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30)
    return r.returncode == 0
