#!/usr/bin/env python3
"""Fuzz test of every artefact reader: a seeded corpus of damaged and hand-edited
artefacts through every tool that reads each kind.

The corpus is made from one sample's artefacts (task converted to binary, cspace, graph, plan, in
binary, text and JSON):
  - truncations at every power of two and at random offsets,
  - single-byte flips (random offset, random xor mask),
  - wrong kinds (an intact artefact of another kind),
  - hand edits of the text form that break an index or a count, resealed with `fmp-pb reseal` so
    that their digest is valid (the structural validators must refuse them).

Each case runs one reader and asserts:
  - no signal and no sanitizer report (AddressSanitizer / UBSan "runtime error:" on stderr),
  - an exit code in the documented set for a damaged input (0, 2, 3, 4, 5, 6, 8; 7 is an internal
    error and fails the case; for a resealed hand edit whose indices are all in range but whose
    meaning changed, e.g. a C-edge naming another contact, exit 7 from a stage's own invariant
    check is counted apart: no structural validator can tell such an edit from the original),
  - on error: stdout empty and no output file left (not even OUT.tmp.PID),
  - an accepted damaged input (exit 0, or 6 from plan-synth) is byte-identical to the original in
    its payload, checked independently with Python's protobuf (pure-Python implementation): the
    message without its header, deterministically serialized. Hand edits are meant (resealed):
    an accepted one is counted, not a failure, but a reader must not crash on it.

  fuzz.py --bin DIR [--sample TASK] --cases N --seed S --jobs J --work DIR

Prints the figures; exits 1 if any case failed. `make fuzz` runs >= 20,000 cases; ctest a few
hundred (tests/CMakeLists.txt).
"""
import argparse
import collections
import concurrent.futures
import os
import random
import re
import resource
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.dirname(os.path.dirname(HERE))

# Damaged input: the exit codes a reader may give (README "Exit codes"): ok, invalid data, i/o
# error, wrong kind, lineage mismatch, no plan (plan-synth), damaged artefact.
ALLOWED = {0, 2, 3, 4, 5, 6, 8}
ACCEPTED = {0, 6}
# Seconds and address space (MiB) a reader may take on one case; a reader that needs more on a
# damaged input fails the case (normal cases take well under a second and 100 MiB). The memory
# limit is off under the sanitizers (their shadow memory needs the address space).
TIMEOUT_S = 10
MEMORY_LIMIT_MIB = 1024

# The readers of each kind: argv templates run in the case directory, where `in` is the input
# under test and task.txtpb, cs.pb, g.pb the intact upstream artefacts; `out` the output file.
READERS = {
    "task": [
        ["task-check", "in"],
        ["cspace-build", "in", "-o", "out", "--quiet"],
        # dump does not validate a task (it shows an incomplete one); convert reads it as the stages do.
        ["fmp-pb", "convert", "--kind", "task", "in", "--to", "text", "-o", "out"],
    ],
    "cspace": [
        ["graph-build", "in", "-o", "out", "--quiet"],
        ["plan-synth", "task.txtpb", "in", "g.pb", "-o", "out", "--quiet"],
        ["render", "slice", "in", "--phi-deg", "0", "-o", "out"],
        ["render", "slices", "in", "--count", "3", "-o", "out"],
        ["render", "graph", "in", "g.pb", "--phi-deg", "0", "-o", "out"],
        ["cspace-query", "sample", "in", "--per-cell", "2", "--seed", "1"],
        ["cspace-query", "locate", "in"],
        ["fmp-pb", "dump", "--kind", "cspace", "in"],
    ],
    "graph": [
        ["plan-synth", "task.txtpb", "cs.pb", "in", "-o", "out", "--quiet"],
        ["render", "graph", "cs.pb", "in", "--phi-deg", "0", "-o", "out"],
        ["fmp-pb", "dump", "--kind", "graph", "in"],
    ],
    "plan": [
        ["cspace-query", "path", "in", "--step", "1"],
        ["render", "plan", "in", "-o", "out"],
        ["fmp-pb", "dump", "--kind", "plan", "in"],
    ],
}
# Configurations for `cspace-query locate` (stdin).
LOCATE_INPUT = b"0 20 0\n25 40 0\n0 -9 0.1\n"
KIND_ENUM = {"task": 1, "cspace": 2, "graph": 3, "plan": 4}
# Integer fields of the text forms that are indices or counted entries, per kind (the hand
# edits break one of them).
INDEX_FIELDS = {
    "task": [],
    "cspace": ["contact_a", "contact_b", "slab", "prisms", "items", "cedges", "side_items", "side_bounds",
               "contact", "prism", "a", "b", "static_object", "static_vertex", "static_edge",
               "manipulated_vertex", "manipulated_edge"],
    "graph": ["from", "to", "cell", "cells", "cedge"],
    "plan": ["cell", "graph_arc", "contact_a", "contact_b", "first_arc", "last_arc", "cf_nodes"],
}
BROKEN_VALUES = [-2, -1000, 1000000, 2147483647]
SANITIZER = re.compile(rb"ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer")


def run(argv, cwd, stdin=b"", env=None, memory_mib=0):
    def limit():
        if memory_mib > 0:
            resource.setrlimit(resource.RLIMIT_AS, (memory_mib << 20, memory_mib << 20))
    return subprocess.run(argv, cwd=cwd, input=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          timeout=TIMEOUT_S, env=env, preexec_fn=limit)


class Payloads:
    """The payload of an artefact (its message without header, deterministically serialized), read
    with Python's protobuf: independent of fmp's own digest and validation code."""

    def __init__(self, work):
        os.environ["PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION"] = "python"
        try:
            import google.protobuf  # noqa: F401
        except ImportError:
            sys.path.append("/usr/lib/python3/dist-packages")  # Debian's python3-protobuf
        out = os.path.join(work, "pb")
        os.makedirs(out, exist_ok=True)
        protos = sorted(f for f in os.listdir(os.path.join(TOP, "proto")) if f.endswith(".proto"))
        subprocess.run(["protoc", "-I", os.path.join(TOP, "proto"), "--python_out", out] + protos, check=True)
        sys.path.insert(0, out)
        import cspace_pb2
        import graph_pb2
        import plan_pb2
        import task_pb2
        from google.protobuf import json_format, text_format
        self.types = {"task": task_pb2.Task, "cspace": cspace_pb2.CSpace, "graph": graph_pb2.Graph,
                      "plan": plan_pb2.Plan}
        self.text_format, self.json_format = text_format, json_format

    def of(self, kind, data):
        """The payload bytes, or None if Python's protobuf cannot read data as the kind. The
        header is left out before parsing (binary: field 1 skipped as bytes), so that a damaged
        header string (invalid UTF-8, which Python refuses and C++ accepts) does not count."""
        msg = self.types[kind]()
        try:
            stripped = data.lstrip()
            body = self._without_header(data)
            if body is not None:
                msg.ParseFromString(body)
            elif stripped[:1] == b"{":
                self.json_format.Parse(data.decode("utf-8"), msg)
            else:
                self.text_format.Parse(data.decode("utf-8"), msg)
        except Exception:  # noqa: BLE001 - any failure to read means "not the payload"
            return None
        msg.ClearField("header")
        return msg.SerializeToString(deterministic=True)

    @staticmethod
    def _without_header(data):
        """A binary artefact without its leading header field (tag 0x0a, varint length, bytes), or
        None if data does not open with one (or is text: its length would run past the end)."""
        if data[:1] != b"\x0a":
            return None
        length, shift, i = 0, 0, 1
        while i < len(data) and shift < 35:
            b = data[i]
            length |= (b & 0x7F) << shift
            shift += 7
            i += 1
            if b < 0x80:
                end = i + length
                return data[end:] if end <= len(data) else None
        return None


def make_originals(bin_dir, sample, work):
    """The sample's artefacts: task.txtpb (as written), task.pb, cs.pb, g.pb, p.pb, and the text and
    JSON forms of each artefact (named <kind>.<format>)."""
    base = os.path.join(work, "originals")
    shutil.rmtree(base, ignore_errors=True)
    os.makedirs(base)
    b = lambda tool: os.path.join(bin_dir, tool)  # noqa: E731
    shutil.copy(sample, os.path.join(base, "task.txtpb"))
    steps = [
        [b("fmp-pb"), "convert", "task.txtpb", "--to", "binary", "-o", "task.pb"],
        [b("cspace-build"), "task.txtpb", "-o", "cs.pb", "--quiet"],
        [b("graph-build"), "cs.pb", "-o", "g.pb", "--quiet"],
        [b("plan-synth"), "task.txtpb", "cs.pb", "g.pb", "-o", "p.pb", "--quiet"],
    ]
    for argv in steps:
        r = run(argv, base)
        if r.returncode not in (0, 6):
            sys.exit("fuzz.py: error: %s failed (%d): %s" % (" ".join(argv), r.returncode, r.stderr.decode()))
    files = {"task": "task.pb", "cspace": "cs.pb", "graph": "g.pb", "plan": "p.pb"}
    originals = {}
    for kind, name in files.items():
        originals[(kind, "binary")] = open(os.path.join(base, name), "rb").read()
        for fmt in ("text", "json"):
            r = run([b("fmp-pb"), "convert", name, "--to", fmt, "-o", "-"], base)
            if r.returncode != 0:
                sys.exit("fuzz.py: error: convert %s to %s: %s" % (name, fmt, r.stderr.decode()))
            originals[(kind, fmt)] = r.stdout
    return base, originals


class Corpus:
    """Seeded cases: (label, kind, format of the original, input bytes, reader argv, edited?)."""

    def __init__(self, originals, seed, bin_dir, work):
        self.originals = originals
        self.rng = random.Random(seed)
        self.bin_dir = bin_dir
        self.scratch = os.path.join(work, "reseal")
        os.makedirs(self.scratch, exist_ok=True)

    def systematic(self):
        """Truncations at every power of two of every original, and every wrong kind."""
        for (kind, fmt), data in sorted(self.originals.items()):
            n = 1
            while n < len(data):
                yield ("truncate-%d" % n, kind, fmt, data[:n], False)
                n *= 2
        for (kind, fmt), data in sorted(self.originals.items()):
            if fmt != "binary":
                continue
            for other in READERS:
                if other != kind:
                    yield ("wrong-kind-%s" % kind, other, fmt, data, False)

    def random_case(self):
        kind, fmt = self.rng.choice(sorted(self.originals))
        data = self.originals[(kind, fmt)]
        op = self.rng.choice(["flip", "flip", "flip", "truncate", "edit"])
        if op == "truncate":
            n = self.rng.randrange(len(data))
            return ("truncate-%d" % n, kind, fmt, data[:n], False)
        if op == "edit" and INDEX_FIELDS[kind]:
            edited = self.edit(kind)
            if edited is not None:
                return edited
        i = self.rng.randrange(len(data))
        mask = self.rng.randrange(1, 256)
        flipped = bytearray(data)
        flipped[i] ^= mask
        return ("flip-%d^%d" % (i, mask), kind, fmt, bytes(flipped), False)

    def edit(self, kind):
        """The text form with one index field broken (or one entry of a counted field deleted),
        resealed with fmp-pb reseal."""
        text = self.originals[(kind, "text")].decode()
        field = self.rng.choice(INDEX_FIELDS[kind])
        matches = list(re.finditer(r"^(\s*)%s: (-?\d+)$" % re.escape(field), text, re.M))
        if not matches:
            return None
        m = self.rng.choice(matches)
        if self.rng.random() < 0.25:
            edited, label = text[: m.start()] + text[m.end() + 1:], "delete-%s@%d" % (field, m.start())
        else:
            value = self.rng.choice(BROKEN_VALUES)
            edited = text[: m.start()] + "%s%s: %d" % (m.group(1), field, value) + text[m.end():]
            label = "edit-%s@%d=%d" % (field, m.start(), value)
        path = os.path.join(self.scratch, "edited.txtpb")
        with open(path, "w") as f:
            f.write(edited)
        r = run([os.path.join(self.bin_dir, "fmp-pb"), "reseal", path], self.scratch)
        if r.returncode != 0:
            return None  # refused already by reseal (e.g. not a field of that message)
        return (label, kind, "text", open(path, "rb").read(), True)


def run_case(case, bin_dir, originals_dir, work, index, baseline_payload, payloads, sanitizer_env, memory_mib):
    label, kind, fmt, data, edited, argv = case
    d = os.path.join(work, "cases", "%06d" % index)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for name in ("task.txtpb", "cs.pb", "g.pb"):
        os.symlink(os.path.join(originals_dir, name), os.path.join(d, name))
    with open(os.path.join(d, "in"), "wb") as f:
        f.write(data)
    full = [os.path.join(bin_dir, argv[0])] + argv[1:]
    stdin = LOCATE_INPUT if argv[:2] == ["cspace-query", "locate"] else b""
    try:
        r = run(full, d, stdin, sanitizer_env, memory_mib)
    except subprocess.TimeoutExpired:
        shutil.rmtree(d, ignore_errors=True)
        return label, kind, fmt, argv, "unbounded-on-edit" if edited else "timeout", None
    problems = []
    if r.returncode < 0:
        problems.append("signal %d" % -r.returncode)
    if SANITIZER.search(r.stderr):
        problems.append("sanitizer report")
    # A resealed edit whose indices are all in range can still change the meaning (a C-edge naming
    # another contact): a stage's own invariant check (exit 7), or its memory limit (bad_alloc,
    # exit 7), is what stops it. Counted apart: no structural validator can tell it from the
    # original.
    internal_on_edit = edited and r.returncode == 7
    if r.returncode >= 0 and r.returncode not in ALLOWED and not internal_on_edit:
        problems.append("exit %d" % r.returncode)
    left = sorted(set(os.listdir(d)) - {"task.txtpb", "cs.pb", "g.pb", "in"})
    accepted = r.returncode in ACCEPTED and not (r.returncode == 6 and argv[0] != "plan-synth")
    if not accepted:
        if r.stdout:
            problems.append("stdout not empty on error")
        if left:
            problems.append("left %s" % " ".join(left))
    elif not edited:
        # A damaged input accepted: its payload must be the original's. Python's parsers are
        # stricter about text and JSON whitespace than protobuf's C++ ones (a form feed), so a
        # text or JSON input Python cannot read is converted to binary by fmp-pb first.
        payload = payloads.of(kind, data)
        if payload is None and fmt != "binary":
            conv = run([os.path.join(bin_dir, "fmp-pb"), "convert", "--kind", kind, "in", "--to", "binary", "-o", "-"], d)
            payload = payloads.of(kind, conv.stdout) if conv.returncode == 0 else None
        if payload != baseline_payload[kind]:
            problems.append("accepted a changed payload")
    shutil.rmtree(d, ignore_errors=True)
    outcome = "accepted" if accepted and not problems else ("fail" if problems else "refused")
    if outcome == "refused" and internal_on_edit:
        outcome = "internal-on-edit"
    return label, kind, fmt, argv, outcome, (r.returncode, problems, r.stderr.decode(errors="replace")[-400:])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--sample", default=os.path.join(TOP, "samples", "peg-in-hole", "task.txtpb"))
    ap.add_argument("--cases", type=int, required=True, help="reader runs (systematic ones first)")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--jobs", type=int, required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--memory-limit-mb", type=int, default=MEMORY_LIMIT_MIB,
                    help="address space limit of each reader run, MiB (0: none; make sanitize)")
    args = ap.parse_args()
    if "ASAN_OPTIONS" in os.environ:
        args.memory_limit_mb = 0  # under make sanitize (ctest included): ASan needs the address space
    bin_dir = os.path.abspath(args.bin)
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    started = time.time()
    originals_dir, originals = make_originals(bin_dir, os.path.abspath(args.sample), work)
    payloads = Payloads(work)
    baseline_payload = {k: payloads.of(k, originals[(k, "binary")]) for k in READERS}
    corpus = Corpus(originals, args.seed, bin_dir, work)

    # Systematic inputs first (each through every reader of its kind; in a short run a sample of
    # them), then random ones, each through one reader of its kind (round robin), up to --cases.
    cases = []
    for label, kind, fmt, data, edited in corpus.systematic():
        for argv in READERS[kind]:
            cases.append((label, kind, fmt, data, edited, argv))
    if len(cases) > args.cases // 2:
        # A short run: a seeded half of its cases from the systematic ones, the rest random.
        cases = random.Random(args.seed).sample(cases, args.cases // 2)
    turn = collections.Counter()
    while len(cases) < args.cases:
        label, kind, fmt, data, edited = corpus.random_case()
        argv = READERS[kind][turn[kind] % len(READERS[kind])]
        turn[kind] += 1
        cases.append((label, kind, fmt, data, edited, argv))

    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "detect_leaks=0:abort_on_error=0")
    env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1")
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_case, c, bin_dir, originals_dir, work, i, baseline_payload, payloads, env,
                               args.memory_limit_mb)
                   for i, c in enumerate(cases)]
        for f in futures:
            results.append(f.result())
    elapsed = time.time() - started

    by = collections.Counter()
    per_tool = collections.defaultdict(collections.Counter)
    failures = []
    edited_accepted = 0
    for (label, kind, fmt, argv, outcome, detail), case in zip(results, cases):
        by[outcome] += 1
        tool = " ".join(argv[:2]) if argv[0] in ("render", "cspace-query", "fmp-pb") else argv[0]
        per_tool["%s <- %s" % (tool, kind)][outcome] += 1
        if outcome in ("fail", "timeout"):
            failures.append((label, kind, fmt, argv, outcome, detail))
        if outcome == "accepted" and case[4]:
            edited_accepted += 1
    crashes = sum(1 for f in failures if f[5] and any(p.startswith("signal") for p in f[5][1]))
    sanitizer = sum(1 for f in failures if f[5] and "sanitizer report" in f[5][1])
    changed = sum(1 for f in failures if f[5] and "accepted a changed payload" in f[5][1])
    internal = sum(1 for f in failures if f[5] and "exit 7" in f[5][1])
    print("fuzz: %d cases (seed %d, %d jobs, sample %s) in %.1f s" %
          (len(results), args.seed, args.jobs, os.path.relpath(args.sample, TOP), elapsed))
    print("fuzz: %d refused, %d accepted (%d of them resealed hand edits with a valid structure), "
          "%d failed, %d timed out" % (by["refused"], by["accepted"], edited_accepted, by["fail"], by["timeout"]))
    print("fuzz: %d crashes, %d sanitizer reports, %d internal errors, %d accepted changed payloads" %
          (crashes, sanitizer, internal, changed))
    print("fuzz: resealed hand edits with every index in range but a changed meaning (not counted as "
          "failures): %d stopped by a stage's internal check or memory limit (exit 7), %d ran past %d s" %
          (by["internal-on-edit"], by["unbounded-on-edit"], TIMEOUT_S))
    print("%-32s %8s %8s %8s %8s" % ("reader <- kind", "refused", "accepted", "failed", "edit-7/t"))
    for key in sorted(per_tool):
        c = per_tool[key]
        print("%-32s %8d %8d %8d %8d" % (key, c["refused"], c["accepted"], c["fail"] + c["timeout"],
                                         c["internal-on-edit"] + c["unbounded-on-edit"]))
    for label, kind, fmt, argv, outcome, detail in failures[:20]:
        print("FAIL %s %s.%s | %s | %s" % (label, kind, fmt, " ".join(argv), outcome if not detail else
                                          "exit %d: %s\n    %s" % (detail[0], ", ".join(detail[1]),
                                                                   detail[2].strip().replace("\n", "\n    "))))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
