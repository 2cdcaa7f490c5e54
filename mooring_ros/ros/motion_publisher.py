"""``platform_motion``: publishes prescribed platform motion (harmonic DOFs, a CSV series, or
the linear response (RAO) to the sea of a mooring config, the same sea that acts on its lines).

Publishes nav_msgs/Odometry on ``platform/odom`` (pose in the world frame, twist in the platform
frame as nav_msgs specifies) and, with ``publish_clock``, drives ``/clock`` so that the graph
runs on the motion's time at ``real_time_factor`` times wall-clock speed.
"""
from __future__ import annotations

import sys
import time

import numpy as np
import rclpy  # noqa: F401
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from ..io.motion import Harmonic, HarmonicMotion, MotionError, RaoMotion, TimeSeriesMotion
from . import conversions as cv
from .params import ParameterError, declare, help_text
from .process import NodeFinished, run_node

PARAMS = {
    "harmonics": (["surge 5 100", "surge 0.5 8", "heave 3 17.5"],
                  "list of 'DOF AMPLITUDE PERIOD' (m, rad, s) added up"),
    "motion_csv": ("", "CSV time series time,x,y,z,roll,pitch,yaw instead of harmonics"),
    "rao_csv": ("", "CSV of response amplitude operators (see README): respond to the sea "
                    "(environment.waves) of `config` instead of harmonics"),
    "config": ("", "rao_csv: the mooring config whose sea the platform responds to (its "
                   "initial_pose is the mean pose)"),
    "initial_pose": ([0.0] * 6, "x y z roll pitch yaw about which the harmonics move"),
    "ramp": (0.0, "start the harmonic motion smoothly over this many seconds"),
    "rate": (20.0, "messages per second of motion time, Hz"),
    "real_time_factor": (1.0, "motion time per wall-clock time"),
    "duration": (0.0, "stop after this much motion time, s, and exit (0 = run until stopped; "
                      "a motion_csv also ends at its last row)"),
    "wait_for_subscriber": (True, "hold the motion at its start until platform/odom has a "
                                  "subscriber (and, with publish_clock, /clock one too, for "
                                  "up to 2 s more), so that nothing is lost"),
    "clock_subscribers": (1, "wait_for_subscriber with publish_clock: the /clock subscriptions "
                             "to wait for (a node recording its bag on sim time has two: its "
                             "time source's and its recorder's)"),
    "publish_clock": (False, "publish /clock with the motion time (use with use_sim_time)"),
    "world_frame": ("world", "frame id of the pose"),
    "platform_frame": ("platform", "child frame id (the twist is in it)"),
}


class PlatformMotion(Node):
    def __init__(self, **kwargs):
        super().__init__("platform_motion", **kwargs)
        p = declare(self, PARAMS)
        self.p = p
        for k in ("rate", "real_time_factor"):
            if not p[k] > 0:
                raise ParameterError(f"parameter {k}: must be > 0, got {p[k]!r}")
        for k in ("ramp", "duration"):
            if p[k] < 0:
                raise ParameterError(f"parameter {k}: must be >= 0, got {p[k]!r}")
        if len(p["initial_pose"]) != 6:
            raise ParameterError(f"parameter initial_pose: needs 6 values (x y z roll pitch "
                                 f"yaw), got {p['initial_pose']!r}")
        if p["rao_csv"]:
            if not p["config"]:
                raise ParameterError("parameter config: required with rao_csv (the mooring "
                                     "config whose sea the platform responds to)")
            from ..core.config import load_config
            cfg = load_config(p["config"])
            if cfg.environment.waves.type == "none":
                raise ParameterError(f"parameter config: {p['config']!r} has no "
                                     "environment.waves to respond to")
            self.motion = RaoMotion.from_csv(p["rao_csv"], cfg.environment.sea(),
                                             cfg.initial_pose)
            self.t0 = 0.0
        elif p["motion_csv"]:
            self.motion = TimeSeriesMotion.from_csv(p["motion_csv"])
            self.t0 = float(self.motion.t[0])
        else:
            hs = []
            for spec in p["harmonics"]:
                parts = spec.split()
                if len(parts) != 3:
                    raise MotionError(f"parameter harmonics: expected 'DOF AMPLITUDE PERIOD', "
                                      f"got {spec!r}")
                try:
                    hs.append(Harmonic(parts[0], float(parts[1]), float(parts[2])))
                except ValueError as exc:
                    raise MotionError(f"parameter harmonics: {spec!r}: {exc}") from None
            self.motion = HarmonicMotion(hs, list(p["initial_pose"]), ramp=float(p["ramp"]))
            self.t0 = 0.0
        self.k = 0
        self.pub = self.create_publisher(Odometry, "platform/odom", 10)
        self.pub_clock = self.create_publisher(Clock, "/clock", 10) if p["publish_clock"] else None
        self.start = None
        self._odom_matched = None        # when platform/odom had its first subscriber
        self.timer = self.create_timer(1.0 / (p["rate"] * p["real_time_factor"]), self._tick)

    def _subscribed(self) -> bool:
        """platform/odom has a subscriber and /clock (when published) one too, or has had 2 s
        to be matched (a graph may have no sim-time node; a recorder's /clock subscription is
        matched apart from its platform/odom one, often a little later)."""
        if self.pub.get_subscription_count() == 0:
            return False
        n = max(1, int(self.p["clock_subscribers"]))
        if self.pub_clock is None or self.pub_clock.get_subscription_count() >= n:
            return True
        now = time.monotonic()
        if self._odom_matched is None:
            self._odom_matched = now
        return now - self._odom_matched > 2.0

    def motion_time(self) -> float:
        return self.t0 + self.k / self.p["rate"]

    def _tick(self) -> None:
        if self.p["wait_for_subscriber"] and self.k == 0 and not self._subscribed():
            return
        t = self.motion_time()
        if (self.p["duration"] > 0 and t - self.t0 > self.p["duration"] + 1e-9) or (
                isinstance(self.motion, TimeSeriesMotion) and t > self.motion.t[-1] + 1e-9):
            self._finish()
            return
        if self.pub_clock is not None:
            self.pub_clock.publish(Clock(clock=cv.sec_to_stamp(t)))
            stamp = cv.sec_to_stamp(t)
        else:
            now = self.get_clock().now().nanoseconds * 1e-9
            if self.start is None:
                self.start = now - (t - self.t0)
            stamp = cv.sec_to_stamp(self.start + (t - self.t0))
        self.pub.publish(odometry(self.motion, t, stamp, self.p["world_frame"],
                                  self.p["platform_frame"]))
        self.k += 1

    def _finish(self) -> None:
        """The motion is over: no more messages; the process exits (0) after LINGER s of wall
        time, for the last ones to be delivered."""
        self.timer.cancel()
        self.get_logger().info(f"motion done: {self.k} messages to t = "
                               f"{self.motion_time() - 1.0 / self.p['rate']:g} s; exiting")

        def _stop():
            raise NodeFinished()
        self.create_timer(LINGER, _stop)


LINGER = 0.5        # s between the last message and the exit


def odometry(motion, t: float, stamp, world: str, child: str) -> Odometry:
    pose, twist = motion(t)
    R = pose.rotation()
    lin, ang = R.T @ twist.linear, R.T @ twist.angular     # nav_msgs: twist in child frame
    m = Odometry()
    m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, world, child
    (m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z) = map(
        float, pose.position)
    q = np.asarray(pose.orientation, dtype=float)
    (m.pose.pose.orientation.x, m.pose.pose.orientation.y, m.pose.pose.orientation.z,
     m.pose.pose.orientation.w) = map(float, q)
    m.twist.twist.linear.x, m.twist.twist.linear.y, m.twist.twist.linear.z = map(float, lin)
    m.twist.twist.angular.x, m.twist.twist.angular.y, m.twist.twist.angular.z = map(float, ang)
    return m


HELP = help_text(
    "platform_motion", "Publishes prescribed platform motion (harmonic DOFs added up, or a CSV "
    "time series) as nav_msgs/Odometry. Example: platform_motion --ros-args -p "
    "\"harmonics:=['surge 5 100', 'heave 3 17.5']\" -p rate:=50.", PARAMS,
    [("out", "platform/odom", "nav_msgs/Odometry (pose in world_frame, twist in "
                              "platform_frame)"),
     ("out", "/clock", "rosgraph_msgs/Clock (publish_clock:=true)")])


def main(args=None) -> int:
    from ..core.config import ConfigError
    return run_node("platform_motion", PlatformMotion,
                    (MotionError, ParameterError, ConfigError, OSError), args, HELP)


if __name__ == "__main__":
    sys.exit(main())
