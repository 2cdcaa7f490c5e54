"""``solver.integrator: auto`` (issue 30): the step control chooses the scheme (scheme_choice).

References: central difference at a converged step (an eighth of its stable step, no step
control) on the same motion, the same quantity (the fairlead tensions at the output rows);
the tick-by-tick path against the block path (the same choice, to the last bit, with the
implicit steps kept within a row); closed forms for what rings the lines (a velocity step on a
string: dT = sqrt(EA gamma) dv)."""
import math
from dataclasses import replace

import numpy as np
import pytest

from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.system import MooringSystem
from support import load

CD, GA = "central_difference", "generalized_alpha"


def motion(t, amplitude, period, ramp=0.0, kink=None):
    """Surge x = A r(t) (1 - cos w t), r a smoothstep over ``ramp`` s (1 without): from rest,
    and with a ramp without an acceleration jump at the start; ``kink`` (t_k, v): a constant
    velocity v from t_k on, added (a velocity step)."""
    w = 2 * math.pi / period
    r, dr = 1.0, 0.0
    if ramp > 0.0 and t < ramp:
        s = t / ramp
        r, dr = 3 * s * s - 2 * s ** 3, (6 * s - 6 * s * s) / ramp
    x = amplitude * r * (1 - math.cos(w * t))
    u = amplitude * (dr * (1 - math.cos(w * t)) + r * w * math.sin(w * t))
    if kink is not None and t > kink[0]:
        x, u = x + kink[1] * (t - kink[0]), u + kink[1]
    return Pose.from_euler(x, 0, 0, 0, 0, 0), Twist(np.array([u, 0.0, 0.0]), np.zeros(3))


def run_ticks(cfg, times, **kw):
    system = MooringSystem(cfg)
    T = np.array([system.step(t, *motion(t, **kw)).fairlead_tension for t in times])
    return T, system


def run_blocks(cfg, times, spans=True, rows=500, **kw):
    system = MooringSystem(cfg)
    system.stepper.spans = spans
    T = np.zeros((len(times), len(cfg.lines)))
    T[0] = system.step(times[0], *motion(times[0], **kw)).fairlead_tension
    poses = [motion(t, **kw) for t in times]
    arrays = [np.array([getattr(p, a) for p, _ in poses]) for a in ("position", "orientation")]
    arrays += [np.array([getattr(w, a) for _, w in poses]) for a in ("linear", "angular")]
    i = 1
    while i < len(times):
        j = min(len(times), i + rows)
        b = system.step_block(times[i:j], *(a[i:j] for a in arrays))
        assert b is not None and b.done > 0
        T[i:i + b.done] = b.fairlead_tension
        i += b.done
    return T, system


def reference(cfg, times, **kw):
    limit = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    return run_ticks(cfg.with_solver(integrator=CD, dt=limit / 8, tolerance=0.0), times, **kw)[0]


def peak_mean(T, times, after):
    k = times >= after
    return T[k].max(), T[k].mean()


def test_a_smooth_start_runs_the_implicit_scheme_within_the_tolerance():
    """OC4, surge 2 m at 10 s ramped in over 10 s (no excitation above the tolerance): the
    implicit scheme from the first tick, its steps across rows in blocks; the peak and mean of
    the fairlead tensions after the ramp within 0.5 % of converged central difference, every
    row within 1 % of the largest tension."""
    cfg = load("oc4_semisubmersible").with_solver(integrator="auto", tolerance=1e-3)
    times = np.arange(0, 3001) * 0.01
    kw = dict(amplitude=2.0, period=10.0, ramp=10.0)
    ref = reference(cfg, times, **kw)
    for T, system in (run_ticks(cfg, times, **kw), run_blocks(cfg, times, **kw)):
        c = system.stepper.choice
        assert system.scheme == GA and c.holds == 0 and c.switches == 0
        assert "auto: generalized_alpha" in system.start_report
        (pk, mn), (rpk, rmn) = peak_mean(T, times, 10.0), peak_mean(ref, times, 10.0)
        assert pk == pytest.approx(rpk, rel=5e-3) and mn == pytest.approx(rmn, rel=5e-3)
        assert np.max(np.abs(T - ref)) < 1e-2 * ref.max()


def test_an_abrupt_start_holds_the_explicit_scheme_for_the_ringing_it_excites():
    """OC4 started at full speed (x = A sin w t: the static lines at rest, the fairleads at
    A w): the start rings the axial modes with sqrt(EA gamma) A w (a velocity step on a
    string), above the tolerance, so central difference integrates (and the tensions equal
    central difference's own default run's: the same scheme, the same step control)."""
    cfg = load("oc4_semisubmersible")
    times = np.arange(0, 501) * 0.01
    A, P = 2.0, 10.0

    def sine(t, **_):
        w = 2 * math.pi / P
        return (Pose.from_euler(A * math.sin(w * t), 0, 0, 0, 0, 0),
                Twist(np.array([A * w * math.cos(w * t), 0.0, 0.0]), np.zeros(3)))

    out = {}
    for integ in ("auto", CD):
        system = MooringSystem(cfg.with_solver(integrator=integ, tolerance=1e-3))
        out[integ] = np.array([system.step(t, *sine(t)).fairlead_tension for t in times])
        if integ == "auto":
            c = system.stepper.choice
            assert system.scheme == CD
            cause, t0, ring, held = c.last_hold
            lt = cfg.line_types["chain"]
            expected = math.sqrt(lt.EA * lt.mass_per_length) * A * 2 * math.pi / P
            assert cause == "start" and t0 == 0.0 and ring == pytest.approx(expected, rel=1e-9)
            assert held > times[-1]
            assert "central difference for" in system.start_report
    assert np.array_equal(out["auto"], out[CD])


def test_a_velocity_step_in_the_input_holds_the_explicit_scheme_the_same_way_in_blocks():
    """A smooth start (the implicit scheme), then a velocity step of 0.2 m/s at 8 s: held
    explicit from that tick on, by the tick-by-tick path and by the block path alike (with the
    implicit steps kept within a row, the same doubles); the tensions within 1 % of the
    converged explicit scheme's largest value throughout."""
    cfg = load("oc4_semisubmersible").with_solver(integrator="auto", tolerance=1e-3)
    times = np.arange(0, 1201) * 0.01
    kw = dict(amplitude=1.0, period=10.0, ramp=5.0, kink=(8.0, 0.2))
    T1, s1 = run_ticks(cfg, times, **kw)
    T2, s2 = run_blocks(cfg, times, spans=False, rows=300, **kw)
    for s in (s1, s2):
        cause, t0, ring, held = s.stepper.choice.last_hold
        assert cause == "input's acceleration jump" and t0 == pytest.approx(8.0, abs=0.011)
        assert s.scheme == CD
    h1, h2 = s1.stepper.choice.last_hold, s2.stepper.choice.last_hold
    assert h1[:2] == h2[:2] and h1[2:] == pytest.approx(h2[2:], rel=1e-12)   # (round-off)
    assert np.array_equal(T1, T2)
    ref = reference(cfg, times, **kw)
    assert np.max(np.abs(T1 - ref)) < 1e-2 * ref.max()


@pytest.mark.parametrize("conf,period,switched", [(1, 1.58, True), (2, 3.16, False)])
def test_ecn_snaps_keep_the_converged_loop(conf, period, switched):
    """ECN tank cases with a slack-taut snap each period, ramped in over 2 periods, as
    test_accuracy runs them (simulate's path, io.results.run). Conf. 1 at 1.58 s (seabed
    friction): the step control would refine the implicit step beyond SWITCH_LEVEL at the
    first snap, so that tick is redone by central difference and held; Conf. 2 at 3.16 s: the
    implicit scheme takes its snaps at its step. Either way the loop peak and mean over 8
    periods within 1 % of central difference at a tenth of its stable step (test_accuracy's
    tolerances), and no check left above the tolerance."""
    from test_accuracy import harmonic
    from mooring_ros.loads import tension_loops
    cfg = load(f"ecn_conf{conf}").with_solver(integrator="auto", tolerance=1e-3)
    ours, system = harmonic(cfg, period, periods=8, ramp_periods=2.0)
    limit = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    ref, _ = harmonic(cfg.with_solver(integrator=CD, dt=0.1 * limit, tolerance=0.0), period,
                      periods=8, ramp_periods=2.0)
    c = system.stepper.choice
    assert (c.switches >= 1) == switched and system.accuracy_exceeded == 0
    if switched:
        assert c.last_hold[0] == "snap"
    else:
        assert system.scheme == GA and c.holds == 0
    assert tension_loops.loop_peak(ours) == pytest.approx(tension_loops.loop_peak(ref),
                                                          rel=0.01)
    assert tension_loops.mean_tension(ours) == pytest.approx(tension_loops.mean_tension(ref),
                                                             rel=0.01)


def test_systems_the_implicit_scheme_does_not_integrate_run_central_difference():
    system = MooringSystem(load("chain_polyester_clump").with_solver(integrator="auto", dt=0.0))
    system.step(0.0, Pose.from_euler(0, 0, 0))
    system.step(0.05, Pose.from_euler(0.01, 0, 0))
    assert system.scheme == CD and system.stepper.choice is None
    assert "central difference throughout (the implicit scheme does not integrate free " \
           "points)" in system.start_report


@pytest.mark.parametrize("name,sea,what", [
    ("oc4_semisubmersible", True, "a sea's kinematics"),
    ("shared_line", False, "several bodies or coupled points")])
def test_the_general_path_says_it_runs_central_difference(name, sea, what):
    """Where the ticks take the general path (a sea's kinematics, several bodies), auto runs
    central difference throughout, and the start's report says so (it once said "then
    generalized_alpha" in a JONSWAP sea, where every tick ran central difference)."""
    cfg = load(name).with_solver(integrator="auto", dt=0.0)
    if sea:
        cfg = replace(cfg, environment=replace(cfg.environment, waves=config.Waves(
            type="jonswap", hs=6.0, tp=10.0, components=20, ramp=5.0)))
    system = MooringSystem(cfg)
    system.step(0.0, Pose.from_euler(*cfg.bodies[0].initial_pose))
    assert system.scheme == CD and system.stepper.choice is None
    assert f"central difference throughout (the implicit scheme runs in the one-call tick and " \
           f"the blocks only, not with {what}" in system.start_report


def test_a_fixed_step_runs_the_scheme_that_is_stable_at_it():
    cfg = load("ecn_conf1")
    limit = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    for dt, scheme in ((0.5 * limit, CD), (4 * limit, GA)):
        system = MooringSystem(cfg.with_solver(integrator="auto", dt=dt))
        out = system.step(0.0, Pose.from_euler(0, 0, 0))
        T = [system.step(0.02 * k, Pose.from_euler(0, 0, 0)).fairlead_tension[0]
             for k in range(1, 11)]
        assert system.scheme == scheme and system.dt == dt
        assert T == pytest.approx([out.fairlead_tension[0]] * 10, rel=1e-6)   # (at rest)


def test_a_taut_system_takes_coarser_implicit_steps_within_the_tolerance():
    """The UMaine TLP (taut tendons, no line on the seabed), surge 3 m at 20 s ramped in over
    20 s (no excitation above the tolerance): the step control takes the implicit step up to
    2^COARSEST times its start step where its error is well below the tolerance, the same
    doubles by the tick-by-tick path and the block path (the steps kept within a row); the
    tensions within 0.1 % of converged central difference's largest value at every row."""
    from mooring_ros.core.scheme_choice import COARSEST
    cfg = load("umaine_tlp").with_solver(integrator="auto", tolerance=1e-3)
    times = np.arange(0, 2501) * 0.01
    kw = dict(amplitude=3.0, period=20.0, ramp=20.0)
    T1, s1 = run_ticks(cfg, times, **kw)
    T2, s2 = run_blocks(cfg, times, spans=False, rows=400, **kw)
    for s in (s1, s2):
        st = s.stepper
        assert s.scheme == GA and st.choice.coarsest == COARSEST and st.min_level == -COARSEST
        assert st.level < 0 and s.accuracy_exceeded == 0
    assert np.array_equal(T1, T2)
    ref = reference(cfg, times, **kw)
    assert np.max(np.abs(T1 - ref)) < 1e-3 * ref.max()


def test_lines_on_the_seabed_keep_the_start_step_and_routine_checks_are_steps_apart():
    """OC4 (chains on the seabed): the implicit step stays at most its start step (no
    coarser level, nothing about it in the report); the routine accuracy checks of the
    implicit scheme come CHECK_STEPS of its steps apart (not every 0.1 s), the tensions still
    within 1 % of converged central difference's largest value."""
    from mooring_ros.core.scheme_choice import CHECK_STEPS
    cfg = load("oc4_semisubmersible").with_solver(integrator="auto", tolerance=1e-3)
    times = np.arange(0, 2001) * 0.01
    kw = dict(amplitude=2.0, period=10.0, ramp=10.0)
    T, system = run_blocks(cfg, times, **kw)
    st = system.stepper
    assert system.scheme == GA and st.choice.coarsest == 0 and st.min_level == 0
    assert st.level >= 0 and "steps up to" not in system.start_report
    interval = CHECK_STEPS * st.h_max
    assert st.check_interval == pytest.approx(interval) and interval > 2 * st.CHECK_INTERVAL
    assert system.accuracy_checks <= times[-1] / interval + 10
    ref = reference(cfg, times, **kw)
    assert np.max(np.abs(T - ref)) < 1e-2 * ref.max()
