"""The solver's outputs: where the line ends are, the end loads, the :class:`Outputs` of a
state (dynamic and quasi-static) and the line failures that release ends.

:class:`NodeMap` locates the moving nodes and the line ends (built again after a failure);
:class:`OutputAssembler` turns a state of the lines (a :class:`~.stepping.Stepper`'s) into
:class:`Outputs` and releases the lines of the failures that are due.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import kernel
from .kinematics import Pose, cross

ANCHOR_UPLIFT_TOLERANCE = math.radians(0.5)   # anchor uplift flag: end-A force above this


@dataclass
class Outputs:
    """Loads and shape at time ``t``. Vectors are in world axes; forces in N, moments in N m.

    ``fairlead_force[j]`` is the force line j exerts on the platform (its end B), and
    ``anchor_force[j]`` the force it exerts on its anchor (end A): the load on the attachment,
    the end node's lumped weight included, except on an anchor on the seabed, whose half
    segment rests on the seabed (quasi-static: the catenary's HA and VA); ``force`` and
    ``moment`` are the sums on the (first) body, the moment taken about its reference point.
    ``fairlead_line_tension`` and ``anchor_line_tension`` are the axial tensions of the end
    segments, MoorDyn's API ``GetLineFairTen`` (they differ from the end loads by about half a
    segment's weight; MoorDyn's output channels FAIRTEN/ANCHTEN are the end node's net force,
    :meth:`MooringSystem.net_forces`). Released ends (line failure) have all of these zero.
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
    anchor_line_tension: np.ndarray | None = None    # (L,) ... of the end-A segment
    wave_elevation: float = 0.0      # free-surface elevation above the (first) body's origin, m

    def wrench_in_body(self, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
        """Force and moment expressed in platform axes."""
        R = pose.rotation()
        return R.T @ self.force, R.T @ self.moment


class NodeMap:
    """Where the moving nodes and line ends are, built once and again after a line failure
    changes them (:meth:`build`): the nodes each body carries (and their body-frame positions),
    the coupled points' nodes (``motion_map``), each line end's row among the moving nodes (-1:
    none) and its body (-1), the anchors resting on the seabed, each free point's first node
    (-1: none), whether the one-call tick applies, and the kernel's view of the ends
    (``ends``, a :class:`kernel.EndMap`; built again on a copy, it cannot be copied)."""

    def __init__(self, lines, body_names, released, anchor_on_seabed, last_seg,
                 dynamic_still: bool):
        self.lines, self.body_names = lines, list(body_names)
        self.released, self.anchor_on_seabed = released, anchor_on_seabed
        self.last_seg = last_seg                # each line's last segment
        self.dynamic_still = dynamic_still      # dynamic mode without kinematics windows
        self.build()

    def build(self) -> None:
        L = self.lines
        bodies = []
        for b, name in enumerate(self.body_names):
            rows = np.flatnonzero(L.moving_body == b)
            if len(rows):
                local = np.ascontiguousarray(L.moving_local[rows])
                bodies.append((name, None if len(rows) == len(L.moving) else rows, local))
        rows = np.flatnonzero(L.moving_body < 0)
        self.motion_map = (bodies, (rows, -1 - L.moving_body[rows]))
        row = {int(n): i for i, n in enumerate(L.moving)}
        self.end_row = np.array([row.get(int(n), -1) for n in L.end_nodes], dtype=np.int64)
        self.end_body = np.array([L.moving_body[r] if r >= 0 and L.moving_body[r] >= 0 else -1
                                  for r in self.end_row], dtype=np.int64)
        self.rest = self.anchor_on_seabed & ~self.released[:, 0]
        self.w_first = np.ascontiguousarray(L.weight[L.first, 2])
        self.point_rows = np.array([ms[0] if ms else -1 for ms in
                                    L.groups[:len(L.free_points)]], dtype=np.int64)
        # the one-call tick (Stepper.one_call_tick): one body carrying every moving node, no
        # free points, in a sea without kinematics windows (the stepper checks the scheme: it
        # may be swapped later)
        one = (len(bodies) == 1 and bodies[0][1] is None and not len(rows)
               and self.dynamic_still)
        self.one_call = one
        self.ends = self._end_map()

    def _end_map(self):
        L = self.lines
        K = len(L.moving)          # (the kernel's scratch: the path's coefficients, end loads)
        return kernel.new_end_map(
            self.motion_map[0][0][2] if self.one_call else np.zeros((0, 3)), L.moving, L.fixed,
            np.ascontiguousarray(L.fixed_pos), L.end_nodes, self.end_row, self.released.ravel(),
            self.end_body, self.rest, self.w_first, L.first, L.first_seg, self.last_seg,
            self.released, self.anchor_on_seabed, ANCHOR_UPLIFT_TOLERANCE, L.node_acc,
            np.empty((2 * L.n_lines, 3)), np.empty((4, K, 3)), len(self.body_names))

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state.pop("ends", None)
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self.build()


class OutputAssembler:
    """The :class:`Outputs` of a state of the lines and the failures that release their ends.

    ``st`` in the methods is the :class:`~.stepping.Stepper` whose state (``r``, ``v``, ``t``,
    ``acc``, ``pose``, ``fl``, ``kin``) is reported.
    """

    def __init__(self, cfg, lines, nodes: NodeMap, statics, sea, names):
        self.cfg, self.lines, self.nodes, self.statics, self.sea = cfg, lines, nodes, statics, sea
        self.names = list(names)
        self.n_bodies = len(cfg.bodies)
        self.failures = list(cfg.failures)
        self.failed: list[tuple[float, str]] = []
        self.loads = None            # end loads of a tick's end state (see fairlead_tension)

    @property
    def released(self) -> np.ndarray:
        return self.nodes.released

    def outputs(self, st, arm: np.ndarray) -> Outputs:
        L = self.lines
        if st.mode == "quasi-static":
            return self._quasi_static(st, arm)
        if st.kin is not None:
            L.fluid_at(st.t - st.t_init, st.kin)
        if self.loads is not None and self.loads[0] is st.r:
            f_end, tension = self.loads[1], self.loads[2]     # (the tick's last check)
        else:
            f_end, tension = self.end_loads(st.r, st.v, st.acc)
        self.loads = None
        nm = self.nodes
        nl, nb = L.n_lines, self.n_bodies
        wrench, f_fair, f_anchor = np.empty((nb, 6)), np.empty((nl, 3)), np.empty((nl, 3))
        fair_t, anch_t = np.empty(nl), np.empty(nl)
        kernel.assemble_ends(f_end, arm, nm.end_row, nm.end_body, nm.rest, nm.w_first,
                             wrench, f_fair, f_anchor, fair_t, anch_t)
        return self._finish(Outputs(
            t=st.t, fairlead_tension=fair_t, anchor_tension=anch_t, fairlead_force=f_fair,
            anchor_force=f_anchor, force=wrench[0, :3].copy(), moment=wrench[0, 3:].copy(),
            nodes=st.r[:L.n_nodes].copy(), segment_tension=tension.copy(), body_force=wrench[:, :3],
            body_moment=wrench[:, 3:], wave_elevation=self.wave_elevation(st, st.pose)), st.r)

    def of_tick(self, t: float, res) -> Outputs:
        """The outputs of a one-call tick's result (kernel.tick_central_difference's arrays)."""
        (k, r, v, a, p0_new, fl, vel, arm, acc, wrench, f_fair, f_anchor, fair_t, anch_t,
         anch_lt, fair_lt, angle, vertical, uplift, T) = res
        return Outputs(
            t=t, fairlead_tension=fair_t, anchor_tension=anch_t, fairlead_force=f_fair,
            anchor_force=f_anchor, force=wrench[0, :3].copy(), moment=wrench[0, 3:].copy(),
            nodes=r.copy(), segment_tension=T, body_force=wrench[:, :3],
            body_moment=wrench[:, 3:], point_positions=self.points(r),
            released=self.released.copy(), anchor_uplift_angle=angle,
            anchor_vertical_force=vertical, anchor_uplift=uplift,
            fairlead_line_tension=fair_lt, anchor_line_tension=anch_lt)

    def wave_elevation(self, st, pose: Pose) -> float:
        """Free-surface elevation above the origin of ``pose`` at the state's time, m."""
        if not self.sea.has_waves or st.t is None:
            return 0.0
        p = pose.position
        return float(self.sea.elevation(p[0], p[1], st.t - st.sea_t0))

    def end_loads(self, r: np.ndarray, v: np.ndarray, acc_moving: np.ndarray):
        """Force of every line end on its attachment (rows 2j: end A, 2j + 1: end B) and the
        segment tensions, for the state (r, v) with the moving nodes accelerating at
        ``acc_moving``."""
        L = self.lines
        f_end = np.empty((2 * L.n_lines, 3))
        kernel.end_loads(r, v, L.kernel_args(), L.end_nodes, self.nodes.end_row,
                         np.ascontiguousarray(acc_moving), self.released.ravel(), L.node_acc,
                         f_end)
        return f_end, L.segment_force

    def net_forces(self, st) -> np.ndarray:
        """MoorDyn's ``Fnet`` of every line node at the state of ``st`` (N, 3): the net force
        on the node, inertia excluded (:meth:`LineSet.net_forces`); zero on a released end."""
        L = self.lines
        v = st.v if st.v is not None and st.mode != "quasi-static" else np.zeros_like(st.r)
        F = L.net_forces(st.r, v, st.t - st.t_init if st.kin is not None else None, st.kin)
        F[L.end_nodes[self.released.ravel()]] = 0.0
        return F

    def fairlead_tension(self, state, acc: np.ndarray) -> np.ndarray:
        """Tensions at end B of a candidate end state (r, v, p0, ...) of the current tick.

        The end loads are kept with the state they belong to: when that state is the tick's
        result, :meth:`outputs` takes them instead of evaluating the same forces again.
        """
        L = self.lines
        saved = L.seabed.p0.copy()
        L.seabed.p0[:] = state[2]
        try:
            f_end, tension = self.end_loads(state[0], state[1], acc)
        finally:
            L.seabed.p0[:] = saved
        self.loads = (state[0], f_end, tension.copy())
        return np.sqrt((f_end[1::2] ** 2).sum(axis=1))

    def _finish(self, out: Outputs, r: np.ndarray) -> Outputs:
        """Free-point positions, released ends and the anchor design check (end A)."""
        L = self.lines
        out.point_positions = self.points(r)
        out.released = self.released.copy()
        n = L.n_lines
        out.anchor_line_tension, out.fairlead_line_tension = np.empty(n), np.empty(n)
        out.anchor_uplift_angle, out.anchor_vertical_force = np.empty(n), np.empty(n)
        out.anchor_uplift = np.empty(n, dtype=bool)
        kernel.line_ends(np.ascontiguousarray(out.segment_tension), out.nodes, L.first,
                         L.first_seg, self.nodes.last_seg, out.released,
                         self.nodes.anchor_on_seabed, ANCHOR_UPLIFT_TOLERANCE,
                         out.anchor_line_tension, out.fairlead_line_tension,
                         out.anchor_uplift_angle, out.anchor_vertical_force, out.anchor_uplift)
        return out

    def points(self, r: np.ndarray) -> np.ndarray:
        """Positions of the free points (NaN: a point no line holds any more)."""
        pr = self.nodes.point_rows
        return (np.where(pr[:, None] >= 0, r[np.maximum(pr, 0)], np.nan) if len(pr)
                else np.zeros((0, 3)))

    def _quasi_static(self, st, arm: np.ndarray) -> Outputs:
        """One catenary solve per line at the fairleads ``st.fl`` (thesis 4.4.2); the nodes
        become the state's ``st.r``."""
        L = self.lines
        f_fair = np.zeros((L.n_lines, 3))
        f_anchor = np.zeros_like(f_fair)
        nodes = np.zeros((L.n_nodes, 3))
        tension = np.zeros(len(L.l0))
        anchors = self.statics.anchors
        for j in range(L.n_lines):
            res, pts, tension[L.seg_line == j] = self.statics.static_line(j, st.fl[j])
            dxy = st.fl[j][:2] - anchors[j][:2]
            XF = float(np.hypot(*dxy))
            e = np.append(dxy / XF if XF > 1e-12 else np.zeros(2), 0.0)
            f_fair[j] = -res.HF * e - np.array([0.0, 0.0, res.VF])
            f_anchor[j] = res.HA * e + np.array([0.0, 0.0, res.VA])
            nodes[L.first[j]:L.last[j] + 1] = pts
        st.r = nodes
        force, moment = f_fair.sum(axis=0), cross(arm, f_fair).sum(axis=0)
        return self._finish(Outputs(t=st.t,
                                    fairlead_tension=np.linalg.norm(f_fair, axis=1),
                                    anchor_tension=np.linalg.norm(f_anchor, axis=1),
                                    fairlead_force=f_fair, anchor_force=f_anchor,
                                    force=force, moment=moment, nodes=nodes,
                                    segment_tension=tension, body_force=force[None],
                                    body_moment=moment[None],
                                    wave_elevation=self.wave_elevation(st, st.pose)), nodes)

    # ------------------------------------------------------------------ failures
    def check_failures(self, st, out: Outputs, arm: np.ndarray) -> Outputs:
        """Release the lines of every failure that is due (time or tension threshold)."""
        due = []
        for f in self.failures:
            js = [self.names.index(x) for x in f.lines]
            ends = [(j, 0 if self.cfg.lines[j].end_a == f.point else 1) for j in js]
            ten = [out.anchor_tension[j] if e == 0 else out.fairlead_tension[j] for j, e in ends]
            by_time = f.time is not None and st.t >= f.time - 1e-12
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
            st.fl, st.flv = st.fl[keep], st.flv[keep]
            st.acc, arm = st.acc[keep], arm[keep]
            for j, e in ends:
                self.released[j, e] = True
            st.integrator.reset()
            what = ", ".join(f"{self.names[j]} end {'AB'[e]}" for j, e in ends)
            cause = (f"at t = {f.time:g} s" if why == "time" else
                     f"tension {max(ten):.6g} N above {f.tension:.6g} N")
            msg = (f"failure {f.name!r}: {what} released from point {f.point!r} at "
                   f"t = {st.t:.6g} s ({cause})")
            self.failed.append((st.t, msg))
            events.append(msg)
        self.nodes.build()
        out = self.outputs(st, arm)
        out.events = tuple(events)
        return out
