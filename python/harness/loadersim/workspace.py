"""The workspace table: what the mechanism needs at the middle, the corners and the edge midpoints of the
roll/pitch workspace box (lengths, sway, mass matrix, the static force that holds each pose)."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from .mechanism import Mechanism

__all__ = ["WorkspaceRow", "format_table", "workspace_poses", "workspace_table"]


@dataclass(frozen=True)
class WorkspaceRow:
    name: str
    roll_deg: float
    pitch_deg: float
    s1_m: float
    s4_m: float
    sway_m: float  # lateral position of O_p, base frame
    heave_m: float  # height of O_p above the middle position
    M11_kg: float
    M12_kg: float
    M22_kg: float
    F1_static_n: float  # force holding the pose at rest (gravity only)
    F4_static_n: float


def workspace_poses(mech: Mechanism) -> list[tuple[str, float, float]]:
    """(name, roll, pitch) in rad: the middle, four corners and four edge midpoints of the workspace box."""
    r, p = mech.workspace
    return [
        ("middle", 0.0, 0.0),
        ("corner ++", r, p),
        ("corner +-", r, -p),
        ("corner -+", -r, p),
        ("corner --", -r, -p),
        ("edge roll+", r, 0.0),
        ("edge roll-", -r, 0.0),
        ("edge pitch+", 0.0, p),
        ("edge pitch-", 0.0, -p),
    ]


def workspace_table(mech: Mechanism) -> list[WorkspaceRow]:
    poses = workspace_poses(mech)
    roll = np.array([q[1] for q in poses])
    pitch = np.array([q[2] for q in poses])
    s = mech.inverse(roll, pitch)
    pose = mech.forward(s)
    M = mech.mass_matrix(s)
    zeros = np.zeros_like(s)
    F = mech.inverse_dynamics(s, zeros, zeros)
    return [
        WorkspaceRow(
            name,
            math.degrees(roll[i]),
            math.degrees(pitch[i]),
            s[i, 0],
            s[i, 1],
            pose.origin[i, 1],
            pose.origin[i, 2],
            M[i, 0, 0],
            M[i, 0, 1],
            M[i, 1, 1],
            F[i, 0],
            F[i, 1],
        )
        for i, (name, _, _) in enumerate(poses)
    ]


def format_table(rows: list[WorkspaceRow], mech: Mechanism) -> str:
    head = (
        f"{'pose':<12}{'roll':>7}{'pitch':>7}{'s1':>9}{'s4':>9}{'sway':>9}{'heave':>9}"
        f"{'M11':>8}{'M12':>8}{'M22':>8}{'F1 rest':>9}{'F4 rest':>9}\n"
        f"{'':<12}{'deg':>7}{'deg':>7}{'m':>9}{'m':>9}{'m':>9}{'m':>9}{'kg':>8}{'kg':>8}{'kg':>8}{'N':>9}{'N':>9}"
    )
    lines = [head]
    # values at rounding level (e.g. 1e-13 kg) print as 0, not "-0.0"
    rows = [WorkspaceRow(r.name, *(v if abs(v) > 1e-9 else 0.0 for v in list(asdict(r).values())[1:])) for r in rows]
    for r in rows:
        lines.append(
            f"{r.name:<12}{r.roll_deg:>7.2f}{r.pitch_deg:>7.2f}{r.s1_m:>9.5f}{r.s4_m:>9.5f}{r.sway_m:>9.4f}"
            f"{r.heave_m:>9.4f}{r.M11_kg:>8.1f}{r.M12_kg:>8.1f}{r.M22_kg:>8.1f}{r.F1_static_n:>9.1f}"
            f"{r.F4_static_n:>9.1f}"
        )
    w = mech.workspace_lengths()
    e = mech.end_stops
    lines.append("")
    lines.append(f"workspace needs s1 in [{w[0, 0]:.4f}, {w[0, 1]:.4f}] m, s4 in [{w[1, 0]:.4f}, {w[1, 1]:.4f}] m")
    lines.append(f"end stops (strokes)  s1 in [{e[0, 0]:.4f}, {e[0, 1]:.4f}] m, s4 in [{e[1, 0]:.4f}, {e[1, 1]:.4f}] m")
    return "\n".join(lines)


def rows_as_dicts(rows: list[WorkspaceRow]) -> list[dict]:
    return [asdict(r) for r in rows]
