"""Drawings of the mechanism: a rear view (four-bar, rockers, actuator 4) and a side view (actuator 1, pitch)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .mechanism import Mechanism

__all__ = ["draw_poses"]

# A cab outline in platform axes (m), for the picture only: floor at the B2B3 axis, roof 0.9 m above.
_CAB_X = (-0.55, 0.55)
_CAB_Y = (-0.45, 0.45)
_CAB_Z = (0.0, 0.95)


def _cab_box() -> np.ndarray:
    xs, ys, zs = _CAB_X, _CAB_Y, _CAB_Z
    return np.array([[x, y, z] for x in xs for y in ys for z in zs])  # (8, 3), platform frame


def _outline(points_2d: np.ndarray) -> np.ndarray:
    """Convex hull (closed polygon) of 2-D points, by the monotone chain."""
    pts = sorted(map(tuple, points_2d))

    def half(seq):
        out: list[tuple[float, float]] = []
        for p in seq:
            while (
                len(out) >= 2
                and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1]) - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0]))
                <= 0
            ):
                out.pop()
            out.append(p)
        return out

    lower, upper = half(pts), half(reversed(pts))
    hull = lower[:-1] + upper[:-1]
    return np.array([*hull, hull[0]])


def draw_poses(
    mech: Mechanism,
    poses: list[tuple[str, float, float]],
    path: str | Path,
    title: str = "loadersim mechanism: middle position and the four corners of the workspace",
) -> Path:
    """Draw each (name, roll, pitch) pose: rear view on top, side view below. Returns the PNG path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pts = mech.points
    n = len(poses)
    fig, axes = plt.subplots(2, n, figsize=(3.6 * n, 7.6), squeeze=False)
    box = _cab_box()
    for k, (name, roll, pitch) in enumerate(poses):
        s = mech.inverse(roll, pitch)
        pose = mech.forward(s)
        j = mech.joints(s)
        world_box = pose.origin + box @ pose.R.T
        com = pose.origin + pose.R @ mech.com
        angles = f"roll {math.degrees(roll):+.1f}°, pitch {math.degrees(pitch):+.1f}°"
        title = f"{name}\n{angles}\ns = ({s[0]:.4f}, {s[1]:.4f}) m"

        ax = axes[0, k]  # rear view, looking forward: y to the left, z up
        hull = _outline(world_box[:, 1:])
        ax.fill(hull[:, 0], hull[:, 1], color="#d9e6f2", zorder=0, label="cab (outline)")
        ax.plot([j["B2"][1], j["B3"][1]], [j["B2"][2], j["B3"][2]], "-", color="#1f4e79", lw=4, label="platform B3B2")
        ax.plot([pts["A2"][1], j["B2"][1]], [pts["A2"][2], j["B2"][2]], "-", color="#7f6000", lw=3, label="rocker 2")
        ax.plot([pts["A2"][1], j["C4"][1]], [pts["A2"][2], j["C4"][2]], "-", color="#7f6000", lw=3)
        ax.plot([pts["A3"][1], j["B3"][1]], [pts["A3"][2], j["B3"][2]], "-", color="#bf9000", lw=3, label="rocker 3")
        ax.plot([pts["A4"][1], j["C4"][1]], [pts["A4"][2], j["C4"][2]], "-", color="#c00000", lw=3, label="actuator 4")
        ax.plot([pts[p][1] for p in ("A2", "A3", "A4")], [pts[p][2] for p in ("A2", "A3", "A4")], "k^", ms=8)
        ax.plot(com[1], com[2], "o", color="#2e7d32", ms=7, label="O_k")
        ax.plot(pose.origin[1], pose.origin[2], "k+", ms=9)
        ax.set_xlim(0.75, -0.75)  # +y (left) drawn on the left, as seen from behind the cab
        ax.set_ylim(-0.15, 1.25)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("y_r, m (rear view, left ←)")
        ax.set_ylabel("z_r, m")
        ax.grid(alpha=0.3)

        ax = axes[1, k]  # side view, from the left: x forward to the right
        hull = _outline(world_box[:, [0, 2]])
        ax.fill(hull[:, 0], hull[:, 1], color="#d9e6f2", zorder=0)
        floor = pose.origin + np.array([[-0.55, 0, 0], [0.55, 0, 0]]) @ pose.R.T
        ax.plot(floor[:, 0], floor[:, 2], "-", color="#1f4e79", lw=4, label="platform floor")
        ax.plot([pts["A1"][0], j["B1"][0]], [pts["A1"][2], j["B1"][2]], "-", color="#c00000", lw=3, label="actuator 1")
        ax.plot(pts["A1"][0], pts["A1"][2], "k^", ms=8)
        ax.plot(com[0], com[2], "o", color="#2e7d32", ms=7, label="O_k")
        ax.plot(pose.origin[0], pose.origin[2], "k+", ms=9, label="O_p")
        ax.set_xlim(-0.8, 0.8)
        ax.set_ylim(-0.6, 1.2)
        ax.set_aspect("equal")
        ax.set_xlabel("x_r, m (side view, forward →)")
        ax.set_ylabel("z_r, m")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[1, 0].legend(fontsize=7, loc="upper left")
    fig.suptitle(title, fontsize=12)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
