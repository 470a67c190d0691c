"""maxinfo.gp against closed forms."""
import numpy as np
import pytest

from maxinfo import gp


def rbf(A, B, ell, s2):
    d = A[:, None, :] - B[None, :, :]
    return s2 * np.exp(-0.5 * (d**2).sum(-1) / ell**2)


def test_predict_matches_the_closed_form_posterior():
    X = np.array([[0.1, 0.2], [0.5, 0.9], [0.8, 0.3]])
    y = np.array([0.3, -1.0, 0.7])
    Xs = np.array([[0.2, 0.2], [0.6, 0.6], [0.9, 0.1], [0.5, 0.9]])
    ell, s2, noise = 0.3, 1.5, 0.01
    g = gp.GaussianProcess("rbf", dim=2, lengthscale=ell, outputscale=s2, noise_variance=noise)
    g.add(X, y)
    mean, var = g.predict(Xs)
    K = rbf(X, X, ell, s2) + noise * np.eye(3)
    ks = rbf(Xs, X, ell, s2)
    np.testing.assert_allclose(mean, ks @ np.linalg.solve(K, y), rtol=0, atol=1e-12)
    np.testing.assert_allclose(var, s2 - np.einsum("ij,ji->i", ks, np.linalg.solve(K, ks.T)),
                               rtol=0, atol=1e-12)
    _, pvar = g.predict(Xs, include_noise=True)
    np.testing.assert_allclose(pvar, var + noise, atol=1e-15)
    # one point at a time gives the same posterior
    h = gp.GaussianProcess("rbf", dim=2, lengthscale=ell, outputscale=s2, noise_variance=noise)
    for x, v in zip(X, y):
        h.add(x, float(v))
    np.testing.assert_allclose(h.predict(Xs)[0], mean, atol=1e-12)
    assert g.size == 3 and g.dim == 2
    np.testing.assert_array_equal(g.inputs, X)


def test_information_gain_is_half_log_det():
    X = np.linspace(0, 1, 7)[:, None]
    got = gp.information_gain(X, kernel="matern52", lengthscale=0.4, outputscale=2.0,
                              noise_variance=0.05)
    K = gp.kernel_matrix("matern52", X, lengthscale=0.4, outputscale=2.0)
    assert got == pytest.approx(0.5 * np.linalg.slogdet(np.eye(7) + K / 0.05)[1], abs=1e-12)
    assert set(gp.kernel_names()) == {"rbf", "matern12", "matern32", "matern52"}


def test_fitting_raises_the_marginal_likelihood():
    rng = np.random.default_rng(0)
    X = rng.uniform(size=(40, 1))
    y = np.sin(6 * X[:, 0]) + 0.1 * rng.standard_normal(40)
    g = gp.GaussianProcess("rbf", dim=1, lengthscale=3.0, noise_variance=1.0)
    g.add(X, y)
    before = g.log_marginal_likelihood()
    fit = g.fit_hyperparameters(restarts=3, seed=1)
    assert fit["log_likelihood"] == pytest.approx(g.log_marginal_likelihood(), abs=1e-9)
    assert fit["log_likelihood"] > before + 10
    assert 0.05 < fit["lengthscale"][0] < 1.0


@pytest.mark.parametrize("make, key", [
    (lambda: gp.GaussianProcess("rbf", dim=2).add(np.array([[0.1, np.nan]]), [1.0]), "x"),
    (lambda: gp.GaussianProcess("rbf", dim=2).add(np.zeros((2, 3)), [1.0, 2.0]), "x"),
    (lambda: gp.GaussianProcess("rbf", dim=2).add(np.zeros((2, 2)), [1.0]), "y"),
    (lambda: gp.GaussianProcess("wavelet", dim=1), "wavelet"),
    (lambda: gp.GaussianProcess("rbf", dim=1, noise_variance=-1.0), "noise"),
    (lambda: gp.GaussianProcess("rbf", dim=1).fit_hyperparameters(), "no data"),
])
def test_bad_input_raises_value_error_naming_it(make, key):
    with pytest.raises(ValueError, match=key):
        make()
