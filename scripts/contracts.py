#!/usr/bin/env python3
"""Every `Contract:` comment of the code (the one marker of a promise other modules, the Python
module or users rely on: docs/architecture.md, Conventions) names the tests that pin it, as
Suite.Name (Suite.* for a whole suite), and each named test exists under tests/.

  usage: scripts/contracts.py [ROOT]
Exit 0 when every contract names at least one test and all of them exist; 1 otherwise."""
import os
import re
import sys

CODE_DIRS = ("core", "gp", "bandits", "tabular", "deep", "experiments", "python")
TEST_NAME = re.compile(r"\b([A-Z]\w*)\.(\*|[A-Z]\w*)")
TEST_DEF = re.compile(r"\bTEST(?:_F|_P)?\(\s*(\w+)\s*,\s*(\w+)\s*\)")


def sources(root, dirs, exts=(".cpp", ".hpp")):
    for d in dirs:
        for base, _, files in os.walk(os.path.join(root, d)):
            for f in files:
                if f.endswith(exts):
                    yield os.path.join(base, f)


def contracts(path):
    """(line, text) of each Contract: comment of path, its continuation lines joined."""
    lines = open(path, encoding="utf-8").read().split("\n")
    out = []
    for i, line in enumerate(lines):
        m = re.match(r"\s*//+\s*Contract:(.*)", line)
        if not m:
            continue
        text, j = m.group(1), i + 1
        while j < len(lines) and re.match(r"\s*//", lines[j]) and "Contract:" not in lines[j]:
            text += " " + re.sub(r"^\s*//+\s?", "", lines[j])
            j += 1
        out.append((i + 1, text))
    return out


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))
    tests = set()
    for path in sources(root, ("tests",)):
        for suite, name in TEST_DEF.findall(open(path, encoding="utf-8").read()):
            tests.add((suite, name))
    suites = {s for s, _ in tests}
    bad, count = [], 0
    for path in sources(root, CODE_DIRS):
        for line, text in contracts(path):
            count += 1
            where = f"{os.path.relpath(path, root)}:{line}"
            named = [(s, n) for s, n in TEST_NAME.findall(text) if s in suites or n != "*"]
            named = [(s, n) for s, n in named if not re.match(r"^[a-z]", n)]
            if not named:
                bad.append(f"{where}: the contract names no test (Suite.Name)")
            for s, n in named:
                if (n == "*" and s not in suites) or (n != "*" and (s, n) not in tests):
                    bad.append(f"{where}: names {s}.{n}, which no test under tests/ defines")
    for b in bad:
        print(b)
    print(f"contracts: {count} contracts, {len(bad)} problems")
    return 1 if bad or count == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
