"""The time schemes, compiled: each is the substep loop of one integrator with the prescribed
nodes on their cubic Hermite path and the fluid kinematics interpolated in time, on the lines'
arrays (:mod:`.data`); the forces are :mod:`.forces`'. Written once here; the integrator
classes of :mod:`mooring_ros.core.integrators` hold their constants and history."""
from __future__ import annotations

import numpy as np
from numba import njit

from .forces import _accel, _accel_any, commit_friction, fluid_at


@njit(cache=True)
def _boundary(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos):
    """Moving prescribed nodes (``fair``: body and coupled points) on the cubic Hermite path at
    time tau (as system.Hermite); fixed nodes (``anch``) at ``anchor_pos``."""
    s = (tau - t0) / H
    for j in range(fair.shape[0]):
        n = fair[j]
        for c in range(3):
            r[n, c] = c0[j, c] + s * (c1[j, c] + s * (c2[j, c] + s * c3[j, c]))
            v[n, c] = (c1[j, c] + s * (2.0 * c2[j, c] + 3.0 * s * c3[j, c])) / H
    for j in range(anch.shape[0]):
        m = anch[j]
        for c in range(3):
            r[m, c] = anchor_pos[j, c]
            v[m, c] = 0.0


@njit(cache=True)
def advance_central_difference(n, h, t, r, v, a, have_a, c0, c1, c2, c3, t0, H, fair, anch,
                               anchor_pos, data, fluid, coef, kt0, kH, lines):
    """n steps of integrators.CentralDifference with the fairleads on the Hermite path.

    Same arithmetic as the Python scheme driven by MooringSystem.step; returns the last
    acceleration (the scheme's history). With ``fluid`` the fluid kinematics at the nodes are
    interpolated in time (:func:`fluid_at`, window ``coef`` over [kt0, kt0 + kH]) before every
    force evaluation. With ``lines`` (node_ptr, seg_ptr), not None, the forces are evaluated
    with the lines in parallel threads (:func:`_accel_lines`).
    """
    Uf, Af, eta_f, friction = data.Uf, data.Af, data.eta_f, data.friction
    p0, th, fmax_t, fmax_n = data.p0, data.th, data.fmax_t, data.fmax_n
    on, Lf, Kf = data.on, data.Lf, data.Kf
    vh = np.empty_like(v)
    vp = np.empty_like(v)
    r1 = np.empty_like(r)
    if not have_a:
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        if fluid:
            fluid_at(t, coef, kt0, kH, Uf, Af, eta_f)
        _accel_any(r, v, data, a, lines)
    for _ in range(n):
        for i in range(r.shape[0]):
            for c in range(3):
                vh[i, c] = v[i, c] + 0.5 * h * a[i, c]
                r1[i, c] = r[i, c] + h * vh[i, c]
                vp[i, c] = vh[i, c] + 0.5 * h * a[i, c]
        t += h
        _boundary(r1, vp, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        if fluid:
            fluid_at(t, coef, kt0, kH, Uf, Af, eta_f)
        _accel_any(r1, vp, data, a, lines)
        for i in range(r.shape[0]):
            for c in range(3):
                r[i, c] = r1[i, c]
                v[i, c] = vh[i, c] + 0.5 * h * a[i, c]
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        if friction:
            commit_friction(r, p0, th, fmax_t, fmax_n, on, Kf, Lf)
    return a


@njit(cache=True)
def _fluid(fluid, tau, coef, kt0, kH, data):
    """The fluid kinematics at the nodes at time tau (:func:`fluid_at`), when there are any."""
    if fluid:
        fluid_at(tau, coef, kt0, kH, data.Uf, data.Af, data.eta_f)


@njit(cache=True)
def _stage(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef, kt0, kH,
           acc):
    """One evaluation of a compiled scheme at time tau: the prescribed nodes on their path, the
    fluid kinematics at tau, then the accelerations ``acc`` of the state (r, v)."""
    _boundary(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
    _fluid(fluid, tau, coef, kt0, kH, data)
    _accel(r, v, data, acc)


@njit(cache=True)
def _commit_at(r, v, data, scratch):
    """Friction commit at the accepted state (r, v) itself (forces evaluated there)."""
    if data.friction:
        _accel(r, v, data, scratch)
        commit_friction(r, data.p0, data.th, data.fmax_t, data.fmax_n, data.on, data.Kf, data.Lf)


@njit(cache=True)
def _rk4_step(r, v, t, h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef, kt0,
              kH, W):
    """One step of integrators.RK4 from (r, v) at t, in place (the prescribed nodes are put on
    their path by the caller after it). ``W`` (10, N, 3) is scratch: the stages' accelerations
    a1..a4 in W[0..3], their states in W[4..9]; W[0] keeps a1 = a(t, r, v)."""
    N = r.shape[0]
    hh = 0.5 * h
    a1, a2, a3, a4 = W[0], W[1], W[2], W[3]
    r2, v2, r3, v3, r4, v4 = W[4], W[5], W[6], W[7], W[8], W[9]
    _stage(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef, kt0, kH,
           a1)
    for i in range(N):
        for c in range(3):
            r2[i, c] = r[i, c] + hh * v[i, c]
            v2[i, c] = v[i, c] + hh * a1[i, c]
    _stage(r2, v2, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef,
           kt0, kH, a2)
    for i in range(N):
        for c in range(3):
            r3[i, c] = r[i, c] + hh * v2[i, c]
            v3[i, c] = v[i, c] + hh * a2[i, c]
    _stage(r3, v3, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef,
           kt0, kH, a3)
    for i in range(N):
        for c in range(3):
            r4[i, c] = r[i, c] + h * v3[i, c]
            v4[i, c] = v[i, c] + h * a3[i, c]
    _stage(r4, v4, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef,
           kt0, kH, a4)
    for i in range(N):
        for c in range(3):
            r[i, c] += (h / 6.0) * (v[i, c] + 2.0 * v2[i, c] + 2.0 * v3[i, c] + v4[i, c])
            v[i, c] += (h / 6.0) * (a1[i, c] + 2.0 * a2[i, c] + 2.0 * a3[i, c] + a4[i, c])


@njit(cache=True)
def advance_rk4(n, h, t, r, v, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef,
                kt0, kH):
    """n steps of integrators.RK4 (classic Runge-Kutta on (X, X')) with the fairleads on the
    Hermite path, compiled; the same arithmetic as the Python scheme driven by MooringSystem.
    With ``fluid`` the fluid kinematics are interpolated at every stage's time (:func:`_fluid`)."""
    W = np.empty((10,) + r.shape)
    for _ in range(n):
        _rk4_step(r, v, t, h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef,
                  kt0, kH, W)
        t += h
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        _fluid(fluid, t, coef, kt0, kH, data)
        _commit_at(r, v, data, W[0])


@njit(cache=True)
def advance_rkn(n, h, t, r, v, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef,
                kt0, kH):
    """n steps of integrators.RungeKuttaNystrom (for X'' = f(t, X, X')) with the fairleads on
    the Hermite path, compiled; the same arithmetic as the Python scheme."""
    N = r.shape[0]
    hh = 0.5 * h
    k1 = np.empty_like(r)
    k2 = np.empty_like(r)
    k3 = np.empty_like(r)
    k4 = np.empty_like(r)
    rm = np.empty_like(r)
    rb = np.empty_like(r)
    vb = np.empty_like(r)
    for _ in range(n):
        _stage(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data,
               fluid, coef, kt0, kH, k1)
        for i in range(N):
            for c in range(3):
                rm[i, c] = r[i, c] + hh * v[i, c] + (h * h / 8.0) * k1[i, c]
                rb[i, c] = rm[i, c]
                vb[i, c] = v[i, c] + hh * k1[i, c]
        _stage(rb, vb, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data,
               fluid, coef, kt0, kH, k2)
        for i in range(N):
            for c in range(3):
                vb[i, c] = v[i, c] + hh * k2[i, c]
        _stage(rm, vb, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data,
               fluid, coef, kt0, kH, k3)
        for i in range(N):
            for c in range(3):
                rb[i, c] = r[i, c] + h * v[i, c] + (h * h / 2.0) * k3[i, c]
                vb[i, c] = v[i, c] + h * k3[i, c]
        _stage(rb, vb, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data,
               fluid, coef, kt0, kH, k4)
        for i in range(N):
            for c in range(3):
                r[i, c] = r[i, c] + h * v[i, c] + (h * h / 6.0) * (k1[i, c] + k2[i, c] + k3[i, c])
                v[i, c] += (h / 6.0) * (k1[i, c] + 2.0 * k2[i, c] + 2.0 * k3[i, c] + k4[i, c])
        t += h
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        _fluid(fluid, t, coef, kt0, kH, data)
        _commit_at(r, v, data, k1)


@njit(cache=True)
def _boundary_copy(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, rc, vc, data, fluid,
                   coef, kt0, kH, acc):
    """An evaluation on copies (rc, vc) of (r, v), as the Python schemes' ``accel(t, r.copy(),
    v.copy())``: the state itself is left as it is."""
    for i in range(r.shape[0]):
        for c in range(3):
            rc[i, c] = r[i, c]
            vc[i, c] = v[i, c]
    _stage(rc, vc, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef, kt0,
           kH, acc)


@njit(cache=True)
def advance_abm(n, h, t, r, v, hv, ha, count, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos,
                data, fluid, coef, kt0, kH):
    """n steps of integrators.AdamsBashforthMoulton (PECE, started with RK4) with the fairleads
    on the Hermite path, compiled; the same arithmetic as the Python scheme.

    The history is ``hv``/``ha`` (4, N, 3): the velocities and accelerations of the last
    ``count`` accepted states, newest first (the caller restarts it, count 0, when the step size
    changes). Returns the new count. After every step the friction state is committed from the
    evaluation at the accepted state, as the Python scheme (it ends on the accepted state).
    """
    N = r.shape[0]
    rc = np.empty_like(r)
    vc = np.empty_like(r)
    W = np.empty((10,) + r.shape)         # _rk4_step's scratch; the PECE step uses 4 of it
    a1, a2, r2, v2 = W[0], W[1], W[4], W[5]
    b0, b1, b2, b3 = 55.0 / 24.0, -59.0 / 24.0, 37.0 / 24.0, -9.0 / 24.0
    m0, m1, m2, m3 = 9.0 / 24.0, 19.0 / 24.0, -5.0 / 24.0, 1.0 / 24.0
    for _ in range(n):
        if count == 0:
            _boundary_copy(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, rc, vc, data,
                           fluid, coef, kt0, kH, a1)
            for i in range(N):
                for c in range(3):
                    hv[0, i, c] = v[i, c]
                    ha[0, i, c] = a1[i, c]
            count = 1
        if count < 4:          # RK4 (integrators.RK4) to start the history
            _rk4_step(r, v, t, h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid,
                      coef, kt0, kH, W)
        else:
            # predictor (Adams-Bashforth), evaluation, corrector (Adams-Moulton)
            for i in range(N):
                for c in range(3):
                    r2[i, c] = r[i, c] + h * (b0 * hv[0, i, c] + b1 * hv[1, i, c]
                                              + b2 * hv[2, i, c] + b3 * hv[3, i, c])
                    v2[i, c] = v[i, c] + h * (b0 * ha[0, i, c] + b1 * ha[1, i, c]
                                              + b2 * ha[2, i, c] + b3 * ha[3, i, c])
            _stage(r2, v2, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data,
                   fluid, coef, kt0, kH, a2)
            for i in range(N):
                for c in range(3):
                    r[i, c] = r[i, c] + h * (m0 * v2[i, c] + m1 * hv[0, i, c]
                                             + m2 * hv[1, i, c] + m3 * hv[2, i, c])
                    v[i, c] = v[i, c] + h * (m0 * a2[i, c] + m1 * ha[0, i, c]
                                             + m2 * ha[1, i, c] + m3 * ha[2, i, c])
        # the history's newest entry: the accepted state's velocity and acceleration
        _boundary_copy(r, v, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, rc, vc, data,
                       fluid, coef, kt0, kH, a1)
        for k in range(3, 0, -1):
            for i in range(N):
                for c in range(3):
                    hv[k, i, c] = hv[k - 1, i, c]
                    ha[k, i, c] = ha[k - 1, i, c]
        for i in range(N):
            for c in range(3):
                hv[0, i, c] = v[i, c]
                ha[0, i, c] = a1[i, c]
        count = min(count + 1, 4)
        t += h
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        _fluid(fluid, t, coef, kt0, kH, data)
        if data.friction:
            commit_friction(r, data.p0, data.th, data.fmax_t, data.fmax_n, data.on, data.Kf,
                            data.Lf)
    return count
