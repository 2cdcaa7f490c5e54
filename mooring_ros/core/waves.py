"""Linear (Airy) wave and current kinematics acting on the lines (numpy core, no rclpy).

World frame of REP-103: z up, still water level z = 0, seabed z = -h. A sea is a sum of
linear wave components m, each travelling toward the direction beta_m (from +x, counter-
clockwise), with amplitude a_m, circular frequency omega_m, wave number k_m and phase phi_m:

    eta(x, y, t) = sum_m a_m cos(psi_m),   psi_m = k_m (x cos beta_m + y sin beta_m)
                                                    - omega_m t + phi_m
    u_h = a w Fc(z) cos(psi) (cos beta, sin beta),     w_z = a w Fs(z) sin(psi)
    du_h/dt = a w^2 Fc(z) sin(psi) (cos beta, sin beta), dw_z/dt = -a w^2 Fs(z) cos(psi)

with Fc = cosh(k (z + h)) / sinh(k h), Fs = sinh(k (z + h)) / sinh(k h), written in the
exponential form (e^{kz} +- e^{-k(z + 2h)}) / (1 - e^{-2kh}) that stays finite in deep water
(where it tends to e^{kz}), and omega^2 = g k tanh(k h) (:func:`wave_number`). The
accelerations are the local ones, d/dt at a fixed point, as in Morison's equation (thesis eqs.
4.9-4.11 with the fluid terms, as MoorDyn).

Near the surface the kinematics are either Wheeler-stretched (default): a point at z <= eta
takes the value of the linear solution at z_s = h (z - eta) / (h + eta), so the profile from
the seabed to the instantaneous surface maps onto -h .. 0; or not stretched (``none``): the
linear solution is evaluated at z itself. Points above the instantaneous surface (z > eta) are
dry: no fluid velocity, and the line model gives them no buoyancy, drag or added mass.

Seas (each returns a :class:`Components`):
- :func:`regular`: one Airy wave of height H = 2 a and period T;
- :func:`irregular`: JONSWAP or Pierson-Moskowitz spectrum (DNV-RP-C205 3.5.5), random phases
  from a seed; equal-frequency discretisation (bins of equal width over the frequency range,
  a component at each bin centre with a = sqrt(2 S(w) dw); the record repeats after
  2 pi / dw) or equal-energy (bins of equal spectral area, a component at each bin's median
  frequency with a = sqrt(2 m0_range / N); no exact repetition); optional cos^n directional
  spreading (each component gets a direction from equal-probability bins of the spreading
  function, assigned to frequencies at random: a single-summation sea);
- :func:`from_record`: a measured elevation record eta(t) at a point, turned into components by
  FFT (mean removed), so that the sea reproduces the record exactly at its sample times
  (and repeats after the record's length);
- :func:`from_table`: components given one by one (frequency, amplitude, direction, phase), as
  a MoorDyn ``wave_frequencies.txt`` maps to them (:mod:`mooring_ros.core.moordyn_file`).

:class:`CurrentProfile` is the steady current: a table of (z, velocity) points, linearly
interpolated (constant beyond its ends), a power law u(z) = u_s ((z + h) / h)^p from the
surface value, or uniform. The current adds to the wave velocity (at the stretched z).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit

from .table import read_table
from .schema import MooringInputError

SPECTRA = ("jonswap", "pierson_moskowitz")
DISCRETISATIONS = ("equal_frequency", "equal_energy")
STRETCHING = ("wheeler", "none")


class WaveError(MooringInputError, ValueError):
    """A sea-state specification or elevation record is invalid."""


# --------------------------------------------------------------------------- dispersion

def wave_number(omega, depth: float, g: float = 9.81) -> np.ndarray:
    """k of omega^2 = g k tanh(k h), by Newton's method to machine precision.

    Starts from k0 / sqrt(tanh(k0 h)), k0 = omega^2 / g (within a few % everywhere) and stops
    when the update is below 4 ulp; deep water (k h > 20) gives k0 itself.
    """
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    k0 = w * w / g
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(k0 > 0.0, k0 / np.sqrt(np.tanh(k0 * depth)), 0.0)
    for _ in range(60):
        th = np.tanh(k * depth)
        f = k * th - k0
        df = th + k * depth * (1.0 - th * th)
        dk = np.where(df > 0.0, f / np.where(df > 0.0, df, 1.0), 0.0)
        k = k - dk
        if np.all(np.abs(dk) <= 4.0 * np.finfo(float).eps * np.abs(k)):
            break
    return k


# --------------------------------------------------------------------------- components

@dataclass(frozen=True)
class Components:
    """Linear wave components: amplitude (m), circular frequency (rad/s), direction of
    travel (rad from +x) and phase (rad), all shape (M,)."""

    amplitude: np.ndarray
    omega: np.ndarray
    direction: np.ndarray
    phase: np.ndarray

    @staticmethod
    def none() -> "Components":
        z = np.zeros(0)
        return Components(z, z, z, z)

    def __len__(self) -> int:
        return len(self.amplitude)

    def variance(self) -> float:
        """Variance of the elevation, sum a^2 / 2 (m^2)."""
        return float(0.5 * np.sum(self.amplitude ** 2))


def regular(height: float, period: float, direction_deg: float = 0.0,
            phase_deg: float = 0.0) -> Components:
    """One Airy wave: eta = H/2 cos(k x' - 2 pi t / T + phase)."""
    if not (height >= 0.0 and period > 0.0):
        raise WaveError(f"waves: height must be >= 0 and period > 0, got {height!r}, {period!r}")
    one = np.ones(1)
    return Components(0.5 * height * one, 2.0 * math.pi / period * one,
                      math.radians(direction_deg) * one, math.radians(phase_deg) * one)


def spectrum(kind: str, omega, hs: float, tp: float, gamma: float = 3.3) -> np.ndarray:
    """One-sided spectral density S(omega), m^2 s / rad (DNV-RP-C205 eqs. 3.5.5.1, 3.5.5.4).

    Pierson-Moskowitz: S_PM = 5/16 Hs^2 wp^4 w^-5 exp(-5/4 (w / wp)^-4), wp = 2 pi / Tp;
    JONSWAP: A_gamma S_PM gamma^exp(-(w - wp)^2 / (2 sigma^2 wp^2)), sigma = 0.07 (w <= wp)
    or 0.09, A_gamma = 1 - 0.287 ln(gamma).
    """
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * math.pi / tp
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = np.where(w > 0.0, 5.0 / 16.0 * hs ** 2 * wp ** 4 * w ** -5.0
                     * np.exp(-1.25 * (w / wp) ** -4.0), 0.0)
    if kind == "pierson_moskowitz":
        return s
    if kind != "jonswap":
        raise WaveError(f"waves.type: unknown spectrum {kind!r} (one of {', '.join(SPECTRA)})")
    sigma = np.where(w <= wp, 0.07, 0.09)
    peak = gamma ** np.exp(-0.5 * ((w - wp) / (sigma * wp)) ** 2)
    return (1.0 - 0.287 * math.log(gamma)) * s * peak


def _spread_directions(n: int, exponent: float, rng) -> np.ndarray:
    """Offsets (rad) from equal-probability bins of D(d) ~ cos^n(d), |d| < pi/2, shuffled."""
    if exponent <= 0.0 or n == 1:
        return np.zeros(n)
    d = np.linspace(-0.5 * math.pi, 0.5 * math.pi, 4001)
    pdf = np.cos(d).clip(0.0) ** exponent
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (pdf[1:] + pdf[:-1]) * np.diff(d))])
    offsets = np.interp((np.arange(n) + 0.5) / n, cdf / cdf[-1], d)
    return rng.permutation(offsets)


def irregular(kind: str, hs: float, tp: float, gamma: float = 3.3, direction_deg: float = 0.0,
              seed: int = 0, components: int = 200, frequency_range=None,
              discretisation: str = "equal_frequency", spreading: float = 0.0) -> Components:
    """Random-phase components of a JONSWAP or Pierson-Moskowitz sea (see the module doc).

    ``frequency_range`` (Hz) defaults to [0.5, 4] / Tp, which holds all but about 0.2 % of the
    spectrum's variance.
    """
    if not (hs > 0.0 and tp > 0.0 and components >= 1):
        raise WaveError(f"waves: hs and tp must be > 0 and components >= 1, got {hs!r}, {tp!r}, "
                        f"{components!r}")
    f_lo, f_hi = frequency_range if frequency_range is not None else (0.5 / tp, 4.0 / tp)
    if not 0.0 < f_lo < f_hi:
        raise WaveError(f"waves.frequency_range: need 0 < low < high, got [{f_lo}, {f_hi}]")
    w_lo, w_hi = 2.0 * math.pi * f_lo, 2.0 * math.pi * f_hi
    n = int(components)
    if discretisation == "equal_frequency":
        dw = (w_hi - w_lo) / n
        w = w_lo + (np.arange(n) + 0.5) * dw
        a = np.sqrt(2.0 * spectrum(kind, w, hs, tp, gamma) * dw)
    elif discretisation == "equal_energy":
        grid = np.linspace(w_lo, w_hi, 200 * n + 1)
        s = spectrum(kind, grid, hs, tp, gamma)
        cum = np.concatenate([[0.0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(grid))])
        w = np.interp((np.arange(n) + 0.5) / n * cum[-1], cum, grid)
        a = np.full(n, math.sqrt(2.0 * cum[-1] / n))
    else:
        raise WaveError(f"waves.discretisation: must be one of {', '.join(DISCRETISATIONS)}, "
                        f"got {discretisation!r}")
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0.0, 2.0 * math.pi, n)
    beta = math.radians(direction_deg) + _spread_directions(n, spreading, rng)
    return Components(a, w, beta, phase)


def read_record(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """A CSV elevation record with header ``time,elevation`` (s, m), uniformly sampled, at
    least 4 samples (:func:`~mooring_ros.core.table.read_table`)."""
    a, lines = read_table(path, ("time", "elevation"), "waves.file", error=WaveError,
                          min_rows=4, with_lines=True)
    dt = np.diff(a[:, 0])
    step = float(dt[0])
    bad = np.flatnonzero(~(np.abs(dt - step) <= 1e-6 * abs(step)))
    if bad.size:
        k = int(bad[0])
        raise WaveError(f"waves.file: {str(Path(path))!r}: line {lines[k + 1]}: time "
                        f"{float(a[k + 1, 0]):g} after {float(a[k, 0]):g}; the record must be "
                        f"uniformly sampled (step {step:g} s)")
    return a[:, 0], a[:, 1]


def from_record(t: np.ndarray, eta: np.ndarray, depth: float, g: float = 9.81,
                direction_deg: float = 0.0, position=(0.0, 0.0),
                max_frequency: float | None = None) -> Components:
    """Components reproducing a uniformly sampled record eta(t) measured at ``position``.

    The sea's time zero is the record's first sample. With X_j the FFT of eta - mean(eta)
    over N samples of step dt: omega_j = 2 pi j / (N dt), a_j = 2 |X_j| / N (|X_j| / N at
    the Nyquist frequency), and eta_p(t) = sum a_j cos(omega_j t + arg X_j), so
    phi_j = -arg X_j - k_j x_p with x_p the record position along the direction of travel.
    ``max_frequency`` (Hz) drops the components above it.
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(eta, dtype=float) - float(np.mean(eta))
    n = len(x)
    dt = (t[-1] - t[0]) / (n - 1)
    X = np.fft.rfft(x)[1:]
    a = 2.0 * np.abs(X) / n
    if n % 2 == 0:
        a[-1] *= 0.5
    w = 2.0 * math.pi * np.arange(1, len(X) + 1) / (n * dt)
    keep = a > 1e-12 * np.max(a, initial=0.0)     # drop FFT round-off
    if max_frequency is not None:
        keep &= w <= 2.0 * math.pi * max_frequency * (1.0 + 1e-12)
    beta = math.radians(direction_deg)
    xp = float(position[0]) * math.cos(beta) + float(position[1]) * math.sin(beta)
    phase = -np.angle(X) - wave_number(w, depth, g) * xp
    return Components(a[keep], w[keep], np.full(int(keep.sum()), beta), phase[keep])


def from_table(rows) -> Components:
    """Components given one by one: rows (frequency Hz, amplitude m, direction deg, phase deg)
    of eta = sum a cos(k x' - 2 pi f t + phase), x' along the direction of travel."""
    a = np.asarray(rows, dtype=float).reshape(-1, 4)
    if len(a) == 0 or not np.all(np.isfinite(a)):
        raise WaveError(f"waves.table: expected rows [frequency, amplitude, direction, phase] of "
                        f"finite numbers, got {rows!r}")
    bad = np.flatnonzero(~(a[:, 0] > 0.0) | ~(a[:, 1] >= 0.0))
    if bad.size:
        i = int(bad[0])
        raise WaveError(f"waves.table[{i}]: frequency must be > 0 and amplitude >= 0, got "
                        f"{a[i].tolist()}")
    return Components(a[:, 1].copy(), 2.0 * math.pi * a[:, 0], np.radians(a[:, 2]),
                      np.radians(a[:, 3]))


# --------------------------------------------------------------------------- current

class CurrentProfile:
    """Steady current u(z) (m/s, world axes): table, power law or uniform."""

    def __init__(self, z, velocity):
        self.z = np.asarray(z, dtype=float).reshape(-1)
        self.velocity = np.asarray(velocity, dtype=float).reshape(-1, 3)
        order = np.argsort(self.z)
        self.z, self.velocity = self.z[order], self.velocity[order]

    @classmethod
    def uniform(cls, velocity) -> "CurrentProfile":
        return cls([0.0], [velocity])

    @classmethod
    def power_law(cls, surface, exponent: float, depth: float, points: int = 201
                  ) -> "CurrentProfile":
        """u(z) = u_s ((z + h) / h)^p, tabulated densely (linear between 201 levels)."""
        s = np.linspace(0.0, 1.0, points)
        return cls(-depth + depth * s, np.outer(s ** exponent, np.asarray(surface, float)))

    @property
    def is_zero(self) -> bool:
        return not np.any(self.velocity)

    def __call__(self, z) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        return np.stack([np.interp(z, self.z, self.velocity[:, c]) for c in range(3)], axis=-1)


# --------------------------------------------------------------------------- the sea

@dataclass
class Kinematics:
    """Fluid state at points and one time: elevation above each point (m) and its rate,
    velocity (m/s) and local acceleration (m/s^2), and the jerk d(acc)/dt; dry points
    (z > eta) have zero velocity and acceleration."""

    eta: np.ndarray      # (N,)
    deta: np.ndarray     # (N,)
    u: np.ndarray        # (N, 3)
    a: np.ndarray        # (N, 3)
    jerk: np.ndarray     # (N, 3)


class Sea:
    """Wave components on water of depth h, a current profile, a stretching model and an
    optional smooth start (the kinematics and the elevation times 3 s^2 - 2 s^3,
    s = t / ramp, for t < ramp). Time t is the sea's time; t = 0 is the first state of a run.
    """

    def __init__(self, components: Components, depth: float, g: float = 9.81,
                 stretching: str = "wheeler", current: CurrentProfile | None = None,
                 ramp: float = 0.0):
        if stretching not in STRETCHING:
            raise WaveError(f"waves.stretching: must be one of {', '.join(STRETCHING)}, got "
                            f"{stretching!r}")
        self.components = components
        self.depth, self.g = float(depth), float(g)
        self.stretching = stretching
        self.current = current or CurrentProfile.uniform((0.0, 0.0, 0.0))
        self.ramp = float(ramp)
        self.k = wave_number(components.omega, depth, g) if len(components) else np.zeros(0)
        self.phase = components.phase

    @property
    def has_waves(self) -> bool:
        return len(self.components) > 0 and bool(np.any(self.components.amplitude > 0.0))

    @property
    def still(self) -> bool:
        return not self.has_waves and self.current.is_zero

    def ramp_factor(self, t: float) -> tuple[float, float, float]:
        if self.ramp <= 0.0 or t >= self.ramp:
            return 1.0, 0.0, 0.0
        s = max(t, 0.0) / self.ramp
        r = self.ramp
        return 3 * s * s - 2 * s ** 3, (6 * s - 6 * s * s) / r, (6 - 12 * s) / (r * r)

    def phases_at(self, x: float, y: float) -> np.ndarray:
        """theta_m of the time-domain form eta(x, y, t) = sum a_m cos(omega_m t + theta_m) at
        one point (the form of :mod:`mooring_ros.core.platform` and of RAO tables, whose phases
        lead the elevation at their reference point): from psi_m = k_m x' - omega_m t + phi_m
        and cos(-psi) = cos(psi), theta_m = -(k_m (x cos beta_m + y sin beta_m) + phi_m)."""
        c = self.components
        return -(self.k * (x * np.cos(c.direction) + y * np.sin(c.direction)) + self.phase)

    def elevation(self, x, y, t: float) -> np.ndarray:
        """eta (m) at horizontal positions x, y (arrays) at time t."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        pts = np.stack([x.ravel(), y.ravel(), np.full(x.size, np.inf)], axis=1)   # dry: eta
        return self.kinematics(pts, t).eta.reshape(x.shape)

    def kinematics(self, points: np.ndarray, t: float) -> Kinematics:
        """Elevation above, and fluid velocity/acceleration/jerk at, points (N, 3) at time t."""
        pts = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
        c = self.components
        out = _airy(pts, float(t), c.amplitude, c.omega, self.k, np.cos(c.direction),
                    np.sin(c.direction), self.phase, self.depth, self.stretching == "wheeler")
        eta, deta, u, a, j = out
        r, dr, ddr = self.ramp_factor(float(t))
        if r != 1.0:   # d/dt of (r q) for the ramped sea
            j = r * j + 2.0 * dr * a + ddr * u
            a = r * a + dr * u
            u = r * u
            deta = r * deta + dr * eta
            eta = r * eta
        if not self.current.is_zero:
            wet = pts[:, 2] <= eta
            z = pts[:, 2]
            if self.stretching == "wheeler":
                z = self.depth * (z - eta) / (self.depth + eta)
            u = u + np.where(wet[:, None], self.current(np.minimum(z, 0.0)), 0.0)
        return Kinematics(eta, deta, u, a, j)

    def describe(self) -> dict:
        """The sea as plain data (for recording): every component and the settings."""
        c = self.components
        return {"depth": self.depth, "g": self.g, "stretching": self.stretching,
                "ramp": self.ramp, "amplitude": c.amplitude.tolist(),
                "omega": c.omega.tolist(), "direction": c.direction.tolist(),
                "phase": self.phase.tolist(),
                "current_z": self.current.z.tolist(),
                "current_velocity": self.current.velocity.tolist()}


def sea_from_description(d: dict) -> Sea:
    """The :class:`Sea` of :meth:`Sea.describe` (as recorded in a bag)."""
    c = Components(*(np.asarray(d[k], dtype=float)
                     for k in ("amplitude", "omega", "direction", "phase")))
    cur = CurrentProfile(d["current_z"], d["current_velocity"])
    return Sea(c, d["depth"], d["g"], d["stretching"], cur, d["ramp"])


def surface_grid(sea: Sea, center, half_size: float, t: float, n: int = 25) -> np.ndarray:
    """(n*n, 3) points of the free surface on a square grid around ``center`` (x, y) at t."""
    s = np.linspace(-half_size, half_size, n)
    x, y = np.meshgrid(center[0] + s, center[1] + s)
    return np.column_stack([x.ravel(), y.ravel(), sea.elevation(x, y, t).ravel()])


@njit(cache=True)
def _airy(pts, t, amp, omega, k, cb, sb, phase, h, wheeler):
    """Sum of the components at points (see the module doc); dry points get zeros.

    Per point: one pass for eta (keeping cos and sin of each phase), then one for the
    velocity, acceleration and jerk, with one exponential per component
    (e^{-k(z + 2h)} = e^{-2kh} / e^{kz}); components below e^{-14} (1e-6) of their surface
    value are skipped.
    """
    N, M = pts.shape[0], amp.shape[0]
    eta = np.zeros(N)
    deta = np.zeros(N)
    u = np.zeros((N, 3))
    a = np.zeros((N, 3))
    j = np.zeros((N, 3))
    cs = np.empty(M)
    sn = np.empty(M)
    far = np.empty(M)
    inv = np.empty(M)
    for m in range(M):
        far[m] = math.exp(-2.0 * k[m] * h)
        inv[m] = 1.0 / (1.0 - far[m])
    for n in range(N):
        x, y, z = pts[n, 0], pts[n, 1], pts[n, 2]
        e = 0.0
        de = 0.0
        for m in range(M):
            ph = k[m] * (x * cb[m] + y * sb[m]) - omega[m] * t + phase[m]
            cs[m] = math.cos(ph)
            sn[m] = math.sin(ph)
            e += amp[m] * cs[m]
            de += amp[m] * omega[m] * sn[m]
        eta[n] = e
        deta[n] = de
        if z > e:
            continue
        zs = h * (z - e) / (h + e) if wheeler else z
        u0 = u1 = u2 = a0 = a1 = a2 = j0 = j1 = j2 = 0.0
        for m in range(M):
            kz = k[m] * zs
            if kz < -14.0:
                continue
            ez = math.exp(kz)
            eb = far[m] / ez
            fc = (ez + eb) * inv[m]
            fs = (ez - eb) * inv[m]
            c, s = cs[m], sn[m]
            aw = amp[m] * omega[m]
            aw2 = aw * omega[m]
            aw3 = aw2 * omega[m]
            uh, ah, jh = aw * fc * c, aw2 * fc * s, -aw3 * fc * c
            u0 += uh * cb[m]
            u1 += uh * sb[m]
            u2 += aw * fs * s
            a0 += ah * cb[m]
            a1 += ah * sb[m]
            a2 -= aw2 * fs * c
            j0 += jh * cb[m]
            j1 += jh * sb[m]
            j2 -= aw3 * fs * s
        u[n, 0], u[n, 1], u[n, 2] = u0, u1, u2
        a[n, 0], a[n, 1], a[n, 2] = a0, a1, a2
        j[n, 0], j[n, 1], j[n, 2] = j0, j1, j2
    return eta, deta, u, a, j


class NodeKinematics:
    """The fluid state at the line nodes as the compiled step reads it: cubic Hermite
    polynomials in time of (u, a, eta) per node over windows of ``dt`` seconds.

    Each window [t0, t1] ends with one evaluation of the sea at every node's predicted position
    r + v dt at t1 (values and their time derivatives a, jerk, d(eta)/dt); it starts from the
    previous window's end, so the interpolated kinematics are continuous with a continuous rate.
    ``coef`` is (4, N, 7): q(s) = c0 + s (c1 + s (c2 + s c3)), s = (tau - t0) / (t1 - t0),
    columns u_x, u_y, u_z, a_x, a_y, a_z, eta. Sea time is tau - ``t_zero``.
    """

    def __init__(self, sea: Sea, n_nodes: int, dt: float, t_zero: float):
        self.sea, self.dt, self.t_zero = sea, float(dt), float(t_zero)
        self.coef = np.zeros((4, n_nodes, 7))
        self.t0 = self.t1 = float(t_zero)
        self._q = self._dq = None
        self._opened = {}     # window ends sampled since the last forget(), by window start

    def _sample(self, r: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
        k = self.sea.kinematics(r, tau - self.t_zero)
        return (np.column_stack([k.u, k.a, k.eta]), np.column_stack([k.a, k.jerk, k.deta]))

    def start(self, tau: float, r: np.ndarray) -> None:
        """Constant kinematics of time ``tau`` at ``r`` until the first window opens."""
        self._q, self._dq = self._sample(r, tau)
        self.coef[:] = 0.0
        self.coef[0] = self._q
        self.t0 = self.t1 = float(tau)

    def state(self) -> tuple:
        """A copy of the windows' state (to re-run a tick from it: :meth:`restore`)."""
        return (self.coef.copy(), self.t0, self.t1, self._q, self._dq)

    def restore(self, state: tuple) -> None:
        coef, self.t0, self.t1, self._q, self._dq = state
        self.coef[:] = coef

    def forget(self) -> None:
        """Drop the windows kept for re-runs (after a tick is committed or rolled back)."""
        self._opened.clear()

    def advance(self, r: np.ndarray, v: np.ndarray) -> None:
        """Open the next window [t1, t1 + dt] from the nodes' state r, v at t1.

        A window opened again after a :meth:`restore` (a re-run of the same interval, as the
        accuracy control's at a finer step) is the one opened first, so that every run of an
        interval sees the same kinematics, until :meth:`forget`.
        """
        H = self.dt
        q0, d0 = self._q, self._dq
        end = self._opened.get(self.t1)
        if end is None:
            end = self._opened[self.t1] = self._sample(r + v * H, self.t1 + H)
        q1, d1 = end
        c = self.coef
        c[0] = q0
        c[1] = H * d0
        c[2] = 3.0 * (q1 - q0) - 2.0 * H * d0 - H * d1
        c[3] = 2.0 * (q0 - q1) + H * d0 + H * d1
        self._q, self._dq = q1, d1
        self.t0, self.t1 = self.t1, self.t1 + H
