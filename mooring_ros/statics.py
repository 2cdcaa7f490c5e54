"""Statics of a mooring system at a platform pose: line tensions and angles, laid lengths, the
6x6 mooring stiffness matrix and offset-tension curves.

Everything comes from the static (quasi-static) solution: one elastic catenary per line with
seabed contact (thesis section 4.4.2, FAST's quasi-static model), through
:class:`~mooring_ros.core.system.MooringSystem` in ``quasi-static`` mode, the same solver as
``simulate --mode quasi-static``.

The stiffness matrix is ``K_ij = -dF_i / dq_j`` by central differences of the static mooring
wrench ``F`` (force, and moment about the platform reference point, world axes) with respect to
the pose coordinates ``q = (x, y, z, roll, pitch, yaw)`` (m, rad; R = Rz Ry Rx). The
translational 3x3 block is the Hessian of the lines' potential energy and so symmetric; the
rotational blocks need not be (the moment of the pretension about the reference point adds
load-dependent terms, and Euler angles are not a conservative parametrisation away from zero).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .core.catenary import CatenaryError
from .core.config import MooringConfig
from .core.kinematics import DOFS, Pose, Twist, fairlead_kinematics
from .core.system import MooringSystem


@dataclass
class LineStatics:
    name: str
    fairlead_tension: float     # N
    anchor_tension: float       # N
    fairlead_angle: float       # line angle below the horizontal at the fairlead, deg
    anchor_angle: float         # line angle above the horizontal at the anchor, deg
    laid_length: float          # unstretched length resting on the seabed, m
    horizontal_tension: float   # HF, N
    vertical_tension: float     # VF at the fairlead, N


class Statics:
    """Static solutions of one config at any pose (a quasi-static MooringSystem reused)."""

    def __init__(self, cfg: MooringConfig):
        self.cfg = cfg
        self.system = MooringSystem(cfg.with_solver(mode="quasi-static"))
        self.names = self.system.names

    def pose(self, q) -> Pose:
        q = np.asarray(q, dtype=float)
        if q.shape != (6,) or not np.all(np.isfinite(q)):
            raise ValueError(f"--pose: needs six finite numbers x y z roll pitch yaw, got "
                             f"{list(np.atleast_1d(q))}")
        return Pose.from_euler(*q)

    def wrench(self, q) -> np.ndarray:
        """Mooring force (N) and moment about the reference point (N m), world axes."""
        self.system.reset()
        out = self.system.step(0.0, self.pose(q))
        return np.concatenate([out.force, out.moment])

    def lines(self, q) -> list[LineStatics]:
        pose = self.pose(q)
        fl, _, _ = fairlead_kinematics(pose, Twist(), self.system.body_fairleads)
        res = []
        for j, name in enumerate(self.names):
            c = self.system.static_line(j, fl[j])
            res.append(LineStatics(
                name=name, fairlead_tension=c.fairlead_tension, anchor_tension=c.anchor_tension,
                fairlead_angle=math.degrees(math.atan2(c.VF, c.HF)),
                anchor_angle=math.degrees(math.atan2(c.VA, c.HA)), laid_length=float(c.LB),
                horizontal_tension=float(c.HF), vertical_tension=float(c.VF)))
        return res

    def stiffness(self, q, dx: float = 1e-3, dth: float = 1e-4) -> np.ndarray:
        """6x6 ``K = -dF/dq`` by central differences (steps ``dx`` m, ``dth`` rad)."""
        q = np.asarray(q, dtype=float)
        K = np.empty((6, 6))
        for j in range(6):
            h = dx if j < 3 else dth
            e = np.zeros(6)
            e[j] = h
            K[:, j] = -(self.wrench(q + e) - self.wrench(q - e)) / (2.0 * h)
        K[K == 0.0] = 0.0      # no negative zeros
        return K

    def sweep(self, q, dof: str, offsets) -> np.ndarray:
        """Fairlead tensions (rows: offsets, columns: lines) and the mooring force along ``dof``
        for offsets of ``dof`` about ``q``; a pose without a static solution gives NaN."""
        if dof not in DOFS:
            raise ValueError(f"--dofs: must be among {', '.join(DOFS)}, got {dof!r}")
        i = DOFS.index(dof)
        rows = []
        for off in offsets:
            p = np.array(q, dtype=float)
            p[i] += off
            try:
                ls = self.lines(p)
                w = self.wrench(p)
                rows.append([ln.fairlead_tension for ln in ls] + [w[i]])
            except (CatenaryError, ValueError):
                rows.append([float("nan")] * (len(self.names) + 1))
        return np.array(rows)
