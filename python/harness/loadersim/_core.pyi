"""Type stubs of the compiled core (cpp/bindings/module.cpp). Use the wrappers in loadersim.mechanism."""

import numpy as np
import numpy.typing as npt

__version__: str

_F = npt.NDArray[np.float64]

class RockerBodyParams:
    mass_kg: float
    com_m: _F
    inertia_kgm2: _F
    def __init__(self) -> None: ...

class ActuatorBodyParams:
    mass_kg: float
    com_offset_m: float
    transverse_inertia_kgm2: float
    def __init__(self) -> None: ...

class MechanismParams:
    A1: _F
    B1: _F
    A2: _F
    A3: _F
    B2: _F
    B3: _F
    C4: _F
    A4: _F
    platform_mass_kg: float
    platform_com_m: _F
    platform_inertia_kgm2: _F
    rocker2: RockerBodyParams
    rocker3: RockerBodyParams
    cylinder1: ActuatorBodyParams
    piston1: ActuatorBodyParams
    cylinder4: ActuatorBodyParams
    piston4: ActuatorBodyParams
    gravity_mps2: float
    workspace_roll_max_rad: float
    workspace_pitch_max_rad: float
    end_stop_min_m: _F
    end_stop_max_m: _F
    def __init__(self) -> None: ...
    @staticmethod
    def defaults() -> MechanismParams: ...

class Model:
    def __init__(self) -> None: ...
    def configure(self, params: MechanismParams) -> tuple[str, str] | None: ...
    @property
    def params(self) -> MechanismParams: ...
    @property
    def neutral_lengths(self) -> _F: ...
    @property
    def workspace_lengths(self) -> _F: ...
    def forward(self, s: _F) -> tuple[_F, _F, _F, _F]: ...
    def joints(self, s: _F) -> _F: ...
    def inverse(self, roll: _F, pitch: _F) -> _F: ...
    def angular_jacobian(self, s: _F, frame: str) -> _F: ...
    def point_jacobian(self, s: _F, r_p: _F) -> _F: ...
    def inverse_velocity(self, s: _F, omega_xy: _F, frame: str) -> _F: ...
    def inverse_dynamics(self, s: _F, s_dot: _F, s_ddot: _F) -> _F: ...
    def forward_dynamics(self, s: _F, s_dot: _F, F: _F) -> _F: ...
    def mass_matrix(self, s: _F) -> _F: ...
    def motion(self, s: _F, s_dot: _F, s_ddot: _F) -> _F: ...
