"""Bad input from Python: refused whole, with a ValueError naming the key, and the CLI's checks."""
import numpy as np
import pytest

import maxinfo
from maxinfo import gp, tabular


def test_gp_add_with_a_bad_value_adds_nothing():
    g = gp.GaussianProcess("rbf", dim=1, lengthscale=0.3)
    g.add(np.array([[0.0], [1.0]]), [0.5, -0.5])
    X = np.linspace(0.1, 0.9, 5)[:, None]
    y = np.array([0.1, 0.2, 0.3, np.nan, 0.5])
    with pytest.raises(ValueError, match=r"y\[3\] = nan: expected a finite number"):
        g.add(X, y)
    assert g.size == 2
    np.testing.assert_array_equal(g.inputs, [[0.0], [1.0]])
    np.testing.assert_array_equal(g.targets, [0.5, -0.5])
    with pytest.raises(ValueError, match="x"):
        g.add(np.array([[0.1], [0.2], [0.3], [np.inf]]), [1.0, 2.0, 3.0, 4.0])
    assert g.size == 2
    # the same points without the bad value go in, as they would have one by one
    g.add(X[:3], y[:3])
    h = gp.GaussianProcess("rbf", dim=1, lengthscale=0.3)
    for x, v in zip([0.0, 1.0, *X[:3, 0]], [0.5, -0.5, *y[:3]]):
        h.add(np.array([x]), float(v))
    np.testing.assert_array_equal(g.predict(X)[0], h.predict(X)[0])


def test_gp_takes_numpy_scalars_and_names_a_bad_lengthscale():
    g32 = gp.GaussianProcess("rbf", dim=1, lengthscale=np.float32(0.5), outputscale=np.float32(2))
    g = gp.GaussianProcess("rbf", dim=1, lengthscale=float(np.float32(0.5)), outputscale=2.0)
    assert g32.kernel["lengthscale"][0] == g.kernel["lengthscale"][0]
    g32.add(np.array([0.2]), np.float32(1.5))
    g.add(np.array([0.2]), float(np.float32(1.5)))
    np.testing.assert_array_equal(g32.targets, g.targets)
    K = gp.kernel_matrix("rbf", np.zeros((2, 1)), lengthscale=np.float64(0.4))
    np.testing.assert_array_equal(K, gp.kernel_matrix("rbf", np.zeros((2, 1)), lengthscale=0.4))
    aniso = gp.GaussianProcess("rbf", dim=2, lengthscale=np.array([0.5, 2.0], dtype=np.float32))
    np.testing.assert_array_equal(aniso.kernel["lengthscale"], [0.5, 2.0])
    for bad in ("wide", [0.5, "a"], np.zeros((2, 2)), None):
        with pytest.raises(ValueError, match="lengthscale: expected a number or one number per "
                                             "dimension"):
            gp.GaussianProcess("rbf", dim=2, lengthscale=bad)
    with pytest.raises(ValueError, match="y: expected a number or one number per point"):
        gp.GaussianProcess("rbf", dim=1).add(np.array([0.2]), "1.5")


def test_run_agent_refuses_a_non_integer_for_an_integer_env_key():
    with pytest.raises(ValueError, match=r"config key 'env.size': expected a non-negative "
                                         r"integer, got '5.5'"):
        tabular.run_agent("deepsea", "psrl", 2, env_params={"size": 5.5})
    with pytest.raises(ValueError, match=r"config key 'env.seed': expected a non-negative "
                                         r"integer, got '-1'"):
        tabular.run_agent("garnet", "psrl", 2, env_params={"seed": -1})
    with pytest.raises(ValueError, match=r"config key 'env.randomize_actions': expected true or "
                                         r"false, got 'maybe'"):
        tabular.run_agent("deepsea", "psrl", 2, env_params={"randomize_actions": "maybe"})
    plain = tabular.run_agent("deepsea", "psrl", 5, env_params={"size": 6, "gamma": 0.9})
    numpy = tabular.run_agent("deepsea", "psrl", 5,
                              env_params={"size": np.int64(6), "gamma": np.float64(0.9)})
    assert plain == numpy


def test_load_run_refuses_a_truncated_row_as_the_cli_does(tmp_path):
    (tmp_path / "config.yaml").write_text("experiment: deep\nagent: {name: sac}\n")
    (tmp_path / "eval.csv").write_text("step,episode,return\n150,0,-12.5\n300,0,-3.25\n")
    run = maxinfo.deep.load_run(tmp_path)
    np.testing.assert_array_equal(run["eval"]["return"], [-12.5, -3.25])
    (tmp_path / "eval.csv").write_text("step,episode,return\n150,0,-12.5\n300,0\n")
    with pytest.raises(ValueError, match=r"eval.csv:3: expected 3 fields, found 2"):
        maxinfo.deep.load_run(tmp_path)
