"""The loader's cab on its elastomer mounts: a rigid body on four spring-dampers, driven by the body's motion.

docs/ride-model.md §2.3 derives it and §3.2 gives the source, reason and range of every parameter. In short:

- **Cab.** One rigid body (mass, inertia about its mass centre, mass centre in the loader frame L) with six
  small degrees of freedom relative to the body, in body axes: ξ = (x, y, z) of its mass centre, m, and
  ρ = (roll, pitch, yaw), rad, a rotation vector.
- **Mounts.** Four, at the corners of a rectangle (centre ``mount_centre_m``, half-spacings a fore-aft and b
  lateral), each a vertical spring k_z and two shear springs ``mount_shear_ratio``·k_z. Rubber's damping is
  hysteretic (a loss factor that does not depend on frequency): it is represented by the equivalent viscous
  damping ζ = ``mount_damping_ratio`` in every mode, exact at each mode's frequency.
- **Drive.** The body (synthetic.RideModel) carries the mounts. In the body's axes the cab feels the body's
  acceleration at its mass centre and the body's angular acceleration as inertial forces, and gravity tilted by
  the body's attitude. The cab's reaction on the 17 t body is left out (a one-way drive): the cab is 6 % of the
  machine's mass and its modes lie above the body's.
- **Linear, exact discretisation.** The body and the cab together are one linear time-invariant system driven by
  the ground (first-order hold, as the body alone). The body is run first; the cab is then run on the exact
  discrete coupling to the body's states, so that near-equal body and cab frequencies cannot spoil the modal
  decomposition.
- **Outputs.** Kinematically exact for the poses the model gives: cab attitude R_body·exp([ρ]×), ω of the cab in
  cab axes, specific force at P1 (on the cab) in cab axes, roll and pitch of the cab.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg

__all__ = ["CAB_DOFS", "CabModel", "CabParams"]

G_MPS2 = 9.81
CAB_DOFS = ("surge", "sway", "bounce", "roll", "pitch", "yaw")  # ξ then ρ, body axes


@dataclass(frozen=True)
class CabParams:
    """The cab and its mounts, SI units; points in the loader frame L (origin at the rear-axle centre, x forward,
    y left, z up). The defaults are a ~1 t ROPS cab on four rubber mounts (docs/ride-model.md §3.2, where two of
    them are marked tuned; the cab layer's third tuned parameter, the lug amplitude, is the body's)."""

    mass_kg: float = 1000.0  # cab with ROPS, glazing, seat and operator
    inertia_kgm2: tuple[float, float, float] = (430.0, 480.0, 380.0)  # about its mass centre: roll, pitch, yaw
    cog_m: tuple[float, float, float] = (0.9, 0.0, 1.8)  # the cab's mass centre, 0.8 m above its floor
    mount_centre_m: tuple[float, float, float] = (0.65, 0.0, 0.9)  # centre of the four mounts, under the floor
    mount_half_spacing_m: tuple[float, float] = (0.6, 0.55)  # a (fore-aft), b (lateral)
    mount_stiffness_npm: float = 1.07e6  # vertical, per mount
    mount_shear_ratio: float = 0.25  # shear over vertical stiffness, both horizontal directions
    mount_damping_ratio: float = 0.07  # equivalent viscous damping ratio, every mode (hysteretic rubber)
    mount_travel_m: float = 0.010  # free travel to the snubbers, each direction

    def __post_init__(self) -> None:
        for name in ("mass_kg", "mount_stiffness_npm", "mount_shear_ratio", "mount_travel_m"):
            _check_positive(name, getattr(self, name))
        d = self.mount_damping_ratio
        if not _is_real(d) or not 0.0 <= d < 1.0:
            raise ValueError(f"mount_damping_ratio must be a finite number in [0, 1), got {d!r}")
        for name, n in (("inertia_kgm2", 3), ("cog_m", 3), ("mount_centre_m", 3), ("mount_half_spacing_m", 2)):
            v = getattr(self, name)
            try:
                a = np.asarray(v, dtype=float)
            except (TypeError, ValueError):
                a = None
            if a is None or a.shape != (n,) or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be {n} finite numbers, got {v!r}")
            object.__setattr__(self, name, tuple(float(c) for c in a))
        for name in ("inertia_kgm2", "mount_half_spacing_m"):
            v = getattr(self, name)
            if min(v) <= 0:
                raise ValueError(f"{name} must be positive, got {v!r}")
        ixx, iyy, izz = self.inertia_kgm2
        if ixx + iyy < izz or iyy + izz < ixx or izz + ixx < iyy:  # principal moments of a real body
            raise ValueError(
                f"inertia_kgm2 breaks the triangle inequality of a rigid body's inertia: {self.inertia_kgm2!r}"
            )


def _is_real(v) -> bool:
    ok = isinstance(v, int | float | np.integer | np.floating) and not isinstance(v, bool | np.bool_)
    return ok and math.isfinite(v)


def _check_positive(name: str, v) -> None:
    if not _is_real(v) or not v > 0:
        raise ValueError(f"{name} must be a finite number > 0, got {v!r}")


def skew(v: np.ndarray) -> np.ndarray:
    """[v]×, so that skew(v) @ w = v × w; v (..., 3) → (..., 3, 3)."""
    v = np.asarray(v, dtype=float)
    out = np.zeros((*v.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def rotation_and_jacobian(rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R = exp([ρ]×) and the right Jacobian J_r (Ṙ = R·[J_r·ρ̇]×) of rotation vectors ρ (N, 3): (N, 3, 3) each.
    With K = [ρ]× and K² = ρρᵀ − θ²·I: R = I + (sin θ/θ)·K + ((1 − cos θ)/θ²)·K², J_r = I − ((1 − cos θ)/θ²)·K +
    ((θ − sin θ)/θ³)·K²."""
    th2 = np.einsum("ni,ni->n", rho, rho)
    th = np.sqrt(th2)
    small = th < 1e-4
    t = np.where(small, 1.0, th)
    # series below 1e-4 rad, where the closed forms lose digits
    a = np.where(small, 1.0 - th2 / 6.0, np.sin(t) / t)[:, None, None]
    b = np.where(small, 0.5 - th2 / 24.0, (1.0 - np.cos(t)) / t**2)[:, None, None]
    c = np.where(small, 1.0 / 6.0 - th2 / 120.0, (t - np.sin(t)) / t**3)[:, None, None]
    k = skew(rho)
    kk = rho[:, :, None] * rho[:, None, :] - th2[:, None, None] * np.eye(3)
    eye = np.eye(3)
    return eye + a * k + b * kk, eye - b * k + c * kk


class CabModel:
    """The cab's linear equations relative to the body, in body axes:

        M·ẍ + C·ẋ + K·x = −M·S·q̈ + Gq·q,    x = (ξ, ρ) (6), q = (z, θ, φ, ψ) of the body (synthetic.RideModel)

    S maps the body's q̈ to the acceleration of the body frame at the cab's mass centre and the body's angular
    acceleration; Gq is the cab's weight seen from the tilted body, m·g·(θ, −φ, 0) on its mass centre.
    """

    def __init__(self, params: CabParams | None = None, body_cog_m=(1.24, 0.0, 0.55)) -> None:
        p = CabParams() if params is None else params
        self.params = p
        m = p.mass_kg
        self.cog = np.asarray(p.cog_m)
        a, b = p.mount_half_spacing_m
        c = np.asarray(p.mount_centre_m)
        # mounts: front left, front right, rear left, rear right
        self.mounts_m = c + np.array([[a, b, 0.0], [a, -b, 0.0], [-a, b, 0.0], [-a, -b, 0.0]])
        kz = p.mount_stiffness_npm
        self.mount_stiffness = np.diag([p.mount_shear_ratio * kz, p.mount_shear_ratio * kz, kz])
        # displacement of mount j relative to the body: ξ + ρ × r_j = T_j·x, r_j from the cab's mass centre
        self.T = np.array([np.hstack([np.eye(3), -skew(r - self.cog)]) for r in self.mounts_m])  # (4, 3, 6)
        self.K = sum(t.T @ self.mount_stiffness @ t for t in self.T)
        self.M = np.diag([m, m, m, *p.inertia_kgm2])
        lam, phi = scipy.linalg.eigh(self.K, self.M)  # mass-normalised: φᵀMφ = I
        if lam.min() <= 0:
            raise ValueError(f"the mounts do not hold the cab in every direction (stiffness eigenvalue {lam.min():g})")
        self._omega = np.sqrt(lam)
        self._shapes = phi
        zeta = p.mount_damping_ratio
        self.C = self.M @ phi @ np.diag(2.0 * zeta * self._omega) @ phi.T @ self.M
        # body q̈ → (acceleration of the body frame at the cab's mass centre, body angular acceleration), linear:
        # α = (φ̈, θ̈, 0), a = z̈·e_z + α × d, d from the body's mass centre to the cab's
        d = self.cog - np.asarray(body_cog_m, dtype=float)
        alpha_of_q = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [0, 0, 0, 0]], dtype=float)
        self.S = np.vstack([np.array([[0, 0, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0]]) - skew(d) @ alpha_of_q, alpha_of_q])
        self.Gq = np.zeros((6, 4))
        self.Gq[0, 1], self.Gq[1, 2] = m * G_MPS2, -m * G_MPS2
        self.body_to_cab_m = d

    # ---- modes and statics ---------------------------------------------------------------------------------------
    def natural_frequencies_hz(self) -> dict[str, float]:
        """Undamped natural frequencies, Hz, each mode named by the degree of freedom with most of its kinetic
        energy (coupled rocking modes by their larger motion; a repeated name gets " 2")."""
        out: dict[str, float] = {}
        for j in np.argsort(self._omega):
            energy = self._shapes[:, j] ** 2 * np.diag(self.M)
            name = CAB_DOFS[int(np.argmax(energy))]
            out[name if name not in out else f"{name} 2"] = float(self._omega[j] / (2.0 * np.pi))
        return out

    def damping_ratios(self) -> dict[str, float]:
        """ζ of every mode: the mounts' damping ratio, by construction (hysteretic rubber)."""
        return dict.fromkeys(self.natural_frequencies_hz(), float(self.params.mount_damping_ratio))

    def static_mount_deflection_m(self) -> np.ndarray:
        """(4, 3) deflection of each mount (front left, front right, rear left, rear right; x, y, z), m, under the
        cab's weight on a level body: what the mounts carry at rest, which the model's motion is measured from."""
        x = np.linalg.solve(self.K, np.array([0, 0, -self.params.mass_kg * G_MPS2, 0, 0, 0]))
        return np.einsum("jik,k->ji", self.T, x)

    def transmissibility(self, freqs_hz, axis: str = "roll") -> np.ndarray:
        """Complex ratio of the cab's absolute rotation to the body's, for a harmonic body roll (axis "roll") or
        pitch ("pitch") at each frequency: 1 well below the mounts' modes, falling well above them."""
        col = {"roll": 2, "pitch": 1}[axis]
        row = {"roll": 3, "pitch": 4}[axis]
        out = []
        for f in np.atleast_1d(np.asarray(freqs_hz, dtype=float)):
            w = 2.0 * np.pi * f
            q = np.zeros(4)
            q[col] = 1.0
            rhs = self.M @ self.S @ q * w**2 + self.Gq @ q  # q̈ = −ω²·q
            x = np.linalg.solve(self.K + 1j * w * self.C - w**2 * self.M, rhs)
            out.append(1.0 + x[row])
        return np.array(out)

    # ---- time histories ------------------------------------------------------------------------------------------
    def matrices(self, body) -> tuple[np.ndarray, np.ndarray]:
        """(A, B) of body and cab together, state (q, q̇, x, ẋ) (20), input (u, u̇) (8) of the ground."""
        nb = body.A.shape[0]
        minv = np.diag(1.0 / np.diag(self.M))
        # q̈ = A_qq·(q, q̇) + B_q·U, the body's last four rows
        a_q, b_q = body.A[4:], body.B[4:]
        A = np.zeros((nb + 12, nb + 12))
        B = np.zeros((nb + 12, body.B.shape[1]))
        A[:nb, :nb], B[:nb] = body.A, body.B
        A[nb : nb + 6, nb + 6 :] = np.eye(6)
        A[nb + 6 :, nb : nb + 6] = -minv @ self.K
        A[nb + 6 :, nb + 6 :] = -minv @ self.C
        A[nb + 6 :, :nb] = -self.S @ a_q
        A[nb + 6 :, :4] += minv @ self.Gq
        B[nb + 6 :] = -self.S @ b_q
        return A, B

    def simulate(self, body, dt_s: float, u: np.ndarray, du: np.ndarray, xb: np.ndarray, ddq: np.ndarray):
        """x, ẋ, ẍ ((N, 6) each) of the cab relative to the body, for the body's states xb = (q, q̇) (N, 8) and
        accelerations ddq (N, 4) on the ground inputs u, du (N, 4), from the cab's quasi-static equilibrium on the
        body's first sample."""
        from .synthetic import foh_discretise, modal_run

        A, B = self.matrices(body)
        phi, g0, g1 = foh_discretise(A, B, dt_s)
        nb = xb.shape[1]
        uu = np.hstack([u, du])
        drive = xb[:-1] @ phi[nb:, :nb].T + uu[:-1] @ g0[nb:].T + uu[1:] @ g1[nb:].T
        x0 = np.concatenate([np.linalg.solve(self.K, self.Gq @ xb[0, :4] - self.M @ self.S @ ddq[0]), np.zeros(6)])
        xc = modal_run(phi[nb:, nb:], drive, x0)
        x, dx = xc[:, :6], xc[:, 6:]
        ddx = (-(ddq @ self.S.T) @ self.M.T + xb[:, :4] @ self.Gq.T - x @ self.K.T - dx @ self.C.T) / np.diag(self.M)
        return x, dx, ddx

    def mount_deflection_m(self, x: np.ndarray) -> np.ndarray:
        """(N, 4, 3) deflection of each mount from its static state, m, for cab motions x (N, 6)."""
        return np.einsum("jik,nk->nji", self.T, x)

    def kinematics(self, imu_point_m, roll, pitch, omega_b, alpha_b, up_g, x, dx, ddx):
        """The cab's ride, exact for its pose: body attitude R_b = Ry(pitch)·Rx(roll) (body rates omega_b,
        alpha_b and the body's specific force at its mass centre's vertical line up_g = (g + z̈)·up, (N, 3) each),
        cab attitude R_b·exp([ρ]×). Returns ω of the cab (cab axes), the specific force at imu_point_m (a point of
        the cab, L) in cab axes, and the cab's roll and pitch (Z-Y-X, the yaw ρ_z does not enter them)."""
        xi, rho, dxi, drho, ddxi, ddrho = x[:, :3], x[:, 3:], dx[:, :3], dx[:, 3:], ddx[:, :3], ddx[:, 3:]
        R, Jr = rotation_and_jacobian(rho)
        Rt = np.transpose(R, (0, 2, 1))
        w_rel = np.einsum("nij,nj->ni", Jr, drho)  # the cab's rate relative to the body, in cab axes
        wb_c = np.einsum("nij,nj->ni", Rt, omega_b)
        omega = wb_c + w_rel
        # dω/dt: the derivative of J_r·ρ̇ is J_r·ρ̈ plus terms of order |ρ|·|ρ̇|² (below 1e-4 of α here)
        alpha = np.einsum("nij,nj->ni", Rt, alpha_b) - np.cross(w_rel, wb_c) + np.einsum("nij,nj->ni", Jr, ddrho)
        d = self.body_to_cab_m + xi
        f_cg = up_g + np.cross(alpha_b, d) + np.cross(omega_b, np.cross(omega_b, d)) + 2.0 * np.cross(omega_b, dxi)
        f_cg = np.einsum("nij,nj->ni", Rt, f_cg + ddxi)
        r = np.asarray(imu_point_m, dtype=float) - self.cog
        accel = f_cg + np.cross(alpha, r) + np.cross(omega, np.cross(omega, r))
        # the third row of R_c = R_b·R, which is all roll and pitch need; R_b's third row is "up" in body axes
        sr, cr, sp, cp = np.sin(roll), np.cos(roll), np.sin(pitch), np.cos(pitch)
        row = np.einsum("nj,njk->nk", np.column_stack([-sp, cp * sr, cp * cr]), R)
        cab_pitch = -np.arcsin(np.clip(row[:, 0], -1.0, 1.0))
        cab_roll = np.arctan2(row[:, 1], row[:, 2])
        return omega, accel, cab_roll, cab_pitch
