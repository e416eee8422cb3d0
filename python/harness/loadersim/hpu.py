"""What the hydraulic power unit must supply for a run: flow and power, and the accumulator that covers the
peaks when the pump is sized below them.

Inputs are the simulated supply flow Q_s(t) (m³/s, drawn from the pressure line by both valves, leakage
included) and the power P(t) = p_s·Q_s − p_t·Q_t the unit delivers.

The accumulator. A pump delivering Q_p (pressure-compensated at p_s) leaves the deficit Q_s − Q_p to the
accumulator while it is positive and refills it while it is negative. The usable volume it must hold is the
largest net draw-down of the cumulative balance, ΔV = max over t of [C(t) − min_{τ≤t} C(τ)] with
C(t) = ∫₀ᵗ (Q_s − Q_p) dt. A gas-charged accumulator between p_max (the supply pressure) and the lowest pressure
the servo accepts, p_min, with precharge p_0 = 0.9·p_min and polytropic exponent n (1.4: the cycles are fast,
adiabatic), delivers ΔV = V_0·p_0^(1/n)·(p_min^(−1/n) − p_max^(−1/n)); solved for the nominal size V_0.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["PowerUnitSizing", "accumulator_volume", "size_power_unit", "usable_volume"]


def usable_volume(t: np.ndarray, q_m3ps: np.ndarray, q_pump_m3ps: float) -> float:
    """Largest net draw-down of the cumulative balance ∫(Q_s − Q_p) dt, m³ (trapezoid rule)."""
    d = q_m3ps - q_pump_m3ps
    c = np.concatenate([[0.0], np.cumsum(0.5 * (d[1:] + d[:-1]) * np.diff(t))])
    return float(np.max(c - np.minimum.accumulate(c)))


def accumulator_volume(dv_m3: float, p_max_pa: float, p_min_pa: float, n: float = 1.4) -> float:
    """Nominal gas volume V_0 (m³) that delivers dv_m3 between p_max_pa and p_min_pa, precharge 0.9·p_min."""
    if not (p_max_pa > p_min_pa > 0):
        raise ValueError(f"need p_max > p_min > 0, got {p_max_pa}, {p_min_pa}")
    p0 = 0.9 * p_min_pa
    return float(dv_m3 / (p0 ** (1 / n) * (p_min_pa ** (-1 / n) - p_max_pa ** (-1 / n))))


@dataclass
class PowerUnitSizing:
    mean_flow_lpm: float
    peak_flow_lpm: float
    p99_flow_lpm: float
    mean_power_kw: float
    peak_power_kw: float
    supply_pressure_mpa: float
    pump_flow_lpm: float  # the pump sized at pump_factor × mean flow
    pump_factor: float
    accumulator_usable_l: float  # ΔV the accumulator gives with that pump
    accumulator_min_pressure_mpa: float
    accumulator_size_l: float  # nominal gas volume V_0
    pump_power_kw: float  # p_s·Q_p, hydraulic

    def as_dict(self) -> dict:
        return asdict(self)

    def table(self) -> str:
        return (
            f"supply flow: mean {self.mean_flow_lpm:.1f} L/min, p99 {self.p99_flow_lpm:.1f}, peak "
            f"{self.peak_flow_lpm:.1f}; power: mean {self.mean_power_kw:.2f} kW, peak {self.peak_power_kw:.2f} kW "
            f"at {self.supply_pressure_mpa:g} MPa\n"
            f"pump {self.pump_flow_lpm:.1f} L/min ({self.pump_factor:g}× mean, {self.pump_power_kw:.2f} kW hydraulic) "
            f"+ accumulator {self.accumulator_size_l:.2f} L nominal ({self.accumulator_usable_l:.3f} L usable, "
            f"{self.supply_pressure_mpa:g} → {self.accumulator_min_pressure_mpa:g} MPa, precharge 0.9·p_min, n = 1.4)"
        )


def size_power_unit(
    t: np.ndarray,
    supply_flow_m3ps: np.ndarray,
    supply_power_w: np.ndarray,
    supply_pressure_pa: float,
    pump_factor: float = 1.25,
    pressure_dip_pa: float = 2.0e6,
) -> PowerUnitSizing:
    """Flow, power and the accumulator for the run. The pump delivers `pump_factor` × the mean flow; the
    supply may dip by `pressure_dip_pa` below the supply pressure while the accumulator covers the peaks (2 MPa
    of 21 by default: the valves' flow drops by under 5 %)."""
    q = np.asarray(supply_flow_m3ps, dtype=float)
    if q.shape != np.shape(t) or not np.all(np.isfinite(q)):
        raise ValueError("supply flow must be finite and match t")
    lpm = 60e3
    qp = pump_factor * float(np.mean(q))
    dv = usable_volume(np.asarray(t, dtype=float), q, qp)
    p_min = supply_pressure_pa - pressure_dip_pa
    return PowerUnitSizing(
        mean_flow_lpm=float(np.mean(q)) * lpm,
        peak_flow_lpm=float(np.max(q)) * lpm,
        p99_flow_lpm=float(np.percentile(q, 99)) * lpm,
        mean_power_kw=float(np.mean(supply_power_w)) / 1e3,
        peak_power_kw=float(np.max(supply_power_w)) / 1e3,
        supply_pressure_mpa=supply_pressure_pa / 1e6,
        pump_flow_lpm=qp * lpm,
        pump_factor=pump_factor,
        accumulator_usable_l=dv * 1e3,
        accumulator_min_pressure_mpa=p_min / 1e6,
        accumulator_size_l=accumulator_volume(dv, supply_pressure_pa, p_min) * 1e3,
        pump_power_kw=supply_pressure_pa * qp / 1e3,
    )
