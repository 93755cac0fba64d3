"""Validation of user arrays and parameters (private).

Every function returns a clean float64 array / float or raises
:class:`~taskgrasp.wrench.errors.WrenchInputError` naming the argument, the expectation, what
was found and the fix.
"""

from __future__ import annotations

import numbers

import numpy as np

from .errors import WrenchInputError

#: Normals whose length differs from 1 by more than this are rejected (unless normalised).
UNIT_ATOL = 1e-6


def float_array(x, name: str, tail: tuple[int, ...], *, allow_empty: bool = False) -> np.ndarray:
    """Return ``x`` as a finite float64 array of shape ``(n, *tail)``."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise WrenchInputError(
            f"{name}: expected a numeric array of shape (n, {', '.join(map(str, tail))}); "
            f"could not convert it ({exc})."
        ) from exc
    if a.ndim != 1 + len(tail) or a.shape[1:] != tail:
        want = "(n, " + ", ".join(map(str, tail)) + ")"
        raise WrenchInputError(
            f"{name}: expected shape {want}; found shape {a.shape}. "
            f"Stack one row per item, e.g. np.asarray(rows).reshape(-1, {tail[-1]})."
        )
    if a.shape[0] == 0 and not allow_empty:
        raise WrenchInputError(f"{name}: expected at least one row; found an empty array.")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise WrenchInputError(
            f"{name}: expected finite values; found {a[tuple(bad)]} at index {tuple(bad)}. "
            "Remove or repair NaN/inf rows before building wrenches."
        )
    return a


def points3(x, name: str = "points", *, allow_empty: bool = False) -> np.ndarray:
    """Contact points, shape ``(n, 3)``, metres, object frame."""
    return float_array(x, name, (3,), allow_empty=allow_empty)


def unit_vectors(x, name: str, *, normalize: bool, n: int | None = None) -> np.ndarray:
    """Unit 3-vectors, shape ``(n, 3)``.

    Rule: a vector whose length is within :data:`UNIT_ATOL` of 1 is divided by its length
    (a no-op up to rounding); otherwise it is rejected unless ``normalize=True``, in which case
    any vector longer than 1e-12 is divided by its length. Zero vectors are always rejected.
    """
    a = float_array(x, name, (3,), allow_empty=n == 0)
    if n is not None and a.shape[0] != n:
        raise WrenchInputError(
            f"{name}: expected {n} rows (one per contact point); found {a.shape[0]}."
        )
    lengths = np.linalg.norm(a, axis=1)
    if np.any(lengths <= 1e-12):
        i = int(np.argmax(lengths <= 1e-12))
        raise WrenchInputError(f"{name}: row {i} has zero length; a direction is required.")
    if not normalize:
        off = np.abs(lengths - 1.0) > UNIT_ATOL
        if np.any(off):
            i = int(np.argmax(off))
            raise WrenchInputError(
                f"{name}: expected unit vectors (|length - 1| <= {UNIT_ATOL:g}); row {i} has "
                f"length {lengths[i]:.9g}. Normalise them yourself or pass normalize=True."
            )
    return a / lengths[:, None]


def positive_float(x, name: str, *, allow_inf: bool = False) -> float:
    """A finite (or +inf if allowed) scalar > 0."""
    if isinstance(x, bool) or not isinstance(x, numbers.Real | np.floating | np.integer):
        raise WrenchInputError(f"{name}: expected a positive real number; found {x!r}.")
    v = float(x)
    if np.isnan(v) or v <= 0.0 or (np.isinf(v) and not allow_inf):
        kind = "a positive number" + (" (or inf)" if allow_inf else " (finite)")
        raise WrenchInputError(f"{name}: expected {kind}; found {v!r}.")
    return v


def positive_int(x, name: str, *, minimum: int) -> int:
    """An integer >= ``minimum``."""
    if isinstance(x, bool) or not isinstance(x, numbers.Integral):
        raise WrenchInputError(f"{name}: expected an integer >= {minimum}; found {x!r}.")
    if int(x) < minimum:
        raise WrenchInputError(f"{name}: expected an integer >= {minimum}; found {int(x)}.")
    return int(x)


def friction(mu, n: int, name: str = "mu") -> np.ndarray:
    """Coulomb friction coefficients, scalar or ``(n,)``, returned as ``(n,)``, all > 0."""
    a = np.asarray(mu, dtype=np.float64)
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise WrenchInputError(
            f"{name}: expected a scalar or shape ({n},) (one per contact); found shape {a.shape}."
        )
    if not np.all(np.isfinite(a)) or np.any(a <= 0.0):
        raise WrenchInputError(
            f"{name}: expected finite friction coefficients > 0; found {a.tolist()}. "
            "Frictionless (mu = 0) point contacts cannot be linearised as a pyramid."
        )
    return a


def wrenches6(x, name: str = "task_wrenches") -> np.ndarray:
    """Wrenches ``[fx, fy, fz, tx, ty, tz]``, shape ``(L, 6)``, L >= 1 (a ``(6,)`` is one row)."""
    a = x if isinstance(x, np.ndarray) else np.asarray(x)
    if a.ndim == 1 and a.shape == (6,):
        a = a[None, :]
    if a.ndim == 2 and a.shape[0] == 0:
        raise WrenchInputError(
            f"{name}: the task wrench set is empty; coverage of an empty set is undefined. "
            "Pass at least one wrench of shape (6,)."
        )
    return float_array(a, name, (6,))


def scale_k(k, name: str = "k") -> np.ndarray:
    """Scale(s) k > 0 of the unit GWS (sum of normal contact forces), as a float64 array."""
    a = np.asarray(k, dtype=np.float64)
    if not np.all(np.isfinite(a)) or np.any(a <= 0.0):
        raise WrenchInputError(
            f"{name}: expected finite scale(s) k > 0 (sum of normal contact forces, N); found "
            f"{a if a.ndim == 0 else a[~(np.isfinite(a) & (a > 0))][:3]}. "
            "k = 0 scales the GWS to the single point 0."
        )
    return a
