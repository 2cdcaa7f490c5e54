"""``mooring_node``: the mooring simulator as a ROS 2 node.

Platform motion in (nav_msgs/Odometry, or PoseStamped + TwistStamped; with several bodies one
input per body, and one per coupled point), loads out (wrench, per body too, tensions, fairlead
forces, markers, node cloud, diagnostics; the free bodies' odometry). The data path is
:class:`~mooring_ros.ros.pipeline.Pipeline` (shared with the offline replay), and all physics is
the core's :class:`~mooring_ros.core.system.MooringSystem`; this module only wires them to
rclpy publishers, subscriptions, timers and the reset service, and records when asked.
"""
from __future__ import annotations

import gc
import os
import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PointStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy._rclpy_pybind11 import RCLError
from rclpy.clock import Clock as RosClock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger
from visualization_msgs.msg import MarkerArray

from ..core import config as cfgmod
from ..core.catenary import CatenaryError
from ..core.system import StabilityError
from ..bag import BagError
from .bag import RosBagWriter, type_name
from . import conversions as cv
from .conversions import status
from .params import declare, help_text
from .pipeline import PARAMS, ParameterError, Pipeline, body_odom_topic
from .process import InputExecutor, run_node
from .topic_types import TypeWatch

__all__ = ["MooringNode", "PARAMS", "main"]


class MooringNode(Node):
    def __init__(self, **kwargs):
        super().__init__("mooring_node", **kwargs)
        p = declare(self, PARAMS)
        if p["cpu_affinity"] not in (None, ""):
            os.sched_setaffinity(0, cpu_set(p["cpu_affinity"]))
        self.recorder = None
        self.record_error = ""           # why recording stopped (ERROR on /diagnostics)
        self.rerun = None
        self.pubs = {}
        self.pipe = Pipeline(p, self.get_logger().warn, self._emit,
                             info=self.get_logger().info)
        self.names = self.pipe.names
        self.pipe.now = self._now        # a stamp far ahead of it is refused (issue 26.8)
        qos = QoSProfile(depth=int(p["qos_depth"]), reliability=(
            ReliabilityPolicy.BEST_EFFORT if p["qos_reliability"] == "best_effort"
            else ReliabilityPolicy.RELIABLE))
        types = output_types(self.pipe.system)
        self.pubs = {topic: self.create_publisher(cls, topic, qos) for topic, cls in types.items()}
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        inputs = {}
        for topic, cls, handler in self.pipe.inputs():   # platform/..., and <body>/... each
            raw = cls is Odometry        # read from the serialized message (see _in)
            self.create_subscription(cls, topic, self._in(topic, handler, raw), qos, raw=raw)
            inputs[topic] = cls
        if self.get_parameter("use_sim_time").value:
            inputs["/clock"] = Clock       # (rclpy's time source subscribes to it)
        self.types = TypeWatch(self, inputs, self.get_logger().warn)   # checked at 1 Hz
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.add_on_set_parameters_callback(self._on_set_parameters)   # (after declare)
        if p["tick"] == "timer":
            self.create_timer(1.0 / p["rate"], self._on_timer)
        # on the wall clock (steady): a report even while /clock stands still or jumps back
        # (a stall, issue 26.9; STALE is wall time too)
        self.create_timer(1.0, self._publish_diagnostics,
                          clock=RosClock(clock_type=ClockType.STEADY_TIME))
        if p["record_path"]:
            try:
                self.recorder = RosBagWriter(p["record_path"])
            except BagError as exc:
                self._recording_failed(f"{exc}; not recording, the simulation goes on")
        if self.recorder is not None:
            from ..core.config import config_path
            self.recorder.add_config(config_path(p["config"]).read_bytes())
            self.recorder.add_sea(self.pipe.system.sea, self.pipe.cfg)
            if self.get_parameter("use_sim_time").value:
                # as deep as the inputs' queue: a node behind its inputs records every clock
                self.create_subscription(Clock, "/clock", self._record_clock, qos)
        self.rerun = self._start_rerun(p["rerun"]) if p["rerun"] else None
        # build and publish only the outputs someone takes: every one while recording (or
        # logging to Rerun), else those with a subscriber (the QoS is volatile: a message
        # published without one reaches nobody); each filled in a message kept per topic
        self.pipe.wanted = self._wanted
        self.pipe.reuse_messages = True
        self.gc_between_ticks = p["gc"] == "between_ticks"
        if self.gc_between_ticks:
            # what start-up made (rclpy, numpy, the compiled kernels, the system) stays; no
            # collection starts inside a tick (see _in and _publish_diagnostics)
            gc.collect()
            gc.freeze()
            gc.disable()
        cfg = self.pipe.cfg
        self.get_logger().info(
            f"mooring_node: {cfg.name}, {len(self.names)} lines, mode {cfg.solver.mode}, "
            f"integrator {cfg.solver.integrator}, dt {self.pipe.system.dt:.3g} s, input "
            f"{p['input']}, tick {p['tick']}"
            + (f", recording to {p['record_path']}" if p["record_path"] else ""))

    def _start_rerun(self, target: str):
        """Live Rerun logging; its viewer/server is only ever local (loopback)."""
        try:
            import rerun as rr

            from ..core.config import config_path
            from ..viz.rerun_view import RerunLogger, config_names_depth
        except ImportError as exc:
            self.get_logger().error(f"parameter rerun: rerun-sdk is not installed ({exc})")
            return None
        rr.init("mooring_ros", spawn=False)
        if target == "spawn":
            rr.spawn()
        elif target == "connect":
            rr.connect_grpc("rerun+http://127.0.0.1:9876/proxy")
        else:
            rr.save(target)
        names, depth = config_names_depth(config_path(self.pipe.p["config"]).read_bytes())
        return RerunLogger(rr, names, depth, sea=self.pipe.system.sea)

    def _record(self, topic: str, msg, stamp=None) -> None:
        if stamp is None:
            stamp = getattr(getattr(msg, "header", None), "stamp", None)
        if self.rerun is not None:
            t = stamp.sec * 1_000_000_000 + stamp.nanosec if stamp is not None else 0
            self.rerun.log("/" + topic.lstrip("/"), type_name(msg), msg, t)
        if self.recorder is None:
            return
        if stamp is None:
            stamp = getattr(getattr(msg, "header", None), "stamp", None)
        t_ns = (stamp.sec * 1_000_000_000 + stamp.nanosec) if stamp is not None else \
            self.get_clock().now().nanoseconds
        try:
            self.recorder.write("/" + topic.lstrip("/"), msg, t_ns)
        except BagError as exc:        # a full disk or lost path: stop recording, keep running
            self._recording_failed(f"{exc}; recording stopped, the simulation goes on")

    def _recording_failed(self, message: str) -> None:
        self.get_logger().error(message)
        self.record_error = message
        if self.recorder is not None:
            try:
                self.recorder.close()
            except OSError:
                pass
            self.recorder = None

    def _recorder_status(self):
        """The recorder's own status on /diagnostics: ERROR once recording has failed."""
        path = self.pipe.p["record_path"]
        if self.record_error:
            return status("mooring_ros: recorder", DiagnosticStatus.ERROR, self.record_error,
                          {"path": path})
        written = sum(self.recorder.counts.values()) if self.recorder is not None else 0
        return status("mooring_ros: recorder", DiagnosticStatus.OK, f"recording to {path}",
                      {"path": path, "messages": written})

    def _in(self, topic: str, handler, raw: bool = False):
        """The callback of input ``topic``. ``raw``: an Odometry taken serialized, whose fields
        the pipeline reads straight from the bytes (no message built), unless it is recorded
        (or logged to Rerun) or not in the encoding conversions.odometry_fields reads."""
        def callback(msg, info):
            self.pipe.note_sequence(topic, info.get("publication_sequence_number"))
            fields = None
            if raw:
                if self.recorder is None and self.rerun is None:
                    fields = cv.odometry_fields(msg)
                if fields is None:
                    msg = deserialize_message(msg, Odometry)
            if fields is not None:
                self.pipe.on_odom_fields(*fields, body=handler.keywords["body"])
            else:
                self._record(topic, msg)
                handler(msg)
            if self.gc_between_ticks:
                gc.collect(0)           # after the tick's outputs are out
        return callback

    def _record_clock(self, msg: Clock) -> None:
        self._record("clock", msg, msg.clock)

    def _wanted(self, topic: str) -> bool:
        return (self.recorder is not None or self.rerun is not None
                or self.pubs[topic].get_subscription_count() > 0)

    def _emit(self, topic: str, msg) -> None:
        if not self.context.ok():          # shutting down (SIGINT/SIGTERM) mid-callback
            return
        try:
            self.pubs[topic].publish(msg)
        except RCLError:
            if self.context.ok():
                raise
            return
        self._last_stamp = msg.header.stamp if hasattr(msg, "header") else \
            getattr(self, "_last_stamp", None)
        self._record(topic, msg, self._last_stamp)

    def _now(self) -> float:
        """The node's clock, s (0 on sim time before the first /clock: unknown)."""
        return self.get_clock().now().nanoseconds * 1e-9

    def _on_timer(self) -> None:
        self.pipe.on_timer(self.get_clock().now().to_msg())

    def _on_set_parameters(self, params):
        """SetParameters while running: the runtime ones checked and applied, the others
        refused with the reason (issue 26 item 7; docs/node.md's parameter reference)."""
        from rcl_interfaces.msg import SetParametersResult
        ok, reason = self.pipe.set_parameters({q.name: q.value for q in params})
        if ok:
            self.get_logger().info("parameters set: " + ", ".join(
                f"{q.name}={q.value!r}" for q in params))
        else:
            self.get_logger().warn(f"parameters refused: {reason}")
        return SetParametersResult(successful=ok, reason=reason)

    def _on_reset(self, request, response):
        response.success, response.message = self.pipe.reset()
        return response

    def _publish_diagnostics(self) -> None:
        self.types.check()
        if self.recorder is not None:
            try:
                self.recorder.flush()
            except BagError as exc:
                self._recording_failed(f"{exc}; recording stopped, the simulation goes on")
        msg = self.pipe.diagnostics(self.get_clock().now().to_msg())
        # which outputs this node has a subscriber on, as its own publishers see them: DDS
        # matches each side apart, and a message published before the node has matched a
        # subscription (a volatile topic) never reaches it, even if that subscriber already
        # sees the node's publisher
        taken = sorted(t for t, pub in self.pubs.items() if pub.get_subscription_count() > 0)
        msg.status[0].values.append(KeyValue(key="outputs_subscribed",
                                             value=", ".join(taken) or "none"))
        if self.pipe.p["record_path"]:
            msg.status.append(self._recorder_status())
        self.pub_diag.publish(msg)
        # recorded in the inputs' time base (issue 26.14: its stamp is the node clock's, the
        # wall clock among sim-time inputs made a bag of 57 years): at the last output's stamp
        if self.pipe.last_stamp is not None:
            self._record("diagnostics", msg, self.pipe.last_stamp)
        if self.gc_between_ticks:
            gc.collect()

    def destroy_node(self):
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if getattr(self, "rerun", None) is not None:
            self.rerun.rr.disconnect()
            self.rerun = None
        return super().destroy_node()


def output_types(system) -> dict:
    """The node's output topics (but /diagnostics) and their message classes for ``system``:
    a wrench per body with several bodies, an odometry per free body (issue 23)."""
    types = {"mooring/wrench": WrenchStamped, "mooring/tensions": Float64MultiArray,
             "mooring/markers": MarkerArray, "mooring/nodes": PointCloud2,
             "mooring/wave_elevation": PointStamped}
    types.update({f"mooring/fairlead_force/{n}": Vector3Stamped for n in system.names})
    bodies = system.body_names
    if len(bodies) > 1:
        types.update({f"mooring/wrench/{b}": WrenchStamped for b in bodies})
    types.update({body_odom_topic(b): Odometry for b in system.free_bodies()})
    return types


def cpu_set(value) -> set[int]:
    """The CPUs of parameter cpu_affinity (1, [0, 1] or '0,1'), each one this process may use."""
    items = value.split(",") if isinstance(value, str) else \
        list(value) if isinstance(value, (list, tuple)) else [value]
    try:
        if any(isinstance(x, (bool, float)) for x in items):
            raise ValueError
        cpus = {int(x) for x in items}
    except (TypeError, ValueError):
        raise ParameterError(f"parameter cpu_affinity: must be CPU numbers (1, [0, 1] or "
                             f"'0,1'), got {value!r}") from None
    allowed = os.sched_getaffinity(0)
    if not cpus <= allowed:
        raise ParameterError(f"parameter cpu_affinity: CPU {sorted(cpus - allowed)[0]} is not "
                             f"available (this process may use {sorted(allowed)}), got {value!r}")
    return cpus


TOPICS = [
    ("in", "platform/odom", "nav_msgs/Odometry (input: odometry)"),
    ("in", "platform/pose", "geometry_msgs/PoseStamped (input: pose_twist)"),
    ("in", "platform/twist", "geometry_msgs/TwistStamped (input: pose_twist)"),
    ("in", "<body>/odom", "nav_msgs/Odometry, each body after the first (input: odometry)"),
    ("in", "<body>/pose, <body>/twist",
     "PoseStamped + TwistStamped, each body after the first (input: pose_twist)"),
    ("in", "<point>/odom", "nav_msgs/Odometry, each coupled point: its position and linear "
                           "velocity (input: odometry; pose_twist: <point>/pose, <point>/twist)"),
    ("in", "<rod>/odom", "nav_msgs/Odometry, each coupled rod of a MoorDyn file with lines and "
                         "rods: end A's pose (input: odometry; pose_twist: <rod>/pose, "
                         "<rod>/twist)"),
    ("in", "/clock", "rosgraph_msgs/Clock (use_sim_time:=true)"),
    ("out", "mooring/wrench", "geometry_msgs/WrenchStamped"),
    ("out", "mooring/wrench/<body>", "geometry_msgs/WrenchStamped (several bodies)"),
    ("out", "mooring/tensions", "std_msgs/Float64MultiArray"),
    ("out", "mooring/fairlead_force/<line>", "geometry_msgs/Vector3Stamped"),
    ("out", "mooring/markers", "visualization_msgs/MarkerArray"),
    ("out", "mooring/nodes", "sensor_msgs/PointCloud2 (the line nodes, then the rods')"),
    ("out", "mooring/bodies/<body>/odom",
     "nav_msgs/Odometry, each free body of a MoorDyn file (twist in the body's axes)"),
    ("out", "/diagnostics", "diagnostic_msgs/DiagnosticArray"),
    ("service", "~/reset", "std_srvs/Trigger"),
]

HELP = help_text(
    "mooring_node", "The mooring simulator as a ROS 2 node: platform motion in, mooring loads "
    "out. Example: mooring_node --ros-args -p config:=oc4_semisubmersible (or --params-file "
    "config/mooring_node.params.yaml).", PARAMS, TOPICS,
    "Bad input is rejected and counted on /diagnostics; a bad parameter or config exits with "
    "code 2 and a message naming it.")


def main(args=None) -> int:
    errors = (ParameterError, cfgmod.ConfigError, StabilityError, CatenaryError, OSError)
    return run_node("mooring_node", MooringNode, errors, args, HELP, InputExecutor)


if __name__ == "__main__":
    sys.exit(main())
