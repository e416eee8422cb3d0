"""The whole configuration: mechanism, hydraulics, truth, sensors, controller, supervisor, simulation, plan.

[mechanism] and [hydraulics] describe the rig: the controller's model (C++ ServoModel) is built from them. [truth]
holds factors on that description for the simulated plant (C++ PlantTruth, plant/truth.hpp): absent, every
factor is 1 and the plant is the machine described.

``Config.default()`` is the embedded default (configs/default.toml holds the same values); ``Config.from_toml``
reads a file, where absent keys keep their defaults and every error names the file, line and field;
``cfg.to_toml(path)`` writes a complete file that reads back to the same configuration.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from os import PathLike
from pathlib import Path

import numpy as np

from . import _core
from .config import ConfigFileError, mechanism_params_from_dict, read_toml

__all__ = ["Config", "PlanSettings"]


@dataclass
class PlanSettings:
    """The ``[plan]`` section: how the loader's motion becomes the platform's reference (planner.py,
    docs/planning.md). Read by the Python planner only; the controller binary skips the section."""

    f_gr_hz: float = 8.0  # low-pass cut-off on omega_x, omega_y (paper §5); 0 = no low-pass
    filter_order: int = 2  # Butterworth order
    zero_phase: bool = False  # offline option: forward-backward filtering (no lag, not real-time)
    drift_hz: float = 0.02  # first-order high-pass on the rates before integration: removes only the slow drift
    washout_hz: float = 0.005  # reference layer: first-order high-pass of roll and pitch back to the middle; 0 = off
    roll_scale: float = 1.0  # reference layer: motion scaling of roll about the middle
    pitch_scale: float = 1.0  # ... and of pitch
    velocity_fraction: float = 0.9  # planner's velocity limit as a fraction of supervisor.velocity_limit_mps
    accel_fraction: float = 0.9  # planner's acceleration limit as a fraction of supervisor.accel_limit_mps2 ...
    force_fraction: float = 0.75  # ... and no more than leaves this share of the actuator's force for the motion
    lead_in_s: float = 1.0  # the servo holds the middle this long before the ride starts (engaged, at rest)

    def validate(self, where: str = "plan") -> None:
        def bad(key, why):
            raise ConfigFileError(f"{where}.{key}: {why}, got {getattr(self, key)!r}")

        if not (np.isfinite(self.f_gr_hz) and self.f_gr_hz >= 0):
            bad("f_gr_hz", "must be finite and >= 0 (0: no low-pass)")
        if not 1 <= self.filter_order <= 8:
            bad("filter_order", "must be 1..8")
        if not (np.isfinite(self.drift_hz) and 0 < self.drift_hz < 1):
            bad("drift_hz", "must be in (0, 1) Hz: only the slow drift is removed")
        if not (np.isfinite(self.washout_hz) and 0 <= self.washout_hz < 2):
            bad("washout_hz", "must be in [0, 2) Hz")
        for key in ("roll_scale", "pitch_scale"):
            if not (np.isfinite(getattr(self, key)) and 0 < getattr(self, key) <= 2):
                bad(key, "must be in (0, 2]")
        for key in ("velocity_fraction", "accel_fraction", "force_fraction"):
            if not (np.isfinite(getattr(self, key)) and 0 < getattr(self, key) <= 1):
                bad(key, "must be in (0, 1]: the planner stays inside the supervisor's limits")
        if not (np.isfinite(self.lead_in_s) and 0 <= self.lead_in_s <= 60):
            bad("lead_in_s", "must be in [0, 60] s")


_ACT = ("actuator1", "actuator4")

# (TOML key, attribute, kind) per table. Kinds: f float, i int, b bool, s str, v2 / v4 vectors.
_VALVE = [
    (k, k, "f")
    for k in (
        "rated_flow_m3ps",
        "rated_drop_pa",
        "bandwidth_hz",
        "damping",
        "lap",
        "null_leakage_m3ps_pa",
        "laminar_drop_pa",
    )
]
_CYLINDER = [
    (k, k, "f")
    for k in (
        "bore_m",
        "rod_m",
        "dead_volume_cap_m3",
        "dead_volume_rod_m3",
        "internal_leakage_m3ps_pa",
        "viscous_nspm",
        "coulomb_n",
        "static_n",
        "stribeck_velocity_mps",
        "friction_smoothing_mps",
        "end_stop_stiffness_npm",
        "end_stop_damping_nspm",
        "cushion_length_m",
        "cushion_damping_nspm",
    )
]
_SUPPLY = [
    (k, k, "f")
    for k in (
        "supply_pressure_pa",
        "tank_pressure_pa",
        "relief_pressure_pa",
        "relief_gain_m3ps_pa",
        "vapour_pressure_pa",
        "bulk_modulus_pa",
    )
]
_CONTROLLER = [
    ("rate_hz", "rate_hz", "f"),
    ("feedforward", "feedforward", "b"),
    ("flow_feedforward", "flow_feedforward", "b"),
    ("id_feedforward", "id_feedforward", "b"),
    ("force_limit_fraction", "force_limit_fraction", "f"),
    ("min_valve_drop_pa", "min_valve_drop_pa", "f"),
]
_PID = [(k, k, "f") for k in ("kp", "ki", "kd", "tau_s", "kt")]
_AXIS = [(k, k, "f") for k in ("force_gain_per_n", "flow_ff_gain", "id_ff_gain")]
_SENSORS = [
    ("displacement_resolution_m", "displacement_resolution_m", "f"),
    ("displacement_noise_m", "displacement_noise_m", "f"),
    ("displacement_offset_m", "displacement_offset_m", "v2"),
    ("pressure_resolution_pa", "pressure_resolution_pa", "f"),
    ("pressure_noise_pa", "pressure_noise_pa", "f"),
    ("pressure_offset_pa", "pressure_offset_pa", "v4"),
]
_PLAN = [
    ("f_gr_hz", "f_gr_hz", "f"),
    ("filter_order", "filter_order", "i"),
    ("zero_phase", "zero_phase", "b"),
    ("drift_hz", "drift_hz", "f"),
    ("washout_hz", "washout_hz", "f"),
    ("roll_scale", "roll_scale", "f"),
    ("pitch_scale", "pitch_scale", "f"),
    ("velocity_fraction", "velocity_fraction", "f"),
    ("accel_fraction", "accel_fraction", "f"),
    ("force_fraction", "force_fraction", "f"),
    ("lead_in_s", "lead_in_s", "f"),
]
_TRUTH_FACTORS = [
    (k, k, "f") for k in ("payload", "bulk_modulus", "valve_gain", "friction", "supply_pressure", "valve_bandwidth")
]
# not a factor: the length transducers' zero error beyond the [sensors] offsets (additive, m)
_TRUTH = [*_TRUTH_FACTORS, ("displacement_offset_m", "displacement_offset_m", "v2")]
TRUTH_KEYS = tuple(k for k, _, _ in _TRUTH)
_SIMULATION = [
    ("plant_substeps", "plant_substeps", "i"),
    ("seed", "seed", "i"),
    ("mechanism_update", "mechanism_update", "s"),
    ("integrator", "integrator", "s"),
]
_SUPERVISOR = [
    ("soft_min_m", "soft_min_m", "v2"),
    ("soft_max_m", "soft_max_m", "v2"),
    ("velocity_limit_mps", "velocity_limit_mps", "v2"),
    ("accel_limit_mps2", "accel_limit_mps2", "v2"),
] + [
    (k, k, "i" if k == "stuck_samples" else "f")
    for k in (
        "park_accel_at_com_g",
        "park_velocity_mps",
        "park_jerk_mps3",
        "engage_pressure_time_s",
        "engage_speed_mps",
        "following_error_m",
        "pressure_limit_pa",
        "pressure_max_pa",
        "pressure_min_pa",
        "supply_min_pa",
        "displacement_margin_m",
        "displacement_rate_max_mps",
        "stuck_samples",
        "stuck_valve_min",
        "overrun_budget_s",
        "end_stop_overtravel_m",
    )
]


def _convert(value, kind: str, fieldname: str):
    if kind == "b":
        if not isinstance(value, bool):
            raise ConfigFileError(f"{fieldname}: expected true or false, got {value!r}")
        return value
    if kind == "s":
        if not isinstance(value, str):
            raise ConfigFileError(f"{fieldname}: expected a string, got {value!r}")
        return value
    if kind == "i":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigFileError(f"{fieldname}: expected an integer, got {value!r}")
        return value
    if kind in ("v2", "v4"):
        n = int(kind[1])
        if not isinstance(value, list) or len(value) != n:
            raise ConfigFileError(f"{fieldname}: expected a list of {n} numbers, got {value!r}")
        return [_convert(v, "f", f"{fieldname}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise ConfigFileError(f"{fieldname}: expected a finite number, got {value!r}")
    return float(value)


def _apply(obj, table: dict, spec, prefix: str, subtables: tuple[str, ...] = ()):
    known = {k for k, _, _ in spec} | set(subtables)
    for key in table:
        if key not in known:
            raise ConfigFileError(f"{prefix}.{key}: unknown key (known: {', '.join(sorted(known))})")
    for key, attr, kind in spec:
        if key in table:
            value = _convert(table[key], kind, f"{prefix}.{key}")
            if kind == "i" and not 0 <= value <= 1_000_000_000:
                raise ConfigFileError(f"{prefix}.{key}: must be in [0, 1e9], got {value}")
            try:
                setattr(obj, attr, value)
            except (ValueError, TypeError) as e:  # a setter that refuses the value (e.g. mechanism_update)
                raise ConfigFileError(str(e) if str(e).startswith(prefix) else f"{prefix}.{key}: {e}") from None


def _dump(obj, spec) -> dict:
    out = {}
    for key, attr, kind in spec:
        v = getattr(obj, attr)
        out[key] = [float(x) for x in np.asarray(v).ravel()] if kind in ("v2", "v4") else v
    return out


def _sub(parent: dict, key: str, prefix: str) -> dict:
    t = parent.get(key, {})
    if not isinstance(t, dict):
        raise ConfigFileError(f"{prefix}.{key}: expected a table")
    return t


@dataclass
class Config:
    """All parameters of a loadersim run, validated together when a Simulator is built."""

    mechanism: _core.MechanismParams = field(default_factory=_core.MechanismParams.defaults)
    hydraulics: _core.HydraulicParams = field(default_factory=_core.HydraulicParams)
    truth: _core.PlantTruth = field(default_factory=_core.PlantTruth)
    sensors: _core.SensorParams = field(default_factory=_core.SensorParams)
    controller: _core.ControllerParams = field(default_factory=_core.ControllerParams.defaults)
    supervisor: _core.SupervisorParams = field(default_factory=_core.SupervisorParams)
    simulation: _core.SimulationParams = field(default_factory=_core.SimulationParams)
    plan: PlanSettings = field(default_factory=PlanSettings)
    source: str = "embedded default"

    @classmethod
    def default(cls) -> Config:
        return cls()

    @classmethod
    def from_dict(cls, doc: dict, source: str = "dict") -> Config:
        """Build from a parsed document; form errors raise ConfigFileError naming the field."""
        cfg = cls(source=source)
        known = {"mechanism", "hydraulics", "truth", "sensors", "controller", "supervisor", "simulation", "plan"}
        for key in doc:
            if key not in known:
                raise ConfigFileError(f"{key}: unknown section (known: {', '.join(sorted(known))})")
        if "mechanism" in doc:
            cfg.mechanism = mechanism_params_from_dict(doc["mechanism"])
        cfg._read(doc)
        return cfg

    @classmethod
    def from_toml(cls, path: str | PathLike) -> Config:
        doc, locate = read_toml(path)
        try:
            cfg = cls.from_dict(doc, source=str(path))
        except ConfigFileError as e:
            fieldname = str(e).split(":", 1)[0]
            raise ConfigFileError(f"{locate(fieldname, note_default=False)}: {e}") from None
        cfg._locate = locate
        return cfg

    def _read(self, doc: dict) -> None:
        h = _sub(doc, "hydraulics", "")
        _apply(
            self.hydraulics,
            {k: v for k, v in h.items() if k not in ("supply", *_ACT)},
            [],
            "hydraulics",
            ("supply", *_ACT),
        )
        supply = self.hydraulics.supply
        _apply(supply, _sub(h, "supply", "hydraulics"), _SUPPLY, "hydraulics.supply")
        self.hydraulics.supply = supply
        valves, cylinders = list(self.hydraulics.valve), list(self.hydraulics.cylinder)
        for i, act in enumerate(_ACT):
            a = _sub(h, act, "hydraulics")
            for key in a:
                if key not in ("valve", "cylinder"):
                    raise ConfigFileError(f"hydraulics.{act}.{key}: unknown key (known: cylinder, valve)")
            _apply(valves[i], _sub(a, "valve", f"hydraulics.{act}"), _VALVE, f"hydraulics.{act}.valve")
            _apply(cylinders[i], _sub(a, "cylinder", f"hydraulics.{act}"), _CYLINDER, f"hydraulics.{act}.cylinder")
        self.hydraulics.valve, self.hydraulics.cylinder = valves, cylinders

        c = _sub(doc, "controller", "")
        _apply(self.controller, c, _CONTROLLER, "controller", _ACT)
        axes = list(self.controller.axis)
        for i, act in enumerate(_ACT):
            t = _sub(c, act, "controller")
            pid = axes[i].position
            _apply(
                pid, {k: v for k, v in t.items() if k in dict((k, 0) for k, _, _ in _PID)}, _PID, f"controller.{act}"
            )
            _apply(
                axes[i],
                {k: v for k, v in t.items() if k not in dict((k, 0) for k, _, _ in _PID)},
                _AXIS,
                f"controller.{act}",
            )
            axes[i].position = pid
        self.controller.axis = axes
        _apply(self.truth, _sub(doc, "truth", ""), _TRUTH, "truth")
        try:  # the factors' ranges, checked where they are read (the C++ apply_truth, as the binary does)
            _core.apply_truth(self.truth, self.mechanism, self.hydraulics)
        except ValueError as e:
            raise ConfigFileError(str(e)) from None
        _apply(self.sensors, _sub(doc, "sensors", ""), _SENSORS, "sensors")
        _apply(self.supervisor, _sub(doc, "supervisor", ""), _SUPERVISOR, "supervisor")
        _apply(self.simulation, _sub(doc, "simulation", ""), _SIMULATION, "simulation")
        if "plan" in doc:
            _apply(self.plan, _sub(doc, "plan", ""), _PLAN, "plan")
            self.plan.validate()

    def to_dict(self) -> dict:
        """The configuration as a TOML-ready dict (every key written, units in the names)."""
        from .config import mechanism_params_to_dict

        h = {"supply": _dump(self.hydraulics.supply, _SUPPLY)}
        for i, act in enumerate(_ACT):
            h[act] = {
                "valve": _dump(self.hydraulics.valve[i], _VALVE),
                "cylinder": _dump(self.hydraulics.cylinder[i], _CYLINDER),
            }
        c = _dump(self.controller, _CONTROLLER)
        for i, act in enumerate(_ACT):
            c[act] = {**_dump(self.controller.axis[i].position, _PID), **_dump(self.controller.axis[i], _AXIS)}
        return {
            "mechanism": mechanism_params_to_dict(self.mechanism),
            "hydraulics": h,
            "truth": _dump(self.truth, _TRUTH),
            "sensors": _dump(self.sensors, _SENSORS),
            "controller": c,
            "supervisor": _dump(self.supervisor, _SUPERVISOR),
            "simulation": _dump(self.simulation, _SIMULATION),
            "plan": _dump(self.plan, _PLAN),
        }

    def to_toml(self, path: str | PathLike) -> Path:
        import tomli_w

        path = Path(path)
        path.write_text("# loadersim configuration, written by Config.to_toml\n" + tomli_w.dumps(self.to_dict()))
        return path

    def write_gains(self, path: str | PathLike) -> Path:
        """Writes the controller section alone: a gain file that `with_gains` and the controller binary's
        `--gains FILE` lay over a configuration."""
        import tomli_w

        path = Path(path)
        path.write_text(
            "# loadersim gain file ([controller] only), written by Config.write_gains\n"
            + tomli_w.dumps({"controller": self.to_dict()["controller"]})
        )
        return path

    def with_gains(self, path: str | PathLike) -> Config:
        """A copy with the gain file at `path` laid over the controller section. The file may hold only
        [controller]; any other section, unknown key or bad value is an error naming file:line and field."""
        doc, locate = read_toml(path)
        other = self.copy()
        try:
            for key in doc:
                if key != "controller":
                    raise ConfigFileError(f"{key}: a gain file holds only the [controller] section")
            other._read({"controller": doc.get("controller", {})})
        except ConfigFileError as e:
            fieldname = str(e).split(":", 1)[0]
            raise ConfigFileError(f"{locate(fieldname, note_default=False)}: {e}") from None
        other.source = f"{self.source} + gains {path}"
        return other

    def with_payload(self, factor: float) -> Config:
        """A copy describing a machine whose platform mass and inertia are scaled together by `factor` (mass
        centre unchanged). Both sides change: the controller's model (its inverse-dynamics feed-forward) and the
        plant. For a plant that differs from what the controller assumes, use `with_truth(payload=...)`."""
        if not (np.isfinite(factor) and factor > 0):
            raise ValueError(f"payload factor must be positive, got {factor!r}")
        other = self.copy()
        other.mechanism.platform_mass_kg *= factor
        other.mechanism.platform_inertia_kgm2 = np.asarray(other.mechanism.platform_inertia_kgm2) * factor
        return other

    def with_truth(self, **factors: float) -> Config:
        """A copy whose simulated plant differs from the rig described by these factors, while the controller's
        model stays as described. Keys: payload (mass and inertia together, mass centre kept), bulk_modulus,
        valve_gain, friction, supply_pressure, valve_bandwidth. A factor given replaces the configuration's own
        for that key (factors are not multiplied); keys not given keep the configuration's. Unknown keys and bad
        values raise ConfigFileError naming the key."""
        other = self.copy()
        truth = other.truth
        kinds = {k: kind for k, _, kind in _TRUTH}
        for key, value in factors.items():
            if key not in TRUTH_KEYS:
                raise ConfigFileError(f"truth.{key}: unknown key (known: {', '.join(TRUTH_KEYS)})")
            setattr(truth, key, _convert(value, kinds[key], f"truth.{key}"))
        try:  # the C++ range checks, the same ones Simulator and the controller binary apply
            _core.apply_truth(truth, other.mechanism, other.hydraulics)
        except ValueError as e:
            raise ConfigFileError(str(e)) from None
        other.truth = truth
        return other

    def truth_dict(self) -> dict:
        """The truth factors as a dict (key → factor); the transducers' zero error is `truth.displacement_offset_m`."""
        return _dump(self.truth, _TRUTH_FACTORS)

    def copy(self) -> Config:
        """An independent copy (the parameter objects are C++ values: copied through the dict form)."""
        other = Config.from_dict(self.to_dict(), source=self.source)
        if hasattr(self, "_locate"):
            other._locate = self._locate
        return other

    def locate(self, fieldname: str) -> str:
        """Where a field is written (file:line), for error messages; the source name when unknown."""
        loc = getattr(self, "_locate", None)
        return loc(fieldname) if loc else self.source
