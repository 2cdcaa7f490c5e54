"""Lines with MoorDyn v2 rods and free bodies (issue 23 items 1-3): one state, one scheme.

:class:`RigidLineSystem` runs a MoorDyn file that has lines and rods or free/fixed bodies
(``simulate FILE.dat``): the lines of a :class:`~.system.MooringSystem` (the file's lines, with
each line end on a rod end or on a point of a free or fixed body read as a fixed point there,
:mod:`.moordyn_attach`) and the objects of a :class:`~.rigid.RigidSystem`, their state rows
after the line nodes' in one pair of arrays (r, v) that the compiled RK4 scheme
(:func:`.kernel.advance_rk4`, MoorDyn's default) advances through one force evaluation
(:func:`.kernel.forces._accel`): the line end nodes on an object move with it
(:func:`.kernel.rigid.rigid_kinematics`: MoorDyn's kinematic constraint of a line end on a
rod end or a body point) and their net force (segment tension, the node's own wet weight and
fluid loads) with its moment and their mass blocks go into the object's (MoorDyn's
``Line::getEndStuff`` added by ``Rod::getNetForceAndMass`` and ``Body::doRHS``;
:func:`.kernel.rigid.rigid_accel`).

Start (MoorDyn's, issue 23 item 3): the free rods and bodies at rest at their input pose; the
lines and free points around them from the file's start-up (:mod:`.start_up`: the static
equilibrium's Newton solve, MoorDyn's relaxations or its unrelaxed start) with the objects
held there as the fixed ends. Failures (FAILURE rows, also at rod ends ``R<n>A``) release the
line end from its object as a point failure does (:meth:`.outputs.OutputAssembler.check_failures`).

Coupled points, bodies and rods of such a file are held at their input poses here (a coupled
body that rods attach to is a rigid object, its wrench :meth:`RigidLineSystem.coupled_wrench`);
:class:`~.rigid_lines_driven.DrivenRigidLineSystem` moves them by their inputs (the node,
``simulate --motion``). Waves and a current profile (``model.sea``, the file's
WaveKin/Currents) act on the line nodes and the rod nodes alike through one set of kinematics
windows
(:class:`~.rod_fluid.LineRodKinematics`: the lines' rule at the line nodes, the rods' at the rod
nodes): the lines' fluid arrays are sized line nodes plus rod nodes, the rods' ``node_Uf``,
``node_Af``, ``node_eta`` views of their tail, so the scheme's fill
(:func:`.kernel.forces.fluid_at`, every stage) sets both; the steps end at the windows' edges.
"""
from __future__ import annotations

import logging
import math
from pathlib import Path

import numpy as np

from . import kernel
from .kinematics import Pose, Twist
from .rigid import RigidSystem
from .rod_fluid import LineRodKinematics
from .system import MooringSystem

_NO_KIN = np.zeros((4, 0, 7))
_NONE = np.zeros((0, 3))


def load(path: str | Path, environment: dict | None = None, dt: float | None = None,
         start_up: str | None = None, system=None, driven: bool = False):
    """A :class:`RigidLineSystem` (or the subclass ``system``) of the MoorDyn file ``path``
    (lines with rods or free bodies); ``environment``, ``dt`` and the start-up method
    ``start_up`` as the command line or the node gives them; ``driven``: the coupled objects
    take a motion input (no warning that they are held)."""
    cfg, model, attachments = read(path, environment, dt, start_up, driven)
    return (system or RigidLineSystem)(cfg, model, attachments, dt=cfg.solver.dt or None)


def read(path: str | Path, environment: dict | None = None, dt: float | None = None,
         start_up: str | None = None, driven: bool = False):
    """(the lines' config, the rods and bodies, the attachments) of :func:`load`."""
    from .config import from_dict
    from .moordyn_file import parse
    from .rigid import load_model

    path = Path(path)
    model = load_model(path)
    parsed = parse(path.read_text(), path.name, environment=environment, folder=path.parent,
                   rigid=True)
    cfg = from_dict(parsed.config, source=path.name)
    if any(ln.type.EA_d for ln in cfg.lines):
        from .moordyn_text import MoorDynFileError
        raise MoorDynFileError(f"{path.name}: viscoelastic lines (EA as EAs|EAd) with rods or "
                               "bodies are not supported yet (lines alone take them)")
    if start_up:
        cfg = cfg.with_start_up(method=start_up)
    free = [o.name for o in (*model.rods, *model.bodies) if o.kind in ("free", "pinned")]
    if free and cfg.start_up.method != "unrelaxed":
        logging.getLogger("mooring_ros.config").warning(
            f"{path.name}: the lines' start ({cfg.start_up.method}) holds {', '.join(free)} "
            "at the input poses, where they start at rest (MoorDyn-C 2.7.2's initial-condition "
            "stage moves free rods and bodies with the lines; with TmaxIC 0 both start alike)")
    held = [p.name for p in cfg.points if p.kind in ("coupled", "body")] + [
        o.name for o in (*model.rods, *model.bodies) if o.kind.startswith("coupled")]
    if held and not driven:
        logging.getLogger("mooring_ros.config").warning(
            f"{path.name}: {', '.join(held)}: coupled, held at the input poses (no motion "
            "input: simulate --motion moves them)")
    if dt:
        cfg = cfg.overridden(dt=dt)
    return cfg, model, parsed.attachments


class RigidLineSystem:
    """The lines of ``cfg`` with the rods and bodies of ``model`` (a
    :class:`~.rigid_model.RigidModel`), their shared points given by ``attachments`` (point
    name -> :class:`~.moordyn_attach.Attachment`), stepped in time from t = 0."""

    def __init__(self, cfg, model, attachments: dict, dt: float | None = None):
        self.system = MooringSystem(cfg)
        self.rs = RigidSystem(model, dt=dt or None)
        self.attachments = dict(attachments)
        s = self.system
        self.dt = min(float(dt or s.dt), s.dt_limit)
        pose = Pose.from_euler(*cfg.bodies[0].initial_pose) if cfg.bodies else Pose()
        self._fl, _, self._arm = s._moving(pose, Twist(), None, None)
        s.initialize(0.0, pose)
        st = s.stepper
        self.n = s.lines.n_nodes
        self.r = np.vstack([st.r, self.rs.r])
        self.v = np.vstack([st.v, self.rs.v])
        self.acc = np.zeros_like(self.r)
        self.t = 0.0
        self.kin = None
        self._link()
        self._start_sea(0.0)

    def _start_sea(self, t_zero: float) -> None:
        """The kinematics windows from the state (the lines' time 0; the sea's time is the
        lines' less ``t_zero``), None in still water or a uniform current."""
        self.kin = None
        sea = self.rs.model.sea
        if sea is None:
            return
        self.kin = k = LineRodKinematics(sea, self.n, len(self.rs.arrays["node_r"]),
                                         self.rs.model.kinematics_dt, t_zero)
        k.start(0.0, self._nodes()[0])
        kernel.forces.fluid_at(0.0, k.coef, k.t0, 1e-300, *self._fluid)
        self._views()

    def _nodes(self) -> tuple[np.ndarray, np.ndarray]:
        """The line nodes' and the rod nodes' positions and velocities (the windows' rows)."""
        A = self.rs.arrays
        return (np.vstack([self.r[:self.n], A["node_r"]]),
                np.vstack([self.v[:self.n], A["node_v"]]))

    # ------------------------------------------------------------------ the shared arrays
    def _link(self) -> None:
        """The kernel's data of the lines with the objects (rows after the line nodes'), the
        line ends on the objects (those not released), the nodes held still; the views of the
        stepper and the rigid system into the shared state."""
        s, rs, n = self.system, self.rs, self.n
        L = s.lines
        rods = [x.name for x in rs.model.rods]
        bodies = [x.name for x in rs.model.bodies]
        node, kind, obj, local = [], [], [], []
        for e, p in enumerate(L.end_point):
            a = self.attachments.get(p)
            nd = int(L.end_nodes[e])
            if a is None or L.free[nd]:
                continue
            node.append(nd)
            kind.append(a.kind)
            obj.append(bodies.index(a.obj) if a.kind == 2 else rods.index(a.obj))
            local.append(a.local)
        A = dict(rs.arrays)
        A["rod_row"] = rs.rod_row + n
        A["body_row"] = rs.body_row + n
        A["att_node"] = np.array(node, dtype=np.int64)
        A["att_kind"] = np.array(kind, dtype=np.int64)
        A["att_obj"] = np.array(obj, dtype=np.int64)
        A["att_local"] = np.array(local, dtype=float).reshape(-1, 3)
        A["att_F"] = np.zeros((len(node), 3))
        self.att_node = A["att_node"]
        self._fluid = fluid = None
        if rs.model.sea is not None:
            # one set of fluid arrays, the line nodes' rows first, the rod nodes' after them
            fluid = [np.concatenate([a, A[k]]) for a, k in ((L.fluid_U, "node_Uf"),
                                                            (L.fluid_A, "node_Af"),
                                                            (L.fluid_eta, "node_eta"))]
            for a, k in zip(fluid, ("node_Uf", "node_Af", "node_eta")):
                A[k] = rs.arrays[k] = a[n:]
            self._fluid = fluid
        rigid = kernel.new_rigid_arrays(*(A[f] for f in kernel.rigid.RIGID_FIELDS))
        self.rigid, self.rigid_arrays = rigid, A        # (the kernel's, and by name)
        # the lines' own arrays (shared) with the objects; the LineSet keeps its own (None):
        # its end loads and net forces are the lines' alone
        L.rigid, L._kargs = rigid, None
        if fluid is not None:
            L.fluid_U, L.fluid_A, L.fluid_eta = fluid
        try:
            self.data = L.kernel_args()
        finally:
            L.rigid, L._kargs = None, None
            if fluid is not None:
                L.fluid_U, L.fluid_A, L.fluid_eta = (a[:n] for a in fluid)
        held = ~np.isin(L.fixed, self.att_node)
        self.anch = np.concatenate([L.fixed[held], L.moving]).astype(np.int64)
        self.anch_pos = np.ascontiguousarray(np.vstack([L.fixed_pos[held],
                                                        np.asarray(self._fl).reshape(-1, 3)]))
        self._views()

    def _views(self) -> None:
        st, rs, n = self.system.stepper, self.rs, self.n
        self.acc[:] = 0.0
        kernel.forces._accel(self.r, self.v, self.data, self.acc)
        st.r, st.v, st.t = self.r[:n], self.v[:n], self.t
        st.acc = np.zeros((len(self.system.lines.moving), 3))
        if self.kin is not None:
            st.kin = self.kin.lines()
        rs.r, rs.v, rs.acc, rs.t = self.r[n:], self.v[n:], self.acc[n:], self.t

    # ------------------------------------------------------------------ stepping
    def advance(self, duration: float):
        """Advance by ``duration`` s in RK4 steps of at most dt; the outputs of the lines at the
        end (:class:`~.outputs.Outputs`), after the failures that are due."""
        m = max(1, int(math.ceil(duration / self.dt - 1e-9)))
        i0 = np.zeros(0, dtype=np.int64)
        self._rk4(m, self.t, duration, (_NONE, _NONE, _NONE, _NONE, self.t, 1.0), i0,
                  self.anch, self.anch_pos)
        self.t += duration
        self._views()
        return self.outputs()

    def _rk4(self, m: int, t0: float, duration: float, path, fair, anch, anch_pos) -> None:
        """m RK4 steps from t0 over ``duration`` (the lines' time) with the moving nodes ``fair`` on
        ``path`` (c0, c1, c2, c3, t0, h); with waves, in pieces that end at the kinematics
        windows' edges (steps of at most duration / m), the fluid interpolated at every
        stage."""
        kin = self.kin
        if kin is None:
            kernel.advance_rk4(m, duration / m, t0, self.r, self.v, *path, fair, anch, anch_pos,
                               self.data, False, _NO_KIN, 0.0, 1.0)
            return
        h, t1 = duration / m, t0 + duration
        tk, tol = t0, 1e-6 * h
        while tk < t1 - tol:
            if tk >= kin.t1 - tol:
                kin.advance(*self._nodes())
            tb = t1 if kin.t1 >= t1 - tol else kin.t1
            k = max(1, int(math.ceil((tb - tk) / h - 1e-6)))
            kernel.advance_rk4(k, (tb - tk) / k, tk, self.r, self.v, *path, fair, anch,
                               anch_pos, self.data, True, kin.coef, kin.t0,
                               max(kin.t1 - kin.t0, 1e-300))
            tk = tb
            # the rod nodes at tb (rigid kinematics) for the next window's sample
            kernel.forces._accel(self.r, self.v, self.data, self.acc)
        kin.forget()

    def coupled_wrench(self, out):
        """``out`` with the wrench of each coupled body that carries rods (a rigid object
        here, its lines' ends on it) the load of what it carries on its driver
        (:meth:`~.rigid.RigidSystem.body_force`, MoorDyn-C 2.7.2's ``Step`` return of a
        coupled body: its rods' and lines' loads less their inertial reaction)."""
        names = list(self.system.body_names)
        for i, b in enumerate(self.rs.model.bodies):
            if b.kind != "coupled" or b.name not in names or out.body_force is None:
                continue
            j = names.index(b.name)
            F6 = self.rs.body_force(i)
            out.body_force, out.body_moment = out.body_force.copy(), out.body_moment.copy()
            out.body_force[j], out.body_moment[j] = F6[:3], F6[3:]
            if j == 0:
                out.force, out.moment = F6[:3].copy(), F6[3:].copy()
        return out

    def outputs(self):
        """The lines' outputs at the state (failures that are due happen first)."""
        s = self.system
        st = s.stepper
        out = self.coupled_wrench(s.out.outputs(st, self._arm))
        if s.out.failures:
            moving, failed = s.lines.moving.copy(), len(s.out.failed)
            st.fl, st.flv = self._fl, np.zeros_like(self._fl)
            out = s.out.check_failures(st, out, self._arm)
            if len(s.out.failed) > failed:          # released ends: free nodes now
                self._fl, self._arm = st.fl, self._arm[np.isin(moving, s.lines.moving)]
                self._link()
        return out

    # ------------------------------------------------------------------ the read API
    def free_bodies(self) -> tuple[str, ...]:
        return self.rs.free_bodies()

    def free_body_state(self, name: str) -> tuple[Pose, Twist]:
        return self.rs.free_body_state(name)

    def rods(self) -> tuple[str, ...]:
        return self.rs.rods()

    def rod_nodes(self, name: str) -> np.ndarray:
        return self.rs.rod_nodes(name)

    def cylinders(self):
        return self.rs.cylinders()

    def channel(self, name: str) -> float:
        """A ``ROD<n>...`` or ``BODY<n>...`` channel of the rods and free bodies."""
        return self.rs.channel(name)
