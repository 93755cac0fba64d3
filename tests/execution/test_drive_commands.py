"""pybullet semantics the batched drive commands rely on (drives._JointDrive._send).

One ``setJointMotorControlArray`` per step gives the motion of one ``setJointMotorControl2``
per joint and step with the same targets, forces and gains, bit for bit, provided each
joint's velocity clamp (``maxVelocity``, which the array call cannot set) was sent once by
``setJointMotorControl2``: pybullet keeps a motor's clamp until it is set again. The clamp
binds here (a 0.2 rad/s limit on a 2 rad move), so a clamp the array call reset or never
received would show.
"""

from __future__ import annotations

import numpy as np
import pybullet as pb
import pytest

from taskgrasp.models.hands import HANDS, hand_urdf

STEPS = 120
VEL = 0.2  # rad/s
TARGET = 2.0  # rad, far beyond what the clamp allows in STEPS steps


@pytest.fixture(scope="module")
def urdf(tmp_path_factory):
    path = tmp_path_factory.mktemp("drive") / "barrett.urdf"
    path.write_text(hand_urdf(HANDS["barrett"]()), encoding="utf-8")
    return str(path)


def _run(urdf, mode: str) -> np.ndarray:
    """(STEPS, n_joints) joint positions with the motors commanded each step by ``mode``:
    ``single`` (setJointMotorControl2 with maxVelocity every step), ``array`` (the clamp
    sent once, then setJointMotorControlArray), ``unclamped`` (the array call only)."""
    cid = pb.connect(pb.DIRECT)
    try:
        pb.setTimeStep(1 / 240, physicsClientId=cid)
        body = pb.loadURDF(urdf, useFixedBase=True, flags=pb.URDF_USE_INERTIA_FROM_FILE,
                           physicsClientId=cid)  # fmt: skip
        kinds = [pb.getJointInfo(body, i, physicsClientId=cid)[2]
                 for i in range(pb.getNumJoints(body, physicsClientId=cid))]  # fmt: skip
        joints = [i for i, kind in enumerate(kinds) if kind != pb.JOINT_FIXED]
        out = []
        for k in range(STEPS):
            targets = [TARGET * (1 - 0.1 * j) for j in range(len(joints))]
            forces = [5.0 + j for j in range(len(joints))]
            if mode == "single" or (mode == "array" and k == 0):
                for j, t, f in zip(joints, targets, forces, strict=True):
                    pb.setJointMotorControl2(body, j, pb.POSITION_CONTROL, targetPosition=t,
                                             force=f, positionGain=0.05, velocityGain=1.0,
                                             maxVelocity=VEL, physicsClientId=cid)  # fmt: skip
            else:
                n = len(joints)
                pb.setJointMotorControlArray(body, joints, pb.POSITION_CONTROL,
                                             targetPositions=targets,
                                             targetVelocities=[0.0] * n, forces=forces,
                                             positionGains=[0.05] * n,
                                             velocityGains=[1.0] * n,
                                             physicsClientId=cid)  # fmt: skip
            pb.stepSimulation(physicsClientId=cid)
            out.append([s[0] for s in pb.getJointStates(body, joints, physicsClientId=cid)])
        return np.array(out)
    finally:
        pb.disconnect(cid)


def test_one_array_call_moves_the_joints_as_one_call_per_joint(urdf):
    single, array, free = (_run(urdf, m) for m in ("single", "array", "unclamped"))
    assert np.array_equal(array, single)
    # the clamp binds: each joint moves at most VEL per second (to the solver's tolerance)
    speed = np.abs(np.diff(single, axis=0)).max() * 240
    assert speed == pytest.approx(VEL, rel=1e-3)
    assert np.abs(free - single).max() > 0.1  # without the clamp the joints run ahead
