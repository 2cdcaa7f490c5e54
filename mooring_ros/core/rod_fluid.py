"""The fluid at the rod nodes: the lines' windowed wave kinematics, with MoorDyn's rule above
the surface.

A rod node above the instantaneous free surface can still carry a wetted share of the rod (its
half segments reach below the surface); MoorDyn-C 2.7 (Waves/SpectrumKin.cpp) gives such a
point the kinematics at the surface itself (its Wheeler-stretched depth clipped to zero), where
the lines' sea (:meth:`~.waves.Sea.kinematics`) makes a point above the surface dry. Here the
rod nodes are sampled at (x, y, min(z, eta)): below the surface as the lines, above it at the
surface. The elevation column is eta at the node either way.
"""
from __future__ import annotations

import numpy as np

from .waves import NodeKinematics


class RodKinematics(NodeKinematics):
    """:class:`~.waves.NodeKinematics` of rod nodes, a node above the surface sampled at it."""

    def _sample(self, r: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
        eta = self.sea.elevation(r[:, 0], r[:, 1], tau - self.t_zero)
        p = np.array(r, dtype=float)
        p[:, 2] = np.minimum(p[:, 2], eta)
        return super()._sample(p, tau)


class LineRodKinematics(RodKinematics):
    """One set of windows for the ``n_lines`` line nodes (rows first, sampled as the lines':
    :class:`~.waves.NodeKinematics`) and the rod nodes after them (as :class:`RodKinematics`),
    for a file with lines and rods or bodies (:mod:`.rigid_lines`)."""

    def __init__(self, sea, n_lines: int, n_rod_nodes: int, dt: float, t_zero: float):
        super().__init__(sea, n_lines + n_rod_nodes, dt, t_zero)
        self.n_lines = int(n_lines)

    def _sample(self, r: np.ndarray, tau: float) -> tuple[np.ndarray, np.ndarray]:
        n = self.n_lines
        a = NodeKinematics._sample(self, r[:n], tau)
        b = RodKinematics._sample(self, r[n:], tau)
        return tuple(np.vstack([x, y]) for x, y in zip(a, b))

    def lines(self):
        """The lines' part of the current window (``coef``, ``t0``, ``t1``), as the lines'
        outputs read a window (:meth:`.line.LineSet.fluid_at`)."""
        return _Window(np.ascontiguousarray(self.coef[:, :self.n_lines]), self.t0, self.t1)


class _Window:
    def __init__(self, coef, t0, t1):
        self.coef, self.t0, self.t1 = coef, t0, t1
