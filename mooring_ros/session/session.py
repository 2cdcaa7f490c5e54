"""A mooring simulation fed by platform motion inputs: the data path of ``mooring_node`` and
``mooring_ros replay``, without ROS.

A :class:`Session` takes plain values (stamps with ``sec`` and ``nanosec``, frame ids as
strings, positions, quaternions and twists as floats; per body and coupled point) and checks
them (:mod:`.checks`), keeps the other bodies' inputs until the first body's stamp is reached
(:mod:`.body_inputs`), steps the solver (``tick: input``: to each input's stamp; ``timer``: to
each timer stamp from the latest input), restarts it after a stamp gap or a divergence, and
hands every tick to publish to :meth:`Session.publish` (a :class:`Publication`). The ROS layer
(:class:`mooring_ros.ros.pipeline.Pipeline`) decodes messages into those values and encodes
publications and :meth:`Session.report` into messages.
"""
from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..core import config as cfgmod
from ..core import plausibility, start_up
from ..core.catenary import CatenaryError
from ..core.kinematics import Pose, Twist, fairlead_kinematics
from ..core.choose_system import node_system
from ..core.system import Outputs, SolverDiverged
from ..io.message_fields import Stamp, finite_difference_twist, stamp_to_sec, twist_from_values
from .body_inputs import MISSING, WAIT, BodyInput, BodyInputs
from .checks import Checks, Counters
from .diagnostics import Report, report
from .drops import SequenceGaps
from .rigid_objects import RigidObjects, has_rigid_objects, rigid_objects
from . import stamps

_ROS_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def copy_stamp(stamp) -> Stamp:
    """The same stamp, integer seconds and nanoseconds (no float round trip): outputs carry
    their input's stamp unchanged, so replies match inputs by equality."""
    return Stamp(int(stamp.sec), int(stamp.nanosec))


@dataclass(frozen=True)
class Publication:
    """One tick's outputs to publish: ``out`` at ``stamp`` (the input's), the first body at
    ``pose``; ``markers``: this one carries the markers (every ``markers_every``-th);
    ``bodies``: every body's (name, pose), the first's ``pose`` included (several bodies);
    ``rigid``: the rods and free bodies (:mod:`.rigid_objects`; None: the system has none)."""
    out: Outputs
    pose: Pose
    stamp: Stamp
    markers: bool
    bodies: tuple = ()
    rigid: RigidObjects | None = None


class Session(Checks):
    """Platform motion in, mooring outputs out (see the module doc). ``p``: the settings
    (:data:`.settings.PARAMS`, coerced and checked); ``warn``: a log line (each kind of
    rejection once); ``clock``: wall time (s) for the input's age; ``info``: a log line of
    information (the converged default start; None: ``warn``)."""

    def __init__(self, p: dict, warn: Callable[[str], None],
                 clock: Callable[[], float] = time.monotonic,
                 info: Callable[[str], None] | None = None):
        self.p = p
        self.warn = warn
        self.info = info or warn
        self.clock = clock                      # wall time (s) for staleness
        self.last_input_at: float | None = None
        self.first_input_at: float | None = None
        self.gaps: dict[str, SequenceGaps] = {}
        # the one choice of the system: lines with rods or free bodies (a MoorDyn file) or not
        cfg, self.system = node_system(p["config"], p["mode"], p["integrator"], p["dt"],
                                       p["start_up"])
        self.cfg = cfg
        self.names = self.system.names
        warm = self._warm_up()                  # (its start is not said: the input's is)
        self.system.set_start_reporter(self._say_start)
        self.counters = Counters()
        self.last_pose: tuple[float, Pose, Stamp] | None = None
        # pose_twist: the last twist (t, frame_id, linear, angular) of the first body
        self.last_twist: tuple[float, str, tuple, tuple] | None = None
        self.target: tuple[float, Stamp, Pose, Twist] | None = None
        self.status_message = "waiting for platform motion"
        self.errors: list[str] = []           # solver errors since the last diagnostics
        self.last_fairleads = None            # (t, positions, velocities) of the last input
        with np.errstate(over="ignore"):    # (float max: replay's check off, meant as inf)
            self.max_tension = np.array([ln.type.EA for ln in cfg.lines]) * p["breaking_strain"]
        self.ticks = 0
        self._exceeded_seen = 0       # accuracy checks above the tolerance, as last reported
        self.step_times: list[float] = []
        self.rtf_window = (time.monotonic(), None)
        self.rtf = 0.0
        self.last_out = None
        self.last_stamp: Stamp | None = None     # the stamp of last_out
        self.current_pose = None
        self.t_color = p["tension_color_max"]
        self.body_axes = p["wrench_axes"] == "platform"
        self.failures: list[str] = []     # line failures (issue 8): logged and on /diagnostics
        # the bodies after the first and the coupled points: their own inputs, matched to the
        # first body's stamps (a coupled point's input is a pose whose position is the point's)
        self.first_body = self.system.body_names[0]
        self.points = list(self.system.topology.coupled_points)
        self._check_point_names()
        self.others = BodyInputs(self.system.body_names[1:] + self.points, p["max_stamp_gap"])
        self.body_points = {}         # per body: its points (body frame) and their labels
        for b in self.system.body_names:
            pts = [pt for pt in cfg.points if pt.kind == "body" and pt.body == b]
            self.body_points[b] = (np.array([pt.position for pt in pts], dtype=float)
                                   .reshape(-1, 3), [f"body {b!r} point {pt.name!r}"
                                                     for pt in pts])
        for name in self.points:      # the point itself, at the pose's position
            self.body_points[name] = (np.zeros((1, 3)), [f"coupled point {name!r}"])
        self.twists: dict[str, tuple] = {}   # pose_twist: the other bodies' last_twist
        # network lines between two different moving inputs (a shared line between two bodies):
        # their tearing check needs both inputs at one stamp, so it is made at the step
        self.cross_lines = plausibility.cross_lines(cfg) if cfg.is_network else []
        self.pending: list[tuple] = []    # tick input: first-body inputs waiting for the others
        self.on_answer: Callable | None = None   # (out, pose, stamp) of every answered input
        # stamps (item 8, :mod:`.stamps`): the node's clock (s; None or 0: unknown), the wall
        # time of the last accepted first-body input, a stamp refused as too far ahead
        self.now: Callable[[], float] | None = None
        self.accepted_at: float | None = None
        self.refused_stamp: float | None = None
        self.output_at: float | None = None       # wall time of the last answer (stalls)
        self.published = 0                # publications so far (markers_every counts them)
        self.has_rigid = has_rigid_objects(self.system)    # rods, free bodies: published
        self._fairlead_labels = [f"line {n!r}: fairlead" for n in self.names]
        # classic lines (fixed anchors, end B on the body): the plausibility checks in one
        # compiled call (plausibility.classic_ok), the Python ones only to say why
        self._classic = None if cfg.is_network else (
            np.array([ln.anchor for ln in cfg.lines], dtype=float),
            np.array([ln.length for ln in cfg.lines], dtype=float))
        # the compiled checks compiled (or loaded from numba's cache) now, as the solver's
        self.absurd(warm)
        if self._classic is not None:
            fl = np.array([ln.fairlead for ln in cfg.lines], dtype=float)
            self._classic_ok(fl, np.zeros_like(fl), True, (-1.0, fl, np.zeros_like(fl)), 0.0)

    def _check_point_names(self) -> None:
        """Every coupled point's input topic ``<point>/odom`` must be a ROS name of its own."""
        taken = {"platform"} | set(self.system.body_names)
        for name in self.points:
            if not _ROS_NAME.fullmatch(name):
                raise cfgmod.ConfigError(
                    f"points: coupled point {name!r}: its input topic {name}/odom is not a ROS "
                    "name (letters, digits and _, not starting with a digit); rename the point")
            if name in taken:
                raise cfgmod.ConfigError(
                    f"points: coupled point {name!r} has the name of a body; its input topic "
                    f"{name}/odom would be the body's; rename the point")

    def what(self, name: str) -> str:
        """'body <name>' or 'coupled point <name>' (an input after the first body's)."""
        return f"coupled point {name!r}" if name in self.points else f"body {name!r}"

    def frame_of(self, body: str | None) -> str:
        """The frame id of a body: ``platform_frame`` for the first, else the body's name."""
        return self.p["platform_frame"] if body in (None, self.first_body) else body

    def note_sequence(self, topic: str, seq: int | None) -> None:
        """The middleware's sequence number of an input about to be handled: gaps are inputs
        that were lost or dropped from a full queue (counted as ``dropped_inputs``)."""
        gap = self.gaps.setdefault(topic, SequenceGaps()).seen(seq)
        if gap and "dropped" not in self.counters.logged:
            self.counters.logged.add("dropped")
            self.warn(f"{gap} inputs on {topic} were dropped before the node could take them "
                      f"(queue full: the node is slower than its input, or qos_depth is too "
                      f"small); logged once, counted as dropped_inputs on /diagnostics")

    @property
    def dropped(self) -> int:
        return sum(g.lost for g in self.gaps.values())

    # ------------------------------------------------------------------ inputs
    def odometry(self, stamp, frame_id: str, child_frame_id: str, pose: tuple, twist: tuple,
                 body: str | None = None) -> None:
        """A nav_msgs/Odometry of the first body (``body`` None) or of the other body or
        coupled point ``body``: its stamp, frame ids, the pose's position and orientation
        x y z w, the twist's linear and angular parts (in the child frame: body axes), as
        :func:`~mooring_ros.io.message_fields.odometry_fields` reads them."""
        self._arrived()
        t = self._stamp(stamp)
        if t is None:
            return
        if not (self._frame("odometry frame_id", frame_id, (self.p["world_frame"],))
                and self._frame("odometry child_frame_id", child_frame_id,
                                (self.frame_of(body),))):
            return
        if not all(map(math.isfinite, pose + twist)):
            vals = list(np.array(pose[:3])) + list(np.array(pose[3:])) + list(twist)
            self._reject("non_finite", f"platform motion has non-finite values {vals}")
            return
        pose = self._normalised(Pose(np.array(pose[:3]), np.array(pose[3:])))
        if pose is None:
            return
        self._route(body, t, stamp, pose,
                    twist_from_values(twist[:3], twist[3:], pose))   # child frame = body

    def twist(self, stamp, frame_id: str, linear: tuple, angular: tuple,
              body: str | None = None) -> None:
        """A geometry_msgs/TwistStamped (``input: pose_twist``): kept for the pose of its
        stamp; in ``world_frame`` axes or the body's own."""
        self._arrived()
        t = self._stamp(stamp)
        if t is None:
            return
        if not self._frame("twist frame_id", frame_id,
                           (self.p["world_frame"], self.frame_of(body))):
            return
        vals = list(linear) + list(angular)
        if not np.all(np.isfinite(vals)):
            self._reject("non_finite", f"twist at t={t:.6g} has {vals}")
            return
        if body in (None, self.first_body):
            self.last_twist = (t, frame_id, tuple(linear), tuple(angular))
        else:
            self.twists[body] = (t, frame_id, tuple(linear), tuple(angular))

    def pose(self, stamp, frame_id: str, position: tuple, orientation: tuple,
             body: str | None = None) -> None:
        """A geometry_msgs/PoseStamped (``input: pose_twist``): its stamp, frame id, position
        and orientation x y z w; with the twist of its stamp, else finite differences."""
        self._arrived()
        t = self._stamp(stamp)
        if t is None:
            return
        if not self._frame("pose frame_id", frame_id, (self.p["world_frame"],)):
            return
        pose = Pose(np.array([float(x) for x in position]),
                    np.array([float(x) for x in orientation]))
        if not self._finite(pose, None):
            return
        pose = self._normalised(pose)
        if pose is None:
            return
        twist = None
        first = body in (None, self.first_body)
        last_twist = self.last_twist if first else self.twists.get(body)
        if last_twist is not None and abs(last_twist[0] - t) <= self.p["twist_timeout"]:
            _, frame, linear, angular = last_twist
            in_world = frame == self.p["world_frame"]
            twist = twist_from_values(linear, angular, None if in_world else pose)
        else:
            if first:
                prev = self.last_pose
            else:
                last = self.others.last(body)
                prev = (last.t, last.pose) if last is not None else None
            if prev is not None and t > prev[0]:
                twist = finite_difference_twist(prev[1], prev[0], pose, t)
            else:
                twist = Twist()
            self._reject("missing_twist", f"no twist within {self.p['twist_timeout']} s of the "
                                          f"pose at t={t:.6g}" + ("" if first else
                                                                  f" ({self.what(body)})")
                         + "; using finite differences of pose")
        self._route(body, t, stamp, pose, twist)

    def _arrived(self) -> None:
        """An input arrived (wall clock: staleness, stalls)."""
        self.last_input_at = self.clock()
        if self.first_input_at is None:
            self.first_input_at = self.last_input_at

    def _route(self, body: str | None, t: float, stamp, pose: Pose, twist: Twist) -> None:
        if body in (None, self.first_body):
            self._handle(t, stamp, pose, twist)
        else:
            self._follow(body, t, pose, twist)

    def _follow(self, body: str, t: float, pose: Pose, twist: Twist) -> None:
        """An input of a body after the first or of a coupled point (its position the pose's,
        its velocity the twist's linear part): checked as the first body's (stamps, tearing,
        water column, rates from its own previous input), kept, and matched to waiting
        steps."""
        last = self.others.last(body)
        if last is not None and last.t - t > self.p["max_stamp_gap"]:
            self.others.clear(body)            # its clock went back (item 8): a new start
            last = None
        if last is not None and t <= last.t:
            self._reject("stamp_backwards", f"{self.what(body)}: stamp {t:.9f} s is not after "
                                            f"its previous input's {last.t:.9f} s")
            return
        known = ({}, {body: pose.position}) if body in self.points else ({body: pose}, {})
        if self._tears(*known):                # its lines to fixed points
            return
        local, labels = self.body_points[body]
        fl, vel, _ = fairlead_kinematics(pose, twist, local)
        kind, reason = plausibility.points_in_water(self.cfg.environment.depth, fl, labels,
                                                    self.p["max_fairlead_height"],
                                                    plausibility.bed_of(self.cfg))
        if kind:
            self._reject(kind, reason)
            return
        gap = last is None or t - last.t > self.p["max_stamp_gap"]
        if not gap and not self._rates_ok(last.t, last.positions, last.velocities, t, fl, vel,
                                          labels):
            return
        if self.p["tick"] == "timer":
            self.others.inputs[body].clear()      # the latest input is all the timer uses
        self.others.add(body, BodyInput(t, pose, twist, fl, vel))
        if self.p["tick"] == "input":
            self._drain()

    def _drain(self) -> None:
        """Step to every waiting first-body input whose stamp all other bodies have reached."""
        while self.pending:
            t, stamp, pose, twist, restart = self.pending[0]
            states = {b: self.others.at(b, t) for b in self.others.names}
            missing = [b for b, s in states.items() if s is MISSING]
            if missing:
                self.pending.pop(0)
                self._reject("missing_body_input",
                             f"no input of {self.what(missing[0])} at the first body's input at "
                             f"t={t:.6f} s (before its first input, or in a gap of more than "
                             "max_stamp_gap between its inputs); that input is not answered")
                continue
            if any(s is WAIT for s in states.values()):
                return
            self.pending.pop(0)
            self.advance(t, stamp, pose, twist, restart=restart, bodies=states)
            self.others.prune(t)

    def _handle(self, t: float, stamp, pose: Pose, twist: Twist) -> None:
        fl, vel, _ = fairlead_kinematics(pose, twist, self.system.body_fairleads)
        # inputs are ordered by their own stamps: in timer mode the solver time is the clock's
        # and runs ahead of inputs that are a few ms old when they arrive
        prev = self.last_pose[0] if self.last_pose is not None else None
        st = self.system.time if self.p["tick"] == "input" else None
        ref = max((x for x in (prev, st) if x is not None), default=None)
        jump = self._stamp_jump(t, ref)
        if jump is None:
            return
        gap = jump != stamps.NEXT
        points = None
        if self.cfg.is_network:         # the lines' end B need not be on the first body
            points = fairlead_kinematics(pose, twist, self.body_points[self.first_body][0])[:2]
        if not self._plausible(t, fl, vel, gap, points, pose):
            return
        stamp = copy_stamp(stamp)
        self.last_pose = (t, pose, stamp)
        self.accepted_at = self.clock()
        self.last_fairleads = (t, *points) if points is not None else (t, fl, vel)
        if gap:
            back = jump == stamps.BACK
            self._reject("stamp_gap", f"stamp jumped {'back ' if back else ''}"
                                      f"{abs(t - ref):.3g} s (> max_stamp_gap); "
                                      "restarting from static equilibrium")
            if back:                    # a clock reset: the kept inputs are of the old time
                self._clock_reset(f"input stamps jumped back from {ref:.6f} s to {t:.6f} s")
        if self.others.names and self.p["tick"] == "input":
            self.pending.append((t, stamp, pose, twist, gap))
            while len(self.pending) > self.p["qos_depth"]:
                t_old = self.pending.pop(0)[0]
                self._reject("missing_body_input",
                             f"the first body's input at t={t_old:.6f} s waited for "
                             f"{', '.join(map(self.what, self.others.waiting_for(t_old)))} "
                             "longer than "
                             "qos_depth inputs; dropped, not answered")
            self._drain()
            return
        if gap:
            bodies = self._latest_bodies()
            if bodies is not None:
                self.advance(t, stamp, pose, twist, restart=True, bodies=bodies or None)
                return
        if self.p["tick"] == "input":
            self.advance(t, stamp, pose, twist)
        else:
            self.target = (t, stamp, pose, twist)

    def _stamp_jump(self, t: float, ref: float | None) -> str | None:
        """:func:`.stamps.classify` of the first body's stamp ``t``; None: refused (counted)."""
        now = self.now() if self.now is not None else None
        elapsed = None if self.accepted_at is None else self.clock() - self.accepted_at
        refused, self.refused_stamp = self.refused_stamp, None
        kind = stamps.classify(t, ref, self.p["max_stamp_gap"], now or None, elapsed, refused)
        if kind == stamps.BACKWARDS:
            self._reject(kind, f"stamp {t:.9f} s is not after the previous input's {ref:.9f} s")
        elif kind == stamps.TOO_FAR:
            self.refused_stamp = t
            self._reject(kind, f"stamp {t:.9f} s is {t - ref:.6g} s after the previous "
                               f"input's {ref:.9f} s (> max_stamp_gap) and ahead of the clock: "
                               "not taken unless the next input goes on from it")
        else:
            return kind
        return None

    def _clock_reset(self, why: str) -> None:
        """Time went back (input stamps or the clock): forget the other bodies' inputs kept for
        the steps of the old time (``tick: timer`` keeps only their latest: it goes on)."""
        if self.p["tick"] == "input":
            self.others.clear()
            self.pending.clear()
        self.warn(f"{why}: a clock reset; restarting from static equilibrium")

    def advance(self, t: float, stamp, pose: Pose, twist: Twist, restart: bool = False,
                bodies: dict | None = None) -> None:
        """Step (or restart) the solver to ``t``; outputs carry ``stamp`` (the input's
        stamp, unchanged). ``bodies``: the other bodies' and the coupled
        points' (pose, twist) by name."""
        coupled = None
        if self.points and bodies:
            at = [bodies.pop(n) for n in self.points]
            coupled = (np.array([s[0].position for s in at], dtype=float),
                       np.array([s[1].linear for s in at], dtype=float))
        if self.cross_lines:        # lines between two moving inputs: known only now
            poses = {self.first_body: pose, **{b: s[0] for b, s in (bodies or {}).items()}}
            points = dict(zip(self.points, coupled[0])) if coupled is not None else {}
            if self._tears(poses, points, lines=self.cross_lines):
                return
        t0 = time.perf_counter()
        try:
            if restart or not self.system.started:
                out = self.system.initialize(t, pose, twist, bodies=bodies, coupled=coupled)
            else:
                out = self.system.step(t, pose, twist, substeps=self.p["substeps"] or None,
                                       bodies=bodies, coupled=coupled)
                bad = self.absurd(out)
                if bad:
                    raise SolverDiverged(f"solver: {bad} at t={t:.6f} s")
        except SolverDiverged as exc:
            # a rollback would land on the state that diverged again: restart from static
            # equilibrium at this (accepted) pose, so that this input and the next are answered
            out = self.system.initialize(t, pose, twist, bodies=bodies, coupled=coupled)
            msg = f"{exc}; restarted from static equilibrium at t={t:.6f} s"
            self._reject("solver_diverged", msg)
            self.errors.append(msg)
            if self.absurd(out):
                return
        except (ValueError, CatenaryError) as exc:
            self._reject("non_finite", str(exc))
            return
        self.step_times.append(time.perf_counter() - t0)
        self.output_at = self.clock()
        self.status_message = "running"
        for event in out.events:            # line failures (issue 8)
            self.failures.append(event)
            self.warn(f"line failure: {event}")
        if self.t_color <= 0.0:
            self.t_color = 2.0 * float(np.max(out.fairlead_tension)) or 1.0
        self.last_out, self.current_pose, self.last_stamp = out, pose, stamp
        self.ticks += 1
        if self.on_answer is not None:
            self.on_answer(out, pose, stamp)
        if (self.ticks - 1) % self.p["publish_every"] == 0:
            self._publish(out, pose, stamp)

    def on_timer(self, stamp) -> None:
        """A timer tick at ``stamp`` (of the node clock)."""
        if self.target is None:
            return
        now = stamp_to_sec(stamp)
        if now <= 0.0:
            return
        _, _, pose, twist = self.target
        bodies = self._latest_bodies()
        if bodies is None:
            return                        # not guessed: /diagnostics names the body
        if not self.system.started or now > self.system.time:
            self.advance(now, copy_stamp(stamp), pose, twist, bodies=bodies or None)
        elif self.system.time - now > self.p["max_stamp_gap"]:     # the clock went back
            self._reject("stamp_gap", f"clock jumped back {self.system.time - now:.3g} s "
                                      "(> max_stamp_gap); restarting from static equilibrium")
            self._clock_reset(f"the clock jumped back from {self.system.time:.6f} s to "
                              f"{now:.6f} s")
            self.advance(now, copy_stamp(stamp), pose, twist, restart=True,
                         bodies=bodies or None)

    def _latest_bodies(self) -> dict | None:
        """tick timer: the other bodies at their latest input (as the first body's target),
        or None while one of them has had none."""
        bodies = {}
        for b in self.others.names:
            last = self.others.last(b)
            if last is None:
                return None
            bodies[b] = (last.pose, last.twist)
        return bodies

    # ------------------------------------------------------------------ outputs
    def _publish(self, out, pose: Pose, stamp) -> None:
        """One tick's outputs to :meth:`publish`, the markers every ``markers_every``-th."""
        self.published += 1
        names = self.system.body_names
        bodies = ((names[0], pose),) + tuple((b, self.system.body_state(b)[0])
                                             for b in names[1:]) if len(names) > 1 else ()
        self.publish(Publication(out, pose, stamp,
                                 (self.published - 1) % self.p["markers_every"] == 0, bodies,
                                 rigid_objects(self.system) if self.has_rigid else None))

    def publish(self, pub: Publication) -> None:
        """The outputs of a tick (or of a reset), to publish: the ROS layer encodes them."""

    def _say_start(self, line: str) -> None:
        """Each start's report (start_up.initial_shape): the converged default equilibrium as
        information, any other start (a relaxation, the unrelaxed profiles) as a warning."""
        (self.info if line.startswith(start_up.EQUILIBRIUM) else self.warn)(line)

    def _warm_up(self):
        """Compile the solver kernels (numba) now, not on the first input, so that no input
        waits seconds behind the compiler (and none is dropped from a full queue). Two steps
        of the node's own system, which the first input then re-initialises; returns the
        second's outputs (for the compiled output check's own warm-up)."""
        pose = Pose.from_euler(*self.cfg.initial_pose)
        self.system.step(0.0, pose)
        out = self.system.step(2.0 * self.system.dt, pose)
        self.system.reset()
        return out

    # ------------------------------------------------------------------ reset, diagnostics
    def reset(self) -> tuple[bool, str]:
        if self.last_pose is None:
            return False, "no platform pose received yet"
        t, pose, stamp = self.last_pose
        self.refused_stamp = None
        out = self.system.initialize(t, pose, Twist())
        self.last_out, self.last_stamp = out, stamp
        self.status_message = "reset"
        self._publish(out, pose, stamp)
        return True, (f"static equilibrium at t={t:.6g} s; fairlead tensions "
                      + ", ".join(f"{n}={v:.6g} N" for n, v in
                                  zip(self.names, out.fairlead_tension)))

    def waiting_bodies(self) -> list[str]:
        """The other bodies the solver waits for: with ``tick: input`` those without an input
        at the oldest waiting first-body input's stamp, else those without any input yet."""
        if self.pending:
            return self.others.waiting_for(self.pending[0][0])
        return [b for b in self.others.names if self.others.last(b) is None]

    def report(self) -> Report:
        """The solver's status for /diagnostics (level, message, values): see
        :func:`.diagnostics.report`."""
        return report(self)
