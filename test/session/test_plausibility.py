"""The compiled plausibility checks (classic_ok, outputs_ok) decide as the Python checks that
name the reason (tearing, water_column, fairlead_rates; mooring_node's output check)."""
import numpy as np
import pytest

from mooring_ros.core import plausibility
from support import load
from mooring_ros.core.kinematics import Pose
from mooring_ros.session import Session, defaults

LIMITS = dict(breaking_strain=0.05, max_height=30.0, max_speed=20.0, max_acc=200.0)


def python_ok(cfg, fl, vel, prev, t0, fl0, vel0, t1):
    if plausibility.tearing(cfg, fl, LIMITS["breaking_strain"]):
        return False
    if plausibility.water_column(cfg, fl, LIMITS["max_height"])[0]:
        return False
    if not prev:
        return True
    speed, acc = plausibility.fairlead_rates(t0, fl0, vel0, t1, fl, vel)
    return bool(np.all(speed <= LIMITS["max_speed"]) and np.all(acc <= LIMITS["max_acc"]))


def compiled_ok(cfg, fl, vel, prev, t0, fl0, vel0, t1):
    anchors = np.array([ln.anchor for ln in cfg.lines], dtype=float)
    lengths = np.array([ln.length for ln in cfg.lines], dtype=float)
    return plausibility.classic_ok(fl, vel, anchors, lengths, LIMITS["breaking_strain"],
                                   cfg.environment.depth, LIMITS["max_height"], prev, t0, fl0,
                                   vel0, t1, LIMITS["max_speed"], LIMITS["max_acc"])


@pytest.mark.parametrize("config", ["oc4_semisubmersible", "ecn_conf1"])
def test_classic_ok_decides_as_the_python_checks(config):
    """Inputs spread across every limit (taut lines, the seabed, the height, speed and
    acceleration), a third of them refused: the same verdict on each."""
    cfg = load(config)
    rng = np.random.default_rng(7)
    base = np.array([ln.fairlead for ln in cfg.lines], dtype=float)
    reach = max(ln.length for ln in cfg.lines)
    verdicts, prevs = [], []
    for _ in range(3000):
        shift = rng.normal(scale=[0.08 * reach, 0.08 * reach, 0.1 * cfg.environment.depth])
        fl = base + shift + rng.normal(scale=0.01, size=base.shape)
        vel = rng.normal(scale=4.0, size=base.shape)
        dt = rng.choice([0.01, 0.05, 0.2])
        vel0 = vel + rng.normal(scale=dt * 50.0, size=base.shape)
        fl0 = fl - 0.5 * (vel + vel0) * dt + rng.normal(scale=dt * dt * 5.0, size=base.shape)
        prev = bool(rng.random() < 0.8)
        args = (fl, vel, prev, 1.0, fl0, vel0, 1.0 + dt)
        want = python_ok(cfg, *args)
        assert compiled_ok(cfg, *args) == want, args
        verdicts.append(want)
        prevs.append(prev)
    verdicts, prevs = np.array(verdicts), np.array(prevs)
    # both verdicts exercised, with and without the rates
    assert 0.05 < np.mean(verdicts[prevs]) < 0.95 and 0.05 < np.mean(verdicts[~prevs]) < 0.95
    fl[0, 0] = np.nan
    assert not compiled_ok(cfg, fl, vel, False, 0.0, fl, vel, 1.0)


def test_outputs_ok_refuses_what_the_node_refuses():
    pipe = Session(defaults(config="oc4_semisubmersible"), lambda *a: None)
    out = pipe.system.step(0.0, Pose.from_euler(*pipe.cfg.initial_pose))
    assert pipe.absurd(out) == ""
    for field, value in (("nodes", np.nan), ("segment_tension", np.inf),
                         ("fairlead_tension", 1.01 * pipe.max_tension[1]),
                         ("anchor_tension", 1.01 * pipe.max_tension[2]), ("moment", np.nan)):
        bad = getattr(out, field).copy()
        bad.flat[1] = value
        saved = getattr(out, field)
        setattr(out, field, bad)
        reason = pipe.absurd(out)
        assert reason.startswith("non-finite " + field) or "beyond EA x breaking_strain" in reason
        setattr(out, field, saved)
