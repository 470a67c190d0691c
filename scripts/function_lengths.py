#!/usr/bin/env python3
"""Checks that no function in the given C++ files is longer than --limit lines (signature and
closing brace included), except those listed in --allow with the length they may not exceed:
a list that only shrinks. Functions are those defined at namespace scope, the repository's
layout (a signature at column 0, the body closed by a '}' at column 0).

  usage: scripts/function_lengths.py [--limit 60] [--allow FILE] FILE...
Exit 0 when every function keeps to its limit; 1 (listing each one over) otherwise."""
import argparse
import os
import re
import sys


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def functions(path):
    """(first line, line count, name) of each function defined at namespace scope in path."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out, i = [], 0
    skip = ("//", "#", "namespace", "using", "template", "static_assert", "TEST", "struct",
            "class", "enum", "union", "extern")
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and "(" in line and not line.startswith(skip):
            j = i
            while j < len(lines) and not lines[j].rstrip().endswith(("{", ";")):
                j += 1
            head = line.split("(")[0]
            if j < len(lines) and lines[j].rstrip().endswith("{") and "=" not in head:
                k = j + 1
                while k < len(lines) and not lines[k].startswith("}"):
                    k += 1
                name = re.sub(r".*?([\w:~]+)$", r"\1", head.strip())
                out.append((i + 1, k - i + 1, name))
                i = k
        i += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--limit", type=int, default=60)
    ap.add_argument("--allow", help="lines 'FILE NAME MAX' of functions allowed up to MAX lines")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    allowed = {}
    if a.allow:
        for row in open(a.allow, encoding="utf-8"):
            if row.strip() and not row.startswith("#"):
                f, name, n = row.split()
                allowed[(f, name)] = int(n)
    over = []
    for path in a.files:
        short = os.path.relpath(path, ROOT) if os.path.isabs(path) else os.path.normpath(path)
        for first, n, name in functions(path):
            limit = max(a.limit, allowed.get((short, name), 0))
            if n > limit:
                over.append(f"{short}:{first}: {name} has {n} lines; at most {limit}")
    for o in over:
        print(o)
    if over:
        print(f"{len(over)} functions over their limit (--limit {a.limit}): split them "
              "into named steps")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
