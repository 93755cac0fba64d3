"""grasp_quality with the closure pre-test equals the hull for every grasp, on simulated contacts.

The contacts are the frozen autograsp reference set (``autograsp_reference.npz``: seeded
candidates of the Barrett, Shadow and parallel jaw on a sphere, a cylinder and the mug), scored
at the dissertation's mu 0.9 and at mu 0.5 and 0.3 (more non-closure grasps). Force-closure
epsilons are bit for bit the hull's; non-closure ones agree to 1e-12 (another exact route to the
same distance, :func:`taskgrasp.wrench.gws.l1_epsilon`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from taskgrasp.planning.antipodal import PAD_TORSION
from taskgrasp.sim.contacts import Contacts, grasp_quality

FIXTURE = Path(__file__).with_name("autograsp_reference.npz")


def _contact_sets(case: str):
    with np.load(FIXTURE) as data:
        ref = {k.split("/", 1)[1]: data[k] for k in data.files if k.startswith(f"{case}/")}
    ends = np.cumsum(ref["n_contacts"])
    for i, obj in enumerate(ref["object"]):
        rows = slice(ends[i] - ref["n_contacts"][i], ends[i])
        n = int(ref["n_contacts"][i])
        yield str(obj), Contacts(
            ref["points"][rows], ref["normals"][rows], ref["distances"][rows],
            tuple(str(ref["links"][i]).split("|")) if n else (),
            np.zeros(n, bool), np.zeros(n, bool),
        )  # fmt: skip


@pytest.mark.parametrize("case", ["barrett-sc0", "shadow-sc0", "shadow-sc1", "parallel_jaw-sc0"])
def test_pretest_equals_the_hull_for_every_grasp(objects, case):
    torsion = PAD_TORSION if case.startswith("parallel_jaw") else None
    counts = {"closure": 0, "outside": 0, "nan": 0}
    for obj_name, c in _contact_sets(case):
        for mu in (0.9, 0.5, 0.3):
            kw = {"mu": mu, "torsional_friction": torsion}
            length = objects[obj_name].characteristic_length
            ref = grasp_quality(c, length, pretest=False, **kw)
            new = grasp_quality(c, length, pretest=True, **kw)
            assert (new.force_closure, new.n_contacts, new.reason) == (
                ref.force_closure, ref.n_contacts, ref.reason,
            )  # fmt: skip
            if np.isnan(ref.epsilon):
                assert np.isnan(new.epsilon)
                counts["nan"] += 1
            elif ref.force_closure:
                assert new.epsilon == ref.epsilon
                counts["closure"] += 1
            else:
                assert new.epsilon == pytest.approx(ref.epsilon, abs=1e-12, rel=0)
                counts["outside"] += 1
    # the jaw closed from its zero posture never holds in force closure here
    assert counts["closure"] >= (0 if torsion else 20) and counts["outside"] > 20, counts
