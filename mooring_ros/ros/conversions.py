"""Conversions between ROS messages and the numerical core (Pose, Twist, Outputs).

The ROS-free part (stamps, poses and twists of input messages, the node cloud's layout, the
tension colours) is :mod:`mooring_ros.io.message_fields`, re-exported here."""
from __future__ import annotations

from array import array

import numpy as np
from builtin_interfaces.msg import Time as TimeMsg
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PointStamped, Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import PointCloud2, PointField
from std_msgs.msg import ColorRGBA, Float64MultiArray, MultiArrayDimension
from visualization_msgs.msg import Marker, MarkerArray

from ..core.kinematics import Pose, Twist
from ..core.system import Outputs
from ..io.message_fields import (  # noqa: F401  (re-exported for the ROS layer)
    _CLOUD, Stamp, cloud_to_array, finite_difference_twist, node_tension, odometry_fields,
    pose_from_msg, stamp_ns, stamp_to_sec, tension_rgb, twist_from_msg, twist_from_values,
    twist_in_body)

#: the rods' colour in the markers (a light steel grey, opaque)
ROD_RGBA = (0.75, 0.75, 0.78, 1.0)


def copy_stamp(stamp) -> TimeMsg:
    """The same builtin_interfaces/Time, integer seconds and nanoseconds (no float round trip):
    outputs carry their input's stamp unchanged, so replies match inputs by equality."""
    return TimeMsg(sec=int(stamp.sec), nanosec=int(stamp.nanosec))


def sec_to_stamp(t: float) -> TimeMsg:
    ns = int(round(t * 1e9))
    return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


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


def _fast(cls, names: str) -> bool:
    """Whether ``cls`` (a generated rosidl message class) keeps the fields ``names`` in the
    slots ``_<name>`` that :func:`_points` and :func:`_colours` set directly."""
    return {"_" + n for n in names} | {"_check_fields"} <= set(getattr(cls, "__slots__", ()))


_FAST_POINT, _FAST_COLOUR = _fast(Point, "xyz"), _fast(ColorRGBA, "rgba")


def _points(xyz: np.ndarray) -> list:
    """geometry_msgs/Point of each row (x, y, z): their slots set directly, without the
    generated constructor's checks per field (the values are Python floats, as the checks
    require), several times faster for the markers' thousands of points; the constructor where
    the class does not have those slots."""
    rows = np.asarray(xyz, dtype=float).tolist()
    if not _FAST_POINT:
        return [Point(x=x, y=y, z=z) for x, y, z in rows]
    new, out = Point.__new__, []
    for x, y, z in rows:
        p = new(Point)
        p._check_fields, p._x, p._y, p._z = False, x, y, z
        out.append(p)
    return out


def _colours(x: np.ndarray) -> list:
    """std_msgs/ColorRGBA of each tension fraction (:func:`tension_rgb`), opaque; as
    :func:`_points`."""
    rows = tension_rgb(x).astype(float).tolist()
    if not _FAST_COLOUR:
        return [ColorRGBA(r=r, g=g, b=b, a=1.0) for r, g, b in rows]
    new, out = ColorRGBA.__new__, []
    for r, g, b in rows:
        c = new(ColorRGBA)
        c._check_fields, c._r, c._g, c._b = False, r, g, b
        c.a = 1.0                          # (its public setter: opaque)
        out.append(c)
    return out


def markers_msg(out: Outputs, first, last, frame_id: str, t_max: float,
                stamp: TimeMsg, cylinders=()) -> MarkerArray:
    """The lines (LINE_STRIP coloured by tension), anchors, fairleads and free points (SPHERE_LIST)
    and each rod of ``cylinders`` (:func:`rod_marker`)."""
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
    arr.markers += [rod_marker(i, c, frame_id, stamp) for i, c in enumerate(cylinders)]
    return arr


def rod_marker(i: int, cylinder, frame_id: str, stamp: TimeMsg) -> Marker:
    """Rod ``i`` as a CYLINDER marker (namespace ``rods``, id ``i``): ``cylinder`` is (name,
    centre, quaternion xyzw turning z onto the rod's axis, length, diameter) as
    ``MooringSystem.cylinders`` gives it; RViz draws a CYLINDER along its pose's z axis, of
    diameters scale.x, scale.y and height scale.z, centred on the pose."""
    _, centre, quat, length, diameter = cylinder
    m = Marker()
    m.header.stamp, m.header.frame_id = copy_stamp(stamp), frame_id
    m.ns, m.id, m.type, m.action = "rods", i, Marker.CYLINDER, Marker.ADD
    p, q = m.pose.position, m.pose.orientation
    p.x, p.y, p.z = (float(v) for v in centre)
    q.x, q.y, q.z, q.w = (float(v) for v in quat)
    m.scale.x = m.scale.y = float(diameter)
    m.scale.z = float(length)
    m.color = ColorRGBA(r=ROD_RGBA[0], g=ROD_RGBA[1], b=ROD_RGBA[2], a=ROD_RGBA[3])
    return m


def odometry_msg(pose: Pose, twist: Twist, frame_id: str, child_frame_id: str, stamp: TimeMsg,
                 msg: Odometry | None = None) -> Odometry:
    """A free body's state as nav_msgs/Odometry: the pose in ``frame_id`` (the world frame),
    the twist in the child frame ``child_frame_id`` (the body's axes, as nav_msgs defines it:
    the world-axes velocities of ``twist`` rotated by the body's R^T,
    :func:`~mooring_ros.io.message_fields.twist_in_body`); the covariances stay zero (a
    simulated state: no estimate of its uncertainty)."""
    msg = Odometry() if msg is None else msg
    put_stamp(msg.header.stamp, stamp)
    msg.header.frame_id, msg.child_frame_id = frame_id, child_frame_id
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    p.x, p.y, p.z = np.asarray(pose.position, dtype=float).tolist()
    q.x, q.y, q.z, q.w = np.asarray(pose.orientation, dtype=float).tolist()
    v, w = twist_in_body(pose, twist)
    t = msg.twist.twist
    (t.linear.x, t.linear.y, t.linear.z), (t.angular.x, t.angular.y, t.angular.z) = \
        v.tolist(), w.tolist()
    return msg


def nodes_msg(out: Outputs, first, last, node_line: np.ndarray, frame_id: str,
              stamp: TimeMsg, msg: PointCloud2 | None = None, rods=()) -> PointCloud2:
    """Every line node (x, y, z, tension, line index), then each rod's nodes of ``rods``
    ((name, nodes (N + 1, 3)) each, end A first) with tension 0 and ``line`` the number of
    lines plus the rod's index."""
    T = node_tension(out, first, last)
    n = len(out.nodes)
    data = np.empty(n + sum(len(r) for _, r in rods), dtype=_CLOUD)
    data["x"][:n], data["y"][:n], data["z"][:n] = out.nodes[:, 0], out.nodes[:, 1], \
        out.nodes[:, 2]
    data["tension"][:n], data["line"][:n] = T, node_line
    for i, (_, xyz) in enumerate(rods):
        k = n + len(xyz)
        data["x"][n:k], data["y"][n:k], data["z"][n:k] = xyz[:, 0], xyz[:, 1], xyz[:, 2]
        data["tension"][n:k], data["line"][n:k] = 0.0, len(first) + i
        n = k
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


def status(name: str, level: int, message: str, values: dict) -> DiagnosticStatus:
    return DiagnosticStatus(level=level,
                            name=name, message=message, hardware_id="mooring_ros",
                            values=[KeyValue(key=k, value=str(v)) for k, v in values.items()])
