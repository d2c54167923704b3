#!/usr/bin/env python3
"""The module graph docs/DESIGN.md states against the one CMake builds, and the includes of src/.

docs/DESIGN.md holds a fenced block ```modules with one line per module, `module: dep dep ...`,
the deps named as src/CMakeLists.txt's fmp_module calls link them (fmp::<module> without the
prefix, external targets as CMake names them). CMake writes the targets' link libraries to
--cmake-graph at configure time (tests/CMakeLists.txt). Checked:

  1. the stated graph equals CMake's, module by module (the same modules, the same direct deps);
  2. no cycle;
  3. every `#include "M/..."` of a library file in src/<module>/ names its own module or one
     reachable from it (unit tests and their support files link every module and are left out);
  4. CGAL is included only in src/geometry, Cap'n Proto (capnp/, kj/) only in src/robot_rpc.

Prints each difference; exit 1 if there is any.
"""
import argparse
import pathlib
import re
import sys


def parse_lines(text, where):
    graph = {}
    for n, line in enumerate(text.splitlines(), 1):
        line = line.strip()
        if not line:
            continue
        if ":" not in line:
            sys.exit(f"check_module_graph: error: {where}:{n}: expected 'module: deps', got '{line}'")
        name, deps = line.split(":", 1)
        graph[name.strip()] = set(deps.split())
    return graph


def stated_graph(design):
    text = design.read_text()
    blocks = re.findall(r"^```modules\n(.*?)^```", text, re.S | re.M)
    if len(blocks) != 1:
        sys.exit(f"check_module_graph: error: {design}: expected one ```modules block, found {len(blocks)}")
    return parse_lines(blocks[0], design)


def cmake_graph(path):
    graph = {}
    for name, deps in parse_lines(path.read_text(), path).items():
        graph[name] = {d[len("fmp::"):] if d.startswith("fmp::") else d for d in deps}
    return graph


def reachable(graph, start):
    seen, todo = set(), list(graph.get(start, ()))
    while todo:
        m = todo.pop()
        if m not in seen:
            seen.add(m)
            todo += graph.get(m, ())
    return seen


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--design", type=pathlib.Path, required=True)
    ap.add_argument("--cmake-graph", type=pathlib.Path, required=True)
    ap.add_argument("--src", type=pathlib.Path, required=True)
    args = ap.parse_args()
    stated, built = stated_graph(args.design), cmake_graph(args.cmake_graph)
    problems = []
    for m in sorted(set(stated) | set(built)):
        if m not in built:
            problems.append(f"{m}: stated in {args.design} but not a module in CMake")
        elif m not in stated:
            problems.append(f"{m}: a module in CMake ({' '.join(sorted(built[m]))}) but not stated")
        elif stated[m] != built[m]:
            extra, missing = sorted(stated[m] - built[m]), sorted(built[m] - stated[m])
            problems.append(f"{m}: stated deps differ from CMake's: stated but not linked {extra}, "
                            f"linked but not stated {missing}")
    modules = set(built)
    internal = {m: {d for d in deps if d in modules} for m, deps in built.items()}
    for m in sorted(modules):
        if m in reachable(internal, m):
            problems.append(f"{m}: depends on itself (a cycle)")
    for m in sorted(modules):
        allowed = reachable(internal, m) | {m}
        for f in sorted((args.src / m).glob("*")):
            if f.suffix not in (".h", ".cc") or f.name.endswith("_test.cc") or "for_tests" in f.name:
                continue
            text = f.read_text()
            for inc in re.findall(r'^#include "(\w+)/', text, re.M):
                if inc in modules and inc not in allowed:
                    problems.append(f"{f}: includes {inc}/, which {m} does not depend on")
            for lib in set(re.findall(r"^#include <(CGAL|capnp|kj)/", text, re.M)):
                owner = "geometry" if lib == "CGAL" else "robot_rpc"
                if m != owner:
                    problems.append(f"{f}: includes <{lib}/...>, which only src/{owner} may include")
    for p in problems:
        print(f"check_module_graph: {p}")
    if problems:
        return 1
    print(f"check_module_graph: {len(modules)} modules, graph as stated, includes within it")
    return 0


if __name__ == "__main__":
    sys.exit(main())
