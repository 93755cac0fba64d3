"""Where the time of a candidate goes: a per-stage profile of :func:`evaluate_candidate`.

:func:`profile_candidates` is a context manager that, while it is open, wraps the functions at
the boundaries of one candidate's stages with ``time.perf_counter`` accumulators, and restores
them on exit. Nothing is wrapped while it is closed, so the instrumentation costs nothing when
off. The stages (exclusive times, their sum is the candidate's wall time):

- ``pybullet``: inside pybullet calls (``getClosestPoints``, ``resetJointState``,
  ``resetJointStatesMultiDof``, ``resetBasePositionAndOrientation``): placing the hand and
  measuring gaps while the fingers close (the simulator is kinematic; nothing is stepped);
- ``contacts``: :func:`~taskgrasp.sim.contacts.contacts_from_closest_points` (rows -> contacts);
- ``wrenches``: friction pyramids and primitive wrenches
  (:func:`~taskgrasp.wrench.grasp_matrix.primitive_wrenches`);
- ``hull``: the 6-D wrench-space hull (:func:`~taskgrasp.wrench.hull.convex_hull_facets`: rank
  test, qhull, facet deduplication; on the candidate path
  :func:`~taskgrasp.wrench.hull.qhull_hull` and
  :func:`~taskgrasp.wrench.hull.min_facet_offset`) and the exact closure pre-test
  (:func:`~taskgrasp.wrench.hull.origin_separation`);
- ``metrics``: the rest of :func:`~taskgrasp.sim.contacts.grasp_quality` (epsilon, force
  closure, validation);
- ``python``: everything else (the closing loop's own arithmetic, pose checks, results).

Each wrapper adds two ``perf_counter`` calls (~0.1-0.3 us) to the stage it times, so a profiled
candidate is slightly slower than an unprofiled one; the benchmark reports both.
"""

from __future__ import annotations

import contextlib
import importlib
import time
from collections.abc import Iterator
from dataclasses import dataclass, field

from taskgrasp.wrench import gws as _gws

# the module, not the function of the same name that taskgrasp.sim re-exports
_autograsp = importlib.import_module("taskgrasp.sim.autograsp")
_contacts = importlib.import_module("taskgrasp.sim.contacts")

__all__ = ["PYBULLET_CALLS", "STAGES", "CandidateProfile", "profile_candidates"]

#: Stages of a candidate, in pipeline order (see the module doc).
STAGES = ("pybullet", "contacts", "wrenches", "hull", "metrics", "python")

#: The pybullet functions the closing loop calls (timed as the ``pybullet`` stage).
PYBULLET_CALLS = (
    "getClosestPoints",
    "resetJointState",
    "resetJointStatesMultiDof",
    "resetBasePositionAndOrientation",
)

# (module, attribute, accumulator): the library functions wrapped, by the name their callers
# look up at call time (module globals, so a wrapper placed there is what the caller runs).
_LIBRARY = (
    (_autograsp, "contacts_from_closest_points", "contacts"),
    (_autograsp, "grasp_quality", "quality"),
    (_gws, "primitive_wrenches", "wrenches"),
    (_contacts, "primitive_wrenches", "wrenches"),
    (_gws, "convex_hull_facets", "hull"),
    (_gws, "origin_separation", "hull"),
    (_gws, "check_full_rank", "hull"),
    (_gws, "qhull_hull", "hull"),
    (_gws, "min_facet_offset", "hull"),
)


@dataclass
class CandidateProfile:
    """Accumulated seconds per stage over the candidates evaluated while profiling.

    Attributes
    ----------
    seconds : dict
        Inclusive seconds per wrapped boundary (``pybullet``, ``contacts``, ``quality``,
        ``wrenches``, ``hull``) and ``total`` (set by :meth:`add_total`).
    calls : dict
        Number of calls per pybullet function.
    candidates : int
        Candidates counted by :meth:`add_total`.
    """

    seconds: dict = field(default_factory=dict)
    calls: dict = field(default_factory=dict)
    candidates: int = 0

    def add_total(self, seconds: float, candidates: int) -> None:
        """Record the wall time (s) of ``candidates`` evaluated under the profile."""
        self.seconds["total"] = self.seconds.get("total", 0.0) + seconds
        self.candidates += candidates

    def stage_seconds(self) -> dict:
        """Exclusive seconds per stage of :data:`STAGES` (they sum to the total)."""
        s = self.seconds
        quality = s.get("quality", 0.0)
        inner = s.get("wrenches", 0.0) + s.get("hull", 0.0)
        out = {
            "pybullet": s.get("pybullet", 0.0),
            "contacts": s.get("contacts", 0.0),
            "wrenches": s.get("wrenches", 0.0),
            "hull": s.get("hull", 0.0),
            "metrics": max(quality - inner, 0.0),
        }
        outside = s.get("pybullet", 0.0) + s.get("contacts", 0.0) + quality
        out["python"] = max(s.get("total", 0.0) - outside, 0.0)
        return out

    def rows(self) -> list[dict]:
        """One row per stage: ``stage``, ``ms_per_candidate`` and ``share`` of the total."""
        n = max(self.candidates, 1)
        st = self.stage_seconds()
        total = sum(st.values()) or 1.0
        return [
            {"stage": k, "ms_per_candidate": 1e3 * st[k] / n, "share": st[k] / total}
            for k in STAGES
        ]

    def pybullet_calls_per_candidate(self) -> float:
        """pybullet round trips per candidate."""
        return sum(self.calls.values()) / max(self.candidates, 1)


def _timed(fn, key: str, prof: CandidateProfile, counter: str | None = None):
    perf = time.perf_counter
    acc = prof.seconds
    acc.setdefault(key, 0.0)
    calls = prof.calls
    if counter is not None:
        calls.setdefault(counter, 0)

    def wrapper(*args, **kwargs):
        t0 = perf()
        try:
            return fn(*args, **kwargs)
        finally:
            acc[key] += perf() - t0
            if counter is not None:
                calls[counter] += 1

    wrapper.__wrapped__ = fn
    return wrapper


@contextlib.contextmanager
def profile_candidates() -> Iterator[CandidateProfile]:
    """Time the stages of the candidates evaluated inside the ``with`` block (one process).

    Yields a :class:`CandidateProfile`; the caller times the block's candidates and records
    them with :meth:`CandidateProfile.add_total`. Not re-entrant, not thread-safe: it patches
    module attributes (pybullet's and the library's stage functions) and restores them on exit.
    """
    import pybullet

    prof = CandidateProfile()
    saved = []
    try:
        for name in PYBULLET_CALLS:
            fn = getattr(pybullet, name, None)
            if fn is not None:
                saved.append((pybullet, name, fn))
                setattr(pybullet, name, _timed(fn, "pybullet", prof, name))
        for module, name, key in _LIBRARY:
            fn = getattr(module, name, None)
            if fn is not None:
                saved.append((module, name, fn))
                setattr(module, name, _timed(fn, key, prof))
        yield prof
    finally:
        for module, name, fn in reversed(saved):
            setattr(module, name, fn)
