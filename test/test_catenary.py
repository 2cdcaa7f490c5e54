"""Static catenary against independent references: the classic inextensible catenary and MoorPy."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from mooring_ros.core import catenary
from conftest import load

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
