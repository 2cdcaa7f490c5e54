"""``floating_platform``: the floating platform as a ROS 2 node, in lockstep with mooring_node.

It integrates the core's rigid-body platform (:mod:`mooring_ros.core.platform`) with the
staggered explicit coupling of :class:`~mooring_ros.core.coupling.FloatingPlatform`, the same
steps as ``mooring_ros simulate --platform``:

1. publish the state at t_k: ``/clock`` (``publish_clock``), ``platform/odom``
   (nav_msgs/Odometry: pose in ``world_frame``, twist in the platform frame) and the transform
   world -> platform (tf2_msgs/TFMessage on ``/tf`` where tf2_msgs is installed, else
   geometry_msgs/TransformStamped on ``platform/transform``: the ROS PyPI wheels have no
   tf2_msgs);
2. wait for ``mooring/wrench`` (geometry_msgs/WrenchStamped) stamped t_k from mooring_node
   (``tick: input``), in world or platform axes by its frame id;
3. step to t_k+1 with that wrench plus the external wrench (the latest
   ``platform/external_wrench`` message, plus ``external_force_csv``), and go to 1.

``real_time_factor`` 0 runs as fast as the loop answers; > 0 holds each state until the wall
clock reaches t_k / real_time_factor from the start (1.0 for hardware in the loop). A wrench
that does not come within ``wrench_timeout`` (wall s) makes the node publish the same state
again. Bad messages (non-finite, wrong stamp) are rejected, counted and reported on
/diagnostics; bad parameters stop start-up with exit code 2.
"""
from __future__ import annotations

import csv
import sys
import time

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import TransformStamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.duration import Duration
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock

from ..core import config as cfgmod, platform_config
from ..core.catenary import CatenaryError
from ..core.coupling import FloatingPlatform, prepare
from ..core.kinematics import DOFS
from ..core.platform import PlatformError
from ..io.coupled import PLATFORM_COLUMNS, ExternalForce, ExternalForceError
from ..io.results import WRENCH_COLUMNS
from . import conversions as cv
from .params import ParameterError, declare, help_text
from .process import InputExecutor, run_node

try:   # not in the ROS PyPI wheels; present on a full ROS install
    from tf2_msgs.msg import TFMessage
except ImportError:   # pragma: no cover - depends on the install
    TFMessage = None

PARAMS = {
    "platform": ("", "platform YAML path, or the name of a shipped platform (required)"),
    "config": ("", "the mooring config mooring_node runs (YAML or shipped name; required): "
                   "for the static equilibrium at the start, the coupling step and its sea "
                   "(environment.waves: Morison waves on the platform's members)"),
    "initial_offset": ([0.0] * 6, "x y z roll pitch yaw offset from the static equilibrium "
                                  "at the start (m, rad), at rest"),
    "external_force_csv": ("", "CSV time,force_x..moment_z of an external wrench (world axes, "
                               "about the platform origin), added to platform/external_wrench"),
    "duration": (0.0, "stop after this much simulated time, s (0 = run until stopped)"),
    "real_time_factor": (0.0, "simulated time per wall-clock time; 0 = as fast as possible"),
    "publish_clock": (True, "publish /clock with the simulated time (sim-time mode)"),
    "wrench_timeout": (5.0, "publish the state again if its wrench has not come within this "
                            "many wall-clock seconds"),
    "world_frame": ("world", "frame id of the world (REP-103)"),
    "platform_frame": ("platform", "frame id of the platform (the odometry's child frame)"),
    "qos_depth": (100, "history depth of the publishers and subscriptions"),
    "log_csv": ("", "write time, the platform coordinates and the mooring wrench of every step "
                    "to this CSV ('' = off)"),
}
REJECT_KINDS = ("non_finite_wrench", "stale_wrench", "non_finite_external", "wrench_timeout")


class FloatingPlatformNode(Node):
    def __init__(self, **kwargs):
        super().__init__("floating_platform", **kwargs)
        p = declare(self, PARAMS)
        self.p = p
        for name in ("platform", "config"):
            if not p[name]:
                raise ParameterError(f"parameter {name}: required")
        for name in ("duration", "real_time_factor", "wrench_timeout"):
            if not (p[name] >= 0.0 and np.isfinite(p[name])):
                raise ParameterError(f"parameter {name}: must be >= 0, got {p[name]!r}")
        offset = np.asarray(p["initial_offset"], dtype=float)
        if offset.shape != (6,) or not np.all(np.isfinite(offset)):
            raise ParameterError(f"parameter initial_offset: expected 6 finite numbers, got "
                                 f"{list(p['initial_offset'])!r}")
        from ..core.config import load_config
        model = platform_config.load(platform_config.platform_path(p["platform"]))
        cfg = load_config(p["config"])
        self.start_info = prepare(model, cfg)
        csv_force = (ExternalForce.from_csv(p["external_force_csv"], "external_force_csv")
                     if p["external_force_csv"] else None)
        self.ext_msg = np.zeros(6)
        self.body = FloatingPlatform(model, self.start_info.q_equilibrium + offset,
                                     self.start_info.dt, external=self._external(csv_force),
                                     fluid=cfg.environment.sea())
        self.counts = {k: 0 for k in REJECT_KINDS}
        self.logged: set[str] = set()
        self.waiting = False
        self.done = False
        self.sent_wall = 0.0
        self.wall0 = None
        self.last_wrench = np.zeros(6)
        qos = QoSProfile(depth=int(p["qos_depth"]), reliability=ReliabilityPolicy.RELIABLE)
        self.pub_odom = self.create_publisher(Odometry, "platform/odom", qos)
        self.pub_clock = self.create_publisher(Clock, "/clock", qos) if p["publish_clock"] \
            else None
        self.pub_tf = (self.create_publisher(TFMessage, "/tf", qos) if TFMessage is not None
                       else self.create_publisher(TransformStamped, "platform/transform", qos))
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.sub_wrench = self.create_subscription(WrenchStamped, "mooring/wrench",
                                                   self._on_wrench, qos)
        self.create_subscription(WrenchStamped, "platform/external_wrench", self._on_external,
                                 qos)
        self._log = None
        if p["log_csv"]:
            try:
                self._log_file = open(p["log_csv"], "w", newline="")
            except OSError as exc:
                raise ParameterError(f"parameter log_csv: cannot write {p['log_csv']!r}: "
                                     f"{exc.strerror}") from None
            self._log = csv.writer(self._log_file)
            self._log.writerow(["time", *PLATFORM_COLUMNS, *WRENCH_COLUMNS])
        # start-up (waiting for mooring_node) and wrench_timeout: a slow poll; the real-time
        # schedule (real_time_factor > 0): a timer set to each state's due time (_schedule)
        self.create_timer(0.05, self._on_timer)
        self.send_timer = self.create_timer(1.0, self._on_send_timer, autostart=False)
        self.create_timer(1.0, self._publish_diagnostics)
        self.get_logger().info(
            f"floating_platform: {model.name} on {cfg.name}; coupling step {self.body.dt:g} s "
            f"(stability limit {self.start_info.stability_limit:.4g} s); transform on "
            f"{'/tf' if TFMessage is not None else 'platform/transform (no tf2_msgs)'}")

    # ------------------------------------------------------------------ inputs
    def _external(self, csv_force):
        def wrench(t: float) -> np.ndarray:
            w = self.ext_msg.copy()
            if csv_force is not None:
                w += csv_force(t)
            return w
        return wrench

    def _reject(self, kind: str, detail: str) -> None:
        self.counts[kind] += 1
        if kind not in self.logged:
            self.logged.add(kind)
            self.get_logger().warn(f"{kind}: {detail} (logged once; counted on /diagnostics)")

    def _world(self, msg: WrenchStamped) -> np.ndarray | None:
        w = msg.wrench
        v = np.array([w.force.x, w.force.y, w.force.z, w.torque.x, w.torque.y, w.torque.z])
        if not np.all(np.isfinite(v)):
            return None
        if msg.header.frame_id != self.p["world_frame"]:      # platform axes
            R = self.body.pose_twist()[0].rotation()
            v = np.concatenate([R @ v[:3], R @ v[3:]])
        return v

    def _on_external(self, msg: WrenchStamped) -> None:
        v = self._world(msg)
        if v is None:
            self._reject("non_finite_external", "platform/external_wrench has non-finite values")
            return
        self.ext_msg = v

    def _on_wrench(self, msg: WrenchStamped) -> None:
        if self.done:
            return
        t = cv.stamp_to_sec(msg.header.stamp)
        if not self.waiting or abs(t - self.body.t) > 5e-10:
            self._reject("stale_wrench", f"wrench stamped {t:.9f} s while the platform waits "
                                         f"for {self.body.t:.9f} s")
            return
        v = self._world(msg)
        if v is None:
            self._reject("non_finite_wrench", f"mooring/wrench at t={t:.6g} has non-finite "
                                              f"values")
            return
        self.waiting = False
        self.last_wrench = v
        if self._log is not None:
            self._log.writerow([f"{x:.17g}" for x in (self.body.t, *self.body.state.q, *v)])
        d = self.p["duration"]
        if d > 0 and self.body.t >= d - 1e-9:
            self._finish()
            return
        self.body.advance(v[:3], v[3:])
        if self.p["real_time_factor"] <= 0:
            self._send()
        else:
            self._schedule()

    # ------------------------------------------------------------------ outputs
    def _on_timer(self) -> None:
        if self.done:
            return
        now = time.monotonic()
        if self.wall0 is None:
            if self.pub_odom.get_subscription_count() == 0 or \
                    self.sub_wrench.get_publisher_count() == 0:
                return          # nothing is lost: wait for mooring_node
            self.wall0 = now
            self._send()
            return
        if self.waiting:
            if now - self.sent_wall > self.p["wrench_timeout"] > 0:
                self._reject("wrench_timeout", f"no wrench for t={self.body.t:.6g} s within "
                                               f"{self.p['wrench_timeout']} s; publishing the "
                                               f"state again")
                self._send()
            return
        if self.p["real_time_factor"] > 0 and self.send_timer.is_canceled():
            self._schedule()

    def _due(self) -> float:
        """real_time_factor > 0: the wall-clock time (monotonic) of the current state."""
        return self.wall0 + (self.body.t - self.body.t0) / self.p["real_time_factor"]

    def _schedule(self) -> None:
        """Publish the current state at its due time: now if that has passed, else when the
        send timer (set to the time left) fires."""
        left = self._due() - time.monotonic()
        if left <= 0.0:
            self.send_timer.cancel()
            self._send()
            return
        self.send_timer.timer_period_ns = max(1, int(left * 1e9))
        self.send_timer.reset()

    def _on_send_timer(self) -> None:
        self.send_timer.cancel()
        if not self.done and not self.waiting:
            self._schedule()

    def _send(self) -> None:
        t = self.body.t
        stamp = cv.sec_to_stamp(t)
        if self.pub_clock is not None:
            self.pub_clock.publish(Clock(clock=stamp))
        pose, twist = self.body.pose_twist()
        R = pose.rotation()
        m = Odometry()
        m.header.stamp, m.header.frame_id = stamp, self.p["world_frame"]
        m.child_frame_id = self.p["platform_frame"]
        pp, q = m.pose.pose.position, m.pose.pose.orientation
        pp.x, pp.y, pp.z = map(float, pose.position)
        q.x, q.y, q.z, q.w = map(float, pose.orientation)
        lin, ang = R.T @ twist.linear, R.T @ twist.angular      # nav_msgs: child frame
        tl, ta = m.twist.twist.linear, m.twist.twist.angular
        tl.x, tl.y, tl.z = map(float, lin)
        ta.x, ta.y, ta.z = map(float, ang)
        tf = TransformStamped()
        tf.header.stamp, tf.header.frame_id = stamp, self.p["world_frame"]
        tf.child_frame_id = self.p["platform_frame"]
        tr = tf.transform.translation
        tr.x, tr.y, tr.z = pp.x, pp.y, pp.z
        tf.transform.rotation = q
        self.waiting = True
        self.sent_wall = time.monotonic()
        self.pub_odom.publish(m)
        self.pub_tf.publish(TFMessage(transforms=[tf]) if TFMessage is not None else tf)

    def _finish(self) -> None:
        self.done = True
        if self._log is not None:
            self._log_file.close()
            self._log = None
        self.get_logger().info(f"floating_platform: done at t = {self.body.t:.6g} s")
        self._publish_diagnostics()
        # the final report reaches its reliable subscribers before the process goes
        self.pub_diag.wait_for_all_acked(Duration(seconds=5.0))
        raise SystemExit(0)

    def _publish_diagnostics(self) -> None:
        st = DiagnosticStatus(name="floating_platform", hardware_id=self.p["platform"])
        bad = sum(self.counts.values())
        st.level = DiagnosticStatus.WARN if bad else DiagnosticStatus.OK
        st.message = ("done" if self.done else "waiting for mooring/wrench" if self.waiting
                      else "running")
        q = self.body.state.q
        st.values = [KeyValue(key="sim_time", value=f"{self.body.t:.6f}"),
                     KeyValue(key="coupling_dt", value=f"{self.body.dt:g}")]
        st.values += [KeyValue(key=f"q.{d}", value=f"{v:.6g}") for d, v in zip(DOFS, q)]
        st.values += [KeyValue(key=f"rejected.{k}", value=str(v)) for k, v in self.counts.items()]
        msg = DiagnosticArray(status=[st])
        msg.header.stamp = cv.sec_to_stamp(self.body.t)
        self.pub_diag.publish(msg)

    def destroy_node(self):
        if self._log is not None:
            self._log_file.close()
            self._log = None
        return super().destroy_node()


HELP = help_text(
    "floating_platform", "The floating platform (rigid body, hydrostatics, damping, waves, an "
    "external wrench) in deterministic lockstep with mooring_node (tick: input) on sim time: "
    "publishes its state at t_k, waits for mooring/wrench stamped t_k, steps to t_k+1. "
    "Example: floating_platform --ros-args -p platform:=oc4_semisubmersible -p "
    "config:=oc4_semisubmersible -p \"initial_offset:=[10.0, 0.0, 0.0, 0.0, 0.0, 0.0]\"",
    PARAMS,
    [("out", "platform/odom", "nav_msgs/Odometry (pose in world_frame, twist in platform_frame)"),
     ("out", "/tf", "tf2_msgs/TFMessage world -> platform (where tf2_msgs is installed; else "
                    "geometry_msgs/TransformStamped on platform/transform)"),
     ("out", "/clock", "rosgraph_msgs/Clock (publish_clock)"),
     ("out", "/diagnostics", "diagnostic_msgs/DiagnosticArray"),
     ("in", "mooring/wrench", "geometry_msgs/WrenchStamped (from mooring_node)"),
     ("in", "platform/external_wrench", "geometry_msgs/WrenchStamped (e.g. a thrust)")])


def main(args=None) -> int:
    return run_node("floating_platform", FloatingPlatformNode,
                    (ParameterError, PlatformError, cfgmod.ConfigError, ExternalForceError,
                     CatenaryError, OSError), args, HELP, InputExecutor)


if __name__ == "__main__":
    sys.exit(main())
