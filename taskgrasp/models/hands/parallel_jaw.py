"""A Robotiq-2F-85-like parallel-jaw gripper written by the project.

Published numbers used (Robotiq 2F-85 product specifications, as commonly quoted): stroke
(maximum opening between the pads) 85 mm, grip force 20-235 N, mass 0.925 kg. Nothing else is
taken from Robotiq's model files.

Model choices (estimates, not published): the real 2F-85 is a four-bar linkage whose pads move
on an arc; this model moves them on a straight line (two prismatic joints, the right finger
mimicking the left 1:1), so it is "2F-85-like", not a 2F-85. Body: a 0.090 x 0.060 x 0.110 m
box (width along the stroke x, depth y, height along the approach z); pads: 0.008 x 0.022 x
0.040 m boxes whose inner faces are the contact surfaces, their bottoms 0.010 m past the body's
top. Mass split body 0.825 kg, each finger 0.050 kg.

Frames: base (wrist/flange) frame at the bottom centre of the body, z = approach direction, x =
closing direction of the right finger toward the left. Joint ``left_finger`` / ``right_finger``
= the distance of the pad's inner face from the centre plane, 0 (closed) .. 0.0425 m (open,
85 mm between the pads). One motor: ``width`` = opening between the pads, m.
"""

from __future__ import annotations

import numpy as np

from .base import Coupling, Frame, HandModel, Joint, Link, Shape
from .base import transform as _T

__all__ = ["BODY", "PAD", "STROKE", "parallel_jaw"]

STROKE = 0.085  # m, published
MASS = 0.925  # kg, published
GRIP_FORCE = (20.0, 235.0)  # N, published
BODY = (0.090, 0.060, 0.110)  # m, estimate
PAD = (0.008, 0.022, 0.040)  # m, estimate
PAD_GAP = 0.010  # m, pad bottom above the body top, estimate
FINGER_MASS = 0.050  # kg, estimate


def _box_inertia(mass, size):
    x, y, z = size
    return (
        (mass * (y * y + z * z) / 12, 0, 0),
        (0, mass * (x * x + z * z) / 12, 0),
        (0, 0, mass * (x * x + y * y) / 12),
    )


def parallel_jaw() -> HandModel:
    """The Robotiq-2F-85-like :class:`~taskgrasp.models.hands.base.HandModel`."""
    body_mass = MASS - 2 * FINGER_MASS
    z_pad = BODY[2] + PAD_GAP + PAD[2] / 2
    links = [
        Link("base", body_mass, (0, 0, BODY[2] / 2), _box_inertia(body_mass, BODY)),
        Link("left_finger", FINGER_MASS, (-PAD[0] / 2, 0, z_pad), _box_inertia(FINGER_MASS, PAD)),
        Link("right_finger", FINGER_MASS, (PAD[0] / 2, 0, z_pad), _box_inertia(FINGER_MASS, PAD)),
    ]
    half = STROKE / 2
    joints = [
        # left finger link frame: x = -(opening/2) at q; pad inner face at the link origin
        Joint(
            "left_finger",
            "base",
            "left_finger",
            np.eye(4),
            (-1.0, 0.0, 0.0),
            "prismatic",
            0.0,
            half,
            effort=GRIP_FORCE[1],
            velocity=0.15,
        ),
        Joint(
            "right_finger",
            "base",
            "right_finger",
            np.eye(4),
            (1.0, 0.0, 0.0),
            "prismatic",
            0.0,
            half,
            effort=GRIP_FORCE[1],
            velocity=0.15,
        ),
    ]
    shapes = (
        Shape("base", "box", BODY, _T((0, 0, BODY[2] / 2)), "body"),
        Shape("left_finger", "box", PAD, _T((-PAD[0] / 2, 0, z_pad)), "left_pad"),
        Shape("right_finger", "box", PAD, _T((PAD[0] / 2, 0, z_pad)), "right_pad"),
    )
    # pad-centre frames on the inner faces, z pointing from the pad toward the other pad
    R_left = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], dtype=float)  # z = +x
    R_right = np.array([[0, 0, -1], [0, 1, 0], [1, 0, 0]], dtype=float)  # z = -x
    frames = (
        Frame("left_pad", "left_finger", _T((0, 0, z_pad), R_left)),
        Frame("right_pad", "right_finger", _T((0, 0, z_pad), R_right)),
        Frame("palm_center", "base", _T((0, 0, BODY[2]))),
    )
    return HandModel(
        name="parallel_jaw",
        base_link="base",
        links=tuple(links),
        joints=tuple(joints),
        shapes=shapes,
        frames=frames,
        motor_names=("width",),
        motor_matrix=np.array([[0.5], [0.5]]),
        couplings=(Coupling("right_finger", "left_finger", 1.0, source="symmetric jaw"),),
        grasp_types=("precision", "power"),
        palm_links=("base",),
        fingertip_frames=("left_pad", "right_pad"),
        thumb_tip_frame="left_pad",
        source="Robotiq 2F-85 specifications (stroke 85 mm, 0.925 kg, 20-235 N); body and pad "
        "dimensions and the straight-line pad motion are estimates",
        extra={"stroke": STROKE, "grip_force": GRIP_FORCE},
    )
