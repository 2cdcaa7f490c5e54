"""The mooring system: platform motion -> fairleads -> line solver -> loads on the platform.

One path for every user (CLI, ROS node, bag replay)::

    system = MooringSystem(config)
    out = system.step(t, pose, twist)     # first call: static equilibrium at t

``step`` advances the lines from the previous call's time to ``t``. Inside the interval the
fairleads follow a cubic Hermite curve through the two rigid-body states (positions and
velocities), and the integrator substeps at the configured ``dt``. In ``quasi-static`` mode each
call is one catenary solve per line (thesis 4.4.2, like FAST's quasi-static model) behind the
same interface.

:class:`MooringSystem` composes the phases: :class:`~.initial_state.InitialState` (catenaries,
static equilibrium, network statics), :class:`~.stepping.Stepper` (the state in time, the tick
paths, the step control and counters) and :class:`~.outputs.OutputAssembler` (end loads,
outputs, failures).
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numba
import numpy as np

from . import catenary, integrators, kernel, start_up, viscoelastic
from .model import MooringConfig
from .schema import ConfigError
from .initial_state import InitialState
from .kinematics import Pose, Twist, check_motion, fairlead_kinematics
from .line import LineSet
from .network import world_position
from .schema import MooringInputError
from .outputs import ANCHOR_UPLIFT_TOLERANCE, NodeMap, OutputAssembler, Outputs  # noqa: F401
from .stepping import SolverDiverged, Stepper  # noqa: F401

#: systems of at least this many nodes evaluate their lines in parallel (MooringSystem.parallel)
PARALLEL_NODES = 2000


class StabilityError(MooringInputError, ValueError):
    """A requested time step is beyond the integrator's stable limit."""


@dataclass(frozen=True)
class Topology:
    """The lines' nodes and the names of what they join (fixed at construction).

    Line ``j`` owns the nodes ``first[j] .. last[j]`` (end A at ``first[j]``, end B at
    ``last[j]``) and the segments from ``first_seg[j]``; ``node_line[n]`` is the line of node
    n; ``end_nodes[2j]``/``[2j + 1]`` are line j's end A/B nodes and ``end_points`` the names of
    their points. The arrays are read-only.
    """

    line_names: tuple
    first: np.ndarray
    last: np.ndarray
    first_seg: np.ndarray
    node_line: np.ndarray
    end_nodes: np.ndarray
    end_points: tuple
    coupled_points: tuple
    free_points: tuple
    body_names: tuple
    n_nodes: int

    @property
    def n_lines(self) -> int:
        return len(self.line_names)

    def line_nodes(self, j: int) -> slice:
        """The rows of line ``j``'s nodes."""
        return slice(int(self.first[j]), int(self.last[j]) + 1)

    @staticmethod
    def of(names, lines: LineSet) -> "Topology":
        def frozen(a):
            a = np.array(a, dtype=np.int64)
            a.flags.writeable = False
            return a
        return Topology(tuple(names), frozen(lines.first), frozen(lines.last),
                        frozen(lines.first_seg), frozen(lines.node_line),
                        frozen(lines.end_nodes), tuple(lines.end_point),
                        tuple(lines.coupled_points), tuple(lines.free_points),
                        tuple(lines.bodies), int(lines.n_nodes))


class SolverState:
    """A snapshot of a :class:`MooringSystem` (opaque: :meth:`MooringSystem.restore`)."""

    __slots__ = ("_data", "_owner_cfg")

    def __init__(self, data: dict):
        self._data, self._owner_cfg = data, data["cfg"]

    @property
    def time(self) -> float | None:
        return self._data["stepper"].t


def _stepper_attr(name: str, doc: str):
    """A property of the system that is its stepper's attribute ``name``."""
    return property(lambda self: getattr(self.stepper, name),
                    lambda self, value: setattr(self.stepper, name, value), doc=doc)


def _read_only(part: str, name: str, doc: str):
    """A read-only property of the system that is attribute ``name`` of its ``part``."""
    return property(lambda self: getattr(getattr(self, part), name), doc=doc)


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
        self.dt_limit = self.stable_dt(cfg.solver.integrator)
        dt = cfg.solver.dt
        if (dt > self.dt_limit and cfg.solver.integrator != "auto"
                and not integrators.create(cfg.solver.integrator).implicit):
            k = self._governing_segment(cfg.solver.integrator)
            ln = cfg.lines[int(self.lines.seg_line[k])]
            c = math.sqrt(ln.type.EA / ln.type.mass_per_length)
            raise StabilityError(
                f"solver.dt: {dt:g} s exceeds the stable limit {self.dt_limit:.4g} s of the "
                f"{cfg.solver.integrator} integrator, set by line {ln.name!r} (segment "
                f"{ln.length / ln.segments:.4g} m, element wave speed {c:.4g} m/s); use "
                f"dt <= {self.dt_limit:.4g} s, fewer segments, or another integrator")
        depth = cfg.environment.depth
        on_bed = np.abs(self.anchors[:, 2] - cfg.bed_z(self.anchors[:, 0], self.anchors[:, 1])
                        ) <= 1e-6 * depth
        self.anchor_on_seabed = on_bed & np.array(
            [cfg.point(ln.end_a).kind == "fixed" for ln in cfg.lines])
        self.body_names = [b.name for b in cfg.bodies]
        self._topology = Topology.of(self.names, self.lines)
        self._poses = {b.name: (Pose.from_euler(*b.initial_pose), Twist()) for b in cfg.bodies}
        self._coupled = (np.array([cfg.point(n).position for n in self.lines.coupled_points],
                                  dtype=float).reshape(-1, 3),
                         np.zeros((len(self.lines.coupled_points), 3)))
        # the sea (waves.py): time zero is the first state of a run (the first initialize);
        # waves or a depth-varying current are evaluated at the nodes per kinematics window
        self._sea = cfg.environment.sea()
        fluid_varies = self._sea.has_waves or len(self._sea.current.z) > 1
        viscoelastic.check(cfg, self.lines.n_vis, fluid_varies)
        self._sweeps = 2 if fluid_varies and self.mode == "dynamic" else 1
        self.statics = InitialState(cfg, self.lines, self.anchors, on_bed, self._sea)
        released = np.zeros((self.lines.n_lines, 2), dtype=bool)
        last_seg = self.lines.first_seg + np.array([ln.segments for ln in cfg.lines]) - 1
        nodes = NodeMap(self.lines, self.body_names, released, self.anchor_on_seabed, last_seg,
                        self.mode == "dynamic" and not fluid_varies)
        self.out = OutputAssembler(cfg, self.lines, nodes, self.statics, self._sea, self.names)
        #: central difference evaluates the lines' forces in parallel threads (numba prange):
        #: solver.threads N > 1, or 0 (auto) from PARALLEL_NODES nodes on more than one line
        #: where there is more than one core (bench/run.py's scaling table)
        #: (auto takes numba's thread count, not get_num_threads(): that is the count the last
        #: parallel system set, process-wide, 1 after a forced one-thread system); at most
        #: NUMBA_NUM_THREADS
        threads = cfg.solver.threads or (numba.config.NUMBA_NUM_THREADS
                                         if self.lines.n_nodes >= PARALLEL_NODES else 1)
        self.stepper = Stepper(cfg, self.lines, self.out, self.dt_limit, fluid_varies,
                               min(threads, numba.config.NUMBA_NUM_THREADS),
                               self.stable_dt("generalized_alpha")
                               if cfg.solver.integrator == "auto" else 0.0)
        #: called with the start's report line (start_up.initial_shape) at each dynamic start;
        #: None: the progress callback (set_progress) if any
        self.report_start = None
        self.start_report = ""

    # ------------------------------------------------------------------ the stepper's state
    r = _stepper_attr("r", "The nodes' positions (N, 3), m.")
    v = _stepper_attr("v", "The nodes' velocities (N, 3), m/s.")
    integrator = _stepper_attr("integrator", "The time scheme (integrators.Integrator).")
    compiled = _read_only("stepper", "compiled", "False: a test's reference substeps.")
    tolerance = _stepper_attr("tolerance", "The accuracy control's tolerance (0: off).")
    fixed_dt = _stepper_attr("fixed_dt", "Whether the step is the config's (only checked).")
    level = _stepper_attr("level", "The step in use is the stable step / 2**level.")
    error_estimate = _stepper_attr("error_estimate", "Latest relative error estimate of a tick.")
    accuracy_checks = _stepper_attr("accuracy_checks", "Ticks checked by step doubling.")
    accuracy_exceeded = _stepper_attr("accuracy_exceeded",
                                      "Checks whose estimate stayed above the tolerance.")
    ticks = _stepper_attr("ticks", "Calls of step() that advanced the lines.")
    refined_ticks = _stepper_attr("refined_ticks", "... of which needed a refined step.")
    one_call_ticks = _stepper_attr("one_call_ticks", "... of which ran in one compiled call.")
    steps = _stepper_attr("steps", "Internal steps taken.")
    scheme = _read_only("stepper", "scheme", "The scheme of the last tick (integrator auto "
                        "switches between central_difference and generalized_alpha).")
    kin = _stepper_attr("kin", "The kinematics windows (waves.NodeKinematics) or None.")
    sea_t0 = _stepper_attr("sea_t0", "The sea's time zero (the first state's time), s.")

    threads = _stepper_attr("threads", "Threads of the lines' forces (numba prange).")
    parallel = _stepper_attr("parallel", "Whether the lines' forces run in parallel threads.")

    released = _read_only("out", "released", "(L, 2) bool: line ends released by a failure.")
    failures = _read_only("out", "failures", "The failures still to happen.")
    failed = _read_only("out", "failed", "(t, message) of the failures that happened.")
    _flv = _read_only("stepper", "flv", "The moving nodes' last velocities.")
    dt = _read_only("stepper", "dt", "The internal step in use, s.")

    def set_dt(self, value: float, check: bool = True) -> None:
        """Set the internal step to ``value`` s from the next step on (as MoorDyn's SetDt; the
        step control refines below it). Above the integrator's stable limit it raises
        :class:`StabilityError` unless ``check`` is False, which keeps a step known to be
        unstable (to exercise the divergence handling)."""
        value = float(value)
        if not (math.isfinite(value) and value > 0.0):
            raise StabilityError(f"dt: must be a finite number > 0, got {value!r}")
        if check and value > self.dt_limit:
            raise StabilityError(f"dt: {value:g} s exceeds the stable limit "
                                 f"{self.dt_limit:.4g} s of the {self.cfg.solver.integrator} "
                                 "integrator")
        st = self.stepper
        if st.choice is not None:       # auto: a step set by hand ends the choice
            st.choice = None
            st._use(value > self.dt_limit)
        st.h_max, st.level = value, 0

    # ------------------------------------------------------------------ public state
    @property
    def started(self) -> bool:
        """Whether there is a state: False after construction or :meth:`reset` (the next
        :meth:`step` is then the static equilibrium)."""
        return self.stepper.t is not None

    @property
    def time(self) -> float | None:
        """The time of the last state, s (None before the first step)."""
        return self.stepper.t

    @property
    def t(self):
        raise AttributeError("MooringSystem.t: use .time (read-only), .started or .reset()")

    @property
    def sea(self):
        """The sea the lines are in (:class:`~mooring_ros.core.waves.Sea`), read-only."""
        return self._sea

    @property
    def topology(self) -> Topology:
        """The lines' node ranges and the names of their points and bodies (read-only)."""
        return self._topology

    def body_state(self, name: str) -> tuple[Pose, Twist]:
        """The last pose and twist of body ``name`` (its initial pose before any step)."""
        try:
            return self._poses[name]
        except KeyError:
            raise ValueError(f"body: unknown body {name!r} (defined: "
                             f"{', '.join(self.body_names)})") from None

    # the read API of rods and free bodies (core/rigid_lines.RigidLineSystem has them): none
    def free_bodies(self) -> tuple[str, ...]:
        """The free bodies' names: none here (lines alone)."""
        return ()

    def free_body_state(self, name: str) -> tuple[Pose, Twist]:
        raise ValueError(f"free body: unknown free body {name!r} (defined: none)")

    def rods(self) -> tuple[str, ...]:
        """The rods' names: none here (lines alone)."""
        return ()

    def rod_nodes(self, name: str) -> np.ndarray:
        raise ValueError(f"rod: unknown rod {name!r} (defined: none)")

    def cylinders(self) -> tuple:
        """The rods as cylinders to draw: none here."""
        return ()

    def set_progress(self, callback) -> None:
        """``callback(line)`` gets a status line during a static solve longer than a second."""
        self.lines.progress = callback

    def set_step_progress(self, callback) -> None:
        """``callback(t)`` gets the simulated time (s) reached within a step, after each window
        of the accuracy control (at most 16 stable steps; a run at a fixed step without the
        control reports only at the step's end): the progress of a long output interval.
        None: no reports. The arithmetic is the same either way."""
        self.stepper.progress = callback

    def set_start_reporter(self, callback) -> None:
        """``callback(line)`` with the start's report (:attr:`start_report`) at each dynamic
        start; None: the progress callback (set_progress)."""
        self.report_start = callback

    def reset(self) -> None:
        """Back to "not started": the next :meth:`step` is the static equilibrium at its pose.
        The counters (steps, ticks, accuracy checks) start again from zero."""
        self.stepper.reset()

    def snapshot(self) -> SolverState:
        """An opaque deep copy of the whole solver state (as MoorDyn's SaveState): the nodes,
        the integrator's history, the step control, the seabed's stick origins, the kinematics
        windows, released lines and pending failures, the bodies' last states, the counters
        (the stepper, the output assembler with its node map, the statics' warm starts).
        :meth:`restore` returns to it; a run restored from it continues bit for bit as the run
        that took it."""
        return SolverState(copy.deepcopy(self.__dict__, self._shared()))

    def restore(self, state: SolverState) -> None:
        """Back to the state of :meth:`snapshot` ``state`` (which stays valid: it may be
        restored again)."""
        if not isinstance(state, SolverState) or state._owner_cfg is not self.cfg:
            raise ValueError("restore: not a snapshot of this system")
        self.__dict__.update(copy.deepcopy(state._data, self._shared()))

    def _shared(self) -> dict:
        """What a snapshot shares with the system instead of copying: the config, the sea, the
        start's reporter."""
        return {id(x): x for x in (self.cfg, self._sea, self.cfg.seabed, self.report_start)}

    # ------------------------------------------------------------------ set-up
    def _limits(self, integrator: str) -> np.ndarray:
        # (auto: the explicit scheme's limit, the step it refines below or switches to)
        scheme = integrators.create("central_difference" if integrator == "auto"
                                    else integrator)
        return np.min([scheme.stability * scheme.damped_factor(z) / w
                       for w, z in self.lines.modes()], axis=0)

    def stable_dt(self, integrator: str) -> float:
        """Largest stable internal step (s) of ``integrator`` for these lines."""
        return float(np.min(self._limits(integrator)))

    def _governing_segment(self, integrator: str) -> int:
        return int(np.argmin(self._limits(integrator)))

    def static_line(self, j: int, fairlead: np.ndarray) -> catenary.CatenaryResult:
        """The elastic catenary of line ``j`` (single-line systems) from its anchor to the
        world point ``fairlead`` (thesis 4.4.2), warm-started from this line's last solve."""
        return self.statics.static_line(j, np.asarray(fairlead, dtype=float))[0]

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
        for name, rows, local in self.out.nodes.motion_map[0]:
            p, tw = self._poses[name]
            if rows is None:                # the body carries every moving node
                kernel.rigid_points(np.asarray(p.position, dtype=float),
                                    np.asarray(p.orientation, dtype=float),
                                    np.asarray(tw.linear, dtype=float),
                                    np.asarray(tw.angular, dtype=float), local, pos, vel, arm)
            else:
                pos[rows], vel[rows], arm[rows] = fairlead_kinematics(p, tw, local)
        rows, k = self.out.nodes.motion_map[1]
        if len(rows):
            pos[rows], vel[rows] = self._coupled[0][k], self._coupled[1][k]
        return pos, vel, arm

    def wave_elevation(self, pose: Pose) -> float:
        """Free-surface elevation above the origin of ``pose`` at the current time, m."""
        return self.out.wave_elevation(self.stepper, pose)

    def initialize(self, t: float, pose: Pose, twist: Twist | None = None,
                   bodies: dict | None = None, coupled=None) -> Outputs:
        """Static equilibrium (catenary shape, eq. 4.2's reference R0) at ``pose``.

        The first call of a run (``t`` is None before it) is the sea's time zero. The static
        state is in the steady current (a depth profile evaluated at the nodes of the static
        shape); the waves act from then on (``environment.waves.ramp`` starts them smoothly).
        """
        fl, vel, arm = self._moving(pose, twist, bodies, coupled)
        st = self.stepper
        if st.t is None:
            st.sea_t0 = float(t)
        if len(st.r) > self.lines.n_nodes:   # (a started state's viscoelastic rows)
            st.r = st.r[:self.lines.n_nodes]
        #: which start was used and how well it converged ('' in quasi-static mode)
        self.start_report = start_up.initial_shape(self.cfg.start_up, self.statics, st, fl,
                                                   self._sweeps, t, pose, arm)
        out = st.start(t, fl, vel, pose, arm)
        note = st.choice.report() if st.choice is not None else st.auto_note
        if note and self.start_report:           # integrator auto: the scheme chosen
            self.start_report += f"; {note}"
        say = self.report_start or self.lines.progress
        if self.start_report and say is not None:
            say(self.start_report)
        return out

    # ------------------------------------------------------------------ stepping
    def step(self, t: float, pose: Pose, twist: Twist | None = None,
             substeps: int | None = None, bodies: dict | None = None, coupled=None) -> Outputs:
        """Advance to time ``t`` with the (first) body at ``pose`` moving with ``twist``.

        ``bodies`` gives the other bodies' ``(pose, twist)`` by name and ``coupled`` the
        coupled points' positions and velocities (see :meth:`_moving`). The interval is split
        into steps of at most ``dt``, or into ``substeps`` steps when that is more (never into
        steps beyond the stable limit). Failures due in the interval happen at its end.
        """
        st = self.stepper
        if st.t is None:
            return self.initialize(t, pose, twist, bodies, coupled)
        t = float(t)
        if not math.isfinite(t) or t <= st.t:
            raise ValueError(f"t: {t!r} does not advance past the previous time {st.t!r}")
        if bodies is None and coupled is None and st.one_call_ready():
            tw = twist or Twist()
            done = st.one_call_tick(t, pose, tw, substeps)
            if done is not None:
                out, arm = done
                self._poses[self.body_names[0]] = (pose, tw)
                if self.out.failures:
                    out = self.out.check_failures(st, out, arm)
                return out
        fl, vel, arm = self._moving(pose, twist, bodies, coupled)
        if self.mode == "quasi-static":
            return st.quasi_static_tick(t, fl, vel, pose, arm)
        out = st.tick(t, fl, vel, pose, arm, substeps)
        if self.out.failures:
            out = self.out.check_failures(st, out, arm)
        return out

    def step_block(self, times, position, orientation, linear, angular):
        """Many :meth:`step` calls in one compiled call: the (first and only) body at
        ``position[i]`` (n, 3), ``orientation[i]`` (n, 4, x y z w) moving with ``linear[i]``,
        ``angular[i]`` (n, 3, world) at ``times[i]``, with the same doubles as a :meth:`step` a
        row (:mod:`.blocks`), but for the implicit scheme, whose steps may span rows here
        (``Stepper.spans``: the rows inside a step interpolated, kernel/span.py). Returns a
        :class:`~.blocks.Block` (the rows' tensions and wrench as arrays, the last row's
        Outputs; its ``done`` rows taken: the caller steps the next one with :meth:`step`,
        which says why it was not), or None where only :meth:`step`
        runs (not started, quasi-static, several bodies, coupled or free objects, waves, other
        integrators, configured failures, times not after the state's)."""
        from . import blocks
        st = self.stepper
        times = np.ascontiguousarray(times, dtype=float)
        if (len(times) == 0 or not blocks.block_ready(st) or len(self.body_names) != 1
                or not (times[0] > st.t) or not np.all(np.diff(times) > 0.0)
                or not np.all(np.isfinite(times))):
            return None
        arrays = [np.ascontiguousarray(x, dtype=float) for x in (position, orientation, linear,
                                                                 angular)]
        if [x.shape for x in arrays] != [(len(times), 3), (len(times), 4), (len(times), 3),
                                         (len(times), 3)]:
            return None
        block = blocks.advance_block(st, times, *arrays)
        if block.done:
            i = block.done - 1
            twist = Twist(arrays[2][i].copy(), arrays[3][i].copy())
            self._poses[self.body_names[0]] = (st.pose, twist)
        return block

    def node_velocities(self) -> np.ndarray:
        """The velocity of every line node at the current state (N, 3), a copy (zero in
        quasi-static mode)."""
        st = self.stepper
        if st.t is None:
            raise RuntimeError("node_velocities: the system has not been stepped yet")
        if self.mode == "quasi-static" or st.v is None:
            return np.zeros_like(st.r)
        return st.v[:self.lines.n_nodes].copy()

    def net_forces(self) -> np.ndarray:
        """The net force on every line node at the current state, inertia excluded (N, 3):
        MoorDyn's ``Fnet``, whose magnitude at an end node its output file writes as
        ``FAIRTEN``/``ANCHTEN`` (the end segment's tension plus the node's half-segment wet
        weight, fluid loads and seabed force); zero on a released end."""
        if self.stepper.t is None:
            raise RuntimeError("net_forces: the system has not been stepped yet")
        return self.out.net_forces(self.stepper)

    def line_nodes(self, j: int) -> slice:
        """The rows of line ``j``'s nodes (:meth:`Topology.line_nodes`)."""
        return self._topology.line_nodes(j)
