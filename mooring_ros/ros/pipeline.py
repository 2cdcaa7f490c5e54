"""The mooring node's data path without rclpy's Node: checks inputs, steps, builds outputs.

:class:`Pipeline` is shared by ``mooring_node`` (live) and ``mooring_ros replay`` (offline), so
that a bag replayed offline goes through exactly the checks and conversions of the live node.
Inputs are ROS messages; outputs are ``(topic, message)`` pairs handed to ``emit``.
"""
from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field, replace
from functools import partial
from typing import Callable

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import (PointStamped, PoseStamped, TwistStamped, Vector3Stamped,
                               WrenchStamped)
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64MultiArray

from ..core import config as cfgmod
from ..core import plausibility
from ..core.catenary import CatenaryError
from ..core.kinematics import Pose, Twist, fairlead_kinematics
from ..core.model import time_step
from ..core.system import MooringSystem, SolverDiverged
from . import conversions as cv
from .body_inputs import MISSING, WAIT, BodyInput, BodyInputs
from .drops import SequenceGaps
from .params import ParameterError, coerce_all

_ROS_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")

REJECT_KINDS = ("non_finite", "bad_quaternion", "bad_stamp", "wrong_frame", "stamp_backwards",
                "stamp_gap", "missing_twist", "tearing_pose", "below_seabed", "above_water",
                "implausible_speed", "implausible_acceleration", "solver_diverged",
                "missing_body_input")


def _every(topic: str) -> bool:
    return True


@dataclass
class Counters:
    counts: dict = field(default_factory=lambda: {k: 0 for k in REJECT_KINDS})
    logged: set = field(default_factory=set)


PARAMS = {
    # name: (default, description)
    "config": ("", "mooring YAML path, or the name of a shipped config (required)"),
    "input": ("odometry", "odometry (nav_msgs/Odometry on platform/odom) or pose_twist "
                          "(PoseStamped on platform/pose + TwistStamped on platform/twist)"),
    "world_frame": ("world", "frame id of the world (REP-103, z up, still water level at 0)"),
    "platform_frame": ("platform", "frame id of the platform body"),
    "tick": ("input", "input: advance exactly to each input stamp and answer it; "
                      "timer: advance at `rate` Hz on the node clock from the latest input"),
    "rate": (20.0, "timer tick rate, Hz"),
    "mode": ("", "dynamic or quasi-static ('' = the config's solver.mode)"),
    "integrator": ("", "central_difference, rkn, abm or rk4 ('' = the config's)"),
    "dt": (None, "internal solver step, s (unset = the config's solver.dt; 0 = automatic, "
                 "from 0.8 of the stable limit, as solver.dt 0 and simulate --dt 0)"),
    "substeps": (0, "at least this many integrator steps per tick (0 = as many as dt needs)"),
    "publish_every": (1, "publish outputs every N-th tick"),
    "markers_every": (5, "publish mooring/markers every N-th published tick (building them "
                         "costs more than the solver step; RViz needs no 100 Hz)"),
    "qos_depth": (100, "history depth of every publisher and subscription"),
    "qos_reliability": ("reliable", "reliable or best_effort"),
    "wrench_axes": ("platform", "platform: wrench in platform axes (frame platform_frame); "
                                "world: world-aligned axes (frame world_frame); the moment is "
                                "about the platform origin in both"),
    "input_timeout": (2.0, "/diagnostics says STALE after this long without any input (s, wall "
                           "clock; 0 = never)"),
    "max_stamp_gap": (1.0, "an input stamp further than this after the last (s) restarts from "
                           "static equilibrium"),
    "quaternion_tolerance": (0.01, "largest accepted | |q| - 1 | of an input orientation"),
    "twist_timeout": (0.1, "pose_twist: a twist older than this (s) than its pose is missing"),
    "breaking_strain": (0.05, "reject poses that would stretch a line taut beyond this strain; "
                              "a tension beyond EA times it is a solver divergence"),
    "max_fairlead_speed": (20.0, "reject an input whose implied fairlead speed (m/s) is beyond "
                                 "this: its twist, or the mean speed from the previous input"),
    "max_fairlead_acceleration": (200.0, "reject an input whose implied fairlead acceleration "
                                         "(m/s^2) along the solver's path from the previous "
                                         "input is beyond this"),
    "max_fairlead_height": (30.0, "reject an input that puts a fairlead higher than this above "
                                  "the still water level, m (below the seabed is always "
                                  "rejected)"),
    "tension_color_max": (0.0, "tension at the red end of the marker colours, N (0 = twice the "
                               "largest static fairlead tension)"),
    "gc": ("default", "Python's garbage collector: default (Python's own, which may pause "
                      "any tick) or between_ticks (after start-up the heap is frozen and "
                      "automatic collection off; the young objects are collected after each "
                      "tick's outputs, the rest with each /diagnostics report)"),
    "cpu_affinity": (None, "pin the node's process to these CPUs: a CPU number (1), a list "
                           "([0, 1]) or a string ('0,1'); unset = any"),
    "record_path": ("", "record the run to this rosbag2 (MCAP) directory ('' = off)"),
    "rerun": ("", "log live to Rerun: '' = off, 'spawn' (a local viewer), 'connect' (a viewer "
                  "already running on this machine) or a .rrd file path"),
}


class Pipeline:
    """Platform motion messages in, mooring output messages out (via ``emit``)."""

    def __init__(self, p: dict, warn: Callable[[str], None],
                 emit: Callable[[str, object], None],
                 clock: Callable[[], float] = time.monotonic):
        p = coerce_all(PARAMS, p)
        self._check_parameters(p)
        self.p = p
        self.warn, self.emit = warn, emit
        self.clock = clock                      # wall time (s) for staleness
        self.last_input_at: float | None = None
        self.gaps: dict[str, SequenceGaps] = {}
        cfg = cfgmod.load_config(p["config"])
        cfg = cfg.overridden(mode=p["mode"] or None, integrator=p["integrator"] or None,
                             dt=p["dt"])
        self.cfg = cfg
        self.system = MooringSystem(cfg)
        self.names = self.system.names
        warm = self._warm_up()
        self.counters = Counters()
        self.last_pose: tuple[float, Pose, TimeMsg] | None = None
        self.last_twist: tuple[float, TwistStamped] | None = None
        self.target: tuple[float, TimeMsg, Pose, Twist] | None = None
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
        self.last_stamp: TimeMsg | None = None     # the stamp of last_out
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
        self.twists: dict[str, tuple[float, TwistStamped]] = {}   # pose_twist, other bodies
        # network lines between two different moving inputs (a shared line between two bodies):
        # their tearing check needs both inputs at one stamp, so it is made at the step
        self.cross_lines = plausibility.cross_lines(cfg) if cfg.is_network else []
        self.pending: list[tuple] = []    # tick input: first-body inputs waiting for the others
        self.on_answer: Callable | None = None   # (out, pose, stamp) of every answered input
        # which outputs to build and emit: ``wanted(topic)`` (mooring_node: the topics with a
        # subscriber, all while recording); None: all of them (replay, tests)
        self.wanted: Callable[[str], bool] | None = None
        # fill one kept message per topic instead of a new one per tick (mooring_node, whose
        # emit publishes, i.e. serialises, the message before it returns)
        self.reuse_messages = False
        self._messages: dict = {}
        self._force_topics = [f"mooring/fairlead_force/{n}" for n in self.names]
        self._fairlead_labels = [f"line {n!r}: fairlead" for n in self.names]
        # classic lines (fixed anchors, end B on the body): the plausibility checks in one
        # compiled call (plausibility.classic_ok), the Python ones only to say why
        self._classic = None if cfg.is_network else (
            np.array([ln.anchor for ln in cfg.lines], dtype=float),
            np.array([ln.length for ln in cfg.lines], dtype=float))
        # the compiled checks compiled (or loaded from numba's cache) now, as the solver's
        self._absurd(warm)
        if self._classic is not None:
            fl = np.array([ln.fairlead for ln in cfg.lines], dtype=float)
            self._classic_ok(fl, np.zeros_like(fl), True, (-1.0, fl, np.zeros_like(fl)), 0.0)

    def _classic_ok(self, fl, vel, prev: bool, last: tuple, t: float) -> bool:
        p = self.p
        return plausibility.classic_ok(
            fl, vel, *self._classic, float(p["breaking_strain"]),
            float(self.cfg.environment.depth), float(p["max_fairlead_height"]), prev,
            float(last[0]), last[1], last[2], float(t), float(p["max_fairlead_speed"]),
            float(p["max_fairlead_acceleration"]))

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

    # ------------------------------------------------------------------ parameters
    @staticmethod
    def _check_parameters(p: dict) -> None:
        choices = {"input": ("odometry", "pose_twist"), "tick": ("input", "timer"),
                   "mode": ("", "dynamic", "quasi-static"),
                   "integrator": ("",) + cfgmod.INTEGRATORS,
                   "qos_reliability": ("reliable", "best_effort"),
                   "wrench_axes": ("platform", "world"), "gc": ("default", "between_ticks")}
        for k, allowed in choices.items():
            if p[k] not in allowed:
                raise ParameterError(f"parameter {k}: must be one of "
                                     f"{', '.join(a or repr(a) for a in allowed)}, got {p[k]!r}")
        if not p["config"]:
            raise ParameterError("parameter config: required (a mooring YAML or a shipped name)")
        # types (and finiteness) are checked by coerce_all; here the ranges
        for k in ("rate", "max_stamp_gap", "quaternion_tolerance", "twist_timeout",
                  "breaking_strain", "max_fairlead_speed", "max_fairlead_acceleration",
                  "max_fairlead_height"):
            if not p[k] > 0.0:
                raise ParameterError(f"parameter {k}: must be > 0, got {p[k]!r}")
        for k in ("publish_every", "qos_depth", "markers_every"):
            if not p[k] >= 1:
                raise ParameterError(f"parameter {k}: must be an integer >= 1, got {p[k]!r}")
        if p["dt"] is not None:         # unset: the config's; 0: automatic
            p["dt"] = time_step(p["dt"], "parameter dt", text=False, error=ParameterError)
        for k in ("substeps", "tension_color_max", "input_timeout"):
            if p[k] < 0:
                raise ParameterError(f"parameter {k}: must be >= 0, got {p[k]!r}")

    # ------------------------------------------------------------------ input
    def frame_of(self, body: str | None) -> str:
        """The frame id of a body: ``platform_frame`` for the first, else the body's name."""
        return self.p["platform_frame"] if body in (None, self.first_body) else body

    def inputs(self) -> list[tuple[str, type, Callable]]:
        """(topic, message class, handler) of every input: the first body on ``platform/...``,
        each other body and each coupled point on ``<name>/odom`` or ``<name>/pose`` +
        ``<name>/twist`` (the handlers' ``body`` keyword is the name)."""
        out = []
        for b in [None] + self.others.names:
            base = "platform" if b is None else b
            if self.p["input"] == "odometry":
                out.append((f"{base}/odom", Odometry, partial(self.on_odom, body=b)))
            else:
                out += [(f"{base}/pose", PoseStamped, partial(self.on_pose, body=b)),
                        (f"{base}/twist", TwistStamped, partial(self.on_twist, body=b))]
        return out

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

    def _reject(self, kind: str, detail: str) -> None:
        self.counters.counts[kind] += 1
        if kind not in self.counters.logged:
            self.counters.logged.add(kind)
            self.warn(f"input {kind}: {detail} (logged once; counted on /diagnostics)")

    def _stamp(self, stamp) -> float | None:
        """Seconds of a valid builtin_interfaces/Time (nanosec < 1e9), else None (rejected)."""
        if not 0 <= stamp.nanosec < 1_000_000_000:
            self._reject("bad_stamp", f"stamp nanosec {stamp.nanosec} is not in [0, 1e9)")
            return None
        return cv.stamp_to_sec(stamp)

    def _frame(self, what: str, frame_id: str, allowed: tuple[str, ...]) -> bool:
        """No tf lookup: an input in another frame than the configured ones is rejected."""
        if frame_id in allowed:
            return True
        self._reject("wrong_frame", f"{what} {frame_id!r} is not "
                                    + " or ".join(repr(a) for a in allowed)
                                    + " (world_frame/platform_frame parameters)")
        return False

    def on_odom(self, msg: Odometry, body: str | None = None) -> None:
        """An Odometry of the first body (``body`` None) or of the other body ``body``."""
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        v, w = msg.twist.twist.linear, msg.twist.twist.angular
        self.on_odom_fields(msg.header.stamp, msg.header.frame_id, msg.child_frame_id,
                            (p.x, p.y, p.z, q.x, q.y, q.z, q.w), (v.x, v.y, v.z, w.x, w.y, w.z),
                            body)

    def on_odom_fields(self, stamp, frame_id: str, child_frame_id: str, pose: tuple,
                       twist: tuple, body: str | None = None) -> None:
        """:meth:`on_odom` of an Odometry's fields (stamp, frame ids, the pose's position and
        orientation x y z w, the twist's linear and angular parts), as
        :func:`conversions.odometry_fields` reads them from a serialized message."""
        self.last_input_at = self.clock()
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
                    cv.twist_from_values(twist[:3], twist[3:], pose))   # child frame = body

    def on_twist(self, msg: TwistStamped, body: str | None = None) -> None:
        self.last_input_at = self.clock()
        t = self._stamp(msg.header.stamp)
        if t is None:
            return
        if not self._frame("twist frame_id", msg.header.frame_id,
                           (self.p["world_frame"], self.frame_of(body))):
            return
        tw = msg.twist
        vals = [tw.linear.x, tw.linear.y, tw.linear.z, tw.angular.x, tw.angular.y, tw.angular.z]
        if not np.all(np.isfinite(vals)):
            self._reject("non_finite", f"twist at t={t:.6g} has {vals}")
            return
        if body in (None, self.first_body):
            self.last_twist = (t, msg)
        else:
            self.twists[body] = (t, msg)

    def on_pose(self, msg: PoseStamped, body: str | None = None) -> None:
        self.last_input_at = self.clock()
        t = self._stamp(msg.header.stamp)
        if t is None:
            return
        if not self._frame("pose frame_id", msg.header.frame_id, (self.p["world_frame"],)):
            return
        pose = cv.pose_from_msg(msg.pose)
        if not self._finite(pose, None):
            return
        pose = self._normalised(pose)
        if pose is None:
            return
        twist = None
        first = body in (None, self.first_body)
        last_twist = self.last_twist if first else self.twists.get(body)
        if last_twist is not None and abs(last_twist[0] - t) <= self.p["twist_timeout"]:
            m = last_twist[1]
            in_world = m.header.frame_id == self.p["world_frame"]
            twist = cv.twist_from_msg(m.twist, None if in_world else pose)
        else:
            if first:
                prev = self.last_pose
            else:
                last = self.others.last(body)
                prev = (last.t, last.pose) if last is not None else None
            if prev is not None and t > prev[0]:
                twist = cv.finite_difference_twist(prev[1], prev[0], pose, t)
            else:
                twist = Twist()
            self._reject("missing_twist", f"no twist within {self.p['twist_timeout']} s of the "
                                          f"pose at t={t:.6g}" + ("" if first else
                                                                  f" ({self.what(body)})")
                         + "; using finite differences of pose")
        self._route(body, t, msg.header.stamp, pose, twist)

    def _route(self, body: str | None, t: float, stamp, pose: Pose, twist: Twist) -> None:
        if body in (None, self.first_body):
            self._handle(t, stamp, pose, twist)
        else:
            self._follow(body, t, pose, twist)

    def _finite(self, pose: Pose, twist) -> bool:
        vals = list(pose.position) + list(pose.orientation)
        if twist is not None:
            vals += [twist.linear.x, twist.linear.y, twist.linear.z,
                     twist.angular.x, twist.angular.y, twist.angular.z]
        if not np.all(np.isfinite(vals)):
            self._reject("non_finite", f"platform motion has non-finite values {vals}")
            return False
        return True

    def _normalised(self, pose: Pose) -> Pose | None:
        n = float(np.linalg.norm(pose.orientation))
        if abs(n - 1.0) > self.p["quaternion_tolerance"]:
            self._reject("bad_quaternion", f"orientation norm {n:.6g} is not 1 within "
                                           f"{self.p['quaternion_tolerance']}")
            return None
        return Pose(np.asarray(pose.position), np.asarray(pose.orientation) / n)

    def _plausible(self, t: float, fl: np.ndarray, vel: np.ndarray, gap: bool,
                   points=None, pose: Pose | None = None) -> bool:
        """Physically plausible for a floating body (core.plausibility); else rejected.
        ``points``: for a network, (positions, velocities) of the first body's own points,
        which the water-column and rate checks then take instead of the lines' end B; the
        tearing check then takes the lines between the first body (``pose``) and fixed points."""
        if points is None and self._classic is not None:
            prev = not (self.last_pose is None or gap)
            last = self.last_fairleads if prev else (t, fl, vel)
            if self._classic_ok(fl, vel, prev, last, t):
                return True           # (else the checks below say why)
        if points is not None:
            if self._tears({self.first_body: pose}):
                return False
        else:
            reason = plausibility.tearing(self.cfg, fl, self.p["breaking_strain"])
            if reason:
                self._reject("tearing_pose", reason)
                return False
        if points is None:
            kind, reason = plausibility.water_column(self.cfg, fl, self.p["max_fairlead_height"])
            labels = self._fairlead_labels
        else:
            fl, vel = points
            labels = self.body_points[self.first_body][1]
            kind, reason = plausibility.points_in_water(self.cfg.environment.depth, fl, labels,
                                                        self.p["max_fairlead_height"])
        if kind:
            self._reject(kind, reason)
            return False
        if self.last_pose is None or gap:
            return True
        return self._rates_ok(*self.last_fairleads, t, fl, vel, labels)

    def _tears(self, poses: dict, coupled: dict | None = None, lines=None) -> bool:
        """The tearing check of the network lines whose ends are known from ``poses`` (body ->
        Pose) and ``coupled`` (point -> xyz) and fixed points (``lines``: only those); a line
        that would tear is rejected (``tearing_pose``)."""
        ends = plausibility.line_ends(self.cfg, poses, coupled)
        reason = plausibility.tearing(self.cfg, None, self.p["breaking_strain"], ends, lines)
        if reason:
            self._reject("tearing_pose", reason)
        return bool(reason)

    def _rates_ok(self, t0, fl0, vel0, t, fl, vel, labels: list[str]) -> bool:
        """The speed and acceleration checks from the previous accepted input to this one."""
        if len(fl) == 0:
            return True
        speed, acc = plausibility.fairlead_rates(t0, fl0, vel0, t, fl, vel)
        for kind, v, limit, unit in (("implausible_speed", speed, "max_fairlead_speed", "m/s"),
                                     ("implausible_acceleration", acc,
                                      "max_fairlead_acceleration", "m/s^2")):
            j = int(np.argmax(v))
            if v[j] > self.p[limit]:
                self._reject(kind, f"{labels[j]} {v[j]:.4g} {unit} from the input at "
                                   f"t={t0:.6f} s to t={t:.6f} s, beyond {limit} = "
                                   f"{self.p[limit]:g}")
                return False
        return True

    def _follow(self, body: str, t: float, pose: Pose, twist: Twist) -> None:
        """An input of a body after the first or of a coupled point (its position the pose's,
        its velocity the twist's linear part): checked as the first body's (stamps, tearing,
        water column, rates from its own previous input), kept, and matched to waiting
        steps."""
        last = self.others.last(body)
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
                                                    self.p["max_fairlead_height"])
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
        if ref is not None and t <= ref:
            self._reject("stamp_backwards", f"stamp {t:.9f} s is not after the previous "
                                            f"input's {ref:.9f} s")
            return
        gap = ref is not None and t - ref > self.p["max_stamp_gap"]
        points = None
        if self.cfg.is_network:         # the lines' end B need not be on the first body
            points = fairlead_kinematics(pose, twist, self.body_points[self.first_body][0])[:2]
        if not self._plausible(t, fl, vel, gap, points, pose):
            return
        stamp = cv.copy_stamp(stamp)
        self.last_pose = (t, pose, stamp)
        self.last_fairleads = (t, *points) if points is not None else (t, fl, vel)
        if gap:
            self._reject("stamp_gap", f"stamp jumped {t - ref:.3g} s (> max_stamp_gap); "
                                      "restarting from static equilibrium")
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

    # ------------------------------------------------------------------ stepping
    def advance(self, t: float, stamp, pose: Pose, twist: Twist, restart: bool = False,
                bodies: dict | None = None) -> None:
        """Step (or restart) the solver to ``t``; outputs carry ``stamp`` (the input's
        builtin_interfaces/Time, unchanged). ``bodies``: the other bodies' and the coupled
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
                bad = self._absurd(out)
                if bad:
                    raise SolverDiverged(f"solver: {bad} at t={t:.6f} s")
        except SolverDiverged as exc:
            # a rollback would land on the state that diverged again: restart from static
            # equilibrium at this (accepted) pose, so that this input and the next are answered
            out = self.system.initialize(t, pose, twist, bodies=bodies, coupled=coupled)
            msg = f"{exc}; restarted from static equilibrium at t={t:.6f} s"
            self._reject("solver_diverged", msg)
            self.errors.append(msg)
            if self._absurd(out):
                return
        except (ValueError, CatenaryError) as exc:
            self._reject("non_finite", str(exc))
            return
        self.step_times.append(time.perf_counter() - t0)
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

    def _absurd(self, out) -> str:
        """Why outputs must not be published (non-finite, or a tension beyond EA x
        breaking_strain), else ''."""
        if plausibility.outputs_ok(out.force, out.moment, out.fairlead_tension,
                                   out.anchor_tension, out.nodes, out.segment_tension,
                                   self.max_tension):
            return ""
        for name in ("force", "moment", "fairlead_tension", "anchor_tension", "nodes",
                     "segment_tension"):
            if not np.isfinite(getattr(out, name)).all():
                return f"non-finite {name}"
        T = np.maximum(out.fairlead_tension, out.anchor_tension)
        j = int(np.argmax(T / self.max_tension))
        if T[j] > self.max_tension[j]:
            return (f"line {self.names[j]!r}: tension {T[j]:.4g} N beyond EA x breaking_strain "
                    f"= {self.max_tension[j]:.4g} N")
        return ""

    def on_timer(self, stamp) -> None:
        """A timer tick at ``stamp`` (builtin_interfaces/Time of the node clock)."""
        if self.target is None:
            return
        now = cv.stamp_to_sec(stamp)
        if now <= 0.0:
            return
        _, _, pose, twist = self.target
        bodies = self._latest_bodies()
        if bodies is None:
            return                        # not guessed: /diagnostics names the body
        if not self.system.started or now > self.system.time:
            self.advance(now, cv.copy_stamp(stamp), pose, twist, bodies=bodies or None)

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

    def _message(self, topic: str, cls):
        """The message to fill for ``topic``: the one kept for it with ``reuse_messages``
        (``emit`` consumes it before it returns), else None (a new one)."""
        if not self.reuse_messages:
            return None
        msg = self._messages.get(topic)
        if msg is None:
            msg = self._messages[topic] = cls()
        return msg

    def _publish(self, out, pose: Pose, stamp) -> None:
        """The outputs of one tick to ``emit``: those ``wanted`` says someone takes (every
        one when ``wanted`` is None); the markers every ``markers_every``-th published tick."""
        want = self.wanted or _every
        frame = self.p["platform_frame"] if self.body_axes else self.p["world_frame"]
        wf = self.p["world_frame"]
        L = self.system.topology
        msg = self._message
        if want("mooring/wrench"):
            self.emit("mooring/wrench", cv.wrench_msg(
                out, pose, frame, self.body_axes, stamp, msg("mooring/wrench", WrenchStamped)))
        bodies = self.system.body_names
        if len(bodies) > 1:        # one wrench per body, named by body (issue 8)
            for b, name in enumerate(bodies):
                topic = f"mooring/wrench/{name}"
                if not want(topic):
                    continue
                pb = pose if b == 0 else self.system.body_state(name)[0]
                ob = replace(out, force=out.body_force[b], moment=out.body_moment[b])
                fb = (self.p["platform_frame"] if b == 0 else name) if self.body_axes else wf
                self.emit(topic, cv.wrench_msg(ob, pb, fb, self.body_axes, stamp,
                                               msg(topic, WrenchStamped)))
        if want("mooring/tensions"):
            self.emit("mooring/tensions", cv.tensions_msg(
                out, self.names, msg("mooring/tensions", Float64MultiArray)))
        for j, topic in enumerate(self._force_topics):
            if want(topic):
                self.emit(topic, cv.fairlead_force_msg(out, j, wf, stamp,
                                                       msg(topic, Vector3Stamped)))
        self.published = getattr(self, "published", 0) + 1
        if (self.published - 1) % self.p["markers_every"] == 0 and want("mooring/markers"):
            self.emit("mooring/markers", cv.markers_msg(out, L.first, L.last, wf, self.t_color,
                                                        stamp))
        if want("mooring/nodes"):
            self.emit("mooring/nodes", cv.nodes_msg(out, L.first, L.last, L.node_line, wf,
                                                    stamp, msg("mooring/nodes", PointCloud2)))
        if want("mooring/wave_elevation"):
            self.emit("mooring/wave_elevation", cv.wave_elevation_msg(
                out, pose, wf, stamp, msg("mooring/wave_elevation", PointStamped)))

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

    def diagnostics(self, stamp) -> DiagnosticArray:
        now = time.monotonic()
        w0, s0 = self.rtf_window
        st = self.system.time
        if s0 is not None and st is not None and now > w0:
            self.rtf = (st - s0) / (now - w0)
        self.rtf_window = (now, st)
        steps = self.step_times
        self.step_times = []
        values = {"sim_time": f"{st:.6f}" if st is not None else "none",
                  "real_time_factor": f"{self.rtf:.3f}",
                  "step_time_ms_mean": f"{1e3 * np.mean(steps):.3f}" if steps else "nan",
                  "step_time_ms_max": f"{1e3 * np.max(steps):.3f}" if steps else "nan",
                  "ticks": self.ticks, "solver_steps": self.system.steps,
                  "solver_dt": f"{self.system.dt:.4g}",
                  "accuracy_estimate": f"{self.system.error_estimate:.3g}",
                  "accuracy_tolerance": f"{self.system.tolerance:g}",
                  "accuracy_exceeded": self.system.accuracy_exceeded}
        for k, v in self.counters.counts.items():
            values[f"rejected.{k}"] = v
        if self.last_out is not None:
            for n, v in zip(self.names, self.last_out.fairlead_tension):
                values[f"fairlead_tension.{n}"] = f"{v:.6g}"
            uplift = [n for n, u in zip(self.names, self.last_out.anchor_uplift) if u]
            if uplift:
                values["anchor_uplift"] = ",".join(uplift)
        values["line_failures"] = len(self.failures)
        for i, e in enumerate(self.failures):
            values[f"line_failure.{i + 1}"] = e
        values["dropped_inputs"] = self.dropped
        waiting = self.waiting_bodies()
        if self.others.names:
            for b in self.others.names:
                last = self.others.last(b)
                key = "point" if b in self.points else "body"
                values[f"{key}.{b}.inputs"] = self.others.received[b]
                values[f"{key}.{b}.last_input"] = f"{last.t:.6f}" if last is not None else "none"
            values["waiting_for_bodies"] = ",".join(waiting)
            values["waiting_inputs"] = len(self.pending)
        age = None if self.last_input_at is None else self.clock() - self.last_input_at
        values["input_age"] = f"{age:.3f}" if age is not None else "none"
        timeout = self.p["input_timeout"]
        level, message = DiagnosticStatus.OK, self.status_message
        if self.errors:                        # ERROR once, for the report after a divergence
            level, message = DiagnosticStatus.ERROR, self.errors[-1]
            self.errors = []
        elif timeout > 0 and age is not None and age > timeout:
            level = DiagnosticStatus.STALE
            message = f"stale: no platform motion for {age:.1f} s (input_timeout {timeout:g} s)"
        elif waiting and (self.last_pose is not None or self.ticks):
            level = DiagnosticStatus.WARN
            topic = "odom" if self.p["input"] == "odometry" else "pose"
            message = ("waiting for platform motion of " + ", ".join(
                f"{self.what(b)} ({b}/{topic})" for b in waiting) + ": the first body's inputs "
                "are not answered until every body and coupled point has one at their stamp")
        elif any(self.counters.counts.values()) or self.dropped or self.failures:
            level = DiagnosticStatus.WARN
            if self.failures:
                message = f"line failure: {self.failures[-1]}"
        if (self.system.accuracy_exceeded > self._exceeded_seen
                and level in (DiagnosticStatus.OK, DiagnosticStatus.WARN)):
            # the step control could not meet solver.tolerance (a fixed dt, or the finest step)
            level = DiagnosticStatus.WARN
            message = (f"{message}; accuracy: error estimate {self.system.error_estimate:.3g} "
                       f"above solver.tolerance {self.system.tolerance:g} in "
                       f"{self.system.accuracy_exceeded - self._exceeded_seen} checks")
        self._exceeded_seen = self.system.accuracy_exceeded
        msg = DiagnosticArray()
        msg.header.stamp = stamp
        msg.status = [cv.status("mooring_ros: solver", level, message, values)]
        return msg
