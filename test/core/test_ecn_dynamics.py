"""ECN wave-tank dynamic cases (thesis 5.4.2): the findings of Figs. 5.5-5.7 and Table 5.5."""
import numpy as np
import pytest

from mooring_ros.loads import tension_loops
from support.ecn_runs import PERIODS, dynamic, quasi_static

pytestmark = pytest.mark.slow


def qs_peak(conf, period):
    return float(np.max(quasi_static(conf, period).fairlead_tension))


def qs_amplitude(conf, period):
    T = quasi_static(conf, period).fairlead_tension
    return float(np.max(T) - np.min(T))


def test_conf2_fast_goes_slack_and_snaps():
    r = dynamic(2, 1.58)
    # slack for a large part of every period (snap condition): below a quarter of the static
    # tension, i.e. little more than the weight of a chain hanging straight down from the fairlead
    m = r.settled(3)
    slack_fraction = np.mean(r.fairlead_tension[m, 0] < 0.25 * 15.0)
    assert 0.25 < slack_fraction < 0.7
    # peak about three times the quasi-static peak over the same stroke
    assert 2.4 < tension_loops.loop_peak(r) / qs_peak(2, 1.58) < 3.6
    # dynamic tension amplitude many times (thesis: about ten) the quasi-static one
    _, a, b = tension_loops.loop(r)
    amp = np.nanmax(np.r_[a, b]) - np.nanmin(np.r_[a, b])
    assert amp / qs_amplitude(2, 1.58) > 7.0


def test_conf2_peak_is_about_three_times_conf1_at_1_58s():
    ratio = tension_loops.loop_peak(dynamic(2, 1.58)) / tension_loops.loop_peak(dynamic(1, 1.58))
    assert 2.4 < ratio < 3.8


def test_conf1_fast_about_twice_quasi_static_and_partly_slack():
    r = dynamic(1, 1.58)
    assert 1.5 < tension_loops.loop_peak(r) / qs_peak(1, 1.58) < 2.5
    assert 0.5 < tension_loops.loop_min(r) < 0.8 * 8.1   # loses tension partly, not fully


@pytest.mark.parametrize("conf", [1, 2])
def test_longer_periods_approach_quasi_static(conf):
    ratios = [tension_loops.loop_peak(dynamic(conf, T)) / qs_peak(conf, T) for T in PERIODS]
    assert ratios[0] > ratios[1] > ratios[2]
    assert ratios[2] < 1.15
    # harmonic condition: no slack at the longer periods
    for T in PERIODS[1:]:
        assert tension_loops.loop_min(dynamic(conf, T)) > 0.5 * qs_peak(conf, T) * 0.5


@pytest.mark.parametrize("conf,static", [(1, 8.0), (2, 15.0)])
def test_mean_tension_near_static_at_harmonic_periods(conf, static):
    for T in PERIODS[1:]:
        assert tension_loops.mean_tension(dynamic(conf, T)) == pytest.approx(static, rel=0.06)


def test_converged_in_elements_with_compression_stiffness():
    """Thesis 5.4.2 (OPASS, whose elements keep their stiffness when shortened): 30 -> 60
    elements changes the snap case's tension by less than 0.35 %."""
    a, b = dynamic(2, 1.58, compression=True), dynamic(2, 1.58, segments=60, compression=True)
    assert tension_loops.loop_peak(b) == pytest.approx(tension_loops.loop_peak(a), rel=0.01)
    assert tension_loops.mean_tension(b) == pytest.approx(tension_loops.mean_tension(a), rel=0.01)


def test_converged_in_elements_on_real_chain():
    """Compression-free chain: the snap case is chaotic from period to period (in MoorDyn too),
    so its statistics over 40 periods are compared: 30 -> 60 elements within 2 %."""
    a, b = dynamic(2, 1.58, periods=40), dynamic(2, 1.58, segments=60, periods=40)
    assert tension_loops.loop_peak(b) == pytest.approx(tension_loops.loop_peak(a), rel=0.02)
    assert tension_loops.mean_tension(b) == pytest.approx(tension_loops.mean_tension(a), rel=0.02)


def test_converged_in_time_step():
    """The snap case on real chain over 40 periods (chaotic: statistics, see above): the
    default against a fixed step of half the stable default. Any change of the step reorders
    the slack-snap cycles; between converged runs the 40-period loop peak still scatters by
    about +-1.3 % (47.6-48.9 N measured at the default, dt/2, dt/10), the mean by 0.2 %."""
    a, b = dynamic(2, 1.58, periods=40), dynamic(2, 1.58, dt_factor=0.5, periods=40)
    assert tension_loops.loop_peak(b) == pytest.approx(tension_loops.loop_peak(a), rel=0.02)
    assert tension_loops.mean_tension(b) == pytest.approx(tension_loops.mean_tension(a), rel=0.01)
