"""What the task generators share: the text of an fmp.v1.Task (proto/task.proto) piece by piece, on
a coordinate grid exact in binary and in text, and the loop that draws, checks and writes tasks.

Imported by tests/cspace/gen_tasks.py, tests/guarantee/gen_assembly.py and bench/cspace_families.py
by a path relative to their own file (this folder). Python standard library only.
"""

import os
import sys

GRID = 1.0 / 16.0  # mm: coordinates are multiples of it, exact in binary and in the text file

# The first lines after a generated task's own comment: the schema, for readers and editors.
SCHEMA_LINES = ["# proto-file: proto/task.proto", "# proto-message: fmp.v1.Task"]


def snap(v):
    """Rounds to the coordinate grid (exact in binary)."""
    return round(v / GRID) * GRID


def fmt(v):
    """Shortest text that reads back as the same double."""
    if v == int(v) and abs(v) < 1e15:
        return str(int(v))
    return repr(v)


def polygon_text(field, name, pts):
    """A polygon message (static_objects or manipulated_object) with its vertices, one a line."""
    lines = [f"{field} {{", f'  name: "{name}"']
    lines += [f"  vertices {{ x: {fmt(x)} y: {fmt(y)} }}" for x, y in pts]
    lines.append("}")
    return "\n".join(lines)


def workspace_lines(x_range, y_range, phi_deg):
    """The workspace block: x and y ranges (mm), phi (min_deg, max_deg) or None for the full circle."""
    lines = ["workspace {",
             f"  x {{ min: {fmt(x_range[0])} max: {fmt(x_range[1])} }}",
             f"  y {{ min: {fmt(y_range[0])} max: {fmt(y_range[1])} }}"]
    if phi_deg is None:
        lines.append("  phi { full_circle: true }")
    else:
        lines.append(f"  phi {{ min_deg: {fmt(phi_deg[0])} max_deg: {fmt(phi_deg[1])} }}")
    lines.append("}")
    return lines


def configuration_line(field, c):
    """An initial or goal configuration (x mm, y mm, phi deg) on one line."""
    return f"{field} {{ x: {fmt(c[0])} y: {fmt(c[1])} phi_deg: {fmt(c[2])} }}"


def uncertainty_lines(eps_pr_mm, eps_phir_deg, eps_s_mm, eps_m_mm, friction, eps_f_n=0.5, eps_tau_nmm=10,
                      placement=None):
    """The uncertainty block; friction: its fields in order, e.g. {"mu": 0.25} or {"mu_min": .., "mu_max": ..};
    placement: None for the per-vertex declaration, or the placement model's fields in order, e.g.
    {"theta_s_deg": 1, "theta_m_deg": 0.5, "sigma_s_mm": 0.05, "sigma_m_mm": 0.02}."""
    lines = ["uncertainty {",
             f"  eps_pr_mm: {fmt(eps_pr_mm)}",
             f"  eps_phir_deg: {fmt(eps_phir_deg)}",
             f"  eps_s_mm: {fmt(eps_s_mm)}",
             f"  eps_m_mm: {fmt(eps_m_mm)}",
             "  friction { " + " ".join(f"{k}: {fmt(v)}" for k, v in friction.items()) + " }",
             f"  eps_f_n: {fmt(eps_f_n)}",
             f"  eps_tau_nmm: {fmt(eps_tau_nmm)}"]
    if placement is not None:
        lines.append("  placement { " + " ".join(f"{k}: {fmt(v)}" for k, v in placement.items()) + " }")
    return lines + ["}"]


def add_generator_arguments(ap, bin_help):
    """The options every task generator takes: --count, --seed, --out, --bin, --quiet."""
    ap.add_argument("--count", type=int, required=True, help="number of tasks")
    ap.add_argument("--seed", type=int, required=True, help="random seed")
    ap.add_argument("--out", required=True, help="output directory (created)")
    ap.add_argument("--bin", required=True, help=bin_help)
    ap.add_argument("--quiet", action="store_true", help="print nothing but errors")


def require_tools(prog, bin_dir, tools):
    """Exits with an error unless every tool is an executable in bin_dir."""
    for tool in tools:
        if not os.access(os.path.join(bin_dir, tool), os.X_OK):
            sys.exit(f"{prog}: error: {bin_dir}: no executable {tool}")


ATTEMPTS = 100  # candidates drawn for one task before the generator gives up


def write_tasks(prog, opts, attempt):
    """Writes opts.count tasks into opts.out as task-000.txtpb, ...: attempt(index, tmp) writes a
    candidate for task index to the file tmp and returns None to keep it, or why it is rejected (a
    note on stderr unless opts.quiet); ATTEMPTS rejections in a row are an error."""
    if opts.count < 0:
        sys.exit(f"{prog}: error: --count must be >= 0")
    os.makedirs(opts.out, exist_ok=True)
    for index in range(opts.count):
        path = os.path.join(opts.out, f"task-{index:03d}.txtpb")
        tmp = path + ".tmp"
        for n in range(ATTEMPTS):
            why = attempt(index, tmp)
            if why is None:
                os.replace(tmp, path)
                break
            if not opts.quiet:
                print(f"{prog}: note: task {index} attempt {n}: {why}", file=sys.stderr)
        else:
            sys.exit(f"{prog}: error: task {index}: no valid task in {ATTEMPTS} attempts")
    if not opts.quiet:
        print(f"{prog}: wrote {opts.count} tasks to {opts.out} (seed {opts.seed})", file=sys.stderr)
