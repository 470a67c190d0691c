"""Shared fixtures: the CLI binaries (set by ctest) and a runner for them."""
import os
import subprocess

import pytest


def _binary(var):
    path = os.environ.get(var)
    if not path or not os.path.exists(path):
        pytest.skip(f"{var} is not set to a built binary (ctest sets it)")
    return path


@pytest.fixture
def cli():
    """Runs `maxinfo ARGS...`; returns the completed process (output in .stdout)."""
    binary = _binary("MAXINFO_BINARY")

    def run(*args, check=True):
        r = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"maxinfo {' '.join(map(str, args))} failed:\n{r.stdout}{r.stderr}")
        return r

    return run


def read_csv(path):
    """A CSV as a dict of string columns."""
    import csv

    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {name: [r[j] for r in rows[1:]] for j, name in enumerate(rows[0])}
