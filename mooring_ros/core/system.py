"""The mooring system: platform motion -> fairleads -> line solver -> loads on the platform.

One path for every user (CLI, ROS node, bag replay)::

    system = MooringSystem(config)
    out = system.step(t, pose, twist)     # first call: static equilibrium at t

``step`` advances the lines from the previous call's time to ``t``. Inside the interval the
fairleads follow a cubic Hermite curve through the two rigid-body states (positions and
velocities), and the integrator substeps at the configured ``dt``. In ``quasi-static`` mode each
call is one catenary solve per line (thesis 4.4.2, like FAST's quasi-static model) behind the
same interface.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numba
import numpy as np

from . import catenary, integrators, kernel
from .config import ConfigError, MooringConfig
from .kinematics import Hermite, Pose, Twist, check_motion, cross, fairlead_kinematics
from .line import LineSet
from .network import world_position
from .statics import NetworkNewton, StaticsError
from .waves import NodeKinematics


_MOTION = ((3,), (4,), (3,), (3,))    # the shapes of a pose's position, orientation, twist
ANCHOR_UPLIFT_TOLERANCE = math.radians(0.5)   # anchor uplift flag: end-A force above this
_NO_KIN = np.zeros((4, 0, 7))                  # the compiled step's window without kinematics
#: systems of at least this many nodes evaluate their lines in parallel (MooringSystem.parallel)
PARALLEL_NODES = 2000
#: schemes whose substep loop runs in the compiled kernel (central difference has its own branch)
_COMPILED = {integrators.RK4: kernel.advance_rk4,
             integrators.RungeKuttaNystrom: kernel.advance_rkn,
             integrators.AdamsBashforthMoulton: kernel.advance_abm}


class StabilityError(ValueError):
    """A requested time step is beyond the integrator's stable limit."""


class _NonFinite(Exception):
    """A run of the one-call tick became non-finite (the general path redoes the tick)."""


class SolverDiverged(RuntimeError):
    """The state became non-finite; the system has been rolled back to the last good state."""


@dataclass
class Outputs:
    """Loads and shape at time ``t``. Vectors are in world axes; forces in N, moments in N m.

    ``fairlead_force[j]`` is the force line j exerts on the platform (its end B), and
    ``anchor_force[j]`` the force it exerts on its anchor (end A): the load on the attachment,
    the end node's lumped weight included, except on an anchor on the seabed, whose half
    segment rests on the seabed (quasi-static: the catenary's HA and VA); ``force`` and
    ``moment`` are the sums on the (first) body, the moment taken about its reference point.
    ``fairlead_line_tension`` and ``anchor_line_tension`` are the axial tensions of the end
    segments, MoorDyn's FAIRTEN and ANCHTEN (they differ from the end loads by about half a
    segment's weight). Released ends (line failure) have all of these zero.
    ``wave_elevation`` is the free-surface elevation above the (first) body's origin.
    """

    t: float
    fairlead_tension: np.ndarray   # (L,)
    anchor_tension: np.ndarray     # (L,)
    fairlead_force: np.ndarray     # (L, 3)
    anchor_force: np.ndarray       # (L, 3)
    force: np.ndarray              # (3,)
    moment: np.ndarray             # (3,)
    nodes: np.ndarray              # (N, 3) node positions
    segment_tension: np.ndarray    # (S,)
    body_force: np.ndarray | None = None    # (B, 3) per body (``force`` is body 0's)
    body_moment: np.ndarray | None = None   # (B, 3) about each body's reference point
    point_positions: np.ndarray | None = None   # (P, 3) free points (system.lines.free_points)
    released: np.ndarray | None = None      # (L, 2) bool: end A / end B released by a failure
    anchor_uplift_angle: np.ndarray | None = None   # (L,) rad, line angle above horizontal at A
    anchor_vertical_force: np.ndarray | None = None  # (L,) N, upward pull of the line on end A
    anchor_uplift: np.ndarray | None = None  # (L,) bool, uplift on an anchor on the seabed
    events: tuple = ()                       # failures that happened in this step (text)
    fairlead_line_tension: np.ndarray | None = None  # (L,) axial tension of the end-B segment
    anchor_line_tension: np.ndarray | None = None    # (L,) ... of the end-A segment (ANCHTEN)
    wave_elevation: float = 0.0      # free-surface elevation above the (first) body's origin, m

    def wrench_in_body(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Force and moment expressed in platform axes."""
        R = pose.rotation()
        return R.T @ self.force, R.T @ self.moment


class MooringSystem:
    def __init__(self, cfg: MooringConfig):
        self.cfg = cfg
        self.lines = LineSet(cfg)
        self.names = [ln.name for ln in cfg.lines]
        self.network = cfg.is_network
        if self.network and cfg.solver.mode == "quasi-static":
            raise ConfigError("solver.mode: quasi-static supports single lines from a fixed "
                              "anchor to the one body only, not networks")
        if not self.network:
            self.body_fairleads = np.array([ln.fairlead for ln in cfg.lines], dtype=float)
            self.anchors = np.array([ln.anchor for ln in cfg.lines], dtype=float)
        else:
            self.body_fairleads = np.array(
                [cfg.point(ln.end_b).position for ln in cfg.lines], dtype=float)
            self.anchors = np.array([world_position(cfg.point(ln.end_a),
                                                    {b.name: b for b in cfg.bodies})
                                     for ln in cfg.lines], dtype=float)
        self.mode = cfg.solver.mode
        self.integrator = integrators.create(cfg.solver.integrator)
        self.dt_limit = self.stable_dt(cfg.solver.integrator)
        dt = cfg.solver.dt
        if dt > self.dt_limit:
            k = self._governing_segment(cfg.solver.integrator)
            ln = cfg.lines[int(self.lines.seg_line[k])]
            c = math.sqrt(ln.type.EA / ln.type.mass_per_length)
            raise StabilityError(
                f"solver.dt: {dt:g} s exceeds the stable limit {self.dt_limit:.4g} s of the "
                f"{cfg.solver.integrator} integrator, set by line {ln.name!r} (segment "
                f"{ln.length / ln.segments:.4g} m, element wave speed {c:.4g} m/s); use "
                f"dt <= {self.dt_limit:.4g} s, fewer segments, or another integrator")
        self.tolerance = cfg.solver.tolerance
        self.fixed_dt = dt > 0.0              # an expert's step: kept, only checked
        self._h_max = dt if dt > 0.0 else 0.8 * self.dt_limit
        self.level = 0                        # the step in use is dt_max / 2**level
        self.error_estimate = 0.0             # latest relative error estimate of a tick
        self.accuracy_checks = 0
        self.accuracy_exceeded = 0            # checks whose estimate stayed above tolerance
        self.ticks = 0                        # calls of step() that advanced the lines
        self.refined_ticks = 0                # ... of which needed a step below dt_max
        self.one_call_ticks = 0               # ... of which ran in one compiled call (_tick)
        self._t_init, self._next_check = 0.0, 1
        depth = cfg.environment.depth
        on_bed = np.abs(self.anchors[:, 2] + depth) <= 1e-6 * depth
        self.anchor_on_seabed = on_bed & np.array(
            [cfg.point(ln.end_a).kind == "fixed" for ln in cfg.lines])
        self.t = None
        self.r = np.zeros((self.lines.n_nodes, 3))
        self.v = np.zeros_like(self.r)
        self._guess = [None] * self.lines.n_lines
        # the catenary of each line (quasi-static mode and the initial shape): its submerged
        # weight, the seabed (a seabed with no stiffness is none; anchors may sit above it), the
        # static friction, and the arc lengths of its nodes and then of its segment midpoints
        self._W = [float(self.lines.w_seg[self.lines.seg_line == j][0])
                   for j in range(self.lines.n_lines)]
        self._seabed = bool(self.lines.seabed_cfg.has_contact)
        self._height = [0.0 if on_bed[j] else float(self.anchors[j, 2] + depth)
                        for j in range(self.lines.n_lines)]
        self._CB = (self.lines.seabed_cfg.friction_tangential if cfg.solver.static_friction
                    else 0.0)
        self._arcs = [np.concatenate([np.linspace(0.0, ln.length, ln.segments + 1),
                                      (np.arange(ln.segments) + 0.5) * ln.length / ln.segments])
                      for ln in cfg.lines]
        self._t_scale = np.ones(self.lines.n_lines)
        self._last_tension = None
        self._check_now = True
        self.steps = 0
        self.compiled = True                  # False: the Python schemes (a reference)
        self.released = np.zeros((self.lines.n_lines, 2), dtype=bool)
        self.failures = list(cfg.failures)
        self.failed: list[tuple[float, str]] = []
        self._events: list[str] = []
        self.body_names = [b.name for b in cfg.bodies]
        self._poses = {b.name: (Pose.from_euler(*b.initial_pose), Twist()) for b in cfg.bodies}
        self._last_seg = self.lines.first_seg + np.array([ln.segments for ln in cfg.lines]) - 1
        self._loads = None            # end loads of a tick's end state (see _fairlead_tension)
        self._coupled = (np.array([cfg.point(n).position for n in self.lines.coupled_points],
                                  dtype=float).reshape(-1, 3),
                         np.zeros((len(self.lines.coupled_points), 3)))
        # the sea (waves.py): time zero is the first state of a run (the first initialize);
        # waves or a depth-varying current are evaluated at the nodes per kinematics window
        self.sea = cfg.environment.sea()
        self.sea_t0 = None
        self.kin = None
        self._fluid_varies = self.sea.has_waves or len(self.sea.current.z) > 1
        self._map_nodes()
        L = self.lines
        self._ptr = (np.append(L.first, L.n_nodes).astype(np.int64),
                     np.append(L.first_seg, len(L.l0)).astype(np.int64))
        #: central difference evaluates the lines' forces in parallel threads (numba prange):
        #: solver.threads N > 1, or 0 (auto) from PARALLEL_NODES nodes on more than one line
        #: where there is more than one core (bench/run.py's scaling table)
        #: (auto takes numba's thread count, not get_num_threads(): that is the count the last
        #: parallel system set, process-wide, 1 after a forced one-thread system); at most
        #: NUMBA_NUM_THREADS
        threads = cfg.solver.threads or (numba.config.NUMBA_NUM_THREADS
                                         if L.n_nodes >= PARALLEL_NODES else 1)
        self.threads = min(threads, numba.config.NUMBA_NUM_THREADS)
        self.parallel = L.n_lines > 1 and self.threads > 1

    def _lines_ptr(self) -> tuple[np.ndarray, np.ndarray]:
        """The lines' node and segment ranges for the parallel force kernel
        (kernel._accel_lines), or None (one thread) when :attr:`parallel` is off."""
        if not self.parallel:
            return None
        numba.set_num_threads(self.threads)
        return self._ptr

    @property
    def dt(self) -> float:
        """The internal step in use, s."""
        return self._h_max / 2 ** self.level

    @dt.setter
    def dt(self, value: float) -> None:
        self._h_max, self.level = float(value), 0

    # SHIM: the solver API (API.md) over today's internals; dropped at merge
    def reset(self) -> None:
        self.t, self.steps = None, 0

    @property
    def started(self) -> bool:
        return self.t is not None

    @property
    def time(self):
        return self.t

    @property
    def topology(self):
        from types import SimpleNamespace
        L = self.lines
        return SimpleNamespace(line_names=tuple(self.names), first=L.first, last=L.last,
                               node_line=L.node_line, coupled_points=tuple(L.coupled_points),
                               free_points=tuple(L.free_points),
                               body_names=tuple(self.body_names))

    def body_state(self, name: str):
        return self._poses[name]

    # ------------------------------------------------------------------ set-up
    def _limits(self, integrator: str) -> np.ndarray:
        scheme = integrators.create(integrator)
        return np.min([scheme.stability * scheme.damped_factor(z) / w
                       for w, z in self.lines.modes()], axis=0)

    def stable_dt(self, integrator: str) -> float:
        """Largest stable internal step (s) of ``integrator`` for these lines."""
        return float(np.min(self._limits(integrator)))

    def _governing_segment(self, integrator: str) -> int:
        return int(np.argmin(self._limits(integrator)))

    def _static_line(self, j: int, fairlead: np.ndarray
                     ) -> tuple[catenary.CatenaryResult, np.ndarray, np.ndarray]:
        """Catenary of line ``j`` to ``fairlead``: the result, its node positions and the
        tension at its segment midpoints (one profile evaluation for both)."""
        ln = self.cfg.lines[j]
        A = self.anchors[j]
        dxy = fairlead[:2] - A[:2]
        XF = float(math.hypot(dxy[0], dxy[1]))
        e = dxy / XF if XF > 1e-12 else np.array([1.0, 0.0])
        try:
            res = catenary.solve(XF, float(fairlead[2] - A[2]), ln.length, ln.type.EA,
                                 self._W[j], CB=self._CB, seabed=self._seabed,
                                 anchor_height=self._height[j], guess=self._guess[j])
        except catenary.CatenaryError as exc:
            raise catenary.CatenaryError(f"line {ln.name!r}: {exc}") from None
        self._guess[j] = (res.HF, res.VF)
        x, z, T = res.profile(self._arcs[j])
        n = ln.segments + 1
        pts = np.empty((n, 3))
        pts[:, 0] = A[0] + x[:n] * e[0]
        pts[:, 1] = A[1] + x[:n] * e[1]
        pts[:, 2] = A[2] + z[:n]
        pts[-1] = fairlead
        return res, pts, T[n:]

    def _moving(self, pose: Pose, twist: Twist | None, bodies: dict | None,
                coupled) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World position, velocity of every moving node (body and coupled points) and, for
        body ends, the offset R b from the body's reference point.

        ``pose``/``twist`` are the first body's; ``bodies`` maps other body names to
        ``(Pose, Twist)``; ``coupled`` is ``(positions (K, 3), velocities (K, 3))`` of the
        coupled points in the order of ``lines.coupled_points``. What is not given keeps its
        last value (a body its initial pose, a coupled point its configured position).
        """
        L = self.lines
        twist = twist or Twist()
        check_motion(pose, twist)
        self._poses[self.body_names[0]] = (pose, twist)
        for name, value in (bodies or {}).items():
            if name not in self._poses:
                raise ValueError(f"bodies: unknown body {name!r} (defined: "
                                 f"{', '.join(self.body_names)})")
            p, tw = value
            tw = tw or Twist()
            check_motion(p, tw)
            self._poses[name] = (p, tw)
        if coupled is not None:
            cp, cv = (np.asarray(x, dtype=float).reshape(-1, 3) for x in coupled)
            if cp.shape != self._coupled[0].shape or cv.shape != cp.shape:
                raise ValueError(f"coupled: expected positions and velocities of "
                                 f"{len(self.lines.coupled_points)} points, got {cp.shape}")
            if not (np.all(np.isfinite(cp)) and np.all(np.isfinite(cv))):
                raise ValueError("coupled: non-finite position or velocity")
            self._coupled = (cp, cv)
        pos = np.empty((len(L.moving), 3))
        vel = np.empty_like(pos)
        arm = np.zeros_like(pos)
        for name, rows, local in self._motion_map[0]:
            p, tw = self._poses[name]
            if rows is None:                # the body carries every moving node
                kernel.rigid_points(np.asarray(p.position, dtype=float),
                                    np.asarray(p.orientation, dtype=float),
                                    np.asarray(tw.linear, dtype=float),
                                    np.asarray(tw.angular, dtype=float), local, pos, vel, arm)
            else:
                pos[rows], vel[rows], arm[rows] = fairlead_kinematics(p, tw, local)
        rows, k = self._motion_map[1]
        if len(rows):
            pos[rows], vel[rows] = self._coupled[0][k], self._coupled[1][k]
        return pos, vel, arm

    def _map_nodes(self) -> None:
        """Where the moving nodes and line ends are, set up once and again after a line failure
        changes them: the nodes each body carries (and their body-frame positions), the coupled
        points' nodes, each line end's row among the moving nodes (-1: none) and its body (-1),
        the anchors resting on the seabed, and each free point's first node (-1: none)."""
        L = self.lines
        bodies = []
        for b, name in enumerate(self.body_names):
            rows = np.flatnonzero(L.moving_body == b)
            if len(rows):
                local = np.ascontiguousarray(L.moving_local[rows])
                bodies.append((name, None if len(rows) == len(L.moving) else rows, local))
        rows = np.flatnonzero(L.moving_body < 0)
        self._motion_map = (bodies, (rows, -1 - L.moving_body[rows]))
        row = {int(n): i for i, n in enumerate(L.moving)}
        self._end_row = np.array([row.get(int(n), -1) for n in L.end_nodes], dtype=np.int64)
        self._end_body = np.array([L.moving_body[r] if r >= 0 and L.moving_body[r] >= 0 else -1
                                   for r in self._end_row], dtype=np.int64)
        self._rest = self.anchor_on_seabed & ~self.released[:, 0]
        self._w_first = np.ascontiguousarray(L.weight[L.first, 2])
        self._point_rows = np.array([ms[0] if ms else -1 for ms in
                                     L.groups[:len(L.free_points)]], dtype=np.int64)
        # the one-call tick (_tick): one body carrying every moving node, no free points, in a
        # sea without kinematics windows (step checks the scheme: it may be swapped later)
        one = (len(bodies) == 1 and bodies[0][1] is None and not len(rows)
               and self.mode == "dynamic" and not self._fluid_varies)
        K = len(L.moving)          # (the kernel's scratch: the path's coefficients, end loads)
        self._one_call = (bodies[0][2], np.ascontiguousarray(L.fixed_pos), self.released.ravel(),
                          np.empty((4, K, 3)), np.empty((2 * L.n_lines, 3))) if one else None

    def _still_fluid(self) -> None:
        """The steady current at the nodes, still water level: the fluid of the static state."""
        L = self.lines
        L.fluid_U[:] = self.sea.current(self.r[:, 2])
        L.fluid_A[:] = 0.0
        L.fluid_eta[:] = 0.0

    def wave_elevation(self, pose: Pose) -> float:
        """Free-surface elevation above the origin of ``pose`` at the current time, m."""
        if not self.sea.has_waves or self.t is None:
            return 0.0
        p = pose.position
        return float(self.sea.elevation(p[0], p[1], self.t - self.sea_t0))

    def initialize(self, t: float, pose: Pose, twist: Twist | None = None,
                   bodies: dict | None = None, coupled=None) -> Outputs:
        """Static equilibrium (catenary shape, eq. 4.2's reference R0) at ``pose``.

        The first call of a run (``t`` is None before it) is the sea's time zero. The static
        state is in the steady current (a depth profile evaluated at the nodes of the static
        shape); the waves act from then on (``environment.waves.ramp`` starts them smoothly).
        """
        fl, vel, arm = self._moving(pose, twist, bodies, coupled)
        if self.t is None:
            self.sea_t0 = float(t)
        L = self.lines
        # with a current that varies with depth, a second solve in the current at the nodes of
        # the first one's shape
        for sweep in range(2 if self._fluid_varies and self.mode == "dynamic" else 1):
            if not self.network:
                for j in range(L.n_lines):
                    self._guess[j] = None
                    _, pts, _ = self._static_line(j, fl[j])
                    self.r[L.first[j]:L.last[j] + 1] = pts
                if sweep == 0:
                    self._still_fluid()
                if self.mode == "dynamic":
                    self.r = L.static_equilibrium(self.r)
            else:
                if sweep == 0:
                    self._still_fluid()
                self.r = self._network_statics(fl)
            self._still_fluid()
        self.v[:] = 0.0
        self.v[L.moving] = vel
        L.seabed.reset(self.r)
        self.integrator.reset()
        self.t = float(t)
        self._fl, self._flv = fl, vel
        self._pose = pose
        self._acc = np.zeros_like(fl)
        self.kin = None
        if self._fluid_varies and self.mode == "dynamic":
            # on the lines' time since the initial state (as the steps, see step()); the sea's
            # time is that plus the initial time less the sea's time zero
            self.kin = NodeKinematics(self.sea, L.n_nodes,
                                      self.cfg.environment.waves.kinematics_dt,
                                      self.sea_t0 - self.t)
            self.kin.start(0.0, self.r)
            L.fluid_at(0.0, self.kin)
        self.level = 0
        self._t_init, self._next_check = self.t, 1
        out = self._outputs(arm)
        # tension scale of the accuracy estimate: the static fairlead tension of each line
        self._t_scale = np.maximum(out.fairlead_tension, 1e-6 * max(out.fairlead_tension.max(),
                                                                    1e-12))
        self._last_tension = out.fairlead_tension.copy()
        self._check_now = True
        return out

    # ------------------------------------------------------------------ networks
    def _line_guess(self, j: int, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """Initial node positions of line j from A to B: the elastic catenary where it applies
        (a heavy line; the higher end as its fairlead), else a laid-then-straight or a
        parabolic shape of the line's length, its nodes at equal arc lengths."""
        ln = self.cfg.lines[j]
        L = self.lines
        depth = self.cfg.environment.depth
        W = float(L.w_seg[L.seg_line == j][0])
        s = np.linspace(0.0, 1.0, ln.segments + 1)
        swap = B[2] < A[2]
        lo, hi = (B, A) if swap else (A, B)
        dxy = hi[:2] - lo[:2]
        XF = float(np.hypot(*dxy))
        on_bed = abs(lo[2] + depth) < 1e-6 * ln.length
        if W > 0.0 and XF > 1e-6 * ln.length:
            e = dxy / XF
            try:
                ZF = max(float(hi[2] - lo[2]), 1e-4 * ln.length)
                res = catenary.solve(XF, ZF, ln.length, ln.type.EA, W, seabed=on_bed)
                x, z, _ = res.profile(s * ln.length)
                pts = np.empty((len(s), 3))
                pts[:, 0] = lo[0] + x * e[0]
                pts[:, 1] = lo[1] + x * e[1]
                pts[:, 2] = lo[2] + z - (ZF - (hi[2] - lo[2])) * s
                pts[0], pts[-1] = lo, hi
                return pts[::-1] if swap else pts
            except (catenary.CatenaryError, FloatingPointError, ValueError, ZeroDivisionError):
                pass
        u = np.linspace(0.0, 1.0, 2001)
        D = float(np.linalg.norm(hi - lo))
        ZF = float(hi[2] - lo[2])
        LB = ((ln.length ** 2 - XF ** 2 - ZF ** 2) / (2.0 * (ln.length - XF))
              if ln.length > XF else -1.0)
        if W > 0.0 and on_bed and 0.0 < LB < XF:      # laid on the seabed, then straight
            e = np.append(dxy / XF, 0.0)
            knee = lo + LB * e
            frac = LB / ln.length
            dense = np.where(u[:, None] <= frac, lo + np.outer(u / frac, knee - lo),
                             knee + np.outer((u - frac) / (1.0 - frac), hi - knee))
        else:
            sag = math.sqrt(max(3.0 * D * max(ln.length - D, 0.0) / 8.0, 0.0))
            dense = lo + np.outer(u, hi - lo)
            dense[:, 2] += (-1.0 if W > 0.0 else 1.0) * sag * 4.0 * u * (1.0 - u)
            dense[:, 2] = np.maximum(dense[:, 2], -depth)
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
        pts = np.column_stack([np.interp(s * arc[-1], arc, dense[:, c]) for c in range(3)])
        return pts[::-1] if swap else pts

    def _network_statics(self, fl: np.ndarray) -> np.ndarray:
        """Static equilibrium of all free nodes and free points (statics.NetworkNewton)."""
        L = self.lines
        known = {}
        for n, p in zip(L.fixed, L.fixed_pos):
            known[int(n)] = np.asarray(p, dtype=float)
        for n, p in zip(L.moving, fl):
            known[int(n)] = p
        points = {p.name: p for p in self.cfg.points}
        have = self.t is not None
        for g, ms in enumerate(L.groups):
            if not ms:
                continue
            if have:
                guess = self.r[ms].mean(axis=0)
            elif g < len(L.free_points):
                guess = np.asarray(points[L.free_points[g]].position, dtype=float)
            else:
                guess = self.r[ms].mean(axis=0)
            for n in ms:
                known[int(n)] = guess
        r = np.zeros((L.n_nodes, 3))
        for j in range(L.n_lines):
            a, b = int(L.first[j]), int(L.last[j])
            A = known.get(a, self.r[a] if have else None)
            B = known.get(b, self.r[b] if have else None)
            if A is None or B is None:   # a released end before any state: hang it straight
                A = A if A is not None else B + [0.0, 0.0, -self.cfg.lines[j].length]
                B = B if B is not None else A + [0.0, 0.0, -self.cfg.lines[j].length]
            r[a:b + 1] = self._line_guess(j, np.asarray(A, float), np.asarray(B, float))
        unknown = np.full(L.n_nodes, -1, dtype=np.int64)
        labels = []
        for g, ms in enumerate(L.groups):
            if ms:
                unknown[ms] = len(labels)
                name = L.free_points[g] if g < len(L.free_points) else "a released bundle"
                labels.append(f"free point {name!r}")
        for n in np.flatnonzero(L.free & (L.grp < 0)):
            unknown[n] = len(labels)
            j = int(L.node_line[n])
            labels.append(f"line {self.cfg.lines[j].name!r} node {int(n - L.first[j])}")
        zero = np.zeros_like(r)
        saved = L.compression
        L.compression = np.ones_like(saved)

        lead = np.array([ms[0] if ms else -1 for ms in L.groups], dtype=np.int64)
        has = lead >= 0

        def residual(x):
            F = L.forces(x, zero, friction=False)[0]
            F[lead[has]] += L.Fg[has]        # the points' own weight and buoyancy
            F[~L.free] = 0.0
            return F

        scale = max(float(np.max(np.abs(L.weight[:, 2]))),
                    float(np.max(np.abs(L.g_load[:, :2]), initial=0.0)), 1e-12)
        solver = NetworkNewton(residual, unknown, L.a, L.b, float(np.min(L.l0)),
                               lambda u: labels[u])
        # the round-off floor of the forces: a segment's force is EA times its strain, whose
        # length carries about 2.2e-16 |r| from each end's coordinates (a finely divided stiff
        # line cannot get below it); aim at 1e-9 of the weights or ten times that floor
        noise = float(np.max(L.EA / L.l0)) * 2.2e-16 * (float(np.max(np.abs(r))) + 1.0)
        try:
            r = solver.solve(r, max(1e-9 * scale, 10.0 * noise), max_iter=300)
        finally:
            L.compression = saved
        strain = np.linalg.norm(r[L.b] - r[L.a], axis=1) / L.l0 - 1.0
        k = int(np.argmin(strain))
        if strain[k] < -1e-3 and not L.compression[k]:
            j = int(L.seg_line[k])
            raise StaticsError(f"static equilibrium: line {self.cfg.lines[j].name!r} converged "
                               f"to a compressed shape (strain {strain[k]:.3g} in segment "
                               f"{int(k - np.flatnonzero(L.seg_line == j)[0])}), not a hanging "
                               "one; check the free points' initial positions")
        return r

    # ------------------------------------------------------------------ stepping
    def step(self, t: float, pose: Pose, twist: Twist | None = None,
             substeps: int | None = None, bodies: dict | None = None, coupled=None) -> Outputs:
        """Advance to time ``t`` with the (first) body at ``pose`` moving with ``twist``.

        ``bodies`` gives the other bodies' ``(pose, twist)`` by name and ``coupled`` the
        coupled points' positions and velocities (see :meth:`_moving`). The interval is split
        into steps of at most ``dt``, or into ``substeps`` steps when that is more (never into
        steps beyond the stable limit). Failures due in the interval happen at its end.
        """
        if self.t is None:
            return self.initialize(t, pose, twist, bodies, coupled)
        t = float(t)
        if not math.isfinite(t) or t <= self.t:
            raise ValueError(f"t: {t!r} does not advance past the previous time {self.t!r}")
        if self._one_call is not None and self.compiled and not self.parallel \
                and bodies is None and coupled is None and self.kin is None \
                and isinstance(self.integrator, integrators.CentralDifference):
            out = self._tick(t, pose, twist, substeps)
            if out is not None:
                return out
        fl, vel, arm = self._moving(pose, twist, bodies, coupled)
        if self.mode == "quasi-static":
            self.t, self._fl, self._flv, self._pose = t, fl, vel, pose
            return self._outputs(arm)

        # the lines are integrated on the time since the initial state: inputs stamped on the
        # wall clock (about 1.8e9 s, resolved to 2.4e-7 s) would put round-off of a thousandth
        # of a step into every substep's time
        base = self._t_init
        path = Hermite(self.t - base, self._fl, self._flv, t - base, fl, vel)
        acc = path.end_acceleration()
        t0, t = self.t - base, t - base
        if self.tolerance > 0.0:
            state = self._controlled(path, t0, t, substeps or 0)
        else:
            n = max(1, int(math.ceil((t - t0) / self.dt - 1e-9)), substeps or 0)
            start = (self.r, self.v, self.lines.seabed.p0.copy(), self.integrator, 0,
                     self._kin_state())
            state = self._advance(start, path, t0, t, n, self.integrator)
            self.steps += state[4]
        out = self._commit(state, t + base, fl, vel, pose, acc, arm)
        self.ticks += 1
        self.refined_ticks += int(self.level > 0)
        self._last_tension = out.fairlead_tension.copy()
        if self.failures:
            out = self._check_failures(out, arm)
        return out

    def _tick(self, t: float, pose: Pose, twist: Twist | None, substeps: int | None):
        """The tick in compiled calls (kernel.tick_central_difference), one per window of the
        accuracy control (one for the whole tick at a fixed step): one body carrying every
        moving node, central difference, no kinematics windows (still water or a uniform
        current). The same arithmetic as the general path (the body's points, the Hermite path,
        the steps, the end loads and the outputs, the accuracy check's runs when one is due),
        without its Python per piece.

        Returns None, with the system as it was, when a state became non-finite or the motion
        is not well formed (the kernel checks it as kinematics.check_motion does): the general
        path then does the tick and reports it, naming the field.
        """
        twist = twist or Twist()
        try:
            motion = tuple(np.ascontiguousarray(x, dtype=float) for x in (
                pose.position, pose.orientation, twist.linear, twist.angular))
        except (TypeError, ValueError):
            return None               # (the general path's check_motion names the field)
        if tuple(x.shape for x in motion) != _MOTION:
            return None
        base = self._t_init
        t0, t1 = self.t - base, t - base
        m = 1
        if self.tolerance > 0.0:
            m = max(1, int(math.ceil(max(1, int(math.ceil((t1 - t0) / self._h_max - 1e-9)))
                                     / self.WINDOW)))
        per = int(math.ceil((substeps or 0) / m))
        L = self.lines
        p0 = L.seabed.p0.copy()
        control = (self.level, self.error_estimate, self.accuracy_checks,
                   self.accuracy_exceeded, self._next_check, self._check_now, self._last_tension)
        state, ta, steps = (self.r, self.v, self.integrator._a, p0), t0, 0
        try:
            for w in range(1, m + 1):
                tb = t1 if w == m else t0 + (t1 - t0) * w / m
                n = max(1, int(math.ceil((tb - ta) / self.dt - 1e-9)), per)

                def run(k, state=state, ta=ta, tb=tb):
                    L.seabed.p0[:] = state[3]
                    res = self._one_call_run(k, state, t0, t1, ta, tb, motion)
                    if res is None:
                        raise _NonFinite
                    return res, res[12]

                res, tension = run(n)
                if self.tolerance > 0.0 and self._due_for_check(tension, tb):
                    res, tension = self._check_accuracy(run, tb, n, res, tension)
                steps += res[0]
                self._last_tension = tension
                state, ta = res[1:5], tb
        except _NonFinite:
            L.seabed.p0[:] = p0
            (self.level, self.error_estimate, self.accuracy_checks, self.accuracy_exceeded,
             self._next_check, self._check_now, self._last_tension) = control
            return None
        (k, r, v, a, p0_new, fl, vel, arm, acc, wrench, f_fair, f_anchor, fair_t, anch_t,
         anch_lt, fair_lt, angle, vertical, uplift, T) = res
        L.seabed.p0[:] = p0_new
        self._poses[self.body_names[0]] = (pose, twist)
        self.r, self.v, self.integrator._a = r, v, a
        self.steps += steps
        self.t, self._fl, self._flv, self._pose, self._acc = t, fl, vel, pose, acc
        self.ticks += 1
        self.one_call_ticks += 1
        self.refined_ticks += int(self.level > 0)
        self._last_tension = fair_t.copy()
        self._loads = None
        out = Outputs(
            t=t, fairlead_tension=fair_t, anchor_tension=anch_t, fairlead_force=f_fair,
            anchor_force=f_anchor, force=wrench[0, :3].copy(), moment=wrench[0, 3:].copy(),
            nodes=r.copy(), segment_tension=T, body_force=wrench[:, :3],
            body_moment=wrench[:, 3:], point_positions=self._points(r),
            released=self.released.copy(), anchor_uplift_angle=angle,
            anchor_vertical_force=vertical, anchor_uplift=uplift,
            fairlead_line_tension=fair_lt, anchor_line_tension=anch_lt)
        if self.failures:
            out = self._check_failures(out, arm)
        return out

    def _one_call_run(self, k: int, start, t0: float, t1: float, ta: float, tb: float, motion):
        """The window [ta, tb] of the tick [t0, t1] from the state ``start`` (r, v, history) in
        ``k`` steps, in one compiled call; ``start`` is left as it was, the seabed's stick
        origins are not (the caller sets them). Returns (k, r, v, history, stick origins, the
        body's points, their velocities and offsets, their acceleration at tb, the outputs'
        arrays, the segment tensions), or None when the state became non-finite or the motion
        is not well formed (nothing changed then)."""
        L, (local, anchor_pos, released, C, f_end) = self.lines, self._one_call
        K, nl = len(local), L.n_lines
        r, v = start[0].copy(), start[1].copy()
        a = start[2]
        have = a is not None
        a = a.copy() if have else np.empty_like(r)
        fl, vel, arm, acc = np.empty((4, K, 3))
        wrench = np.empty((len(self.body_names), 6))
        f_fair, f_anchor = np.empty((2, nl, 3))
        fair_t, anch_t, anch_lt, fair_lt, angle, vertical = np.empty((6, nl))
        uplift = np.empty(nl, dtype=bool)
        P, G = L.kernel_args(), L.group_args()
        if kernel.tick_central_difference(
                k, (tb - ta) / k, t0, t1 - t0, ta, (tb - t0) / (t1 - t0), r, v, a, have, *motion,
                local, self._fl, self._flv, fl, vel, arm, C, acc, L.moving, L.fixed, anchor_pos,
                P, G, L.end_nodes, self._end_row, released, L._acc, f_end, self._end_body,
                self._rest, self._w_first, wrench, f_fair, f_anchor, fair_t, anch_t, L.first,
                L.first_seg, self._last_seg, self.released, self.anchor_on_seabed,
                ANCHOR_UPLIFT_TOLERANCE, anch_lt, fair_lt, angle, vertical, uplift,
                None) != kernel.TICK_DONE:
            return None
        return (k, r, v, a, L.seabed.p0.copy(), fl, vel, arm, acc, wrench, f_fair, f_anchor,
                fair_t, anch_t, anch_lt, fair_lt, angle, vertical, uplift, P[23].copy())

    def _controlled(self, path: Hermite, t0: float, t: float, substeps: int):
        """The tick in windows of at most WINDOW stable steps, each checked when it is due.

        Windows keep the accuracy control independent of the output interval: a long tick is
        checked piecewise, so that its estimate measures the truncation error of a few steps,
        not the growth of a chaotic slack phase over the whole tick.
        """
        base = max(1, int(math.ceil((t - t0) / self._h_max - 1e-9)))
        m = max(1, int(math.ceil(base / self.WINDOW)))
        per = int(math.ceil(substeps / m)) if substeps else 0
        state = (self.r, self.v, self.lines.seabed.p0.copy(), self.integrator, 0,
                 self._kin_state())
        ta = t0
        for w in range(1, m + 1):
            tb = t if w == m else t0 + (t - t0) * w / m
            n = max(1, int(math.ceil((tb - ta) / self.dt - 1e-9)), per)
            start = (state[0], state[1], state[2], self._history(state[3]), 0, state[5])
            coarse = self._advance(start, path, ta, tb, n, state[3])
            acc = path(tb)[2]
            tension = self._fairlead_tension(coarse, acc)
            if self._due_for_check(tension, tb):
                def run(k, start=start, ta=ta, tb=tb, acc=acc):
                    st = self._advance(start, path, ta, tb, k, self._fresh(start))
                    return st, self._fairlead_tension(st, acc)
                coarse, tension = self._check_accuracy(run, tb, n, coarse, tension)
            self.steps += coarse[4]
            self._last_tension = tension
            state, ta = coarse, tb
        return state

    def _kin_state(self):
        return self.kin.state() if self.kin is not None else None

    def _commit(self, state, t, fl, vel, pose, acc, arm) -> Outputs:
        self.r, self.v = state[0], state[1]
        self.lines.seabed.p0[:] = state[2]
        self.integrator = state[3]
        if self.kin is not None:
            self.kin.restore(state[5])
            self.kin.forget()
        self.t, self._fl, self._flv, self._pose, self._acc = t, fl, vel, pose, acc
        return self._outputs(arm)

    def _advance(self, start, path: Hermite, t0: float, t: float, n: int, integrator):
        """``n`` integrator steps from the state ``start`` at ``t0`` to ``t`` along ``path``.

        ``start`` and the result are (r, v, p0, integrator, steps taken, kinematics windows'
        state); ``start`` is left as it was. The steps end at the edges of the kinematics
        windows (waves.NodeKinematics), opened on the way; a re-run of the same interval (the
        accuracy control's) reuses the windows the first run opened, so that every run of a
        tick sees the same fluid kinematics. A non-finite state raises :class:`SolverDiverged`
        and leaves the system at its last good state.
        """
        r, v, p0 = start[:3]
        r, v = r.copy(), v.copy()
        lines, fair, anch = self.lines, self.lines.moving, self.lines.fixed
        lines.seabed.p0[:] = p0
        anchor_pos = np.ascontiguousarray(lines.fixed_pos)
        h = (t - t0) / n
        kin = self.kin
        if kin is not None:
            kin.restore(start[5])
        cd = isinstance(integrator, integrators.CentralDifference) and self.compiled
        compiled = None
        if cd:
            # the same scheme, its substep loop compiled (kernel.advance_central_difference)
            have = integrator._a is not None
            a = integrator._a.copy() if have else np.zeros_like(r)
            integrator = integrators.CentralDifference()
            P, G = lines.kernel_args(), lines.group_args()
        elif type(integrator) in _COMPILED and self.compiled:
            # RK4, RKN and ABM: their substep loops compiled too (kernel.advance_rk4,
            # advance_rkn, advance_abm)
            P, G = lines.kernel_args(), lines.group_args()
            compiled = _COMPILED[type(integrator)]
        else:
            def accel(tau, r, v):
                p, pv, _ = path(tau)
                r[fair], v[fair] = p, pv
                r[anch], v[anch] = anchor_pos, 0.0
                if kin is not None:
                    lines.fluid_at(tau, kin)
                return lines.accelerations(r, v)

        tk, tol, count = t0, 1e-6 * h, 0
        while tk < t - tol:
            # pieces end at the kinematics windows' edges (waves.NodeKinematics)
            if kin is not None and tk >= kin.t1 - tol:
                kin.advance(r, v)
            tb = t if kin is None or kin.t1 >= t - tol else kin.t1
            m = max(1, int(math.ceil((tb - tk) / h - 1e-6)))
            hp = (tb - tk) / m
            if cd:
                a = kernel.advance_central_difference(
                    m, hp, tk, r, v, a, have, path.c0, path.c1, path.c2, path.c3, path.t0,
                    path.h, fair, anch, anchor_pos, P, G, kin is not None,
                    kin.coef if kin is not None else _NO_KIN, kin.t0 if kin else 0.0,
                    max(kin.t1 - kin.t0, 1e-300) if kin else 1.0, self._lines_ptr())
                have = True
            elif compiled is kernel.advance_abm:
                hv, ha, count_h = integrator.arrays(r.shape[0], hp)
                count_h = compiled(m, hp, tk, r, v, hv, ha, count_h, path.c0, path.c1, path.c2,
                                   path.c3, path.t0, path.h, fair, anch, anchor_pos, P, G,
                                   kin is not None, kin.coef if kin is not None else _NO_KIN,
                                   kin.t0 if kin else 0.0,
                                   max(kin.t1 - kin.t0, 1e-300) if kin else 1.0)
                integrator.store(hv, ha, count_h)
            elif compiled is not None:
                compiled(m, hp, tk, r, v, path.c0, path.c1, path.c2, path.c3, path.t0, path.h,
                         fair, anch, anchor_pos, P, G, kin is not None,
                         kin.coef if kin is not None else _NO_KIN, kin.t0 if kin else 0.0,
                         max(kin.t1 - kin.t0, 1e-300) if kin else 1.0)
            else:
                t_s = tk
                for _ in range(m):
                    r, v = integrator.step(t_s, hp, r, v, accel)
                    t_s += hp
                    r[fair], v[fair] = path(t_s)[:2]
                    r[anch], v[anch] = anchor_pos, 0.0
                    if kin is not None:
                        lines.fluid_at(t_s, kin)
                    lines.commit(r, None if integrator.ends_on_accepted_state else v)
            tk = tb
            count += m
        if cd:
            integrator._a = a
        new_p0 = lines.seabed.p0.copy()
        lines.seabed.p0[:] = p0
        if not math.isfinite(float(r.sum()) + float(v.sum())):   # (any NaN or inf shows)
            self.integrator.reset()
            if kin is not None:                 # the kinematics windows as at the start
                kin.restore(start[5])
                kin.forget()
            t0, t = t0 + self._t_init, t + self._t_init
            raise SolverDiverged(f"solver: non-finite state between t={t0:.6g} s and "
                                 f"t={t:.6g} s; rolled back to t={t0:.6g} s")
        return r, v, new_p0, integrator, count, self._kin_state()

    # ------------------------------------------------------------------ accuracy control
    #: a tick is checked at least this often (s of simulated time), and at every tick while the
    #: step is refined or the fairlead tension changes fast (a snap)
    CHECK_INTERVAL = 0.1
    #: relative change of a fairlead tension within one tick that counts as a snap
    SNAP_CHANGE = 0.05
    #: the step is refined at most this many halvings below its stable value
    MAX_LEVEL = 6
    #: a tick is advanced and checked in windows of at most this many stable steps
    WINDOW = 16

    def _due_for_check(self, tension: np.ndarray, t: float) -> bool:
        if self._check_now or self.level > 0:
            return True
        # on a grid of simulated time from the initial state (robust to round-off in t, so that
        # the same inputs through another front end check the same ticks)
        if t / self.CHECK_INTERVAL >= self._next_check - 1e-6:
            return True
        change = kernel.max_relative_change(tension, self._last_tension, self._t_scale)
        return change > self.SNAP_CHANGE

    def _fairlead_tension(self, state, acc: np.ndarray) -> np.ndarray:
        """Tensions at end B of a candidate end state (r, v, p0, ...) of the current tick.

        The end loads are kept with the state they belong to: when that state is the tick's
        result, :meth:`_outputs` takes them instead of evaluating the same forces again.
        """
        L = self.lines
        saved = L.seabed.p0.copy()
        L.seabed.p0[:] = state[2]
        try:
            f_end, tension = self._end_loads(state[0], state[1], acc)
        finally:
            L.seabed.p0[:] = saved
        self._loads = (state[0], f_end, tension.copy())
        return np.sqrt((f_end[1::2] ** 2).sum(axis=1))

    def _check_accuracy(self, run, t: float, n: int, coarse, T_coarse):
        """Step doubling on this tick: the coarse result against the same tick at half the step.

        ``run(k)`` runs the tick (or window, ending at ``t``) again from its start in ``k``
        steps and returns its result and fairlead tensions; ``coarse`` and ``T_coarse`` are
        those of ``n`` steps. Returns the result kept and its tensions.

        The difference of the fairlead tensions, times 2^p / (2^p - 1) for a scheme of order p,
        estimates the coarse result's error (Richardson); relative to each line's tension (at
        least its static tension) it is the tick's error estimate. Beyond ``solver.tolerance``
        the step is halved and the tick redone, down to MAX_LEVEL halvings; well below it (the
        coarser step would pass too) the step is doubled back for the next tick. The finer result
        is the one kept, except with a fixed ``solver.dt``, which is only checked (and counted in
        ``accuracy_exceeded`` when the estimate is above the tolerance).
        """
        self.accuracy_checks += 1
        self._next_check = math.floor(t / self.CHECK_INTERVAL + 1e-6) + 1
        self._check_now = False
        p = self.integrator.order
        gain = 2.0 ** p / (2.0 ** p - 1.0)
        while True:
            fine, T_fine = run(2 * n)
            scale = np.maximum(self._t_scale, T_fine)
            err = float(np.max(np.abs(T_coarse - T_fine) / scale)) * gain
            if self.fixed_dt:
                self.error_estimate = err
                if err > self.tolerance:
                    self.accuracy_exceeded += 1
                return coarse, T_coarse
            if err > self.tolerance and self.level < self.MAX_LEVEL:
                self.level += 1
                coarse, T_coarse, n = fine, T_fine, 2 * n
                continue
            self.error_estimate = err / 2.0 ** p          # of the finer result, kept
            if err > self.tolerance:
                self.accuracy_exceeded += 1
            elif self.level > 0 and err * 2.0 ** p < 0.5 * self.tolerance:
                self.level -= 1
            return fine, T_fine

    def _history(self, integrator: integrators.Integrator) -> integrators.Integrator:
        """An integrator as it is at the start of a window (its history), kept for a re-run."""
        if isinstance(integrator, integrators.CentralDifference) and self.compiled:
            return integrator          # the compiled path copies its history, leaves it as is
        return copy.deepcopy(integrator)

    def _fresh(self, start) -> integrators.Integrator:
        """An integrator for the check's run, with the history that is valid at its start."""
        if isinstance(start[3], integrators.CentralDifference) and self.compiled:
            return start[3]
        return copy.deepcopy(start[3])      # (ABM restarts itself on the new step size)

    # ------------------------------------------------------------------ failures
    def _check_failures(self, out: Outputs, arm: np.ndarray) -> Outputs:
        """Release the lines of every failure that is due (time or tension threshold)."""
        due = []
        for f in self.failures:
            js = [self.names.index(x) for x in f.lines]
            ends = [(j, 0 if self.cfg.lines[j].end_a == f.point else 1) for j in js]
            ten = [out.anchor_tension[j] if e == 0 else out.fairlead_tension[j] for j, e in ends]
            by_time = f.time is not None and self.t >= f.time - 1e-12
            by_ten = f.tension is not None and max(ten) > f.tension
            if by_time or by_ten:
                due.append((f, ends, ten, "time" if by_time else "tension"))
        if not due:
            return out
        events = []
        for f, ends, ten, why in due:
            self.failures.remove(f)
            before = self.lines.moving.copy()
            self.lines.release(ends)
            keep = np.isin(before, self.lines.moving)
            self._fl, self._flv = self._fl[keep], self._flv[keep]
            self._acc, arm = self._acc[keep], arm[keep]
            for j, e in ends:
                self.released[j, e] = True
            self.integrator.reset()
            what = ", ".join(f"{self.names[j]} end {'AB'[e]}" for j, e in ends)
            cause = (f"at t = {f.time:g} s" if why == "time" else
                     f"tension {max(ten):.6g} N above {f.tension:.6g} N")
            msg = (f"failure {f.name!r}: {what} released from point {f.point!r} at "
                   f"t = {self.t:.6g} s ({cause})")
            self.failed.append((self.t, msg))
            events.append(msg)
        self._map_nodes()
        out = self._outputs(arm)
        out.events = tuple(events)
        return out

    # ------------------------------------------------------------------ outputs
    def _outputs(self, arm: np.ndarray) -> Outputs:
        L = self.lines
        if self.mode == "quasi-static":
            return self._quasi_static_outputs(arm)
        if self.kin is not None:
            L.fluid_at(self.t - self._t_init, self.kin)
        if self._loads is not None and self._loads[0] is self.r:
            f_end, tension = self._loads[1], self._loads[2]     # (the tick's last check)
        else:
            f_end, tension = self._end_loads(self.r, self.v, self._acc)
        self._loads = None
        nl, nb = L.n_lines, len(self.body_names)
        wrench, f_fair, f_anchor = np.empty((nb, 6)), np.empty((nl, 3)), np.empty((nl, 3))
        fair_t, anch_t = np.empty(nl), np.empty(nl)
        kernel.assemble_ends(f_end, arm, self._end_row, self._end_body,
                             self._rest, self._w_first,
                             wrench, f_fair, f_anchor, fair_t, anch_t)
        return self._finish(Outputs(
            t=self.t, fairlead_tension=fair_t, anchor_tension=anch_t, fairlead_force=f_fair,
            anchor_force=f_anchor, force=wrench[0, :3].copy(), moment=wrench[0, 3:].copy(),
            nodes=self.r.copy(), segment_tension=tension.copy(), body_force=wrench[:, :3],
            body_moment=wrench[:, 3:], wave_elevation=self.wave_elevation(self._pose)))

    def _end_loads(self, r: np.ndarray, v: np.ndarray, acc_moving: np.ndarray):
        """Force of every line end on its attachment (rows 2j: end A, 2j + 1: end B) and the
        segment tensions, for the state (r, v) with the moving nodes accelerating at
        ``acc_moving``."""
        L = self.lines
        P = L.kernel_args()
        f_end = np.empty((2 * L.n_lines, 3))
        kernel.end_loads(r, v, P, L.group_args(), L.end_nodes, self._end_row,
                         np.ascontiguousarray(acc_moving), self.released.ravel(), L._acc, f_end)
        return f_end, P[23]

    def _finish(self, out: Outputs) -> Outputs:
        """Free-point positions, released ends and the anchor design check (end A)."""
        L = self.lines
        out.point_positions = self._points(self.r)
        out.released = self.released.copy()
        n = L.n_lines
        out.anchor_line_tension, out.fairlead_line_tension = np.empty(n), np.empty(n)
        out.anchor_uplift_angle, out.anchor_vertical_force = np.empty(n), np.empty(n)
        out.anchor_uplift = np.empty(n, dtype=bool)
        kernel.line_ends(np.ascontiguousarray(out.segment_tension), out.nodes, L.first,
                         L.first_seg, self._last_seg, out.released, self.anchor_on_seabed,
                         ANCHOR_UPLIFT_TOLERANCE, out.anchor_line_tension,
                         out.fairlead_line_tension, out.anchor_uplift_angle,
                         out.anchor_vertical_force, out.anchor_uplift)
        return out

    def _points(self, r: np.ndarray) -> np.ndarray:
        """Positions of the free points (NaN: a point no line holds any more)."""
        pr = self._point_rows
        return (np.where(pr[:, None] >= 0, r[np.maximum(pr, 0)], np.nan) if len(pr)
                else np.zeros((0, 3)))

    def _quasi_static_outputs(self, arm: np.ndarray) -> Outputs:
        L = self.lines
        f_fair = np.zeros((L.n_lines, 3))
        f_anchor = np.zeros_like(f_fair)
        nodes = np.zeros((L.n_nodes, 3))
        tension = np.zeros(len(L.l0))
        for j in range(L.n_lines):
            res, pts, tension[L.seg_line == j] = self._static_line(j, self._fl[j])
            dxy = self._fl[j][:2] - self.anchors[j][:2]
            XF = float(np.hypot(*dxy))
            e = np.append(dxy / XF if XF > 1e-12 else np.zeros(2), 0.0)
            f_fair[j] = -res.HF * e - np.array([0.0, 0.0, res.VF])
            f_anchor[j] = res.HA * e + np.array([0.0, 0.0, res.VA])
            nodes[L.first[j]:L.last[j] + 1] = pts
        self.r = nodes
        return self._pack(f_fair, f_anchor, arm, nodes, tension)

    def _pack(self, f_fair, f_anchor, arm, nodes, tension) -> Outputs:
        force, moment = f_fair.sum(axis=0), cross(arm, f_fair).sum(axis=0)
        return self._finish(Outputs(t=self.t,
                                    fairlead_tension=np.linalg.norm(f_fair, axis=1),
                                    anchor_tension=np.linalg.norm(f_anchor, axis=1),
                                    fairlead_force=f_fair, anchor_force=f_anchor,
                                    force=force, moment=moment, nodes=nodes,
                                    segment_tension=tension, body_force=force[None],
                                    body_moment=moment[None],
                                    wave_elevation=self.wave_elevation(self._pose)))

    def line_nodes(self, j: int) -> slice:
        return slice(int(self.lines.first[j]), int(self.lines.last[j]) + 1)
