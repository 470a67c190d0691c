"""maxinfo.deep: a short run from Python equals the CLI's, and load_run reads it."""
import os

import numpy as np
import pytest

import maxinfo
from conftest import read_csv

deep = maxinfo.deep
pytestmark = pytest.mark.skipif(deep._deep is None, reason="built without deep/")

CONFIG = {"env": {"name": "pendulum-swingup"}, "agent": {"name": "maxinfosac",
          "hidden": [32, 32], "ensemble": {"members": 3, "hidden": [32, 32]}},
          "steps": 300, "random_steps": 100, "batch_size": 32, "eval": {"every": 150,
          "episodes": 1}, "log_every": 50, "seed": 4}


def test_a_python_run_equals_the_cli_run(tmp_path):
    binary = os.environ.get("MAXINFO_DEEP_BINARY")
    if not binary:
        pytest.skip("MAXINFO_DEEP_BINARY is not set (ctest sets it)")
    folder = deep.train(CONFIG, tmp_path / "py")
    assert folder == str(tmp_path / "py")
    import json
    meta = json.load(open(tmp_path / "py" / "meta.json"))
    assert meta["complete"] is True and meta["steps"] == 300
    import subprocess
    args = [binary, "deep", "train", "--quiet", "--env", "pendulum-swingup", "--agent",
            "maxinfosac", "--steps", "300", "--seed", "4", "--out", str(tmp_path / "cli"),
            "--set", "agent.hidden=[32,32]", "--set", "agent.ensemble.members=3",
            "--set", "agent.ensemble.hidden=[32,32]", "--set", "random_steps=100",
            "--set", "batch_size=32", "--set", "eval.every=150", "--set", "eval.episodes=1",
            "--set", "log_every=50"]
    r = subprocess.run(args, capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    for name in ("eval.csv", "episodes.csv", "states.csv"):
        assert open(tmp_path / "py" / name).read() == open(tmp_path / "cli" / name).read(), name
    run = deep.load_run(folder)
    assert run["config"]["agent"]["name"] == "maxinfosac"
    np.testing.assert_array_equal(run["eval"]["step"], [150.0, 300.0])
    assert len(run["train"]["critic_loss"]) == 6
    cli = read_csv(tmp_path / "cli" / "eval.csv")
    np.testing.assert_array_equal(run["eval"]["return"], np.array(cli["return"], dtype=float))


def test_bad_deep_input_raises_value_error(tmp_path):
    with pytest.raises(ValueError, match="config key 'agent.gamma': expected 0 <= gamma < 1, got '1'"):
        deep.train({"agent": {"gamma": 1}}, tmp_path / "a")
    assert not os.path.exists(tmp_path / "a")
    with pytest.raises(ValueError, match="unknown"):
        deep.train({"agent": {"name": "ppo"}}, tmp_path / "b")
    with pytest.raises(ValueError, match="config.yaml"):
        deep.load_run(tmp_path)


@pytest.mark.parametrize("agent, extra", [
    ("redq", {"updates_per_step": 2, "redq": {"critics": 4}}),
    ("maxinfooac", {"bonus": "rnd", "rnd": {"hidden": [16]}}),
])
def test_the_new_agents_and_bonuses_train_from_python(tmp_path, agent, extra):
    config = {**CONFIG, "steps": 120, "eval": {"every": 120, "episodes": 1}}
    config["agent"] = {**CONFIG["agent"], "name": agent, **extra}
    run = deep.load_run(deep.train(config, tmp_path / agent))
    assert run["config"]["agent"]["name"] == agent
    updates = run["config"]["agent"].get("updates_per_step") or 1
    np.testing.assert_array_equal(run["train"]["updates"], updates * run["train"]["step"])
