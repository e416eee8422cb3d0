"""
loadersim C++ core: kinematics, hydraulic plant, servo controller and closed-loop simulation
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ActuatorBodyParams', 'AxisGains', 'AxisPair', 'BINARY_PACKET_MAGIC', 'BINARY_PACKET_SIZE', 'BINARY_PACKET_VERSION', 'ConfigField', 'ConfigFileError', 'ConfigParams', 'Controller', 'ControllerLinearization', 'ControllerParams', 'CylinderPair', 'CylinderParams', 'HydraulicParams', 'LiveParams', 'Mechanism', 'MechanismParams', 'PidGains', 'PidLinear', 'PlanParams', 'Planner', 'Plant', 'PlantTruth', 'RockerBodyParams', 'SensorParams', 'ServoAxisModel', 'ServoModel', 'SimulationParams', 'Simulator', 'SupervisorParams', 'SupplyParams', 'ValvePair', 'ValveParams', 'apply_truth', 'binary_packet', 'config_fields', 'config_markdown', 'crc32', 'drop_reasons', 'fault_names', 'govern_reference', 'parse_message', 'pid_linear', 'pid_response', 'planner_limits', 'read_config', 'simulate_batch', 'validate_config', 'write_config']
class RockerBodyParams:
    def __init__(self) -> None:
        ...
    @property
    def com_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @com_m.setter
    def com_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def inertia_kgm2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @inertia_kgm2.setter
    def inertia_kgm2(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def mass_kg(self) -> float:
        ...
    @mass_kg.setter
    def mass_kg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ActuatorBodyParams:
    def __init__(self) -> None:
        ...
    @property
    def com_offset_m(self) -> float:
        ...
    @com_offset_m.setter
    def com_offset_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def mass_kg(self) -> float:
        ...
    @mass_kg.setter
    def mass_kg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def transverse_inertia_kgm2(self) -> float:
        ...
    @transverse_inertia_kgm2.setter
    def transverse_inertia_kgm2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MechanismParams:
    cylinder1: ActuatorBodyParams
    cylinder4: ActuatorBodyParams
    piston1: ActuatorBodyParams
    piston4: ActuatorBodyParams
    rocker2: RockerBodyParams
    rocker3: RockerBodyParams
    @staticmethod
    def defaults() -> MechanismParams:
        ...
    def __init__(self) -> None:
        ...
    @property
    def A1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @A1.setter
    def A1(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def A2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @A2.setter
    def A2(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def A3(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @A3.setter
    def A3(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def A4(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @A4.setter
    def A4(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def B1(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @B1.setter
    def B1(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def B2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @B2.setter
    def B2(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def B3(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @B3.setter
    def B3(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def C4(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @C4.setter
    def C4(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def end_stop_max_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @end_stop_max_m.setter
    def end_stop_max_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def end_stop_min_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @end_stop_min_m.setter
    def end_stop_min_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def gravity_mps2(self) -> float:
        ...
    @gravity_mps2.setter
    def gravity_mps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def platform_com_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @platform_com_m.setter
    def platform_com_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def platform_inertia_kgm2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @platform_inertia_kgm2.setter
    def platform_inertia_kgm2(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def platform_mass_kg(self) -> float:
        ...
    @platform_mass_kg.setter
    def platform_mass_kg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def workspace_pitch_max_rad(self) -> float:
        ...
    @workspace_pitch_max_rad.setter
    def workspace_pitch_max_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def workspace_roll_max_rad(self) -> float:
        ...
    @workspace_roll_max_rad.setter
    def workspace_roll_max_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Mechanism:
    """
    C++ Mechanism (cpp/kinematics/mechanism.hpp): validated, constant; each call uses its own MechanismData, so calls from several threads share no scratch
    """
    def __init__(self) -> None:
        ...
    def angular_jacobian(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: str) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def configure(self, arg0: MechanismParams) -> typing.Any:
        """
        Validate and adopt params. Returns None, or (field, message) and leaves the model unchanged.
        """
    def forward(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        ...
    def forward_dynamics(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def integrate_inverse_velocity(self, s0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], omega_xy: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], dt_s: typing.SupportsFloat | typing.SupportsIndex, frame: str = 'platform') -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        ...
    def inverse(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def inverse_dynamics(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def inverse_velocity(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg2: str) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def joints(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def mass_matrix(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def motion(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg2: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def point_jacobian(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def neutral_lengths(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def params(self) -> MechanismParams:
        ...
    @property
    def workspace_lengths(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 2]"]:
        ...
class ValveParams:
    def __init__(self) -> None:
        ...
    @property
    def bandwidth_hz(self) -> float:
        ...
    @bandwidth_hz.setter
    def bandwidth_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def damping(self) -> float:
        ...
    @damping.setter
    def damping(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def laminar_drop_pa(self) -> float:
        ...
    @laminar_drop_pa.setter
    def laminar_drop_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lap(self) -> float:
        ...
    @lap.setter
    def lap(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def null_leakage_m3ps_pa(self) -> float:
        ...
    @null_leakage_m3ps_pa.setter
    def null_leakage_m3ps_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rated_drop_pa(self) -> float:
        ...
    @rated_drop_pa.setter
    def rated_drop_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rated_flow_m3ps(self) -> float:
        ...
    @rated_flow_m3ps.setter
    def rated_flow_m3ps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class CylinderParams:
    def __init__(self) -> None:
        ...
    @property
    def bore_m(self) -> float:
        ...
    @bore_m.setter
    def bore_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def coulomb_n(self) -> float:
        ...
    @coulomb_n.setter
    def coulomb_n(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cushion_damping_nspm(self) -> float:
        ...
    @cushion_damping_nspm.setter
    def cushion_damping_nspm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cushion_length_m(self) -> float:
        ...
    @cushion_length_m.setter
    def cushion_length_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_volume_cap_m3(self) -> float:
        ...
    @dead_volume_cap_m3.setter
    def dead_volume_cap_m3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dead_volume_rod_m3(self) -> float:
        ...
    @dead_volume_rod_m3.setter
    def dead_volume_rod_m3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def end_stop_damping_nspm(self) -> float:
        ...
    @end_stop_damping_nspm.setter
    def end_stop_damping_nspm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def end_stop_stiffness_npm(self) -> float:
        ...
    @end_stop_stiffness_npm.setter
    def end_stop_stiffness_npm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction_smoothing_mps(self) -> float:
        ...
    @friction_smoothing_mps.setter
    def friction_smoothing_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def internal_leakage_m3ps_pa(self) -> float:
        ...
    @internal_leakage_m3ps_pa.setter
    def internal_leakage_m3ps_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rod_m(self) -> float:
        ...
    @rod_m.setter
    def rod_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def static_n(self) -> float:
        ...
    @static_n.setter
    def static_n(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stribeck_velocity_mps(self) -> float:
        ...
    @stribeck_velocity_mps.setter
    def stribeck_velocity_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def viscous_nspm(self) -> float:
        ...
    @viscous_nspm.setter
    def viscous_nspm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SupplyParams:
    def __init__(self) -> None:
        ...
    @property
    def bulk_modulus_pa(self) -> float:
        ...
    @bulk_modulus_pa.setter
    def bulk_modulus_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def relief_gain_m3ps_pa(self) -> float:
        ...
    @relief_gain_m3ps_pa.setter
    def relief_gain_m3ps_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def relief_pressure_pa(self) -> float:
        ...
    @relief_pressure_pa.setter
    def relief_pressure_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def supply_pressure_pa(self) -> float:
        ...
    @supply_pressure_pa.setter
    def supply_pressure_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tank_pressure_pa(self) -> float:
        ...
    @tank_pressure_pa.setter
    def tank_pressure_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def vapour_pressure_pa(self) -> float:
        ...
    @vapour_pressure_pa.setter
    def vapour_pressure_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ValvePair:
    """
    Two items, actuator 1 then actuator 4; items write through to their owner
    """
    def __getitem__(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> ValveParams:
        ...
    def __init__(self, items: collections.abc.Sequence[ValveParams]) -> None:
        ...
    def __iter__(self) -> collections.abc.Iterator[ValveParams]:
        ...
    def __len__(self) -> int:
        ...
    def __setitem__(self, arg0: typing.SupportsInt | typing.SupportsIndex, arg1: ValveParams) -> None:
        ...
class CylinderPair:
    """
    Two items, actuator 1 then actuator 4; items write through to their owner
    """
    def __getitem__(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> CylinderParams:
        ...
    def __init__(self, items: collections.abc.Sequence[CylinderParams]) -> None:
        ...
    def __iter__(self) -> collections.abc.Iterator[CylinderParams]:
        ...
    def __len__(self) -> int:
        ...
    def __setitem__(self, arg0: typing.SupportsInt | typing.SupportsIndex, arg1: CylinderParams) -> None:
        ...
class HydraulicParams:
    supply: SupplyParams
    def __init__(self) -> None:
        ...
    @property
    def cylinder(self) -> CylinderPair:
        """
        the two cylinders (items write through)
        """
    @cylinder.setter
    def cylinder(self, arg0: typing.Any) -> None:
        ...
    @property
    def valve(self) -> ValvePair:
        """
        the two servo valves (items write through)
        """
    @valve.setter
    def valve(self, arg0: typing.Any) -> None:
        ...
class PlantTruth:
    """
    How the true plant differs from the rig described (plant/truth.hpp)
    """
    def __init__(self) -> None:
        ...
    def nominal(self) -> bool:
        ...
    def plant_nominal(self) -> bool:
        ...
    @property
    def bulk_modulus(self) -> float:
        ...
    @bulk_modulus.setter
    def bulk_modulus(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def displacement_offset_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @displacement_offset_m.setter
    def displacement_offset_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def friction(self) -> float:
        ...
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def payload(self) -> float:
        ...
    @payload.setter
    def payload(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def supply_pressure(self) -> float:
        ...
    @supply_pressure.setter
    def supply_pressure(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def valve_bandwidth(self) -> float:
        ...
    @valve_bandwidth.setter
    def valve_bandwidth(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def valve_gain(self) -> float:
        ...
    @valve_gain.setter
    def valve_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Plant:
    """
    The true plant (cpp/plant/plant.hpp) as the Simulator holds it.
    """
    def derivatives(self, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[12, 1]"], valve: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], supply_on: bool = True) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        ẋ (12) of the continuous model
        """
    def linearize(self, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[12, 1]"], valve: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], supply_on: bool = True, friction: str = 'viscous', spool_at_null: bool = True) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 2]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 12]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 2]"]]:
        """
        (A (12x12), B (12x2), C (4x12), D (4x2)) about state x: outputs s1, s4, F_m1, F_m4 (plant/linearize.hpp)
        """
    def rest_state(self, s_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        """
        The state (12) at rest at lengths s: s, ṡ, pressures (4), spool positions, spool rates
        """
    def volumes(self, axis: typing.SupportsInt | typing.SupportsIndex, s_m: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        (cap, rod) chamber volumes of actuator `axis` at length s, m³
        """
    @property
    def area_cap_m2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def area_rod_m2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def hydraulics(self) -> HydraulicParams:
        ...
    @property
    def mechanism_params(self) -> MechanismParams:
        ...
    @property
    def retracted_length_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def stroke_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def valve_gain(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        Kv per metering land (2), m³/(s·√Pa)
        """
class PidGains:
    def __init__(self) -> None:
        ...
    @property
    def kd(self) -> float:
        ...
    @kd.setter
    def kd(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ki(self) -> float:
        ...
    @ki.setter
    def ki(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kp(self) -> float:
        ...
    @kp.setter
    def kp(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kt(self) -> float:
        ...
    @kt.setter
    def kt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tau_s(self) -> float:
        ...
    @tau_s.setter
    def tau_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def u_max(self) -> float:
        ...
    @u_max.setter
    def u_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def u_min(self) -> float:
        ...
    @u_min.setter
    def u_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PidLinear:
    """
    pid_linear(): the unsaturated PID as a discrete state space, state [I, D[k-1], y[k-1]], inputs (r, y, ff), output v
    """
    @property
    def A(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def C(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, 3]"]:
        ...
    @property
    def D(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[1, 3]"]:
        ...
class AxisGains:
    position: PidGains
    def __init__(self) -> None:
        ...
    @property
    def flow_ff_gain(self) -> float:
        ...
    @flow_ff_gain.setter
    def flow_ff_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def force_gain_per_n(self) -> float:
        ...
    @force_gain_per_n.setter
    def force_gain_per_n(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def id_ff_gain(self) -> float:
        ...
    @id_ff_gain.setter
    def id_ff_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class AxisPair:
    """
    Two items, actuator 1 then actuator 4; items write through to their owner
    """
    def __getitem__(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> AxisGains:
        ...
    def __init__(self, items: collections.abc.Sequence[AxisGains]) -> None:
        ...
    def __iter__(self) -> collections.abc.Iterator[AxisGains]:
        ...
    def __len__(self) -> int:
        ...
    def __setitem__(self, arg0: typing.SupportsInt | typing.SupportsIndex, arg1: AxisGains) -> None:
        ...
class ControllerParams:
    feedforward: bool
    flow_feedforward: bool
    id_feedforward: bool
    @staticmethod
    def defaults() -> ControllerParams:
        ...
    def __init__(self) -> None:
        ...
    @property
    def axis(self) -> AxisPair:
        """
        the two axes' gains (items write through)
        """
    @axis.setter
    def axis(self, arg0: typing.Any) -> None:
        ...
    @property
    def force_limit_fraction(self) -> float:
        ...
    @force_limit_fraction.setter
    def force_limit_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_valve_drop_pa(self) -> float:
        ...
    @min_valve_drop_pa.setter
    def min_valve_drop_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_hz(self) -> float:
        ...
    @rate_hz.setter
    def rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SupervisorParams:
    soft_limits: str
    def __init__(self) -> None:
        ...
    @property
    def accel_limit_mps2(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @accel_limit_mps2.setter
    def accel_limit_mps2(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def displacement_margin_m(self) -> float:
        ...
    @displacement_margin_m.setter
    def displacement_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def displacement_rate_max_mps(self) -> float:
        ...
    @displacement_rate_max_mps.setter
    def displacement_rate_max_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def end_stop_overtravel_m(self) -> float:
        ...
    @end_stop_overtravel_m.setter
    def end_stop_overtravel_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def engage_pressure_time_s(self) -> float:
        ...
    @engage_pressure_time_s.setter
    def engage_pressure_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def engage_speed_mps(self) -> float:
        ...
    @engage_speed_mps.setter
    def engage_speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def following_error_m(self) -> float:
        ...
    @following_error_m.setter
    def following_error_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def overrun_budget_s(self) -> float:
        ...
    @overrun_budget_s.setter
    def overrun_budget_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def park_accel_at_com_g(self) -> float:
        ...
    @park_accel_at_com_g.setter
    def park_accel_at_com_g(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def park_jerk_mps3(self) -> float:
        ...
    @park_jerk_mps3.setter
    def park_jerk_mps3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def park_velocity_mps(self) -> float:
        ...
    @park_velocity_mps.setter
    def park_velocity_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pressure_limit_pa(self) -> float:
        ...
    @pressure_limit_pa.setter
    def pressure_limit_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pressure_max_pa(self) -> float:
        ...
    @pressure_max_pa.setter
    def pressure_max_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pressure_min_pa(self) -> float:
        ...
    @pressure_min_pa.setter
    def pressure_min_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def soft_margin_m(self) -> float:
        ...
    @soft_margin_m.setter
    def soft_margin_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def soft_max_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @soft_max_m.setter
    def soft_max_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def soft_min_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @soft_min_m.setter
    def soft_min_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def stuck_samples(self) -> int:
        ...
    @stuck_samples.setter
    def stuck_samples(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def stuck_valve_min(self) -> float:
        ...
    @stuck_valve_min.setter
    def stuck_valve_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def supply_min_pa(self) -> float:
        ...
    @supply_min_pa.setter
    def supply_min_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_limit_mps(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @velocity_limit_mps.setter
    def velocity_limit_mps(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
class ServoAxisModel:
    """
    What the controller knows of one actuator (servo_model.hpp)
    """
    @property
    def area_cap_m2(self) -> float:
        ...
    @property
    def area_rod_m2(self) -> float:
        ...
    @property
    def coulomb_n(self) -> float:
        ...
    @property
    def cushion_length_m(self) -> float:
        ...
    @property
    def dead_volume_cap_m3(self) -> float:
        ...
    @property
    def dead_volume_rod_m3(self) -> float:
        ...
    @property
    def retracted_length_m(self) -> float:
        ...
    @property
    def stall_pull_n(self) -> float:
        ...
    @property
    def stall_push_n(self) -> float:
        ...
    @property
    def static_n(self) -> float:
        ...
    @property
    def stroke_m(self) -> float:
        ...
    @property
    def valve_bandwidth_hz(self) -> float:
        ...
    @property
    def valve_damping(self) -> float:
        ...
    @property
    def valve_gain(self) -> float:
        ...
    @property
    def valve_lap(self) -> float:
        ...
    @property
    def viscous_nspm(self) -> float:
        ...
class ServoModel:
    """
    What the controller knows of the rig (cpp/controller/servo_model.hpp).
    """
    def __init__(self, mechanism: MechanismParams, hydraulics: HydraulicParams) -> None:
        ...
    def axis(self, axis: typing.SupportsInt | typing.SupportsIndex) -> ServoAxisModel:
        ...
    def force_capability_n(self, axis: typing.SupportsInt | typing.SupportsIndex, force_sign: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], v_mps: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
        """
        Force the actuator can give in the direction of force_sign at velocity v, valve fully open, N
        """
    def natural_frequency_rad(self, axis: typing.SupportsInt | typing.SupportsIndex, s_m: typing.SupportsFloat | typing.SupportsIndex, mass_kg: typing.SupportsFloat | typing.SupportsIndex) -> float:
        """
        ωh² = βe/m·(A1²/V1 + A2²/V2), rad/s
        """
    def volumes(self, axis: typing.SupportsInt | typing.SupportsIndex, s_m: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        (cap, rod) chamber volumes at length s, m³
        """
    @property
    def bulk_modulus_pa(self) -> float:
        ...
    @property
    def mechanism_params(self) -> MechanismParams:
        ...
    @property
    def supply_pressure_pa(self) -> float:
        ...
    @property
    def tank_pressure_pa(self) -> float:
        ...
class ControllerLinearization:
    """
    The controller's linear form at rest (cpp/controller/linearize.hpp)
    """
    @property
    def dt_s(self) -> float:
        ...
    @property
    def flow_force_rate(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def flow_velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def force_gain_per_n(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def id_acceleration(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 2]"]:
        ...
    @property
    def id_position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 2]"]:
        ...
    @property
    def id_velocity(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 2]"]:
        ...
    @property
    def pid(self) -> tuple[PidLinear, PidLinear]:
        ...
class Controller:
    """
    The cascade on its ServoModel (cpp/controller/controller.hpp).
    """
    def linearize(self, s_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], p_meas_pa: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]) -> ControllerLinearization:
        """
        The linear form at rest at lengths s with measured pressures p (4)
        """
    @property
    def dt_s(self) -> float:
        ...
    @property
    def model(self) -> ServoModel:
        ...
class SensorParams:
    def __init__(self) -> None:
        ...
    @property
    def displacement_noise_m(self) -> float:
        ...
    @displacement_noise_m.setter
    def displacement_noise_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def displacement_offset_m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @displacement_offset_m.setter
    def displacement_offset_m(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def displacement_resolution_m(self) -> float:
        ...
    @displacement_resolution_m.setter
    def displacement_resolution_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pressure_noise_pa(self) -> float:
        ...
    @pressure_noise_pa.setter
    def pressure_noise_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pressure_offset_pa(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[4, 1]"]:
        ...
    @pressure_offset_pa.setter
    def pressure_offset_pa(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]) -> None:
        ...
    @property
    def pressure_resolution_pa(self) -> float:
        ...
    @pressure_resolution_pa.setter
    def pressure_resolution_pa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class SimulationParams:
    integrator: str
    mechanism_update: str
    def __init__(self) -> None:
        ...
    @property
    def plant_substeps(self) -> int:
        ...
    @plant_substeps.setter
    def plant_substeps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class Simulator:
    """
    C++ Simulator (cpp/sim/simulator.hpp): the true plant and the supervised controller on its own model, validated together.
    """
    def __init__(self, arg0: MechanismParams, arg1: HydraulicParams, arg2: PlantTruth, arg3: ControllerParams, arg4: SensorParams, arg5: SimulationParams, arg6: SupervisorParams) -> None:
        ...
    def run(self, s_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s_ref_dot: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s_ref_ddot: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], start: str = 'engaged') -> dict:
        """
        C++ simulate(): the closed loop on the reference; every row of every channel written
        """
    def run_open_loop(self, valve: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s0_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> dict:
        """
        C++ simulate_open_loop: the plant alone under valve commands (N, 2) from rest at s0; every row written (NaN from a failed sample on).
        """
    @property
    def controller(self) -> Controller:
        ...
    @property
    def dt_s(self) -> float:
        ...
    @property
    def park_lengths(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        ...
    @property
    def plant(self) -> Plant:
        ...
    @property
    def supervisor_params(self) -> SupervisorParams:
        """
        The supervisor's parameters as validated (soft limits resolved from the workspace)
        """
class ConfigFileError(ValueError):
    pass
class PlanParams:
    """
    C++ PlanParams (cpp/planner/params.hpp): the [plan] section
    """
    zero_phase: bool
    def __copy__(self) -> PlanParams:
        ...
    def __init__(self, **kwargs) -> None:
        ...
    def validate(self) -> None:
        """
        Checks the ranges of the configuration table; raises ConfigFileError naming the key (plan.…).
        """
    @property
    def accel_fraction(self) -> float:
        ...
    @accel_fraction.setter
    def accel_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drift_hz(self) -> float:
        ...
    @drift_hz.setter
    def drift_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def f_gr_hz(self) -> float:
        ...
    @f_gr_hz.setter
    def f_gr_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def filter_order(self) -> int:
        ...
    @filter_order.setter
    def filter_order(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def force_fraction(self) -> float:
        ...
    @force_fraction.setter
    def force_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lead_in_s(self) -> float:
        ...
    @lead_in_s.setter
    def lead_in_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def pitch_scale(self) -> float:
        ...
    @pitch_scale.setter
    def pitch_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def roll_scale(self) -> float:
        ...
    @roll_scale.setter
    def roll_scale(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def velocity_fraction(self) -> float:
        ...
    @velocity_fraction.setter
    def velocity_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def washout_hz(self) -> float:
        ...
    @washout_hz.setter
    def washout_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class LiveParams:
    """
    C++ LiveParams (cpp/live/live.hpp): the [live] section
    """
    def __copy__(self) -> LiveParams:
        ...
    def __init__(self) -> None:
        ...
    @property
    def cue_angle_max_rad(self) -> float:
        ...
    @cue_angle_max_rad.setter
    def cue_angle_max_rad(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cue_force_max_mps2(self) -> float:
        ...
    @cue_force_max_mps2.setter
    def cue_force_max_mps2(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cue_omega_max_radps(self) -> float:
        ...
    @cue_omega_max_radps.setter
    def cue_omega_max_radps(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def cue_timeout_s(self) -> float:
        ...
    @cue_timeout_s.setter
    def cue_timeout_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def estop_enable_delay_s(self) -> float:
        ...
    @estop_enable_delay_s.setter
    def estop_enable_delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def extrapolation_horizon_s(self) -> float:
        ...
    @extrapolation_horizon_s.setter
    def extrapolation_horizon_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fade_time_s(self) -> float:
        ...
    @fade_time_s.setter
    def fade_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def overrun_consecutive(self) -> int:
        ...
    @overrun_consecutive.setter
    def overrun_consecutive(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def playback_delay_s(self) -> float:
        ...
    @playback_delay_s.setter
    def playback_delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stall_limit_s(self) -> float:
        ...
    @stall_limit_s.setter
    def stall_limit_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def telemetry_rate_hz(self) -> float:
        ...
    @telemetry_rate_hz.setter
    def telemetry_rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ConfigParams:
    """
    C++ config::ConfigParams (cpp/config/schema.hpp): every section of a configuration
    """
    controller: ControllerParams
    hydraulics: HydraulicParams
    live: LiveParams
    mechanism: MechanismParams
    plan: PlanParams
    sensors: SensorParams
    simulation: SimulationParams
    supervisor: SupervisorParams
    truth: PlantTruth
    def __init__(self) -> None:
        ...
class ConfigField:
    """
    One key of the configuration table (C++ config::Field)
    """
    def __repr__(self) -> str:
        ...
    def get(self, params: ConfigParams) -> typing.Any:
        ...
    @property
    def all_or_none(self) -> bool:
        ...
    @property
    def choices(self) -> list[str]:
        ...
    @property
    def default(self) -> typing.Any:
        ...
    @property
    def doc(self) -> str:
        ...
    @property
    def hi(self) -> float:
        ...
    @property
    def hi_open(self) -> bool:
        ...
    @property
    def key(self) -> str:
        ...
    @property
    def lo(self) -> float:
        ...
    @property
    def lo_open(self) -> bool:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def range(self) -> str:
        ...
    @property
    def required_if_nonzero(self) -> str:
        ...
    @property
    def size(self) -> int:
        ...
    @property
    def table(self) -> str:
        ...
    @property
    def type(self) -> str:
        ...
    @property
    def unit(self) -> str:
        ...
    @property
    def written_if(self) -> str:
        ...
class Planner:
    """
    C++ Planner (cpp/planner/planner.hpp): the causal planning chain
    """
    def __init__(self) -> None:
        ...
    def configure(self, mechanism: Mechanism, plan: PlanParams, rate_hz: typing.SupportsFloat | typing.SupportsIndex, limits: dict) -> None:
        ...
    def run(self, omega: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> dict:
        """
        plan_sequence from rest over the loader's rates omega (N, 2), rad/s: every output as (N, 2) arrays (acted int32; roll_paper_rad, pitch_paper_rad (N,)) and the counters. Raises ValueError naming the sample where a kinematic problem fails.
        """
    @property
    def dt_s(self) -> float:
        ...
    @property
    def limits(self) -> dict:
        ...
def apply_truth(truth: PlantTruth, mechanism: MechanismParams, hydraulics: HydraulicParams) -> tuple[MechanismParams, HydraulicParams]:
    """
    The true plant's (MechanismParams, HydraulicParams): the nominal ones scaled by the truth's factors.
    """
def binary_packet(seq: typing.SupportsInt | typing.SupportsIndex, t_s: typing.SupportsFloat | typing.SupportsIndex, value: typing.Annotated[collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex], "FixedSize(6)"], pose: bool = False) -> bytes:
    """
    C++ write_binary_packet: the 72-byte binary cue packet (cpp/live/cue.hpp), value = ω x, y, z, f x, y, z (a pose: roll, pitch, then four zeros)
    """
def config_fields() -> list[ConfigField]:
    """
    The configuration table, in document order (C++ config::config_fields()).
    """
def config_markdown() -> str:
    """
    docs/configuration.md, generated from the table.
    """
def crc32(data: bytes) -> int:
    """
    C++ crc32: CRC-32 as zlib.crc32
    """
def drop_reasons() -> list:
    """
    the cue parser's and stream's drop reasons, as the exit summary and the telemetry spell them
    """
def fault_names() -> list[str]:
    """
    The names of the fault word's bits, bit 0 first (C++ fault_name, supervisor.hpp).
    """
def govern_reference(s_d: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], v_d: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], a_d: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s_min: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], s_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], v_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], a_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], dt_s: typing.SupportsFloat | typing.SupportsIndex, a_rest: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ..., a_drop: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32]]:
    """
    Pass-through reference governor (cpp/controller/governor.hpp) over N samples of both axes.
    """
def parse_message(data: bytes) -> dict:
    """
    C++ parse_message with the default [live] cue limits: {kind, reason | seq, t_s, value | command, intensity}
    """
def pid_linear(gains: PidGains, dt_s: typing.SupportsFloat | typing.SupportsIndex) -> PidLinear:
    ...
def pid_response(gains: PidGains, r: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], y: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], dt_s: typing.SupportsFloat | typing.SupportsIndex, ff: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    C++ pid_response: pid_update over r[k], y[k], ff[k] from a fresh state; returns (u, v), the saturated and unsaturated outputs.
    """
def planner_limits(simulator: Simulator, plan: PlanParams, grid: typing.SupportsInt | typing.SupportsIndex = 5) -> dict:
    """
    C++ planner_limits (cpp/planner/planner.hpp) from the simulator's controller model and configured supervisor: s_min_m, s_max_m, v_max_mps, a_max_mps2, a_rest_mps2, a_drop_mps2_per_mps2 (2 each).
    """
def read_config(doc: dict, params: ConfigParams, sections: collections.abc.Sequence[str] = [], sections_message: str = '') -> None:
    """
    Applies a parsed document over `params` (C++ config::read): absent keys keep their values; a bad key or value raises ConfigFileError "field: message". `sections` limits the top-level tables allowed.
    """
def simulate_batch(mechanism: MechanismParams, hydraulics: HydraulicParams, controller: ControllerParams, supervisor: SupervisorParams, simulation: SimulationParams, truths: collections.abc.Sequence[PlantTruth], sensors: collections.abc.Sequence[SensorParams], seeds: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], s_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s_ref_dot: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], s_ref_ddot: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> dict:
    """
    A batch of closed-loop runs on one reference (n, 2) each, run i with truths[i], sensors[i] and noise seed seeds[i], kept as their reduced figures (C++ simulate_batch; the GIL is released for the whole batch). Returns a dict of arrays, one row per run.
    """
def validate_config(params: ConfigParams, prefix: str = '') -> None:
    """
    The ranges of the table checked on `params` (keys starting with `prefix`); raises ConfigFileError.
    """
def write_config(params: ConfigParams) -> typing.Any:
    """
    The complete document for `params` as a dict (C++ config::write).
    """
BINARY_PACKET_MAGIC: int = 1280527665
BINARY_PACKET_SIZE: int = 72
BINARY_PACKET_VERSION: int = 1
__version__: str = '0.1.0'
