"""Conversions between ROS messages and the numerical core (Pose, Twist, Outputs)."""
from __future__ import annotations

import struct
from array import array
from typing import NamedTuple

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PointStamped, Vector3Stamped, WrenchStamped
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import ColorRGBA, Float64MultiArray, MultiArrayDimension
from visualization_msgs.msg import Marker, MarkerArray

from ..core.kinematics import Pose, Twist
from ..core.system import Outputs


def stamp_to_sec(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def copy_stamp(stamp) -> TimeMsg:
    """The same builtin_interfaces/Time, integer seconds and nanoseconds (no float round trip):
    outputs carry their input's stamp unchanged, so replies match inputs by equality."""
    return TimeMsg(sec=int(stamp.sec), nanosec=int(stamp.nanosec))


def stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def sec_to_stamp(t: float) -> TimeMsg:
    ns = int(round(t * 1e9))
    return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def pose_from_msg(p) -> Pose:
    """geometry_msgs/Pose -> Pose (no normalisation: the caller checks the quaternion)."""
    return Pose(np.array([p.position.x, p.position.y, p.position.z]),
                np.array([p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w]))


def twist_from_msg(t, pose: Pose | None = None) -> Twist:
    """geometry_msgs/Twist -> world-axes Twist; with ``pose``, the twist is in body axes."""
    return twist_from_values((t.linear.x, t.linear.y, t.linear.z),
                             (t.angular.x, t.angular.y, t.angular.z), pose)


def twist_from_values(linear, angular, pose: Pose | None = None) -> Twist:
    """:func:`twist_from_msg` of the twist's linear and angular parts (3 floats each)."""
    lin, ang = np.array(linear, dtype=float), np.array(angular, dtype=float)
    if pose is not None and np.isfinite(pose.orientation).all() and \
            np.linalg.norm(pose.orientation) > 0:
        R = pose.rotation()
        lin, ang = R @ lin, R @ ang
    return Twist(lin, ang)


class Stamp(NamedTuple):
    """The ``sec`` and ``nanosec`` of a builtin_interfaces/Time read from a serialized
    message (what :func:`copy_stamp` and :func:`stamp_to_sec` take)."""
    sec: int
    nanosec: int


_ODOM_HEAD = struct.Struct("<iII")     # stamp sec, nanosec; frame_id's length (with its NUL)
_ODOM_POSE = struct.Struct("<7d")      # position x y z, orientation x y z w
_ODOM_TWIST = struct.Struct("<6d")     # linear x y z, angular x y z


def odometry_fields(data: bytes):
    """The fields mooring_node reads from a serialized nav_msgs/Odometry (plain CDR, little
    endian, as rmw_fastrtps sends it): (stamp, frame_id, child_frame_id, the 7 pose values,
    the 6 twist values), without building the message (rclpy's conversion of an Odometry
    costs some 70 us, its two covariance arrays included); None for any other encoding (the
    caller then deserializes). test_pipeline checks it against rclpy's deserialization."""
    if data[:4] != b"\x00\x01\x00\x00":        # CDR_LE, options 0
        return None
    try:
        sec, nanosec, n = _ODOM_HEAD.unpack_from(data, 4)
        # offsets from the payload's start (byte 4), to which the CDR alignment refers
        frame_id = data[16:15 + n].decode()
        at = (12 + n + 3) & ~3
        (m,) = struct.unpack_from("<I", data, 4 + at)
        child = data[8 + at:7 + at + m].decode()
        at = (at + 4 + m + 7) & ~7
        pose = _ODOM_POSE.unpack_from(data, 4 + at)
        twist = _ODOM_TWIST.unpack_from(data, 4 + at + 8 * (7 + 36))
    except (struct.error, UnicodeDecodeError):
        return None
    if n == 0 or m == 0 or len(data) < 4 + at + 8 * (7 + 36 + 6 + 36):
        return None
    return Stamp(sec, nanosec), frame_id, child, pose, twist


def finite_difference_twist(p0: Pose, t0: float, p1: Pose, t1: float) -> Twist:
    """World twist from two poses: linear by difference, angular from the relative rotation."""
    dt = t1 - t0
    lin = (np.asarray(p1.position) - np.asarray(p0.position)) / dt
    dR = p1.rotation() @ p0.rotation().T
    angle = np.arccos(np.clip((np.trace(dR) - 1.0) / 2.0, -1.0, 1.0))
    if angle < 1e-12:
        return Twist(lin, np.zeros(3))
    axis = np.array([dR[2, 1] - dR[1, 2], dR[0, 2] - dR[2, 0], dR[1, 0] - dR[0, 1]])
    axis /= 2.0 * np.sin(angle)
    return Twist(lin, axis * angle / dt)


def put_stamp(dst: TimeMsg, stamp) -> None:
    """Copy a builtin_interfaces/Time into ``dst`` (an output message's header stamp) as it is:
    integer seconds and nanoseconds, as :func:`copy_stamp`, without a new message object."""
    dst.sec, dst.nanosec = int(stamp.sec), int(stamp.nanosec)


def wrench_msg(out: Outputs, pose: Pose, frame_id: str, body_axes: bool,
               stamp: TimeMsg, msg: WrenchStamped | None = None) -> WrenchStamped:
    """The wrench of ``out`` (in platform axes with ``body_axes``); ``msg``: a message to fill
    in place (an output message kept from tick to tick) instead of a new one."""
    f, m = out.wrench_in_body(pose) if body_axes else (out.force, out.moment)
    msg = WrenchStamped() if msg is None else msg
    put_stamp(msg.header.stamp, stamp)
    msg.header.frame_id = frame_id
    w = msg.wrench
    (w.force.x, w.force.y, w.force.z), (w.torque.x, w.torque.y, w.torque.z) = \
        f.tolist(), m.tolist()
    return msg


def tensions_msg(out: Outputs, names: list[str],
                 msg: Float64MultiArray | None = None) -> Float64MultiArray:
    """Rows: lines (labelled 'line:<names>'); columns: 'end:fairlead,anchor'."""
    msg = Float64MultiArray() if msg is None else msg
    n = len(names)
    if not msg.layout.dim:
        msg.layout.dim = [MultiArrayDimension(label="line:" + ",".join(names), size=n,
                                              stride=2 * n),
                          MultiArrayDimension(label="end:fairlead,anchor", size=2, stride=2)]
    data = np.empty((n, 2))
    data[:, 0], data[:, 1] = out.fairlead_tension, out.anchor_tension
    msg.data = array("d", data.tobytes())
    return msg


def fairlead_force_msg(out: Outputs, j: int, frame_id: str, stamp: TimeMsg,
                       msg: Vector3Stamped | None = None) -> Vector3Stamped:
    msg = Vector3Stamped() if msg is None else msg
    put_stamp(msg.header.stamp, stamp)
    msg.header.frame_id = frame_id
    v = msg.vector
    v.x, v.y, v.z = out.fairlead_force[j].tolist()
    return msg


def wave_elevation_msg(out: Outputs, pose: Pose, frame_id: str, stamp: TimeMsg,
                       msg: PointStamped | None = None) -> PointStamped:
    """The free-surface point above the platform origin: x, y of the origin, z = elevation."""
    msg = PointStamped() if msg is None else msg
    put_stamp(msg.header.stamp, stamp)
    msg.header.frame_id = frame_id
    msg.point.x, msg.point.y = float(pose.position[0]), float(pose.position[1])
    msg.point.z = float(out.wave_elevation)
    return msg


def node_tension(out: Outputs, first: np.ndarray, last: np.ndarray) -> np.ndarray:
    """Tension at every node: mean of its segments; the ends take the fairlead/anchor tension."""
    seg = out.segment_tension
    T = np.zeros(len(out.nodes))
    k = 0
    for j, (a, b) in enumerate(zip(first, last)):
        n = b - a
        s = seg[k:k + n]
        T[a + 1:b] = 0.5 * (s[:-1] + s[1:])
        T[a] = out.anchor_tension[j]
        T[b] = out.fairlead_tension[j]
        k += n
    return T


_BLUE_GREEN_RED = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


def tension_rgb(x: np.ndarray) -> np.ndarray:
    """The tension colour scale of markers and Rerun: blue (0), green (0.5), red (1), (n, 3)."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0) * 2.0
    i = np.minimum(x.astype(int), 1)
    f = (x - i)[:, None]
    return _BLUE_GREEN_RED[i] * (1 - f) + _BLUE_GREEN_RED[i + 1] * f


def _colours(x: np.ndarray) -> list:
    return [ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in tension_rgb(x).tolist()]


def _points(xyz: np.ndarray) -> list:
    return [Point(x=x, y=y, z=z) for x, y, z in xyz.tolist()]


def markers_msg(out: Outputs, first, last, frame_id: str, t_max: float,
                stamp: TimeMsg) -> MarkerArray:
    T = node_tension(out, first, last)
    size = max(1.0, float(np.ptp(out.nodes[:, 0])) / 20.0)
    arr = MarkerArray()
    for j, (a, b) in enumerate(zip(first, last)):
        m = Marker()
        m.header.stamp, m.header.frame_id = copy_stamp(stamp), frame_id
        m.ns, m.id, m.type, m.action = "lines", j, Marker.LINE_STRIP, Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = 0.02 * size
        m.points = _points(out.nodes[a:b + 1])
        m.colors = _colours(T[a:b + 1] / t_max)
        arr.markers.append(m)
    for ns, idx, colour in (("anchors", first, ColorRGBA(r=0.4, g=0.3, b=0.2, a=1.0)),
                            ("fairleads", last, ColorRGBA(r=1.0, g=0.8, b=0.0, a=1.0))):
        m = Marker()
        m.header.stamp, m.header.frame_id = copy_stamp(stamp), frame_id
        m.ns, m.id, m.type, m.action = ns, 0, Marker.SPHERE_LIST, Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = 0.1 * size
        m.color = colour
        m.points = _points(out.nodes[idx])
        arr.markers.append(m)
    pts = out.point_positions
    if pts is not None and len(pts):      # free points: clump weights, buoys, connections
        m = Marker()
        m.header.stamp, m.header.frame_id = copy_stamp(stamp), frame_id
        m.ns, m.id, m.type, m.action = "points", 0, Marker.SPHERE_LIST, Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = 0.2 * size
        m.color = ColorRGBA(r=0.2, g=0.9, b=0.4, a=1.0)
        m.points = _points(pts[np.all(np.isfinite(pts), axis=1)])
        arr.markers.append(m)
    return arr


_CLOUD = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("tension", "<f4"),
                   ("line", "<u4")])


def nodes_msg(out: Outputs, first, last, node_line: np.ndarray, frame_id: str,
              stamp: TimeMsg, msg: PointCloud2 | None = None) -> PointCloud2:
    T = node_tension(out, first, last)
    data = np.empty(len(out.nodes), dtype=_CLOUD)
    data["x"], data["y"], data["z"] = out.nodes[:, 0], out.nodes[:, 1], out.nodes[:, 2]
    data["tension"], data["line"] = T, node_line
    msg = PointCloud2() if msg is None else msg
    put_stamp(msg.header.stamp, stamp)
    msg.header.frame_id = frame_id
    if msg.width != len(data) or not msg.fields:
        msg.height, msg.width = 1, len(data)
        msg.fields = [PointField(name=n, offset=_CLOUD.fields[n][1],
                                 datatype=PointField.UINT32 if n == "line"
                                 else PointField.FLOAT32, count=1) for n in _CLOUD.names]
        msg.is_bigendian, msg.point_step = False, _CLOUD.itemsize
        msg.row_step, msg.is_dense = _CLOUD.itemsize * len(data), True
    msg.data = array("B", data.tobytes())
    return msg


def cloud_to_array(msg: PointCloud2) -> np.ndarray:
    return np.frombuffer(bytes(msg.data), dtype=_CLOUD)


def status(name: str, level: int, message: str, values: dict) -> DiagnosticStatus:
    return DiagnosticStatus(level=level,
                            name=name, message=message, hardware_id="mooring_ros",
                            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
