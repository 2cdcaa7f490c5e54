"""The line ends' loads of a block's rows from the lines' end segments alone (kernel/tick.py
``end_loads`` with ``first_seg``/``last_seg``, forces.py ``_accel_ends``): a line end's node has
one segment, so its force is the same doubles as the whole pass's (``_accel_sel`` over every
segment). Checked on states in motion: OC4's chains on the seabed, the ECN chain with friction
(stick springs holding), lines of one segment (both ends on one segment), a line with a
nonlinear stiffness table; and the systems where it does not apply (bending, free points)."""
import math

import numpy as np
import pytest
from numba import njit

from mooring_ros.core import config
from mooring_ros.core.kernel.forces import ends_only
from mooring_ros.core.kernel.tick import end_loads
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.system import MooringSystem
from support import load


def _moving(cfg, ticks=60, dt=0.05, amplitude=2.0, period=6.0):
    system = MooringSystem(cfg)
    w = 2 * math.pi / period
    for k in range(ticks):
        t = k * dt
        system.step(t, Pose.from_euler(amplitude * (1 - math.cos(w * t)), 0, 0, 0, 0, 0),
                    Twist(np.array([amplitude * w * math.sin(w * t), 0.0, 0.0]), np.zeros(3)))
    return system


@njit
def _loads(r, v, data, ends, acc_moving, quick):
    data.F[:] = np.nan                      # (nothing of an earlier pass may be read)
    data.T[:] = np.nan
    if quick:
        end_loads(r, v, data, ends.ends, ends.end_row, acc_moving, ends.released, ends.acc,
                  ends.f_end, ends.first_seg, ends.last_seg)
    else:
        end_loads(r, v, data, ends.ends, ends.end_row, acc_moving, ends.released, ends.acc,
                  ends.f_end)
    segs = np.concatenate((ends.first_seg, ends.last_seg))
    acc = np.empty((ends.ends.shape[0], 3))
    for e in range(ends.ends.shape[0]):
        acc[e] = ends.acc[ends.ends[e]]
    return ends.f_end.copy(), data.T[segs].copy(), acc


def _both(system):
    st = system.stepper
    data, ends = st.lines.kernel_args(), st.nodes.ends
    acc_moving = np.random.default_rng(1).normal(size=(len(st.lines.moving), 3))
    return data, [_loads(st.r.copy(), st.v.copy(), data, ends, acc_moving, quick)
                  for quick in (True, False)]


@pytest.mark.parametrize("name,segments", [("oc4_semisubmersible", None), ("ecn_conf1", None),
                                           ("oc4_semisubmersible", 1), ("oc4_semisubmersible", 2),
                                           ("umaine_tlp", None)])
def test_the_ends_alone_give_the_whole_pass_s_doubles(name, segments):
    cfg = load(name)
    if segments:
        cfg = cfg.with_segments(segments)
    data, ((f_q, T_q, a_q), (f_w, T_w, a_w)) = _both(_moving(cfg))
    assert ends_only(data)
    assert np.all(np.isfinite(f_q)) and np.abs(f_q).max() > 1.0
    assert np.array_equal(f_q, f_w) and np.array_equal(T_q, T_w) and np.array_equal(a_q, a_w)


def _chain(lt):
    return config.from_dict({
        "name": "t", "environment": {"g": 9.81, "rho_w": 1025.0, "depth": 50.0},
        "line_types": {"c": dict({"mass_per_length": 100.0, "diameter": 0.1,
                                  "damping_ratio": 0.5}, **lt)},
        "lines": [{"name": "l", "type": "c", "length": 265.0, "segments": 20,
                   "anchor": [-250.0, 0.0, -50.0], "fairlead": [0.0, 0.0, -10.0]}]})


def test_a_table_line_s_ends_alone_give_the_whole_pass_s_doubles():
    system = _moving(_chain({"EA_table": [[0.0, 0.0], [0.01, 1e6], [0.03, 5e6]]}))
    data, ((f_q, T_q, a_q), (f_w, T_w, a_w)) = _both(system)
    assert len(system.stepper.lines.seg_tab) > 0 and ends_only(data)
    assert np.all(np.isfinite(f_q)) and np.abs(f_q).max() > 1.0
    assert np.array_equal(f_q, f_w) and np.array_equal(T_q, T_w) and np.array_equal(a_q, a_w)


def test_not_where_an_end_node_has_more_than_its_segment():
    """Bending (an end node's force has its neighbours' terms) and free points (a point's
    other lines) take the whole pass."""
    assert not ends_only(_moving(_chain({"EA": 5e8, "EI": 1e3}), ticks=2).stepper.lines
                         .kernel_args())
    assert not ends_only(_moving(load("chain_polyester_clump"), ticks=2).stepper.lines
                         .kernel_args())
