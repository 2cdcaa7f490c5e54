"""Rigid objects of the kernel: MoorDyn v2 rods and free bodies, compiled (numba, cached).

A rigid object keeps its state in rows of the same position and velocity arrays (r, v) as the
line nodes, after them, so that every time scheme of :mod:`.schemes` advances it with the lines
unchanged:

- a rod: row ``k`` its end A (position, velocity), row ``k + 1`` its unit axis q from A to B
  and q' = w x q (w: the angular velocity normal to the axis; a rod's spin about its own axis
  is not a state, as it is not driven by any of MoorDyn's rod loads);
- a body: row ``k`` its reference point, rows ``k + 1`` and ``k + 2`` its x and z axes in world
  axes (the columns e1, e3 of its rotation) and their rates e' = w x e.

Accelerations of the axis rows follow from the angular acceleration alpha of the 6x6 solve:
e'' = alpha x e + w x (w x e). The axes are renormalised (Gram-Schmidt) at every evaluation, as
MoorDyn renormalises a rod's q. Each object's net force F6 and 6x6 mass M6 are summed about its
reference point (a rod: end A; a body: its reference point) and M6 a6 = F6 - F_i is solved for
a6 = (a, alpha), F_i the inertial forces of the rotation: a body's m w x (w x c) at its CG c
and w x (I_cg w), each rod node's mass block (added mass included) times w x (w x d) of its
offset d (MoorDyn-C 2.7.2 has these: a free body with rods pitching 45 degrees without drag
follows its trajectory to 10 digits).

The rod loads per node (i = 0..N, dL the node's share of the axis: half a segment at the ends)
are MoorDyn-C 2.7's (docs/moordyn_internals.md section 1): dry weight; the side buoyancy
VOF rho g A dL sin(phi) along the in-plane normal and the end-cap pressures rho g |z_c| A_sub
along the axis into the rod (partial submergence by the node's wetted share of the axis and
the circular segment of its section below the free surface zeta, VOF = VOF0 cos^2 phi +
A_sub / A sin^2 phi; zeta the elevation above the rod's higher end, as MoorDyn's), the cap and
waterplane moments; transverse Morison drag VOF 1/2 rho Cd d dL |u_p| u_p on the relative
velocity u = U - v (U the fluid's: current and waves), no axial drag on the sides, end drag
1/2 rho A CdEnd |u_q| u_q on each wetted end; fluid inertia VOF rho (1 + Ca) A dL a_p
(Froude-Krylov plus added mass on the fluid acceleration's transverse part a_p; none along
the axis on the sides) and rho CaEnd V_end a_q at each wetted end, the caps' pressure the
still water's at their wet part (MoorDyn-C 2.7's Rod.cpp, whose dynamic pressure on the caps
is zero: Waves/SpectrumKin.cpp leaves it to do); added mass VOF rho A dL Ca (I - qq^T) per node
(none along the axis on the sides: MoorDyn-C 2.7.2 has none, which the pitch decay of
test/moordyn_cases/body_pitch_decay.dat without drag reproduces to 10 digits) plus
rho CaEnd V_end qq^T at each wetted end (V_end = (2/3) pi (d/2)^3);
the seabed spring-damper (kb pen - cb z') d dL per node. All explicit (the implicit integrator
of issue 30 comes later).
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, types
from numba.experimental import structref

#: per rod: ``rod_row`` (its first state row), ``rod_kind`` (0 held: fixed, coupled or fixed
#: to a body; 1 free; 2 pinned: end A held, driven or on its body, the axis free), ``rod_body`` (its
#: body, -1: none), ``rod_local`` (end A and axis in the body frame, (R, 6)), ``rod_p`` (d,
#: mass per length, Cd, Ca, CdEnd, CaEnd, length, segments), ``rod_ptr`` (its nodes in the
#: node arrays); written: ``node_r``, ``node_v``, ``node_F`` (each rod node's net force:
#: weight, buoyancy, fluid, seabed, line ends), ``node_vof``, ``rod_F6`` (net force and moment
#: about end A), ``rod_M6``, ``rod_sub`` (mean VOF), ``rod_w`` (angular velocity), ``rod_C6``
#: (the inertial force and moment about end A of its nodes' masses turning about end A);
#: per body: ``body_row``, ``body_kind`` (0 held, 1 free), ``body_M0`` (its own 6x6 mass about
#: the reference point in body axes, added mass included), ``body_p`` (mass, volume, CG x y z,
#: CdA x6, Ixx Iyy Izz about the CG), written ``body_F6``, ``body_M6``, ``body_w``; ``env``
#: (g, rho, depth, kb, cb, current x y z); line ends on the objects: ``att_node`` (the line
#: node), ``att_kind`` (0 rod end A, 1 rod end B, 2 body point), ``att_obj``, ``att_local``
#: (a body point's
#: coordinates in the body frame), written ``att_F`` (the line's force on the object there);
#: the fluid at each rod node (set by the caller, as the lines' ``Uf``, ``Af``, ``eta_f``):
#: ``node_Uf`` (velocity: current and waves), ``node_Af`` (local acceleration), ``node_eta``
#: (the free-surface elevation above the node); ``rod_aA`` (R, 3): a coupled pinned rod's end A
#: acceleration, of a rod pinned to a coupled body the acceleration of its pin by the body's
#: motion, a + alpha x d (set by the caller with its motion; zero for the others)
RIGID_FIELDS = ("rod_row", "rod_kind", "rod_body", "rod_local", "rod_p", "rod_ptr", "node_r",
                "node_v", "node_F", "node_vof", "rod_F6", "rod_M6", "rod_sub", "rod_w", "rod_C6",
                "body_row", "body_kind", "body_M0", "body_p", "body_F6", "body_M6", "body_w",
                "env", "att_node", "att_kind", "att_obj", "att_local", "att_F", "node_Uf",
                "node_Af", "node_eta", "rod_aA")


@structref.register
class RigidArraysType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class RigidArrays(structref.StructRefProxy):
    """The rigid objects' arrays by name (:data:`RIGID_FIELDS`); :func:`new_rigid_arrays`."""


structref.define_proxy(RigidArrays, RigidArraysType, list(RIGID_FIELDS))


@njit(cache=True)
def new_rigid_arrays(rod_row, rod_kind, rod_body, rod_local, rod_p, rod_ptr, node_r, node_v,
                     node_F, node_vof, rod_F6, rod_M6, rod_sub, rod_w, rod_C6, body_row, body_kind,
                     body_M0, body_p, body_F6, body_M6, body_w, env, att_node, att_kind,
                     att_obj, att_local, att_F, node_Uf, node_Af, node_eta, rod_aA):
    """A :class:`RigidArrays` of these, in the order of :data:`RIGID_FIELDS` (compiled)."""
    return RigidArrays(rod_row, rod_kind, rod_body, rod_local, rod_p, rod_ptr, node_r, node_v,
                       node_F, node_vof, rod_F6, rod_M6, rod_sub, rod_w, rod_C6, body_row,
                       body_kind,
                       body_M0, body_p, body_F6, body_M6, body_w, env, att_node, att_kind,
                       att_obj, att_local, att_F, node_Uf, node_Af, node_eta, rod_aA)


# ------------------------------------------------------------------ small vector helpers
@njit(cache=True)
def _cross(a, b, out):
    x = a[1] * b[2] - a[2] * b[1]
    y = a[2] * b[0] - a[0] * b[2]
    z = a[0] * b[1] - a[1] * b[0]
    out[0], out[1], out[2] = x, y, z


@njit(cache=True)
def _normalise(r, k):
    n = math.sqrt(r[k, 0] ** 2 + r[k, 1] ** 2 + r[k, 2] ** 2)
    for c in range(3):
        r[k, c] /= n


@njit(cache=True)
def _add_mass3(M6, Mi, d):
    """Add the 3x3 point mass Mi at offset d to the 6x6 mass M6 about the reference point:
    [[M, -M D], [D M, -D M D]] with D the cross-product matrix of d (a_p = a + alpha x d)."""
    d0, d1, d2 = d[0], d[1], d[2]
    for a in range(3):
        # row a of M D and column a of D M (D x = d x x)
        m0, m1, m2 = Mi[a, 0], Mi[a, 1], Mi[a, 2]
        md0, md1, md2 = m1 * d2 - m2 * d1, m2 * d0 - m0 * d2, m0 * d1 - m1 * d0
        c0, c1, c2 = Mi[0, a], Mi[1, a], Mi[2, a]
        dm0, dm1, dm2 = d1 * c2 - d2 * c1, d2 * c0 - d0 * c2, d0 * c1 - d1 * c0
        for b in range(3):
            M6[a, b] += Mi[a, b]
        M6[a, 3], M6[a, 4], M6[a, 5] = M6[a, 3] - md0, M6[a, 4] - md1, M6[a, 5] - md2
        M6[3, a], M6[4, a], M6[5, a] = M6[3, a] + dm0, M6[4, a] + dm1, M6[5, a] + dm2
    for b in range(3):
        # column b of D M D = D (column b of M D); column b of M D: (M D)[:, b]
        x0 = Mi[0, (b + 1) % 3] * d[(b + 2) % 3] - Mi[0, (b + 2) % 3] * d[(b + 1) % 3]
        x1 = Mi[1, (b + 1) % 3] * d[(b + 2) % 3] - Mi[1, (b + 2) % 3] * d[(b + 1) % 3]
        x2 = Mi[2, (b + 1) % 3] * d[(b + 2) % 3] - Mi[2, (b + 2) % 3] * d[(b + 1) % 3]
        M6[3, 3 + b] -= d1 * x2 - d2 * x1
        M6[4, 3 + b] -= d2 * x0 - d0 * x2
        M6[5, 3 + b] -= d0 * x1 - d1 * x0


@njit(cache=True)
def shift6(M6, d, out):
    """Add the 6x6 mass M6 about a point at offset d from the reference point to ``out``:
    T^T M6 T with T = [[I, -D], [0, I]] (the rigid translation of MoorDyn's translateMass6)."""
    T = np.eye(6)
    T[0, 4], T[0, 5], T[1, 3] = d[2], -d[1], -d[2]
    T[1, 5], T[2, 3], T[2, 4] = d[0], d[1], -d[0]
    out += T.T @ M6 @ T


@njit(cache=True)
def _segment(d, G):
    """Circular segment of a circle of diameter d below a chord at signed distance G from
    its centre (G > 0: centre above the chord): (area, centroid's distance below the centre)."""
    if G >= 0.5 * d:
        return 0.0, 0.0
    if G <= -0.5 * d:
        return 0.25 * math.pi * d * d, 0.0
    al = math.acos(2.0 * G / d)
    s = 2.0 * al - math.sin(2.0 * al)
    return d * d / 8.0 * s, 2.0 / 3.0 * d * math.sin(al) ** 3 / s


# ------------------------------------------------------------------ one rod's loads
@njit(cache=True)
def rod_loads(i_rod, rA, q, vA, w, R):
    """Net force and moment about end A (``R.rod_F6[i_rod]``) and the 6x6 mass about end A
    (``R.rod_M6[i_rod]``) of rod ``i_rod`` with end A at rA moving with vA, axis q, angular
    velocity w, in the fluid of ``R.node_Uf``, ``R.node_Af``, ``R.node_eta`` at its nodes (see
    the module's docstring for the terms; the line ends on the rod are added by
    :func:`rigid_accel`)."""
    p = R.rod_p[i_rod]
    d, wl, Cd, Ca, CdE, CaE, L = p[0], p[1], p[2], p[3], p[4], p[5], p[6]
    N = int(p[7])
    g, rho, depth, kb, cb = R.env[0], R.env[1], R.env[2], R.env[3], R.env[4]
    A = 0.25 * math.pi * d * d
    Vend = 2.0 / 3.0 * math.pi * (0.5 * d) ** 3
    F6 = R.rod_F6[i_rod]
    M6 = R.rod_M6[i_rod]
    C6 = R.rod_C6[i_rod]
    F6[:] = 0.0
    M6[:, :] = 0.0
    C6[:] = 0.0
    cen = np.empty(3)
    tmp = np.empty(3)
    fc = np.empty(3)
    dd = np.empty(3)
    n0 = R.rod_ptr[i_rod]
    sinp = math.sqrt(q[0] * q[0] + q[1] * q[1])
    cosp = q[2]
    if sinp > 1e-12:
        cb_, sb_ = q[0] / sinp, q[1] / sinp
    else:
        cb_, sb_ = 1.0, 0.0
    # the in-plane normal of the side buoyancy and the axis of the cap/waterplane moments
    nb0, nb1, nb2 = -cb_ * cosp, -sb_ * cosp, sinp
    ax0, ax1 = sb_, -cb_
    ls = L / N if N > 0 else 0.0
    zA, zB = rA[2], rA[2] + L * q[2]
    # the free surface of the whole rod: the elevation above its higher end (MoorDyn's)
    zeta = R.node_eta[n0 + N] if zB > zA else R.node_eta[n0]
    Mi = np.empty((3, 3))
    ri = np.empty(3)
    vi = np.empty(3)
    Fi = np.empty(3)
    mom = np.empty(3)
    sub = 0.0
    for i in range(N + 1):
        s = i * ls
        for c in range(3):
            ri[c] = rA[c] + s * q[c]
        vi[0] = vA[0] + s * (w[1] * q[2] - w[2] * q[1])
        vi[1] = vA[1] + s * (w[2] * q[0] - w[0] * q[2])
        vi[2] = vA[2] + s * (w[0] * q[1] - w[1] * q[0])
        dL = 0.5 * ls if (i == 0 or i == N) else ls
        lo = s - 0.5 * ls if i > 0 else 0.0
        hi = s + 0.5 * ls if i < N else L
        # the node's share of the axis below the water level
        if N == 0:
            f0 = 1.0 if ri[2] < zeta else 0.0
        elif abs(q[2]) < 1e-12:
            f0 = 1.0 if ri[2] < zeta else 0.0
        else:
            sw = (zeta - rA[2]) / q[2]            # where the axis crosses the water level
            if q[2] > 0.0:
                f0 = min(max((sw - lo) / (hi - lo), 0.0), 1.0)
            else:
                f0 = min(max((hi - sw) / (hi - lo), 0.0), 1.0)
        if sinp > 1e-12:
            Asub, _ = _segment(d, (ri[2] - zeta) / sinp)
        else:
            Asub = A if ri[2] < zeta else 0.0
        vof = f0 * cosp * cosp + Asub / A * sinp * sinp
        U = R.node_Uf[n0 + i]
        Af = R.node_Af[n0 + i]
        af = Af[0] * q[0] + Af[1] * q[1] + Af[2] * q[2]       # its part along the axis
        m_i = wl * dL
        rv = rho * A * dL * vof
        for a in range(3):
            for b in range(3):
                qq = q[a] * q[b]
                Mi[a, b] = (m_i if a == b else 0.0) + rv * Ca * ((1.0 if a == b else 0.0) - qq)
        Fi[0], Fi[1], Fi[2] = 0.0, 0.0, -m_i * g
        mom[:] = 0.0
        if N > 0:
            fb = vof * A * dL * rho * g * sinp
            Fi[0] += fb * nb0
            Fi[1] += fb * nb1
            Fi[2] += fb * nb2
            ux, uy, uz = U[0] - vi[0], U[1] - vi[1], U[2] - vi[2]
            uq = ux * q[0] + uy * q[1] + uz * q[2]
            px, py, pz = ux - uq * q[0], uy - uq * q[1], uz - uq * q[2]
            up = math.sqrt(px * px + py * py + pz * pz)
            cd = vof * 0.5 * rho * Cd * d * dL * up
            Fi[0] += cd * px
            Fi[1] += cd * py
            Fi[2] += cd * pz
            if Af[0] != 0.0 or Af[1] != 0.0 or Af[2] != 0.0:
                # transverse fluid inertia: Froude-Krylov plus added mass, VOF rho (1 + Ca)
                # A dL a_p on the fluid acceleration's part normal to the axis (none along it)
                ci = rv * (1.0 + Ca)
                for c in range(3):
                    Fi[c] += ci * (Af[c] - af * q[c])
            if ri[2] < -depth:
                Fi[2] += ((-depth - ri[2]) * kb - vi[2] * cb) * d * dL
        for end in range(2):
            if (end == 0 and i != 0) or (end == 1 and i != N):
                continue
            z_end = zA if end == 0 else zB
            if sinp > 1e-12:
                Ac, zc = _segment(d, (z_end - zeta) / sinp)
                zc = z_end - zc * sinp
            else:
                Ac, zc = (A, z_end) if z_end < zeta else (0.0, z_end)
            if Ac <= 0.0:
                continue
            fr = Ac / A
            sign = 1.0 if end == 0 else -1.0      # into the rod: +q at A, -q at B
            # the still water's pressure at the wet part's centroid (MoorDyn's: in waves the
            # wet part is below the instantaneous surface, the pressure the hydrostatic one)
            pc = -rho * g * zc * Ac * sign
            for c in range(3):
                Fi[c] += pc * q[c]
            mc = -sign * fr * math.pi * d ** 4 / 64.0 * rho * g * sinp
            mom[0] += mc * ax0
            mom[1] += mc * ax1
            ux, uy, uz = U[0] - vi[0], U[1] - vi[1], U[2] - vi[2]
            uq = ux * q[0] + uy * q[1] + uz * q[2]
            ce = fr * 0.5 * rho * A * CdE * abs(uq) * uq
            # the end's axial fluid inertia rho CaEnd V_end a_q (MoorDyn's "long-wave
            # diffraction" term)
            if af != 0.0:
                ce += fr * rho * CaE * Vend * af
            for c in range(3):
                Fi[c] += ce * q[c]
            for a in range(3):
                for b in range(3):
                    Mi[a, b] += fr * rho * CaE * Vend * q[a] * q[b]
        for c in range(3):
            R.node_r[n0 + i, c] = ri[c]
            R.node_v[n0 + i, c] = vi[c]
            R.node_F[n0 + i, c] = Fi[c]
        R.node_vof[n0 + i] = vof
        sub += vof
        for c in range(3):
            dd[c] = ri[c] - rA[c]
        F6[0] += Fi[0]
        F6[1] += Fi[1]
        F6[2] += Fi[2]
        F6[3] += dd[1] * Fi[2] - dd[2] * Fi[1] + mom[0]
        F6[4] += dd[2] * Fi[0] - dd[0] * Fi[2] + mom[1]
        F6[5] += dd[0] * Fi[1] - dd[1] * Fi[0] + mom[2]
        _add_mass3(M6, Mi, dd)
        _cross(w, dd, tmp)
        _cross(w, tmp, cen)
        for a in range(3):
            fc[a] = Mi[a, 0] * cen[0] + Mi[a, 1] * cen[1] + Mi[a, 2] * cen[2]
        _add_force(C6, fc, dd)
    if N > 0 and min(zA, zB) < zeta < max(zA, zB):        # the waterplane moment
        mw = math.pi * d ** 4 / 16.0 * rho * g * sinp * cosp
        F6[3] += mw * ax0
        F6[4] += mw * ax1
    R.rod_sub[i_rod] = sub / (N + 1)
    # the inertia of the rod's cross-sections about end A beyond its lumped nodes
    m = wl * L
    if N > 0 and m > 0.0:
        Ir = m * (d * d / 16.0 - L * L / (6.0 * N * N))
        Ia = m * d * d / 8.0
        for a in range(3):
            for b in range(3):
                M6[3 + a, 3 + b] += Ir * ((1.0 if a == b else 0.0) - q[a] * q[b]) \
                    + Ia * q[a] * q[b]


# ------------------------------------------------------------------ kinematics and solve
@njit(cache=True)
def _body_frame(r, v, k, Rm, w):
    """Body rows k..k+2 (reference point, e1, e3) -> rotation Rm (renormalised in place) and
    the angular velocity w = 1/2 sum e_i x e_i'."""
    _normalise(r, k + 1)
    e1 = r[k + 1]
    e3 = r[k + 2]
    dp = e1[0] * e3[0] + e1[1] * e3[1] + e1[2] * e3[2]
    for c in range(3):
        e3[c] -= dp * e1[c]
    _normalise(r, k + 2)
    e2 = np.empty(3)
    _cross(e3, e1, e2)
    d1, d3 = v[k + 1], v[k + 2]
    d2 = np.empty(3)
    t1 = np.empty(3)
    t2 = np.empty(3)
    _cross(d3, e1, t1)
    _cross(e3, d1, t2)
    for c in range(3):
        d2[c] = t1[c] + t2[c]
        Rm[c, 0], Rm[c, 1], Rm[c, 2] = e1[c], e2[c], e3[c]
    w[:] = 0.0
    _cross(e1, d1, t1)
    w += 0.5 * t1
    _cross(e2, d2, t1)
    w += 0.5 * t1
    _cross(e3, d3, t1)
    w += 0.5 * t1


@njit(cache=True)
def _axis_acc(al, w, e, out):
    """e'' = alpha x e + w x (w x e) of a unit vector e turning with w, alpha."""
    t = np.empty(3)
    u = np.empty(3)
    _cross(al, e, out)
    _cross(w, e, t)
    _cross(w, t, u)
    out += u


@njit(cache=True)
def _point_acc(a, al, w, d, out):
    """Acceleration of a point at offset d on a rigid object: a + alpha x d + w x (w x d)."""
    _axis_acc(al, w, d, out)
    out += a


@njit(cache=True)
def rigid_kinematics(r, v, R):
    """Put the rows of held and body-borne rods, and the line nodes on rods and bodies, where
    their objects are (before the lines' forces); renormalise the free axes."""
    nb = R.body_row.shape[0]
    Rm = np.empty((nb, 3, 3))
    t = np.empty(3)
    for b in range(nb):
        _body_frame(r, v, R.body_row[b], Rm[b], R.body_w[b])
    for i in range(R.rod_row.shape[0]):
        k = R.rod_row[i]
        b = R.rod_body[i]
        if b >= 0:
            kb = R.body_row[b]
            wb = R.body_w[b]
            loc = R.rod_local[i]
            for c in range(3):
                t[c] = Rm[b, c, 0] * loc[0] + Rm[b, c, 1] * loc[1] + Rm[b, c, 2] * loc[2]
            for c in range(3):
                r[k, c] = r[kb, c] + t[c]
            v[k, 0] = v[kb, 0] + wb[1] * t[2] - wb[2] * t[1]
            v[k, 1] = v[kb, 1] + wb[2] * t[0] - wb[0] * t[2]
            v[k, 2] = v[kb, 2] + wb[0] * t[1] - wb[1] * t[0]
            if R.rod_kind[i] == 0:
                for c in range(3):
                    t[c] = Rm[b, c, 0] * loc[3] + Rm[b, c, 1] * loc[4] + Rm[b, c, 2] * loc[5]
                for c in range(3):
                    r[k + 1, c] = t[c]
                _cross(wb, t, v[k + 1])
        _normalise(r, k + 1)
        qv = r[k + 1]
        _cross(qv, v[k + 1], R.rod_w[i])
        if R.rod_kind[i] == 0 and b >= 0:
            R.rod_w[i, :] = R.body_w[b]
    for j in range(R.att_node.shape[0]):
        n = R.att_node[j]
        o = R.att_obj[j]
        kind = R.att_kind[j]
        if kind == 2:
            kb = R.body_row[o]
            loc = R.att_local[j]
            for c in range(3):
                t[c] = Rm[o, c, 0] * loc[0] + Rm[o, c, 1] * loc[1] + Rm[o, c, 2] * loc[2]
            wb = R.body_w[o]
            k = kb
        else:
            k = R.rod_row[o]
            L = R.rod_p[o, 6] if kind == 1 else 0.0
            for c in range(3):
                t[c] = L * r[k + 1, c]
            wb = R.rod_w[o]
        for c in range(3):
            r[n, c] = r[k, c] + t[c]
        v[n, 0] = v[k, 0] + wb[1] * t[2] - wb[2] * t[1]
        v[n, 1] = v[k, 1] + wb[2] * t[0] - wb[0] * t[2]
        v[n, 2] = v[k, 2] + wb[0] * t[1] - wb[1] * t[0]


@njit(cache=True)
def rigid_accel(r, v, R, F, am, q, mass, acc):
    """The rigid objects' accelerations (rows of ``acc``) after the lines' forces ``F`` (with
    their end nodes' mass blocks m I + am (I - q q^T)) are known: each rod's loads
    (:func:`rod_loads`) plus the line ends on it, summed about end A; the rods on a body and
    the line ends on it summed with the body's own loads about its reference point; one 6x6
    solve per free object. The line nodes on an object get its acceleration there."""
    g, rho = R.env[0], R.env[1]
    U = R.env[5:8]
    nb = R.body_row.shape[0]
    nr = R.rod_row.shape[0]
    Mi = np.empty((3, 3))
    d = np.empty(3)
    t = np.empty(3)
    for i in range(nr):
        k = R.rod_row[i]
        rod_loads(i, r[k], r[k + 1], v[k], R.rod_w[i], R)
    # line ends: their force on the object (the node's net force) and their mass block
    for j in range(R.att_node.shape[0]):
        n = R.att_node[j]
        o = R.att_obj[j]
        kind = R.att_kind[j]
        for a in range(3):
            R.att_F[j, a] = F[n, a]
            for b in range(3):
                Mi[a, b] = (mass[n] + am[n] if a == b else 0.0) - am[n] * q[n, a] * q[n, b]
        k = R.body_row[o] if kind == 2 else R.rod_row[o]
        for c in range(3):
            d[c] = r[n, c] - r[k, c]
        if kind == 2:
            F6 = R.body_F6[o]
            M6 = R.body_M6[o]
        else:
            F6 = R.rod_F6[o]
            M6 = R.rod_M6[o]
            nn = R.rod_ptr[o] + (0 if kind == 0 else int(R.rod_p[o, 7]))
            for c in range(3):
                R.node_F[nn, c] += F[n, c]
        if kind != 2:
            _accum(F6, M6, F[n], Mi, d)
    for b in range(nb):
        k = R.body_row[b]
        F6 = R.body_F6[b]
        M6 = R.body_M6[b]
        Rm = np.empty((3, 3))
        for c in range(3):
            Rm[c, 0], Rm[c, 2] = r[k + 1, c], r[k + 2, c]
        _cross(r[k + 2], r[k + 1], t)
        for c in range(3):
            Rm[c, 1] = t[c]
        # the body's own 6x6 mass in world axes (block-wise R M R^T), weight and buoyancy at
        # its CG, and its drag on (U - v, -w) with the six CdA
        p = R.body_p[b]
        RR = np.zeros((6, 6))
        RR[:3, :3] = Rm
        RR[3:, 3:] = Rm
        M6[:, :] = RR @ R.body_M0[b] @ RR.T
        F6[:] = 0.0
        fz = rho * g * p[1] - p[0] * g
        cg = Rm @ p[2:5]
        F6[2] = fz
        F6[3] = cg[1] * fz
        F6[4] = -cg[0] * fz
        wb = R.body_w[b]
        for c in range(6):
            u = U[c] - v[k, c] if c < 3 else -wb[c - 3]
            F6[c] += 0.5 * rho * p[5 + c] * abs(u) * u
        # the inertial forces of the body's own rotation: m w x (w x c) at its CG and the
        # gyroscopic moment w x (I_cg w) (I_cg: its inertia about the CG in world axes)
        _cross(wb, cg, t)
        fc = np.empty(3)
        _cross(wb, t, fc)
        fc *= p[0]
        Icg = Rm @ np.diag(R.body_p[b, 11:14]) @ Rm.T
        h = Icg @ wb
        gm = np.empty(3)
        _cross(wb, h, gm)
        mc = np.empty(3)
        _cross(cg, fc, mc)
        for c in range(3):
            F6[c] -= fc[c]
            F6[3 + c] -= mc[c] + gm[c]
    for j in range(R.att_node.shape[0]):
        if R.att_kind[j] == 2:
            n = R.att_node[j]
            o = R.att_obj[j]
            k = R.body_row[o]
            for a in range(3):
                for b in range(3):
                    Mi[a, b] = (mass[n] + am[n] if a == b else 0.0) - am[n] * q[n, a] * q[n, b]
            for c in range(3):
                d[c] = r[n, c] - r[k, c]
            _accum(R.body_F6[o], R.body_M6[o], F[n], Mi, d)
    for i in range(nr):
        b = R.rod_body[i]
        if b >= 0 and R.rod_kind[i] == 0:
            k = R.rod_row[i]
            kb = R.body_row[b]
            for c in range(3):
                d[c] = r[k, c] - r[kb, c]
            F6 = R.body_F6[b]
            # the rod's loads less its inertial forces turning with the body: those of its
            # nodes about end A and of its whole mass with end A about the reference point
            wb = R.body_w[b]
            _cross(wb, d, t)
            bias = np.zeros(6)
            _cross(wb, t, bias[:3])
            f = R.rod_F6[i] - R.rod_C6[i] - R.rod_M6[i] @ bias
            for c in range(3):
                F6[c] += f[c]
            F6[3] += f[3] + d[1] * f[2] - d[2] * f[1]
            F6[4] += f[4] + d[2] * f[0] - d[0] * f[2]
            F6[5] += f[5] + d[0] * f[1] - d[1] * f[0]
            shift6(R.rod_M6[i], d, R.body_M6[b])
        elif b >= 0 and R.rod_kind[i] == 2:
            _pinned_on_body(i, b, r, R)
    al = np.empty(3)
    a3 = np.empty(3)
    alpha = np.zeros((nb, 3))
    for b in range(nb):
        k = R.body_row[b]
        if R.body_kind[b] == 1:
            a6 = np.linalg.solve(R.body_M6[b], R.body_F6[b])
        else:
            a6 = np.zeros(6)
        for c in range(3):
            acc[k, c] = a6[c]
            alpha[b, c] = a6[3 + c]
        _axis_acc(alpha[b], R.body_w[b], r[k + 1], acc[k + 1])
        _axis_acc(alpha[b], R.body_w[b], r[k + 2], acc[k + 2])
    for i in range(nr):
        k = R.rod_row[i]
        kind = R.rod_kind[i]
        b = R.rod_body[i]
        w = R.rod_w[i]
        if kind == 1:
            a6 = np.linalg.solve(R.rod_M6[i], R.rod_F6[i] - R.rod_C6[i])
            for c in range(3):
                acc[k, c] = a6[c]
                al[c] = a6[3 + c]
            _axis_acc(al, w, r[k + 1], acc[k + 1])
            continue
        if b >= 0:                   # end A (and for a rod fixed to it, the axis) on the body
            kb = R.body_row[b]
            for c in range(3):
                d[c] = r[k, c] - r[kb, c]
                a3[c] = acc[kb, c]
            _point_acc(a3, alpha[b], R.body_w[b], d, acc[k])
            if kind == 2 and R.body_kind[b] == 0:     # pinned to a driven body: its motion's
                for c in range(3):                    # acceleration there (rod_aA)
                    acc[k, c] += R.rod_aA[i, c]
        else:
            acc[k, :] = 0.0
        if kind == 2:                # pinned: the rotational block about end A, with the
            # inertial moment of end A's acceleration (on a body: the body's there; driven:
            # rod_aA; a fixed pin: none)
            for c in range(3):
                a3[c] = acc[k, c] if b >= 0 else R.rod_aA[i, c]
            for c in range(3):
                t[c] = R.rod_F6[i, 3 + c] - R.rod_C6[i, 3 + c] - (
                    R.rod_M6[i, 3 + c, 0] * a3[0] + R.rod_M6[i, 3 + c, 1] * a3[1]
                    + R.rod_M6[i, 3 + c, 2] * a3[2])
            al[:] = np.linalg.solve(R.rod_M6[i, 3:, 3:].copy(), t)
            _axis_acc(al, w, r[k + 1], acc[k + 1])
        elif b >= 0:
            _axis_acc(alpha[b], R.body_w[b], r[k + 1], acc[k + 1])
        else:
            acc[k + 1, :] = 0.0
    for j in range(R.att_node.shape[0]):
        n = R.att_node[j]
        o = R.att_obj[j]
        if R.att_kind[j] == 2:
            k = R.body_row[o]
            al[:] = alpha[o]
            wv = R.body_w[o]
        else:
            k = R.rod_row[o]
            _cross(r[k + 1], acc[k + 1], al)     # alpha normal to the axis
            wv = R.rod_w[o]
        for c in range(3):
            d[c] = r[n, c] - r[k, c]
            a3[c] = acc[k, c]
        _point_acc(a3, al, wv, d, acc[n])


@njit(cache=True)
def _accum(F6, M6, f, Mi, d):
    """Add a point force f and a 3x3 point mass Mi at offset d to F6, M6 (about the point)."""
    _add_force(F6, f, d)
    _add_mass3(M6, Mi, d)


@njit(cache=True)
def _add_force(F6, f, d):
    """Add a point force f at offset d to the force and moment F6 (about the point)."""
    F6[0] += f[0]
    F6[1] += f[1]
    F6[2] += f[2]
    F6[3] += d[1] * f[2] - d[2] * f[1]
    F6[4] += d[2] * f[0] - d[0] * f[2]
    F6[5] += d[0] * f[1] - d[1] * f[0]


@njit(cache=True)
def _pinned_on_body(i, b, r, R):
    """Add rod ``i``, pinned by end A to body ``b``, to the body's force and mass: its own
    rotation eliminated (the rod's rotational equations M_rr alpha + M_rt a_A = F_r - C_r about
    the pin, with rod_M6 = [[M_tt, M_tr], [M_rt, M_rr]] about end A), the body feels at the pin
    the force F_t - C_t - M_tr M_rr^-1 (F_r - C_r) and the 3x3 mass
    M_tt - M_tr M_rr^-1 M_rt (no moment: a pin carries none), less that mass times the
    pin's centripetal acceleration w x (w x d) with the body; :func:`rigid_accel` then turns
    the rod with the pin's acceleration."""
    k = R.rod_row[i]
    kb = R.body_row[b]
    M6 = R.rod_M6[i]
    rhs = np.empty((3, 4))
    for a in range(3):
        rhs[a, 0] = R.rod_F6[i, 3 + a] - R.rod_C6[i, 3 + a]
        for c in range(3):
            rhs[a, 1 + c] = M6[3 + a, c]
    X = np.linalg.solve(M6[3:, 3:].copy(), rhs)
    f = np.empty(3)
    Mi = np.empty((3, 3))
    d = np.empty(3)
    t = np.empty(3)
    cen = np.empty(3)
    for a in range(3):
        f[a] = R.rod_F6[i, a] - R.rod_C6[i, a]
        for c in range(3):
            f[a] -= M6[a, 3 + c] * X[c, 0]
            Mi[a, c] = M6[a, c]
            for e in range(3):
                Mi[a, c] -= M6[a, 3 + e] * X[e, 1 + c]
        d[a] = r[k, a] - r[kb, a]
    wb = R.body_w[b]
    _cross(wb, d, t)
    _cross(wb, t, cen)
    for a in range(3):
        f[a] -= Mi[a, 0] * cen[0] + Mi[a, 1] * cen[1] + Mi[a, 2] * cen[2]
    _accum(R.body_F6[b], R.body_M6[b], f, Mi, d)
