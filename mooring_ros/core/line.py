"""Lumped-mass lines: the nodal forces and accelerations of all lines at once.

All nodes of all lines live in one ``(N, 3)`` position array and one velocity array; line ``j``
owns the contiguous rows ``first[j] .. last[j]``, its anchor is row ``first[j]`` and its
fairlead row ``last[j]``. Segment ``k`` joins rows ``a[k]`` and ``a[k] + 1``. This class holds
the constant per-segment and per-node properties; the forces are computed over all of them at
once by the compiled kernel :func:`mooring_ros.core.kernel.nodal_forces`: no Python loop per
node in the hot path.

Physics (thesis Chapter 4), per segment of unstretched length l0 and stretched length l:
- strain eps = l / l0 - 1 (eq. 4.4) and tension T = EA eps (eq. 4.5); with ``compression`` off
  (the default, as real chain) a shortened segment carries no elastic force;
- stiffness-proportional Rayleigh damping T_d = beta EA d(eps)/dt (eq. 4.6);
- submerged weight gamma_r g per unit unstretched length (eqs. 4.7-4.8), lumped half to each node;
- Morison tangential and normal drag on the relative water velocity (current + waves - node),
  with the (1 + eps) factor (eqs. 4.9-4.10), evaluated at each node on its own velocity and
  tangent over half of each adjacent segment (as MoorDyn does; at the midpoints it would not
  damp the zigzag mode), and the fluid inertia (Froude-Krylov plus normal added mass) of the
  waves' acceleration; nodes above the free surface have neither, nor buoyancy nor added mass
  (faded over the node's size). The fluid state at the nodes (``fluid_U``, ``fluid_A``,
  ``fluid_eta``) is set by the system from its :class:`~mooring_ros.core.waves.Sea`;
- normal added mass C4 (1 + eps) (eq. 4.11), giving per node a 3x3 block
  M_i = m_i I + a_i (I - q q^T) of the block-diagonal mass matrix (section 4.4.1), inverted in
  closed form;
- seabed contact and friction from :mod:`mooring_ros.core.seabed` (eqs. 4.80-4.86).
Accelerations follow eq. 4.87: X'' = M^-1 (F - C X' - K X).
"""
from __future__ import annotations

import math
import time

import numpy as np
from numba import njit

from .config import MooringConfig
from . import kernel
from . import line_tables
from . import viscoelastic
from .seabed import SeabedModel
from .statics import StaticsError


class LineSet:
    """Discretised lines of one mooring system, with their constant per-segment properties.

    Network topology (:mod:`mooring_ros.core.network`): every line keeps its own contiguous
    nodes, its end A at row ``first[j]`` and end B at ``last[j]``. An end on a fixed point is a
    ``fixed`` node, an end on a body or coupled point a ``moving`` node (prescribed on the
    Hermite path), an end on a free point a member of that point's group: the members of a group
    are integrated as one node (one acceleration from the sum of their forces and mass blocks
    plus the point's own mass, added mass, buoyancy and drag). Released ends (line failure)
    become free nodes of their own.
    """

    #: called with a status line during a static solve that takes longer than a second
    progress = None
    #: the rods and free bodies moving with the lines (kernel.RigidArrays), None: none
    rigid = None

    def __init__(self, cfg: MooringConfig):
        env = cfg.environment
        self.cfg = cfg
        nseg = np.array([ln.segments for ln in cfg.lines])
        self.first = np.concatenate([[0], np.cumsum(nseg + 1)[:-1]])
        self.last = self.first + nseg
        self.first_seg = np.concatenate([[0], np.cumsum(nseg)[:-1]]).astype(np.int64)
        self.n_nodes = int(np.sum(nseg + 1))
        self.n_lines = len(cfg.lines)
        self.a = np.concatenate([f + np.arange(n) for f, n in zip(self.first, nseg)])
        self.b = self.a + 1
        seg_line = np.repeat(np.arange(self.n_lines), nseg)
        self.seg_line = seg_line
        self.node_line = np.repeat(np.arange(self.n_lines), nseg + 1)

        def per_seg(fn):
            return np.array([fn(cfg.lines[j]) for j in seg_line], dtype=float)

        self.l0 = per_seg(lambda ln: ln.length / ln.segments)
        self.EA = per_seg(lambda ln: ln.type.EA)
        self.cEA = per_seg(lambda ln: ln.type.rayleigh_beta(ln.length / ln.segments) * ln.type.EA)
        # nonlinear tables (line_tables): EA the first secant (compression), cEA the area the
        # damping table's stress acts on; the stable step from the stiffest tangent
        self.tab, self.tab_ptr, self.seg_tab = line_tables.pack(
            [cfg.lines[j].type for j in seg_line])
        self.EA_stiffest = self.EA
        ei = per_seg(lambda ln: ln.type.EI)
        self.EI = ei if np.any(ei > 0.0) else np.zeros(0)       # bending (kernel.bending)
        if len(self.seg_tab):
            st = [cfg.lines[j].type for j in seg_line]
            self.EA = np.array([line_tables.first_secant(t.EA_table) if t.EA_table else t.EA
                                for t in st])
            self.EA_stiffest = np.array([max(t.EA, line_tables.stiffest(t.EA_table))
                                         if t.EA_table else t.EA for t in st])
            self.cEA = np.where(self.seg_tab[:, 1] >= 0, np.array(
                [math.pi * t.diameter ** 2 / 4.0 for t in st]), self.cEA)
        self.vis = viscoelastic.pack([cfg.lines[j].type for j in seg_line], self.n_nodes,
                                     self.cEA)          # (kernel.visco; no rows: none)
        self.n_vis = viscoelastic.n_rows(self.vis)
        if self.n_vis:
            self.EA_stiffest = np.maximum(self.EA_stiffest, self.vis[:, 8])
        self.C2 = per_seg(lambda ln: 0.5 * ln.type.Cdt * ln.type.diameter * env.rho_w)   # eq. 4.9
        self.C3 = per_seg(lambda ln: 0.5 * ln.type.Cdn * ln.type.diameter * env.rho_w)   # eq. 4.10
        self.C4 = per_seg(lambda ln: ln.type.Cmn * math.pi * ln.type.diameter ** 2 / 4 * env.rho_w)
        self.compression = per_seg(lambda ln: 1.0 if ln.type.compression else 0.0) > 0.5
        self.a = np.ascontiguousarray(self.a, dtype=np.int64)
        gamma = per_seg(lambda ln: ln.type.mass_per_length)
        gamma_r = per_seg(lambda ln: ln.type.submerged_mass_per_length(env.rho_w))
        self.gamma = gamma
        self.w_seg = gamma_r * env.g                               # submerged weight, N/m
        self.diameter_seg = per_seg(lambda ln: ln.type.diameter)

        self.mass = self._lump(gamma * self.l0)                    # kg per node
        self.length_node = self._lump(self.l0)                     # Lf of eq. 4.85, m
        self.weight = np.zeros((self.n_nodes, 3))
        self.weight[:, 2] = -self._lump(self.w_seg * self.l0)      # eq. 4.7, N (submerged)
        self.w_air = -self._lump(gamma * self.l0) * env.g          # weight in air
        self.buoy = self.weight[:, 2] - self.w_air                 # buoyancy when submerged
        self.dsub = np.array([cfg.lines[j].type.diameter for j in self.node_line])
        self.rhoV = self.buoy / env.g                              # rho_w V per node, kg
        self.fluid_U = np.zeros((self.n_nodes, 3))                 # fluid velocity, m/s
        self.fluid_U[:] = np.asarray(env.current, dtype=float)
        self.fluid_A = np.zeros((self.n_nodes, 3))                 # fluid acceleration, m/s^2
        self.fluid_eta = np.zeros(self.n_nodes)                    # free surface above, m
        self.anchors = self.first.copy()
        self.fairleads = self.last.copy()
        self._topology(cfg)
        w_node = self._lump(self.w_seg * self.l0) / np.maximum(self.length_node, 1e-300)
        self.seabed_cfg = cfg.seabed
        self.seabed = SeabedModel(cfg.seabed, -env.depth, self.length_node, w_node,
                                  self.free, self.dsub)

    def _topology(self, cfg: MooringConfig) -> None:
        """End nodes by point kind: fixed, moving (body/coupled), free-point groups."""
        env = cfg.environment
        points = {p.name: p for p in cfg.points}
        self.bodies = [b.name for b in cfg.bodies]
        self.coupled_points = [p.name for p in cfg.points if p.kind == "coupled"]
        self.free_points = [p.name for p in cfg.points if p.kind == "free"]
        self.end_nodes = np.empty(2 * self.n_lines, dtype=np.int64)    # A0, B0, A1, B1, ...
        self.end_point = []
        fixed, fixed_pos, moving, moving_body, moving_local = [], [], [], [], []
        members = {name: [] for name in self.free_points}
        for j, ln in enumerate(cfg.lines):
            # a classic line's own coordinates win (configs edited with dataclasses.replace)
            for k, (node, pname, own) in enumerate(((self.first[j], ln.end_a, ln.anchor),
                                                    (self.last[j], ln.end_b, ln.fairlead))):
                self.end_nodes[2 * j + k] = node
                self.end_point.append(pname)
                p = points[pname]
                pos = own if own is not None else p.position
                if p.kind == "fixed":
                    fixed.append(node)
                    fixed_pos.append(pos)
                elif p.kind == "body":
                    moving.append(node)
                    moving_body.append(self.bodies.index(p.body))
                    moving_local.append(pos)
                elif p.kind == "coupled":
                    moving.append(node)
                    moving_body.append(-1 - self.coupled_points.index(pname))
                    moving_local.append(p.position)
                else:
                    members[pname].append(node)
        self.fixed = np.array(fixed, dtype=np.int64)
        self.fixed_pos = np.array(fixed_pos, dtype=float).reshape(-1, 3)
        self.moving = np.array(moving, dtype=np.int64)
        self.moving_body = np.array(moving_body, dtype=np.int64)   # body index, or -1 - coupled
        self.moving_local = np.array(moving_local, dtype=float).reshape(-1, 3)
        self.free = np.ones(self.n_nodes, dtype=bool)
        self.free[self.fixed] = False
        self.free[self.moving] = False
        # groups: free points (their own loads) and, after failures, released bundles
        self.groups = [list(members[name]) for name in self.free_points]
        # (mass, added mass, weight in air, buoyancy, size, fluid inertia rho V (1 + Ca))
        self.group_loads = []
        for name in self.free_points:
            p = points[name]
            self.group_loads.append((p.mass, p.Ca * env.rho_w * p.volume, -p.mass * env.g,
                                     env.rho_w * env.g * p.volume,
                                     (6.0 * p.volume / math.pi) ** (1 / 3),
                                     (1.0 + p.Ca) * env.rho_w * p.volume))
        self._group_cda = [0.5 * env.rho_w * points[n].CdA for n in self.free_points]
        self._w_air_line = self.w_air.copy()
        self._buoy_line = self.buoy.copy()
        self._dsub_line = self.dsub.copy()
        self._build_groups()

    def _build_groups(self) -> None:
        """Group arrays for the kernel; each group's own loads on its first node."""
        self.grp = np.full(self.n_nodes, -1, dtype=np.int64)
        self.w_air = self._w_air_line.copy()
        self.buoy = self._buoy_line.copy()
        self.dsub = self._dsub_line.copy()
        ptr, nodes, g_mass, g_load = [0], [], [], []
        for g, ms in enumerate(self.groups):
            self.grp[ms] = g
            nodes += ms
            ptr.append(len(nodes))
            m, ma, wa, b, size, fi = self.group_loads[g]
            g_mass.append(m + ma)
            g_load.append((wa, b, size, self._group_cda[g], fi))
        self.g_ptr = np.array(ptr, dtype=np.int64)
        self.g_nodes = np.array(nodes, dtype=np.int64)
        self.g_mass = np.array(g_mass, dtype=float)
        self.g_load = np.array(g_load, dtype=float).reshape(-1, 5)
        self.Fg = np.zeros((len(self.groups), 3))
        self.weight[:, 2] = self.w_air + self.buoy
        self._wz = None

    def release(self, ends: list[tuple[int, int]]) -> None:
        """Line failure: the ends ``(line j, 0 for A / 1 for B)`` leave their point. One end
        becomes a free node; several stay joined by a new massless free point (as MoorDyn)."""
        nodes = [int(self.end_nodes[2 * j + e]) for j, e in ends]
        keep = ~np.isin(self.fixed, nodes)
        self.fixed, self.fixed_pos = self.fixed[keep], self.fixed_pos[keep]
        keep = ~np.isin(self.moving, nodes)
        self.moving, self.moving_body = self.moving[keep], self.moving_body[keep]
        self.moving_local = self.moving_local[keep]
        for ms in self.groups:
            ms[:] = [n for n in ms if n not in nodes]
        if len(nodes) > 1:
            self.groups.append(nodes)
            self.group_loads.append((0.0, 0.0, 0.0, 0.0, 0.0, 0.0))
            self._group_cda.append(0.0)
        self.free[nodes] = True
        self.seabed.free = self.free
        self._build_groups()

    def _lump(self, seg_values: np.ndarray) -> np.ndarray:
        """Half of each segment's quantity to each of its two nodes."""
        out = np.zeros(self.n_nodes)
        out[self.a] += 0.5 * seg_values
        out[self.b] += 0.5 * seg_values
        return out

    def modes(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """(omega, zeta) per segment of the fastest modes, which bound the stable time step.

        - the axial mode of a segment, omega = 2 c / l0 with c = sqrt(EA / gamma) the element
          wave speed, stiffened by the stick-friction springs (K_f / gamma) and damped by the
          Rayleigh term (zeta = beta omega / 2, eq. 4.6);
        - the vertical seabed spring-damper of a resting node (eq. 4.82), omega^2 = Ksc / gamma,
          zeta = Dsc / (2 sqrt(Ksc gamma)), which for a heavily damped seabed is the tighter one.
        """
        sb = self.seabed_cfg
        K = sb.stiffness + sb.stiffness_per_area * self.diameter_seg
        D = sb.damping + sb.damping_per_area * self.diameter_seg
        kf = 0.0
        if sb.has_friction and sb.friction_model != "moordyn":
            kf = sb.friction_stiffness if sb.friction_stiffness > 0.0 else 100.0 * K
        omega = np.sqrt(4.0 * self.EA_stiffest / (self.gamma * self.l0 ** 2) + kf / self.gamma)
        beta = self.cEA / self.EA
        if len(self.vis):         # viscoelastic (kernel.visco): EA_d, its dashpots in series
            beta = viscoelastic.fast_beta(self.vis, beta)
        modes = [(omega, 0.5 * beta * omega)]
        if len(self.vis):         # ... and the static branch's relaxation, as a mode
            modes.append((np.maximum(viscoelastic.relaxation_rate(self.vis, len(self.l0)),
                                     1e-300), np.zeros_like(self.l0)))
        if len(self.EI):          # the bending zigzag mode, omega^2 = 16 EI / (gamma l0^4)
            modes.append((4.0 * np.sqrt(self.EI / self.gamma) / self.l0 ** 2,
                          np.zeros_like(self.l0)))
        if sb.has_contact:
            ws = np.sqrt(K / self.gamma)
            modes.append((ws, D / (2.0 * np.sqrt(np.maximum(K, 1e-300) * self.gamma))))
            if sb.has_friction and sb.friction_model == "moordyn":
                # MoorDyn's friction damper mu c_f per node (mu c_f / l0 per length) on the
                # resting node's spring: its explicit bound 2 m / c, conservatively
                c = sb.friction_normal * sb.friction_damping / self.l0
                modes.append((ws, c / (2.0 * np.sqrt(np.maximum(K, 1e-300) * self.gamma))))
        return modes

    def _buffers(self):
        if not hasattr(self, "_buf"):
            self._buf = kernel.empty_like_nodes(self.n_nodes, len(self.l0))
            self._acc = np.zeros((self.n_nodes, 3))
            self._ct, self._cn = np.zeros(self.n_nodes), np.zeros(self.n_nodes)   # drag scratch
            self._every = np.arange(self.n_nodes, dtype=np.int64)     # kernel's sel: all nodes
        if getattr(self, "_wz", None) is None:
            self._wz = np.ascontiguousarray(self.w_air)
            self._buoy = np.ascontiguousarray(self.buoy)
        return self._buf

    def _evaluate(self, r: np.ndarray, v: np.ndarray, friction: bool):
        F, am, q, T, f_bed, th, fmax_t, fmax_n, on = self._buffers()
        sb = self.seabed
        kernel.nodal_forces(r, v, self.a, self.l0, self.EA, self.cEA, self.C2, self.C3,
                            self.C4, self.compression, self._wz, self._buoy, self.dsub,
                            self.fluid_U, self.fluid_A, self.fluid_eta, self.rhoV, sb.Lf,
                            sb.z_contact, sb.K, sb.D, self.free,
                            friction and sb.friction, sb.Kf, sb.Cft, sb.Cfn, sb.p0, self.g_ptr,
                            self.g_nodes, self.g_load, F, am, q, T, f_bed, th, fmax_t, fmax_n,
                            on, self.Fg, self._ct, self._cn, self._every, sb.bed, self.tab,
                            self.tab_ptr, self.seg_tab, self.EI, self.vis)
        return F, am, q, T

    def kernel_args(self) -> kernel.LineArrays:
        """The lines' arrays by name for the compiled kernel (:class:`kernel.LineArrays`),
        built once and again when an array in it has been replaced (a failure regroups the
        nodes, a seabed reset)."""
        F, am, q, T, f_bed, th, fmax_t, fmax_n, on = self._buffers()
        sb = self.seabed
        key = (self._wz, sb.p0, self.free, self._buoy)
        if getattr(self, "_kargs", None) is None or any(
                x is not y for x, y in zip(key, self._kargs_key)):
            self._kargs_key = key
            self._kargs = kernel.new_line_arrays(
                self.a, self.l0, self.EA, self.cEA, self.C2, self.C3, self.C4,
                self.compression, self._wz, self.fluid_U, sb.Lf, sb.z_contact, sb.K, sb.D,
                self.free, bool(sb.friction), sb.Kf, float(sb.Cft), float(sb.Cfn), sb.p0, F,
                am, q, T, f_bed, th, fmax_t, fmax_n, on, self.mass, self._ct, self._cn,
                self._every, self._buoy, self.dsub, self.grp, self.g_ptr, self.g_nodes,
                self.g_load, self.g_mass, self.Fg, self.fluid_A, self.fluid_eta, self.rhoV,
                sb.bed, self.tab, self.tab_ptr, self.seg_tab, self.EI, self.rigid, self.vis)
        return self._kargs

    def _banded_step(self, r, F, residual, free, reg: float) -> np.ndarray:
        """Newton's step (reg I - J) dx = F with J the residual's Jacobian by finite
        differences: the bending terms (:mod:`.kernel.bending`) tie a node to its second
        neighbours, so J has five block diagonals; nodes five apart share one perturbation."""
        from scipy.sparse import csr_matrix, identity
        from scipy.sparse.linalg import spsolve
        n = self.n_nodes
        h = 1e-7 * float(np.min(self.l0))
        idx = np.arange(n)
        rows, cols, vals = [], [], []
        for c in range(5):
            nodes = idx[(idx % 5 == c) & free]
            if not len(nodes):
                continue
            for a in range(3):
                x = r.copy()
                x[nodes, a] += h
                dF = (residual(x) - F) / h
                for d in (-2, -1, 0, 1, 2):
                    i = nodes + d
                    ok = (i >= 0) & (i < n)
                    i, m = i[ok], nodes[ok]
                    same = self.node_line[i] == self.node_line[m]
                    i, m = i[same], m[same]
                    for b in range(3):
                        rows.append(3 * i + b)
                        cols.append(3 * m + a)
                        vals.append(dF[i, b])
        J = csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                       shape=(3 * n, 3 * n))
        dof = np.repeat(free, 3)
        A = (reg * identity(3 * n, format="csr") - J)[dof][:, dof]
        step = np.zeros(3 * n)
        step[dof] = spsolve(A.tocsc(), F.reshape(-1)[dof])
        return step.reshape(n, 3)

    def _jacobian_EA(self, r: np.ndarray) -> np.ndarray:
        """The segments' EA for the static Jacobian: a stiffness table's secant T(eps) / eps at
        the segment's strain (exact geometric stiffness, approximate material one)."""
        if not len(self.seg_tab) or not np.any(self.seg_tab[:, 0] >= 0):
            return self.EA
        eps = np.linalg.norm(r[self.b] - r[self.a], axis=1) / self.l0 - 1.0
        out = self.EA.copy()
        for k in np.nonzero((self.seg_tab[:, 0] >= 0) & (eps > 0.0))[0]:
            t = self.seg_tab[k, 0]
            rows = self.tab[self.tab_ptr[t]:self.tab_ptr[t + 1]]
            out[k] = max(float(np.interp(eps[k], rows[:, 0], rows[:, 1])) / eps[k], 1e-9)
        return out

    @property
    def segment_force(self) -> np.ndarray:
        """The segments' axial forces of the kernel's last evaluation (its buffer), N."""
        return self._buffers()[3]

    @property
    def node_acc(self) -> np.ndarray:
        """The kernel's scratch for the nodes' accelerations (N, 3)."""
        self._buffers()
        return self._acc

    def __getstate__(self):
        """For a copy (MooringSystem.snapshot): the kernel's view of the arrays is built again
        from the copied arrays (it refers to these, it cannot be copied)."""
        state = self.__dict__.copy()
        state.pop("_kargs", None)
        state.pop("_kargs_key", None)
        return state

    def fluid_at(self, tau: float, kin) -> None:
        """Set the fluid state at the nodes at time tau from a waves.NodeKinematics window."""
        kernel.fluid_at(tau, kin.coef, kin.t0, max(kin.t1 - kin.t0, 1e-300), self.fluid_U,
                        self.fluid_A, self.fluid_eta)

    def forces(self, r: np.ndarray, v: np.ndarray, friction: bool = True
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Nodal forces for positions ``r`` and velocities ``v`` (both (N, 3)), as copies.

        Returns (force (N, 3), added-mass coefficient a_i (N,), node tangent q (N, 3),
        segment axial force (S,)). The physics is :func:`mooring_ros.core.kernel.nodal_forces`.
        """
        return tuple(x.copy() for x in self._evaluate(r, v, friction))

    def net_forces(self, r: np.ndarray, v: np.ndarray, tau: float | None = None,
                   kin=None) -> np.ndarray:
        """The net force on every node at (r, v) without its inertia, (N, 3) (a copy): the
        adjacent segments' tensions with damping, the node's wet weight, fluid loads and seabed
        force, MoorDyn's ``Fnet`` of a line node (its ``FAIRTEN``/``ANCHTEN`` are the end
        nodes' magnitudes). With ``kin`` the fluid is set at sea time ``tau`` first. The
        kernel's buffers and the fluid at the nodes are left as they were (the scheme's last
        evaluation)."""
        keep = list(self._buffers()) + [self._ct, self._cn, self.Fg, self.fluid_U,
                                        self.fluid_A, self.fluid_eta]
        saved = [a.copy() for a in keep]
        try:
            if kin is not None:
                self.fluid_at(tau, kin)
            return self._evaluate(r, v, True)[0].copy()
        finally:
            for a, b in zip(keep, saved):
                a[...] = b

    def accelerations(self, r: np.ndarray, v: np.ndarray, friction: bool = True) -> np.ndarray:
        """Nodal accelerations (eq. 4.87); rows of the anchors and fairleads are zero
        (``friction`` False: without the seabed friction)."""
        F, am, q, _ = self._evaluate(r, v, friction)
        acc = np.empty_like(r)
        kernel.solve_mass(F, am, q, self.mass, self.free, self.grp, self.g_ptr, self.g_nodes,
                          self.g_mass, self.Fg, acc, self._every)
        return acc

    def commit(self, r: np.ndarray, v: np.ndarray | None = None) -> None:
        """After an accepted step: slide saturated stick springs (section 4.4.4).

        The contact, tangent and saturation forces are those of the last evaluation, or, given
        the accepted velocity ``v``, evaluated at the accepted state (r, v) itself: a scheme
        whose last stage is a trial state (RK4, RKN) must not commit from that stage.
        """
        if self.seabed.friction:
            if v is not None:
                self._evaluate(r, v, True)
            _, _, _, _, _, th, fmax_t, fmax_n, on = self._buffers()
            kernel.commit_friction(r, self.seabed.p0, th, fmax_t, fmax_n, on, self.seabed.Kf,
                                   self.seabed.Lf)

    def static_equilibrium(self, r: np.ndarray, max_iter: int = 60) -> np.ndarray:
        """Equilibrium of the discretised lines (no friction preload), from a nearby shape ``r``.

        The analytic catenary (its nodes at the right arc lengths) is not an equilibrium of the
        lumped-mass model: a chord is shorter than its arc by about l0^3 kappa^2 / 24, which for
        stiff chain exceeds the elastic stretch and would start the run with a slack jerk. This
        Newton-Raphson (damped Levenberg-Marquardt style) solves F(X) = 0 of eq. 4.64 at rest.
        The Jacobian is block tridiagonal, analytic (:func:`kernel.static_jacobian`), and solved
        by block Thomas elimination: O(N) per iteration, compiled.
        """
        saved = self.compression
        self.compression = np.ones_like(saved)   # a smooth residual, where the lines are taut
        try:
            x = self._newton_static(r.copy(), max_iter)
        finally:
            self.compression = saved
        d = x[self.b] - x[self.a]
        strain = np.sqrt(np.einsum("ij,ij->i", d, d)) / self.l0 - 1.0
        if np.any((strain < -1e-9) & ~saved):
            # a slack line leans on segments in compression there (a strut): solve it again
            # with the lines as they are, from the given shape
            x = self._newton_static(r.copy(), max_iter)
        return x

    def _newton_static(self, r: np.ndarray, max_iter: int) -> np.ndarray:
        free = self.free
        scale = max(float(np.max(np.abs(self.weight[:, 2]))), 1e-12)
        tol = 1e-8 * scale           # aimed at, or the round-off floor of the forces below
        # ...or converged in position: the last correction below 1e-7 of a segment with the
        # force residual small against a node's weight (touchdown switches can stall Newton
        # at a residual floor, most on finely divided lines)
        # force round-off of a segment: EA times the relative precision of its length, whose
        # end coordinates carry about 2.2e-16 |r| each
        noise = float(np.max(self.EA / self.l0)) * 2.2e-16 * (float(np.max(np.abs(r))) + 1.0)
        tol = max(tol, 10.0 * noise)
        settled, accept = 1e-7 * float(np.min(self.l0)), 1e-3 * scale
        zero = np.zeros_like(r)

        def residual(x):
            F = self.forces(x, zero, friction=False)[0]
            F[~free] = 0.0
            return F

        F = residual(r)
        norm = float(np.max(np.abs(F)))
        moved = np.inf
        started = time.monotonic()
        for it in range(max_iter + 1):
            if self.progress is not None and time.monotonic() - started > 1.0:
                self.progress(f"static equilibrium of {self.n_nodes} nodes: iteration {it}, "
                              f"largest force residual {norm:.3g} N")
            if norm < tol or (moved < settled and norm < accept):
                self.static_iterations, self.static_residual = it, norm
                return r
            if it == max_iter:
                break
            D = np.empty((self.n_nodes, 3, 3))
            U = np.empty_like(D)
            Lo = np.empty_like(D)
            sb = self.seabed
            kernel.static_jacobian(r, self.a, self.l0, self._jacobian_EA(r), self.compression,
                                   sb.Lf, sb.contact_at(r), sb.K, free, D, U, Lo)
            reg = np.full(self.n_nodes, 1e-12 * max(float(np.max(np.abs(D))), 1e-12))
            if len(self.EI):        # bending couples second neighbours: a banded Jacobian
                step = self._banded_step(r, F, residual, free, reg[0])
            else:
                step = _block_thomas(Lo, D, U, F, reg, free)
            # limit the step to a tenth of a segment (touchdown switches make Newton overshoot)
            big = float(np.max(np.abs(step))) / (0.1 * float(np.min(self.l0)))
            step = step / big if big > 1.0 else step
            moved = float(np.max(np.abs(step)))
            r = r + step
            F = residual(r)
            norm = float(np.max(np.abs(F)))
            if not np.isfinite(norm):
                raise StaticsError("static equilibrium: Newton-Raphson diverged (non-finite "
                                   "residual)")
        n = int(np.argmax(np.max(np.abs(F), axis=1)))
        line = self.cfg.lines[int(self.node_line[n])]
        raise StaticsError(
            f"static equilibrium: Newton-Raphson did not converge in {max_iter} iterations: "
            f"largest force residual {norm:.4g} N at node {n - int(self.first[self.node_line[n]])}"
            f" of line {line.name!r} (tolerance {accept:.3g} N); check the line's length, "
            "segments and seabed, or start from another pose")


@njit(cache=True)
def _inv3(A, out):
    """out = A^-1 for a 3x3 matrix (adjugate over determinant)."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    out[0, 0] = c00 / det
    out[1, 0] = c01 / det
    out[2, 0] = c02 / det
    out[0, 1] = (A[0, 2] * A[2, 1] - A[0, 1] * A[2, 2]) / det
    out[1, 1] = (A[0, 0] * A[2, 2] - A[0, 2] * A[2, 0]) / det
    out[2, 1] = (A[0, 1] * A[2, 0] - A[0, 0] * A[2, 1]) / det
    out[0, 2] = (A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]) / det
    out[1, 2] = (A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]) / det
    out[2, 2] = (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) / det


@njit(cache=True)
def _block_thomas(Lo: np.ndarray, D: np.ndarray, U: np.ndarray, F: np.ndarray,
                  reg: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Solve (reg I - J) dx = F for the block-tridiagonal Jacobian J = (Lo, D, U), in O(N).

    Rows of fixed nodes (anchors, fairleads) are identity rows with a zero right-hand side.
    """
    n = D.shape[0]
    Ainv = np.empty((n, 3, 3))          # inverses of the eliminated diagonal blocks
    dp = np.empty((n, 3))
    Ap = np.empty((3, 3))
    m = np.empty((3, 3))
    for i in range(n):
        for a in range(3):
            for b in range(3):
                Ap[a, b] = ((reg[i] if a == b else 0.0) - D[i, a, b]) if free[i] else \
                    (1.0 if a == b else 0.0)
            dp[i, a] = F[i, a] if free[i] else 0.0
        if i > 0 and free[i]:
            # m = C_i Ainv_{i-1} with C_i = -Lo_i; Ap -= m B_{i-1} with B_{i-1} = -U_{i-1}
            for a in range(3):
                for b in range(3):
                    m[a, b] = -(Lo[i, a, 0] * Ainv[i - 1, 0, b] + Lo[i, a, 1] * Ainv[i - 1, 1, b]
                                + Lo[i, a, 2] * Ainv[i - 1, 2, b])
            if free[i - 1]:
                for a in range(3):
                    for b in range(3):
                        Ap[a, b] += (m[a, 0] * U[i - 1, 0, b] + m[a, 1] * U[i - 1, 1, b]
                                     + m[a, 2] * U[i - 1, 2, b])
            for a in range(3):
                dp[i, a] -= m[a, 0] * dp[i - 1, 0] + m[a, 1] * dp[i - 1, 1] + m[a, 2] * dp[i - 1, 2]
        _inv3(Ap, Ainv[i])
    x = np.empty((n, 3))
    y = np.empty(3)
    for i in range(n - 1, -1, -1):
        for a in range(3):
            y[a] = dp[i, a]
            if i + 1 < n and free[i]:
                # - B_i x_{i+1} with B_i = -U_i
                y[a] += (U[i, a, 0] * x[i + 1, 0] + U[i, a, 1] * x[i + 1, 1]
                         + U[i, a, 2] * x[i + 1, 2])
        for a in range(3):
            x[i, a] = Ainv[i, a, 0] * y[0] + Ainv[i, a, 1] * y[1] + Ainv[i, a, 2] * y[2]
    return x
