"""Force + motion LfD: the GLS force estimator (eq. 3.1), GMM fitting and GMR against analytic
cases, and the simulated pick-and-place demonstrations."""

from __future__ import annotations

import numpy as np
import pytest

from taskgrasp.tasks.lfd import GMM, fit_gmm, gls_force, gmr


def _spd(rng, m):
    A = rng.normal(size=(m, m))
    return A @ A.T / m + 0.1 * np.eye(m)


# -- GLS (eq. 3.1) ------------------------------------------------------------------------


def test_gls_recovers_a_known_force_from_noisy_readings():
    rng = np.random.default_rng(0)
    m, f_true = 40, np.array([1.5, -0.4, 2.2])  # N
    B, a, Sigma = rng.normal(size=(m, 3)), rng.normal(size=m), _spd(rng, m)
    L = np.linalg.cholesky(Sigma)
    n = 4000
    h = a + f_true @ B.T + rng.normal(size=(n, m)) @ L.T
    f, cov = gls_force(h, a, B, Sigma, return_cov=True)
    # unbiased, with the predicted covariance (B^T Sigma^-1 B)^-1
    np.testing.assert_allclose(f.mean(0), f_true, atol=5 * np.sqrt(np.diag(cov) / n).max())
    np.testing.assert_allclose(np.cov(f.T), cov, rtol=0.1, atol=0.1 * np.abs(cov).max())
    # GLS beats ordinary least squares when the noise is correlated (Gauss-Markov)
    ols = np.linalg.lstsq(B, (h - a).T, rcond=None)[0].T
    assert np.trace(np.cov(f.T)) < 0.9 * np.trace(np.cov(ols.T))


def test_gls_equals_eigen_whitened_lstsq():
    # an independent route: whiten with Sigma^(-1/2) from an eigendecomposition, then lstsq
    rng = np.random.default_rng(1)
    m = 12
    B, a, Sigma = rng.normal(size=(m, 2)), rng.normal(size=m), _spd(rng, m)
    h = rng.normal(size=(5, m))
    vals, vecs = np.linalg.eigh(Sigma)
    W = vecs @ np.diag(vals**-0.5) @ vecs.T
    expected = np.linalg.lstsq(W @ B, W @ (h - a).T, rcond=None)[0].T
    np.testing.assert_allclose(gls_force(h, a, B, Sigma), expected, atol=1e-10)
    np.testing.assert_allclose(gls_force(h[0], a, B, Sigma), expected[0], atol=1e-10)
    # one force component: the weighted mean formula
    b = B[:, :1]
    Si = np.linalg.inv(Sigma)
    closed = (b.T @ Si @ (h[0] - a)) / (b.T @ Si @ b).item()
    np.testing.assert_allclose(gls_force(h[0], a, b, Sigma), closed, atol=1e-10)
    np.testing.assert_allclose(gls_force(h[0], a, b[:, 0], Sigma), closed, atol=1e-10)


def test_gls_bad_input_is_named():
    with pytest.raises(ValueError, match="positive definite"):
        gls_force(np.zeros(3), np.zeros(3), np.ones((3, 1)), -np.eye(3))
    with pytest.raises(ValueError, match="expected h"):
        gls_force(np.zeros(4), np.zeros(3), np.ones((3, 1)), np.eye(3))


# -- GMR ----------------------------------------------------------------------------------


def test_gmr_of_one_gaussian_is_its_exact_conditional():
    rng = np.random.default_rng(2)
    mu, S = rng.normal(size=4), _spd(rng, 4)
    g = GMM(np.array([1.0]), mu[None], S[None])
    t = np.linspace(-2, 2, 7)
    mean, cov, h = gmr(g, t)
    # independently, from the precision matrix: E[o|t] = mu_o - P_oo^-1 P_ot (t - mu_t)
    P = np.linalg.inv(S)
    P_oo, P_ot = P[1:, 1:], P[1:, :1]
    expected = mu[1:] - (np.linalg.solve(P_oo, P_ot) @ (t - mu[0])[None]).T
    np.testing.assert_allclose(mean, expected, atol=1e-12)
    np.testing.assert_allclose(cov, np.broadcast_to(np.linalg.inv(P_oo), cov.shape), atol=1e-12)
    np.testing.assert_allclose(h, 1.0)


def test_gmr_of_a_linear_gaussian_is_linear_regression():
    # samples of o = 2 - 0.5 t + N(0, 0.3^2): a fitted single Gaussian's GMR = the OLS line
    rng = np.random.default_rng(3)
    t = rng.uniform(0, 4, 20000)
    o = 2 - 0.5 * t + rng.normal(0, 0.3, t.size)
    X = np.column_stack([t, o])
    g = fit_gmm(X, k=1, reg_covar=1e-12)
    mean, cov, _ = gmr(g, np.array([0.0, 4.0]))
    slope, icpt = np.polyfit(t, o, 1)
    np.testing.assert_allclose(mean[:, 0], [icpt, icpt + 4 * slope], atol=1e-6)
    np.testing.assert_allclose(np.sqrt(cov[:, 0, 0]), 0.3, rtol=0.02)


def test_gmr_far_apart_components_reproduce_each_conditional():
    rng = np.random.default_rng(4)
    mus = np.array([[0.0, 1.0, -1.0], [100.0, 3.0, 2.0]])
    Ss = np.stack([_spd(rng, 3), _spd(rng, 3)])
    g = GMM(np.array([0.3, 0.7]), mus, Ss)
    for k, tk in ((0, np.array([-0.5, 0.0, 0.7])), (1, np.array([99.0, 100.5]))):
        mean, cov, h = gmr(g, tk)
        one = GMM(np.array([1.0]), mus[k : k + 1], Ss[k : k + 1])
        m1, c1, _ = gmr(one, tk)
        np.testing.assert_allclose(h[:, k], 1.0, atol=1e-12)
        np.testing.assert_allclose(mean, m1, atol=1e-9)
        np.testing.assert_allclose(cov, c1, atol=1e-9)


def test_gmr_mixture_moments_match_monte_carlo():
    # between two overlapping components the conditional is a true mixture (not either one)
    rng = np.random.default_rng(5)
    mus = np.array([[0.0, 0.0], [1.0, 3.0]])
    Ss = np.array([[[0.5, 0.2], [0.2, 0.3]], [[0.5, -0.1], [-0.1, 0.2]]])
    w = np.array([0.4, 0.6])
    n = 400_000
    comp = rng.choice(2, n, p=w)
    X = np.stack([rng.multivariate_normal(mus[k], Ss[k], n) for k in range(2)])[comp, np.arange(n)]
    t0 = 0.5
    near = np.abs(X[:, 0] - t0) < 0.01
    mean, cov, _ = gmr(GMM(w, mus, Ss), np.array([t0]))
    o = X[near, 1]
    assert abs(mean[0, 0] - o.mean()) < 5 * o.std() / np.sqrt(near.sum())
    assert cov[0, 0, 0] == pytest.approx(o.var(), rel=0.05)


def test_fit_gmm_is_unit_equivariant_and_time_ordered():
    rng = np.random.default_rng(6)
    S = np.diag([0.1, 0.01, 0.2])
    X = np.concatenate([rng.multivariate_normal([3.0, 0.0, 1.0], S, 300),
                        rng.multivariate_normal([1.0, 0.2, 4.0], S, 300)])  # fmt: skip
    g = fit_gmm(X, k=2, seed=0)
    assert g.means[0, 0] < g.means[1, 0]  # sorted by time
    np.testing.assert_allclose(g.means, [[1.0, 0.2, 4.0], [3.0, 0.0, 1.0]], atol=0.1)
    np.testing.assert_allclose(g.weights, 0.5, atol=1e-6)
    s = np.array([1.0, 1000.0, 0.001])  # the same data in other units
    gs = fit_gmm(X * s, k=2, seed=0)
    np.testing.assert_allclose(gs.means, g.means * s, rtol=1e-5)
    np.testing.assert_allclose(gs.covariances, g.covariances * np.outer(s, s), rtol=1e-4)
    with pytest.raises(ValueError, match="finite"):
        fit_gmm(np.full((20, 3), np.nan), k=2)


# -- simulated pick and place ---------------------------------------------------------------


@pytest.mark.slow
def test_pick_place_demo_physics_and_phases():
    from taskgrasp.models.objects import get_object
    from taskgrasp.tasks.pick_place import pick_place_demos

    (d,) = pick_place_demos(1, np.random.default_rng(0), dt=2e-3)
    m = get_object("mug").mass
    assert list(np.unique(d.phase)) == [0, 1, 2, 3] and np.all(np.diff(d.phase) >= 0)
    z0 = d.position[0, 2]
    assert d.position[:, 2].max() - z0 == pytest.approx(d.draw["height"], abs=0.005)
    assert d.position[-1, 0] - d.position[0, 0] == pytest.approx(d.draw["distance"], abs=0.005)
    # carried at the top (horizontal transfer) the hand holds the weight; at rest on the table
    # the demonstrator still compensates most of it and the table carries the rest
    top = (d.phase == 2) & (d.position[:, 2] > z0 + d.draw["height"] - 1e-3)
    assert top.sum() > 10
    assert np.median(d.load_force[top, 2]) == pytest.approx(m * 9.81, rel=0.01)
    assert 0.6 * m * 9.81 < d.load_force[5, 2] < m * 9.81
    # lifting off accelerates up: the load exceeds the weight during the lift
    assert d.load_force[d.phase == 1, 2].max() > 1.1 * m * 9.81
    # the grip builds up from ~0 while grasping and is released to 0 at the end
    assert d.grip_force[0] < 0.05 * d.grip_force.max() and d.grip_force[-1] == 0
    assert d.grip_force[d.phase == 1].min() > 0.5  # gripping while lifting
