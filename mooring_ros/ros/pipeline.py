"""The mooring node's data path in ROS messages: a :class:`~mooring_ros.session.Session`
(checks, stepping, outputs; no ROS) whose inputs are decoded from messages and whose outputs
are encoded into them.

:class:`Pipeline` is shared by ``mooring_node`` (live) and ``mooring_ros replay`` (offline), so
that a bag replayed offline goes through exactly the checks and conversions of the live node.
Inputs are ROS messages; outputs are ``(topic, message)`` pairs handed to ``emit``.
"""
from __future__ import annotations

import time
from dataclasses import replace
from functools import partial
from typing import Callable

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import (PointStamped, PoseStamped, TwistStamped, Vector3Stamped,
                               WrenchStamped)
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64MultiArray

from ..core import config as cfgmod
from ..core.model import time_step
from ..core.start_up import METHODS
from ..session import PARAMS, Publication, Session
from ..session import runtime
from ..session.settings import REJECT_KINDS  # noqa: F401  (the node's names)
from . import conversions as cv
from .params import ParameterError, coerce_all

_LEVELS = [bytes([k]) for k in range(4)]      # diagnostic_msgs/DiagnosticStatus levels


def _every(topic: str) -> bool:
    return True


def body_odom_topic(name: str) -> str:
    """The topic of free body ``name``'s state (nav_msgs/Odometry), ``name`` as the system
    names it (MoorDyn's ``Body1``)."""
    return f"mooring/bodies/{name}/odom"


def check_parameters(p: dict) -> None:
    """The choices and ranges of the node's parameters (their types: ``coerce_all``)."""
    choices = {"input": ("odometry", "pose_twist"), "tick": ("input", "timer"),
               "mode": ("", "dynamic", "quasi-static"),
               "integrator": ("",) + cfgmod.INTEGRATORS,
               "start_up": ("",) + METHODS,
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


class Pipeline(Session):
    """Platform motion messages in, mooring output messages out (via ``emit``)."""

    def __init__(self, p: dict, warn: Callable[[str], None],
                 emit: Callable[[str, object], None],
                 clock: Callable[[], float] = time.monotonic,
                 info: Callable[[str], None] | None = None):
        p = coerce_all(PARAMS, p)
        check_parameters(p)
        self.emit = emit
        # which outputs to build and emit: ``wanted(topic)`` (mooring_node: the topics with a
        # subscriber, all while recording); None: all of them (replay, tests)
        self.wanted: Callable[[str], bool] | None = None
        # fill one kept message per topic instead of a new one per tick (mooring_node, whose
        # emit publishes, i.e. serialises, the message before it returns)
        self.reuse_messages = False
        self._messages: dict = {}
        super().__init__(p, warn, clock, info)
        self._force_topics = [f"mooring/fairlead_force/{n}" for n in self.names]

    def set_parameters(self, changes: dict) -> tuple[bool, str]:
        """New values of node parameters while running (issue 26 item 7): all taken, or none
        with the reason. Each is checked as at start-up (type and range: the error names the
        parameter and the value); a start-up one (``settings.RESTART``) that would change is
        refused ("needs a restart"); the runtime ones go into the session
        (:func:`mooring_ros.session.runtime.apply`). Names not in PARAMS (rclpy's own, as
        ``use_sim_time``) are not this method's."""
        ours = {k: v for k, v in changes.items() if k in PARAMS}
        try:
            p = coerce_all(PARAMS, {**self.p, **ours})
            check_parameters(p)
        except ParameterError as exc:
            return False, str(exc)
        for k in ours:
            if runtime.refusal(k) and p[k] != self.p[k]:
                return False, runtime.refusal(k)
        runtime.apply(self, {k: p[k] for k in ours if not runtime.refusal(k)})
        return True, ""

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

    # ------------------------------------------------------------------ decoding
    def on_odom(self, msg: Odometry, body: str | None = None) -> None:
        """An Odometry of the first body (``body`` None) or of the other body ``body``."""
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        v, w = msg.twist.twist.linear, msg.twist.twist.angular
        self.odometry(msg.header.stamp, msg.header.frame_id, msg.child_frame_id,
                      (p.x, p.y, p.z, q.x, q.y, q.z, q.w), (v.x, v.y, v.z, w.x, w.y, w.z), body)

    # an Odometry's fields, as conversions.odometry_fields reads them from a serialized one
    on_odom_fields = Session.odometry

    def on_twist(self, msg: TwistStamped, body: str | None = None) -> None:
        v, w = msg.twist.linear, msg.twist.angular
        self.twist(msg.header.stamp, msg.header.frame_id, (v.x, v.y, v.z), (w.x, w.y, w.z),
                   body)

    def on_pose(self, msg: PoseStamped, body: str | None = None) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        self.pose(msg.header.stamp, msg.header.frame_id, (p.x, p.y, p.z),
                  (q.x, q.y, q.z, q.w), body)

    # ------------------------------------------------------------------ encoding
    def _message(self, topic: str, cls):
        """The message to fill for ``topic``: the one kept for it with ``reuse_messages``
        (``emit`` consumes it before it returns), else None (a new one)."""
        if not self.reuse_messages:
            return None
        msg = self._messages.get(topic)
        if msg is None:
            msg = self._messages[topic] = cls()
        return msg

    def publish(self, pub: Publication) -> None:
        """The outputs of one tick to ``emit``: those ``wanted`` says someone takes (every
        one when ``wanted`` is None); the markers when the session says so."""
        out, pose, stamp = pub.out, pub.pose, pub.stamp
        want = self.wanted or _every
        frame = self.p["platform_frame"] if self.body_axes else self.p["world_frame"]
        wf = self.p["world_frame"]
        L = self.system.topology
        msg = self._message
        if want("mooring/wrench"):
            self.emit("mooring/wrench", cv.wrench_msg(
                out, pose, frame, self.body_axes, stamp, msg("mooring/wrench", WrenchStamped)))
        for b, (name, pb) in enumerate(pub.bodies):    # one wrench per body (issue 8)
            topic = f"mooring/wrench/{name}"
            if not want(topic):
                continue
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
        rigid = pub.rigid
        if pub.markers and want("mooring/markers"):
            self.emit("mooring/markers", cv.markers_msg(out, L.first, L.last, wf, self.t_color,
                                                        stamp, rigid.cylinders if rigid else ()))
        if want("mooring/nodes"):
            self.emit("mooring/nodes", cv.nodes_msg(out, L.first, L.last, L.node_line, wf,
                                                    stamp, msg("mooring/nodes", PointCloud2),
                                                    rigid.rods if rigid else ()))
        for name, bpose, btwist in (rigid.bodies if rigid else ()):   # free bodies (issue 23)
            topic = body_odom_topic(name)
            if want(topic):
                self.emit(topic, cv.odometry_msg(bpose, btwist, wf, name, stamp,
                                                 msg(topic, Odometry)))
        if want("mooring/wave_elevation"):
            self.emit("mooring/wave_elevation", cv.wave_elevation_msg(
                out, pose, wf, stamp, msg("mooring/wave_elevation", PointStamped)))

    def diagnostics(self, stamp) -> DiagnosticArray:
        """The session's :meth:`~mooring_ros.session.Session.report` at ``stamp``."""
        r = self.report()
        msg = DiagnosticArray()
        msg.header.stamp = stamp
        msg.status = [cv.status("mooring_ros: solver", _LEVELS[r.level], r.message, r.values)]
        return msg
