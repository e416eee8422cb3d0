"""Closed-loop simulation: the C++ plant, servo controller and supervisor at fixed step (cpp/sim).

The Simulator holds the true plant (built from the configuration's description scaled by its [truth]) and the
controller on its own model (built from the description alone), side by side. The loop runs in C++ with the GIL
released; numpy arrays come back, one row per controller sample.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core
from .config import ConfigFileError
from .settings import Config

__all__ = ["FAULTS", "OpenLoopResult", "SimulationResult", "Simulator", "fault_names"]

STATES = ("OFF", "ENGAGING", "ENGAGED", "PARKING", "PARKED", "HOLD")
# The latched fault word's bits, in order (cpp/controller/include/loadersim/controller/supervisor.hpp).
FAULTS = tuple(_core.fault_names())


def fault_names(word: int) -> list[str]:
    """The names of the bits set in a latched fault word."""
    names = [name for bit, name in enumerate(FAULTS) if int(word) >> bit & 1]
    rest = int(word) & ~((1 << len(FAULTS)) - 1)
    return names + ([f"unknown bits {rest:#x}"] if rest else [])


@dataclass
class SimulationResult:
    t: np.ndarray  # (N,) s
    s: np.ndarray  # (N, 2) actual lengths, m
    s_dot: np.ndarray  # (N, 2) actual velocities, m/s
    s_measured: np.ndarray  # (N, 2) the length readings the controller works on ([sensors] zero subtracted), m
    s_ref: np.ndarray  # (N, 2) the reference as given, m
    s_ref_applied: np.ndarray  # (N, 2) after the supervisor's limits, m
    force: np.ndarray  # (N, 2) A1·p1 − A2·p2, N
    force_demand: np.ndarray  # (N, 2) N
    force_ff: np.ndarray  # (N, 2) the controller's inverse-dynamics feed-forward (its model's), N
    valve: np.ndarray  # (N, 2) commands applied, −1..1
    pressure: np.ndarray  # (N, 4) p1 cap, p1 rod, p4 cap, p4 rod, Pa
    pressure_measured: np.ndarray  # (N, 4) what the transducers read at the start of sample k (of row k − 1's), Pa
    supply_pressure_measured: np.ndarray  # (N,) what the supply pressure transducer reads, Pa
    supply_power: np.ndarray  # (N,) W: PS·Q_supply − PT·Q_return, what the power unit delivers
    supply_flow: np.ndarray  # (N,) m³/s drawn from the supply line
    roll: np.ndarray  # (N,) rad, forward problem of the actual s
    pitch: np.ndarray  # (N,) rad
    state: np.ndarray  # (N,) motion state codes (see STATES)
    faults: np.ndarray  # (N,) latched fault word
    status: str = "ok"  # "ok", or the status the run stopped on
    failed_at: int = -1  # sample of the first non-ok status, or −1; a plant failure ends the run there (its rows
    # from there on NaN, state and faults as at that sample), a controller failure is held by the supervisor
    events: dict = field(default_factory=dict)  # limiting counters, final state, fault word

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def state_names(self) -> list[str]:
        return [STATES[k] for k in self.state]


def _derivative(x: np.ndarray, dt: float) -> np.ndarray:
    return np.gradient(x, dt, axis=0, edge_order=2)


# The binding's keys are the C++ log's fields, units in their names (SimulationLog, OpenLoopLog in
# cpp/sim/simulator.hpp); the results keep the public names, their units in the field comments.
_CLOSED_LOOP = {
    "s_m": "s",
    "s_dot_mps": "s_dot",
    "s_measured_m": "s_measured",
    "s_ref_applied_m": "s_ref_applied",
    "force_n": "force",
    "force_demand_n": "force_demand",
    "force_ff_n": "force_ff",
    "valve": "valve",
    "pressure_pa": "pressure",
    "pressure_measured_pa": "pressure_measured",
    "supply_pressure_measured_pa": "supply_pressure_measured",
    "supply_power_w": "supply_power",
    "supply_flow_m3ps": "supply_flow",
    "roll_rad": "roll",
    "pitch_rad": "pitch",
    "state": "state",
    "faults": "faults",
    "status": "status",
    "failed_at": "failed_at",
    "events": "events",
}
_OPEN_LOOP = {
    k: _CLOSED_LOOP[k]
    for k in ("s_m", "s_dot_mps", "force_n", "pressure_pa", "supply_power_w", "supply_flow_m3ps", "status", "failed_at")
}


def _public(out: dict, names: dict) -> dict:
    return {public: out[cpp] for cpp, public in names.items()}


@dataclass
class OpenLoopResult:
    t: np.ndarray  # (N,) s
    valve: np.ndarray  # (N, 2) commands applied, −1..1
    s: np.ndarray  # (N, 2) lengths after each sample's step, m
    s_dot: np.ndarray  # (N, 2) m/s
    force: np.ndarray  # (N, 2) A1·p1 − A2·p2, N
    pressure: np.ndarray  # (N, 4) p1 cap, p1 rod, p4 cap, p4 rod, Pa
    supply_power: np.ndarray  # (N,) W
    supply_flow: np.ndarray  # (N,) m³/s
    status: str = "ok"  # "ok", or the status the run stopped on
    failed_at: int = -1  # the sample it stopped at (its rows and the later ones NaN), or −1

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def __getitem__(self, key: str):
        """Deprecated (one release): the dict `run_open_loop` returned before ("s", "force", "pressure",
        "supply_power", "t"); use the attributes."""
        import warnings

        if key not in ("s", "force", "pressure", "supply_power", "t"):
            raise KeyError(key)
        warnings.warn(
            f"run_open_loop() returns an OpenLoopResult: use .{key}, not [{key!r}] (the dict form goes in the next "
            "release)",
            DeprecationWarning,
            stacklevel=2,
        )
        return getattr(self, key)


class Simulator:
    """``Simulator(cfg)`` validates the whole configuration (errors name the field) and runs it: wraps the C++
    ``Simulator`` (cpp/sim, bound as ``loadersim._core.Simulator``); ``run`` is its ``simulate()``, ``run_open_loop``
    its ``simulate_open_loop()``."""

    def __init__(self, cfg: Config | None = None):
        self.cfg = cfg.copy() if cfg is not None else Config.default()
        c = self.cfg
        try:
            self._core = _core.Simulator(
                c.mechanism, c.hydraulics, c.truth, c.controller, c.sensors, c.simulation, c.supervisor
            )
        except ValueError as e:
            fieldname = str(e).split(":", 1)[0]
            raise ConfigFileError(f"{c.locate(fieldname)}: {e}") from None

    @property
    def dt_s(self) -> float:
        return self._core.dt_s

    @property
    def plant(self):
        """The true plant (C++ `Plant`): areas, volumes, rest_state, derivatives, linearize."""
        return self._core.plant

    @property
    def controller(self):
        """The controller (C++ `Controller`) on its own model: `.model` (C++ `ServoModel`), `.linearize`."""
        return self._core.controller

    @property
    def model(self):
        """What the controller knows of the rig (C++ `ServoModel`)."""
        return self._core.controller.model

    def _check_time(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ValueError(f"t must be a 1-D array of at least 2 samples, got shape {t.shape}")
        if not np.all(np.isfinite(t)):
            raise ValueError(f"t: sample {int(np.argmin(np.isfinite(t)))} is not finite")
        steps = np.diff(t)
        bad = np.flatnonzero(np.abs(steps - self.dt_s) > 1e-9 * max(1.0, abs(t[-1])) + 1e-12)
        if bad.size:
            k = int(bad[0])
            raise ValueError(
                f"t must be uniform at the controller rate (dt = {self.dt_s:g} s): t[{k + 1}] − t[{k}] = {steps[k]:g} s"
            )
        return t

    def run(self, t, s_ref, s_ref_dot=None, s_ref_ddot=None, start: str = "engaged") -> SimulationResult:
        """Closed loop on the reference lengths s_ref (N, 2); derivatives by 2nd-order differences unless given.

        start="engaged": at rest at s_ref[0] with consistent pressures; "parked": at park, then the engage
        sequence (pressure up, ramp to the reference).
        """
        t = self._check_time(t)
        r = np.ascontiguousarray(np.asarray(s_ref, dtype=float))
        if r.shape != (t.size, 2):
            raise ValueError(f"s_ref must have shape ({t.size}, 2) like t, got {r.shape}")
        rd = _derivative(r, self.dt_s) if s_ref_dot is None else np.asarray(s_ref_dot, dtype=float)
        rdd = _derivative(rd, self.dt_s) if s_ref_ddot is None else np.asarray(s_ref_ddot, dtype=float)
        out = self._core.run(r, np.ascontiguousarray(rd), np.ascontiguousarray(rdd), start)
        return SimulationResult(t=t, s_ref=r, **_public(out, _CLOSED_LOOP))

    def run_open_loop(self, t, valve, s0=None) -> OpenLoopResult:
        """The plant alone under valve commands (N, 2), starting at rest at s0 (default: the park lengths); the
        C++ ``simulate_open_loop``. Like :meth:`run`, a failure of the plant is reported in the result
        (``status``, ``failed_at``, its rows NaN from there on), not raised; bad input (shapes, non-finite commands)
        raises ValueError."""
        t = self._check_time(t)
        u = np.ascontiguousarray(np.asarray(valve, dtype=float))
        if u.shape != (t.size, 2):
            raise ValueError(f"valve must have shape ({t.size}, 2) like t, got {u.shape}")
        s0 = np.asarray(self._core.park_lengths if s0 is None else s0, dtype=float)
        out = self._core.run_open_loop(u, s0)
        return OpenLoopResult(t=t, valve=u, **_public(out, _OPEN_LOOP))
