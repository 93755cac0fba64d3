"""Robust expected quality under contact uncertainty (Monte Carlo, Dex-Net style).

Each sample perturbs every contact independently:

* position: ``p + sigma_p * z_t`` with ``z_t`` a standard normal 3-vector projected onto the
  contact's tangent plane (the finger lands elsewhere on the surface; there is no mesh here, so
  the point is not re-projected onto a curved surface), metres;
* normal: ``normalize(n + sigma_n * z_t')`` with another tangent-plane normal draw (a tilt of
  about ``sigma_n`` radians per tangent axis);
* friction: ``mu * exp(sigma_mu * z)`` (log-normal, relative spread ``sigma_mu``; stays > 0).

All draws come from the passed-in :class:`numpy.random.Generator` and are made even when a
sigma is 0, so the same generator state gives the same samples whatever the sigmas.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ._validate import friction, points3, positive_int, unit_vectors
from .errors import DegenerateGraspError, WrenchInputError
from .grasp_matrix import _com, primitive_wrenches
from .gws import GraspWrenchSpace

__all__ = ["RobustQuality", "robust_quality"]


@dataclass(frozen=True, eq=False)
class RobustQuality:
    """Monte Carlo summary of a quality under contact noise.

    Attributes
    ----------
    mean, std : float
        Mean and population std (ddof = 0) of the finite sample values; NaN if none is finite.
    fraction_force_closure : float
        Fraction of all samples whose L1 GWS is force closure (degenerate samples count as not).
    n_samples : int
    n_degenerate : int
        Samples whose GWS could not be built (DegenerateGraspError); their value is NaN.
    n_finite : int
        Samples with a finite value (the ones ``mean`` and ``std`` summarise; e.g. an
        infinite ``k_min`` is counted here as not finite).
    values : ndarray, shape (n_samples,)
        The quality of every sample (NaN for degenerate ones).
    """

    mean: float
    std: float
    fraction_force_closure: float
    n_samples: int
    n_degenerate: int
    n_finite: int
    values: np.ndarray


def robust_quality(
    points,
    normals,
    *,
    quality: Callable[[GraspWrenchSpace], float],
    rng: np.random.Generator,
    char_length: float,
    n_samples: int = 100,
    position_sigma: float = 0.0,
    normal_sigma: float = 0.0,
    friction_sigma: float = 0.0,
    com=(0.0, 0.0, 0.0),
    mu=1.0,
    m: int = 8,
    torsional_friction: float | None = None,
    norm: str = "l1",
    check_inward: bool = True,
) -> RobustQuality:
    """Expected quality of a grasp under contact position, normal and friction noise.

    Parameters
    ----------
    points, normals : array_like, shape (n, 3)
        Nominal contact points (m) and inward unit normals, object frame.
    quality : callable
        ``quality(gws) -> float``, e.g. ``METRICS["epsilon_l1"]`` or
        ``functools.partial(task_coverage, wrenches=W, k=k)``.
    rng : numpy.random.Generator
        Source of every draw (seeded by the caller).
    char_length : float
        Torque scale (m).
    n_samples : int
        Monte Carlo samples (>= 1).
    position_sigma : float
        Std of the tangential position noise, metres (>= 0).
    normal_sigma : float
        Std of the normal tilt, radians (>= 0).
    friction_sigma : float
        Log-std of the multiplicative friction noise (>= 0).
    com, mu, m, torsional_friction, check_inward
        As in :func:`~taskgrasp.wrench.grasp_matrix.primitive_wrenches` (``mu`` nominal).
    norm : {"l1", "linf"}
        GWS passed to ``quality``.

    Returns
    -------
    RobustQuality
    """
    if not isinstance(rng, np.random.Generator):
        raise WrenchInputError(
            f"rng: expected a numpy.random.Generator; found {type(rng).__name__}. "
            "Pass np.random.default_rng(seed)."
        )
    p = points3(points)
    n = unit_vectors(normals, "normals", normalize=False, n=len(p))
    mus = friction(mu, len(p))
    S = positive_int(n_samples, "n_samples", minimum=1)
    sig = {
        "position_sigma": position_sigma,
        "normal_sigma": normal_sigma,
        "friction_sigma": friction_sigma,
    }
    for name, v in sig.items():
        if not np.isfinite(v) or v < 0:
            raise WrenchInputError(f"{name}: expected a finite value >= 0; found {v!r}.")
    c = _com(com)
    zp = rng.standard_normal((S, len(p), 3))
    zn = rng.standard_normal((S, len(p), 3))
    zm = rng.standard_normal((S, len(p)))
    proj = np.eye(3)[None] - n[:, :, None] * n[:, None, :]  # (n, 3, 3) tangent projectors
    values = np.full(S, np.nan)
    fc = np.zeros(S, dtype=bool)
    n_deg = 0
    for s in range(S):
        ps = p + position_sigma * np.einsum("nij,nj->ni", proj, zp[s])
        ns = n + normal_sigma * np.einsum("nij,nj->ni", proj, zn[s])
        ns /= np.linalg.norm(ns, axis=1, keepdims=True)
        ms = mus * np.exp(friction_sigma * zm[s])
        try:
            w = primitive_wrenches(
                ps,
                ns,
                char_length=char_length,
                com=c,
                mu=ms,
                m=m,
                torsional_friction=torsional_friction,
                check_inward=check_inward,
            )
            g1 = GraspWrenchSpace.from_primitive_wrenches(w, norm="l1", char_length=char_length)
            fc[s] = g1.force_closure
            values[s] = float(quality(g1.with_norm(norm)))
        except DegenerateGraspError:
            n_deg += 1
    finite = values[np.isfinite(values)]
    return RobustQuality(
        mean=float(np.mean(finite)) if len(finite) else float("nan"),
        std=float(np.std(finite)) if len(finite) else float("nan"),
        fraction_force_closure=float(np.mean(fc)),
        n_samples=S,
        n_degenerate=n_deg,
        n_finite=len(finite),
        values=values,
    )
