"""Sizing figures of the hydraulic plant (docs/hydraulics.md): the demands of the reference motions, the force
capability against them at every instant, the hydraulic natural frequencies, the lowest coupled mode.

The figures are of the rig as described (the configuration's [mechanism] and [hydraulics]), read through the
C++ ServoModel, where the formulas live (cpp/hydraulics/params.hpp). ``loadersim sizing`` prints them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from .mechanism import Mechanism
from .settings import Config

__all__ = ["Demand", "capability", "demand", "lowest_coupled_mode", "natural_frequency_hz", "report"]


@dataclass(frozen=True)
class Demand:
    name: str
    t: np.ndarray  # (N,) s, one period
    s_dot: np.ndarray  # (N, 2) m/s
    force: np.ndarray  # (N, 2) N


def _mechanism(cfg: Config) -> Mechanism:
    return Mechanism(cfg.mechanism, source=cfg.source)


def demand(cfg: Config, roll_deg: float, pitch_deg: float, f_hz: float, n: int = 4001) -> Demand:
    """Roll = A·sin ωt, pitch = B·cos ωt about the middle: actuator rates and inverse-dynamics forces."""
    m = _mechanism(cfg)
    t = np.linspace(0.0, 1.0 / f_hz, n)
    w = 2 * np.pi * f_hz
    s = m.inverse(np.radians(roll_deg) * np.sin(w * t), np.radians(pitch_deg) * np.cos(w * t))
    dt = t[1] - t[0]
    sd = np.gradient(s, dt, axis=0, edge_order=2)
    sdd = np.gradient(sd, dt, axis=0, edge_order=2)
    return Demand(f"{roll_deg:g}°/{pitch_deg:g}° at {f_hz:g} Hz", t, sd, m.inverse_dynamics(s, sd, sdd))


def servo_model(cfg: Config):
    """The C++ ServoModel of the rig described by `cfg` (what the controller knows of it)."""
    return _core.ServoModel(cfg.mechanism, cfg.hydraulics)


def capability(cfg: Config, i: int, force: np.ndarray, s_dot: np.ndarray, model=None) -> np.ndarray:
    """Force actuator i can give in the direction of `force` at velocity `s_dot`, valve fully open that way:
    the supply pressure less the drop its flow needs on each land (Q = Kv·√Δp). Where the motion opposes the
    force (the load drives the piston) the stall force is taken, a lower bound. (C++
    hydraulics::force_capability_n, through the ServoModel.)"""
    model = servo_model(cfg) if model is None else model
    f = np.asarray(force, dtype=float)
    v = np.broadcast_to(np.asarray(s_dot, dtype=float), f.shape)
    out = model.force_capability_n(i, np.where(f >= 0, 1.0, -1.0).ravel(), np.ascontiguousarray(v).ravel())
    return np.asarray(out).reshape(f.shape)


def natural_frequency_hz(cfg: Config, i: int, s: float, mass_kg: float, model=None) -> float:
    """ωh² = βe/m·(A1²/V1 + A2²/V2) at length s (V from the dead volumes and the stroke), Hz."""
    model = servo_model(cfg) if model is None else model
    return float(model.natural_frequency_rad(i, float(s), float(mass_kg)) / (2 * np.pi))


def lowest_coupled_mode(cfg: Config, grid: int = 21, payloads=(0.8, 1.0, 1.2)) -> tuple[float, float, float, float]:
    """Lowest coupled hydraulic mode (Hz) over the workspace box and the payloads (mass and inertia scaled
    together): the generalised eigenproblem K·φ = ω²·M·φ with K the oil-spring stiffness of each actuator.
    Returns (f_hz, roll_rad, pitch_rad, payload)."""
    best = (np.inf, 0.0, 0.0, 1.0)
    for pl in payloads:
        c = cfg.with_payload(pl)
        m = _mechanism(c)
        model = servo_model(c)
        rmax, pmax = m.workspace
        r, p = np.meshgrid(np.linspace(-rmax, rmax, grid), np.linspace(-pmax, pmax, grid))
        s = m.inverse(r.ravel(), p.ravel())
        M = m.mass_matrix(s)
        for k in range(s.shape[0]):
            kdiag = [model.natural_frequency_rad(i, float(s[k, i]), 1.0) ** 2 for i in range(2)]
            lam = np.linalg.eigvals(np.linalg.solve(M[k], np.diag(kdiag)))
            f = float(np.sqrt(np.min(lam.real)) / (2 * np.pi))
            if f < best[0]:
                best = (f, float(r.ravel()[k]), float(p.ravel()[k]), pl)
    return best


def report(cfg: Config) -> str:
    lines = []
    for case in ((6.3, 5.3, 2.0), (1.0, 1.0, 8.0)):
        d = demand(cfg, *case)
        for i, name in enumerate(("actuator 1", "actuator 4")):
            f, v = d.force[:, i], d.s_dot[:, i]
            sel = np.abs(f) > 100.0
            ratio = float(np.min(capability(cfg, i, f[sel], v[sel]) / np.abs(f[sel])))
            lines.append(
                f"{d.name:>20}  {name}: peak |F| {np.abs(f).max() / 1e3:6.2f} kN, peak |v| "
                f"{np.abs(v).max():.3f} m/s, capability/demand min {ratio:.2f}"
            )
    m = _mechanism(cfg)
    M = m.mass_matrix(m.neutral_lengths())
    for i, name in enumerate(("actuator 1", "actuator 4")):
        fh = natural_frequency_hz(cfg, i, m.neutral_lengths()[i], M[i, i])
        lines.append(
            f"middle, nominal payload  {name}: m {M[i, i]:.1f} kg, fh {fh:.2f} Hz, valve −90° at "
            f"{cfg.hydraulics.valve[i].bandwidth_hz:g} Hz ({cfg.hydraulics.valve[i].bandwidth_hz / fh:.1f}×)"
        )
    f, r, p, pl = lowest_coupled_mode(cfg)
    lines.append(
        f"lowest coupled mode {f:.2f} Hz at roll {np.degrees(r):.2f}°, pitch {np.degrees(p):.2f}°, payload {pl:g}"
    )
    return "\n".join(lines)
