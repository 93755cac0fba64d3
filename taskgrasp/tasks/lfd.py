"""Force + motion learning from demonstration (dissertation 3.1): the fingertip-force GLS
estimator (eq. 3.1), a Gaussian mixture over (time, motion, force) (eqs. 3.2-3.4) and Gaussian
mixture regression (GMR) of the expected motion and force over time (Fig. 9).

GMR (Calinon's formulation, the dissertation's ref. [70]) conditions the joint mixture on the
input ``t``: with blocks ``mu_k = (mu_t, mu_o)`` and ``Sigma_k = [[S_tt, S_to], [S_ot, S_oo]]``,

- responsibility ``h_k(t) = pi_k N(t; mu_t, S_tt) / sum_j pi_j N(t; mu_t,j, S_tt,j)``;
- component mean ``m_k(t) = mu_o + S_ot S_tt^-1 (t - mu_t)`` and covariance
  ``C_k = S_oo - S_ot S_tt^-1 S_to``;
- ``E[o | t] = sum_k h_k m_k``, ``Cov[o | t] = sum_k h_k (C_k + m_k m_k^T) - E E^T`` (the
  exact conditional moments of the mixture: law of total covariance).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import linalg
from scipy.special import logsumexp

__all__ = ["GMM", "fit_gmm", "gls_force", "gmr"]


def gls_force(h, a, B, Sigma, *, return_cov: bool = False):
    """Generalised least-squares estimate of the fingertip force (eq. 3.1).

    ``f = (B^T Sigma^-1 B)^-1 B^T Sigma^-1 (h - a)``: the linear model ``h = a + B f + e``,
    ``e ~ N(0, Sigma)``, of the fingernail colour readings.

    Parameters
    ----------
    h : (m,) or (n, m) array
        Readings (one image's pixel colours per row).
    a : (m,) array
        Reading at zero force.
    B : (m, d) or (m,) array
        Sensitivity of the readings to the force (d = 1..3 components, N^-1).
    Sigma : (m, m) array
        Covariance of the reading noise (symmetric positive definite).
    return_cov : bool
        Also return the estimate's covariance ``(B^T Sigma^-1 B)^-1`` (d, d), N^2.

    Returns
    -------
    f : (d,) or (n, d) array, N
    cov : (d, d) array, only with ``return_cov``
    """
    B = np.asarray(B, float)
    B = B[:, None] if B.ndim == 1 else B  # one force component
    if B.ndim != 2:
        raise ValueError(f"gls_force: B must be (m, d), found shape {B.shape}")
    m, d = B.shape
    a = np.asarray(a, float)
    h = np.asarray(h, float)
    Sigma = np.asarray(Sigma, float)
    if a.shape != (m,) or h.shape[-1] != m or Sigma.shape != (m, m):
        raise ValueError(
            f"gls_force: expected h (..., {m}), a ({m},), Sigma ({m}, {m}) for B {B.shape}; "
            f"found h {h.shape}, a {a.shape}, Sigma {Sigma.shape}"
        )
    if d > m:
        raise ValueError(f"gls_force: B {B.shape} has more force components than readings")
    try:
        L = linalg.cholesky(Sigma, lower=True)
    except linalg.LinAlgError:
        raise ValueError("gls_force: Sigma must be symmetric positive definite") from None
    # whiten: with L L^T = Sigma, L^-1 e has identity covariance -> ordinary least squares
    Bw = linalg.solve_triangular(L, B, lower=True)
    rw = linalg.solve_triangular(L, np.atleast_2d(h - a).T, lower=True)
    info = Bw.T @ Bw
    f = linalg.solve(info, Bw.T @ rw, assume_a="pos").T
    f = f[0] if h.ndim == 1 else f
    return (f, linalg.inv(info)) if return_cov else f


@dataclass(frozen=True)
class GMM:
    """A Gaussian mixture in data units: ``weights`` (K,), ``means`` (K, D), ``covariances``
    (K, D, D); ``columns`` names the D dimensions (the first is the GMR input, time)."""

    weights: np.ndarray
    means: np.ndarray
    covariances: np.ndarray
    columns: tuple[str, ...] = ()

    def responsibilities(self, X) -> np.ndarray:
        """(n, K) posterior probabilities of the components for rows ``X`` (n, D)."""
        X = np.atleast_2d(np.asarray(X, float))
        logp = np.column_stack([
            np.log(w) + _log_normal(X, mu, S)
            for w, mu, S in zip(self.weights, self.means, self.covariances, strict=True)
        ])  # fmt: skip
        return np.exp(logp - logsumexp(logp, axis=1, keepdims=True))


def _log_normal(X, mu, S) -> np.ndarray:
    L = linalg.cholesky(S, lower=True)
    z = linalg.solve_triangular(L, (X - mu).T, lower=True)
    return -0.5 * (z * z).sum(0) - np.log(np.diag(L)).sum() - 0.5 * len(mu) * np.log(2 * np.pi)


def fit_gmm(
    X,
    k: int = 4,
    *,
    seed: int = 0,
    columns: tuple[str, ...] = (),
    init: str = "best",
    n_init: int = 5,
    reg_covar: float = 1e-6,
    max_iter: int = 500,
) -> GMM:
    """Fit a K-component full-covariance Gaussian mixture by EM (scikit-learn) to rows ``X``.

    The data are standardised per column for EM (so metres, newtons and seconds weigh alike)
    and the fitted mixture is mapped back to data units exactly (an affine map of a Gaussian).

    Parameters
    ----------
    X : (n, D) array
        Rows ``(t, motion..., force...)``; column 0 is time.
    k : int
        Components (4 in the dissertation: grasp, lift, place, release).
    seed : int
        EM's random state.
    columns : tuple of str
        Names of the D columns.
    init : {"best", "time", "kmeans"}
        "time": EM from initial means = the data means in ``k`` equal-count time slices
        (components start as consecutive stages); "kmeans": scikit-learn's k-means
        initialisation, ``n_init`` restarts; "best": both, keeping the fit of highest
        likelihood (EM only finds local maxima).
    n_init : int
        k-means restarts.
    reg_covar : float
        Added to the standardised covariances' diagonal (numerical floor).
    max_iter : int

    Returns
    -------
    GMM
        Components sorted by their mean time.
    """
    from sklearn.mixture import GaussianMixture

    X = np.asarray(X, float)
    if X.ndim != 2 or len(X) < 2 * k or not np.isfinite(X).all():
        raise ValueError(f"fit_gmm: expected a finite (n >= {2 * k}, D) array, found {X.shape}")
    if init not in ("best", "time", "kmeans"):
        raise ValueError(f"fit_gmm: init must be 'best', 'time' or 'kmeans', found {init!r}")
    loc, scale = X.mean(0), X.std(0)
    scale[scale == 0] = 1.0
    Z = (X - loc) / scale
    common = dict(covariance_type="full", random_state=seed, reg_covar=reg_covar,
                  max_iter=max_iter)  # fmt: skip
    fits = []
    if init in ("best", "time"):
        order = np.argsort(Z[:, 0], kind="stable")
        means0 = np.stack([Z[s].mean(0) for s in np.array_split(order, k)])
        fits.append(GaussianMixture(k, means_init=means0, **common).fit(Z))
    if init in ("best", "kmeans"):
        fits.append(GaussianMixture(k, n_init=n_init, **common).fit(Z))
    gm = max(fits, key=lambda g: g.score(Z))  # highest mean log-likelihood
    means = gm.means_ * scale + loc
    covs = gm.covariances_ * np.outer(scale, scale)
    idx = np.argsort(means[:, 0])
    return GMM(gm.weights_[idx], means[idx], covs[idx], tuple(columns))


def gmr(gmm: GMM, t, inputs=(0,)) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Gaussian mixture regression: the mixture's conditional of the outputs given ``inputs``.

    Parameters
    ----------
    gmm : GMM
    t : (T,) or (T, len(inputs)) array
        Query values of the input dimensions (time, s).
    inputs : tuple of int
        Input dimensions (default 0 = time); the outputs are all other dimensions, in order.

    Returns
    -------
    mean : (T, D_o) array
        ``E[o | t]``.
    cov : (T, D_o, D_o) array
        ``Cov[o | t]``.
    h : (T, K) array
        Component responsibilities at each query.
    """
    inputs = list(inputs)
    D = gmm.means.shape[1]
    outs = [j for j in range(D) if j not in inputs]
    T_ = np.asarray(t, float).reshape(len(np.atleast_1d(t)), len(inputs))
    logp, cm, cc = [], [], []
    for w, mu, S in zip(gmm.weights, gmm.means, gmm.covariances, strict=True):
        S_ii = S[np.ix_(inputs, inputs)]
        S_oi = S[np.ix_(outs, inputs)]
        gain = linalg.solve(S_ii, S_oi.T, assume_a="pos").T  # S_oi S_ii^-1
        logp.append(np.log(w) + _log_normal(T_, mu[inputs], S_ii))
        cm.append(mu[outs] + (T_ - mu[inputs]) @ gain.T)
        cc.append(S[np.ix_(outs, outs)] - gain @ S_oi.T)
    logp = np.column_stack(logp)
    h = np.exp(logp - logsumexp(logp, axis=1, keepdims=True))
    cm, cc = np.stack(cm, 1), np.stack(cc)  # (T, K, D_o), (K, D_o, D_o)
    mean = np.einsum("tk,tko->to", h, cm)
    second = np.einsum("tk,kop->top", h, cc) + np.einsum("tk,tko,tkp->top", h, cm, cm)
    cov = second - np.einsum("to,tp->top", mean, mean)
    return mean, cov, h
