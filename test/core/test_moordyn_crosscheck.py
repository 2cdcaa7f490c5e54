"""Cross-code check against MoorDyn v2 (PyPI ``moordyn``) on the same lines and motion."""
import numpy as np
import pytest

from mooring_ros.loads import tension_loops
from mooring_ros.core.system import MooringSystem
from support.moordyn_runner import run_moordyn
from mooring_ros.io.motion import Harmonic, HarmonicMotion, TimeSeriesMotion
from support import load
from support.ecn_runs import AMPLITUDE, N_PERIODS, dynamic

pytestmark = pytest.mark.slow


def moordyn_harmonic(conf, period, friction=0.5):
    cfg = load(f"ecn_conf{conf}")
    motion = HarmonicMotion([Harmonic("surge", AMPLITUDE, period)])
    times = motion.times(N_PERIODS * period, 0.01)
    ten, _, _ = run_moordyn(cfg, motion, times, dt=1e-4, scheme="RK4", friction=friction)
    return tension_loops.HarmonicRun(times, AMPLITUDE * np.sin(2 * np.pi * times / period), ten, ten,
                                     np.zeros((len(times), 6)), period, AMPLITUDE)


# Conf. 1 at 1.58 s is left out: there MoorDyn (no compression stiffness) does not converge in
# its time step (loop peak 23.4, 30.3, 29.7, 26.6 N at dtM = 1e-4, 5e-5, 2e-5, 1e-5 s), while this
# model converges to 14.9 N, in line with the thesis (about a third of Conf. 2's peak).
@pytest.mark.parametrize("conf,period", [(2, 1.58), (2, 3.16), (1, 3.16), (1, 4.74)])
def test_ecn_peak_and_mean_tension_agree_with_moordyn(conf, period):
    ours, md = dynamic(conf, period), moordyn_harmonic(conf, period)
    assert tension_loops.loop_peak(ours) == pytest.approx(tension_loops.loop_peak(md), rel=0.05)
    # MoorDyn's seabed has no self-weight preload: its resting chain sinks w / Ksc = 3 cm lower,
    # which raises its mean tension by 1-4 %
    assert tension_loops.mean_tension(ours) == pytest.approx(tension_loops.mean_tension(md), rel=0.05)


@pytest.mark.parametrize("name", ["oc4_semisubmersible", "umaine_spar", "umaine_tlp"])
def test_platform_static_and_offset_agree_with_moordyn(name):
    """Static state, then a smooth 5 m surge offset over 60 s held for 20 s."""
    cfg = load(name).with_segments(30)
    t = np.arange(0.0, 80.0 + 1e-9, 0.5)
    x = np.where(t < 60.0, 2.5 * (1 - np.cos(np.pi * t / 60.0)), 5.0)
    motion = TimeSeriesMotion(t, np.c_[x, np.zeros((len(t), 5))])
    ten, force, _ = run_moordyn(cfg, motion, t, dt=1e-3, scheme="RK4", tmax_ic=60.0)
    system = MooringSystem(cfg)
    outs = [system.step(ti, *motion(ti)) for ti in t]
    assert outs[0].fairlead_tension == pytest.approx(ten[0], rel=0.01)
    assert outs[-1].fairlead_tension == pytest.approx(ten[-1], rel=0.01)
    scale = np.max(np.abs(force[-1]))
    assert np.max(np.abs(outs[-1].force - force[-1])) < 0.01 * scale


def _like_for_like(conf, period, dtm=1e-4, friction="stick_slip", continuous=False):
    """Both codes alike (docs/validation.md section 4a): ours with MoorDyn's seabed spring
    (seabed.contact surface) and MoorDyn's FAIRTEN quantity (|net force| on the end node);
    MoorDyn driven as its drivers drive it (each step from the start's position and velocity;
    ``continuous``: with the step's secant velocity, along the same path as ours); ours with
    the seabed friction model ``friction`` (MoorDyn's: ``moordyn``)."""
    cfg = load(f"ecn_conf{conf}").with_seabed(contact="surface", friction_model=friction)
    motion = HarmonicMotion([Harmonic("surge", AMPLITUDE, period)], cfg.initial_pose)
    times = motion.times(N_PERIODS * period, 0.005)
    system = MooringSystem(cfg)
    end = system.line_nodes(0).stop - 1
    ours = []
    for t in times:
        system.step(float(t), *motion(float(t)))
        ours.append(np.linalg.norm(system.net_forces()[end]))
    md, _, _ = run_moordyn(cfg, motion, times, dt=dtm, friction=0.5, as_driver=True,
                           continuous=continuous)
    x = AMPLITUDE * np.sin(2 * np.pi * times / period)
    return [tension_loops.HarmonicRun(times, x, f, f, np.zeros((len(times), 6)), period,
                                      AMPLITUDE) for f in (np.array(ours)[:, None], md[:, :1])]


@pytest.mark.parametrize("conf,period", [(1, 4.74), (2, 3.16)])
def test_ecn_loops_agree_with_moordyn_like_for_like(conf, period):
    """The same quantity, the same seabed spring, MoorDyn driven as its driver: loop peak and
    mean within 1 % (docs/validation.md section 4a has all six cases; Conf. 1 at 3.16 s is
    1.1 % low in the mean so driven: test_ecn_conf1_like_for_like_with_equal_friction_and_path)."""
    ours, md = _like_for_like(conf, period)
    assert tension_loops.loop_peak(ours) == pytest.approx(tension_loops.loop_peak(md), rel=0.01)
    assert tension_loops.mean_tension(ours) == pytest.approx(tension_loops.mean_tension(md),
                                                             rel=0.01)


def test_ecn_conf1_like_for_like_with_equal_friction_and_path():
    """Conf. 1 at 3.16 s, MoorDyn's friction model on both sides and MoorDyn stepped along the
    same continuous path (the step's secant velocity): loop peak and mean within 1 % (measured
    -0.46 %, -0.34 %). As MoorDyn's drivers drive it (velocity at the step's start, its coupled
    point jumping back by about a dt^2 / 2 each step) the mean is 1.08 % low whatever the
    friction model here: the jumps ring the stiff tank chain (docs/validation.md 4a)."""
    ours, md = _like_for_like(1, 3.16, friction="moordyn", continuous=True)
    assert tension_loops.loop_peak(ours) == pytest.approx(tension_loops.loop_peak(md), rel=0.01)
    assert tension_loops.mean_tension(ours) == pytest.approx(tension_loops.mean_tension(md),
                                                             rel=0.01)
