"""Integrators: order of accuracy against exact solutions, and the stable-step estimate."""
import math

import numpy as np
import pytest

from mooring_ros.core import integrators
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.system import MooringSystem, SolverDiverged, StabilityError
from support import load
from support import reference_schemes

NAMES = ("central_difference", "rkn", "abm", "rk4")
ORDER = {"central_difference": 2, "rkn": 4, "abm": 4, "rk4": 4}


def damped_error(name, n, zeta=0.05):
    """Error at t = 2 pi of x'' = -x - 2 zeta x', x(0) = 1, x'(0) = 0."""
    it = reference_schemes.create(name)
    r, v = np.array([[1.0]]), np.array([[0.0]])
    h = 2 * math.pi / n
    for i in range(n):
        r, v = it.step(i * h, h, r, v, lambda t, r, v: -r - 2 * zeta * v)
    wd = math.sqrt(1 - zeta ** 2)
    T = 2 * math.pi
    exact = math.exp(-zeta * T) * (math.cos(wd * T) + zeta / wd * math.sin(wd * T))
    return abs(r[0, 0] - exact)


@pytest.mark.parametrize("name", NAMES)
def test_order_of_accuracy(name):
    e1, e2 = damped_error(name, 800), damped_error(name, 1600)
    assert math.log2(e1 / e2) == pytest.approx(ORDER[name], abs=0.4)


@pytest.mark.parametrize("name", ["central_difference", "rkn", "rk4"])
def test_declared_stability_limit_is_sharp(name):
    """Stable just inside the declared omega*h limit, unstable just outside it."""
    def grows(wh, steps=20000):
        it = reference_schemes.create(name)
        r, v = np.array([[1.0]]), np.array([[0.0]])
        for _ in range(steps):
            r, v = it.step(0.0, wh, r, v, lambda t, r, v: -r)
            if not np.isfinite(r).all() or abs(r[0, 0]) > 2.0:
                return True
        return False
    lim = integrators.create(name).stability
    assert not grows(0.97 * lim)
    assert grows(1.1 * lim)


def test_abm_limit_is_safe_but_not_sharp():
    """ABM grows slowly on an undamped oscillator at any step (weakly unstable on the imaginary
    axis); at its declared limit that growth stays small and any damping suppresses it."""
    lim = integrators.create("abm").stability

    def amplitude(wh, zeta, steps=20000):
        it = reference_schemes.create("abm")
        r, v = np.array([[1.0]]), np.array([[0.0]])
        peak = 1.0
        for _ in range(steps):
            r, v = it.step(0.0, wh, r, v, lambda t, r, v: -r - 2 * zeta * v)
            peak = max(peak, abs(r[0, 0]))
        return peak
    assert amplitude(lim, 0.0) < 10.0
    assert amplitude(lim, 0.001) < 1.01
    assert amplitude(1.4 * lim, 0.0) > 100.0


def test_unknown_integrator():
    with pytest.raises(ValueError, match="solver.integrator: unknown integrator 'euler'"):
        integrators.create("euler")


def test_requested_step_beyond_limit_is_refused():
    cfg = load("ecn_conf2")
    limit = MooringSystem(cfg).dt_limit
    with pytest.raises(StabilityError) as err:
        MooringSystem(cfg.with_solver(dt=1.2 * limit))
    msg = str(err.value)
    assert "solver.dt" in msg and "stable limit" in msg and "'chain'" in msg
    assert f"{limit:.4g}" in msg


@pytest.mark.parametrize("name", NAMES)
def test_stable_step_estimate_on_the_ecn_chain(name):
    """At 0.9 of the estimate the chain stays at rest; at 1.5x (ABM: 3x) a small disturbance grows until the
    tension is wrong by more than 10 %, or the state blows up and is rolled back."""
    cfg = load("ecn_conf1").with_solver(integrator=name)
    ok = MooringSystem(cfg.with_solver(dt=0.9 * MooringSystem(cfg).dt_limit))
    pose = Pose.from_euler(0, 0, 0)
    T0 = ok.step(0.0, pose).fairlead_tension[0]
    T1 = ok.step(0.1, pose).fairlead_tension[0]
    assert T1 == pytest.approx(T0, rel=1e-6)

    bad = MooringSystem(cfg.with_solver(tolerance=0.0))   # the scheme alone, no step control
    bad.step(0.0, pose)
    # bypass the check to show that the limit is real (ABM's is set with a margin, see above)
    bad.set_dt((3.0 if name == "abm" else 1.5) * bad.dt_limit, check=False)   # unstable
    bad.r[5, 2] += 1e-4                   # a small disturbance to excite the top mode
    try:
        worst = max(abs(bad.step(0.05 * k, pose).fairlead_tension[0] - T0) / T0
                    for k in range(1, 41))
    except SolverDiverged as exc:
        assert "rolled back" in str(exc)
        assert np.all(np.isfinite(bad.r))
    else:
        assert worst > 0.1


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("zeta", [0.02, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0])
def test_damped_stability_estimate_is_safe(name, zeta):
    """The declared limit on a damped oscillator is never above the measured one."""
    it = integrators.create(name)
    limit = it.stability * float(it.damped_factor(np.array(zeta)))

    def grows(wh, steps=3000):
        s = reference_schemes.create(name)
        r, v = np.array([[1.0]]), np.array([[0.0]])
        for _ in range(steps):
            r, v = s.step(0.0, wh, r, v, lambda t, r, v: -r - 2 * zeta * v)
            if not np.isfinite(r).all() or abs(r[0, 0]) > 10:
                return True
        return False
    assert not grows(0.99 * limit)


def test_compiled_central_difference_loop_equals_the_python_scheme():
    """MooringSystem runs central_difference's substeps compiled; the Python scheme (validated
    above against exact solutions) gives the same state, with friction and snaps."""
    from mooring_ros.io.motion import Harmonic, HarmonicMotion

    cfg = load("ecn_conf2").with_line_type("din5685a_chain", compression=False)
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    a, b = MooringSystem(cfg), MooringSystem(cfg)
    reference_schemes.use_python_schemes(b)   # the Python scheme, not the compiled path
    for k in range(200):
        t = 0.01 * k
        oa, ob = a.step(t, *motion(t)), b.step(t, *motion(t))
    assert np.max(np.abs(a.r - b.r)) < 1e-9
    assert oa.fairlead_tension == pytest.approx(ob.fairlead_tension, rel=1e-9)
    assert np.max(np.abs(a.lines.seabed.p0 - b.lines.seabed.p0)) < 1e-9


@pytest.mark.parametrize("name", ["rk4", "rkn"])
def test_friction_state_is_committed_from_the_accepted_state(name):
    """Review fix (issue 9): RK4 and RKN end a step on a trial state (k4 at r + h v3); the stick
    springs must be committed from the accepted state (section 4.4.4). Here the scheme's last
    evaluation has a resting node on the seabed, the accepted state has it lifted off: its
    spring origin must move with it (reset), not slide as if it were still in contact."""
    scheme = integrators.create(name)
    assert not scheme.ends_on_accepted_state
    system = MooringSystem(load("ecn_conf1"))
    system.step(0.0, Pose())
    lines, sb = system.lines, system.lines.seabed
    k = 3                                         # a node resting on the seabed
    assert sb.z_contact[k] - system.r[k, 2] > 0.0
    trial, accepted = system.r.copy(), system.r.copy()
    accepted[k, 2] = sb.z_contact[k] + 0.01       # lifted off
    accepted[k, 0] += 0.002
    v = np.zeros_like(trial)
    lines.accelerations(trial, v)                 # the scheme's last stage
    lines.commit(accepted, None if scheme.ends_on_accepted_state else v)
    assert sb.p0[k] == pytest.approx(accepted[k, :2], abs=1e-15)
    central = integrators.create("central_difference")
    assert central.ends_on_accepted_state           # its last evaluation is at x_{n+1}
