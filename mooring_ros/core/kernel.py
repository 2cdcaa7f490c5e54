"""Compiled nodal-force kernel of the lumped-mass lines (numba, cached on disk).

This is the one implementation of the line physics documented in :mod:`mooring_ros.core.line`
(thesis eqs. 4.4-4.11, 4.80-4.86): one pass over the segments (axial tension with Rayleigh
damping, normal added mass), one pass over the nodes (tangent, Morison loads on the relative
fluid motion, seabed contact, stick-slip friction, 3x3 mass block solve). The arrays come from
:class:`~mooring_ros.core.line.LineSet`; outputs are written into preallocated arrays.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True)
def _line_forces(n0, n1, k0, k1, sel, r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, buoy,
                 dsub, Uf, Af, eta_f, rhoV, Lf, z_contact, K, D, free, friction, Kf, Cft, Cfn, p0,
                 F, am, q, T, f_bed, th, fmax_t, fmax_n, on, ct_n, cn_n):
    """:func:`nodal_forces` on the nodes n0..n1-1 and the segments k0..k1-1 (whole lines: their
    segments join only their nodes), free points aside."""
    for n in range(n0, n1):
        F[n, 0] = 0.0
        F[n, 1] = 0.0
        F[n, 2] = 0.0
        am[n] = 0.0
        q[n, 0] = 0.0
        q[n, 1] = 0.0
        q[n, 2] = 0.0
        ct_n[n] = 0.0
        cn_n[n] = 0.0
    for k in range(k0, k1):
        i = a_idx[k]
        j = i + 1
        dx = r[j, 0] - r[i, 0]
        dy = r[j, 1] - r[i, 1]
        dz = r[j, 2] - r[i, 2]
        ln = math.sqrt(dx * dx + dy * dy + dz * dz)
        il = 1.0 / ln
        tx, ty, tz = dx * il, dy * il, dz * il
        i0 = 1.0 / l0[k]
        eps = ln * i0 - 1.0                                         # eq. 4.4
        eps_dot = (tx * (v[j, 0] - v[i, 0]) + ty * (v[j, 1] - v[i, 1])
                   + tz * (v[j, 2] - v[i, 2])) * i0
        Tk = EA[k] * eps if (comp[k] or eps > 0.0) else 0.0         # eq. 4.5
        Tt = Tk + cEA[k] * eps_dot                                  # eq. 4.6
        T[k] = Tt
        fx, fy, fz = Tt * tx, Tt * ty, Tt * tz
        F[i, 0] += fx
        F[i, 1] += fy
        F[i, 2] += fz
        F[j, 0] -= fx
        F[j, 1] -= fy
        F[j, 2] -= fz
        # drag per unit relative velocity, half of the stretched segment l = (1+eps) l0 per node
        hl = 0.5 * ln
        c2, c3, c4 = C2[k] * hl, C3[k] * hl, C4[k] * hl             # eq. 4.11: c4
        ct_n[i] += c2
        ct_n[j] += c2
        cn_n[i] += c3
        cn_n[j] += c3
        q[i, 0] += tx
        q[i, 1] += ty
        q[i, 2] += tz
        q[j, 0] += tx
        q[j, 1] += ty
        q[j, 2] += tz
        am[i] += c4
        am[j] += c4
    for m in range(sel.shape[0]):
        n = sel[m]
        qx, qy, qz = q[n, 0], q[n, 1], q[n, 2]
        qn = math.sqrt(qx * qx + qy * qy + qz * qz)
        if qn > 0.0:
            iq = 1.0 / qn
            qx, qy, qz = qx * iq, qy * iq, qz * iq
            q[n, 0] = qx
            q[n, 1] = qy
            q[n, 2] = qz
        wet = min(max(0.5 - (r[n, 2] - eta_f[n]) / dsub[n], 0.0), 1.0)
        fx, fy, fz = F[n, 0], F[n, 1], F[n, 2] + weight_z[n]
        if wet > 0.0:
            fz += buoy[n] * wet
            a_n = am[n] * wet
            am[n] = a_n
            # Morison drag on the node's relative velocity (eqs. 4.9-4.10)
            ux = Uf[n, 0] - v[n, 0]
            uy = Uf[n, 1] - v[n, 1]
            uz = Uf[n, 2] - v[n, 2]
            ut = ux * qx + uy * qy + uz * qz
            nx, ny, nz = ux - ut * qx, uy - ut * qy, uz - ut * qz
            un = math.sqrt(nx * nx + ny * ny + nz * nz)
            ct = wet * ct_n[n] * abs(ut) * ut
            cn = wet * cn_n[n] * un
            # fluid inertia: Froude-Krylov rho V a plus the normal added mass on a's normal part
            ax, ay, az = Af[n, 0], Af[n, 1], Af[n, 2]
            if ax != 0.0 or ay != 0.0 or az != 0.0:
                at = ax * qx + ay * qy + az * qz
                rv = wet * rhoV[n]
                fx += rv * ax + a_n * (ax - at * qx)
                fy += rv * ay + a_n * (ay - at * qy)
                fz += rv * az + a_n * (az - at * qz)
            fx += ct * qx + cn * nx
            fy += ct * qy + cn * ny
            fz += ct * qz + cn * nz
        else:
            am[n] = 0.0
        f_bed[n] = 0.0
        on[n] = False
        if K[n] > 0.0 and free[n]:
            pen = z_contact[n] - r[n, 2]                            # eqs. 4.80-4.82
            if pen > 0.0:
                fb = Lf[n] * (K[n] * pen - D[n] * v[n, 2])
                if fb > 0.0:
                    f_bed[n] = fb
                    fz += fb
        if friction:
            hx, hy = qx, qy
            hn = math.sqrt(hx * hx + hy * hy)
            if hn < 1e-9:
                hx, hy, hn = 1.0, 0.0, 1.0
            hx /= hn
            hy /= hn
            th[n, 0] = hx
            th[n, 1] = hy
            fmax_t[n] = Cft * f_bed[n]                              # eqs. 4.85-4.86
            fmax_n[n] = Cfn * f_bed[n]
            if f_bed[n] > 0.0 and free[n]:
                on[n] = True
                ddx = r[n, 0] - p0[n, 0]
                ddy = r[n, 1] - p0[n, 1]
                kk = Kf[n] * Lf[n]
                ft = -kk * (ddx * hx + ddy * hy)                    # eqs. 4.83-4.84
                fn = -kk * (-ddx * hy + ddy * hx)
                ft = min(max(ft, -fmax_t[n]), fmax_t[n])
                fn = min(max(fn, -fmax_n[n]), fmax_n[n])
                fx += ft * hx - fn * hy
                fy += ft * hy + fn * hx
        F[n, 0] = fx
        F[n, 1] = fy
        F[n, 2] = fz


@njit(cache=True)
def _point_loads(r, v, Uf, Af, eta_f, g_ptr, g_nodes, g_load, Fg):
    """The free points' own loads (:func:`nodal_forces`)."""
    for g in range(g_ptr.shape[0] - 1):
        Fg[g, 0] = 0.0
        Fg[g, 1] = 0.0
        Fg[g, 2] = 0.0
        if g_ptr[g + 1] == g_ptr[g]:
            continue
        n = g_nodes[g_ptr[g]]
        dz = r[n, 2] - eta_f[n]
        sub = 0.5 - dz / g_load[g, 2] if g_load[g, 2] > 0.0 else (1.0 if dz < 0.0 else 0.0)
        wet = min(max(sub, 0.0), 1.0)
        Fg[g, 2] = g_load[g, 0] + g_load[g, 1] * wet
        ux = Uf[n, 0] - v[n, 0]
        uy = Uf[n, 1] - v[n, 1]
        uz = Uf[n, 2] - v[n, 2]
        c = wet * g_load[g, 3] * math.sqrt(ux * ux + uy * uy + uz * uz)
        fi = wet * g_load[g, 4]
        Fg[g, 0] += c * ux + fi * Af[n, 0]
        Fg[g, 1] += c * uy + fi * Af[n, 1]
        Fg[g, 2] += c * uz + fi * Af[n, 2]


@njit(cache=True, fastmath=False)
def nodal_forces(r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, buoy, dsub, Uf, Af,
                 eta_f, rhoV, Lf, z_contact, K, D, free, friction, Kf, Cft, Cfn, p0, g_ptr,
                 g_nodes, g_load, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, Fg, ct_n, cn_n, sel):
    """Forces on every node (F), added-mass coefficient (am), tangent (q), segment force (T).

    Only the nodes ``sel`` get their own loads (the others keep only their segments' forces):
    every node (LineSet's ``_every``), or the line ends and free points for the end loads of an
    output.

    Also fills the seabed force (f_bed) and, with friction, the horizontal tangent (th) and the
    saturation forces of the stick springs (fmax_t, fmax_n, on) for the step's commit.

    The fluid at node n (set by the system from its :class:`~mooring_ros.core.waves.Sea`):
    velocity ``Uf[n]`` (current + waves), local acceleration ``Af[n]`` and the free-surface
    elevation ``eta_f[n]`` above the node (in still water: the current, zero and zero).

    ``weight_z`` is the weight in air (N, negative) and ``buoy`` = rho_w g V the buoyancy of a
    node when submerged. The node's wet fraction w fades linearly from 1 to 0 over the node's
    size ``dsub`` about the instantaneous free surface eta_f (the still water level z = 0 in
    still water), so nodes above the water carry their weight in air; the buoyancy, the drag,
    the fluid inertia and the added mass are all scaled by w (a dry node has none of them, as
    MoorDyn's submerged fraction). Free points (groups of line-end nodes
    ``g_nodes[g_ptr[g]:g_ptr[g + 1]]`` that move together) have their own loads in ``Fg``
    (kept apart from the line-end nodes so that each line's end force is its own): weight in
    air ``g_load[g, 0]``, buoyancy ``g_load[g, 1]`` fading over the point's size
    ``g_load[g, 2]`` about the free surface, an isotropic drag ``g_load[g, 3] |u| u`` on the
    relative fluid velocity u = Uf - v of the group's first node, and the fluid inertia
    ``g_load[g, 4] Af`` (rho V (1 + Ca): Froude-Krylov plus added mass) on that node's fluid
    acceleration, both times the point's wet fraction. Seabed stiffness, damping and stick
    stiffness are per node (``K``, ``D``, ``Kf``: per unit length). ``ct_n`` and ``cn_n`` are
    scratch arrays (N,): the drag coefficients lumped to the nodes.

    Morison drag (eqs. 4.9-4.10) acts at the nodes, on each node's own relative velocity and
    its tangent q, over half of each adjacent stretched segment. Evaluated at the segment
    midpoints instead (on the mean velocity of the two nodes), it would leave the node-to-node
    zigzag mode (neighbours moving in opposite directions) without any drag; in a slack chain
    nothing else restrains that mode, and at the default step it kept the ECN chain snapping.

    A wet node gets the drag on its relative velocity Uf - v (eqs. 4.9-4.10 with the fluid
    velocity) and the fluid inertia rho V Af + a_n (Af - (Af.q) q): Froude-Krylov on the node's
    displaced volume V (``rhoV[n]`` = rho_w V) plus the normal added mass a_n of eq. 4.11 on
    the normal fluid acceleration (as MoorDyn with a zero tangential added-mass coefficient).
    """
    _line_forces(0, r.shape[0], 0, a_idx.shape[0], sel, r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp,
                 weight_z, buoy, dsub, Uf, Af, eta_f, rhoV, Lf, z_contact, K, D, free, friction,
                 Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, ct_n, cn_n)
    _point_loads(r, v, Uf, Af, eta_f, g_ptr, g_nodes, g_load, Fg)


@njit(cache=True)
def _solve_nodes(n0, n1, sel, F, am, q, mass, free, grp, acc):
    """:func:`solve_mass` on the nodes n0..n1-1 (or ``sel``) that are not in a free point."""
    for m in range(sel.shape[0]):
        n = sel[m]
        if not free[n] or grp[n] >= 0:
            acc[n, 0] = 0.0
            acc[n, 1] = 0.0
            acc[n, 2] = 0.0
            continue
        qf = q[n, 0] * F[n, 0] + q[n, 1] * F[n, 1] + q[n, 2] * F[n, 2]
        inv_t = 1.0 / (mass[n] + am[n])
        inv_a = 1.0 / mass[n]
        for c in range(3):
            along = q[n, c] * qf
            acc[n, c] = (F[n, c] - along) * inv_t + along * inv_a


@njit(cache=True)
def _solve_points(F, am, q, mass, g_ptr, g_nodes, g_mass, Fg, acc):
    """:func:`solve_mass` of the free points: one 3x3 solve per point."""
    M = np.empty((3, 3))
    f = np.empty(3)
    for g in range(g_ptr.shape[0] - 1):
        if g_ptr[g + 1] == g_ptr[g]:
            continue
        for i in range(3):
            f[i] = Fg[g, i]
            for j in range(3):
                M[i, j] = g_mass[g] if i == j else 0.0
        for k in range(g_ptr[g], g_ptr[g + 1]):
            n = g_nodes[k]
            for i in range(3):
                f[i] += F[n, i]
                for j in range(3):
                    e = mass[n] + am[n] if i == j else 0.0
                    M[i, j] += e - am[n] * q[n, i] * q[n, j]
        a = np.linalg.solve(M, f)
        for k in range(g_ptr[g], g_ptr[g + 1]):
            n = g_nodes[k]
            for i in range(3):
                acc[n, i] = a[i]


@njit(cache=True)
def solve_mass(F, am, q, mass, free, grp, g_ptr, g_nodes, g_mass, Fg, acc, sel):
    """acc = M_i^-1 F_i for the blocks m I + a (I - q q^T); zero on prescribed nodes (with
    ``sel`` (every node, or some): on those nodes and the free points only).

    The nodes of a free point (``grp[n] >= 0``) share one acceleration: the sum of their forces
    through the sum of their mass blocks plus the point's own isotropic mass ``g_mass`` (its
    mass and added mass Ca rho V) under the point's own loads ``Fg`` too, a 3x3 solve per point.
    """
    _solve_nodes(0, F.shape[0], sel, F, am, q, mass, free, grp, acc)
    _solve_points(F, am, q, mass, g_ptr, g_nodes, g_mass, Fg, acc)


@njit(cache=True)
def commit_friction(r, p0, th, fmax_t, fmax_n, on, Kf, Lf):
    """Slide saturated stick springs; reset the origins of nodes off the seabed."""
    for n in range(r.shape[0]):
        if not on[n]:
            p0[n, 0] = r[n, 0]
            p0[n, 1] = r[n, 1]
            continue
        hx, hy = th[n, 0], th[n, 1]
        ddx = r[n, 0] - p0[n, 0]
        ddy = r[n, 1] - p0[n, 1]
        kk = Kf[n] * Lf[n]
        dt_ = min(max(ddx * hx + ddy * hy, -fmax_t[n] / kk), fmax_t[n] / kk)
        dn_ = min(max(-ddx * hy + ddy * hx, -fmax_n[n] / kk), fmax_n[n] / kk)
        p0[n, 0] = r[n, 0] - dt_ * hx + dn_ * hy
        p0[n, 1] = r[n, 1] - dt_ * hy - dn_ * hx


def empty_like_nodes(n_nodes: int, n_seg: int):
    """Work arrays of :func:`nodal_forces`: F, am, q, T, f_bed, th, fmax_t, fmax_n, on."""
    return (np.zeros((n_nodes, 3)), np.zeros(n_nodes), np.zeros((n_nodes, 3)), np.zeros(n_seg),
            np.zeros(n_nodes), np.zeros((n_nodes, 2)), np.zeros(n_nodes), np.zeros(n_nodes),
            np.zeros(n_nodes, dtype=np.bool_))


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
def fluid_at(tau, coef, t0, H, Uf, Af, eta_f):
    """Fluid velocity, acceleration and elevation at the nodes at time tau from the window's
    cubic Hermite coefficients (waves.NodeKinematics: coef (4, N, 7), window [t0, t0 + H])."""
    s = min(max((tau - t0) / H, 0.0), 1.0)
    for n in range(coef.shape[1]):
        for c in range(7):
            x = coef[0, n, c] + s * (coef[1, n, c] + s * (coef[2, n, c] + s * coef[3, n, c]))
            if c < 3:
                Uf[n, c] = x
            elif c < 6:
                Af[n, c - 3] = x
            else:
                eta_f[n] = x


@njit(cache=True)
def _accel(r, v, P, G, acc):
    _accel_sel(r, v, P, G, acc, P[32])


@njit(cache=True)
def _accel_sel(r, v, P, G, acc, sel):
    """Accelerations of the nodes (:func:`nodal_forces`, :func:`solve_mass`; ``sel`` as
    theirs) from the arrays of line.LineSet.kernel_args (P) and group_args (G)."""
    (a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, Uf, Lf, z_contact, K, D, free, friction,
     Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, mass, ct_n, cn_n, _) = P
    (buoy, dsub, grp, g_ptr, g_nodes, g_load, g_mass, Fg, Af, eta_f, rhoV) = G
    nodal_forces(r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, buoy, dsub, Uf, Af,
                 eta_f, rhoV, Lf, z_contact, K, D, free, friction, Kf, Cft, Cfn, p0, g_ptr,
                 g_nodes, g_load, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, Fg, ct_n, cn_n,
                 sel)
    solve_mass(F, am, q, mass, free, grp, g_ptr, g_nodes, g_mass, Fg, acc, sel)


@njit(cache=True, parallel=True)
def _accel_lines(r, v, P, G, acc, node_ptr, seg_ptr):
    """:func:`_accel` with the lines in parallel threads (numba prange over lines: a line's
    segments join only its own nodes, so the lines' force passes are independent); the free
    points after them. The same arithmetic as :func:`_accel`, node by node."""
    (a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, Uf, Lf, z_contact, K, D, free, friction,
     Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, mass, ct_n, cn_n, every) = P
    (buoy, dsub, grp, g_ptr, g_nodes, g_load, g_mass, Fg, Af, eta_f, rhoV) = G
    for j in prange(node_ptr.shape[0] - 1):
        n0, n1 = node_ptr[j], node_ptr[j + 1]
        _line_forces(n0, n1, seg_ptr[j], seg_ptr[j + 1], every[n0:n1], r, v, a_idx, l0, EA, cEA,
                     C2, C3, C4, comp, weight_z, buoy, dsub, Uf, Af, eta_f, rhoV, Lf, z_contact,
                     K, D, free, friction, Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t,
                     fmax_n, on, ct_n, cn_n)
    _point_loads(r, v, Uf, Af, eta_f, g_ptr, g_nodes, g_load, Fg)
    for j in prange(node_ptr.shape[0] - 1):
        n0, n1 = node_ptr[j], node_ptr[j + 1]
        _solve_nodes(n0, n1, every[n0:n1], F, am, q, mass, free, grp, acc)
    _solve_points(F, am, q, mass, g_ptr, g_nodes, g_mass, Fg, acc)


@njit(cache=True)
def _accel_any(r, v, P, G, acc, lines):
    """:func:`_accel` (``lines`` None), or with ``lines`` = (node_ptr, seg_ptr)
    :func:`_accel_lines` (the lines in parallel). A None ``lines`` prunes the parallel branch
    at compile time: a one-thread system never compiles or loads the parallel kernel."""
    if lines is None:
        _accel(r, v, P, G, acc)
    else:
        _accel_lines(r, v, P, G, acc, lines[0], lines[1])


@njit(cache=True)
def advance_central_difference(n, h, t, r, v, a, have_a, c0, c1, c2, c3, t0, H, fair, anch,
                               anchor_pos, P, G, fluid, coef, kt0, kH, lines):
    """n steps of integrators.CentralDifference with the fairleads on the Hermite path.

    Same arithmetic as the Python scheme driven by MooringSystem.step; returns the last
    acceleration (the scheme's history). With ``fluid`` the fluid kinematics at the nodes are
    interpolated in time (:func:`fluid_at`, window ``coef`` over [kt0, kt0 + kH]) before every
    force evaluation. With ``lines`` (node_ptr, seg_ptr), not None, the forces are evaluated
    with the lines in parallel threads (:func:`_accel_lines`).
    """
    Uf, Af, eta_f = P[9], G[8], G[9]
    friction = P[15]
    p0, th, fmax_t, fmax_n, on, Lf, Kf = P[19], P[25], P[26], P[27], P[28], P[10], P[16]
    vh = np.empty_like(v)
    vp = np.empty_like(v)
    r1 = np.empty_like(r)
    if not have_a:
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        if fluid:
            fluid_at(t, coef, kt0, kH, Uf, Af, eta_f)
        _accel_any(r, v, P, G, a, lines)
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
        _accel_any(r1, vp, P, G, a, lines)
        for i in range(r.shape[0]):
            for c in range(3):
                r[i, c] = r1[i, c]
                v[i, c] = vh[i, c] + 0.5 * h * a[i, c]
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        if friction:
            commit_friction(r, p0, th, fmax_t, fmax_n, on, Kf, Lf)
    return a


@njit(cache=True)
def _fluid(fluid, tau, coef, kt0, kH, P, G):
    """The fluid kinematics at the nodes at time tau (:func:`fluid_at`), when there are any."""
    if fluid:
        fluid_at(tau, coef, kt0, kH, P[9], G[8], G[9])


@njit(cache=True)
def _stage(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef, kt0, kH,
           acc):
    """One evaluation of a compiled scheme at time tau: the prescribed nodes on their path, the
    fluid kinematics at tau, then the accelerations ``acc`` of the state (r, v)."""
    _boundary(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
    _fluid(fluid, tau, coef, kt0, kH, P, G)
    _accel(r, v, P, G, acc)


@njit(cache=True)
def _commit_at(r, v, P, G, scratch):
    """Friction commit at the accepted state (r, v) itself (forces evaluated there)."""
    if P[15]:
        _accel(r, v, P, G, scratch)
        commit_friction(r, P[19], P[25], P[26], P[27], P[28], P[16], P[10])


@njit(cache=True)
def _rk4_step(r, v, t, h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef, kt0,
              kH, W):
    """One step of integrators.RK4 from (r, v) at t, in place (the prescribed nodes are put on
    their path by the caller after it). ``W`` (10, N, 3) is scratch: the stages' accelerations
    a1..a4 in W[0..3], their states in W[4..9]; W[0] keeps a1 = a(t, r, v)."""
    N = r.shape[0]
    hh = 0.5 * h
    a1, a2, a3, a4 = W[0], W[1], W[2], W[3]
    r2, v2, r3, v3, r4, v4 = W[4], W[5], W[6], W[7], W[8], W[9]
    _stage(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef, kt0, kH,
           a1)
    for i in range(N):
        for c in range(3):
            r2[i, c] = r[i, c] + hh * v[i, c]
            v2[i, c] = v[i, c] + hh * a1[i, c]
    _stage(r2, v2, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef,
           kt0, kH, a2)
    for i in range(N):
        for c in range(3):
            r3[i, c] = r[i, c] + hh * v2[i, c]
            v3[i, c] = v[i, c] + hh * a2[i, c]
    _stage(r3, v3, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef,
           kt0, kH, a3)
    for i in range(N):
        for c in range(3):
            r4[i, c] = r[i, c] + h * v3[i, c]
            v4[i, c] = v[i, c] + h * a3[i, c]
    _stage(r4, v4, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef,
           kt0, kH, a4)
    for i in range(N):
        for c in range(3):
            r[i, c] += (h / 6.0) * (v[i, c] + 2.0 * v2[i, c] + 2.0 * v3[i, c] + v4[i, c])
            v[i, c] += (h / 6.0) * (a1[i, c] + 2.0 * a2[i, c] + 2.0 * a3[i, c] + a4[i, c])


@njit(cache=True)
def advance_rk4(n, h, t, r, v, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef,
                kt0, kH):
    """n steps of integrators.RK4 (classic Runge-Kutta on (X, X')) with the fairleads on the
    Hermite path, compiled; the same arithmetic as the Python scheme driven by MooringSystem.
    With ``fluid`` the fluid kinematics are interpolated at every stage's time (:func:`_fluid`)."""
    W = np.empty((10,) + r.shape)
    for _ in range(n):
        _rk4_step(r, v, t, h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef,
                  kt0, kH, W)
        t += h
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        _fluid(fluid, t, coef, kt0, kH, P, G)
        _commit_at(r, v, P, G, W[0])


@njit(cache=True)
def advance_rkn(n, h, t, r, v, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef,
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
        _stage(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G,
               fluid, coef, kt0, kH, k1)
        for i in range(N):
            for c in range(3):
                rm[i, c] = r[i, c] + hh * v[i, c] + (h * h / 8.0) * k1[i, c]
                rb[i, c] = rm[i, c]
                vb[i, c] = v[i, c] + hh * k1[i, c]
        _stage(rb, vb, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G,
               fluid, coef, kt0, kH, k2)
        for i in range(N):
            for c in range(3):
                vb[i, c] = v[i, c] + hh * k2[i, c]
        _stage(rm, vb, t + hh, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G,
               fluid, coef, kt0, kH, k3)
        for i in range(N):
            for c in range(3):
                rb[i, c] = r[i, c] + h * v[i, c] + (h * h / 2.0) * k3[i, c]
                vb[i, c] = v[i, c] + h * k3[i, c]
        _stage(rb, vb, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G,
               fluid, coef, kt0, kH, k4)
        for i in range(N):
            for c in range(3):
                r[i, c] = r[i, c] + h * v[i, c] + (h * h / 6.0) * (k1[i, c] + k2[i, c] + k3[i, c])
                v[i, c] += (h / 6.0) * (k1[i, c] + 2.0 * k2[i, c] + 2.0 * k3[i, c] + k4[i, c])
        t += h
        _boundary(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos)
        _fluid(fluid, t, coef, kt0, kH, P, G)
        _commit_at(r, v, P, G, k1)


@njit(cache=True)
def static_jacobian(r, a_idx, l0, EA, comp, Lf, z_contact, K, free, D, U, Lo):
    """Jacobian of the static nodal forces (at rest, no friction), block tridiagonal:
    D[n] = dF_n/dx_n, U[n] = dF_n/dx_{n+1}, Lo[n] = dF_n/dx_{n-1}.

    A segment's force T(l) t on its first node (eqs. 4.4-4.5) has the stiffness
    K_k = dT/dl t t^T + T / l (I - t t^T) (material plus geometric); a node pressed into the
    seabed adds -Lf K_sc to dF_z/dz (eq. 4.82). Weight, damping and drag do not depend on x at
    rest.
    """
    N = r.shape[0]
    for n in range(N):
        for a in range(3):
            for b in range(3):
                D[n, a, b] = 0.0
                U[n, a, b] = 0.0
                Lo[n, a, b] = 0.0
    t = np.empty(3)
    for k in range(a_idx.shape[0]):
        i = a_idx[k]
        j = i + 1
        for a in range(3):
            t[a] = r[j, a] - r[i, a]
        ln = math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2])
        for a in range(3):
            t[a] /= ln
        eps = ln / l0[k] - 1.0
        taut = comp[k] or eps > 0.0
        dT = EA[k] / l0[k] if taut else 0.0
        geo = EA[k] * eps / ln if taut else 0.0
        for a in range(3):
            for b in range(3):
                kk = (dT - geo) * t[a] * t[b] + (geo if a == b else 0.0)
                D[i, a, b] -= kk
                U[i, a, b] += kk
                D[j, a, b] -= kk
                Lo[j, a, b] += kk
    for n in range(N):
        if K[n] > 0.0 and free[n] and z_contact[n] - r[n, 2] > 0.0:
            D[n, 2, 2] -= Lf[n] * K[n]


@njit(cache=True)
def rigid_points(pos, quat, lin, ang, body, out_pos, out_vel, out_arm):
    """World position, velocity and offset R b of body-fixed points b (kinematics.py maths)."""
    x, y, z, w = quat[0], quat[1], quat[2], quat[3]
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    R00, R01, R02 = 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)
    R10, R11, R12 = 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)
    R20, R21, R22 = 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)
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
def _boundary_copy(r, v, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, rc, vc, P, G, fluid,
                   coef, kt0, kH, acc):
    """An evaluation on copies (rc, vc) of (r, v), as the Python schemes' ``accel(t, r.copy(),
    v.copy())``: the state itself is left as it is."""
    for i in range(r.shape[0]):
        for c in range(3):
            rc[i, c] = r[i, c]
            vc[i, c] = v[i, c]
    _stage(rc, vc, tau, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid, coef, kt0,
           kH, acc)


@njit(cache=True)
def advance_abm(n, h, t, r, v, hv, ha, count, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos,
                P, G, fluid, coef, kt0, kH):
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
            _boundary_copy(r, v, t, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, rc, vc, P, G,
                           fluid, coef, kt0, kH, a1)
            for i in range(N):
                for c in range(3):
                    hv[0, i, c] = v[i, c]
                    ha[0, i, c] = a1[i, c]
            count = 1
        if count < 4:          # RK4 (integrators.RK4) to start the history
            _rk4_step(r, v, t, h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G, fluid,
                      coef, kt0, kH, W)
        else:
            # predictor (Adams-Bashforth), evaluation, corrector (Adams-Moulton)
            for i in range(N):
                for c in range(3):
                    r2[i, c] = r[i, c] + h * (b0 * hv[0, i, c] + b1 * hv[1, i, c]
                                              + b2 * hv[2, i, c] + b3 * hv[3, i, c])
                    v2[i, c] = v[i, c] + h * (b0 * ha[0, i, c] + b1 * ha[1, i, c]
                                              + b2 * ha[2, i, c] + b3 * ha[3, i, c])
            _stage(r2, v2, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, P, G,
                   fluid, coef, kt0, kH, a2)
            for i in range(N):
                for c in range(3):
                    r[i, c] = r[i, c] + h * (m0 * v2[i, c] + m1 * hv[0, i, c]
                                             + m2 * hv[1, i, c] + m3 * hv[2, i, c])
                    v[i, c] = v[i, c] + h * (m0 * a2[i, c] + m1 * ha[0, i, c]
                                             + m2 * ha[1, i, c] + m3 * ha[2, i, c])
        # the history's newest entry: the accepted state's velocity and acceleration
        _boundary_copy(r, v, t + h, c0, c1, c2, c3, t0, H, fair, anch, anchor_pos, rc, vc, P, G,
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
        _fluid(fluid, t, coef, kt0, kH, P, G)
        if P[15]:
            commit_friction(r, P[19], P[25], P[26], P[27], P[28], P[16], P[10])
    return count


@njit(cache=True)
def end_loads(r, v, P, G, ends, end_row, acc_moving, released, acc, out):
    """Force of every line end on what holds it, for the state (r, v), in one call: the nodal
    forces and accelerations (:func:`_accel`), then F_n - M_n a_n of each end node
    n = ``ends[e]`` (its own mass block) with the end's acceleration: the moving node's
    prescribed one (``acc_moving[end_row[e]]``, row >= 0), zero on a fixed node, the node's own
    on a free one. Released ends (``released[e]``) carry none. The segment forces are left in
    P's T (the kernel's buffers). Only the ends get their own loads (``sel`` of
    :func:`nodal_forces`): the other nodes' forces and accelerations are not needed here."""
    _accel_sel(r, v, P, G, acc, ends)
    F, am, q, free, mass = P[20], P[21], P[22], P[14], P[29]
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
    """Per line: the axial tensions of its end segments (MoorDyn's ANCHTEN/FAIRTEN; zero on a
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
def tick_central_difference(n, h, t0, H, ta, s, r, v, a, have_a, pos, quat, lin, ang, local,
                            fl0, flv0, fl1, flv1, arm, C, acc_moving, fair, anch, anchor_pos, P,
                            G, ends, end_row, released, acc, f_end, end_body, rest, w_first,
                            wrench, f_fair, f_anchor, fair_t, anch_t, first, first_seg, last_seg,
                            released2, on_seabed, tolerance, anch_lt, fair_lt, angle, vertical,
                            uplift, lines):
    """One output step (or one window of it) of a single body in still water in one call, as
    MooringSystem.step's general path does it in pieces: the body's points at the new pose
    (:func:`rigid_points`: ``fl1``, ``flv1``, ``arm``), their cubic Hermite path from the
    previous ones over [t0, t0 + H] (``C``: its coefficients c0..c3, kinematics.Hermite's
    arithmetic), ``n`` central-difference steps of ``h`` from (r, v) at ``ta`` to t0 + s H
    (:func:`advance_central_difference`, in place, ``a`` its history), then the loads of that
    state (:func:`end_loads`, :func:`assemble_ends`, :func:`line_ends`) with the path's
    acceleration there (``acc_moving``). Returns TICK_DONE, TICK_NON_FINITE when the state
    became non-finite (the outputs are then meaningless), or TICK_BAD_MOTION, with nothing
    changed, when the motion is not finite or the quaternion's norm is not 1 within 1e-3
    (:func:`motion_ok`: the caller's kinematics.check_motion then names the field)."""
    if not motion_ok(pos, quat, lin, ang):
        return TICK_BAD_MOTION
    rigid_points(pos, quat, lin, ang, local, fl1, flv1, arm)
    c0, c1, c2, c3 = C[0], C[1], C[2], C[3]
    for j in range(fl1.shape[0]):
        for c in range(3):
            p0, p1, v0, v1 = fl0[j, c], fl1[j, c], flv0[j, c], flv1[j, c]
            c0[j, c] = p0
            c1[j, c] = H * v0
            c2[j, c] = 3 * (p1 - p0) - H * (2 * v0 + v1)
            c3[j, c] = 2 * (p0 - p1) + H * (v0 + v1)
            acc_moving[j, c] = (2 * c2[j, c] + 6 * s * c3[j, c]) / (H * H)
    advance_central_difference(n, h, ta, r, v, a, have_a, c0, c1, c2, c3, t0, H, fair, anch,
                               anchor_pos, P, G, False, _NO_COEF, 0.0, 1.0, lines)
    total = 0.0
    for i in range(r.shape[0]):
        for c in range(3):
            total += r[i, c] + v[i, c]
    if not math.isfinite(total):
        return TICK_NON_FINITE
    end_loads(r, v, P, G, ends, end_row, acc_moving, released, acc, f_end)
    assemble_ends(f_end, arm, end_row, end_body, rest, w_first, wrench, f_fair, f_anchor,
                  fair_t, anch_t)
    line_ends(P[23], r, first, first_seg, last_seg, released2, on_seabed, tolerance, anch_lt,
              fair_lt, angle, vertical, uplift)
    return TICK_DONE


@njit(cache=True)
def motion_ok(pos, quat, lin, ang):
    """kinematics.check_motion's test of a well-formed motion, compiled: every component
    finite and the quaternion's norm 1 within 1e-3."""
    total = 0.0
    n2 = 0.0
    for c in range(3):
        total += pos[c] + lin[c] + ang[c]
    for c in range(4):
        total += quat[c]
        n2 += quat[c] * quat[c]
    return math.isfinite(total) and abs(math.sqrt(n2) - 1.0) <= 1e-3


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
