"""Bags that tests build: platform motion on /platform/odom with exact integer stamps.

Built without rclpy (the bag layer's codec), so that the bag tests run where ROS is not
installed; the messages are those of ``platform_motion`` (test_bag_layer checks it)."""
from pathlib import Path

from mooring_ros.bag import BagWriter, codec
from mooring_ros.core.config import config_path
from mooring_ros.io.motion import Harmonic, HarmonicMotion

ODOMETRY = "nav_msgs/msg/Odometry"


def odometry(motion, t: float, stamp, world: str, child: str):
    """The nav_msgs/Odometry of ``motion`` at ``t`` as platform_motion publishes it (twist in
    the child frame), as a codec message."""
    pose, twist = motion(t)
    R = pose.rotation()
    lin, ang = R.T @ twist.linear, R.T @ twist.angular
    m = codec.message(ODOMETRY)
    m.header.stamp.sec, m.header.stamp.nanosec = int(stamp.sec), int(stamp.nanosec)
    m.header.frame_id, m.child_frame_id = world, child
    p, q, v = m.pose.pose.position, m.pose.pose.orientation, m.twist.twist
    p.x, p.y, p.z = map(float, pose.position)
    q.x, q.y, q.z, q.w = map(float, pose.orientation)
    v.linear.x, v.linear.y, v.linear.z = map(float, lin)
    v.angular.x, v.angular.y, v.angular.z = map(float, ang)
    return m


class Time:
    """builtin_interfaces/Time's two fields."""

    def __init__(self, sec: int, nanosec: int):
        self.sec, self.nanosec = sec, nanosec


EPOCH_NS = 1_797_191_732_940_000_123      # a live graph's stamp (2026), odd nanoseconds


def motion_bag(path: Path, config: str = "ecn_conf1", harmonics=(("surge", 0.1, 1.58),),
               n: int = 51, step_ns: int = 20_000_000, t0_ns: int = EPOCH_NS,
               attach: bytes | None = None, chunk_size: int = 512 * 1024) -> list[int]:
    """Write ``n`` Odometry messages of harmonic motion about the config's initial pose,
    stamped ``t0_ns + k step_ns``; attach the config (or ``attach``). Returns the stamps."""
    from mooring_ros.core.config import load_config
    cfg = load_config(config)
    motion = HarmonicMotion([Harmonic(*h) for h in harmonics], cfg.initial_pose)
    w = BagWriter(path, chunk_size=chunk_size)
    w.add_config(attach if attach is not None else config_path(config).read_bytes())
    stamps = []
    for k in range(n):
        ns = t0_ns + k * step_ns
        stamp = Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        w.write("/platform/odom", odometry(motion, k * step_ns * 1e-9, stamp, "world",
                                           "platform"), ns)
        stamps.append(ns)
    w.close()
    return stamps


def results_bag(path: Path, t, names, tensions, wrench=None, poses=None,
                config: str | None = None) -> None:
    """A bag of a run as the node records it: ``/mooring/tensions`` (Float64MultiArray, rows
    per line, columns fairlead, anchor: ``tensions`` is (n, 2 L)), ``/mooring/wrench``
    (``wrench`` (n, 6)) and ``/platform/odom`` (``poses`` (n, 6): x, y, z, roll, pitch, yaw),
    at log times ``t`` (s)."""
    from mooring_ros.core.kinematics import Pose
    w = BagWriter(path)
    if config:
        w.add_config(config_path(config).read_bytes())
    for k, tk in enumerate(t):
        ns = int(round(tk * 1e9))
        stamp = Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        m = codec.message("std_msgs/msg/Float64MultiArray")
        m.layout.dim = [{"label": "line:" + ",".join(names), "size": len(names),
                         "stride": 2 * len(names)},
                        {"label": "end:fairlead,anchor", "size": 2, "stride": 2}]
        m.data = [float(v) for v in tensions[k]]
        w.write("/mooring/tensions", m, ns)
        if wrench is not None:
            ws = codec.message("geometry_msgs/msg/WrenchStamped")
            ws.header.stamp.sec, ws.header.stamp.nanosec = stamp.sec, stamp.nanosec
            ws.header.frame_id = "platform"
            f, q = ws.wrench.force, ws.wrench.torque
            f.x, f.y, f.z, q.x, q.y, q.z = map(float, wrench[k])
            w.write("/mooring/wrench", ws, ns)
        if poses is not None:
            pose = Pose.from_euler(*map(float, poses[k]))
            om = codec.message(ODOMETRY)
            om.header.stamp.sec, om.header.stamp.nanosec = stamp.sec, stamp.nanosec
            om.header.frame_id, om.child_frame_id = "world", "platform"
            p, qq = om.pose.pose.position, om.pose.pose.orientation
            p.x, p.y, p.z = map(float, pose.position)
            qq.x, qq.y, qq.z, qq.w = map(float, pose.orientation)
            w.write("/platform/odom", om, ns)
    w.close()


def cut_bags(tmp_path):
    """A 200-message bag in 2 kB chunks cut at 11, 12, 16, 18 bytes, in the middle and one byte
    short: yields (cut, bag folder, full size)."""
    motion_bag(tmp_path / "full", n=200, chunk_size=2048)
    data = next((tmp_path / "full").glob("*.mcap")).read_bytes()
    for cut in (11, 12, 16, 18, len(data) // 2, len(data) - 1):
        d = tmp_path / f"cut{cut}"
        d.mkdir()
        (d / "x.mcap").write_bytes(data[:cut])
        yield cut, d, len(data)
