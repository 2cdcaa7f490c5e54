"""Static catenary against independent references: the classic inextensible catenary and MoorPy."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from mooring_ros.core import catenary
from support import load

W_ECN = 0.069 * 9.81 * (7850 - 1000) / 7850


def classic_touchdown(XF, ZF, L, w):
    """Inextensible catenary resting on a frictionless seabed: (H, V) at the fairlead."""
    def f(a):
        s = math.sqrt(ZF * ZF + 2 * a * ZF)
        return (L - s) + a * math.asinh(s / a) - XF
    a = brentq(f, 1e-6, 1e6, xtol=1e-14)
    return w * a, w * math.sqrt(ZF * ZF + 2 * a * ZF)


def classic_suspended(XF, ZF, L, w):
    """Inextensible catenary hanging between two points: (H, V) at the upper end."""
    a = brentq(lambda a: 2 * a * math.sinh(XF / (2 * a)) - math.sqrt(L * L - ZF * ZF),
               XF / 1400, 1e7, xtol=1e-14)
    m = math.atanh(ZF / L)
    return w * a, w * a * math.sinh(m + XF / (2 * a))


@pytest.mark.parametrize("XF,ZF,L", [(19.364, 5.0, 21.0), (19.872, 5.0, 21.0), (796.7, 186.0, 835.5)])
def test_touchdown_matches_classic_catenary(XF, ZF, L):
    res = catenary.solve(XF, ZF, L, EA=1e15, W=W_ECN)
    H, V = classic_touchdown(XF, ZF, L, W_ECN)
    assert res.profile_type == "touchdown"
    assert res.HF == pytest.approx(H, rel=1e-6)
    assert res.VF == pytest.approx(V, rel=1e-6)
    assert res.LB == pytest.approx(L - V / W_ECN, rel=1e-6)


@pytest.mark.parametrize("XF,ZF,L", [(15.0, 10.0, 19.0), (100.0, 30.0, 110.0)])
def test_suspended_matches_classic_catenary(XF, ZF, L):
    res = catenary.solve(XF, ZF, L, EA=1e15, W=W_ECN, seabed=False)
    H, V = classic_suspended(XF, ZF, L, W_ECN)
    assert res.profile_type == "suspended"
    assert res.HF == pytest.approx(H, rel=1e-6)
    assert res.VF == pytest.approx(V, rel=1e-6)
    assert res.VF - res.VA == pytest.approx(W_ECN * L, rel=1e-9)   # weight balance


@pytest.mark.parametrize("XF,ZF,L,seabed", [(19.364, 5.0, 21.0, True), (15.0, 10.0, 19.0, False),
                                            (0.0, 171.5, 171.399, True)])
def test_profile_reaches_the_fairlead(XF, ZF, L, seabed):
    res = catenary.solve(XF, ZF, L, EA=3.4e5 if XF else 7.72e9, W=W_ECN, seabed=seabed)
    x, z, T = res.profile(np.array([0.0, L]))
    assert x[-1] == pytest.approx(XF, abs=1e-8 * L)
    assert z[-1] == pytest.approx(ZF, abs=1e-8 * L)
    assert T[-1] == pytest.approx(res.fairlead_tension, rel=1e-9)
    assert T[0] == pytest.approx(res.anchor_tension, rel=1e-9, abs=1e-9)


def test_vertical_taut_tendon_is_elastic_bar_under_weight():
    EA, L, W = 7.72e9, 171.399, 2583.5
    stretch = 0.12
    res = catenary.solve(0.0, L + stretch, L, EA, W)
    assert res.profile_type == "vertical"
    # mean tension of the bar times L / EA is its stretch
    mean_T = 0.5 * (res.VF + res.VA)
    assert mean_T * L / EA == pytest.approx(stretch, rel=1e-9)
    assert res.VF - res.VA == pytest.approx(W * L, rel=1e-12)
    assert res.HF == 0.0


def test_vertical_slack_line_hangs_its_height():
    res = catenary.solve(0.0, 5.0, 21.0, 3.4e5, W_ECN)
    assert res.profile_type == "vertical-slack"
    assert res.VF == pytest.approx(W_ECN * 5.0, rel=1e-4)


def test_static_friction_reduces_anchor_tension():
    res = catenary.solve(19.364, 5.0, 21.0, 3.4e5, W_ECN, CB=0.5)
    assert res.HA == pytest.approx(max(res.HF - 0.5 * W_ECN * res.LB, 0.0), rel=1e-12)
    free = catenary.solve(19.364, 5.0, 21.0, 3.4e5, W_ECN, CB=0.0)
    assert res.fairlead_tension == pytest.approx(free.fairlead_tension, rel=1e-3)
    assert res.anchor_tension < free.anchor_tension


def test_no_solution_gives_reason():
    with pytest.raises(catenary.CatenaryError, match="double back"):
        catenary.solve(5.0, 5.0, 21.0, 3.4e5, W_ECN)
    with pytest.raises(catenary.CatenaryError, match="fairlead must be above the anchor"):
        catenary.solve(19.0, -1.0, 21.0, 3.4e5, W_ECN)
    with pytest.raises(catenary.CatenaryError, match="W must be a positive number"):
        catenary.solve(19.0, 5.0, 21.0, 3.4e5, -1.0)


@pytest.mark.parametrize("name", ["oc4_semisubmersible", "umaine_spar", "umaine_tlp",
                                  "ecn_conf1", "ecn_conf2"])
def test_fairlead_tension_matches_moorpy(name):
    from moorpy.Catenary import catenary as moorpy_catenary
    cfg = load(name)
    env = cfg.environment
    for ln in cfg.lines:
        W = ln.type.submerged_mass_per_length(env.rho_w) * env.g
        XF = math.hypot(ln.fairlead[0] - ln.anchor[0], ln.fairlead[1] - ln.anchor[1])
        ZF = ln.fairlead[2] - ln.anchor[2]
        ours = catenary.solve(XF, ZF, ln.length, ln.type.EA, W)
        fAH, fAV, fBH, fBV, info = moorpy_catenary(XF, ZF, ln.length, ln.type.EA, W, CB=0.0,
                                                   Tol=1e-10, MaxIter=200)
        assert ours.fairlead_tension == pytest.approx(math.hypot(fBH, fBV), rel=1e-2)
        assert ours.fairlead_tension == pytest.approx(math.hypot(fBH, fBV), rel=1e-5)


def test_vertical_slack_profile_hangs_above_the_anchor():
    """Review fix (issue 9): no horizontal span and a laid part: the hanging nodes are straight
    above the anchor and the slack lies on the seabed folded back to the anchor (it used to put
    the hanging part at x = laid length)."""
    res = catenary.solve(0.0, 100.0, 150.0, 1e8, 1000.0)
    assert res.profile_type == "vertical-slack"
    s = np.linspace(0.0, 150.0, 61)
    x, z, T = res.profile(s)
    hang = s > res.LB + 1e-9
    assert np.all(x[hang] == 0.0)
    assert z[-1] == pytest.approx(100.0, abs=1e-9)
    assert np.all(z[~hang] == 0.0) and np.all(x[~hang] <= res.LB / 2 + 1e-12)
    # consecutive points are one arc increment apart (unstretched on the seabed, where T = 0)
    d = np.hypot(np.diff(x), np.diff(z))
    assert np.all(d <= 2.5 * (1 + T.max() / 1e8) + 1e-9)
    bed = d[s[1:] <= res.LB]
    assert np.sum(np.isclose(bed, 2.5, rtol=1e-9)) >= len(bed) - 1     # all but the fold
    assert T[-1] == pytest.approx(res.VF, rel=1e-9)


def test_heaved_down_tlp_starts_with_its_tendons_above_their_anchors():
    from mooring_ros.core.kinematics import Pose
    from mooring_ros.core.system import MooringSystem
    from support import load
    system = MooringSystem(load("umaine_tlp").with_solver(mode="quasi-static"))
    system.step(0.0, Pose.from_euler(0.0, 0.0, -20.0))
    for j in range(system.topology.n_lines):
        nodes = system.r[system.line_nodes(j)]
        above = nodes[:, 2] > system.anchors[j, 2] + 1e-6
        assert np.allclose(nodes[above, :2], system.anchors[j, :2], atol=1e-9)


def _spar_with_anchors_at(z):
    from dataclasses import replace
    from support import load
    cfg = load("umaine_spar")
    return replace(cfg, lines=tuple(replace(ln, anchor=(ln.anchor[0], ln.anchor[1], z))
                                    for ln in cfg.lines))


def test_quasi_static_line_rests_on_the_seabed_below_a_raised_anchor():
    """Review fix (issue 9): spar anchors 1 m above the seabed. The quasi-static line lies on the
    seabed (it used to sag through it) and agrees with MoorPy's catenary for an anchor raised
    hA = -CB above the seabed, and with the discrete model's statics."""
    from moorpy.Catenary import catenary as moorpy_catenary
    from mooring_ros.core.kinematics import Pose
    from mooring_ros.core.system import MooringSystem
    cfg = _spar_with_anchors_at(-199.0)
    qs = MooringSystem(cfg.with_solver(mode="quasi-static"))
    out = qs.step(0.0, Pose())
    assert qs.r[:, 2].min() >= -200.0 - 1e-9
    ln = cfg.lines[0]
    XF = float(np.hypot(*(np.array(ln.fairlead[:2]) - ln.anchor[:2])))
    ZF = ln.fairlead[2] - ln.anchor[2]
    W = float(qs.lines.w_seg[0])
    fAH, fAV, fBH, fBV, info = moorpy_catenary(XF, ZF, ln.length, ln.type.EA, W, CB=-1.0)
    assert out.fairlead_tension[0] == pytest.approx(math.hypot(fBH, fBV), rel=1e-6)
    assert out.anchor_tension[0] == pytest.approx(math.hypot(fAH, fAV), rel=1e-6)
    dyn = MooringSystem(cfg.with_segments(180)).step(0.0, Pose())
    assert out.fairlead_tension == pytest.approx(dyn.fairlead_tension, rel=2e-3)


def test_quasi_static_without_seabed_stiffness_hangs_free():
    """seabed.stiffness 0 means no seabed: the quasi-static line hangs as a suspended catenary
    (MoorPy with its seabed far below) even with the anchor on the floor."""
    from moorpy.Catenary import catenary as moorpy_catenary
    from mooring_ros.core.kinematics import Pose
    from mooring_ros.core.system import MooringSystem
    cfg = _spar_with_anchors_at(-200.0).with_seabed(stiffness=0.0, damping=0.0)
    qs = MooringSystem(cfg.with_solver(mode="quasi-static"))
    out = qs.step(0.0, Pose())
    assert qs.r[:, 2].min() < -200.0 - 1.0                 # sags below the anchor
    ln = cfg.lines[0]
    XF = float(np.hypot(*(np.array(ln.fairlead[:2]) - ln.anchor[:2])))
    fAH, fAV, fBH, fBV, _ = moorpy_catenary(XF, ln.fairlead[2] - ln.anchor[2], ln.length,
                                            ln.type.EA, float(qs.lines.w_seg[0]), CB=-1e4)
    assert out.fairlead_tension[0] == pytest.approx(math.hypot(fBH, fBV), rel=1e-6)


def _laid_chain(**extra):
    """OC4's chain (Jonkman 2014) from its anchor on the seabed, no `seabed` section."""
    from mooring_ros.core import config
    return config.from_dict(dict({
        "name": "laid", "environment": {"depth": 200.0},
        "line_types": {"chain": {"mass_per_length": 113.35, "EA": 7.536e8, "diameter": 0.0766}},
        "lines": [{"name": "l", "type": "chain", "length": 835.5, "segments": 40,
                   "anchor": [-837.6, 0, -200], "fairlead": [-40.868, 0, -14]}]}, **extra))


def test_a_config_without_seabed_section_has_moordyns_seabed():
    """Without a `seabed` section the line rests on MoorDyn's default seabed (kBot 3e6 Pa/m,
    cBot 3e5 Pa s/m on D l) instead of sinking through z = -depth: no node below the seabed by
    more than the penetration of a node under its own weight, w / (kBot D) (4.6 mm), statically
    and after 5 s of dynamics at rest, and the static fairlead tension that of MoorPy's elastic
    catenary on a frictionless seabed. `seabed: none` still means no seabed (the chain then
    hangs 12 m into the ground, 21 % tighter)."""
    from moorpy.Catenary import catenary as moorpy_catenary
    from mooring_ros.core.kinematics import Pose
    from mooring_ros.core.system import MooringSystem
    cfg = _laid_chain()
    assert (cfg.seabed.stiffness_per_area, cfg.seabed.damping_per_area) == (3.0e6, 3.0e5)
    assert not cfg.seabed.has_friction
    w = (113.35 - 1025.0 * math.pi * 0.0766 ** 2 / 4) * 9.81          # N/m in water
    penetration = w / (3.0e6 * 0.0766)
    system = MooringSystem(cfg)
    out = system.step(0.0, Pose())
    z = out.nodes[:, 2]
    assert z.min() >= -200.0 - penetration
    assert np.sum(z < -200.0 + penetration) >= 10                    # a laid length, resting
    _, _, fBH, fBV, _ = moorpy_catenary(837.6 - 40.868, 200.0 - 14.0, 835.5, 7.536e8, w,
                                        CB=0.0)
    assert out.fairlead_tension[0] == pytest.approx(math.hypot(fBH, fBV), rel=2e-3)
    for t in np.arange(0.1, 5.0 + 1e-9, 0.1):
        out = system.step(t, Pose())
    assert out.nodes[:, 2].min() >= -200.0 - penetration
    free = MooringSystem(_laid_chain(seabed="none")).step(0.0, Pose())
    assert free.nodes[:, 2].min() < -210.0
    assert free.fairlead_tension[0] > 1.2 * math.hypot(fBH, fBV)
