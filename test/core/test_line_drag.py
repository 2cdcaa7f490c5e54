"""Morison drag on the lines (thesis eqs. 4.9-4.10) against the closed-form Morison force.

The review of issue 9 found that drag evaluated at the segment midpoints (on the mean velocity
of the two end nodes) leaves the node-to-node zigzag mode undamped; these tests hold the drag of
each node to -1/2 rho Cd D L_i |u| u on its own velocity, L_i being the line length it lumps.
"""
import math

import numpy as np
import pytest

from mooring_ros.core.line import LineSet
from support import load

RHO = 1000.0


def _straight_line(n_seg=10):
    """An ECN chain laid out straight, unstretched and horizontal at mid depth (no seabed)."""
    cfg = load("ecn_conf1").with_seabed(stiffness=0.0, damping=0.0, friction_tangential=0.0,
                                        friction_normal=0.0).with_segments(n_seg)
    lines = LineSet(cfg)
    ln = cfg.lines[0]
    r = np.zeros((lines.n_nodes, 3))
    r[:, 0] = np.linspace(0.0, ln.length, lines.n_nodes)
    r[:, 2] = -2.5
    return cfg, lines, r, ln


def test_zigzag_mode_is_damped_by_the_normal_drag_of_each_node():
    cfg, lines, r, ln = _straight_line()
    u = 0.2
    v = np.zeros_like(r)
    v[:, 2] = u * (-1.0) ** np.arange(lines.n_nodes)      # neighbours in opposite directions
    F = lines.forces(r, v, friction=False)[0]
    l0 = ln.length / ln.segments
    L = np.full(lines.n_nodes, l0)
    L[[0, -1]] = 0.5 * l0
    t = ln.type
    drag = -0.5 * RHO * t.Cdn * t.diameter * L * np.abs(v[:, 2]) * v[:, 2]
    expected_z = lines.weight[:, 2] + drag
    assert np.allclose(F[:, 2], expected_z, rtol=1e-9, atol=1e-12)
    assert np.allclose(F[:, :2], 0.0, atol=1e-8)   # round-off strain only
    # the drag takes energy out of the mode at every node
    assert np.all((F[:, 2] - lines.weight[:, 2]) * v[:, 2] < 0.0)


@pytest.mark.parametrize("angle", [0.0, 0.4, math.pi / 2])
def test_rigid_translation_gets_the_morison_drag_of_the_whole_line(angle):
    """Tangential and normal drag of a line moving as a whole at ``angle`` to its axis."""
    cfg, lines, r, ln = _straight_line(8)
    U = 0.3
    v = np.zeros_like(r)
    v[:, 0] = U * math.cos(angle)
    v[:, 2] = U * math.sin(angle)
    F = lines.forces(r, v, friction=False)[0] - lines.weight
    t = ln.type
    ut, un = -U * math.cos(angle), -U * math.sin(angle)
    fx = 0.5 * RHO * t.Cdt * t.diameter * ln.length * abs(ut) * ut
    fz = 0.5 * RHO * t.Cdn * t.diameter * ln.length * abs(un) * un
    assert F[:, 0].sum() == pytest.approx(fx, rel=1e-9, abs=1e-12)
    assert F[:, 2].sum() == pytest.approx(fz, rel=1e-9, abs=1e-12)
