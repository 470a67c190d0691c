"""The examples of docs/python.md run as written (the deep one is covered by test_deep)."""
import os
import re

import pytest

DOCS = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "python.md")
BLOCKS = re.findall(r"```python\n(.*?)```", open(DOCS).read(), re.S)


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_the_example_runs(index, capsys):
    code = BLOCKS[index]
    if "deep.train" in code:
        pytest.skip("a 20000-step training run; test_deep runs a short one")
    scope = {}
    exec(compile(code, f"docs/python.md block {index}", "exec"), scope)
    if "best" in scope:  # the bandit example finds the objective's maximum (x = 0.156)
        assert abs(scope["best"] - 0.156) < 0.03
    if "sol" in scope:
        assert scope["sol"]["Q"].shape == (5, 2)
