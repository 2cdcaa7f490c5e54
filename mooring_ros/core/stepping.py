"""Stepping and step control: the state of the lines in time and the tick paths that advance it.

:class:`Stepper` owns the nodes' state (positions, velocities, the integrator's history, the
time, the moving nodes' last positions, velocities and accelerations, the kinematics windows),
the step control (the step level, the error estimate, when the next accuracy check is due) and
the counters, and advances them over a tick: in one compiled call (:meth:`one_call_tick`:
central difference or generalised-alpha, one body, still water or a uniform current), or on
the general path
(:meth:`tick`: every scheme, waves, several bodies, coupled and free points), both under the
same accuracy control (step doubling, :meth:`_check_accuracy`).
"""
from __future__ import annotations

import copy
import math

import numba
import numpy as np

from . import integrators, kernel, viscoelastic
from .kernel.implicit_tick import tick_generalized_alpha
from .kernel.knots import body_knot_jumps
from .scheme_choice import CHECK_STEPS, SWITCH_LEVEL, SchemeChoice
from .kinematics import Hermite, Pose
from .schema import MooringInputError
from .substeps import advance
from .waves import NodeKinematics

_MOTION = ((3,), (4,), (3,), (3,))    # the shapes of a pose's position, orientation, twist


class _NonFinite(Exception):
    """A run of the one-call tick became non-finite (the general path redoes the tick)."""


class _GiveWay(Exception):
    """``integrator: auto``: the implicit step would be refined beyond SWITCH_LEVEL (a snap);
    the tick is redone by central difference. ``ring``: the tick's largest change of a fairlead
    tension, N."""

    def __init__(self, ring: float):
        super().__init__(ring)
        self.ring = ring


class SolverDiverged(MooringInputError, RuntimeError):
    """The state became non-finite; the system has been rolled back to the last good state."""


class Stepper:
    """The lines' state in time and its step control (see the module's doc).

    ``out`` (an :class:`~.outputs.OutputAssembler`) turns the state into outputs; ``nodes``
    (its :class:`~.outputs.NodeMap`) says where the moving nodes and line ends are.
    """

    #: a tick is checked at least this often (s of simulated time), and at every tick while the
    #: step is refined or the fairlead tension changes fast (a snap)
    CHECK_INTERVAL = 0.1
    #: relative change of a fairlead tension within one tick that counts as a snap
    SNAP_CHANGE = 0.05
    #: the step is refined at most this many halvings below its stable value
    MAX_LEVEL = 6
    #: a tick is advanced and checked in windows of at most this many stable steps
    WINDOW = 16

    def __init__(self, cfg, lines, out, dt_limit: float, fluid_varies: bool, threads: int,
                 dt_limit_implicit: float = 0.0):
        self.lines, self.out, self.nodes = lines, out, out.nodes
        self.sea, self.kinematics_dt = out.sea, cfg.environment.waves.kinematics_dt
        self.mode = cfg.solver.mode
        self.unrelaxed = cfg.start_up.method == "unrelaxed"     # (the viscoelastic rows')
        name = cfg.solver.integrator
        #: ``integrator: auto``'s choice (scheme_choice), None for a named scheme, a fixed
        #: step or a system the implicit scheme does not integrate (central difference then)
        self.choice = None
        self.auto_note = ""
        if name == "auto":
            name, self.auto_note = self._auto(cfg, lines, dt_limit, dt_limit_implicit,
                                              fluid_varies, threads)
        self.integrator = integrators.create(name)
        if self.integrator.implicit and (lines.free_points or lines.rigid is not None):
            raise MooringInputError(
                f"solver.integrator: {cfg.solver.integrator} integrates lines between fixed "
                "and moving ends only, not free points, rods or free bodies; use "
                "central_difference or rk4 for this system")
        if self.integrator.implicit and lines.n_vis:
            raise MooringInputError(
                f"solver.integrator: {cfg.solver.integrator} does not integrate viscoelastic "
                "lines (EA as EAs|EAd) yet; use central_difference or rk4 for this system")
        #: the substeps of the general path (tests put a Python reference in its place)
        self.substeps = advance
        dt = cfg.solver.dt
        self.tolerance = cfg.solver.tolerance
        self.fixed_dt = dt > 0.0              # an expert's step: kept, only checked
        self.h_max = dt if dt > 0.0 else 0.8 * dt_limit
        #: the two schemes' largest steps under ``auto`` (explicit, implicit)
        self._h_auto = (0.8 * dt_limit, 0.8 * dt_limit_implicit)
        self.level = 0                        # the step in use is h_max / 2**level
        #: the lowest level the step control may take (below 0: coarser than h_max; only
        #: ``auto``'s implicit scheme, scheme_choice.COARSEST)
        self.min_level = 0
        self.error_estimate = 0.0             # latest relative error estimate of a tick
        self.accuracy_checks = 0
        self.accuracy_exceeded = 0            # checks whose estimate stayed above tolerance
        self.ticks = 0                        # calls of step() that advanced the lines
        self.refined_ticks = 0                # ... of which needed a step below h_max
        self.one_call_ticks = 0               # ... of which ran in one compiled call
        self.steps = 0
        self.t_init, self.next_check = 0.0, 1
        self.t = None                         # the time of the state (None: not started)
        self.sea_t0 = None                    # the sea's time zero (the first state's time)
        self.r = np.zeros((lines.n_nodes, 3))
        self.v = np.zeros_like(self.r)
        self.fl = self.flv = self.acc = self.pose = None
        self.t_scale = np.ones(lines.n_lines)
        self.last_tension = None
        self.check_now = True
        self.kin = None
        self.fluid_varies = fluid_varies
        L = lines
        self._ptr = (np.append(L.first, L.n_nodes).astype(np.int64),
                     np.append(L.first_seg, len(L.l0)).astype(np.int64))
        self.threads = threads
        self.parallel = L.n_lines > 1 and threads > 1
        #: whether the implicit scheme's steps may span several rows of a block (core.blocks;
        #: tests turn it off to compare with the tick-by-tick path)
        self.spans = True
        #: progress(t) after each window of a tick (MooringSystem.set_step_progress), or None
        self.progress = None

    def _auto(self, cfg, lines, dt_limit, dt_limit_implicit, fluid_varies,
              threads) -> tuple[str, str]:
        """``integrator: auto``: the scheme to start with and what the start's report says of
        the choice (scheme_choice's module doc)."""
        if lines.free_points or lines.rigid is not None or lines.n_vis:
            what = ("free points" if lines.free_points else "rods or free bodies"
                    if lines.rigid is not None else "viscoelastic lines")
            return "central_difference", (f"auto: central difference throughout (the implicit "
                                          f"scheme does not integrate {what})")
        if cfg.solver.dt <= 0.0 and self.mode == "dynamic" and (
                fluid_varies or not self.nodes.one_call or (lines.n_lines > 1 and threads > 1)):
            # (the general path ticks: auto's implicit scheme runs in the one-call tick and
            # the blocks only)
            what = ("a sea's kinematics (waves or a current profile)" if fluid_varies else
                    "several bodies or coupled points" if not self.nodes.one_call else
                    "the lines' forces in parallel threads (solver.threads)")
            return "central_difference", (f"auto: central difference throughout (the implicit "
                                          f"scheme runs in the one-call tick and the blocks "
                                          f"only, not with {what})")
        if cfg.solver.dt <= 0.0 and cfg.solver.tolerance <= 0.0:
            return "central_difference", ("auto: central difference at its stable step (no "
                                          "step control: solver.tolerance 0)")
        if cfg.solver.dt > 0.0:
            if cfg.solver.dt > dt_limit:
                return "generalized_alpha", (f"auto: generalized_alpha at the fixed dt "
                                             f"{cfg.solver.dt:g} s (above central difference's "
                                             f"stable limit {dt_limit:.4g} s)")
            return "central_difference", (f"auto: central difference at the fixed dt "
                                          f"{cfg.solver.dt:g} s (within its stable limit)")
        self.choice = SchemeChoice.of(lines, 0.8 * dt_limit_implicit, cfg.solver.tolerance)
        return "central_difference", ""

    def _use(self, implicit: bool) -> None:
        """``auto``: run the implicit scheme (or central difference) from the next tick, its
        history fresh (the first step evaluates the acceleration at the state), its step at
        its largest, checked at the next tick."""
        if self.integrator.implicit == implicit:
            return
        self.integrator = integrators.create("generalized_alpha" if implicit
                                             else "central_difference")
        self.h_max = self._h_auto[1 if implicit else 0]
        self.level = self.min_level = 0
        self.check_now = True

    def _coarsest(self, t_start: float) -> None:
        """``auto``: the lowest step level of the implicit scheme's tick starting at
        ``t_start`` (scheme_choice.SchemeChoice.coarsest_level), the level raised to it."""
        if self.integrator.implicit and self.choice.coarsest:   # (else 0, as _use set it)
            self.min_level = self.choice.coarsest_level(t_start)
            self.level = max(self.level, self.min_level)

    @property
    def check_interval(self) -> float:
        """The simulated time between routine accuracy checks at the step in use, s: at least
        CHECK_INTERVAL, and CHECK_STEPS implicit steps under ``auto``."""
        if self.choice is not None and self.integrator.implicit:
            return max(self.CHECK_INTERVAL, CHECK_STEPS * self.dt)
        return self.CHECK_INTERVAL

    def _choose(self, t_start: float, jump: float) -> None:
        """``auto``: the scheme of the tick starting at ``t_start`` whose moving nodes'
        acceleration jumps by ``jump`` m/s^2 at its start."""
        c = self.choice
        if jump > 0.0:
            c.hold("input's acceleration jump", t_start, c.kink_ring(jump), self.t_scale,
                   scales=True)
        self._use(not c.explicit_at(t_start))
        self._coarsest(t_start)

    def knot_jumps(self, times, pos, quat, lin, ang) -> np.ndarray:
        """The moving nodes' acceleration jumps at the starts of the ticks to ``times`` of the
        one body (kernel.knots), from the state's time, m/s^2."""
        jumps = np.zeros(len(times))
        body_knot_jumps(times - self.t_init, pos, quat, lin, ang,
                        np.ascontiguousarray(self.nodes.motion_map[0][0][2]),
                        self.t - self.t_init, np.ascontiguousarray(self.fl),
                        np.ascontiguousarray(self.flv), np.ascontiguousarray(self.acc), jumps)
        return jumps

    @property
    def scheme(self) -> str:
        """The scheme of the last tick (``auto`` switches between two)."""
        return self.integrator.name

    @property
    def compiled(self) -> bool:
        """Whether the substeps are the compiled ones (not a test's reference)."""
        return self.substeps is advance

    @property
    def dt(self) -> float:
        """The internal step in use, s."""
        return self.h_max / 2 ** self.level

    def reset(self) -> None:
        """Back to "not started", the counters at zero."""
        self.t = None
        self.steps = self.ticks = self.refined_ticks = self.one_call_ticks = 0
        self.accuracy_checks = self.accuracy_exceeded = 0
        self.error_estimate = 0.0

    def _lines_ptr(self) -> tuple[np.ndarray, np.ndarray]:
        """The lines' node and segment ranges for the parallel force kernel
        (kernel._accel_lines), or None (one thread) when :attr:`parallel` is off."""
        if not self.parallel:
            return None
        numba.set_num_threads(self.threads)
        return self._ptr

    def start(self, t: float, fl: np.ndarray, vel: np.ndarray, pose: Pose, arm: np.ndarray):
        """The static state ``self.r`` (just solved) at time ``t`` as the state of the lines,
        at rest but for the moving nodes (at ``fl`` moving with ``vel``). Returns its outputs."""
        L = self.lines
        if L.n_vis:                 # (a restart: the nodes' rows alone)
            self.v = np.zeros((L.n_nodes, 3))
        self.v[:] = 0.0
        self.v[L.moving] = vel
        L.seabed.reset(self.r)
        self.integrator.reset()
        self.t = float(t)
        self.fl, self.flv = fl, vel
        self.pose = pose
        self.acc = np.zeros_like(fl)
        self.kin = None
        if self.fluid_varies and self.mode == "dynamic":
            # on the lines' time since the initial state (as the steps, see tick()); the sea's
            # time is that plus the initial time less the sea's time zero
            self.kin = NodeKinematics(self.sea, L.n_nodes, self.kinematics_dt,
                                      self.sea_t0 - self.t)
            self.kin.start(0.0, self.r)
            L.fluid_at(0.0, self.kin)
        if L.n_vis and self.mode == "dynamic":   # the viscoelastic state rows
            self.r, self.v = viscoelastic.extend(L.vis, L.a, L.l0, self.r, self.v,
                                                 relaxed=not self.unrelaxed)
        self.level = 0
        self.t_init, self.next_check = self.t, 1
        out = self.out.outputs(self, arm)
        # tension scale of the accuracy estimate: the static fairlead tension of each line
        self.t_scale = np.maximum(out.fairlead_tension, 1e-6 * max(out.fairlead_tension.max(),
                                                                   1e-12))
        self.last_tension = out.fairlead_tension.copy()
        self.check_now = True
        if self.choice is not None and self.mode == "dynamic":
            c = self.choice
            sb = L.seabed
            c.restart(bool(np.any(sb.free & (sb.K > 0.0)
                                  & (self.r[:, 2] <= sb.contact_at(self.r) + 1e-6))))
            c.hold("start", self.t, c.start_ring(vel), self.t_scale)
            self._use(not c.explicit_at(self.t))
            self.level = self.min_level = 0
        return out

    # ------------------------------------------------------------------ the tick paths
    def quasi_static_tick(self, t: float, fl, vel, pose: Pose, arm):
        """Quasi-static mode: the state is the catenaries at the new fairleads."""
        self.t, self.fl, self.flv, self.pose = t, fl, vel, pose
        return self.out.outputs(self, arm)

    def tick(self, t: float, fl, vel, pose: Pose, arm, substeps: int | None):
        """The general path: the lines from the state's time to ``t``, the moving nodes
        following the cubic Hermite curve to ``fl`` moving with ``vel``; its outputs."""
        # the lines are integrated on the time since the initial state: inputs stamped on the
        # wall clock (about 1.8e9 s, resolved to 2.4e-7 s) would put round-off of a thousandth
        # of a step into every substep's time
        if self.choice is not None:
            self._use(False)      # (auto: the implicit scheme on the one-call path only)
        base = self.t_init
        path = Hermite(self.t - base, self.fl, self.flv, t - base, fl, vel)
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
        self.last_tension = out.fairlead_tension.copy()
        return out

    def one_call_ready(self) -> bool:
        """Whether the next tick may run in one compiled call (:meth:`one_call_tick`)."""
        return (self.nodes.one_call and self.compiled and not self.parallel
                and self.kin is None and not self.lines.n_vis
                and isinstance(self.integrator, (integrators.CentralDifference,
                                                 integrators.GeneralizedAlpha)))

    def one_call_tick(self, t: float, pose: Pose, twist, substeps: int | None):
        """The tick in compiled calls (kernel.tick_central_difference, or
        kernel.implicit_tick.tick_generalized_alpha), one per window of the accuracy control
        (one for the whole tick at a fixed step): one body carrying every moving node, central
        difference or generalised-alpha, no kinematics windows (still water or a uniform
        current). The same arithmetic as the general path (the body's points, the Hermite path,
        the steps, the end loads and the outputs, the accuracy check's runs when one is due),
        without its Python per piece.

        Returns (outputs, the body's points' offsets), or None, with the state as it was, when
        a state became non-finite or the motion is not well formed (the kernel checks it as
        kinematics.check_motion does): the general path then does the tick and reports it,
        naming the field.
        """
        try:
            motion = tuple(np.ascontiguousarray(x, dtype=float) for x in (
                pose.position, pose.orientation, twist.linear, twist.angular))
        except (TypeError, ValueError):
            return None               # (the general path's check_motion names the field)
        if tuple(x.shape for x in motion) != _MOTION:
            return None
        if self.choice is None:
            return self._one_call_tick(t, pose, motion, substeps)
        jump = self.knot_jumps(np.array([float(t)]), *(x[None] for x in motion))[0]
        self._choose(self.t, float(jump))
        try:
            return self._one_call_tick(t, pose, motion, substeps)
        except _GiveWay as g:
            self.choice.switches += 1
            self.choice.hold("snap", self.t, g.ring, self.t_scale, least=True)
            self._use(False)
            return self._one_call_tick(t, pose, motion, substeps)

    def _one_call_tick(self, t: float, pose: Pose, motion, substeps: int | None):
        """:meth:`one_call_tick` with the motion checked, by the scheme in use."""
        base = self.t_init
        t0, t1 = self.t - base, t - base
        m = 1
        if self.tolerance > 0.0:
            m = max(1, int(math.ceil(max(1, int(math.ceil((t1 - t0) / self.h_max - 1e-9)))
                                     / self.WINDOW)))
        per = int(math.ceil((substeps or 0) / m))
        L = self.lines
        p0 = L.seabed.p0.copy()
        control = (self.level, self.error_estimate, self.accuracy_checks,
                   self.accuracy_exceeded, self.next_check, self.check_now, self.last_tension)
        state, ta, steps = (self.r, self.v, self.integrator._a, p0), t0, 0
        try:
            for w in range(1, m + 1):
                tb = t1 if w == m else t0 + (t1 - t0) * w / m
                n = max(1, int(math.ceil((tb - ta) / self.dt - 1e-9)), per)

                def run(k, state=state, ta=ta, tb=tb):
                    L.seabed.p0[:] = state[3]
                    res = self._one_call_run(k, state, t0, t1, ta, tb, motion)
                    if isinstance(res, int):
                        raise _NonFinite(res)
                    return res, res[12]

                while True:
                    try:
                        res, tension = run(n)
                    except _NonFinite as e:
                        if self.level >= 0 or e.args[0] != kernel.TICK_NON_FINITE:
                            raise
                        self.level += 1           # (a coarse step that broke down: halved)
                        n = max(1, int(math.ceil((tb - ta) / self.dt - 1e-9)), per)
                        continue
                    break
                if self.tolerance > 0.0 and self._due_for_check(tension, tb):
                    res, tension = self._check_accuracy(run, tb, n, res, tension)
                steps += res[0]
                self.last_tension = tension
                state, ta = res[1:5], tb
                if self.progress is not None:
                    self.progress(base + tb)
        except (_NonFinite, _GiveWay) as e:
            L.seabed.p0[:] = p0
            (self.level, self.error_estimate, self.accuracy_checks, self.accuracy_exceeded,
             self.next_check, self.check_now, self.last_tension) = control
            if isinstance(e, _GiveWay):
                raise
            return None
        r, v, a, p0_new, fl, vel, arm, acc = res[1:9]
        L.seabed.p0[:] = p0_new
        self.r, self.v, self.integrator._a = r, v, a
        self.steps += steps
        self.t, self.fl, self.flv, self.pose, self.acc = t, fl, vel, pose, acc
        self.ticks += 1
        self.one_call_ticks += 1
        self.refined_ticks += int(self.level > 0)
        self.last_tension = res[12].copy()
        self.out.loads = None
        return self.out.of_tick(t, res), arm

    def _one_call_run(self, k: int, start, t0: float, t1: float, ta: float, tb: float, motion):
        """The window [ta, tb] of the tick [t0, t1] from the state ``start`` (r, v, history) in
        ``k`` steps, in one compiled call; ``start`` is left as it was, the seabed's stick
        origins are not (the caller sets them). Returns (k, r, v, history, stick origins, the
        body's points, their velocities and offsets, their acceleration at tb, the outputs'
        arrays, the segment tensions), or the kernel's status (an int: kernel.TICK_NON_FINITE,
        TICK_BAD_MOTION) when the state became non-finite or the motion is not well formed
        (nothing changed then)."""
        L = self.lines
        r, v = start[0].copy(), start[1].copy()
        a = start[2]
        have = a is not None
        a = a.copy() if have else np.empty_like(r)
        it = self.integrator
        if it.implicit:
            evals = np.zeros(1, dtype=np.int64)
            res = tick_generalized_alpha(k, (tb - ta) / k, t0, t1 - t0, ta,
                                         (tb - t0) / (t1 - t0), r, v, a, have, *motion, self.fl,
                                         self.flv, L.kernel_args(), self.nodes.ends,
                                         it.parameters, evals)
            it.newton_evaluations += int(evals[0])
        else:
            res = kernel.tick_central_difference(k, (tb - ta) / k, t0, t1 - t0, ta,
                                                 (tb - t0) / (t1 - t0), r, v, a, have, *motion,
                                                 self.fl, self.flv, L.kernel_args(),
                                                 self.nodes.ends, None)
        if res.status != kernel.TICK_DONE:
            return int(res.status)
        return (k, r, v, a, L.seabed.p0.copy(), res.fl, res.vel, res.arm, res.acc, res.wrench,
                res.f_fair, res.f_anchor, res.fair_t, res.anch_t, res.anch_lt, res.fair_lt,
                res.angle, res.vertical, res.uplift, res.T)

    def _controlled(self, path: Hermite, t0: float, t: float, substeps: int):
        """The tick in windows of at most WINDOW stable steps, each checked when it is due.

        Windows keep the accuracy control independent of the output interval: a long tick is
        checked piecewise, so that its estimate measures the truncation error of a few steps,
        not the growth of a chaotic slack phase over the whole tick.
        """
        base = max(1, int(math.ceil((t - t0) / self.h_max - 1e-9)))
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
            tension = self.out.fairlead_tension(coarse, acc)
            if self._due_for_check(tension, tb):
                def run(k, start=start, ta=ta, tb=tb, acc=acc):
                    st = self._advance(start, path, ta, tb, k, self._fresh(start))
                    return st, self.out.fairlead_tension(st, acc)
                coarse, tension = self._check_accuracy(run, tb, n, coarse, tension)
            self.steps += coarse[4]
            self.last_tension = tension
            state, ta = coarse, tb
            if self.progress is not None:
                self.progress(self.t_init + tb)
        return state

    def _kin_state(self):
        return self.kin.state() if self.kin is not None else None

    def _commit(self, state, t, fl, vel, pose, acc, arm):
        self.r, self.v = state[0], state[1]
        self.lines.seabed.p0[:] = state[2]
        self.integrator = state[3]
        if self.kin is not None:
            self.kin.restore(state[5])
            self.kin.forget()
        self.t, self.fl, self.flv, self.pose, self.acc = t, fl, vel, pose, acc
        return self.out.outputs(self, arm)

    def _advance(self, start, path: Hermite, t0: float, t: float, n: int, integrator):
        """``n`` integrator steps from the state ``start`` at ``t0`` to ``t`` along ``path``
        (:func:`.substeps.advance`).

        ``start`` and the result are (r, v, p0, integrator, steps taken, kinematics windows'
        state); ``start`` is left as it was. The steps end at the edges of the kinematics
        windows (waves.NodeKinematics), opened on the way; a re-run of the same interval (the
        accuracy control's) reuses the windows the first run opened, so that every run of a
        tick sees the same fluid kinematics. A non-finite state raises :class:`SolverDiverged`
        and leaves the system at its last good state.
        """
        kin = self.kin
        r, v, new_p0, integrator, count = self.substeps(self.lines, kin, start, path, t0, t,
                                                        n, integrator, self._lines_ptr)
        if not math.isfinite(float(r.sum()) + float(v.sum())):   # (any NaN or inf shows)
            self.integrator.reset()
            if kin is not None:                 # the kinematics windows as at the start
                kin.restore(start[5])
                kin.forget()
            t0, t = t0 + self.t_init, t + self.t_init
            raise SolverDiverged(f"solver: non-finite state between t={t0:.6g} s and "
                                 f"t={t:.6g} s; rolled back to t={t0:.6g} s")
        return r, v, new_p0, integrator, count, self._kin_state()

    # ------------------------------------------------------------------ accuracy control
    def _due_for_check(self, tension: np.ndarray, t: float) -> bool:
        if self.check_now or self.level > 0:
            return True
        # on a grid of simulated time from the initial state (robust to round-off in t, so that
        # the same inputs through another front end check the same ticks)
        if t / self.check_interval >= self.next_check - 1e-6:
            return True
        change = kernel.max_relative_change(tension, self.last_tension, self.t_scale)
        return change > self.SNAP_CHANGE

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
        self.check_now = False
        p = self.integrator.order
        gain = 2.0 ** p / (2.0 ** p - 1.0)
        while True:
            fine, T_fine = run(2 * n)
            scale = np.maximum(self.t_scale, T_fine)
            err = float(np.max(np.abs(T_coarse - T_fine) / scale)) * gain
            if (self.choice is not None and self.integrator.implicit and err > self.tolerance
                    and self.level >= SWITCH_LEVEL):
                raise _GiveWay(float(np.max(np.abs(T_fine - self.last_tension))))
            if self.fixed_dt:
                self.error_estimate = err
                if err > self.tolerance:
                    self.accuracy_exceeded += 1
                self._schedule_check(t)
                return coarse, T_coarse
            if err > self.tolerance and self.level < self.MAX_LEVEL:
                self.level += 1
                coarse, T_coarse, n = fine, T_fine, 2 * n
                continue
            self.error_estimate = err / 2.0 ** p          # of the finer result, kept
            if err > self.tolerance:
                self.accuracy_exceeded += 1
            elif self.level > self.min_level and err * 2.0 ** p < 0.5 * self.tolerance:
                self.level -= 1
            self._schedule_check(t)
            return fine, T_fine

    def _schedule_check(self, t: float) -> None:
        """The next routine check after a check at ``t``: on a grid of :attr:`check_interval`
        at the level the check left."""
        self.next_check = math.floor(t / self.check_interval + 1e-6) + 1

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
