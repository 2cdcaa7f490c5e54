"""Platform and moorings coupled: the staggered explicit scheme shared by the CLI and the node.

One coupling step from t_k (:meth:`FloatingPlatform.advance`)::

    pose, twist at t_k  ->  MooringSystem.step(t_k, pose, twist)  ->  wrench at t_k
    F_k = hydro(q_k, v_k) + mooring wrench + external(t_k) + waves(t_k, q_k, v_k)
    v_k+1 = v_k + dt (M + A)^-1 F_k;  q_k+1 = q_k + dt v_k+1

The mooring solver advances its lines from t_k-1 to t_k with the fairleads on a cubic Hermite
curve through both platform states. The ROS loop (``floating_platform`` + ``mooring_node``,
lockstep on sim time) runs exactly these steps, with the wrench coming back over the graph.

The waves on the platform are those of the mooring config's sea (``environment.waves``, the
sea the lines see, same time origin): Morison strip theory when the platform YAML has
``morison`` members (:mod:`~mooring_ros.core.excitation`); a force RAO table is driven by the
components passed as ``sea``.

The start (:func:`prepare`): the static equilibrium of the platform on its quasi-static
moorings (Newton on F0 - C q + F_mooring(q) = 0 with the mooring stiffness of
:func:`~mooring_ros.core.stiffness.stiffness`), the 6x6 mooring stiffness there, the
stability limit of the coupling (:func:`~mooring_ros.core.platform.stability_limit`) and the
coupling step chosen from it (:func:`~mooring_ros.core.platform.choose_dt`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .config import MooringConfig
from .platform import (PlatformModel, PlatformState, WaveComponent, choose_dt,
                       mooring_generalized_force, stability_limit)
from .stiffness import MooringStatics
from .system import MooringSystem, Outputs
from .schema import UsageError


def static_equilibrium(model: PlatformModel, statics: MooringStatics, tol: float = 1e-10,
                       max_iter: int = 30, load: np.ndarray | None = None
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates where F0 + load - C q + F_mooring(q) = 0, and the mooring stiffness there
    (``load``: a constant generalized force, e.g. a mean thrust)."""
    q = np.zeros(6)
    C, F0 = model.restoring(), model.constant_force()
    if load is not None:
        F0 = F0 + np.asarray(load, dtype=float)
    K = statics.stiffness(q)
    for _ in range(max_iter):
        R = F0 - C @ q + statics.force(q)
        dq = np.linalg.solve(C + K, R)
        q = q + dq
        if np.max(np.abs(dq)) < tol:
            break
        K = statics.stiffness(q)
    else:
        raise RuntimeError(f"platform static equilibrium: no convergence after {max_iter} "
                           f"iterations (last correction {np.max(np.abs(dq)):.3g})")
    return q, statics.stiffness(q)


@dataclass(frozen=True)
class Start:
    q_equilibrium: np.ndarray
    mooring_stiffness: np.ndarray
    stability_limit: float
    dt: float


def prepare(model: PlatformModel, cfg: MooringConfig) -> Start:
    q, K = static_equilibrium(model, MooringStatics(cfg))
    limit = stability_limit(model, K)
    return Start(q, K, limit, choose_dt(model, limit))


class FloatingPlatform:
    """The platform half of the coupling: state, generalized forces, the step."""

    def __init__(self, model: PlatformModel, q0: np.ndarray, dt: float, t0: float = 0.0,
                 external: Callable[[float], np.ndarray] | None = None,
                 sea: list[WaveComponent] | None = None, fluid=None):
        self.model, self.dt = model, float(dt)
        # Morison strip theory in this sea (core.waves.Sea, the lines' sea; sea time t - t0)
        self.fluid = fluid if (model.morison is not None and fluid is not None
                               and not fluid.still) else None
        self.state = PlatformState(float(t0), np.array(q0, dtype=float), np.zeros(6))
        self.k = 0
        self.t0 = float(t0)
        self.external = external
        self.sea = (model.excitation.prepare(sea) if (sea and model.excitation is not None)
                    else None)
        if sea and model.excitation is None:
            raise UsageError(f"wave_excitation: platform {model.name!r} has no force RAO table, "
                             f"so it cannot be driven by waves")

    @property
    def t(self) -> float:
        return self.state.t

    def pose_twist(self):
        return self.state.pose_twist()

    def external_wrench(self, t: float) -> np.ndarray:
        """World-axes external force and moment about the reference point at t (6)."""
        return np.zeros(6) if self.external is None else np.asarray(self.external(t), float)

    def total_force(self, force_world: np.ndarray, moment_world: np.ndarray) -> np.ndarray:
        s, t = self.state, self.state.t
        ext = self.external_wrench(t)
        F = self.model.hydro_force(s.q, s.v)
        F += mooring_generalized_force(s.q, np.asarray(force_world) + ext[:3],
                                       np.asarray(moment_world) + ext[3:])
        if self.sea is not None:
            F += self.sea.force(t)
        if self.fluid is not None:
            F += self.wave_force()
        return F

    def wave_force(self) -> np.ndarray:
        """Generalized Morison wave force at the current state (6; zero without a sea)."""
        if self.fluid is None:
            return np.zeros(6)
        s = self.state
        f, m = self.model.morison.wrench(self.fluid, s.t - self.t0, s.q, s.v)
        return mooring_generalized_force(s.q, f, m)

    def advance(self, force_world: np.ndarray, moment_world: np.ndarray) -> None:
        """One coupling step from t_k with the mooring wrench at t_k (world axes)."""
        F = self.total_force(force_world, moment_world)
        self.state.step(self.model, self.dt, F)
        self.k += 1
        # the time as k dt from the start, not a running sum: both loops stamp identically
        self.state.t = self.t0 + self.k * self.dt


class CoupledRun:
    """Offline coupled simulation (``mooring_ros simulate --platform``)."""

    def __init__(self, model: PlatformModel, cfg: MooringConfig,
                 offset: np.ndarray | None = None,
                 external: Callable[[float], np.ndarray] | None = None,
                 sea: list[WaveComponent] | None = None, start: Start | None = None):
        self.start = start or prepare(model, cfg)
        q0 = self.start.q_equilibrium + (np.zeros(6) if offset is None else offset)
        self.platform = FloatingPlatform(model, q0, self.start.dt, external=external, sea=sea,
                                         fluid=cfg.environment.sea())
        self.mooring = MooringSystem(cfg)

    def step(self) -> Outputs:
        """Lines to the platform's current time; then the platform one step on."""
        pose, twist = self.platform.pose_twist()
        out = self.mooring.step(self.platform.t, pose, twist)
        self.platform.advance(out.force, out.moment)
        return out

    def run(self, duration: float, callback: Callable[[Outputs, np.ndarray, np.ndarray], None]
            | None = None) -> None:
        """Step until t >= duration; ``callback(out, q, v)`` gets the state the lines saw."""
        n = int(np.floor(duration / self.platform.dt + 1e-9))
        for _ in range(n + 1):
            q, v = self.platform.state.q.copy(), self.platform.state.v.copy()
            out = self.step()
            if callback is not None:
                callback(out, q, v)
