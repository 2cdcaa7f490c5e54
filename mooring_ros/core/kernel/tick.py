"""The one-call tick of a single body in still water (:func:`tick_central_difference`) and the
outputs' compiled parts: the one rotation of a quaternion (:func:`rotation`), the body's points
(:func:`rigid_points`), the one motion check (:func:`motion_ok`), the end loads and their
assembly."""
from __future__ import annotations

import math
from collections import namedtuple

import numpy as np
from numba import njit

from .forces import _accel_ends, _accel_sel, ends_only
from .schemes import advance_central_difference


@njit(cache=True)
def rotation(quat, R):
    """Body-to-world rotation R (3, 3) of the quaternion (x, y, z, w), normalised first: the
    one rotation of the package (kinematics.rotation_matrix and :func:`rigid_points`)."""
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    R[0, 0], R[0, 1], R[0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
    R[1, 0], R[1, 1], R[1, 2] = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
    R[2, 0], R[2, 1], R[2, 2] = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)


@njit(cache=True)
def rigid_points(pos, quat, lin, ang, body, out_pos, out_vel, out_arm):
    """World position, velocity and offset R b of body-fixed points b (R of :func:`rotation`)."""
    R = np.empty((3, 3))
    rotation(quat, R)
    R00, R01, R02 = R[0, 0], R[0, 1], R[0, 2]
    R10, R11, R12 = R[1, 0], R[1, 1], R[1, 2]
    R20, R21, R22 = R[2, 0], R[2, 1], R[2, 2]
    for j in range(body.shape[0]):
        b0, b1, b2 = body[j, 0], body[j, 1], body[j, 2]
        a0 = R00 * b0 + R01 * b1 + R02 * b2
        a1 = R10 * b0 + R11 * b1 + R12 * b2
        a2 = R20 * b0 + R21 * b1 + R22 * b2
        out_arm[j, 0], out_arm[j, 1], out_arm[j, 2] = a0, a1, a2
        out_pos[j, 0], out_pos[j, 1], out_pos[j, 2] = pos[0] + a0, pos[1] + a1, pos[2] + a2
        out_vel[j, 0] = lin[0] + ang[1] * a2 - ang[2] * a1
        out_vel[j, 1] = lin[1] + ang[2] * a0 - ang[0] * a2
        out_vel[j, 2] = lin[2] + ang[0] * a1 - ang[1] * a0


@njit(cache=True)
def rigid_points_of_poses(pos, quat, body, out):
    """The body-fixed points ``body`` (K, 3) at each pose ``pos[i]``, ``quat[i]``:
    ``out[i]`` = p + R b (:func:`rigid_points`, the one rotation), for a block of poses."""
    zero = np.zeros(3)
    vel, arm = np.empty_like(body), np.empty_like(body)
    for i in range(pos.shape[0]):
        rigid_points(pos[i], quat[i], zero, zero, body, out[i], vel, arm)


@njit(cache=True)
def motion_ok(pos, quat, lin, ang):
    """The test of a well-formed motion (the one motion check; kinematics.check_motion names
    the field that fails it): every component finite and the quaternion's norm 1 within
    1e-3."""
    total = 0.0
    n2 = 0.0
    for c in range(3):
        total += pos[c] + lin[c] + ang[c]
    for c in range(4):
        total += quat[c]
        n2 += quat[c] * quat[c]
    return math.isfinite(total) and abs(math.sqrt(n2) - 1.0) <= 1e-3


@njit(cache=True)
def end_loads(r, v, data, ends, end_row, acc_moving, released, acc, out, first_seg=None,
              last_seg=None):
    """Force of every line end on what holds it, for the state (r, v), in one call: the nodal
    forces and accelerations (:func:`_accel`), then F_n - M_n a_n of each end node
    n = ``ends[e]`` (its own mass block) with the end's acceleration: the moving node's
    prescribed one (``acc_moving[end_row[e]]``, row >= 0), zero on a fixed node, the node's own
    on a free one. Released ends (``released[e]``) carry none. The segment forces are left in
    ``data.T`` (the kernel's buffers). Only the ends get their own loads (``sel`` of
    :func:`nodal_forces`): the other nodes' forces and accelerations are not needed here.
    With the lines' end segments ``first_seg``, ``last_seg`` (where :func:`~.forces.ends_only`)
    only those segments are evaluated (:func:`~.forces._accel_ends`, the same doubles at the
    ends; the other segments' forces in ``data.T`` are then left as they were)."""
    if first_seg is None:
        _accel_sel(r, v, data, acc, ends)
    else:
        _accel_ends(r, v, data, acc, ends, first_seg, last_seg)
    F, am, q, free = data.F, data.am, data.q, data.free
    mass = data.mass
    for e in range(ends.shape[0]):
        n = ends[e]
        if released[e]:
            out[e, 0] = 0.0
            out[e, 1] = 0.0
            out[e, 2] = 0.0
            continue
        k = end_row[e]
        if k >= 0:
            a0, a1, a2 = acc_moving[k, 0], acc_moving[k, 1], acc_moving[k, 2]
        elif not free[n]:
            a0, a1, a2 = 0.0, 0.0, 0.0
        else:
            a0, a1, a2 = acc[n, 0], acc[n, 1], acc[n, 2]
        qa = q[n, 0] * a0 + q[n, 1] * a1 + q[n, 2] * a2
        out[e, 0] = F[n, 0] - (mass[n] * a0 + am[n] * (a0 - q[n, 0] * qa))
        out[e, 1] = F[n, 1] - (mass[n] * a1 + am[n] * (a1 - q[n, 1] * qa))
        out[e, 2] = F[n, 2] - (mass[n] * a2 + am[n] * (a2 - q[n, 2] * qa))


@njit(cache=True)
def assemble_ends(f_end, arm, end_row, end_body, rest, w_first_z, wrench, f_fair, f_anchor,
                  fair_t, anch_t):
    """The loads of the outputs from the end forces ``f_end`` (rows 2j: end A, 2j + 1: end B):
    the wrench on each body (the sum of its ends' forces and their moments about its origin, the
    ends' offsets ``arm[end_row[e]]``), the fairlead and anchor forces and their magnitudes. An
    anchor resting on the seabed (``rest[j]``) carries the line's pull, not the weight of its own
    half segment (``w_first_z[j]``, the weight of line j's first node), which rests on it."""
    for b in range(wrench.shape[0]):
        for c in range(6):
            wrench[b, c] = 0.0
    for e in range(f_end.shape[0]):
        b, k = end_body[e], end_row[e]
        if b < 0 or k < 0:
            continue
        fx, fy, fz = f_end[e, 0], f_end[e, 1], f_end[e, 2]
        ax, ay, az = arm[k, 0], arm[k, 1], arm[k, 2]
        wrench[b, 0] += fx
        wrench[b, 1] += fy
        wrench[b, 2] += fz
        wrench[b, 3] += ay * fz - az * fy
        wrench[b, 4] += az * fx - ax * fz
        wrench[b, 5] += ax * fy - ay * fx
    for j in range(f_fair.shape[0]):
        for c in range(3):
            f_fair[j, c] = f_end[2 * j + 1, c]
            f_anchor[j, c] = f_end[2 * j, c]
        if rest[j]:
            f_anchor[j, 2] -= w_first_z[j]
        fair_t[j] = math.sqrt(f_fair[j, 0] ** 2 + f_fair[j, 1] ** 2 + f_fair[j, 2] ** 2)
        anch_t[j] = math.sqrt(f_anchor[j, 0] ** 2 + f_anchor[j, 1] ** 2 + f_anchor[j, 2] ** 2)


@njit(cache=True)
def line_ends(T, nodes, first, first_seg, last_seg, released, on_seabed, tolerance, anch_lt,
              fair_lt, angle, vertical, uplift):
    """Per line: the axial tensions of its end segments (MoorDyn's API GetLineNodeTen; zero on a
    released end), and the anchor design check at end A: the first segment's angle above the
    horizontal, the line's upward pull on the anchor, and uplift (angle above ``tolerance``) on
    an anchor meant to stay on the seabed."""
    for j in range(first.shape[0]):
        ta = T[first_seg[j]]
        anch_lt[j] = 0.0 if released[j, 0] else abs(ta)
        fair_lt[j] = 0.0 if released[j, 1] else abs(T[last_seg[j]])
        n = first[j]
        dx = nodes[n + 1, 0] - nodes[n, 0]
        dy = nodes[n + 1, 1] - nodes[n, 1]
        a = math.atan2(nodes[n + 1, 2] - nodes[n, 2], math.sqrt(dx * dx + dy * dy))
        angle[j] = a
        vertical[j] = max(ta, 0.0) * math.sin(a)
        uplift[j] = on_seabed[j] and not released[j, 0] and a > tolerance


@njit(cache=True)
def tick_central_difference(n, h, t0, H, ta, s, r, v, a, have_a, pos, quat, lin, ang, fl0, flv0,
                            data, ends, lines, quick=False):
    """One output step (or one window of it) of a single body in still water in one call, as
    MooringSystem.step's general path does it in pieces: the body's points at the new pose
    (:func:`rigid_points` of ``ends.local``: ``fl``, ``vel``, ``arm``), their cubic Hermite path
    from the previous ones (``fl0``, ``flv0``) over [t0, t0 + H] (``ends.C``: its coefficients
    c0..c3, kinematics.Hermite's arithmetic), ``n`` central-difference steps of ``h`` from
    (r, v) at ``ta`` to t0 + s H (:func:`advance_central_difference`, in place, ``a`` its
    history), then the loads of that state (:func:`end_loads`, :func:`assemble_ends`,
    :func:`line_ends`) with the path's acceleration there (``acc``). ``data``: the lines'
    arrays (:class:`~.data.LineArrays`), ``ends``: where their ends are
    (:class:`~.data.EndMap`). Returns a :class:`TickResult`: its ``status`` TICK_DONE,
    TICK_NON_FINITE when the state became non-finite (the outputs are then meaningless), or
    TICK_BAD_MOTION, with nothing changed, when the motion is not finite or the quaternion's
    norm is not 1 within 1e-3 (:func:`motion_ok`: the caller's kinematics.check_motion then
    names the field). ``quick``: see :func:`tick_end`."""
    fl, vel, arm, acc, status = tick_start(pos, quat, lin, ang, fl0, flv0, H, s, ends)
    if status == TICK_DONE:
        C = ends.C
        advance_central_difference(n, h, ta, r, v, a, have_a, C[0], C[1], C[2], C[3], t0, H,
                                   ends.fair, ends.anch, ends.anchor_pos, data, False, _NO_COEF,
                                   0.0, 1.0, lines)
    return tick_end(status, r, v, data, ends, fl, vel, arm, acc, quick)


@njit(cache=True)
def tick_start(pos, quat, lin, ang, fl0, flv0, H, s, ends):
    """The first part of a one-call tick (:func:`tick_central_difference`): the motion's check
    (:func:`motion_ok`), the body's points at the new pose (``fl``, ``vel``, ``arm``), their
    cubic Hermite path from ``fl0``, ``flv0`` over [t0, t0 + H] into ``ends.C`` and its
    acceleration at t0 + s H (``acc``). Returns (fl, vel, arm, acc, status): TICK_DONE, or
    TICK_BAD_MOTION with the path not set."""
    K = ends.local.shape[0]
    fl, vel, arm, acc = np.empty((K, 3)), np.empty((K, 3)), np.empty((K, 3)), np.empty((K, 3))
    if not motion_ok(pos, quat, lin, ang):
        return fl, vel, arm, acc, TICK_BAD_MOTION
    rigid_points(pos, quat, lin, ang, ends.local, fl, vel, arm)
    hermite_path(fl0, flv0, fl, vel, H, s, ends.C, acc)
    return fl, vel, arm, acc, TICK_DONE


@njit(cache=True)
def hermite_path(fl0, flv0, fl, vel, H, s, C, acc):
    """The moving nodes' cubic Hermite path from the points ``fl0`` moving with ``flv0`` to
    ``fl`` moving with ``vel`` over a span of ``H`` (its coefficients c0..c3 into ``C``,
    kinematics.Hermite's arithmetic) and its acceleration at the fraction ``s`` (``acc``)."""
    c0, c1, c2, c3 = C[0], C[1], C[2], C[3]
    for j in range(fl.shape[0]):
        for c in range(3):
            p0, p1, v0, v1 = fl0[j, c], fl[j, c], flv0[j, c], vel[j, c]
            c0[j, c] = p0
            c1[j, c] = H * v0
            c2[j, c] = 3 * (p1 - p0) - H * (2 * v0 + v1)
            c3[j, c] = 2 * (p0 - p1) + H * (v0 + v1)
            acc[j, c] = (2 * c2[j, c] + 6 * s * c3[j, c]) / (H * H)


@njit(cache=True)
def hermite_basis(u, H):
    """The cubic Hermite's weights at the fraction ``u`` of a span of ``H`` (h00, h10 H, h01,
    h11 H): p(u) = h00 p0 + h10 H v0 + h01 p1 + h11 H v1."""
    u2, u3 = u * u, u * u * u
    return (2.0 * u3 - 3.0 * u2 + 1.0, (u3 - 2.0 * u2 + u) * H, 3.0 * u2 - 2.0 * u3,
            (u3 - u2) * H)


@njit(cache=True)
def hermite_point(fl0, flv0, fl1, flv1, H, u, out_pos, out_vel):
    """The points' cubic Hermite from (``fl0``, ``flv0``) to (``fl1``, ``flv1``) over a span of
    ``H``, at its fraction ``u``: their positions and velocities (:func:`hermite_path`'s
    cubic)."""
    h00, h10, h01, h11 = hermite_basis(u, H)
    u2 = u * u
    d00, d10 = (6 * u2 - 6 * u) / H, 3 * u2 - 4 * u + 1
    d01, d11 = (6 * u - 6 * u2) / H, 3 * u2 - 2 * u
    for j in range(fl0.shape[0]):
        for c in range(3):
            p0, p1, v0, v1 = fl0[j, c], fl1[j, c], flv0[j, c], flv1[j, c]
            out_pos[j, c] = h00 * p0 + h10 * v0 + h01 * p1 + h11 * v1
            out_vel[j, c] = d00 * p0 + d10 * v0 + d01 * p1 + d11 * v1


@njit(cache=True)
def tick_end(status, r, v, data, ends, fl, vel, arm, acc, quick=False):
    """The last part of a one-call tick: whether the state (r, v) is finite (else
    TICK_NON_FINITE), then its loads (:func:`end_loads`, :func:`assemble_ends`,
    :func:`line_ends`) with the path's acceleration ``acc``; the :class:`TickResult`.
    ``quick`` (a block's rows, kernel/block.py): the end loads from the lines' end segments
    alone where :func:`~.forces.ends_only` (the same doubles), the result's segment forces
    ``T`` then the last evaluation's inside the lines (the block gives its last row the
    whole pass's, :func:`whole_segment_forces`)."""
    nl = ends.first.shape[0]
    wrench = np.empty((ends.n_bodies, 6))
    f_fair, f_anchor = np.empty((nl, 3)), np.empty((nl, 3))
    fair_t, anch_t, anch_lt, fair_lt = np.empty(nl), np.empty(nl), np.empty(nl), np.empty(nl)
    angle, vertical, uplift = np.empty(nl), np.empty(nl), np.empty(nl, dtype=np.bool_)
    if status == TICK_DONE:
        total = 0.0
        for i in range(r.shape[0]):
            for c in range(3):
                total += r[i, c] + v[i, c]
        if not math.isfinite(total):
            status = TICK_NON_FINITE
        else:
            if quick and ends_only(data):
                end_loads(r, v, data, ends.ends, ends.end_row, acc, ends.released, ends.acc,
                          ends.f_end, ends.first_seg, ends.last_seg)
            else:
                end_loads(r, v, data, ends.ends, ends.end_row, acc, ends.released, ends.acc,
                          ends.f_end)
            assemble_ends(ends.f_end, arm, ends.end_row, ends.end_body, ends.rest, ends.w_first,
                          wrench, f_fair, f_anchor, fair_t, anch_t)
            line_ends(data.T, r, ends.first, ends.first_seg, ends.last_seg, ends.released2,
                      ends.on_seabed, ends.tolerance, anch_lt, fair_lt, angle, vertical, uplift)
    return TickResult(status, fl, vel, arm, acc, wrench, f_fair, f_anchor, fair_t, anch_t,
                      anch_lt, fair_lt, angle, vertical, uplift, data.T.copy())


@njit(cache=True)
def whole_segment_forces(res, r, v, data, ends):
    """``res`` (a quick :func:`tick_end`'s :class:`TickResult` of the state (r, v)) with the
    segment forces of the whole pass (:func:`end_loads` over every segment)."""
    if res.status != TICK_DONE:
        return res
    end_loads(r, v, data, ends.ends, ends.end_row, res.acc, ends.released, ends.acc, ends.f_end)
    return TickResult(res.status, res.fl, res.vel, res.arm, res.acc, res.wrench, res.f_fair,
                      res.f_anchor, res.fair_t, res.anch_t, res.anch_lt, res.fair_lt, res.angle,
                      res.vertical, res.uplift, data.T.copy())


@njit(cache=True)
def max_relative_change(a, b, scale):
    """max(|a - b| / scale) over the lines, as np.max(np.abs(a - b) / scale) (NaN when a term is
    NaN), without numpy's cost per call on arrays of a few lines: the accuracy control's snap
    measure, evaluated every tick."""
    m = -np.inf
    for j in range(a.shape[0]):
        x = abs(a[j] - b[j]) / scale[j]
        if x != x:
            return x
        if x > m:
            m = x
    return m


#: what :func:`tick_central_difference` returns
TICK_DONE, TICK_NON_FINITE, TICK_BAD_MOTION = 0, 1, 2
_NO_COEF = np.zeros((4, 0, 7))
#: what :func:`tick_central_difference` returns: the status, the body's points (positions,
#: velocities, offsets R b, accelerations at the window's end), the wrench on each body, the
#: fairlead and anchor forces and tensions, the end segments' tensions, the anchor check
#: (uplift angle, vertical force, uplift) and the segment tensions
TickResult = namedtuple("TickResult", (
    "status", "fl", "vel", "arm", "acc", "wrench", "f_fair", "f_anchor", "fair_t", "anch_t",
    "anch_lt", "fair_lt", "angle", "vertical", "uplift", "T"))
