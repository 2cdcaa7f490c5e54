"""Lines with rods and free bodies driven by platform motion: the system ``mooring_node`` and
``mooring_ros replay`` run for a MoorDyn file with lines and rods or free bodies (issue 23
item 4).

:class:`DrivenRigidLineSystem` is a :class:`~.rigid_lines.RigidLineSystem` (one state of the
line nodes and the objects, the compiled RK4 scheme :func:`.kernel.advance_rk4`) with the
interface the session uses of :class:`~.system.MooringSystem`: ``initialize(t, pose, twist,
bodies=, coupled=)`` (the file's start: the objects at rest at their input poses, the lines
from the file's start-up around them, with the coupled bodies' points and the coupled points
at their inputs), ``step(t, pose, twist, substeps=, bodies=, coupled=)`` (the lines and the
free rods and bodies together, the coupled bodies' points and the coupled points on the cubic
Hermite path through the two inputs' positions and velocities, as MooringSystem's compiled
schemes: :func:`.kernel.schemes._boundary` with the path's coefficients c0..c3), ``reset``,
``started``, ``time``, ``dt``, the lines' ``names``, ``body_names``, ``topology``, ``sea`` and
``body_state``, and the read API of the rods and free bodies. The coupled rods and the coupled
bodies that carry rods (:mod:`.rigid_coupled`) follow their inputs on the same path: a body's
its body input, a coupled rod's ``rods=`` (MoorDyn's coordinates, ``simulate --motion``) or,
in the node, an input of its own among ``bodies`` (its name after the bodies' in
``body_names``: end A's pose, the rotation of its input axis), its wrench (its load on its
driver about end A) a row after the bodies' in the outputs' ``body_force``/``body_moment``.
``simulate --motion`` of such a file steps it to each output time.

What it lacks against MooringSystem: the step is fixed (RK4 at the file's dtM, or the ``dt``
given; no step control: the accuracy check (``solver.tolerance``) is not run, ``tolerance``
reads 0), no other integrator, no quasi-static mode, no automatic step (dt 0), no snapshot or
restore, no one-call compiled tick or step blocks. :func:`build` refuses these options naming
them.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .kinematics import Hermite, Pose, Twist
from .moordyn_file import looks_like_moordyn
from . import kernel
from .rigid_coupled import CoupledRows, carried
from .rigid_lines import RigidLineSystem
from .schema import ConfigError
from .stepping import SolverDiverged

#: what the node's options may not ask of a file with lines and rods or free bodies
_WHAT = "lines with rods or free bodies (a MoorDyn file; core.rigid_lines_driven)"


def rigid_lines_file(spec) -> Path | None:
    """The path of ``spec`` (a path or a shipped config's name) when it is a MoorDyn file with
    lines and rods or free bodies (None else, also when it cannot be read: the usual loader
    then says what is wrong with it)."""
    from .config import config_path
    from .moordyn_file import parse
    try:
        p = config_path(spec)
        text = p.read_text()
        if not looks_like_moordyn(text):
            return None
        heads = [ln for ln in text.upper().splitlines() if ln.strip().startswith("---")]
        if not any(k in ln for ln in heads for k in ("ROD TYPE", "RODS", "BODIES")):
            return None
        parsed = parse(text, p.name, folder=p.parent, rigid=True)
    except Exception:              # (the usual path names what is wrong with it)
        return None
    return p if parsed.rigid is not None else None


def build(path, mode: str | None = None, integrator: str | None = None,
          dt: float | None = None, start_up: str | None = None) -> "DrivenRigidLineSystem":
    """The system of the MoorDyn file ``path`` (lines with rods or free bodies) with the node's
    solver options (None or '': the file's); what it cannot do is refused naming the option."""
    from . import rigid_lines
    if mode and mode != "dynamic":
        raise ConfigError(f"mode: {mode!r} is not supported for {_WHAT}: dynamic only")
    if integrator and integrator != "rk4":
        raise ConfigError(f"integrator: {integrator!r} is not supported for {_WHAT}: rk4 only "
                          "(MoorDyn's default scheme)")
    if dt is not None and not dt > 0.0:
        raise ConfigError(f"dt: {dt!r} (automatic) is not supported for {_WHAT}: give a step "
                          "> 0 s or leave it unset (the file's dtM)")
    system = rigid_lines.load(path, dt=dt or None, start_up=start_up or None,
                              system=DrivenRigidLineSystem, driven=True)
    return system


class DrivenRigidLineSystem(RigidLineSystem):
    """:class:`~.rigid_lines.RigidLineSystem` stepped to input times (see the module doc)."""

    def __init__(self, cfg, model, attachments: dict, dt: float | None = None):
        super().__init__(cfg, model, attachments, dt=dt)
        n = self.n
        self._objects0 = (self.r[n:].copy(), self.v[n:].copy())   # the objects' start
        self._flv = np.zeros_like(np.asarray(self._fl).reshape(-1, 3))
        self._started = False
        self.t_init = 0.0
        self.steps = 0
        self.cfg = cfg
        self.coupled = CoupledRows(self.rs)    # coupled rods, coupled bodies carrying rods
        self._driven0 = (self.coupled.x.copy(), self.coupled.v.copy())
        self._rod_poses: dict = {}      # the Coupled rods' last pose inputs (the node's)
        self.system.reset()         # the sea's time zero: the first initialize's time

    # ------------------------------------------------------------------ MooringSystem's API
    names = property(lambda self: self.system.names, doc="The lines' names.")
    body_names = property(lambda self: self.system.body_names + list(self.coupled.names()),
                          doc="The coupled bodies, then the coupled rods (each one's input: "
                              "a pose of its end A and its rotation, as a body's).")
    body_fairleads = property(lambda self: self.system.body_fairleads,
                              doc="The lines' end B points (body frame).")
    topology = property(lambda self: self.system.topology, doc="The lines' topology.")
    sea = property(lambda self: self.system.sea, doc="The lines' sea (waves, current).")
    tolerance = 0.0                 # no accuracy control (fixed step)
    error_estimate = 0.0
    accuracy_exceeded = 0

    @property
    def started(self) -> bool:
        """Whether there is a state (False after construction or :meth:`reset`)."""
        return self._started

    @property
    def time(self) -> float | None:
        """The time of the state, s (None before the first step)."""
        return self.t if self._started else None

    def body_state(self, name: str) -> tuple[Pose, Twist]:
        """A coupled body's pose and twist; of a coupled rod, end A's with the rotation of its
        input axis onto its axis (its last input's of a Coupled rod)."""
        if name not in self.coupled.names():
            return self.system.body_state(name)
        if name in self._rod_poses:
            return self._rod_poses[name]
        i = [r.name for r in self.rs.model.rods].index(name)
        k = int(self.rs.rod_row[i])
        q0, q = self.coupled.q0[i], self.rs.r[k + 1]
        axis, c = np.cross(q0, q), float(q0 @ q)
        quat = np.array([*axis, 1.0 + c]) if c > -1.0 + 1e-12 else np.array([1.0, 0, 0, 0])
        return (Pose(self.rs.r[k].copy(), quat / np.linalg.norm(quat)),
                Twist(self.rs.v[k].copy(), self.rs.arrays["rod_w"][i].copy()))

    def _split(self, bodies: dict | None, rods: dict | None):
        """(the bodies' inputs, the coupled rods' inputs) of ``bodies`` (the node's: rods by
        name among the bodies) and ``rods``."""
        names = self.coupled.names()
        if not bodies or not any(n in names for n in bodies):
            return bodies, rods
        rods = dict(rods or {})
        rods.update({n: v for n, v in bodies.items() if n in names})
        for n in names:
            if n in bodies and self.rs.model.rods[
                    [r.name for r in self.rs.model.rods].index(n)].kind == "coupled":
                self._rod_poses[n] = bodies[n]
        return {n: v for n, v in bodies.items() if n not in names} or None, rods

    def set_start_reporter(self, callback) -> None:
        self.system.set_start_reporter(callback)

    def reset(self) -> None:
        """Back to "not started" (the next step is the start at its pose, the sea's time zero
        as MooringSystem's); steps from zero."""
        self._started = False
        self.steps = 0
        self.system.reset()

    def initialize(self, t: float, pose: Pose, twist: Twist | None = None,
                   bodies: dict | None = None, coupled=None, rods: dict | None = None):
        """The file's start at time ``t``: the rods and free bodies at rest at their input
        poses, the lines from the file's start-up with the coupled bodies at ``pose`` (and
        ``bodies``) and the coupled points at ``coupled``; the coupled rods at ``rods`` (name
        -> (coordinates, rates), :meth:`.rigid_coupled.CoupledRows.target`; those not given
        at their input poses), the coupled bodies carrying rods at their body inputs, the
        lines' ends they carry where these put them; its outputs."""
        s = self.system
        self._rod_poses = {}
        bodies, rods = self._split(bodies, rods)
        if self.coupled:
            self._carried_ends(pose, twist, bodies, coupled, rods)
        s.initialize(t, pose, twist, bodies=bodies, coupled=coupled)
        st = s.stepper
        arm = s._moving(pose, twist, bodies, coupled)[2]
        self._fl, self._flv, self._arm = st.fl, st.flv, arm
        self.r = np.vstack([st.r, self._objects0[0]])
        self.v = np.vstack([st.v, self._objects0[1]])
        if self.coupled:
            c = self.coupled
            c.x, c.v = (a.copy() for a in self._driven0)
            c.w[:], c.rod_w[:] = 0.0, 0.0
            c.accept(c.target(s._poses, rods), None)
            self.rs.body_a6[:], self.rs.rod_a6[:] = 0.0, 0.0
            self.rs.arrays["rod_aA"][:] = 0.0
            self.r[self.n + c.rows], self.v[self.n + c.rows] = c.x, c.v
        self.acc = np.zeros_like(self.r)
        self.t = self.t_init = float(t)
        self._started = True
        self.kin = None
        self._link()
        self._start_sea(st.sea_t0 - self.t_init)
        return self._outputs(np.zeros_like(self._flv), pose)

    def step(self, t: float, pose: Pose, twist: Twist | None = None,
             substeps: int | None = None, bodies: dict | None = None, coupled=None,
             rods: dict | None = None):
        """Advance to ``t``: RK4 steps of at most dt (or ``substeps`` steps when that is more)
        with the coupled bodies' points, the coupled points and the coupled rods (``rods``,
        as :meth:`initialize`) and bodies carrying rods on the cubic Hermite path from the
        last input's positions and velocities to these; failures due happen at the end."""
        if not self._started:
            return self.initialize(t, pose, twist, bodies, coupled, rods)
        t = float(t)
        if not math.isfinite(t) or t <= self.t:
            raise ValueError(f"t: {t!r} does not advance past the previous time {self.t!r}")
        bodies, rods = self._split(bodies, rods)
        fl, vel, arm = self.system._moving(pose, twist, bodies, coupled)
        t0, t1 = self.t - self.t_init, t - self.t_init
        p0 = np.asarray(self._fl, dtype=float).reshape(-1, 3)
        v0 = np.asarray(self._flv, dtype=float).reshape(-1, 3)
        p1, v1, fair, driven = fl, vel, self._fair, None
        if self.coupled:                # the driven objects' rows after the moving nodes'
            c = self.coupled
            driven = c.target(self.system._poses, rods)
            p0, v0 = np.vstack([p0, c.x]), np.vstack([v0, c.v])
            p1, v1 = np.vstack([np.reshape(fl, (-1, 3)), driven[0]]), np.vstack(
                [np.reshape(vel, (-1, 3)), driven[1]])
            fair = np.concatenate([fair, self.n + c.rows])
            a6 = (self.rs.body_a6.copy(), self.rs.rod_a6.copy(),
                  self.rs.arrays["rod_aA"].copy(), c.x, c.v, c.w, c.rod_w)
            c.accept(driven, t1 - t0)
        path = Hermite(t0, p0, v0, t1, p1, v1)
        m = max(1, int(math.ceil((t1 - t0) / self.dt - 1e-9)), substeps or 0)
        r0, v0 = self.r.copy(), self.v.copy()
        k0 = self.kin.state() if self.kin is not None else None
        self._rk4(m, t0, t1 - t0, (path.c0, path.c1, path.c2, path.c3, path.t0, path.h),
                  fair, self.anch_fixed, self.anch_fixed_pos)
        if not math.isfinite(float(self.r.sum()) + float(self.v.sum())):
            self.r[:], self.v[:] = r0, v0
            if driven is not None:              # the driven objects' last input as before
                self.rs.body_a6[:], self.rs.rod_a6[:], self.rs.arrays["rod_aA"][:] = a6[:3]
                c.x, c.v, c.w, c.rod_w = a6[3:]
            if k0 is not None:                  # the kinematics windows as at the start
                self.kin.restore(k0)
                self.kin.forget()
            self._views()
            raise SolverDiverged(f"solver: non-finite state between t={self.t:.6g} s and "
                                 f"t={t:.6g} s; rolled back to t={self.t:.6g} s")
        self.steps += m
        self.t, self._fl, self._flv, self._arm = t, fl, vel, arm
        self._views()
        return self._outputs(path.end_acceleration()[:len(self._fair)], pose)

    # ------------------------------------------------------------------ the shared arrays
    def _link(self) -> None:
        """As RigidLineSystem's, with the moving nodes (coupled bodies' points, coupled points)
        on the Hermite path, the held fixed nodes apart."""
        super()._link()
        L = self.system.lines
        k = len(self.anch) - len(L.moving)
        self._fair = np.ascontiguousarray(L.moving, dtype=np.int64)
        self.anch_fixed = np.ascontiguousarray(self.anch[:k])
        self.anch_fixed_pos = np.ascontiguousarray(self.anch_pos[:k])

    def _carried_ends(self, pose, twist, bodies, coupled, rods) -> None:
        """The fixed points of the line ends that the coupled objects carry (the lines'
        start-up's ends) where the first inputs put those objects, as MoorDyn's ``Init`` starts
        its lines from the coupled objects' first positions."""
        s, c, n = self.system, self.coupled, self.n
        s._moving(pose, twist, bodies, coupled)             # (the bodies' poses)
        c.x, c.v = (a.copy() for a in self._driven0)
        r = self.r.copy()
        r[n:] = self._objects0[0]
        r[n + c.rows] = c.target(s._poses, rods)[0]
        kernel.rigid.rigid_kinematics(r, np.zeros_like(r), self.rigid)
        A = self.rigid_arrays
        nodes = carried(self.rs.model, A["att_node"], A["att_kind"], A["att_obj"])
        L = s.lines
        at = np.isin(L.fixed, nodes)
        L.fixed_pos[at] = r[L.fixed[at]]

    def _rod_wrench(self, out):
        """``out`` with a row per coupled rod after the bodies' in ``body_force`` and
        ``body_moment`` (:attr:`body_names`' order): its load on its driver, about end A
        (:meth:`~.rigid.RigidSystem.rod_force`, MoorDyn-C 2.7.2's ``Step`` return)."""
        if not self.coupled.rods or out.body_force is None:
            return out
        F6 = np.array([self.rs.rod_force(i) for i, _, _ in self.coupled.rods]).reshape(-1, 6)
        out.body_force = np.vstack([out.body_force, F6[:, :3]])
        out.body_moment = np.vstack([out.body_moment, F6[:, 3:]])
        return out

    def _outputs(self, acc: np.ndarray, pose: Pose):
        """The lines' outputs with the moving nodes' velocities and accelerations (failures
        that are due first: a released end becomes a free node)."""
        s = self.system
        st = s.stepper
        st.fl, st.flv, st.acc, st.pose = self._fl, self._flv, acc, pose
        out = self._rod_wrench(self.coupled_wrench(s.out.outputs(st, self._arm)))
        if s.out.failures:
            moving, failed = s.lines.moving.copy(), len(s.out.failed)
            out = s.out.check_failures(st, out, self._arm)
            if len(s.out.failed) > failed:          # released ends: free nodes now
                keep = np.isin(moving, s.lines.moving)
                self._fl, self._flv, self._arm = st.fl, st.flv, self._arm[keep]
                self._link()
        return out
