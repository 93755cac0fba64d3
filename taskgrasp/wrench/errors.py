"""Exceptions of :mod:`taskgrasp.wrench`.

Failure is never a score: a malformed input raises :class:`WrenchInputError`; a grasp whose
wrench space is not a full-dimensional polytope raises :class:`DegenerateGraspError` (the batch
API turns the latter into NaN metrics together with the error's ``reason``).
"""

from __future__ import annotations

__all__ = ["DegenerateGraspError", "WrenchError", "WrenchInputError", "WrenchSpaceTooLargeError"]


class WrenchError(Exception):
    """Base class of every error raised by :mod:`taskgrasp.wrench`."""


class WrenchInputError(WrenchError, ValueError):
    """A user array or parameter is malformed (shape, NaN/inf, non-unit normal, mu <= 0, ...).

    The message names the argument, what was expected, what was found and the fix.
    """


class DegenerateGraspError(WrenchError):
    """The grasp wrench space is not a full-dimensional (6-D) polytope.

    Raised for fewer than two contacts, contact sets whose primitive wrenches span fewer than
    six affine dimensions (two hard-finger contacts, collinear contacts, ...) and for qhull
    failures. No quality is defined for such a grasp; the batch API reports NaN and ``reason``.

    Parameters
    ----------
    message : str
        Human-readable explanation and fix.
    reason : str
        Short machine-readable code: ``"too_few_contacts"``, ``"rank_deficient"`` or ``"qhull"``.
    rank : int or None
        Affine rank of the wrench points, where it was computed.
    """

    def __init__(self, message: str, *, reason: str, rank: int | None = None) -> None:
        super().__init__(message)
        self.reason = reason
        self.rank = rank

    def __reduce__(self):  # keep reason/rank through pickling (process pools)
        return (_rebuild_degenerate, (str(self), self.reason, self.rank))


def _rebuild_degenerate(message: str, reason: str, rank: int | None) -> DegenerateGraspError:
    return DegenerateGraspError(message, reason=reason, rank=rank)


class WrenchSpaceTooLargeError(WrenchError):
    """The L-infinity Minkowski sum would exceed the configured number of candidate points."""
