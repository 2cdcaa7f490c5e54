"""The nodal forces of the lumped-mass lines, compiled (numba, cached on disk).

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

from .bed import bed_height
from .bending import bending_forces
from .tables import axial_force
from .visco import visco_force, visco_rates
from .rigid import rigid_accel, rigid_kinematics


@njit(cache=True)
def _line_forces(n0, n1, k0, k1, sel, r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, buoy,
                 dsub, Uf, Af, eta_f, rhoV, Lf, z_contact, K, D, free, friction, Kf, Cft, Cfn, p0,
                 F, am, q, T, f_bed, th, fmax_t, fmax_n, on, ct_n, cn_n, bed, tab, tab_ptr,
                 seg_tab, EI, vis, kset=None):
    """:func:`nodal_forces` on the nodes n0..n1-1 and the segments k0..k1-1 (whole lines: their
    segments join only their nodes), free points aside; with ``kset``, on the segments
    ``kset`` and their nodes instead (:func:`_accel_ends`; no bending)."""
    nk = k1 - k0 if kset is None else kset.shape[0]
    for m in range(n1 - n0 if kset is None else 2 * nk):      # (kset: its segments' nodes)
        n = n0 + m if kset is None else a_idx[kset[m // 2]] + m % 2
        F[n, 0] = 0.0
        F[n, 1] = 0.0
        F[n, 2] = 0.0
        am[n] = 0.0
        q[n, 0] = 0.0
        q[n, 1] = 0.0
        q[n, 2] = 0.0
        ct_n[n] = 0.0
        cn_n[n] = 0.0
    for m in range(nk):
        k = k0 + m if kset is None else kset[m]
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
        if seg_tab.shape[0] == 0:
            Tk = EA[k] * eps if (comp[k] or eps > 0.0) else 0.0     # eq. 4.5
            Tt = Tk + cEA[k] * eps_dot                              # eq. 4.6
        else:                                   # nonlinear tables (:mod:`.tables`)
            Tt = axial_force(tab, tab_ptr, seg_tab, k, eps, eps_dot, EA[k], cEA[k], comp[k])
        if vis.shape[0] > 0:                    # viscoelastic (:mod:`.visco`)
            row = int(vis[k, 0])
            if 0 <= row < v.shape[0]:
                Tt = visco_force(vis, k, row, v, ln, l0[k], eps_dot * l0[k])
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
    if EI.shape[0] > 0 and kset is None:        # bending stiffness (:mod:`.bending`)
        bending_forces(k0, k1, r, a_idx, EI, F)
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
            zc = z_contact[n]
            if bed.shape[0] > 1:                # bathymetry: the bed's height at the node
                zc += bed_height(bed, r[n, 0], r[n, 1])
            pen = zc - r[n, 2]                                      # eqs. 4.80-4.82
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
            if f_bed[n] > 0.0 and free[n] and Kf[n] < 0.0:
                # MoorDyn's saturated damping (seabed.py; FricDamp = -Kf): no spring, no origin
                sx, sy = v[n, 0], v[n, 1]
                s_h = math.sqrt(sx * sx + sy * sy)
                if s_h > 0.0:
                    ff = min(s_h * Cfn * -Kf[n], Cfn * f_bed[n])
                    fx -= ff * sx / s_h
                    fy -= ff * sy / s_h
            elif f_bed[n] > 0.0 and free[n]:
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
                 g_nodes, g_load, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, Fg, ct_n, cn_n, sel,
                 bed, tab, tab_ptr, seg_tab, EI, vis):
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
    stiffness are per node (``K``, ``D``, ``Kf``: per unit length); the bed under a node is
    ``z_contact`` raised by the bathymetry ``bed`` at the node's (x, y) (:mod:`.bed`; a (1, 1)
    table: flat). A segment with a nonlinear stiffness or damping table (``seg_tab``, rows of
    ``tab``, :mod:`.tables`; no rows: none) takes its axial force from it. ``ct_n`` and
    ``cn_n`` are scratch arrays (N,): the drag coefficients lumped to the nodes. ``EI``
    (per segment; no rows: none) adds the bending forces. ``vis`` (no rows: none) has the
    viscoelastic segments (:mod:`.visco`), whose state rows follow the nodes' in (r, v).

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
    _line_forces(0, F.shape[0], 0, a_idx.shape[0], sel, r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp,
                 weight_z, buoy, dsub, Uf, Af, eta_f, rhoV, Lf, z_contact, K, D, free, friction,
                 Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, ct_n, cn_n, bed,
                 tab, tab_ptr, seg_tab, EI, vis)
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
    for n in range(p0.shape[0]):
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
def _accel(r, v, data, acc):
    _rigid_before(r, v, data.rigid)
    _accel_sel(r, v, data, acc, data.every)
    _rigid_after(r, v, data.rigid, data, acc)


@njit(cache=True)
def _rigid_before(r, v, rig):
    """The rods and bodies' rows and the line ends on them (:mod:`.rigid`) before the lines'
    forces; a None ``rig`` (lines alone) prunes this at compile time."""
    if rig is None:
        return
    rigid_kinematics(r, v, rig)


@njit(cache=True)
def _rigid_after(r, v, rig, data, acc):
    """The rods and bodies' accelerations after the lines' (None ``rig``: nothing)."""
    if rig is None:
        return
    rigid_accel(r, v, rig, data.F, data.am, data.q, data.mass, acc)


@njit(cache=True)
def _accel_sel(r, v, data, acc, sel):
    """Accelerations of the nodes (:func:`nodal_forces`, :func:`solve_mass`; ``sel`` as
    theirs) from the lines' arrays ``data`` (:class:`~.data.LineArrays`, built by
    line.LineSet.kernel_args)."""
    a_idx, l0, EA, cEA = data.a_idx, data.l0, data.EA, data.cEA
    C2, C3, C4, comp = data.C2, data.C3, data.C4, data.comp
    weight_z, Uf, Lf, z_contact = data.weight_z, data.Uf, data.Lf, data.z_contact
    K, D, free, friction = data.K, data.D, data.free, data.friction
    Kf, Cft, Cfn, p0 = data.Kf, data.Cft, data.Cfn, data.p0
    F, am, q, T = data.F, data.am, data.q, data.T
    f_bed, th, fmax_t, fmax_n = data.f_bed, data.th, data.fmax_t, data.fmax_n
    on, mass, ct_n, cn_n = data.on, data.mass, data.ct_n, data.cn_n
    buoy, dsub, grp, g_ptr = data.buoy, data.dsub, data.grp, data.g_ptr
    g_nodes, g_load, g_mass, Fg = data.g_nodes, data.g_load, data.g_mass, data.Fg
    Af, eta_f, rhoV = data.Af, data.eta_f, data.rhoV
    nodal_forces(r, v, a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, buoy, dsub, Uf, Af,
                 eta_f, rhoV, Lf, z_contact, K, D, free, friction, Kf, Cft, Cfn, p0, g_ptr,
                 g_nodes, g_load, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, Fg, ct_n, cn_n,
                 sel, data.bed, data.tab, data.tab_ptr, data.seg_tab, data.EI, data.vis)
    solve_mass(F, am, q, mass, free, grp, g_ptr, g_nodes, g_mass, Fg, acc, sel)
    visco_rates(data.vis, acc)


@njit(cache=True)
def ends_only(data):
    """Whether the line ends' loads may take :func:`_accel_ends` (no bending, no viscoelastic
    segment, no free point): the same doubles at the ends as :func:`_accel_sel`."""
    return data.EI.shape[0] == 0 and data.vis.shape[0] == 0 and data.g_ptr.shape[0] <= 1


@njit(cache=True)
def _accel_ends(r, v, data, acc, sel, first_seg, last_seg):
    """:func:`_accel_sel` on the line ends ``sel`` from the lines' end segments alone
    (``first_seg``, ``last_seg``; where :func:`ends_only`): a line end's node has one segment,
    so its force, tangent and added mass are the same doubles as the whole pass's
    (:func:`_line_forces` on those segments and their nodes); the other nodes' and segments'
    values are left as they were."""
    kset = np.empty(2 * first_seg.shape[0], dtype=np.int64)
    nk = 0
    for j in range(first_seg.shape[0]):
        kset[nk] = first_seg[j]
        nk += 1
        if last_seg[j] != first_seg[j]:        # (a line of one segment: once)
            kset[nk] = last_seg[j]
            nk += 1
    _line_forces(0, 0, 0, 0, sel, r, v, data.a_idx, data.l0, data.EA, data.cEA, data.C2,
                 data.C3, data.C4, data.comp, data.weight_z, data.buoy, data.dsub, data.Uf,
                 data.Af, data.eta_f, data.rhoV, data.Lf, data.z_contact, data.K, data.D,
                 data.free, data.friction, data.Kf, data.Cft, data.Cfn, data.p0, data.F, data.am,
                 data.q, data.T, data.f_bed, data.th, data.fmax_t, data.fmax_n, data.on,
                 data.ct_n, data.cn_n, data.bed, data.tab, data.tab_ptr, data.seg_tab, data.EI,
                 data.vis, kset[:nk])
    solve_mass(data.F, data.am, data.q, data.mass, data.free, data.grp, data.g_ptr, data.g_nodes,
               data.g_mass, data.Fg, acc, sel)


@njit(cache=True, parallel=True)
def _accel_lines(r, v, data, acc, node_ptr, seg_ptr):
    """:func:`_accel` with the lines in parallel threads (numba prange over lines: a line's
    segments join only its own nodes, so the lines' force passes are independent); the free
    points after them. The same arithmetic as :func:`_accel`, node by node."""
    a_idx, l0, EA, cEA = data.a_idx, data.l0, data.EA, data.cEA
    C2, C3, C4, comp = data.C2, data.C3, data.C4, data.comp
    weight_z, Uf, Lf, z_contact = data.weight_z, data.Uf, data.Lf, data.z_contact
    K, D, free, friction = data.K, data.D, data.free, data.friction
    Kf, Cft, Cfn, p0 = data.Kf, data.Cft, data.Cfn, data.p0
    F, am, q, T = data.F, data.am, data.q, data.T
    f_bed, th, fmax_t, fmax_n = data.f_bed, data.th, data.fmax_t, data.fmax_n
    on, mass, ct_n, cn_n = data.on, data.mass, data.ct_n, data.cn_n
    every, buoy, dsub, grp = data.every, data.buoy, data.dsub, data.grp
    g_ptr, g_nodes, g_load, g_mass = data.g_ptr, data.g_nodes, data.g_load, data.g_mass
    Fg, Af, eta_f, rhoV = data.Fg, data.Af, data.eta_f, data.rhoV
    for j in prange(node_ptr.shape[0] - 1):
        n0, n1 = node_ptr[j], node_ptr[j + 1]
        _line_forces(n0, n1, seg_ptr[j], seg_ptr[j + 1], every[n0:n1], r, v, a_idx, l0, EA, cEA,
                     C2, C3, C4, comp, weight_z, buoy, dsub, Uf, Af, eta_f, rhoV, Lf, z_contact,
                     K, D, free, friction, Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t,
                     fmax_n, on, ct_n, cn_n, data.bed, data.tab, data.tab_ptr, data.seg_tab,
                     data.EI, data.vis)
    _point_loads(r, v, Uf, Af, eta_f, g_ptr, g_nodes, g_load, Fg)
    for j in prange(node_ptr.shape[0] - 1):
        n0, n1 = node_ptr[j], node_ptr[j + 1]
        _solve_nodes(n0, n1, every[n0:n1], F, am, q, mass, free, grp, acc)
    _solve_points(F, am, q, mass, g_ptr, g_nodes, g_mass, Fg, acc)
    visco_rates(data.vis, acc)


@njit(cache=True)
def _accel_any(r, v, data, acc, lines):
    """:func:`_accel` (``lines`` None), or with ``lines`` = (node_ptr, seg_ptr)
    :func:`_accel_lines` (the lines in parallel). A None ``lines`` prunes the parallel branch
    at compile time: a one-thread system never compiles or loads the parallel kernel."""
    if lines is None:
        _accel(r, v, data, acc)
    else:
        _accel_lines(r, v, data, acc, lines[0], lines[1])


@njit(cache=True)
def segment_tangent(r, i, j, t):
    """The unit tangent ``t`` (3,) from node i to node j and their distance (eq. 4.4)."""
    for a in range(3):
        t[a] = r[j, a] - r[i, a]
    ln = math.sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2])
    for a in range(3):
        t[a] /= ln
    return ln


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
        ln = segment_tangent(r, i, j, t)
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
