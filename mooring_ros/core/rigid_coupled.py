"""The coupled rods and bodies of a file with lines, moved by their inputs (issue 23 item 1).

In a MoorDyn file with lines, a Coupled or CoupledPinned rod and a Coupled body that carries
rods (``Body<n>`` rods: :func:`.moordyn_file._carrying`; its points then are points of the
rigid body, :mod:`.moordyn_attach`) are rigid objects of the :class:`~.rigid.RigidSystem`
whose state rows follow their input instead of being integrated (MoorDyn's ``Rod::
initiateStep``/``setKinematics`` of a coupled rod, ``Body::initiateStep`` of a coupled body):

- a Coupled body: its reference point and axes from the body's pose and twist (the lines'
  body input of the same name: ``MooringSystem``'s ``pose``/``bodies``), its rods and points
  carried rigidly (:func:`.kernel.rigid.rigid_kinematics`);
- a Coupled rod: end A and its axis from MoorDyn's 6 coordinates (:func:`.rigid_drive.rod_rows`:
  x, y, z of end A, roll, pitch, yaw turning the input axis), a CoupledPinned rod: end A from
  its 3, its axis free (the kernel's pinned rod, about its moving end A).

:class:`CoupledRows` keeps those rows' last input positions and velocities; each step puts
them on the cubic Hermite path to the next input (the prescribed rows of the schemes,
:func:`.kernel.schemes._boundary`, with the lines' coupled points) and sets the objects'
accelerations over the step (the change of the input velocities by the step: MoorDyn's
``a6`` of a coupled object), which their reaction (:meth:`~.rigid.RigidSystem.body_force`,
:meth:`~.rigid.RigidSystem.rod_force`: MoorDyn-C 2.7.2's ``Step`` return, its ``BODY<n>F``,
``ROD<n>F`` channels) takes off.
"""
from __future__ import annotations

import numpy as np

from .kinematics import Pose, Twist, euler_rates_to_omega
from .rigid_drive import coupled_rods, pin_acceleration, rod_rows


def _body_rows(pose, twist) -> tuple[np.ndarray, np.ndarray]:
    """Rows (reference point, x axis, z axis) and their velocities of a body at ``pose``
    moving with ``twist`` (world axes, as the package's motion inputs)."""
    R = pose.rotation()
    w = np.asarray(twist.angular, dtype=float)
    e1, e3 = R[:, 0], R[:, 2]
    return (np.array([np.asarray(pose.position, dtype=float), e1, e3]),
            np.array([np.asarray(twist.linear, dtype=float), np.cross(w, e1), np.cross(w, e3)]))


class CoupledRows:
    """The driven rows of the coupled bodies and rods of ``rs`` (a
    :class:`~.rigid.RigidSystem`; rows counted in its state), their last inputs."""

    def __init__(self, rs):
        self.rs = rs
        model = rs.model
        self.bodies = [(i, b.name) for i, b in enumerate(model.bodies) if b.kind == "coupled"]
        self.rods = coupled_rods(model)
        rows = []
        for i, _ in self.bodies:
            k = int(rs.body_row[i])
            rows += [k, k + 1, k + 2]
        for i, _, c in self.rods:
            k = int(rs.rod_row[i])
            rows += [k, k + 1] if c == 6 else [k]
        self.rows = np.array(rows, dtype=np.int64)
        self.q0 = {i: rs.r[int(rs.rod_row[i]) + 1].copy() for i, _, _ in self.rods}
        self.x = rs.r[self.rows].copy()
        self.v = np.zeros_like(self.x)
        self.w = np.zeros((len(model.bodies), 3))       # coupled bodies' angular velocities
        self.rod_w = np.zeros((len(model.rods), 3))     # Coupled rods' angular velocities

    def __bool__(self) -> bool:
        return bool(len(self.rows))

    def names(self) -> tuple[str, ...]:
        """The coupled rods' names ("rod1", ...), MoorDyn's order."""
        return tuple(name for _, name, _ in self.rods)

    def target(self, poses: dict, rods: dict | None):
        """(positions, velocities, body angular velocities, rod angular velocities) of the
        rows at the inputs: each coupled body's (Pose, Twist) in ``poses`` (by name), each
        coupled rod's (coordinates, rates) in ``rods`` (by name: 6 or 3 each) or (Pose, Twist)
        (end A's position and velocity; the rotation turning the rod's input axis and the
        angular velocity, world axes: ignored for a CoupledPinned rod, whose axis is free); a
        rod not in ``rods`` keeps its last input."""
        rods = dict(rods or {})
        unknown = [k for k in rods if k not in self.names()]
        if unknown:
            raise ValueError(f"rods: {', '.join(map(repr, unknown))}: not a coupled rod "
                             f"(coupled: {', '.join(self.names()) or 'none'})")
        x, v = self.x.copy(), self.v.copy()
        w, rw = self.w.copy(), self.rod_w.copy()
        k = 0
        for i, name in self.bodies:
            pose, twist = poses[name]
            x[k:k + 3], v[k:k + 3] = _body_rows(pose, twist)
            w[i] = np.asarray(twist.angular, dtype=float)
            k += 3
        for i, name, c in self.rods:
            m = 2 if c == 6 else 1
            if name in rods and isinstance(rods[name][0], Pose):    # the node's pose input
                pose, twist = rods[name]
                twist = twist or Twist()
                w = np.asarray(twist.angular, dtype=float)
                q = pose.rotation() @ self.q0[i]
                x[k:k + m] = np.array([np.asarray(pose.position, dtype=float), q])[:m]
                v[k:k + m] = np.array([np.asarray(twist.linear, dtype=float),
                                       np.cross(w, q)])[:m]
                rw[i] = w if c == 6 else 0.0
            elif name in rods:
                coords, rates = (np.asarray(a, dtype=float).ravel() for a in rods[name])
                if coords.size != c or rates.size != c or not (
                        np.all(np.isfinite(coords)) and np.all(np.isfinite(rates))):
                    raise ValueError(f"rods: {name!r}: expected {c} finite coordinates and "
                                     f"{c} rates, got {coords.size} and {rates.size}")
                x[k:k + m], v[k:k + m] = rod_rows(self.q0[i], coords, rates)
                if c == 6:
                    rw[i] = euler_rates_to_omega(coords[3], coords[4], coords[5], rates[3:6])
            k += m
        return x, v, w, rw

    def accept(self, target, H: float | None) -> None:
        """Take ``target`` (:meth:`target`) as the last input; with the step ``H`` (s), set the
        objects' accelerations over it (the input velocities' change by H)."""
        x, v, w, rw = target
        if H:
            rs, k = self.rs, 0
            for i, _ in self.bodies:
                rs.body_a6[i, :3] = (v[k] - self.v[k]) / H
                rs.body_a6[i, 3:] = (w[i] - self.w[i]) / H
                for j, b in rs.pinned:          # its pins' (rods Body<n>Pinned)
                    if b == i:
                        rs.arrays["rod_aA"][j] = pin_acceleration(
                            rs.body_a6[i], self.x[k + 1], self.x[k + 2],
                            rs.arrays["rod_local"][j])
                k += 3
            for i, _, c in self.rods:
                rs.rod_a6[i, :3] = (v[k] - self.v[k]) / H
                rs.rod_a6[i, 3:] = (rw[i] - self.rod_w[i]) / H if c == 6 else 0.0
                rs.arrays["rod_aA"][i] = rs.rod_a6[i, :3]
                k += 2 if c == 6 else 1
        self.x, self.v, self.w, self.rod_w = x, v, w, rw


def carried(model, att_node, att_kind, att_obj) -> np.ndarray:
    """The line end nodes of ``att_node`` (with their ``att_kind``, ``att_obj``: the kernel's
    attachments) that a coupled object carries: on a coupled body's point, on a coupled rod's
    end, on the end of a rod on a coupled body."""
    bodies = {b.name: j for j, b in enumerate(model.bodies)}
    out = []
    for nd, kind, o in zip(att_node, att_kind, att_obj):
        if kind == 2:
            moved = model.bodies[o].kind == "coupled"
        else:
            rod = model.rods[o]
            moved = rod.kind in ("coupled", "coupled_pinned") or bool(
                rod.body and model.bodies[bodies[rod.body]].kind == "coupled")
        if moved:
            out.append(int(nd))
    return np.array(out, dtype=np.int64)
