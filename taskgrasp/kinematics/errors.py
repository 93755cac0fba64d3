"""Exceptions of :mod:`taskgrasp.kinematics`.

Failure is never a score: malformed input raises :class:`KinematicsInputError`; an arm the
analytic solver does not cover raises :class:`UnsupportedArmError`. An unreachable pose is not an
exception: the IK and path tracking results carry a status and reason per branch and waypoint.
"""

from __future__ import annotations

__all__ = ["KinematicsError", "KinematicsInputError", "UnsupportedArmError"]


class KinematicsError(Exception):
    """Base class of every error raised by :mod:`taskgrasp.kinematics`."""


class KinematicsInputError(KinematicsError, ValueError):
    """A pose, time vector, trajectory or parameter is malformed.

    The message names the argument, what was expected, what was found and the fix.
    """


class UnsupportedArmError(KinematicsError, ValueError):
    """The arm's DH table is not a 6R arm with a spherical wrist of the supported family."""
