#!/usr/bin/env python3
"""Fuzz test of every artefact reader and of the pipeline: seeded damaged artefacts, resealed hand
edits, and extreme task values, through every tool that reads each kind.

Three corpora, made from one sample's artefacts (the task converted to binary, the cspace, graph,
plan, commands and trace, each in binary, text and JSON):
  - damage (--cases): truncations at every power of two and at random offsets, single-byte flips
    (random offset, random xor mask), wrong kinds (an intact artefact of another kind);
  - resealed edits (--edits, edits.py): one integer or number field of the text form set to
    another value (out of range, or the neighbouring index, a coordinate moved: a change of
    meaning) or its line deleted, at the first, middle and last occurrence of every index and
    coordinate field of every kind, then random ones; resealed with `fmp-pb reseal`, so that only
    the validators and the stages stand between the edit and the stage's arithmetic;
  - extreme tasks (--tasks, extreme_tasks.py): the sample with its uncertainty, friction, force and
    control values (and the uncertainty scale) at extremes, inside and outside their ranges, through
    task-check, cspace-build, graph-build, plan-synth, cmd-gen, execute, render and motion-eval.

Each run of a tool asserts:
  - no signal and no sanitizer report (AddressSanitizer / UBSan "runtime error:" on stderr),
  - an exit code in the documented set (0, 1, 2, 3, 4, 5, 6, 8); 7, an internal error, fails the
    case, on a damaged, an edited or an extreme input alike,
  - at most TIMEOUT_S seconds and MEMORY_LIMIT_MIB of address space,
  - on error: stdout empty and no output file left (not even OUT.tmp.PID),
  - a picture it writes holds no non-finite number,
  - an accepted damaged input (exit 0, or 6 from plan-synth) is byte-identical to the original in
    its payload, checked independently with Python's protobuf (pure-Python implementation): the
    message without its header, deterministically serialized. A resealed edit is meant by whoever
    made it: accepting it is not a failure;
  - for an extreme task: task-check accepts it exactly when every value lies in its range as
    README states it (restated and computed in extreme_tasks.py).

  fuzz.py --bin DIR [--sample TASK] --cases N --edits E --tasks T --seed S --jobs J --work DIR

Prints the figures; exits 1 if any case failed. `make fuzz` runs thousands of each; ctest a few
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
sys.path.insert(0, HERE)
import edits as edit_corpus  # noqa: E402
import extreme_tasks  # noqa: E402

# The exit codes a tool may give on a bad input (README "Exit codes"): ok, usage (an option a
# task's range refuses), invalid data, i/o error, wrong kind, lineage mismatch, no plan
# (plan-synth), damaged artefact. 7 (internal error) is never one.
ALLOWED = {0, 1, 2, 3, 4, 5, 6, 8}
ACCEPTED = {0, 6}
# Seconds and address space (MiB) a tool may take on one case (normal runs take well under a second
# and 100 MiB). The memory limit is off under the sanitizers (their shadow memory needs it).
TIMEOUT_S = 30
MEMORY_LIMIT_MIB = 1024
# execute's work on a case: 2 trials, one kept, within a million control periods (about 12 s at
# most; the default budget, 1e8, is for real runs); Arc-Evaluation's (plan-synth, motion-eval PLAN)
# within 2e6 configurations (about 6 s of the cheapest; the default, 1e7, for real runs).
EXECUTE = ["--trials", "2", "--keep", "1", "--max-periods", "1e6", "--quiet"]
# About 40 us per configuration-situation here: 1e5 of them bound a synthesis to ~4 s, and a
# plan-synth run (one confirmation round and the plan without patches) to ~8 s on an idle core.
EVALUATION = ["--max-configurations", "1e5"]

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
        ["plan-synth", "task.txtpb", "in", "g.pb", "-o", "out", "--quiet", "--confirm", "0"] + EVALUATION,
        ["render", "slice", "in", "--phi-deg", "0", "-o", "out"],
        ["render", "slices", "in", "--count", "3", "-o", "out"],
        ["render", "graph", "in", "g.pb", "--phi-deg", "0", "-o", "out"],
        ["cspace-query", "sample", "in", "--per-cell", "2", "--seed", "1"],
        ["cspace-query", "locate", "in"],
        ["fmp-pb", "dump", "--kind", "cspace", "in"],
    ],
    "graph": [
        ["plan-synth", "task.txtpb", "cs.pb", "in", "-o", "out", "--quiet", "--confirm", "0"] + EVALUATION,
        ["render", "graph", "cs.pb", "in", "--phi-deg", "0", "-o", "out"],
        ["fmp-pb", "dump", "--kind", "graph", "in"],
    ],
    "plan": [
        ["cspace-query", "path", "in", "--step", "1"],
        ["render", "plan", "in", "-o", "out"],
        ["cmd-gen", "in", "-o", "out", "--quiet"],
        ["motion-eval", "in"] + EVALUATION,
        ["motion-eval", "cs.pb", "in"] + EVALUATION,
        ["fmp-pb", "dump", "--kind", "plan", "in"],
    ],
    "commands": [
        ["execute", "in", "-o", "out"] + EXECUTE,
        ["render", "commands", "in", "-o", "out"],
        ["fmp-pb", "dump", "--kind", "commands", "in"],
    ],
    "trace": [
        ["render", "trials", "in", "-o", "out"],
        ["render", "execution", "in", "-o", "out"],
        ["fmp-pb", "dump", "--kind", "trace", "in"],
    ],
}
UPSTREAM = ("task.txtpb", "cs.pb", "g.pb")
# Configurations for `cspace-query locate` (stdin).
LOCATE_INPUT = b"0 20 0\n25 40 0\n0 -9 0.1\n"
SANITIZER = re.compile(rb"ERROR: AddressSanitizer|ERROR: LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer")
NON_FINITE_SVG = re.compile(rb'="[^"]*\b(inf|nan)\b[^"]*"', re.I)


def run(argv, cwd, stdin=b"", env=None, memory_mib=0):
    def limit():
        if memory_mib > 0:
            resource.setrlimit(resource.RLIMIT_AS, (memory_mib << 20, memory_mib << 20))
    return subprocess.run(argv, cwd=cwd, input=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                          timeout=TIMEOUT_S, env=env, preexec_fn=limit)


def import_protos(work):
    """Python's protobuf (pure-Python implementation, Debian python3-protobuf) with fmp's schemas:
    the module of each kind."""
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
    import commands_pb2
    import cspace_pb2
    import graph_pb2
    import plan_pb2
    import task_pb2
    import trace_pb2
    return {"task": task_pb2.Task, "cspace": cspace_pb2.CSpace, "graph": graph_pb2.Graph, "plan": plan_pb2.Plan,
            "commands": commands_pb2.Commands, "trace": trace_pb2.Trace}


class Payloads:
    """The payload of an artefact (its message without header, deterministically serialized), read
    with Python's protobuf: independent of fmp's own digest and validation code."""

    def __init__(self, types):
        from google.protobuf import json_format, text_format
        self.types = types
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
    """The sample's artefacts: task.txtpb (as written), task.pb, cs.pb, g.pb, p.pb, c.pb, t.pb, and
    the text and JSON forms of each artefact (named <kind>.<format>)."""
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
        [b("cmd-gen"), "p.pb", "-o", "c.pb", "--quiet"],
        [b("execute"), "c.pb", "--trials", "3", "--keep", "1", "--quiet", "-o", "t.pb"],
    ]
    for argv in steps:
        r = run(argv, base)
        if r.returncode not in (0, 6):
            sys.exit("fuzz.py: error: %s failed (%d): %s" % (" ".join(argv), r.returncode, r.stderr.decode()))
    files = {"task": "task.pb", "cspace": "cs.pb", "graph": "g.pb", "plan": "p.pb", "commands": "c.pb",
             "trace": "t.pb"}
    originals = {}
    for kind, name in files.items():
        originals[(kind, "binary")] = open(os.path.join(base, name), "rb").read()
        for fmt in ("text", "json"):
            r = run([b("fmp-pb"), "convert", name, "--to", fmt, "-o", "-"], base)
            if r.returncode != 0:
                sys.exit("fuzz.py: error: convert %s to %s: %s" % (name, fmt, r.stderr.decode()))
            originals[(kind, fmt)] = r.stdout
    return base, originals


class DamageCorpus:
    """Seeded damaged inputs: (label, kind, format of the original, input bytes)."""

    def __init__(self, originals, seed):
        self.originals = originals
        self.rng = random.Random(seed)

    def systematic(self):
        """Truncations at every power of two of every original, and every wrong kind."""
        for (kind, fmt), data in sorted(self.originals.items()):
            n = 1
            while n < len(data):
                yield ("truncate-%d" % n, kind, fmt, data[:n])
                n *= 2
        for (kind, fmt), data in sorted(self.originals.items()):
            if fmt != "binary":
                continue
            for other in READERS:
                if other != kind:
                    yield ("wrong-kind-%s" % kind, other, fmt, data)

    def random_case(self):
        kind, fmt = self.rng.choice(sorted(self.originals))
        data = self.originals[(kind, fmt)]
        if self.rng.random() < 0.25:
            n = self.rng.randrange(len(data))
            return ("truncate-%d" % n, kind, fmt, data[:n])
        i = self.rng.randrange(len(data))
        mask = self.rng.randrange(1, 256)
        flipped = bytearray(data)
        flipped[i] ^= mask
        return ("flip-%d^%d" % (i, mask), kind, fmt, bytes(flipped))


def check_run(r, d, keep, accepted_codes=ACCEPTED):
    """The problems of one finished run in directory d (keep: the files that were there before)."""
    problems = []
    if r.returncode < 0:
        problems.append("signal %d" % -r.returncode)
    if SANITIZER.search(r.stderr):
        problems.append("sanitizer report")
    if r.returncode >= 0 and r.returncode not in ALLOWED:
        problems.append("exit %d" % r.returncode)
    left = sorted(set(os.listdir(d)) - set(keep))
    accepted = r.returncode in accepted_codes
    if not accepted:
        if r.stdout:
            problems.append("stdout not empty on error")
        if left:
            problems.append("left %s" % " ".join(left))
    for name in left:
        if name.endswith(".svg") or name == "out":
            with open(os.path.join(d, name), "rb") as f:
                head = f.read(1 << 20)
            if head.startswith(b"<svg") or b"<svg" in head[:200]:
                if NON_FINITE_SVG.search(open(os.path.join(d, name), "rb").read()):
                    problems.append("non-finite number in %s" % name)
    return accepted, problems


def run_reader_case(case, bin_dir, originals_dir, work, index, baseline_payload, payloads, env, memory_mib):
    """One damaged or edited input through one reader."""
    label, kind, fmt, data, edited, argv = case
    d = os.path.join(work, "cases", "%06d" % index)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    for name in UPSTREAM:
        os.symlink(os.path.join(originals_dir, name), os.path.join(d, name))
    if edited:
        # data is the edited text: resealed here (in parallel), refused by fmp-pb when it no longer
        # parses (not a case then).
        with open(os.path.join(d, "in"), "w") as f:
            f.write(data)
        if not edit_corpus.reseal(bin_dir, os.path.join(d, "in")):
            shutil.rmtree(d, ignore_errors=True)
            return label, kind, fmt, argv, "unsealed", None
    else:
        with open(os.path.join(d, "in"), "wb") as f:
            f.write(data)
    full = [os.path.join(bin_dir, argv[0])] + argv[1:]
    stdin = LOCATE_INPUT if argv[:2] == ["cspace-query", "locate"] else b""
    try:
        r = run(full, d, stdin, env, memory_mib)
    except subprocess.TimeoutExpired:
        shutil.rmtree(d, ignore_errors=True)
        return label, kind, fmt, argv, "timeout", None
    codes = ACCEPTED if argv[0] == "plan-synth" else {0}
    accepted, problems = check_run(r, d, list(UPSTREAM) + ["in"], codes)
    if accepted and not edited:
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
    outcome = "fail" if problems else ("accepted" if accepted else "refused")
    return label, kind, fmt, argv, outcome, (r.returncode, problems, r.stderr.decode(errors="replace")[-400:])


def pipeline_steps(scale_option):
    """The stages an extreme task goes through: (name, argv, inputs it needs, accepted codes)."""
    scale = list(scale_option[:2]) if scale_option else []
    return [
        ("cspace-build", ["cspace-build", "task.txtpb", "-o", "cs.pb", "--quiet"], ["task.txtpb"], {0}),
        ("graph-build", ["graph-build", "cs.pb", "-o", "g.pb", "--quiet"], ["cs.pb"], {0}),
        ("plan-synth", ["plan-synth", "task.txtpb", "cs.pb", "g.pb", "-o", "p.pb", "--quiet", "--confirm", "10",
                        "--confirm-rounds", "1", "--confirm-max-periods", "1e6"] + EVALUATION + scale,
         ["g.pb"], {0, 6}),
        ("motion-eval", ["motion-eval", "p.pb"] + EVALUATION + scale, ["p.pb"], {0}),
        ("cmd-gen", ["cmd-gen", "p.pb", "-o", "c.pb", "--quiet"], ["p.pb"], {0}),
        ("render commands", ["render", "commands", "c.pb", "-o", "c.svg"], ["c.pb"], {0}),
        ("execute", ["execute", "c.pb", "-o", "t.pb"] + EXECUTE + scale, ["c.pb"], {0}),
        ("render trials", ["render", "trials", "t.pb", "-o", "trials.svg"], ["t.pb"], {0}),
        ("render execution", ["render", "execution", "t.pb", "-o", "execution.svg"], ["t.pb"], {0}),
    ]


def run_task_case(variant, bin_dir, work, index, env, memory_mib):
    """One extreme task through the pipeline: (label, [(stage, outcome, detail)])."""
    label, text, valid, scale_options = variant
    d = os.path.join(work, "tasks", "%05d" % index)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    with open(os.path.join(d, "task.txtpb"), "w") as f:
        f.write(text)
    results = []

    def stage(name, argv, accepted_codes, expect=None, wrote=False):
        before = os.listdir(d)
        try:
            r = run([os.path.join(bin_dir, argv[0])] + argv[1:], d, b"", env, memory_mib)
        except subprocess.TimeoutExpired:
            results.append((name, "timeout", None))
            return None
        accepted, problems = check_run(r, d, before, accepted_codes)
        # What the pipeline wrote from a valid task, a stage reads: it refuses only for a budget.
        # (A trace that keeps no trial's series, every world of the task infeasible, has nothing
        # for render execution to draw: its refusal says so.)
        nothing_to_draw = name == "render execution" and b"keeps no trial's time series" in r.stderr
        if wrote and not accepted and expect is None and b"--max-" not in r.stderr and not nothing_to_draw:
            problems.append("refused what the pipeline wrote")
        if expect is not None and accepted != expect:
            problems.append("%s where the ranges say %s" % ("accepted" if accepted else "exit %d" % r.returncode,
                                                           "valid" if expect else "invalid"))
        detail = (r.returncode, problems, r.stderr.decode(errors="replace")[-400:])
        results.append((name, "fail" if problems else ("accepted" if accepted else "refused"), detail))
        return accepted and not problems

    if stage("task-check", ["task-check", "task.txtpb"], {0}, expect=valid) and valid:
        scale_valid = all(v for _, _, v in scale_options) if scale_options else True
        for name, argv, needs, codes in pipeline_steps(scale_options[0] if scale_options else None):
            if not all(os.path.exists(os.path.join(d, n)) for n in needs):
                break
            expect = None
            if scale_options and "--uncertainty-scale" in argv:
                expect = scale_valid
            if not stage(name, argv, codes, expect, wrote=name != "cspace-build"):
                break
    elif not valid:
        # Every stage that loads the task refuses it the same way (exit 2).
        stage("cspace-build", ["cspace-build", "task.txtpb", "-o", "cs.pb", "--quiet"], {0}, expect=False)
    shutil.rmtree(d, ignore_errors=True)
    return label, results


def reader_cases(args, originals, bin_dir, work):
    """The damaged and edited inputs, each with the reader it goes through."""
    damage = DamageCorpus(originals, args.seed)
    cases = []
    for label, kind, fmt, data in damage.systematic():
        for argv in READERS[kind]:
            cases.append((label, kind, fmt, data, False, argv))
    if len(cases) > args.cases // 2:
        # A short run: a seeded half of its cases from the systematic ones, the rest random.
        cases = random.Random(args.seed).sample(cases, args.cases // 2)
    turn = collections.Counter()

    def reader(kind):
        argv = READERS[kind][turn[kind] % len(READERS[kind])]
        turn[kind] += 1
        return argv

    while len(cases) < args.cases:
        label, kind, fmt, data = damage.random_case()
        cases.append((label, kind, fmt, data, False, reader(kind)))
    texts = {kind: originals[(kind, "text")].decode() for kind in READERS}
    corpus = edit_corpus.EditCorpus(texts, random.Random(args.seed + 1))
    targeted = list(corpus.targeted())
    if args.edits < len(targeted):
        # A short run: a seeded half of its edits from the targeted ones, the rest random.
        targeted = random.Random(args.seed + 2).sample(targeted, args.edits // 2)
    edits = [(label, kind, "text", text, True, reader(kind)) for kind, label, text in targeted]
    while len(edits) < args.edits:
        kind, label, text = corpus.random()
        edits.append((label, kind, "text", text, True, reader(kind)))
    return cases + edits


def task_variants(args, work, types):
    from google.protobuf import text_format
    text = open(args.sample).read()
    task = types["task"]()
    text_format.Parse(text, task)
    variants = extreme_tasks.Variants(text, task, random.Random(args.seed + 3))
    out = list(variants.systematic())
    if len(out) > args.tasks:
        out = random.Random(args.seed + 4).sample(out, args.tasks)
    while len(out) < args.tasks:
        out.append(variants.random())
    return out


def report(results, task_results, args, elapsed):
    by = collections.Counter()
    per_tool = collections.defaultdict(collections.Counter)
    failures = []
    edits = collections.Counter()
    for (label, kind, fmt, argv, outcome, detail), edited in results:
        by[outcome] += 1
        if edited:
            edits[outcome] += 1
        tool = " ".join(argv[:2]) if argv[0] in ("render", "cspace-query", "fmp-pb") else argv[0]
        per_tool["%s <- %s%s" % (tool, kind, " (edit)" if edited else "")][outcome] += 1
        if outcome in ("fail", "timeout"):
            failures.append(("%s %s.%s | %s" % (label, kind, fmt, " ".join(argv)), outcome, detail))
    stages = collections.defaultdict(collections.Counter)
    task_failures = 0
    for label, res in task_results:
        for name, outcome, detail in res:
            stages[name][outcome] += 1
            if outcome in ("fail", "timeout"):
                task_failures += 1
                failures.append(("task %s | %s" % (label, name), outcome, detail))
    problems = [p for _, _, d in failures if d for p in d[1]]
    count = lambda pred: sum(1 for p in problems if pred(p))  # noqa: E731
    timeouts = sum(1 for f in failures if f[1] == "timeout")
    resealed = sum(edits.values()) - edits["unsealed"]
    print("fuzz: %d reader cases (%d damaged, %d resealed edits) and %d extreme tasks (seed %d, %d jobs, sample %s) "
          "in %.1f s" % (len(results) - edits["unsealed"], len(results) - sum(edits.values()), resealed,
                         len(task_results), args.seed, args.jobs, os.path.relpath(args.sample, TOP), elapsed))
    print("fuzz: damaged: %d refused, %d accepted; resealed edits: %d refused, %d accepted (meant by their editor), "
          "%d more not resealable (no longer text of their kind)" %
          (by["refused"] - edits["refused"], by["accepted"] - edits["accepted"], edits["refused"], edits["accepted"],
           edits["unsealed"]))
    print("fuzz: %d crashes, %d sanitizer reports, %d internal errors, %d runs past %d s, %d accepted changed "
          "payloads, %d non-finite pictures, %d range disagreements, %d other failures" %
          (count(lambda p: p.startswith("signal")), count(lambda p: p == "sanitizer report"),
           count(lambda p: p == "exit 7"), timeouts, TIMEOUT_S, count(lambda p: p == "accepted a changed payload"),
           count(lambda p: p.startswith("non-finite")), count(lambda p: "where the ranges say" in p),
           len(failures) - timeouts - len([1 for _, _, d in failures if d and any(
               q.startswith("signal") or q in ("sanitizer report", "exit 7", "accepted a changed payload") or
               q.startswith("non-finite") or "where the ranges say" in q for q in d[1])])))
    print("%-40s %8s %8s %8s" % ("reader <- kind", "refused", "accepted", "failed"))
    for key in sorted(per_tool):
        c = per_tool[key]
        print("%-40s %8d %8d %8d" % (key, c["refused"], c["accepted"], c["fail"] + c["timeout"]))
    if task_results:
        print("%-40s %8s %8s %8s" % ("extreme tasks: stage", "refused", "accepted", "failed"))
        order = ["task-check"] + [s[0] for s in pipeline_steps(None)]
        for name in order:
            c = stages.get(name)
            if c:
                print("%-40s %8d %8d %8d" % (name, c["refused"], c["accepted"], c["fail"] + c["timeout"]))
    for what, outcome, detail in failures[:20]:
        print("FAIL %s | %s" % (what, outcome if not detail else "exit %d: %s\n    %s" % (
            detail[0], ", ".join(detail[1]), detail[2].strip().replace("\n", "\n    "))))
    return 1 if failures else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--sample", default=os.path.join(TOP, "samples", "peg-in-hole", "task.txtpb"))
    ap.add_argument("--cases", type=int, required=True, help="damaged inputs through a reader (systematic ones first)")
    ap.add_argument("--edits", type=int, default=0, help="resealed edits through a reader (targeted ones first)")
    ap.add_argument("--tasks", type=int, default=0, help="extreme tasks through the pipeline")
    ap.add_argument("--seed", type=int, required=True)
    ap.add_argument("--jobs", type=int, required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--memory-limit-mb", type=int, default=MEMORY_LIMIT_MIB,
                    help="address space limit of each run, MiB (0: none; make sanitize)")
    args = ap.parse_args()
    if "ASAN_OPTIONS" in os.environ:
        args.memory_limit_mb = 0  # under make sanitize (ctest included): ASan needs the address space
    args.sample = os.path.abspath(args.sample)
    bin_dir = os.path.abspath(args.bin)
    work = os.path.abspath(args.work)
    os.makedirs(work, exist_ok=True)
    started = time.time()
    originals_dir, originals = make_originals(bin_dir, args.sample, work)
    types = import_protos(work)
    payloads = Payloads(types)
    baseline_payload = {k: payloads.of(k, originals[(k, "binary")]) for k in READERS}
    cases = reader_cases(args, originals, bin_dir, work)
    variants = task_variants(args, work, types) if args.tasks > 0 else []

    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "detect_leaks=0:abort_on_error=0")
    env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1")
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_reader_case, c, bin_dir, originals_dir, work, i, baseline_payload, payloads, env,
                               args.memory_limit_mb) for i, c in enumerate(cases)]
        task_futures = [pool.submit(run_task_case, v, bin_dir, work, i, env, args.memory_limit_mb)
                        for i, v in enumerate(variants)]
        results = [(f.result(), c[4]) for f, c in zip(futures, cases)]
        task_results = [f.result() for f in task_futures]
    return report(results, task_results, args, time.time() - started)


if __name__ == "__main__":
    sys.exit(main())
