#!/usr/bin/env python3
"""Lists the functions of the C++ sources longer than a limit (default 80 lines), longest first.

    scripts/long-functions.py [--limit N] [--no-tests] [PATH ...]     (default PATH: src)

A function is a brace block opened at namespace or class scope after a signature (a parenthesised
parameter list, then qualifiers or a constructor's initializer list); its length counts the lines
from the signature's first line to the closing brace. Lambdas, control blocks and nested classes
inside a function count towards the function. Comments, string and character literals are
skipped when matching braces. Output: `LINES path:line name`, one per function; exit 0 (a report,
not a check: pass --fail to exit 1 when any function is over the limit).
"""
import argparse
import pathlib
import re
import sys

CONTROL = re.compile(r"^(if|for|while|switch|catch|do|else|return|sizeof|decltype|alignof|static_assert)\b")
SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b")


def strip_code(text):
    """The text with comments and literals blanked (newlines kept), so braces can be matched."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(n, j + 1)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def signature_name(head):
    """The function name of a block's head, or None when the head is not a function signature."""
    head = " ".join(head.split())
    if not head or "(" not in head:
        return None
    if CONTROL.match(head) or head.startswith("[") or "=" in head.split("(")[0]:
        return None
    # Constructor initializer lists: "Foo::Foo(args) : a(b), c(d)"; take what precedes " : ".
    base = re.split(r"\)\s*:(?!:)", head, maxsplit=1)[0] + ")" if re.search(r"\)\s*:(?!:)", head) else head
    m = re.search(r"([~\w:<>]+|operator\s*\S+)\s*\((?:[^()]|\([^()]*\))*\)\s*"
                  r"(const|override|final|noexcept|volatile|&|&&|->\s*[\w:<>,\s*&]+|\s)*$", base)
    if not m:
        return None
    name = m.group(1)
    if name in ("if", "for", "while", "switch", "catch", "return"):
        return None
    return name


def functions(path):
    raw = path.read_text()
    code = strip_code(raw)
    line_of = [0] * (len(code) + 1)
    line = 1
    for i, ch in enumerate(code):
        line_of[i] = line
        if ch == "\n":
            line += 1
    line_of[len(code)] = line
    stack = []  # (kind, name, start_line, open_index)
    head_start = 0
    found = []
    for i, ch in enumerate(code):
        if ch == "{":
            head = code[head_start:i]
            in_function = any(kind == "function" for kind, *_ in stack)
            if in_function:
                kind, name = "block", None
            else:
                name = signature_name(head) if not SCOPE.search(head.split("(")[0]) else None
                kind = "function" if name else "scope"
            first = head_start + (len(head) - len(head.lstrip()))
            stack.append((kind, name, line_of[first], i))
            head_start = i + 1
        elif ch == "}":
            if stack:
                kind, name, start, _ = stack.pop()
                if kind == "function":
                    found.append((line_of[i] - start + 1, start, name))
            head_start = i + 1
        elif ch == ";":
            head_start = i + 1
        elif ch == "\n" and code[head_start:i].lstrip().startswith("#"):
            head_start = i + 1  # a preprocessor line is no part of a signature
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("paths", nargs="*", default=["src"])
    ap.add_argument("--limit", type=int, default=80)
    ap.add_argument("--no-tests", action="store_true", help="leave out *_test.cc files")
    ap.add_argument("--fail", action="store_true", help="exit 1 when a function is over the limit")
    args = ap.parse_args()
    files = []
    for p in map(pathlib.Path, args.paths):
        files += sorted(p.rglob("*")) if p.is_dir() else [p]
    rows = []
    for f in files:
        if f.suffix not in (".cc", ".h") or (args.no_tests and f.name.endswith("_test.cc")):
            continue
        for length, start, name in functions(f):
            if length > args.limit:
                rows.append((length, f"{f}:{start}", name))
    for length, where, name in sorted(rows, key=lambda r: (-r[0], r[1])):
        print(f"{length:5d} {where} {name}")
    print(f"long-functions: {len(rows)} functions over {args.limit} lines", file=sys.stderr)
    return 1 if args.fail and rows else 0


if __name__ == "__main__":
    sys.exit(main())
