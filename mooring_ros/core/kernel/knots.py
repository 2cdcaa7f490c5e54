"""The moving nodes' acceleration jumps at the input's knots, for ``integrator: auto``
(:mod:`~mooring_ros.core.scheme_choice`): the moving nodes follow a cubic Hermite curve from
tick to tick (:class:`~mooring_ros.core.kinematics.Hermite`), whose acceleration is linear in
a tick and jumps at a tick's start where the input is not smooth (a velocity kink, the first
tick of a motion that starts accelerating from the static state)."""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .tick import motion_ok, rigid_points


@njit(cache=True)
def hermite_jump(h, x0, v0, x1, v1, a_prev):
    """The largest |a(t0+) - a_prev| over the points of one tick of length ``h`` from (x0, v0)
    to (x1, v1) (K, 3); and the points' acceleration at the tick's end (K, 3), the next
    tick's ``a_prev``. a(0) = (6 (x1 - x0) - h (4 v0 + 2 v1)) / h^2, a(1) = (-6 (x1 - x0) +
    h (2 v0 + 4 v1)) / h^2: the curve's, :meth:`~mooring_ros.core.kinematics.Hermite`."""
    end = np.empty_like(x0)
    jump = 0.0
    for j in range(x0.shape[0]):
        s = 0.0
        for c in range(3):
            d = x1[j, c] - x0[j, c]
            a0 = (6.0 * d - h * (4.0 * v0[j, c] + 2.0 * v1[j, c])) / (h * h)
            end[j, c] = (-6.0 * d + h * (2.0 * v0[j, c] + 4.0 * v1[j, c])) / (h * h)
            s += (a0 - a_prev[j, c]) ** 2
        s = math.sqrt(s)
        if s > jump:
            jump = s
    return jump, end


@njit(cache=True)
def body_knot_jumps(times, pos, quat, lin, ang, local, t_prev, x_prev, v_prev, a_prev, jumps):
    """The knot jumps (:func:`hermite_jump`) of the ticks to ``times`` (after ``t_prev``) of a
    body at ``pos[i]``, ``quat[i]`` moving with ``lin[i]``, ``ang[i]`` carrying the points
    ``local`` (its frame), from the points' state (x_prev, v_prev, a_prev) at ``t_prev``, into
    ``jumps[i]`` (m/s^2); rows whose motion is not well formed get 0 (the tick refuses them).
    Returns the points' (x, v, a) at the last row."""
    x, v, arm = np.empty_like(local), np.empty_like(local), np.empty_like(local)
    xp, vp, ap = x_prev.copy(), v_prev.copy(), a_prev.copy()
    tp = t_prev
    for i in range(times.shape[0]):
        if not motion_ok(pos[i], quat[i], lin[i], ang[i]):
            jumps[i] = 0.0
            continue
        rigid_points(pos[i], quat[i], lin[i], ang[i], local, x, v, arm)
        jumps[i], ap = hermite_jump(times[i] - tp, xp, vp, x, v, ap)
        xp[:, :] = x
        vp[:, :] = v
        tp = times[i]
    return xp, vp, ap
