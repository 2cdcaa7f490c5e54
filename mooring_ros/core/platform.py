"""Rigid-body floating platform: six DOFs under hydrostatics, damping, waves and the moorings.

The platform is one rigid body (hull, ballast, tower and rotor-nacelle combined) whose
coordinates are ``q = (x, y, z, roll, pitch, yaw)`` of its reference point (the origin of the
platform frame, REP-103 axes, the still water level on the centreline for the shipped
platforms) and whose velocities are ``v = dq/dt``. The equations of motion are the linear
(small-angle) rigid-body equations about the reference point, as FAST/HydroDyn write them for
a potential-flow platform with constant (infinite-frequency) added mass::

    (M + A) dv/dt = F0 - C q - B1 v - B2 |v| v + F_mooring + F_external + F_waves

- ``M``: 6x6 rigid-body mass matrix about the reference point, built from the mass, the
  centre of mass and the inertia about the centre of mass of every component
  (:func:`mass_matrix`);
- ``A``: constant added mass; ``B1`` linear and ``B2`` quadratic damping (``F_i = -sum_j
  B2_ij |v_j| v_j``);
- ``C = C_hydrostatic + C_gravity + C_additional``: the hydrostatic matrix of the file
  (waterplane and buoyancy, as WAMIT's .hst gives it), the weight's restoring
  (``C44 = C55 = -m g z_G``, ``C46 = m g x_G``, ``C56 = m g y_G``) and any additional stiffness;
- ``F0``: buoyancy minus weight at q = 0 and their moments (``F0_3 = rho g V - m g``,
  ``F0_4 = rho g V y_B - m g y_G``, ``F0_5 = -rho g V x_B + m g x_G``);
- ``F_mooring``: the force of the lines (world axes) and their moment about the reference
  point mapped onto the Euler-angle coordinates by virtual work, ``Q = E(q)^T M_world``
  (:func:`generalized_moment`), exact at any angle;
- ``F_waves``: the first-order wave excitation of a force RAO table (:class:`WaveExcitation`),
  or Morison strip theory on the platform's cylinders in the sea of the lines
  (:mod:`mooring_ros.core.excitation`, ``morison`` in the platform YAML).

The time integration is symplectic (semi-implicit) Euler with every force evaluated at the
start of the step (:meth:`PlatformState.step`), so that the coupling with the mooring solver is
staggered and explicit: the platform's state at t_k goes to the lines, their wrench at t_k
comes back, and the platform steps to t_k+1. Its stability limit per mode of natural angular
frequency w and damping ratio z is ``dt < min(2, 1/z) / w`` (:func:`stability_limit`): the
characteristic polynomial of the step has determinant 1 - 2 z w dt and trace
2 - (w dt)^2 - 2 z w dt. Without damping the scheme conserves a modified energy exactly, so
heave and pitch oscillate without drift.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .kinematics import DOFS, Pose, Twist, euler_rates_to_omega
from .schema import MooringInputError


class PlatformError(MooringInputError, ValueError):
    """A platform definition or platform input is invalid (the message names the field)."""


def skew(r: np.ndarray) -> np.ndarray:
    x, y, z = r
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def mass_matrix(mass: float, cm: np.ndarray, inertia_cm: np.ndarray) -> np.ndarray:
    """6x6 rigid-body mass matrix about the reference point of a body with its centre of mass
    at ``cm`` (platform axes) and inertia tensor ``inertia_cm`` about the centre of mass:
    ``[[m I, -m S(r)], [m S(r), I_cm - m S(r) S(r)]]`` (parallel axes)."""
    S = skew(np.asarray(cm, dtype=float))
    M = np.zeros((6, 6))
    M[:3, :3] = mass * np.eye(3)
    M[:3, 3:] = -mass * S
    M[3:, :3] = mass * S
    M[3:, 3:] = np.asarray(inertia_cm, dtype=float) - mass * S @ S
    return M


def euler_rate_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """E with omega_world = E (roll, pitch, yaw rates) (fixed-axis RPY, R = Rz Ry Rx)."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    return np.array([[cp * cy, -sy, 0.0], [cp * sy, cy, 0.0], [-sp, 0.0, 1.0]])


def generalized_moment(q: np.ndarray, moment_world: np.ndarray) -> np.ndarray:
    """The generalized forces on roll, pitch, yaw of a world-axes moment: E(q)^T M."""
    return euler_rate_matrix(q[3], q[4], q[5]).T @ np.asarray(moment_world, dtype=float)


def pose_twist(q: np.ndarray, v: np.ndarray) -> tuple[Pose, Twist]:
    """Pose and world twist of the platform at coordinates ``q`` with rates ``v``."""
    pose = Pose.from_euler(*(float(a) for a in q))
    omega = euler_rates_to_omega(q[3], q[4], q[5], v[3:])
    return pose, Twist(np.array(v[:3], dtype=float), omega)


@dataclass(frozen=True)
class WaveComponent:
    """One regular wave: elevation ``amplitude cos(omega t + phase)`` at the reference point,
    travelling towards ``direction`` (rad, from +x towards +y)."""

    omega: float       # rad/s
    amplitude: float   # m
    phase: float = 0.0       # rad
    direction: float = 0.0   # rad


def components_from_sea(sea, x: float = 0.0, y: float = 0.0) -> list[WaveComponent]:
    """The components of a :class:`~mooring_ros.core.waves.Sea` (the sea that acts on the
    lines) as the platform's :class:`WaveComponent` at its reference point (x, y), m.

    The Sea writes a component as a cos(k x' - omega t + phi) (Airy, travelling toward its
    direction); here the elevation at the reference point is a cos(omega t + theta) with
    theta = -(k x' + phi) (:meth:`Sea.phases_at`): the same wave, so the excitation of a force
    RAO (whose phase leads this elevation) is in phase with the sea on the lines. The Sea's
    ramp is not carried over."""
    c = sea.components
    theta = sea.phases_at(x, y)
    return [WaveComponent(float(w), float(a), float(th), float(b))
            for w, a, th, b in zip(c.omega, c.amplitude, theta, c.direction)]


@dataclass(frozen=True)
class WaveExcitation:
    """First-order wave excitation from a force RAO table.

    ``rao[i, h, f]`` is the complex force (N, or N m for rotations) on DOF i per metre of wave
    amplitude at heading ``headings[h]`` (rad) and angular frequency ``frequencies[f]``
    (rad/s); the force of a wave ``a cos(w t + phi)`` is ``a |X| cos(w t + phi + arg X)``.
    Between table points the complex coefficients are interpolated linearly in frequency and in
    heading (headings wrap around 2 pi); outside the table's frequency range they are zero.
    """

    frequencies: np.ndarray          # (F,) rad/s, increasing
    headings: np.ndarray             # (H,) rad, increasing
    rao: np.ndarray                  # (6, H, F) complex

    def coefficients(self, omega: float, direction: float) -> np.ndarray:
        w = self.frequencies
        if omega < w[0] or omega > w[-1]:
            return np.zeros(6, dtype=complex)
        by_heading = np.array([[np.interp(omega, w, self.rao[i, h].real)
                                + 1j * np.interp(omega, w, self.rao[i, h].imag)
                                for h in range(len(self.headings))] for i in range(6)])
        hs = self.headings
        if len(hs) == 1:
            return by_heading[:, 0]
        beta = float(np.mod(direction - hs[0], 2 * math.pi) + hs[0])
        ext = np.append(hs, hs[0] + 2 * math.pi)
        vals = np.concatenate([by_heading, by_heading[:, :1]], axis=1)
        return np.array([np.interp(beta, ext, vals[i].real)
                         + 1j * np.interp(beta, ext, vals[i].imag) for i in range(6)])

    def prepare(self, components: list[WaveComponent]) -> "PreparedSea":
        """Coefficients of every component looked up once, for fast forces at any time."""
        if not components:
            return PreparedSea(np.zeros(0), np.zeros((6, 0), dtype=complex))
        omega = np.array([c.omega for c in components], dtype=float)
        coef = np.stack([c.amplitude * np.exp(1j * c.phase) *
                         self.coefficients(c.omega, c.direction) for c in components], axis=1)
        return PreparedSea(omega, coef)


@dataclass(frozen=True)
class PreparedSea:
    omega: np.ndarray     # (K,)
    coef: np.ndarray      # (6, K) complex: amplitude e^{i phase} X_i

    def force(self, t: float) -> np.ndarray:
        if self.omega.size == 0:
            return np.zeros(6)
        return (self.coef * np.exp(1j * self.omega * t)).real.sum(axis=1)


@dataclass(frozen=True)
class Component:
    name: str
    mass: float
    cm: tuple[float, float, float]
    inertia: np.ndarray     # 3x3 about its own centre of mass, platform axes


@dataclass(frozen=True)
class PlatformModel:
    name: str
    description: str
    components: tuple[Component, ...]
    g: float
    rho_w: float
    displaced_volume: float
    center_of_buoyancy: tuple[float, float]      # x_B, y_B in platform axes
    hydrostatic: np.ndarray          # 6x6, waterplane + buoyancy, without the weight
    added_mass: np.ndarray           # 6x6
    linear_damping: np.ndarray       # 6x6
    quadratic_damping: np.ndarray    # 6x6
    additional_stiffness: np.ndarray  # 6x6
    excitation: WaveExcitation | None = None
    morison: object = None           # core.excitation.MorisonExcitation: strip-theory waves
    dt: float = 0.0                  # coupling step, s (0: chosen from the stability limit)
    source: str = "<dict>"
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    # ------------------------------------------------------------ derived properties
    @property
    def mass(self) -> float:
        return float(sum(c.mass for c in self.components))

    @property
    def cm(self) -> np.ndarray:
        return sum(c.mass * np.asarray(c.cm, dtype=float) for c in self.components) / self.mass

    def rigid_mass_matrix(self) -> np.ndarray:
        """The whole system's 6x6 mass matrix about the reference point (sum of components)."""
        return sum(mass_matrix(c.mass, c.cm, c.inertia) for c in self.components)

    def inertia_about_cm(self) -> np.ndarray:
        """The combined inertia tensor about the system's centre of mass."""
        S = skew(self.cm)
        return self.rigid_mass_matrix()[3:, 3:] + self.mass * S @ S

    def total_mass_matrix(self) -> np.ndarray:
        if "M" not in self._cache:
            self._cache["M"] = self.rigid_mass_matrix() + self.added_mass
            self._cache["Minv"] = np.linalg.inv(self._cache["M"])
        return self._cache["M"]

    def inverse_mass(self) -> np.ndarray:
        self.total_mass_matrix()
        return self._cache["Minv"]

    def gravity_stiffness(self) -> np.ndarray:
        m, (xg, yg, zg), g = self.mass, self.cm, self.g
        C = np.zeros((6, 6))
        C[3, 3] = C[4, 4] = -m * g * zg
        C[3, 5] = m * g * xg
        C[4, 5] = m * g * yg
        return C

    def restoring(self) -> np.ndarray:
        """C of the equations of motion: hydrostatics + weight + additional stiffness."""
        return self.hydrostatic + self.gravity_stiffness() + self.additional_stiffness

    def constant_force(self) -> np.ndarray:
        """F0: buoyancy minus weight at q = 0 and their moments about the reference point."""
        m, (xg, yg, _), g = self.mass, self.cm, self.g
        B = self.rho_w * g * self.displaced_volume
        xb, yb = self.center_of_buoyancy
        return np.array([0.0, 0.0, B - m * g, B * yb - m * g * yg, -B * xb + m * g * xg, 0.0])

    # ------------------------------------------------------------ forces and energy
    def hydro_force(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """F0 - C q - B1 v - B2 |v| v: everything but the moorings, the waves and the external
        wrench."""
        return (self.constant_force() - self.restoring() @ q - self.linear_damping @ v
                - self.quadratic_damping @ (np.abs(v) * v))

    def energy(self, q: np.ndarray, v: np.ndarray) -> float:
        """Kinetic plus potential energy of the linear model about q = 0 (J)."""
        C = self.restoring()
        return float(0.5 * v @ self.total_mass_matrix() @ v + 0.5 * q @ C @ q
                     - self.constant_force() @ q)

    def modes(self, mooring_stiffness: np.ndarray | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
        """Undamped natural angular frequencies (rad/s, ascending) and mode shapes of
        (M + A)^-1 (C + K_mooring)."""
        K = self.restoring() + (0.0 if mooring_stiffness is None else mooring_stiffness)
        lam, vec = np.linalg.eig(self.inverse_mass() @ K)
        lam = lam.real
        order = np.argsort(lam)
        return np.sqrt(np.clip(lam[order], 0.0, None)), vec[:, order].real


def stability_limit(model: PlatformModel, mooring_stiffness: np.ndarray | None = None,
                    mooring_damping: np.ndarray | None = None) -> float:
    """Largest stable coupling step (s) of the staggered explicit scheme.

    Per mode (w, z) of the linearised system: dt < min(2, 1 / z) / w, the damping ratio
    z = phi^T B1 phi / (2 w phi^T M phi) from the linear damping (and any given linearised
    mooring damping). Modes with w = 0 (free yaw, no restoring) set no limit.
    """
    w, phi = model.modes(mooring_stiffness)
    M = model.total_mass_matrix()
    B = model.linear_damping + (0.0 if mooring_damping is None else mooring_damping)
    limit = math.inf
    for k in range(6):
        if w[k] <= 1e-12:
            continue
        p = phi[:, k]
        z = float(p @ B @ p) / (2.0 * w[k] * float(p @ M @ p))
        limit = min(limit, min(2.0, 1.0 / z if z > 0 else math.inf) / w[k])
    return limit


def choose_dt(model: PlatformModel, limit: float) -> float:
    """The coupling step: the file's ``dt`` (refused beyond the limit) or, with 0, a tenth of
    the stability limit, at most 0.1 s (an accuracy choice: the fairlead motion between two
    coupling steps is a cubic curve, and 0.1 s resolves the shortest wave periods of interest
    with 30 points and more)."""
    if model.dt > 0.0:
        if model.dt >= limit:
            raise PlatformError(f"simulation.dt: {model.dt:g} s is beyond the stability limit "
                                f"{limit:.4g} s of the staggered coupling (dt < min(2, 1/zeta)/"
                                f"omega of the fastest mode); use dt < {limit:.4g} s")
        return model.dt
    return min(0.1, 0.1 * limit)


@dataclass
class PlatformState:
    """The integrator state: time, coordinates and rates."""

    t: float
    q: np.ndarray
    v: np.ndarray

    def pose_twist(self) -> tuple[Pose, Twist]:
        return pose_twist(self.q, self.v)

    def step(self, model: PlatformModel, dt: float, force: np.ndarray) -> None:
        """Symplectic Euler with ``force`` (6 generalized forces) held over the step:
        v += dt (M + A)^-1 F; q += dt v."""
        a = model.inverse_mass() @ force
        self.v = self.v + dt * a
        self.q = self.q + dt * self.v
        self.t = self.t + dt


def mooring_generalized_force(q: np.ndarray, force_world: np.ndarray,
                              moment_world: np.ndarray) -> np.ndarray:
    return np.concatenate([np.asarray(force_world, dtype=float),
                           generalized_moment(q, moment_world)])


def dof_index(name: str, what: str = "DOF") -> int:
    aliases = {"x": "surge", "y": "sway", "z": "heave"}
    name = aliases.get(name, name)
    if name not in DOFS:
        raise PlatformError(f"{what}: must be one of {', '.join(DOFS)} (or x, y, z), "
                            f"got {name!r}")
    return DOFS.index(name)
