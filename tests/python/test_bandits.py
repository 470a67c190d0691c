"""maxinfo.bandits: every policy steps from Python; the numbers are the CLI's."""
import numpy as np
import pytest

from conftest import read_csv
from maxinfo import bandits


def test_every_registered_policy_can_be_made_and_stepped():
    rng = np.random.default_rng(0)
    arms = rng.uniform(size=(30, 2))
    f = np.sin(3 * arms[:, 0]) + arms[:, 1]
    names = [p["name"] for p in bandits.list_policies()]
    assert {"eps-maxinfo", "boltzmann-maxinfo", "gp-ucb", "kl-ucb", "ts"} <= set(names)
    for info in bandits.list_policies():
        kernel = info["kernel_problems"]
        p = bandits.make_policy(info["name"], arms if kernel else 30, horizon=50, seed=3,
                                bernoulli=info["name"] == "kl-ucb" and not kernel)
        for t in range(1, 51):
            a = p.select(t)
            assert 0 <= a < 30
            y = f[a] + 0.1 * rng.standard_normal()
            p.observe(a, float(np.clip(y, 0, 1)) if info["name"] == "kl-ucb" else y)
        assert p.num_arms == 30 and 0 <= p.recommend() < 30
        assert set(p.step_info) == {"explored", "epsilon", "tau", "lambda"}


def test_the_step_api_replays_the_cli_run_exactly(cli, tmp_path):
    # The CLI's replicate 0 on given Gaussian arms; Python's policy with the same master seed
    # chooses the same arm at every step when fed the CLI's observations.
    means = [0.1, 0.5, 0.45, 0.9, 0.3, 0.85]
    run = tmp_path / "cli"
    cli("bandit", "--quiet", "-T", 200, "-R", 1, "--problem", "gaussian-arms",
        "--set", f"problem.means={means}", "--set", "seed=11",
        "--policies", "eps-maxinfo,boltzmann-maxinfo,ucb1,ts", "--out", run)
    steps = read_csv(run / "steps.csv")
    for name in ("eps-maxinfo", "boltzmann-maxinfo", "ucb1", "ts"):
        rows = [i for i, p in enumerate(steps["policy"]) if p == name]
        p = bandits.make_policy(name, len(means), horizon=200, seed=11,
                                problem={"means": means})
        for t, i in enumerate(rows, start=1):
            a = p.select(t)
            assert a == int(steps["arm"][i]), (name, t)
            eps = steps["epsilon"][i]
            if eps:
                assert p.step_info["epsilon"] == float(eps)
            p.observe(a, float(steps["observation"][i]))


def test_run_returns_the_cli_steps_csv_numbers(cli, tmp_path):
    config = {"horizon": 60, "replicates": 2, "seed": 5, "arms": {"count": 40},
              "policies": ["eps-maxinfo", "gp-ucb", {"name": "boltzmann", "label": "b2",
                                                     "tau": 0.05}]}
    res = bandits.run(config, threads=2)
    cli("bandit", "--quiet", "-T", 60, "-R", 2, "--set", "seed=5", "--set", "arms.count=40",
        "--set", "policies=[eps-maxinfo, gp-ucb, {name: boltzmann, label: b2, tau: 0.05}]",
        "--out", tmp_path / "cli")
    steps = read_csv(tmp_path / "cli" / "steps.csv")
    assert list(res["policy"]) == steps["policy"]
    for col in ("replicate", "t", "arm", "explored"):
        np.testing.assert_array_equal(res[col], np.array(steps[col], dtype=np.int64))
    for col in ("observation", "regret", "cumulative_regret", "simple_regret"):
        np.testing.assert_array_equal(res[col], np.array(steps[col], dtype=float))
    # and the thread count does not matter
    again = bandits.run(config, threads=1)
    np.testing.assert_array_equal(again["regret"], res["regret"])


@pytest.mark.parametrize("call, key", [
    (lambda: bandits.make_policy("nope", 5), "unknown policy 'nope'"),
    (lambda: bandits.make_policy("gp-ucb", np.zeros((4, 2)), delta=2), "policy.gp-ucb.delta"),
    (lambda: bandits.make_policy("eps-greedy", 4, epsilon=1.5), "policy.eps-greedy.epsilon"),
    (lambda: bandits.make_policy("eps-greedy", 4, alfa=1), "alfa"),
    (lambda: bandits.make_policy("gp-ucb", np.array([[0.1], [np.nan]])), "arms"),
    (lambda: bandits.make_policy("ucb1", np.zeros((4, 2))), "does not apply to kernel problems"),
    (lambda: bandits.make_policy("greedy", 3).observe(7, 1.0), "arm"),
    (lambda: bandits.make_policy("greedy", 3).observe(0, float("nan")), "y"),
    (lambda: bandits.run({"horizon": 0}), "horizon"),
    (lambda: bandits.run({"horizon": 10, "policies": ["nope"]}), "unknown policy"),
])
def test_bad_input_raises_value_error_with_the_key(call, key):
    with pytest.raises(ValueError, match=key.replace("(", r"\(").replace(")", r"\)")):
        call()
