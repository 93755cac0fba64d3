"""A matplotlib 3-D figure of a hand model at a joint configuration (for checking models)."""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["plot_hand"]


def _capsule_surface(T, radius, length, n=12):
    u = np.linspace(0, 2 * np.pi, n)
    z = np.linspace(-length / 2, length / 2, 2)
    U, Z = np.meshgrid(u, z)
    P = np.stack([radius * np.cos(U), radius * np.sin(U), Z, np.ones_like(U)], axis=-1)
    W = P @ np.asarray(T).T
    return W[..., 0], W[..., 1], W[..., 2]


def _sphere_surface(center, radius, n=8):
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, n), np.linspace(0, np.pi, n))
    return (
        center[0] + radius * np.cos(u) * np.sin(v),
        center[1] + radius * np.sin(u) * np.sin(v),
        center[2] + radius * np.cos(v),
    )


def plot_hand(hand, q=None, *, ax=None, T_world_base=None, frames=True, title=None):
    """Draw ``hand``'s collision primitives, skeleton and named frames at joint vector ``q``.

    Parameters
    ----------
    hand : HandModel
    q : (n_joints,) array, optional
        Joint values (default: ``hand.zero()``); checked against the limits.
    ax : matplotlib 3-D Axes, optional
    T_world_base : (4, 4) array, optional
        Wrist pose (default identity).
    frames : bool
        Draw the fingertip / thumb-tip frames (thumb tip in red).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    q = hand.zero() if q is None else hand.check_q(q)
    Tw = np.eye(4) if T_world_base is None else np.asarray(T_world_base, float)
    if ax is None:
        fig = plt.figure(figsize=(6, 6))
        ax = fig.add_subplot(projection="3d")
    fig = ax.figure
    poses = {k: Tw @ v for k, v in hand.fk(q).items()}
    pts = []
    for s, T in hand.shape_poses(q):
        T = Tw @ T
        if s.kind in ("capsule", "cylinder"):
            r, length = s.size
            ax.plot_surface(*_capsule_surface(T, r, length), color="0.6", alpha=0.5, linewidth=0)
            if s.kind == "capsule":
                for sg in (-1, 1):
                    c = (T @ np.array([0, 0, sg * length / 2, 1.0]))[:3]
                    ax.plot_surface(*_sphere_surface(c, r), color="0.6", alpha=0.5, linewidth=0)
            pts.append(T[:3, 3])
        elif s.kind == "sphere":
            ax.plot_surface(*_sphere_surface(T[:3, 3], s.size[0]), color="0.6", alpha=0.5)
            pts.append(T[:3, 3])
        elif s.kind == "box":
            h = np.asarray(s.size) / 2
            corners = np.array(
                [
                    [sx * h[0], sy * h[1], sz * h[2], 1.0]
                    for sx, sy, sz in itertools.product((-1, 1), repeat=3)
                ]
            )
            W = corners @ T.T
            for a, b in itertools.combinations(range(8), 2):
                if bin(a ^ b).count("1") == 1:
                    ax.plot(*W[[a, b], :3].T, color="0.3", lw=0.8)
            pts.extend(W[:, :3])
    for j in hand.joints:
        a, b = poses[j.parent][:3, 3], poses[j.child][:3, 3]
        ax.plot(*np.c_[a, b], color="tab:blue", lw=1.5)
    if frames:
        for f in hand.frames:
            T = poses[f.link] @ f.T_link_frame
            colour = "tab:red" if f.name == hand.thumb_tip_frame else "tab:green"
            ax.scatter(*T[:3, 3], color=colour, s=20)
            ax.text(*T[:3, 3], f.name, fontsize=6)
    P = np.array(pts) if pts else np.zeros((1, 3))
    c, r = P.mean(axis=0), max(np.ptp(P, axis=0).max() / 2, 0.05)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title or f"{hand.name} (model geometry)")
    return fig
