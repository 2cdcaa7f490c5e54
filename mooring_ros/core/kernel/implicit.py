"""The implicit scheme, compiled: generalised-alpha (Chung and Hulbert 1993) for
M X'' = F(t, X, X') (thesis eq. 4.87), linearly implicit (one Newton iteration per step).

The stiff terms are implicit through their analytic Jacobian, node to node: the axial spring
(material EA / l0 along the tangent, geometric T / l across it; eqs. 4.4-4.5; a table's slope by
a central difference), the segments' Rayleigh damping (eq. 4.6), the seabed spring and damper
(eqs. 4.80-4.82), the stick springs of friction (eqs. 4.83-4.84) and the Morison drag's velocity
Jacobian (eqs. 4.9-4.10). Added mass (eq. 4.11), the fluid inertia and bending are explicit: the
mass blocks are those of the state the step is linearised at and bending has no Jacobian. The
system (1 - alpha_m) M + (1 - alpha_f) (beta h^2 K + gamma h C) is symmetric block
tridiagonal with 3x3 blocks along the nodes (lines do not couple: the lines' nodes are
contiguous and no segment joins two lines), solved by :func:`.banded.block_tridiagonal_solve`
in O(N). Compiled with numpy's error model: a step that breaks down (a singular block, a
zero-length segment) leaves a non-finite state, which the stepper rolls back and reports, as
for the explicit schemes. Free points and rigid objects are not part of it (the integrator
refuses them, :mod:`mooring_ros.core.integrators`).

One step, with the constant-acceleration predictor and one linearised correction Delta a:

- X* = X_n + h V_n + h^2/2 A_n, V* = V_n + h A_n (the prescribed nodes on their path at t + h);
- the state at the alpha point, X_a = (1 - alpha_f) X* + alpha_f X_n (and V_a), where the
  forces, the mass blocks and the Jacobian are evaluated (the fluid at t + (1 - alpha_f) h);
- [(1 - alpha_m) M + (1 - alpha_f)(beta h^2 K + gamma h C)] Delta a = M (a(X_a, V_a) - A_n);
- X_{n+1} = X* + beta h^2 Delta a, V_{n+1} = V* + gamma h Delta a, A_{n+1} = A_n + Delta a;
- repeated from the corrected state (Newton) only where the correction turned a segment taut
  or slack (:func:`_switched`). A node that the correction moves onto or off the seabed is not
  iterated: the bed spring's kink is left to the step control (step doubling sees it), which
  on OC4 kept the default's peaks within 0.03 % of converged central difference for 30 % fewer
  force evaluations (an iteration at 43 % of the steps at its 26 ms step).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .banded import block_tridiagonal_solve
from .schemes import _boundary, _commit_at, _fluid, _stage
from .forces import _accel, segment_tangent
from .tables import axial_force

#: the most force evaluations of a step's Newton iteration (see advance_generalized_alpha)
ITERATIONS = 4


@njit(cache=True, error_model="numpy")
def _table_slopes(k, eps, eps_dot, tab, ptr, st, EA, cEA, comp):
    """dT/d(eps) and dT/d(eps_dot) of segment k from its table (:mod:`.tables`), by central
    differences."""
    de = 1e-7
    dv = 1e-6
    f = axial_force
    ke = (f(tab, ptr, st, k, eps + de, eps_dot, EA[k], cEA[k], comp[k])
          - f(tab, ptr, st, k, eps - de, eps_dot, EA[k], cEA[k], comp[k])) / (2.0 * de)
    kv = (f(tab, ptr, st, k, eps, eps_dot + dv, EA[k], cEA[k], comp[k])
          - f(tab, ptr, st, k, eps, eps_dot - dv, EA[k], cEA[k], comp[k])) / (2.0 * dv)
    return max(ke, 0.0), max(kv, 0.0)


@njit(cache=True, error_model="numpy", inline="always")
def _put(M, n, xx, yy, zz, xy, xz, yz, add):
    """Block n of M set to (or, with ``add``, increased by) the symmetric 3x3 of these entries
    (indexed in place: a block's view costs more than its arithmetic in numba)."""
    if not add:
        M[n, 0, 0], M[n, 1, 1], M[n, 2, 2] = 0.0, 0.0, 0.0
        M[n, 0, 1], M[n, 1, 0], M[n, 0, 2], M[n, 2, 0], M[n, 1, 2], M[n, 2, 1] = (0.0,) * 6
    M[n, 0, 0] += xx
    M[n, 1, 1] += yy
    M[n, 2, 2] += zz
    M[n, 0, 1] += xy
    M[n, 1, 0] += xy
    M[n, 0, 2] += xz
    M[n, 2, 0] += xz
    M[n, 1, 2] += yz
    M[n, 2, 1] += yz


@njit(cache=True, error_model="numpy")
def _assemble(r, v, acc, a, data, ck, cc, mfac, A, B, y):
    """The step's system (see the module's doc) at the state (r, v) the forces ``acc`` were
    evaluated at: ``A`` the diagonal blocks, ``B`` the couplings (n, n + 1), ``y`` the right-hand
    side M (acc - a), ``a`` the iterate's (1 - alpha_m) A_{n+1} + alpha_m A_n; ``ck`` =
    (1 - alpha_f) beta h^2, ``cc`` = (1 - alpha_f) gamma h, ``mfac`` = 1 - alpha_m.

    The blocks are symmetric: each is written from its six distinct entries (a segment's
    c1 t t^T + c0 I, c1 = ck (EA / l0 - T / l) + cc cEA / l0, c0 = ck T / l)."""
    N = r.shape[0]
    mass, am, q, free = data.mass, data.am, data.q, data.free
    for n in range(N):
        mt = mass[n] + am[n]
        qx, qy, qz = q[n, 0], q[n, 1], q[n, 2]
        c = am[n]
        axx = mfac * (mt - c * qx * qx)
        ayy = mfac * (mt - c * qy * qy)
        azz = mfac * (mt - c * qz * qz)
        axy = -mfac * (c * qx * qy)
        axz = -mfac * (c * qx * qz)
        ayz = -mfac * (c * qy * qz)
        _put(A, n, axx, ayy, azz, axy, axz, ayz, False)
        for i in range(3):
            for j in range(3):
                B[n, i, j] = 0.0
        dx, dy, dz = acc[n, 0] - a[n, 0], acc[n, 1] - a[n, 1], acc[n, 2] - a[n, 2]
        qd = qx * dx + qy * dy + qz * dz
        y[n, 0] = mt * dx - c * qx * qd
        y[n, 1] = mt * dy - c * qy * qd
        y[n, 2] = mt * dz - c * qz * qd
    a_idx, l0, T = data.a_idx, data.l0, data.T
    EA, cEA, comp = data.EA, data.cEA, data.comp
    tab, ptr, st = data.tab, data.tab_ptr, data.seg_tab
    tables = st.shape[0] > 0
    t = np.empty(3)
    for k in range(a_idx.shape[0]):
        i = a_idx[k]
        j = i + 1
        ln = segment_tangent(r, i, j, t)
        tx, ty, tz = t[0], t[1], t[2]
        eps = ln / l0[k] - 1.0
        eps_dot = (tx * (v[j, 0] - v[i, 0]) + ty * (v[j, 1] - v[i, 1])
                   + tz * (v[j, 2] - v[i, 2])) / l0[k]
        if tables:
            ke, kv = _table_slopes(k, eps, eps_dot, tab, ptr, st, EA, cEA, comp)
        else:                                   # EA and cEA where the segment carries strain
            ke, kv = (EA[k] if (comp[k] or eps > 0.0) else 0.0), cEA[k]
        geo = max(T[k], 0.0) / ln               # geometric stiffness across the tangent
        c1 = ck * (ke / l0[k] - geo) + cc * (kv / l0[k])
        c0 = ck * geo
        xxy = c1 * tx * ty
        xxz = c1 * tx * tz
        xyz = c1 * ty * tz
        xxx = c1 * tx * tx + c0
        xyy = c1 * ty * ty + c0
        xzz = c1 * tz * tz + c0
        _put(A, i, xxx, xyy, xzz, xxy, xxz, xyz, True)
        _put(A, j, xxx, xyy, xzz, xxy, xxz, xyz, True)
        _put(B, i, -xxx, -xyy, -xzz, -xxy, -xxz, -xyz, False)   # (one segment starts at i)
    _node_terms(r, v, data, ck, cc, A)
    for n in range(N):
        if not free[n]:                         # prescribed: Delta a = 0, decoupled
            for i in range(3):
                y[n, i] = 0.0
                for j in range(3):
                    A[n, i, j] = 1.0 if i == j else 0.0
                    B[n, i, j] = 0.0
                    if n > 0:
                        B[n - 1, i, j] = 0.0


@njit(cache=True, error_model="numpy")
def _node_terms(r, v, data, ck, cc, A):
    """The nodes' own implicit terms: the seabed's spring and damper where it pushes, the stick
    springs where they hold, the drag's velocity Jacobian on the wet nodes."""
    Lf, K, D, f_bed, on, Kf = data.Lf, data.K, data.D, data.f_bed, data.on, data.Kf
    q, Uf, eta_f, dsub, ct_n, cn_n = data.q, data.Uf, data.eta_f, data.dsub, data.ct_n, data.cn_n
    for n in range(r.shape[0]):
        if f_bed[n] > 0.0:
            A[n, 2, 2] += Lf[n] * (ck * K[n] + cc * D[n])
        if on[n]:
            kk = ck * Kf[n] * Lf[n]
            A[n, 0, 0] += kk
            A[n, 1, 1] += kk
        wet = min(max(0.5 - (r[n, 2] - eta_f[n]) / dsub[n], 0.0), 1.0)
        if wet > 0.0:
            # d/dv of ct |ut| ut q + cn |u_n| u_n on u = Uf - v: -2 ct |ut| q q^T
            # - cn (|u_n| P + u_n u_n^T / |u_n|), P = I - q q^T
            qx, qy, qz = q[n, 0], q[n, 1], q[n, 2]
            ux, uy, uz = Uf[n, 0] - v[n, 0], Uf[n, 1] - v[n, 1], Uf[n, 2] - v[n, 2]
            ut = ux * qx + uy * qy + uz * qz
            nv0, nv1, nv2 = ux - ut * qx, uy - ut * qy, uz - ut * qz
            un = math.sqrt(nv0 * nv0 + nv1 * nv1 + nv2 * nv2)
            ctt = cc * wet * 2.0 * ct_n[n] * abs(ut)
            cnn = cc * wet * cn_n[n]
            iu = 1.0 / un if un > 0.0 else 0.0
            nv = (nv0, nv1, nv2)
            qv = (qx, qy, qz)
            for p in range(3):
                for s in range(3):
                    qq = qv[p] * qv[s]
                    A[n, p, s] += (ctt * qq + cnn * (un * ((1.0 if p == s else 0.0) - qq)
                                                     + nv[p] * nv[s] * iu))


@njit(cache=True, error_model="numpy")
def _switched(r0, r1, data):
    """Whether a segment goes from taut to slack or back between the states r0 and r1: the
    step's Jacobian at r0 is not the one at r1 then (a single linearised correction across
    that kink diverged on the UMaine TLP's slack tendons at 4 times the explicit step)."""
    a_idx, l0, comp = data.a_idx, data.l0, data.comp
    for k in range(a_idx.shape[0]):
        if comp[k]:
            continue
        i = a_idx[k]
        j = i + 1
        s0 = 0.0
        s1 = 0.0
        for c in range(3):
            s0 += (r0[j, c] - r0[i, c]) ** 2
            s1 += (r1[j, c] - r1[i, c]) ** 2
        L2 = l0[k] * l0[k]
        if (s0 > L2) != (s1 > L2):
            return True
    return False


@njit(cache=True, error_model="numpy")
def advance_generalized_alpha(n, h, t, r, v, a, have_a, c0, c1, c2, c3, t0, H, fair, anch,
                              anchor_pos, data, fluid, coef, kt0, kH, alpha_m, alpha_f, beta,
                              gamma):
    """n steps of integrators.GeneralizedAlpha (see the module's doc) with the prescribed nodes
    on the Hermite path, in place; ``a`` (N, 3) is the scheme's acceleration history A_n (zero
    on prescribed nodes; ``have_a`` False: evaluated at the start). Returns ``a`` and the
    number of Newton evaluations taken (n without any iteration).

    The correction is iterated (Newton, at most ``ITERATIONS`` evaluations) only while a segment
    turns taut or slack between the state the Jacobian was taken at and the corrected one
    (:func:`_switched`): a single linearised correction across such a kink is not stable at
    large steps. With friction the stick springs are
    committed from the forces at the accepted state (one evaluation more per step)."""
    N = r.shape[0]
    acc = np.empty_like(r)
    rp = np.empty_like(r)
    vp = np.empty_like(r)
    ra = np.empty_like(r)
    va = np.empty_like(r)
    rb = np.empty_like(r)
    da = np.empty_like(r)
    d = np.empty_like(r)
    ae = np.empty_like(r)
    A = np.empty((N, 3, 3))
    B = np.empty((N, 3, 3))
    Dinv = np.empty((N, 3, 3))
    W = np.empty((N, 3, 3))
    y = np.empty_like(r)
    if not have_a:
        _stage(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, data, fluid, coef, kt0,
               kH, a)
    ck = (1.0 - alpha_f) * beta * h * h
    cc = (1.0 - alpha_f) * gamma * h
    bh2, gh = beta * h * h, gamma * h
    evaluations = 0
    for _ in range(n):
        for i in range(N):
            for c in range(3):
                rp[i, c] = r[i, c] + h * v[i, c] + 0.5 * h * h * a[i, c]
                vp[i, c] = v[i, c] + h * a[i, c]
                d[i, c] = 0.0
        _boundary(rp, vp, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        for i in range(N):
            for c in range(3):
                ra[i, c] = (1.0 - alpha_f) * rp[i, c] + alpha_f * r[i, c]
                va[i, c] = (1.0 - alpha_f) * vp[i, c] + alpha_f * v[i, c]
        _fluid(fluid, t + (1.0 - alpha_f) * h, coef, kt0, kH, data)
        for it in range(ITERATIONS):
            _accel(ra, va, data, acc)
            evaluations += 1
            for i in range(N):
                for c in range(3):
                    ae[i, c] = a[i, c] + (1.0 - alpha_m) * d[i, c]
            _assemble(ra, va, acc, ae, data, ck, cc, 1.0 - alpha_m, A, B, y)
            block_tridiagonal_solve(A, B, y, da, Dinv, W)
            for i in range(N):
                for c in range(3):
                    d[i, c] += da[i, c]
                    rb[i, c] = ra[i, c] + (1.0 - alpha_f) * bh2 * da[i, c]
            if it + 1 == ITERATIONS or not _switched(ra, rb, data):
                break
            for i in range(N):
                for c in range(3):
                    ra[i, c] = rb[i, c]
                    va[i, c] += (1.0 - alpha_f) * gh * da[i, c]
        for i in range(N):
            for c in range(3):
                r[i, c] = rp[i, c] + bh2 * d[i, c]
                v[i, c] = vp[i, c] + gh * d[i, c]
                a[i, c] += d[i, c]
        t += h
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        _fluid(fluid, t, coef, kt0, kH, data)
        _commit_at(r, v, data, acc)
    return a, evaluations
