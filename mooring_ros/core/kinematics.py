"""Rigid-body platform motion: pose, twist and the fairlead kinematics they imply.

Pose: position of the platform reference point in the world frame (m) and the body-to-world
orientation quaternion (x, y, z, w). Euler angles follow REP-103 roll-pitch-yaw about fixed
x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll). Twist: linear velocity of the reference point and
angular velocity, both in world axes (m/s, rad/s).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")


def quaternion_from_euler(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return np.array([sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy,
                     cr * cp * sy - sr * sp * cy,
                     cr * cp * cy + sr * sp * sy])


def euler_from_quaternion(q) -> list[float]:
    """roll, pitch, yaw (rad) of a unit quaternion (x, y, z, w), R = Rz(yaw) Ry(pitch) Rx(roll)
    (REP-103): the inverse of :func:`quaternion_from_euler`."""
    R = rotation_matrix(np.asarray(q, dtype=float))
    return [float(np.arctan2(R[2, 1], R[2, 2])), float(-np.arcsin(np.clip(R[2, 0], -1.0, 1.0))),
            float(np.arctan2(R[1, 0], R[0, 0]))]


def rotation_matrix(q: np.ndarray) -> np.ndarray:
    """Body-to-world rotation of a unit quaternion (x, y, z, w) (kernel.rotation, the one
    rotation of the package)."""
    from .kernel import rotation
    R = np.empty((3, 3))
    rotation(np.ascontiguousarray(q, dtype=float), R)
    return R


def euler_rates_to_omega(roll: float, pitch: float, yaw: float,
                         rates: np.ndarray) -> np.ndarray:
    """World-frame angular velocity from roll, pitch, yaw rates (fixed-axis RPY)."""
    cy, sy = math.cos(yaw), math.sin(yaw)
    cp, sp = math.cos(pitch), math.sin(pitch)
    E = np.array([[cp * cy, -sy, 0.0], [cp * sy, cy, 0.0], [-sp, 0.0, 1.0]])
    return E @ np.asarray(rates, dtype=float)


@dataclass(frozen=True)
class Pose:
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    orientation: np.ndarray = field(default_factory=lambda: np.array([0.0, 0.0, 0.0, 1.0]))

    @staticmethod
    def from_euler(x: float, y: float, z: float, roll: float = 0.0, pitch: float = 0.0,
                   yaw: float = 0.0) -> "Pose":
        return Pose(np.array([x, y, z], dtype=float), quaternion_from_euler(roll, pitch, yaw))

    def rotation(self) -> np.ndarray:
        return rotation_matrix(np.asarray(self.orientation, dtype=float))


@dataclass(frozen=True)
class Twist:
    linear: np.ndarray = field(default_factory=lambda: np.zeros(3))
    angular: np.ndarray = field(default_factory=lambda: np.zeros(3))


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (N, 3) arrays (or 3-vectors), without np.cross' axis handling."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def check_motion(pose: Pose, twist: Twist) -> None:
    """Reject non-finite or malformed motion with a message naming the field."""
    parts = (pose.position, pose.orientation, twist.linear, twist.angular)
    from .kernel import motion_ok
    if all(type(a) is np.ndarray and a.dtype == np.float64 and a.shape == (n,)
           for a, n in zip(parts, (3, 4, 3, 3))) and motion_ok(*parts):
        return                           # the common case (kernel.motion_ok, the one check)
    for name, value, n in (("pose.position", pose.position, 3),
                           ("pose.orientation", pose.orientation, 4),
                           ("twist.linear", twist.linear, 3),
                           ("twist.angular", twist.angular, 3)):
        a = np.asarray(value, dtype=float)
        if a.shape != (n,):
            raise ValueError(f"{name}: expected {n} values, got shape {a.shape}")
        if not math.isfinite(float(a.sum())):
            raise ValueError(f"{name}: must be finite, got {a.tolist()}")
    q = np.asarray(pose.orientation, dtype=float)
    norm = math.sqrt(float(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]))
    if abs(norm - 1.0) > 1e-3:
        raise ValueError(f"pose.orientation: quaternion norm {norm:.6g} is not 1")


def interpolate(pose0: Pose, twist0: Twist, pose1: Pose, twist1: Twist,
                s: float) -> tuple[Pose, Twist]:
    """The rigid-body state a fraction ``s`` (0..1) of the way from state 0 to state 1: the
    position and the twist linearly, the orientation along the shortest great arc (slerp)."""
    q0 = np.asarray(pose0.orientation, dtype=float)
    q1 = np.asarray(pose1.orientation, dtype=float)
    c = float(np.dot(q0, q1))
    if c < 0.0:                      # q and -q are the same rotation: take the short way
        q1, c = -q1, -c
    if c > 1.0 - 1e-12:
        q = q0 + s * (q1 - q0)
    else:
        a = math.acos(c)
        q = (math.sin((1.0 - s) * a) * q0 + math.sin(s * a) * q1) / math.sin(a)
    lerp = (lambda a, b: (1.0 - s) * np.asarray(a, dtype=float) + s * np.asarray(b, dtype=float))
    return (Pose(lerp(pose0.position, pose1.position), q / np.linalg.norm(q)),
            Twist(lerp(twist0.linear, twist1.linear), lerp(twist0.angular, twist1.angular)))


def fairlead_kinematics(pose: Pose, twist: Twist,
                        body_points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World positions and velocities of body-fixed points; also their world offsets R r_b.

    x = p + R b, v = v_p + omega x (R b), with R of :func:`rotation_matrix`.
    """
    from .kernel import rigid_points
    pos, vel, arm = (np.empty_like(body_points) for _ in range(3))
    rigid_points(np.asarray(pose.position, dtype=float), np.asarray(pose.orientation, float),
                 np.asarray(twist.linear, dtype=float), np.asarray(twist.angular, float),
                 body_points, pos, vel, arm)
    return pos, vel, arm


class Hermite:
    """Cubic Hermite interpolation of points between two states (position and velocity)."""

    def __init__(self, t0: float, p0: np.ndarray, v0: np.ndarray, t1: float, p1: np.ndarray,
                 v1: np.ndarray):
        self.t0, self.h = t0, t1 - t0
        h = self.h
        # p(s) = c0 + c1 s + c2 s^2 + c3 s^3, s in [0, 1]
        self.c0 = p0
        self.c1 = h * v0
        self.c2 = 3 * (p1 - p0) - h * (2 * v0 + v1)
        self.c3 = 2 * (p0 - p1) + h * (v0 + v1)

    def end_acceleration(self) -> np.ndarray:
        """Acceleration at the end of the interval (s = 1)."""
        return (2 * self.c2 + 6 * self.c3) / (self.h * self.h)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = (t - self.t0) / self.h
        p = self.c0 + s * (self.c1 + s * (self.c2 + s * self.c3))
        v = (self.c1 + s * (2 * self.c2 + 3 * s * self.c3)) / self.h
        a = (2 * self.c2 + 6 * s * self.c3) / (self.h * self.h)
        return p, v, a
