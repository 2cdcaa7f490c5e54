"""Converged by default (issue 9): solver.tolerance chooses the step; the reference is the same
model at a fixed step eight times finer than the stable default (dt -> 0 within 0.1 % there:
docs/validation.md), on real chain (compression-free) in the ECN tank cases."""
import copy

import numpy as np
import pytest

from mooring_ros.loads import tension_loops
from mooring_ros.core.config import ConfigError
from mooring_ros.core.system import MooringSystem
from mooring_ros.io.motion import Harmonic, HarmonicMotion
from mooring_ros.io.results import MemorySink, run
from support import load

A = 0.125


def harmonic(cfg, period, periods=8, ramp_periods=0.0, output_dt=0.005):
    system = MooringSystem(cfg)
    motion = HarmonicMotion([Harmonic("surge", A, period)], cfg.initial_pose,
                            ramp=ramp_periods * period)
    times = motion.times(periods * period, output_dt)
    sink = MemorySink()
    run(system, motion, times, [sink])
    a = sink.array()
    res = tension_loops.HarmonicRun(a[:, 0], A * np.sin(2 * np.pi * a[:, 0] / period), a[:, 1:2],
                                    a[:, 2:3], a[:, 3:], period, A)
    return res, system


def fine(cfg):
    """The reference: a fixed step of 1/8 of the default stable step, no step control."""
    return cfg.with_solver(dt=0.1 * MooringSystem(cfg).dt_limit, tolerance=0.0)


def first_period_peak(res):
    return float(res.fairlead_tension[res.t < res.period, 0].max())


def check_case(conf, period, ramp, periods=8, peak_rel=0.01):
    cfg = load(f"ecn_conf{conf}")
    assert not cfg.lines[0].type.compression          # real chain
    ours, system = harmonic(cfg, period, periods=periods, ramp_periods=ramp)
    ref, _ = harmonic(fine(cfg), period, periods=periods, ramp_periods=ramp)
    assert tension_loops.loop_peak(ours) == pytest.approx(tension_loops.loop_peak(ref), rel=peak_rel)
    assert tension_loops.mean_tension(ours) == pytest.approx(tension_loops.mean_tension(ref), rel=0.01)
    # the start transient too (the abrupt start snaps at 2-7 times the settled peak)
    assert first_period_peak(ours) == pytest.approx(first_period_peak(ref), rel=0.01)
    assert system.accuracy_exceeded == 0
    return system


def test_user_case_abrupt_start_is_converged_at_the_default():
    """The new user's case of issue 9: Conf. 1, 3.16 s, abrupt start: used to snap at 45-68 N in
    every period at the default step; the converged loop peak is 10.2 N (MoorDyn 10.4 N)."""
    system = check_case(1, 3.16, 0.0)
    assert system.accuracy_checks > 0


@pytest.mark.slow
@pytest.mark.parametrize("ramp", [0.0, 2.0])
@pytest.mark.parametrize("conf,period", [(1, 1.58), (1, 4.74), (2, 1.58), (2, 3.16), (2, 4.74)])
def test_every_ecn_case_is_converged_at_the_default(conf, period, ramp):
    """Conf. 2 at 1.58 s is chaotic (its slack-snap cycles differ from period to period, and
    any change of the step reorders them): its loop peak and mean are statistics over 40
    periods there, and the loop peak still scatters by about +-1.3 % between converged runs
    (test_ecn_dynamics.test_converged_in_time_step): 2 % for it, 1 % for the mean."""
    chaotic = (conf, period) == (2, 1.58)
    check_case(conf, period, ramp, periods=40 if chaotic else 8,
               peak_rel=0.02 if chaotic else 0.01)


def test_snap_refines_the_step_and_calm_water_does_not():
    cfg = load("ecn_conf2")
    _, snap = harmonic(cfg, 1.58, periods=3)
    _, calm = harmonic(cfg, 4.74, periods=3, ramp_periods=2.0)
    assert snap.refined_ticks > 0.2 * snap.ticks
    assert calm.refined_ticks < 0.02 * calm.ticks
    assert calm.dt == pytest.approx(0.8 * calm.dt_limit)


def test_a_fixed_dt_is_kept_and_its_error_reported():
    """An expert's solver.dt is not changed; a tick whose estimate is above the tolerance is
    counted (the node turns it into a WARN)."""
    cfg = load("ecn_conf1")
    dt = 0.8 * MooringSystem(cfg).dt_limit
    _, system = harmonic(cfg.with_solver(dt=dt, tolerance=1e-4), 3.16, periods=2)
    assert system.dt == dt and system.level == 0
    assert system.accuracy_exceeded > 0
    _, quiet = harmonic(cfg.with_solver(dt=dt, tolerance=1e-4), 3.16, periods=2, ramp_periods=2.0)
    assert quiet.accuracy_exceeded < system.accuracy_exceeded


@pytest.mark.parametrize("name,period,amplitude,at", [("ecn_conf1", 1.58, A, 3.0),
                                                      ("ecn_conf2", 1.58, A, 3.0),
                                                      ("oc4_semisubmersible", 8.0, 2.0, 20.0)])
def test_error_estimate_is_the_error_of_the_tick(name, period, amplitude, at):
    """Step doubling (Richardson) on one tick at the default step, in a smooth ramped harmonic
    motion, against that tick's actual error: the same tick from the same state at a 64 times
    finer step (ECN Conf. 2 is in a snap there: an error of about 1.5 %)."""
    cfg = load(name)
    motion = HarmonicMotion([Harmonic("surge", amplitude, period)], cfg.initial_pose,
                            ramp=2 * period)
    system = MooringSystem(cfg.with_solver(tolerance=0.0))
    for t in np.arange(0, round(at / 0.01) + 1) * 0.01:
        system.step(t, *motion(t))
    exact = copy.deepcopy(system)
    exact.set_dt(system.dt / 64)        # the step, its control and window forced below
    # the step control (system.stepper) forced for this tick: a fixed step, checked now
    # against a tolerance it cannot meet, the tick as one window
    step_control = system.stepper
    step_control.fixed_dt, step_control.tolerance, step_control.check_now = True, 1e-12, True
    step_control.WINDOW = 10 ** 6
    t1 = at + 0.01
    out, ref = system.step(t1, *motion(t1)), exact.step(t1, *motion(t1))
    actual = np.max(np.abs(out.fairlead_tension - ref.fairlead_tension)
                    / np.maximum(ref.fairlead_tension, system.stepper.t_scale))
    assert system.error_estimate == pytest.approx(actual, rel=0.3)


@pytest.mark.parametrize("value,msg", [(-1e-3, "solver.tolerance"), (0.7, "solver.tolerance"),
                                       ("tight", "solver.tolerance")])
def test_bad_tolerance_is_refused(value, msg):
    from mooring_ros.core import config
    data = {"name": "x", "environment": {"depth": 5.0},
            "line_types": {"c": {"mass_per_length": 0.069, "EA": 3.4e5, "diameter": 0.0034}},
            "lines": [{"type": "c", "length": 21.0, "anchor": [-19.0, 0, -5.0],
                       "fairlead": [0, 0, 0]}],
            "solver": {"tolerance": value}}
    with pytest.raises(ConfigError, match=msg):
        config.from_dict(data)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["oc4_semisubmersible", "umaine_spar", "umaine_tlp"])
def test_platform_moorings_are_converged_at_the_default(name):
    """Every shipped config: the default against a fixed step of 1/8, in sea-like platform
    motion (surge 5 m at 100 s plus 0.5 m at 8 s, heave 1 m at 17.5 s, pitch 0.02 rad at
    25 s) started abruptly, over 60 s: peak and mean fairlead tension within 1 %."""
    cfg = load(name)
    motion = HarmonicMotion([Harmonic("surge", 5.0, 100.0), Harmonic("surge", 0.5, 8.0),
                             Harmonic("heave", 1.0, 17.5), Harmonic("pitch", 0.02, 25.0)],
                            cfg.initial_pose)
    times = motion.times(60.0, 0.01)
    results = []
    for c in (cfg, fine(cfg)):
        sink = MemorySink()
        run(MooringSystem(c), motion, times, [sink])
        results.append(sink.array()[:, 1:1 + 2 * len(cfg.lines):2])
    ours, ref = results
    assert ours.max(axis=0) == pytest.approx(ref.max(axis=0), rel=0.01)
    assert ours.mean(axis=0) == pytest.approx(ref.mean(axis=0), rel=0.01)


def test_wall_clock_stamps_give_the_same_run_as_times_from_zero():
    """A node on the wall clock steps at t of about 1.8e9 s, resolved to 2.4e-7 s: the lines are
    integrated on the time since the initial state, so the run (and the step control's choices)
    equals the same inputs from t = 0: the same steps chosen, within the round-off of the input
    times themselves (which can move a check across its threshold)."""
    from mooring_ros.core.kinematics import Pose, Twist
    cfg = load("ecn_conf1")
    runs = []
    for t0 in (0.0, 1.797e9):
        system = MooringSystem(cfg)
        tensions = []
        for k in range(150):
            t = 0.01 * k
            # from rest, no snap (a snap would amplify the input times' own round-off)
            x, u = 0.02 * (1 - np.cos(np.pi * t)), 0.02 * np.pi * np.sin(np.pi * t)
            out = system.step(t0 + t, Pose.from_euler(x, 0, 0, 0, 0, 0),
                              Twist(np.array([u, 0.0, 0.0]), np.zeros(3)))
            tensions.append(out.fairlead_tension[0])
        runs.append((np.array(tensions), system.refined_ticks))
    (a, ra), (b, rb) = runs
    # the same steps chosen (within a few ticks), so the same results within the tolerance
    assert abs(ra - rb) <= 0.05 * ra + 2
    np.testing.assert_allclose(b, a, rtol=cfg.solver.tolerance)


def test_snap_measure_is_numpys_max_relative_change():
    """kernel.max_relative_change (the snap test of every tick) against numpy's expression, on
    random tensions of 1 to 150 lines, a NaN included."""
    from mooring_ros.core import kernel
    rng = np.random.default_rng(7)
    for n in (1, 3, 8, 150):
        for _ in range(50):
            a, b = rng.normal(1e5, 5e4, n), rng.normal(1e5, 5e4, n)
            scale = rng.uniform(1e-3, 1e6, n)
            want = np.max(np.abs(a - b) / scale)
            assert kernel.max_relative_change(a, b, scale) == want
    a[1] = np.nan
    assert np.isnan(kernel.max_relative_change(a, b, scale))
