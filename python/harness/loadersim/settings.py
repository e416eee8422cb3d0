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
from .config import ConfigFileError, read_toml

__all__ = ["Config", "PlanSettings"]


PlanSettings = _core.PlanParams
"""The ``[plan]`` section: how the loader's motion becomes the platform's reference (planner.py,
docs/planning.md). The C++ PlanParams (cpp/planner/params.hpp); ``validate()`` checks the ranges of the
configuration table. Read by the Python planner; the controller binary reads and checks the section too."""

_SECTIONS = ("mechanism", "hydraulics", "truth", "sensors", "controller", "supervisor", "simulation", "plan", "live")
# The truth's factors, from the configuration table; the transducers' zero error is not a factor.
TRUTH_KEYS = tuple(f.key.split(".", 1)[1] for f in _core.config_fields() if f.key.startswith("truth."))
_TRUTH_FACTORS = tuple(k for k in TRUTH_KEYS if k != "displacement_offset_m")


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
    live: _core.LiveParams = field(
        default_factory=_core.LiveParams
    )  # the live controller (loadersim-controller --live)
    source: str = "embedded default"

    @classmethod
    def default(cls) -> Config:
        return cls()

    @classmethod
    def from_dict(cls, doc: dict, source: str = "dict") -> Config:
        """Build from a parsed document; form errors raise ConfigFileError naming the field."""
        cfg = cls(source=source)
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

    def _params(self) -> _core.ConfigParams:
        """The sections as one C++ ConfigParams (copies)."""
        p = _core.ConfigParams()
        for name in _SECTIONS:
            setattr(p, name, getattr(self, name))
        return p

    def _read(self, doc: dict, sections: tuple[str, ...] = (), sections_message: str = "") -> None:
        """Lays `doc` over this configuration with the C++ reader (cpp/config: the table, the checks and the
        messages the controller binary uses), then checks the truth's factors against the rig."""
        p = self._params()
        _core.read_config(doc, p, list(sections), sections_message)
        for name in _SECTIONS:
            setattr(self, name, getattr(p, name))
        try:  # the factors' ranges against the rig (the C++ apply_truth, as the binary does)
            _core.apply_truth(self.truth, self.mechanism, self.hydraulics)
        except ValueError as e:
            raise ConfigFileError(str(e)) from None

    def to_dict(self) -> dict:
        """The configuration as a TOML-ready dict (every key written, units in the names): the C++ writer's
        document, the same the controller binary prints with --print-config."""
        return _core.write_config(self._params())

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
            other._read(doc, ("controller",), "a gain file holds only the [controller] section")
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
        other._read({"truth": factors})  # the table's checks; a factor given replaces the configuration's
        return other

    def truth_dict(self) -> dict:
        """The truth factors as a dict (key → factor); the transducers' zero error is `truth.displacement_offset_m`."""
        return {k: getattr(self.truth, k) for k in _TRUTH_FACTORS}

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
