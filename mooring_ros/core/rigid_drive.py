"""Coupled rods and bodies driven by a motion input: their state rows on the schemes'
prescribed path.

A Coupled rod takes MoorDyn's 6 coordinates (docs/moordyn_internals.md section 5): end A's
x, y, z (m) and roll, pitch, yaw (rad) turning the rod's input axis q0 (zero angles: the file's
orientation), q = R q0 with R = Rz(yaw) Ry(pitch) Rx(roll) as every pose of the package; a
CoupledPinned rod takes the 3 of end A, its axis stays free. The rates are the coordinates'
time derivatives; the angular velocity is the world one of those angle rates
(:func:`~.kinematics.euler_rates_to_omega`). A Coupled body takes the same 6 of its reference
point and orientation (MoorDyn's; its rows: the point and its x and z axes). MoorDyn's column
order: the coupled bodies by number, then the coupled rods.

In the kernel's layout (:mod:`.kernel.rigid`) a rod's row ``k`` is end A and row ``k + 1`` its
axis; a driven row is one of the schemes' prescribed rows (``fair``), moved on the cubic
Hermite path of its positions and velocities at the step's two ends (the path of the lines'
coupled points, :func:`.kernel.schemes._boundary`). MoorDyn-C moves its coupled objects as
x + v tau from the step's start instead: the two agree to second order in the step.
"""
from __future__ import annotations

import numpy as np

from .kinematics import euler_rates_to_omega, quaternion_from_euler, rotation_matrix

#: the columns of a coupled rod's motion input by its kind
COLUMNS = {"coupled": 6, "coupled_pinned": 3}


def _number(name: str, prefix: str):
    tail = name[len(prefix):]
    return (0, int(tail)) if tail.isdigit() else (1, tail)


def coupled_rods(model) -> list[tuple[int, str, int]]:
    """(index, name, columns) of the model's coupled rods in MoorDyn's order (by number)."""
    out = [(i, r.name, COLUMNS[r.kind]) for i, r in enumerate(model.rods) if r.kind in COLUMNS]
    return sorted(out, key=lambda x: _number(x[1], "rod"))


def coupled_bodies(model) -> list[tuple[int, str, int]]:
    """(index, name, 6) of the model's coupled bodies in MoorDyn's order (by number)."""
    out = [(i, b.name, 6) for i, b in enumerate(model.bodies) if b.kind == "coupled"]
    return sorted(out, key=lambda x: _number(x[1], "body"))


def pinned_to_coupled(model) -> list[tuple[int, int]]:
    """(rod index, body index) of the rods pinned to a coupled body (``Body<n>Pinned``)."""
    bodies = {b.name: j for j, b in enumerate(model.bodies)}
    return [(i, bodies[r.body]) for i, r in enumerate(model.rods)
            if r.kind == "pinned" and r.body and model.bodies[bodies[r.body]].kind == "coupled"]


def pin_acceleration(a6: np.ndarray, e1: np.ndarray, e3: np.ndarray,
                     local: np.ndarray) -> np.ndarray:
    """The acceleration a + alpha x d (3,) of a pin at ``local`` (body frame) on a body of
    axes ``e1``, ``e3`` moving with the acceleration ``a6`` (its reference point's and its
    angular one): what the body's motion gives the pin beyond its centripetal part (the
    kernel's, w x (w x d)); MoorDyn's end A acceleration of a rod pinned to a coupled body."""
    R = np.column_stack([e1, np.cross(e3, e1), e3])
    return np.asarray(a6[:3], dtype=float) + np.cross(a6[3:], R @ np.asarray(local[:3]))


def body_rows(coords: np.ndarray, rates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and velocities ((3, 3) each: reference point, x axis, z axis) of a Coupled
    body at its 6 ``coords`` with their ``rates``."""
    c = np.asarray(coords, dtype=float)
    d = np.asarray(rates, dtype=float)
    R = rotation_matrix(quaternion_from_euler(*c[3:6]))
    w = euler_rates_to_omega(c[3], c[4], c[5], d[3:6])
    e1, e3 = R[:, 0], R[:, 2]
    return np.array([c[:3], e1, e3]), np.array([d[:3], np.cross(w, e1), np.cross(w, e3)])


def rod_rows(q0: np.ndarray, coords: np.ndarray,
             rates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Positions and velocities ((2, 3) each: end A, axis) of a Coupled rod of input axis
    ``q0`` at its 6 ``coords`` with their ``rates``; of a CoupledPinned one ((1, 3) each: end
    A) at its 3."""
    c = np.asarray(coords, dtype=float)
    d = np.asarray(rates, dtype=float)
    if c.size == 3:
        return c.reshape(1, 3).copy(), d.reshape(1, 3).copy()
    R = rotation_matrix(quaternion_from_euler(*c[3:6]))
    q = R @ q0
    w = euler_rates_to_omega(c[3], c[4], c[5], d[3:6])
    return np.array([c[:3], q]), np.array([d[:3], np.cross(w, q)])


def hermite(x0, v0, x1, v1, H: float):
    """The coefficients c0..c3 ((K, 3) each) of the cubic x(s) = c0 + s (c1 + s (c2 + s c3)),
    s = tau / H, through (x0, v0) at s = 0 and (x1, v1) at s = 1 (the schemes' path)."""
    c0 = np.array(x0, dtype=float)
    c1 = H * np.asarray(v0, dtype=float)
    c2 = 3.0 * (x1 - x0) - 2.0 * H * v0 - H * v1
    c3 = 2.0 * (x0 - x1) + H * v0 + H * v1
    return c0, np.ascontiguousarray(c1), np.ascontiguousarray(c2), np.ascontiguousarray(c3)


class RodDrive:
    """The driven rows of a rigid system's coupled bodies and rods and their motion sources:
    ``motion`` maps a body's or rod's name to an object with ``coordinates(t) -> (coords,
    rates)`` (6 or 3 each, :class:`~mooring_ros.io.motion.TimeSeriesMotion` or ``PointSeries``;
    sample times from ``t_zero``). ``q0`` (R, 3): each rod's input axis; ``rod_row``,
    ``body_row``: each object's first row. ``sources``: (kind 'body'|'rod', index, source,
    columns)."""

    def __init__(self, model, motion: dict, q0: np.ndarray, rod_row: np.ndarray,
                 t_zero: float = 0.0, body_row: np.ndarray | None = None):
        self.sources, rows = [], []
        for i, name, n in coupled_bodies(model):
            if name in motion:
                self.sources.append(("body", i, motion[name], n))
                rows += [body_row[i], body_row[i] + 1, body_row[i] + 2]
        for i, name, n in coupled_rods(model):
            if name not in motion:
                continue
            self.sources.append(("rod", i, motion[name], n))
            rows += [rod_row[i]] if n == 3 else [rod_row[i], rod_row[i] + 1]
        self.rows = np.array(rows, dtype=np.int64)
        self.q0 = q0
        self.t_zero = float(t_zero)

    def __bool__(self) -> bool:
        return bool(self.sources)

    def state(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Positions and velocities (len(rows), 3) of the driven rows at time t."""
        xs, vs = [], []
        for kind, i, src, _ in self.sources:
            c, d = src.coordinates(self.t_zero + t)
            if kind == "body":
                x, v = body_rows(c, d)
            else:
                x, v = rod_rows(self.q0[i], np.asarray(c), np.asarray(d))
            xs.append(x)
            vs.append(v)
        return np.concatenate(xs), np.concatenate(vs)

    def accelerations(self, t0: float, t1: float) -> list[tuple[str, int, np.ndarray]]:
        """(kind, index, the acceleration of its end A or reference point and its angular
        acceleration (6,)) of each driven object over [t0, t1]: the change of its input
        velocities over the step by the step (a CoupledPinned rod's angular one is its own:
        zero here)."""
        out = []
        for kind, i, src, n in self.sources:
            a6 = np.zeros(6)
            (c0, d0), (c1, d1) = (src.coordinates(self.t_zero + t) for t in (t0, t1))
            a6[:3] = (np.asarray(d1[:3]) - np.asarray(d0[:3])) / (t1 - t0)
            if n == 6:
                w0 = euler_rates_to_omega(c0[3], c0[4], c0[5], np.asarray(d0[3:6]))
                w1 = euler_rates_to_omega(c1[3], c1[4], c1[5], np.asarray(d1[3:6]))
                a6[3:] = (w1 - w0) / (t1 - t0)
            out.append((kind, i, a6))
        return out

    def place(self, r: np.ndarray, v: np.ndarray, t: float) -> None:
        """Put the driven rows of (r, v) at their state of time t."""
        x, xd = self.state(t)
        r[self.rows] = x
        v[self.rows] = xd
