#!/usr/bin/env python3
"""Expands a task template (a text-format task with ${...} placeholders) into a task: each
placeholder is an arithmetic expression (numbers, the named parameters, + - * / and parentheses)
replaced by its value (at most 12 significant digits, no trailing zeros); comment lines are kept
as they are.

    expand.py TEMPLATE -o TASK name=value ...

Every parameter must be used by the template and every name the template uses must be given: a
misspelt parameter is an error (exit 1 for the command line, 2 for the template), not a silent
default."""
import argparse
import ast
import os
import re
import sys

PLACEHOLDER = re.compile(r"\$\{([^}]*)\}")
OPERATORS = {ast.Add: lambda a, b: a + b, ast.Sub: lambda a, b: a - b, ast.Mult: lambda a, b: a * b,
             ast.Div: lambda a, b: a / b}


def number(value):
    text = f"{value:.12g}"
    return "0" if text == "-0" else text


def evaluate(node, params, used):
    if isinstance(node, ast.Expression):
        return evaluate(node.body, params, used)
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and not isinstance(node.value, bool):
        return float(node.value)
    if isinstance(node, ast.Name):
        if node.id not in params:
            raise ValueError(f"unknown parameter '{node.id}' (given: {', '.join(sorted(params)) or 'none'})")
        used.add(node.id)
        return params[node.id]
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        v = evaluate(node.operand, params, used)
        return -v if isinstance(node.op, ast.USub) else v
    if isinstance(node, ast.BinOp) and type(node.op) in OPERATORS:
        return OPERATORS[type(node.op)](evaluate(node.left, params, used), evaluate(node.right, params, used))
    raise ValueError(f"not an arithmetic expression of the parameters: '{ast.unparse(node)}'")


def expand(text, params):
    """The template's text with every placeholder replaced; raises ValueError naming the line."""
    used = set()
    out = []
    for number_line, line in enumerate(text.splitlines(keepends=True), 1):
        def replace(match):
            try:
                return number(evaluate(ast.parse(match.group(1).strip(), mode="eval"), params, used))
            except SyntaxError:
                raise ValueError(f"line {number_line}: '${{{match.group(1)}}}' is not an expression")
            except ZeroDivisionError:
                raise ValueError(f"line {number_line}: '${{{match.group(1)}}}' divides by zero")
            except ValueError as e:
                raise ValueError(f"line {number_line}: {e}")
        out.append(line if line.lstrip().startswith("#") else PLACEHOLDER.sub(replace, line))
    unused = sorted(set(params) - used)
    if unused:
        raise ValueError(f"parameter {', '.join(unused)} is not used by the template")
    return "".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("template")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("params", nargs="*", metavar="name=value")
    a = ap.parse_intermixed_args()
    params = {}
    for p in a.params:
        name, sep, value = p.partition("=")
        try:
            if not sep or not name.isidentifier():
                raise ValueError
            params[name] = float(value)
        except ValueError:
            print(f"expand.py: error: expected name=number, got '{p}'", file=sys.stderr)
            return 1
    try:
        with open(a.template) as f:
            text = expand(f.read(), params)
    except OSError as e:
        print(f"expand.py: error: {a.template}: {e.strerror}", file=sys.stderr)
        return 3
    except ValueError as e:
        print(f"expand.py: error: {a.template}: {e}", file=sys.stderr)
        return 2
    header = (f"# Expanded by pipelines/study/expand.py from {a.template} with "
              + ", ".join(f"{k}={number(v)}" for k, v in sorted(params.items())) + ".\n")
    tmp = a.output + ".tmp"
    with open(tmp, "w") as f:
        f.write(header + text)
    os.replace(tmp, a.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
