"""Contact simulation: pybullet DIRECT, kinematic autograsp, contacts, renders.

With :mod:`taskgrasp.execution` (dynamics, one layer up) the only packages that import pybullet,
and only when a function needs it.

- :func:`autograsp` (wrist pose -> closed hand -> :class:`Contacts` in the object frame,
  inward normals), :func:`approach`, :func:`evaluate_candidate` (-> epsilon);
- :class:`SimClient` / :func:`get_client`: one DIRECT client per process, hands and objects
  loaded once;
- :mod:`~taskgrasp.sim.render`: headless PNG figure and a GLB / HTML 3-D scene of a grasp.
"""

from __future__ import annotations

from .autograsp import (
    CLOSERS,
    FAILURES,
    Chain,
    GraspFailure,
    GraspResult,
    approach,
    autograsp,
    evaluate_candidate,
    hand_chains,
    palm_direction,
    sample_palm_poses,
    wrist_from_palm,
)
from .client import LoadedHand, SimClient, get_client
from .contacts import Contacts, GraspQuality, grasp_quality

__all__ = [
    "CLOSERS",
    "FAILURES",
    "Chain",
    "Contacts",
    "GraspFailure",
    "GraspQuality",
    "GraspResult",
    "LoadedHand",
    "SimClient",
    "approach",
    "autograsp",
    "evaluate_candidate",
    "get_client",
    "grasp_quality",
    "hand_chains",
    "palm_direction",
    "sample_palm_poses",
    "wrist_from_palm",
]
