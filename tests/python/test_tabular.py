"""maxinfo.tabular: the solvers against numpy, the checks and agents against the CLI."""
import numpy as np
import pytest

from conftest import read_csv
from maxinfo import tabular


def random_mdp(S=12, A=3, gamma=0.9, seed=0):
    rng = np.random.default_rng(seed)
    P = rng.uniform(size=(S, A, S)) * (rng.uniform(size=(S, A, S)) < 0.4)
    P[:, :, 0] += 1e-3  # no empty row
    P /= P.sum(axis=2, keepdims=True)
    R = rng.normal(size=(S, A))
    return P, R, gamma, rng.uniform(size=(S, A))


def numpy_soft_vi(P, R, gamma, alpha, beta, bonus, tol=1e-13):
    """Q = R + γ P V with V(s) = α log Σ_a exp((Q + βI)/α), iterated to a fixed point."""
    Q = np.zeros_like(R)
    while True:
        X = (Q + beta * bonus) / alpha
        m = X.max(axis=1, keepdims=True)
        V = alpha * (m[:, 0] + np.log(np.exp(X - m).sum(axis=1)))
        Qn = R + gamma * P @ V
        if np.abs(Qn - Q).max() < tol:
            return Qn, V
        Q = Qn


def test_soft_value_iteration_matches_numpy_to_1e_10():
    P, R, gamma, bonus = random_mdp()
    mdp = tabular.MDP(P, R, gamma)
    assert (mdp.num_states, mdp.num_actions, mdp.gamma) == (12, 3, 0.9)
    np.testing.assert_allclose(mdp.P, P, atol=1e-15)
    out = tabular.soft_value_iteration(mdp, alpha=0.2, beta=0.7, bonus=bonus, tolerance=1e-12)
    Q, V = numpy_soft_vi(P, R, gamma, 0.2, 0.7, bonus)
    assert out["converged"]
    assert np.abs(out["Q"] - Q).max() < 1e-10
    assert np.abs(out["V"] - V).max() < 1e-10
    pi = np.exp((Q + 0.7 * bonus - (Q + 0.7 * bonus).max(1, keepdims=True)) / 0.2)
    np.testing.assert_allclose(out["pi"], pi / pi.sum(1, keepdims=True), atol=1e-9)
    # the trace shrinks geometrically at rate γ or faster
    trace = out["trace"]
    assert len(trace) == out["iterations"] and trace[-1] < 1e-11
    assert np.all(trace[1:] <= gamma * trace[:-1] + 1e-13)  # + a few ulps of |Q| ~ 10
    # policy iteration reaches the same fixed point
    pit = tabular.soft_policy_iteration(mdp, alpha=0.2, beta=0.7, bonus=bonus)
    assert pit["converged"] and np.abs(pit["Q"] - Q).max() < 1e-9


def test_hard_optimality_at_alpha_zero_and_sparse_input():
    P, R, gamma, _ = random_mdp(S=6, A=2, seed=3)
    # a scipy.sparse-like CSR matrix of shape (S*A, S)
    class Csr:
        def __init__(self, dense):
            rows = dense.reshape(-1, dense.shape[-1])
            self.shape = rows.shape
            self.indptr, self.indices, self.data = [0], [], []
            for r in rows:
                nz = np.nonzero(r)[0]
                self.indices += list(nz)
                self.data += list(r[nz])
                self.indptr.append(len(self.indices))
            self.indptr, self.indices = np.array(self.indptr), np.array(self.indices)
            self.data = np.array(self.data)

        def tocsr(self):
            return self

        def sort_indices(self):
            pass

    hard = tabular.soft_value_iteration(tabular.MDP(Csr(P), R, gamma), alpha=0.0)
    Q = np.zeros_like(R)
    for _ in range(2000):
        Q = R + gamma * P @ Q.max(axis=1)
    assert np.abs(hard["Q"] - Q).max() < 1e-9
    assert set(np.unique(hard["pi"])) <= {0.0, 1.0}


@pytest.mark.parametrize("P, R, gamma, key", [
    (np.ones((2, 2, 3)) / 3, np.zeros((2, 2)), 0.9, "P: expected shape"),
    (np.full((2, 1, 2), np.nan), np.zeros((2, 1)), 0.9, "must be finite"),
    (np.array([[[1.5, -0.5]], [[0.5, 0.5]]]), np.zeros((2, 1)), 0.9, r"P\[0, 0, 0\] = 1.5"),
    (np.array([[[0.5, 0.5]], [[0.5, 0.5]]]), np.array([[np.nan], [0]]), 0.9, "R: every reward"),
    (np.array([[[0.5, 0.5]], [[0.5, 0.5]]]), np.zeros((2, 1)), 1.0, "gamma"),
    (np.array([[[0.5, 0.4]], [[0.5, 0.5]]]), np.zeros((2, 1)), 0.9, "sum"),
])
def test_bad_mdps_raise_value_error_naming_the_argument(P, R, gamma, key):
    with pytest.raises(ValueError, match=key):
        tabular.MDP(P, R, gamma)


def test_bad_solver_input_raises_value_error():
    P, R, gamma, _ = random_mdp(S=3, A=2)
    mdp = tabular.MDP(P, R, gamma)
    with pytest.raises(ValueError, match="bonus: expected shape"):
        tabular.soft_value_iteration(mdp, alpha=0.1, beta=1.0, bonus=np.ones((2, 2)))
    with pytest.raises(ValueError, match="alpha"):
        tabular.soft_value_iteration(mdp, alpha=-1.0)
    with pytest.raises(ValueError, match="unknown"):
        tabular.make_environment("nowhere")
    with pytest.raises(ValueError, match="unknown agent 'sarsa'"):
        tabular.run_agent("riverswim", "sarsa", 5)


def test_misspelt_names_and_keys_raise_with_the_closest_one():
    # the CLI's one wording for an unknown name: the closest name, then every known one
    with pytest.raises(ValueError, match="unknown agent 'psrll'; did you mean 'psrl'"):
        tabular.run_agent("riverswim", "psrll", 5)
    with pytest.raises(ValueError, match="unknown environment 'deepse'; did you mean 'deepsea'"):
        tabular.make_environment("deepse")
    with pytest.raises(ValueError, match="config key 'env': unknown key 'sizee'; did you mean "
                                         r"'size'\? known: size, actions"):
        tabular.run_agent("riverswim", "psrl", 5, env_params={"sizee": 3})
    with pytest.raises(ValueError, match="config key 'agent.psrl': unknown key 'priorr'; did you "
                                         "mean 'prior'"):
        tabular.run_agent("riverswim", "psrl", 5, options={"priorr": 1})
    with pytest.raises(ValueError, match="config key 'agent.eps-maxinfo.hold': expected an "
                                         r"integer in \[1, 1000000000000\], got '2.5'"):
        tabular.run_agent("riverswim", "eps-maxinfo", 5, options={"hold": 2.5})


def test_check_theorem_gives_the_cli_checks(cli, tmp_path):
    cli("tabular", "check", "--quiet", "--env", "riverswim", "--out", tmp_path / "c")
    rows = read_csv(tmp_path / "c" / "checks.csv")
    env = tabular.make_environment("riverswim", gamma=0.9)
    got = tabular.check_theorem(env["mdp"], alpha=0.1, beta=0.5)
    assert [r["check"] for r in got] == rows["check"]
    assert [r["measured"] for r in got] == [float(v) for v in rows["measured"]]
    assert [str(r["pass"]).lower() for r in got] == [v.lower() for v in rows["pass"]]
    assert all(r["pass"] for r in got)


def test_run_agent_gives_the_cli_episodes(cli, tmp_path):
    cli("tabular", "run", "--quiet", "--env", "deepsea", "--set", "agents=[maxinfo-soft, psrl]",
        "--set", "episodes=40", "--set", "replicates=2", "--set", "seed=3",
        "--out", tmp_path / "t")
    rows = read_csv(tmp_path / "t" / "episodes.csv")
    for index, agent in enumerate(["maxinfo-soft", "psrl"]):
        for rep in (0, 1):
            got = tabular.run_agent("deepsea", agent, 40, seed=3, replicate=rep,
                                    agent_index=index)
            want = [float(v) for a, r, v in zip(rows["agent"], rows["replicate"], rows["return"])
                    if a == agent and r == str(rep)]
            assert got["returns"] == want, (agent, rep)
    names = [a["name"] for a in tabular.list_agents()]
    assert names == ["q-learning", "soft-q", "maxinfo-soft", "eps-maxinfo", "psrl", "ucbvi"]
