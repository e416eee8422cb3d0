"""A synthetic wheel-loader ride: the cab on its mounts (ride/cab.py) on a rigid body on four tyres, driven over an
ISO 8608 terrain; preset "body" is the body alone.

docs/ride-model.md derives the model, gives the source or the reason for every default, and the calibration
against the paper's measured ride (§4) and its power finding. In short (the body; the cab is in ride/cab.py):

- **Body.** The loader's front and rear frames, locked together by the articulation joint when driving straight,
  are one rigid body. About its static equilibrium it has three degrees of freedom: bounce ``z`` of the mass
  centre G (up +), pitch ``θ`` (right-handed about y, so +θ lowers the front) and roll ``φ`` (right-handed about
  x, so +φ raises the left side).
- **Axles.** The front axle is rigid with the body. The rear axle swings in roll about a longitudinal pin at its
  centre (the origin of the loader frame L), so its roll ``ψ`` is a fourth degree of freedom. The pin passes no
  moment about x, so the body's roll is carried by the front tyres alone.
- **Tyres.** Each is a vertical spring and a viscous damper between the ground under it and its wheel (the
  ground averaged over the tyre's contact length with ``tyre_enveloping``, else a point contact; always in
  contact: the Ride's meta reports how often a tyre would have to pull, and its warnings say
  so when that exceeds 1 % of the drive). Only vertical forces act, so G has no horizontal acceleration and the
  body turns about axes through G.
- **Ground.** Left and right tracks of an ISO 8608 profile (class ``terrain_class``), correlated as on an
  isotropic surface (times ``long_wave_correlation``) unless ``track_correlation`` is given; the rear wheels
  follow the front ones wheelbase/speed later. On top, the periodic profile of the tyre lugs: fundamental
  speed/lug pitch, with harmonics, at its own phase under each tyre.
- **Integration.** The equations are linear (small angles: at the ±6° the loader reaches, sin θ and θ differ by
  0.2 %). They are discretised exactly for inputs linear between samples (first-order hold, matrix exponential
  of the augmented system) and run in modal coordinates by scipy.signal.lfilter: no Python loop over time.
- **Outputs.** Kinematically exact for the model's attitude, so the returned Ride is self-consistent: roll and
  pitch are Z-Y-X Euler angles with zero yaw (the convention of :meth:`Ride.attitude`), ω is the body rate of
  that attitude, and the specific force at P1 is f = α × r + ω × (ω × r) + Rᵀ·(g + z̈)·e_z, r = P1 − G, in body
  axes (so it reads (0, 0, +g) at rest). With the cab (the default preset) the Ride's ω, f at P1, roll and pitch
  are the cab's, exact for its pose on the body, and the body's own are kept in ``meta["body"]``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace

import numpy as np
import scipy.fft
import scipy.interpolate
import scipy.linalg
import scipy.signal
import scipy.special

from ._ride import Ride
from .cab import CabModel, CabParams

__all__ = [
    "DEFAULT_SEED",
    "G_MPS2",
    "ISO8608_GD_N0_M3",
    "ISO8608_N0_CPM",
    "RideModel",
    "RideModelParams",
    "ground_under_tyres",
    "iso8608_class_band_m3",
    "iso8608_psd",
    "iso8608_tracks",
    "isotropic_coherence",
    "synthetic",
]

G_MPS2 = 9.81
DEFAULT_SEED = 87
LIFT_OFF_WARNING_FRACTION = 0.01  # a tyre that would pull for longer than this share of the drive warns
PROFILE_DX_M = 0.02  # spacing of the grid the terrain is drawn on, m (0.35 m waves: 18 points each)
ISO8608_N0_CPM = 0.1  # the reference spatial frequency n0 of ISO 8608, cycles/m
# Geometric mean of Gd(n0) for each ISO 8608 class, m³ (= m²/(cycles/m)): 16e-6 for A, ×4 from class to class.
ISO8608_GD_N0_M3 = {c: 16e-6 * 4.0**k for k, c in enumerate("ABCDEFGH")}


@dataclass(frozen=True)
class RideModelParams:
    """Parameters of the synthetic ride, SI units; points in the loader frame L (origin at the rear-axle centre,
    x forward, y left, z up).

    The defaults describe an empty ~17 t ZL50-class wheel loader on 23.5-25 tyres driving at 1.5 m/s over an
    undulating class-F site. docs/ride-model.md gives the reason and range of each value, and names the four that
    were tuned so that the body-only drive reproduced the paper's measured angle ranges (§4): terrain_gd_n0_m3,
    waviness, long_wave_correlation and speed_mps (the first and third re-tuned with the cab layer), and
    lug_amplitude_m, tuned as one of the cab layer's three (§5). With them the model is calibrated, not
    predictive. BODY_PRESET_PARAMS holds the body-only preset's values.
    """

    # ---- body ----------------------------------------------------------------------------------------------------
    mass_kg: float = 17000.0  # operating mass, axles and wheels included
    pitch_inertia_kgm2: float = 85000.0  # about the lateral axis through G (radius of gyration 2.24 m)
    roll_inertia_kgm2: float = 15000.0  # about the longitudinal axis through G, rear axle excluded (0.94 m)
    cog_m: tuple[float, float, float] = (1.24, 0.0, 0.55)  # G: 45 % of the weight on the front axle
    wheelbase_m: float = 2.76  # paper §4
    track_m: float = 2.25  # distance between the wheel planes (the paper's "2760 mm" repeats the wheelbase)
    rear_axle_roll_inertia_kgm2: float = 1400.0  # rear axle with its two wheels, about the pin
    # ---- tyres ---------------------------------------------------------------------------------------------------
    tyre_stiffness_npm: float = 1.2e6  # vertical, per tyre (23.5-25 L-3 at working pressure)
    tyre_damping_ratio: float = 0.07  # sets c = 2ζ·√(k·m/4) per tyre
    tyre_radius_m: float = 0.8  # unloaded radius of a 23.5-25 (overall diameter ≈ 1.6 m)
    tyre_enveloping: bool = True  # average the ground over each axle's contact length (else a point contact)
    # ---- terrain ---------------------------------------------------------------------------------------------------
    terrain_class: str = "F"
    terrain_gd_n0_m3: float | None = 15.25e-3  # Gd(n0) inside the class's band; None: the class's geometric mean
    speed_mps: float = 1.5  # 0: standing still
    waviness: float = 3.0  # ISO 8608 exponent w in Gd(n) = Gd(n0)·(n/n0)^−w
    n_min_cpm: float = 0.011  # the profile's band, cycles/m: ISO 8608's 90 m waves ...
    n_max_cpm: float = 10.0  # ... to 0.1 m, ISO 8608's law carried past its 2.83 cycles/m; the contact filters it
    track_correlation: float | None = None  # left/right correlation at every wavelength; None: isotropic surface
    long_wave_correlation: float = 0.953  # with track_correlation None: the isotropic coherence times this
    # ---- lugs ------------------------------------------------------------------------------------------------------
    lug_pitch_m: float = 0.25  # ground distance between successive lug bars under one tyre
    lug_amplitude_m: float = 0.006  # vertical amplitude of the lug profile's fundamental
    lug_harmonics: int = 3  # the fundamental and lug_harmonics − 1 overtones
    lug_harmonic_ratio: float = 0.5  # harmonic h has the amplitude lug_amplitude_m · ratio^(h − 1)
    # ---- points ----------------------------------------------------------------------------------------------------
    imu_point_m: tuple[float, float, float] = (0.9, 0.0, 1.0)  # P1: cab floor, ahead of and above the rear axle
    cab_point_m: tuple[float, float, float] = (0.9, 0.0, 1.8)  # the cab's mass centre

    def __post_init__(self) -> None:
        for name in (
            "mass_kg",
            "pitch_inertia_kgm2",
            "roll_inertia_kgm2",
            "wheelbase_m",
            "track_m",
            "rear_axle_roll_inertia_kgm2",
            "tyre_stiffness_npm",
            "tyre_radius_m",
            "n_min_cpm",
            "n_max_cpm",
            "lug_pitch_m",
        ):
            _check_real(name, getattr(self, name), lower=0.0, strict=True)
        for name in ("speed_mps", "tyre_damping_ratio", "lug_amplitude_m", "lug_harmonic_ratio"):
            _check_real(name, getattr(self, name), lower=0.0)
        _check_real("waviness", self.waviness, lower=0.0, strict=True)
        if self.track_correlation is not None:
            _check_real("track_correlation", self.track_correlation, lower=-1.0, upper=1.0)
        _check_real("long_wave_correlation", self.long_wave_correlation, lower=0.0, upper=1.0)
        if self.n_max_cpm <= self.n_min_cpm:
            raise ValueError(f"n_max_cpm must exceed n_min_cpm = {self.n_min_cpm!r}, got {self.n_max_cpm!r}")
        if not isinstance(self.terrain_class, str) or self.terrain_class not in ISO8608_GD_N0_M3:
            raise ValueError(f"terrain_class must be one of the ISO 8608 classes A..H, got {self.terrain_class!r}")
        if self.terrain_gd_n0_m3 is not None:
            _check_real("terrain_gd_n0_m3", self.terrain_gd_n0_m3, lower=0.0)
            lo, hi = iso8608_class_band_m3(self.terrain_class)
            if not lo <= self.terrain_gd_n0_m3 <= hi:
                raise ValueError(
                    f"terrain_gd_n0_m3 must lie in class {self.terrain_class}'s band [{lo:g}, {hi:g}] m³, "
                    f"got {self.terrain_gd_n0_m3!r}"
                )
        if not isinstance(self.tyre_enveloping, bool | np.bool_):
            raise ValueError(f"tyre_enveloping must be True or False, got {self.tyre_enveloping!r}")
        if isinstance(self.lug_harmonics, bool) or not isinstance(self.lug_harmonics, int) or self.lug_harmonics < 1:
            raise ValueError(f"lug_harmonics must be an integer ≥ 1, got {self.lug_harmonics!r}")
        for name in ("cog_m", "imu_point_m", "cab_point_m"):
            v = getattr(self, name)
            try:
                a = np.asarray(v, dtype=float)
            except (TypeError, ValueError):
                a = None
            if a is None or a.shape != (3,) or not np.all(np.isfinite(a)):
                raise ValueError(f"{name} must be three finite coordinates (x, y, z), m, got {v!r}")
            object.__setattr__(self, name, tuple(float(c) for c in a))
        if not 0.0 < self.cog_m[0] < self.wheelbase_m:
            raise ValueError(
                f"cog_m[0] must lie between the axles, in (0, {self.wheelbase_m:g}) m, got {self.cog_m[0]!r}"
            )

    @property
    def gd_n0_m3(self) -> float:
        """The profile's Gd(n0), m³: ``terrain_gd_n0_m3``, or the class's geometric mean."""
        return ISO8608_GD_N0_M3[self.terrain_class] if self.terrain_gd_n0_m3 is None else float(self.terrain_gd_n0_m3)

    @property
    def lug_frequency_hz(self) -> float:
        """The lug-passing frequency, speed / lug pitch, Hz."""
        return self.speed_mps / self.lug_pitch_m


def _check_real(name: str, value, lower: float | None = None, upper: float | None = None, strict: bool = False):
    ok = isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool | np.bool_)
    ok = ok and math.isfinite(value)
    if ok and lower is not None:
        ok = value > lower if strict else value >= lower
    if ok and upper is not None:
        ok = value <= upper
    if not ok:
        if lower is None:
            want = "a finite number"
        elif upper is None:
            want = f"a finite number {'>' if strict else '≥'} {lower:g}"
        else:
            want = f"a finite number in [{lower:g}, {upper:g}]"
        raise ValueError(f"{name} must be {want}, got {value!r}")


# ---- terrain -------------------------------------------------------------------------------------------------------
def iso8608_class_band_m3(terrain_class: str) -> tuple[float, float]:
    """The Gd(n0) band of an ISO 8608 class, m³: half to twice its geometric mean (A from 0, H without bound)."""
    if not isinstance(terrain_class, str) or terrain_class not in ISO8608_GD_N0_M3:
        raise ValueError(f"terrain_class must be one of the ISO 8608 classes A..H, got {terrain_class!r}")
    g = ISO8608_GD_N0_M3[terrain_class]
    return (0.0 if terrain_class == "A" else g / 2.0, math.inf if terrain_class == "H" else 2.0 * g)


def iso8608_psd(n_cpm, terrain_class: str, waviness: float = 2.0, gd_n0_m3: float | None = None) -> np.ndarray:
    """One-sided displacement PSD Gd(n) = Gd(n0)·(n/n0)^−w at spatial frequencies n (cycles/m), m³.

    Gd(n0) is the geometric mean of class ``terrain_class``, or ``gd_n0_m3`` if given.
    """
    if not isinstance(terrain_class, str) or terrain_class not in ISO8608_GD_N0_M3:
        raise ValueError(f"terrain_class must be one of the ISO 8608 classes A..H, got {terrain_class!r}")
    g = ISO8608_GD_N0_M3[terrain_class] if gd_n0_m3 is None else gd_n0_m3
    return g * (np.asarray(n_cpm, dtype=float) / ISO8608_N0_CPM) ** (-waviness)


def isotropic_coherence(n_cpm, track_m: float, waviness: float = 2.0) -> np.ndarray:
    """Correlation between two parallel tracks ``track_m`` apart on an isotropic surface, per spatial frequency.

    If every straight line across a homogeneous isotropic surface has the PSD Gd ∝ n^−w, the cross-spectrum of two
    parallel lines a distance B apart, over their auto-spectrum, is 2^(1−ν)·x^ν·K_ν(x)/Γ(ν), ν = w/2, x = 2π·n·B
    (for w = 2: x·K₁(x)). It is real, 1 for waves much longer than B and falls to 0 for shorter ones.
    """
    nu = waviness / 2.0
    x = np.maximum(2.0 * np.pi * np.asarray(n_cpm, dtype=float) * track_m, 1e-12)
    return 2.0 ** (1.0 - nu) * x**nu * scipy.special.kv(nu, x) / scipy.special.gamma(nu)


def iso8608_tracks(
    n_samples: int,
    dx_m: float,
    terrain_class: str,
    rng: np.random.Generator,
    *,
    gd_n0_m3: float | None = None,
    waviness: float = 2.0,
    n_min_cpm: float = 0.011,
    n_max_cpm: float = 2.83,
    track_correlation: float | None = None,
    track_m: float = 2.25,
    long_wave_correlation: float = 1.0,
) -> np.ndarray:
    """Left and right ISO 8608 profiles on the grid x_j = j·dx_m, j < n_samples: (2, n_samples) heights, m.

    Gaussian and periodic over n_samples·dx_m (the spectrum is drawn on the FFT grid), limited to
    [n_min_cpm, n_max_cpm]. Each track has the one-sided PSD :func:`iso8608_psd`; at each spatial frequency the two
    are correlated by ``track_correlation``, or if None by ``long_wave_correlation`` × :func:`isotropic_coherence`.
    """
    if not isinstance(n_samples, int | np.integer) or n_samples < 2:
        raise ValueError(f"n_samples must be an integer ≥ 2, got {n_samples!r}")
    _check_real("dx_m", dx_m, lower=0.0, strict=True)
    spec = _track_spectra(
        n_samples,
        dx_m,
        rng,
        terrain_class,
        gd_n0_m3,
        waviness,
        n_min_cpm,
        n_max_cpm,
        track_correlation,
        track_m,
        long_wave_correlation,
    )
    return _heights(spec, n_samples, dx_m, 0.0, slope=False)


def _track_spectra(n, dx, rng, terrain_class, gd_n0, waviness, n_min, n_max, rho, track_m, rho_long=1.0):
    """rfft coefficients (2, n//2 + 1) of the left and right tracks."""
    nk = np.fft.rfftfreq(n, dx)
    band = (nk >= n_min) & (nk <= n_max) & (nk > 0)
    gd = np.zeros_like(nk)
    gd[band] = iso8608_psd(nk[band], terrain_class, waviness, gd_n0)
    # The bin's cosine, 2·Re(c·e^{jθ})/n with Re c, Im c ~ N(0, s²·n²), has variance 4s²; the bin must hold Gd·Δn.
    s = np.sqrt(gd / (n * dx) / 4.0)
    draw = rng.standard_normal((2, 2, nk.size)) * s  # [common, difference] × [real, imaginary]
    common = draw[0, 0] + 1j * draw[0, 1]
    differ = draw[1, 0] + 1j * draw[1, 1]
    if rho is None:
        rho = np.where(band, rho_long * isotropic_coherence(nk, track_m, waviness), 1.0)
    a, b = np.sqrt((1.0 + rho) / 2.0), np.sqrt((1.0 - rho) / 2.0)
    return n * np.stack([a * common + b * differ, a * common - b * differ])


def _heights(spec, n, dx, shift_m, slope: bool) -> np.ndarray:
    """Heights at x_j + shift_m (exact, by a phase shift), and with ``slope`` also dz/dx: then (2, ...)."""
    nk = np.fft.rfftfreq(n, dx)
    s = spec * np.exp(2j * np.pi * nk * shift_m)
    z = scipy.fft.irfft(s, n, axis=-1)
    if not slope:
        return z
    return np.stack([z, scipy.fft.irfft(s * (2j * np.pi * nk), n, axis=-1)])


# ---- the mechanical model ------------------------------------------------------------------------------------------
class RideModel:
    """The linear equations of motion about static equilibrium, M q̈ + C q̇ + K q = Jᵀ(k·u + c·u̇).

    q = (z, θ, φ, ψ): bounce of G (m, up), body pitch (rad, +front down), body roll (rad, +left up), rear-axle roll
    (rad, +left up). u: the ground heights under the tyres, in the order :attr:`TYRES`, m. J maps q to the
    vertical displacements of the wheels, w = J·q; each tyre pushes k·(u − w) + c·(u̇ − ẇ) upwards.
    """

    TYRES = ("front left", "front right", "rear left", "rear right")
    MODES = ("bounce", "pitch", "roll", "rear axle roll")

    def __init__(self, params: RideModelParams | None = None) -> None:
        p = RideModelParams() if params is None else params
        self.params = p
        a = p.wheelbase_m - p.cog_m[0]  # from G forward to the front axle
        b = p.cog_m[0]  # from G back to the rear axle and its pin
        h = p.track_m / 2.0
        self.J = np.array([[1.0, -a, h, 0.0], [1.0, -a, -h, 0.0], [1.0, b, 0.0, h], [1.0, b, 0.0, -h]])
        self.M = np.diag([p.mass_kg, p.pitch_inertia_kgm2, p.roll_inertia_kgm2, p.rear_axle_roll_inertia_kgm2])
        self.k = p.tyre_stiffness_npm
        self.c = 2.0 * p.tyre_damping_ratio * math.sqrt(p.tyre_stiffness_npm * p.mass_kg / 4.0)
        self.K = self.k * self.J.T @ self.J
        self.C = self.c * self.J.T @ self.J
        self._minv = np.diag(1.0 / np.diag(self.M))
        self.A = np.block([[np.zeros((4, 4)), np.eye(4)], [-self._minv @ self.K, -self._minv @ self.C]])
        self.B = np.block([[np.zeros((4, 8))], [self._minv @ (self.k * self.J.T), self._minv @ (self.c * self.J.T)]])

    def static_tyre_loads_n(self) -> np.ndarray:
        """Static load on each tyre (order :attr:`TYRES`), N."""
        p = self.params
        front = p.mass_kg * G_MPS2 * p.cog_m[0] / p.wheelbase_m
        return np.array([front, front, p.mass_kg * G_MPS2 - front, p.mass_kg * G_MPS2 - front]) / 2.0

    def natural_frequencies_hz(self) -> dict[str, float]:
        """Undamped natural frequency of each mode, Hz; the bounce/pitch pair is named by its larger motion."""
        lam, vec = scipy.linalg.eigh(self.K, self.M)
        out = {}
        for j in np.argsort(lam):
            energy = vec[:, j] ** 2 * np.diag(self.M)
            out[self.MODES[int(np.argmax(energy))]] = float(np.sqrt(lam[j]) / (2.0 * np.pi))
        return out

    def damping_ratios(self) -> dict[str, float]:
        """Modal damping ratio of each mode. C = (c/k)·K, so the modes stay real and ζ_i = (c/k)·ω_i/2."""
        return {m: float(self.c / self.k * np.pi * f) for m, f in self.natural_frequencies_hz().items()}

    def discretise(self, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Exact first-order-hold step x[k+1] = Φ·x[k] + Γ0·U[k] + Γ1·U[k+1], state x = (q, q̇), input U = (u, u̇)."""
        return foh_discretise(self.A, self.B, dt_s)

    def simulate(self, dt_s: float, u: np.ndarray, du: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """q, q̇, q̈ ((N, 4) each) for ground heights u and their rates du ((N, 4)), starting from rest in the
        quasi-static equilibrium on u[0]."""
        phi, g0, g1 = self.discretise(dt_s)
        uu = np.hstack([u, du])
        x0 = np.concatenate([np.linalg.solve(self.K, self.k * self.J.T @ u[0]), np.zeros(4)])
        x = modal_run(phi, uu[:-1] @ g0.T + uu[1:] @ g1.T, x0)
        q, dq = x[:, :4], x[:, 4:]
        ddq = (-q @ self.K.T - dq @ self.C.T + (self.k * u + self.c * du) @ self.J) @ self._minv.T
        return q, dq, ddq

    def contact_lengths_m(self) -> tuple[float, float]:
        """Tyre contact length of the front and the rear axle, m: the chord 2·√(2Rδ − δ²) of the tyre's radius R
        at its static deflection δ (load over stiffness)."""
        loads = self.static_tyre_loads_n()
        out = []
        for load in (loads[0], loads[2]):
            delta = load / self.k
            out.append(2.0 * math.sqrt(max(2.0 * self.params.tyre_radius_m * delta - delta**2, 0.0)))
        return out[0], out[1]


def foh_discretise(A: np.ndarray, B: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Φ, Γ0, Γ1) of ẋ = A·x + B·U for U linear between samples (first-order hold), exact: x[k+1] = Φ·x[k] +
    Γ0·U[k] + Γ1·U[k+1], from the matrix exponential of the augmented system (as scipy.signal.lsim does)."""
    n, m = A.shape[0], B.shape[1]
    big = np.zeros((n + 2 * m, n + 2 * m))
    big[:n, :n] = A * dt_s
    big[:n, n : n + m] = B * dt_s
    big[n : n + m, n + m :] = np.eye(m)
    e = scipy.linalg.expm(big)
    phi, g1, g2 = e[:n, :n], e[:n, n : n + m], e[:n, n + m :]
    return phi, g1 - g2, g2


def modal_run(phi: np.ndarray, drive: np.ndarray, x0: np.ndarray) -> np.ndarray:
    """x[k+1] = Φ·x[k] + drive[k] from x0, (N, n) with N = len(drive) + 1: in Φ's eigen-coordinates each state is
    one first-order recursion, run by scipy.signal.lfilter (no Python loop over samples). Φ and the drive are
    real, so of each complex-conjugate pair of modes one is run and the state takes twice its real part."""
    lam, vec = np.linalg.eig(phi)
    vinv = np.linalg.inv(vec)
    keep = np.flatnonzero(lam.imag >= 0)  # one of each conjugate pair, and the real modes
    weight = np.where(lam[keep].imag > 0, 2.0, 1.0)
    d = drive @ vinv[keep].T
    y0 = vinv[keep] @ x0
    y = np.empty((drive.shape[0] + 1, keep.size), dtype=complex)
    y[0] = y0
    for j in range(keep.size):  # y_j[k+1] = λ_j·y_j[k] + d_j[k]
        lj = lam[keep[j]]
        y[1:, j], _ = scipy.signal.lfilter([1.0], [1.0, -lj], d[:, j], zi=[lj * y0[j]])
    return (y @ (vec[:, keep] * weight).T).real


# ---- the ride ------------------------------------------------------------------------------------------------------
# The presets: the body ride's parameters, the cab's (None: no cab, the body's own motion) and the default seed.
# "cab" (the default) is the loader's cab on its mounts over the enveloped terrain, calibrated in
# docs/ride-model.md §5; "body" is the body-only ride as calibrated before the cab layer (point contact, the
# terrain cut at 2.83 cycles/m), kept for comparison and reproducibility.
BODY_PRESET_PARAMS = RideModelParams(
    tyre_enveloping=False,
    n_max_cpm=2.83,
    terrain_gd_n0_m3=14.9e-3,
    long_wave_correlation=0.96,
    lug_amplitude_m=0.002,
)
PRESETS = ("cab", "body")
DEFAULT_SEEDS = {"cab": DEFAULT_SEED, "body": 87}


def preset(name: str) -> tuple[RideModelParams, CabParams | None, int]:
    """(body parameters, cab parameters or None, default seed) of a ride preset, "cab" or "body"."""
    if name == "cab":
        return RideModelParams(), CabParams(), DEFAULT_SEEDS["cab"]
    if name == "body":
        return BODY_PRESET_PARAMS, None, DEFAULT_SEEDS["body"]
    raise ValueError(f"preset must be one of {', '.join(repr(p) for p in PRESETS)}, got {name!r}")


def _resolve(preset, seed, params, cab, overrides: dict):
    """The ride's body parameters, cab parameters (None: no cab) and seed, from the preset and what the caller
    gave; bad arguments raise, naming them."""
    if not isinstance(preset, str) or preset not in PRESETS:
        raise ValueError(f"preset must be one of {', '.join(repr(p) for p in PRESETS)}, got {preset!r}")
    base_params, base_cab, default_seed = globals()["preset"](preset)
    seed = default_seed if seed is None else seed
    if isinstance(seed, bool | np.bool_) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed must be a non-negative integer, got {seed!r}")
    if params is not None and not isinstance(params, RideModelParams):
        raise ValueError(f"params must be a RideModelParams, got {type(params).__name__}")
    if cab is not None and not isinstance(cab, CabParams):
        raise ValueError(f"cab must be a CabParams, got {type(cab).__name__}")
    if cab is not None and base_cab is None:
        raise ValueError(f"cab parameters were given with preset {preset!r}, which has no cab: use preset='cab'")
    unknown = sorted(set(overrides) - {f.name for f in fields(RideModelParams)})
    if unknown:
        raise TypeError(f"synthetic() got unknown keyword argument(s): {', '.join(unknown)}")
    base = base_params if params is None else params
    if overrides.get("terrain_class", base.terrain_class) != base.terrain_class and "terrain_gd_n0_m3" not in overrides:
        overrides["terrain_gd_n0_m3"] = None
    p = replace(base, **overrides)
    cab_params = base_cab if cab is None else cab
    return p, cab_params, seed


def _body_motion(p: RideModelParams, q, dq, ddq):
    """The body's roll and pitch, its rate ω and angular acceleration α (body axes), the specific force of gravity
    and heave at its centre of gravity, and the specific force at P1: R = Ry(pitch)·Rx(roll)."""
    pitch, roll = q[:, 1], q[:, 2]
    dpitch, droll = dq[:, 1], dq[:, 2]
    ddpitch, ddroll = ddq[:, 1], ddq[:, 2]
    sr, cr, sp, cp = np.sin(roll), np.cos(roll), np.sin(pitch), np.cos(pitch)
    omega = np.column_stack([droll, dpitch * cr, -dpitch * sr])
    alpha = np.column_stack([ddroll, ddpitch * cr - dpitch * droll * sr, -ddpitch * sr - dpitch * droll * cr])
    up_g = (G_MPS2 + ddq[:, [0]]) * np.column_stack([-sp, sr * cp, cr * cp])  # specific force at G, body axes
    r = np.asarray(p.imu_point_m) - np.asarray(p.cog_m)
    accel = np.cross(alpha, r) + np.cross(omega, np.cross(omega, r)) + up_g
    return roll, pitch, omega, alpha, up_g, accel


@dataclass
class _BodyRun:
    """The body's ride as the cab model needs it: the ground under the tyres, the body's states over the warm-up
    and the ride, and its motion at P1 over the ride."""

    dt: float
    n_warm: int
    u: np.ndarray
    du: np.ndarray
    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray
    body: dict
    alpha: np.ndarray
    up_g: np.ndarray


def _cab_ride(cab_model, cab_params, model, p, run: _BodyRun, meta, warnings, rate_hz):
    """The cab on its mounts over the body's ride: its ω, specific force at P1, roll and pitch; its figures into
    ``meta["cab"]``, a snubber warning into ``warnings``."""
    # the cab starts at rest on the body eight of its own (shorter) time constants before the ride
    cab_decay = 2.0 * np.pi * min(cab_model.natural_frequencies_hz().values()) * cab_params.mount_damping_ratio
    n_cab = run.n_warm - min(math.ceil(min(8.0 / cab_decay, 30.0) * rate_hz), run.n_warm) if cab_decay > 0 else 0
    xb = np.hstack([run.q[n_cab:], run.dq[n_cab:]])
    sim = cab_model.simulate(model, run.dt, run.u[n_cab:], run.du[n_cab:], xb, run.ddq[n_cab:])
    x, dx, ddx = (a[run.n_warm - n_cab :] for a in sim)
    omega, accel, roll, pitch = cab_model.kinematics(
        p.imu_point_m, run.body["roll"], run.body["pitch"], run.body["omega"], run.alpha, run.up_g, x, dx, ddx
    )
    defl = cab_model.mount_deflection_m(x)
    travel = cab_params.mount_travel_m
    snub = float(np.mean(np.any(np.abs(defl) > travel, axis=(1, 2))))
    meta["cab"] = dict(
        asdict(cab_params),
        natural_frequencies_hz=cab_model.natural_frequencies_hz(),
        damping_ratios=cab_model.damping_ratios(),
        static_mount_deflection_m=cab_model.static_mount_deflection_m().tolist(),
        max_mount_deflection_m=np.max(np.abs(defl), axis=(0, 1)).tolist(),  # x, y, z over every mount
        snubber_contact_fraction=snub,
    )
    if snub > LIFT_OFF_WARNING_FRACTION:
        warnings.append(
            f"synthetic: a cab mount would pass its {1e3 * travel:g} mm travel to the snubber in "
            f"{100 * snub:.1f} % of the samples (the linear mount does not represent the snubber)"
        )
    return omega, accel, roll, pitch


def _ride_meta(p, model, preset, seed, rate_hz, duration_s, q, warmup_s, load_ratio, lift, body) -> dict:
    """Every parameter of the body ride, its seed and its derived figures (``meta``; the cab's are added later)."""
    meta = asdict(p)
    meta.update(
        preset=preset,
        seed=int(seed),
        terrain_class=p.terrain_class,
        gd_n0_m3=p.gd_n0_m3,
        rate_hz=float(rate_hz),
        duration_s=float(duration_s),
        g_mps2=G_MPS2,
        tyre_damping_nspm=model.c,
        tyre_contact_lengths_m=list(model.contact_lengths_m()) if p.tyre_enveloping else None,
        lug_frequency_hz=p.lug_frequency_hz,
        natural_frequencies_hz=model.natural_frequencies_hz(),
        damping_ratios=model.damping_ratios(),
        static_tyre_loads_n=model.static_tyre_loads_n().tolist(),
        rear_axle_roll_range_deg=float(np.degrees(np.ptp(q[:, 3]))),
        warmup_s=warmup_s,
        min_tyre_load_ratio=float(load_ratio.min()),
        tyre_lift_off_fraction=lift,
        body=body,
        cab=None,
    )
    return meta


def synthetic(
    duration_s: float = 120.0,
    seed: int | None = None,
    *,
    preset: str = "cab",
    terrain_class: str | None = None,
    speed_mps: float | None = None,
    imu_point_m=None,
    cab_point_m=None,
    rate_hz: float = 1000.0,
    params: RideModelParams | None = None,
    cab: CabParams | None = None,
    **overrides,
) -> Ride:
    """A synthetic ride of ``duration_s`` s sampled at ``rate_hz``, deterministic for a given ``seed`` (default:
    the preset's calibrated drive).

    ``preset`` "cab" (default): the cab on its mounts (``cab``, default :class:`CabParams`) on the loader's body,
    with P1 on the cab; the Ride's ω, specific force, roll and pitch are the cab's, and ``meta["body"]`` holds the
    body's own (t, omega, accel at P1 as if P1 were on the body, roll, pitch). "body": the body-only ride.

    The body model is ``params`` (default: the preset's); ``terrain_class``, ``speed_mps``, ``imu_point_m`` (P1),
    ``cab_point_m`` and any other field of :class:`RideModelParams` given as a keyword override it. A different
    ``terrain_class`` alone resets ``terrain_gd_n0_m3`` to the new class's geometric mean (unless that is given
    too); ``speed_mps=0`` is the loader standing still. ``meta`` carries every parameter, the seed and derived
    figures (natural frequencies, damping ratios, tyre loads and how often one would pull, the rear axle's roll
    range; with the cab its modes, static and peak mount deflections and how often a mount would reach its
    snubber).
    """
    _check_real("duration_s", duration_s, lower=0.0, strict=True)
    _check_real("rate_hz", rate_hz, lower=0.0, strict=True)
    named = {"terrain_class": terrain_class, "speed_mps": speed_mps, "imu_point_m": imu_point_m}
    named["cab_point_m"] = cab_point_m
    overrides.update({k: v for k, v in named.items() if v is not None})
    p, cab_params, seed = _resolve(preset, seed, params, cab, overrides)
    model = RideModel(p)
    cab_model = None if cab_params is None else CabModel(cab_params, body_cog_m=p.cog_m)

    dt = 1.0 / rate_hz
    n_out = math.floor(duration_s * rate_hz + 1e-9) + 1
    if n_out < 2:
        raise ValueError(f"duration_s must span at least one sample interval (1/rate_hz), got {duration_s!r}")
    v = float(p.speed_mps)
    f_lug = p.lug_frequency_hz
    if p.lug_amplitude_m > 0 and p.lug_harmonics * f_lug >= rate_hz / 2.0:
        raise ValueError(
            f"rate_hz must exceed twice the highest lug harmonic ({p.lug_harmonics} × {f_lug:g} Hz), got {rate_hz!r}"
        )
    freqs, zetas = model.natural_frequencies_hz(), model.damping_ratios()
    decay = min(2.0 * np.pi * freqs[m] * zetas[m] for m in freqs)  # 1/s, of the slowest-decaying body mode
    warm_s = min(8.0 / decay, 30.0) if decay > 0 else 30.0  # eight time constants of the slowest mode
    n_warm = math.ceil(warm_s * rate_hz)
    n = n_warm + n_out
    t_all = (np.arange(n) - n_warm) * dt

    u, du = ground_under_tyres(t_all, p, seed, x0_m=v * warm_s)  # x from where the warm-up starts

    q_all, dq_all, ddq_all = model.simulate(dt, u, du)
    q, dq, ddq = q_all[n_warm:], dq_all[n_warm:], ddq_all[n_warm:]
    t = t_all[n_warm:]
    # The tyres can only push: where a tyre's load would go negative the wheel would leave the ground, which the
    # linear model does not represent. Report how often that happens.
    load = (
        model.static_tyre_loads_n() + model.k * (u[n_warm:] - q @ model.J.T) + model.c * (du[n_warm:] - dq @ model.J.T)
    )
    load_ratio = load / model.static_tyre_loads_n()
    lift = {name: float(np.mean(load_ratio[:, i] < 0.0)) for i, name in enumerate(model.TYRES)}
    warnings = [  # a wheel leaving the ground now and then changes little; for longer the model is not valid
        f"synthetic: the {name} tyre would pull on the ground in {100 * f:.1f} % of the samples (the wheel would "
        "leave the ground there, which the linear tyre model does not represent)"
        for name, f in lift.items()
        if f > LIFT_OFF_WARNING_FRACTION
    ]
    roll, pitch, omega, alpha, up_g, accel = _body_motion(p, q, dq, ddq)
    t = t - t[0]
    body = {"t": t, "omega": omega, "accel": accel, "roll": roll, "pitch": pitch}

    meta = _ride_meta(p, model, preset, seed, rate_hz, duration_s, q, n_warm * dt, load_ratio, lift, body)
    if cab_model is not None:
        run = _BodyRun(dt, n_warm, u, du, q_all, dq_all, ddq_all, body, alpha, up_g)
        omega, accel, roll, pitch = _cab_ride(cab_model, cab_params, model, p, run, meta, warnings, rate_hz)
    where = f"{preset}, " if preset != "cab" else ""
    return Ride(
        t=t,
        omega=omega,
        accel=accel,
        imu_point_m=np.asarray(p.imu_point_m),
        roll=roll,
        pitch=pitch,
        cab_point_m=np.asarray(p.cab_point_m),
        warnings=warnings,
        source=f"synthetic({where}seed={seed}, class={p.terrain_class}, {v:.1f} m/s, {duration_s:g} s)",
        meta=meta,
    )


def ground_under_tyres(
    t_s, params: RideModelParams | None = None, seed: int = DEFAULT_SEED, *, x0_m: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Ground heights (m) and their rates (m/s) under the tyres (order :attr:`RideModel.TYRES`) at times t_s:
    two (N, 4) arrays. The rear wheels are at x = x0_m + v·t on the terrain, the front ones a wheelbase ahead.

    The terrain is drawn (from ``seed``) on a fixed 2 cm grid, one period long enough for max(x) plus a wheelbase
    and for the band's longest wave, so it does not depend on how t_s is sampled; periodic cubic splines of its
    heights and of its exact slopes carry it to the wheels. With ``tyre_enveloping`` each axle's wheels follow the
    ground averaged over their contact length (:meth:`RideModel.contact_lengths_m`). The lug profile is added at its
    own phase per tyre. Standing still (speed 0), the ground under the tyres does not change and the lugs do not
    pass: all zero.
    """
    p = RideModelParams() if params is None else params
    t = np.asarray(t_s, dtype=float)
    u, du = np.zeros((t.size, 4)), np.zeros((t.size, 4))
    v = float(p.speed_mps)
    if v == 0.0 or t.size == 0:
        return u, du
    rng = np.random.default_rng(seed)
    x = x0_m + v * t
    length = max(float(np.max(x)) + p.wheelbase_m + 4 * PROFILE_DX_M, 2.0 / p.n_min_cpm)
    n_grid = scipy.fft.next_fast_len(math.ceil(length / PROFILE_DX_M), real=True)
    spec = _track_spectra(
        n_grid,
        PROFILE_DX_M,
        rng,
        p.terrain_class,
        p.gd_n0_m3,
        p.waviness,
        p.n_min_cpm,
        p.n_max_cpm,
        p.track_correlation,
        p.track_m,
        p.long_wave_correlation,
    )
    knots = PROFILE_DX_M * np.arange(n_grid + 1)
    nk = np.fft.rfftfreq(n_grid, PROFILE_DX_M)
    lengths = RideModel(p).contact_lengths_m() if p.tyre_enveloping else (0.0, 0.0)
    for cols, x_axle, length_m in (((0, 1), x + p.wheelbase_m, lengths[0]), ((2, 3), x, lengths[1])):
        # The tyre's enveloping: the wheel follows the ground averaged over its contact length L, a moving average
        # whose transfer is sin(πnL)/(πnL) (zero phase, centred on the contact). L = 0 is the point contact.
        envelope = np.sinc(nk * length_m)
        grid = _heights(spec * envelope, n_grid, PROFILE_DX_M, 0.0, slope=True)  # [height, slope] × [L, R] × grid
        closed = np.concatenate([grid, grid[..., :1]], axis=-1)
        height = scipy.interpolate.CubicSpline(knots, closed[0], axis=-1, bc_type="periodic")
        slope = scipy.interpolate.CubicSpline(knots, closed[1], axis=-1, bc_type="periodic")
        u[:, cols] = height(x_axle).T
        du[:, cols] = v * slope(x_axle).T
    # The same lug profile under every tyre, shifted by its own random phase (the wheels are not in step).
    f_lug = p.lug_frequency_hz
    phase = rng.uniform(0.0, 2.0 * np.pi, size=4)
    if p.lug_amplitude_m == 0:
        return u, du
    z1 = np.exp(1j * (2.0 * np.pi * f_lug * t[:, None] + phase[None, :]))  # harmonic h is z1^h
    z = np.ones_like(z1)
    for h in range(1, p.lug_harmonics + 1):
        z *= z1
        amp = p.lug_amplitude_m * p.lug_harmonic_ratio ** (h - 1)
        u += amp * z.real
        du -= amp * 2.0 * np.pi * h * f_lug * z.imag
    return u, du
