#!/usr/bin/env python3
"""How cspace-build's time and peak memory grow with the number of static objects and with the
number of static vertices the part can touch, and where its work budgets refuse.

    bench/cspace_scaling.py --bin BIN_DIR [--timeout T] [--squares K,K,...] [--circle N,N,...]
                            [--budget-args "ARGS"] [--out FILE]

Families (bench/scaling_tasks.py; the 20 x 40 mm peg, phi in [-30, 30] deg):
  squares K   K unit squares in a row under the peg (K static objects, 4K vertices);
  circle N    one convex N-gon of radius 30 mm (1 static object, N vertices, all touchable).
For each task the two numbers the budgets compare are printed first (slab work: parallel
orientations x contacts; triple bound: pairs of box-neighbours per contact over the chunks), read
from cspace-build's own refusals with a budget of 1. Each task is then built once (cspace-build is single-threaded; one process at a time) under
/usr/bin/time -v (Debian package `time`): wall time and peak resident memory. -v gives the counts
of the candidate stage. A run over --timeout seconds (default 300) is killed and shown as such.
The default budgets (--max-triples, --max-slab-work, --max-prisms) apply unless --budget-args
overrides them (e.g. "--max-triples 0 --max-slab-work 0" for none). Prints a Markdown table;
Python standard library only.
"""
import argparse
import os
import platform
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))


def budget_measures(bin_dir, task):
    """The two numbers the budgets compare, read from cspace-build's refusals with a budget of 1
    (both are known before any slab is built, in milliseconds)."""
    out = {}
    for args, key, pat in ((["--max-slab-work", "1", "--max-triples", "0"], "slab_work", r"slab work (\d+)"),
                           (["--max-slab-work", "0", "--max-triples", "1"], "triple_bound", r"up to (\d+) contact triples")):
        r = subprocess.run([os.path.join(bin_dir, "cspace-build"), task, "-o", task + ".probe"] + args,
                           capture_output=True, text=True)
        m = re.search(pat, r.stderr)
        out[key] = int(m.group(1)) if m else None
    return out


def build(bin_dir, task, timeout, extra):
    out = task + ".cs"
    cmd = ["/usr/bin/time", "-v", os.path.join(bin_dir, "cspace-build"), "-v", task, "-o", out] + extra
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"result": "timeout after %d s" % timeout}
    err = r.stderr
    row = {}
    m = re.search(r"Elapsed \(wall clock\) time.*: (?:(\d+):)?(\d+):([\d.]+)", err)
    if m:
        row["wall"] = int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
    m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", err)
    if m:
        row["rss"] = int(m.group(1)) / 1024.0
    m = re.search(r"(\d+) candidate orientations \((\d+) parallel pairs, (\d+) triples tested", err)
    if m:
        row["cands"], row["triples"] = int(m.group(1)), int(m.group(3))
    m = re.search(r"cspace-build: (\d+) slabs, (\d+) prisms", err)
    if m:
        row["slabs"], row["prisms"] = int(m.group(1)), int(m.group(2))
    if r.returncode == 0:
        row["result"] = "built"
    else:
        m = re.search(r"cspace-build: error: [^:]*: (.*)", err)
        msg = m.group(1) if m else err.strip().splitlines()[-1]
        opt = re.search(r"raise (--[a-z-]+)", msg)
        row["result"] = "refused (exit %d, %s)" % (r.returncode, opt.group(1)) if opt else "exit %d: %s" % (r.returncode, msg)
    if os.path.exists(out):
        os.remove(out)
    return row


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.machine()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", required=True)
    ap.add_argument("--timeout", type=int, default=300)
    ap.add_argument("--squares", default="1,2,5,10,20,50")
    ap.add_argument("--circle", default="8,32,128,512,1000,2000,5000")
    ap.add_argument("--budget-args", default="")
    ap.add_argument("--out")
    a = ap.parse_args()
    if not os.access("/usr/bin/time", os.X_OK):
        sys.exit("cspace_scaling.py: error: /usr/bin/time not found (Debian package time)")
    extra = a.budget_args.split()
    lines = ["Machine: %s, %d cores; cspace-build %s; timeout %d s." %
             (cpu_model(), os.cpu_count() or 0, " ".join(extra) or "default budgets", a.timeout), ""]
    lines.append("| family | static objects | touchable static vertices | slab work | triple bound | candidate orientations | triples tested | slabs | prisms | wall s | peak RSS MiB | result |")
    lines.append("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    with tempfile.TemporaryDirectory() as work:
        for family, sizes in (("squares", a.squares), ("circle", a.circle)):
            for n in [int(s) for s in sizes.split(",") if s]:
                task = os.path.join(work, "%s-%d.txtpb" % (family, n))
                subprocess.run([sys.executable, os.path.join(HERE, "scaling_tasks.py"), family, str(n), task], check=True)
                row = build(a.bin, task, a.timeout, extra)
                row.update({k: v for k, v in budget_measures(a.bin, task).items() if v is not None})
                objects, vertices = (n, 4 * n) if family == "squares" else (1, n)
                g = lambda k, f="%d": (f % row[k]) if k in row else "-"
                lines.append("| %s | %d | %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |" %
                             (family, objects, vertices, g("slab_work"), g("triple_bound"), g("cands"),
                              g("triples"), g("slabs"), g("prisms"),
                              g("wall", "%.2f"), g("rss", "%.0f"), row["result"]))
                print(lines[-1], file=sys.stderr)
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
