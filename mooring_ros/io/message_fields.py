"""Message fields <-> the numerical core (Pose, Twist, tensions, node clouds), without ROS.

What the ROS layer and the rclpy-free readers of bags (loads, batch, viz) share: the stamps,
poses and twists of input messages, the fields of a serialized Odometry, the node cloud's
layout and the tension colour scale. Messages here are anything with the attributes of the ROS
messages (rclpy's, or those :mod:`mooring_ros.bag.codec` decodes); nothing imports ROS.
"""
from __future__ import annotations

import struct
from typing import NamedTuple

import numpy as np

from ..core.kinematics import Pose, Twist


def stamp_to_sec(stamp) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def stamp_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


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


def twist_in_body(pose: Pose, twist: Twist) -> tuple[np.ndarray, np.ndarray]:
    """The inverse of :func:`twist_from_values` with a pose: a world-axes twist's linear and
    angular velocities in the axes of the body at ``pose`` (R^T v, R^T w, R the pose's
    body-to-world rotation), as nav_msgs/Odometry carries its twist (in the child frame)."""
    Rt = pose.rotation().T
    return Rt @ np.asarray(twist.linear, dtype=float), Rt @ np.asarray(twist.angular, dtype=float)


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


def node_tension(out, first: np.ndarray, last: np.ndarray) -> np.ndarray:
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


_CLOUD = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("tension", "<f4"),
                   ("line", "<u4")])


def cloud_to_array(msg) -> np.ndarray:
    """The points of a mooring/nodes cloud (sensor_msgs/PointCloud2) as a structured array."""
    return np.frombuffer(bytes(msg.data), dtype=_CLOUD)
