"""Rows of output between the implicit scheme's steps (issue 30 item 2): a step of
generalised-alpha may span several output rows of a block (:mod:`.block`); the rows inside it
are the loads of the state interpolated over the step, from the scheme's own state at its ends
(positions, velocities and the acceleration variable): a cubic Hermite of the positions on the
velocities and of the velocities on the accelerations, the moving nodes on the body's points
at the row's pose itself, the fixed nodes where they are."""
from __future__ import annotations

import numpy as np
from numba import njit

from .forces import ends_only
from .tick import assemble_ends, end_loads, hermite_basis, rigid_points


@njit(cache=True)
def interpolated_loads(s, H, r0, v0, a0, r1, v1, a1, pos, quat, lin, ang, data, ends, r, v,
                       fair_t, anch_t, wrench):
    """The loads at the fraction ``s`` of a step of ``H`` from (r0, v0, a0) to (r1, v1, a1)
    with the body at ``pos``, ``quat`` moving with ``lin``, ``ang`` (the row's motion): the
    state interpolated into (r, v) (see the module's doc), the path's acceleration of the
    moving nodes at ``s`` (``ends.C``: the step's Hermite path, as :func:`~.tick.tick_start`
    left it), the end loads (:func:`~.tick.end_loads`, :func:`~.tick.assemble_ends`) into the
    fairlead and anchor tensions ``fair_t``, ``anch_t`` and the first body's ``wrench``. Where
    :func:`~.forces.ends_only`, only the lines' end segments are interpolated and evaluated
    (the loads need no other node); ``r``, ``v`` elsewhere are then scratch."""
    h00, h10, h01, h11 = hermite_basis(s, H)
    quick = ends_only(data)
    if quick:
        for j in range(ends.first_seg.shape[0]):
            for k in (ends.first_seg[j], ends.last_seg[j]):
                for i in (data.a_idx[k], data.a_idx[k] + 1):
                    _hermite_node(i, h00, h10, h01, h11, r0, v0, a0, r1, v1, a1, r, v)
    else:
        for i in range(r.shape[0]):
            _hermite_node(i, h00, h10, h01, h11, r0, v0, a0, r1, v1, a1, r, v)
    K = ends.local.shape[0]
    fl, vel, arm, acc = np.empty((K, 3)), np.empty((K, 3)), np.empty((K, 3)), np.empty((K, 3))
    rigid_points(pos, quat, lin, ang, ends.local, fl, vel, arm)
    C = ends.C
    for j in range(K):
        n = ends.fair[j]
        for c in range(3):
            r[n, c] = fl[j, c]
            v[n, c] = vel[j, c]
            acc[j, c] = (2.0 * C[2][j, c] + 6.0 * s * C[3][j, c]) / (H * H)
    for j in range(ends.anch.shape[0]):
        m = ends.anch[j]
        for c in range(3):
            r[m, c] = ends.anchor_pos[j, c]
            v[m, c] = 0.0
    nl = ends.first.shape[0]
    w = np.empty((ends.n_bodies, 6))
    f_fair, f_anchor = np.empty((nl, 3)), np.empty((nl, 3))
    if quick:
        end_loads(r, v, data, ends.ends, ends.end_row, acc, ends.released, ends.acc, ends.f_end,
                  ends.first_seg, ends.last_seg)
    else:
        end_loads(r, v, data, ends.ends, ends.end_row, acc, ends.released, ends.acc, ends.f_end)
    assemble_ends(ends.f_end, arm, ends.end_row, ends.end_body, ends.rest, ends.w_first, w,
                  f_fair, f_anchor, fair_t, anch_t)
    wrench[:] = w[0]


@njit(cache=True, inline="always")
def _hermite_node(i, h00, h10, h01, h11, r0, v0, a0, r1, v1, a1, r, v):
    """Node i's position and velocity on the step's cubic Hermite."""
    for c in range(3):
        r[i, c] = h00 * r0[i, c] + h10 * v0[i, c] + h01 * r1[i, c] + h11 * v1[i, c]
        v[i, c] = h00 * v0[i, c] + h10 * a0[i, c] + h01 * v1[i, c] + h11 * a1[i, c]
