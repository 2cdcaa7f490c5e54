"""RK4, RKN and ABM step in the compiled kernel (issue 12.2): the same arithmetic as the Python
schemes of test/reference_schemes.py, the reference (``use_python_schemes``).
Checked on a seabed with friction (ECN), a platform mooring (OC4) and a network with free points
(chain-polyester-clump), and the OC4 lines in a JONSWAP sea (fluid kinematics at every stage),
over a prescribed motion with the step control on."""
import math

import numpy as np
import pytest

from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.system import MooringSystem
from support import CONFIG_DIR
from support.reference_schemes import use_python_schemes


def run(cfg, compiled, amplitude, period, ticks, dt_out, prepare=None):
    system = MooringSystem(cfg)
    if not compiled:
        use_python_schemes(system)
    if prepare is not None:          # (a test's change to the system before its first step)
        prepare(system)
    out = []
    for k in range(ticks):
        t = k * dt_out
        w = 2 * math.pi / period
        # from rest: x = A (1 - cos w t)
        x, u = amplitude * (1 - math.cos(w * t)), amplitude * w * math.sin(w * t)
        o = system.step(t, Pose.from_euler(x, 0, 0, 0, 0, 0),
                        Twist(np.array([u, 0.0, 0.0]), np.zeros(3)))
        out.append(np.concatenate([o.fairlead_tension, o.anchor_tension, o.force, o.moment]))
    return np.array(out), system


@pytest.mark.parametrize("scheme", ["rk4", "rkn", "abm"])
@pytest.mark.parametrize("name,amplitude,period,ticks,dt_out", [
    ("ecn_conf1", 0.1, 1.58, 60, 0.01),
    ("oc4_semisubmersible", 2.0, 10.0, 40, 0.05),
    ("chain_polyester_clump", 2.0, 10.0, 40, 0.05),
    ("oc4_in_waves", 2.0, 10.0, 40, 0.05),
])
def test_compiled_scheme_equals_the_python_scheme(scheme, name, amplitude, period, ticks, dt_out):
    if name == "oc4_in_waves":
        from dataclasses import replace
        cfg = config.load(CONFIG_DIR / "oc4_semisubmersible.yaml")
        sea = config.Waves(type="jonswap", hs=8.0, tp=12.0, seed=1, components=50, ramp=1.0)
        cfg = replace(cfg, environment=replace(cfg.environment, waves=sea))
    else:
        cfg = config.load(CONFIG_DIR / f"{name}.yaml")
    # (ABM's stable step is below the network config's fixed dt: the default step for it)
    cfg = cfg.with_solver(integrator=scheme, **({"dt": 0.0} if scheme == "abm" else {}))
    fast, sf = run(cfg, True, amplitude, period, ticks, dt_out)
    ref, sr = run(cfg, False, amplitude, period, ticks, dt_out)
    assert sf.steps == sr.steps > ticks                    # the same steps chosen
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-9)
    assert np.max(np.abs(fast - ref) / scale) < 1e-9
    assert np.allclose(sf.r, sr.r, rtol=0, atol=1e-9 * np.max(np.abs(sr.r)))


@pytest.mark.parametrize("name,dt,tolerance,amplitude,period,dt_out", [
    ("oc4_semisubmersible", 0.0, 1e-3, 2.0, 10.0, 0.01),     # default: step control on
    ("oc4_semisubmersible", 0.0025, 0.0, 2.0, 10.0, 0.01),   # a fixed step
    ("ecn_conf1", 2e-4, 0.0, 0.1, 1.58, 0.002),              # seabed friction
    ("ecn_conf2", 0.0, 1e-3, 0.125, 1.58, 0.01),             # windows, checks, refined steps
    ("oc3_hywind_delta", 0.0, 1e-3, 2.0, 10.0, 0.01),        # a delta bridle network, one body
])
def test_one_call_tick_equals_the_python_central_difference(name, dt, tolerance, amplitude,
                                                            period, dt_out):
    """Issue 12.3: the tick in one compiled call per window of the step control (body points,
    Hermite path, central-difference steps, end loads and outputs:
    kernel.tick_central_difference) against the Python central difference of
    reference_schemes driven piece by piece; the snap case refines its step."""
    cfg = config.load(CONFIG_DIR / f"{name}.yaml").with_solver(
        integrator="central_difference", dt=dt, tolerance=tolerance)
    ticks = 300
    fast, sf = run(cfg, True, amplitude, period, ticks, dt_out)
    ref, sr = run(cfg, False, amplitude, period, ticks, dt_out)
    assert sf.one_call_ticks > ticks // 2 and sr.one_call_ticks == 0
    assert sf.steps == sr.steps > ticks
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-9)
    assert np.max(np.abs(fast - ref) / scale) < 1e-9
    assert np.allclose(sf.r, sr.r, rtol=0, atol=1e-9 * np.max(np.abs(sr.r)))


@pytest.mark.slow          # (threads on a 2-core machine: 15 s for OC4)
@pytest.mark.parametrize("name", ["oc4_semisubmersible", "chain_polyester_clump"])
def test_parallel_lines_equal_one_thread(name):
    """Issue 12.5: the force kernel with the lines in parallel threads (kernel._accel_lines,
    numba prange over lines; solver.threads 2, or 0 = auto from PARALLEL_NODES nodes) gives the
    one-thread kernel's results: each line's arithmetic is the same, node by node.
    Checked on a platform mooring and on a network whose free points join the lines."""
    import numba
    cfg = config.load(CONFIG_DIR / f"{name}.yaml").with_solver(integrator="central_difference",
                                                               dt=0.0)
    runs = []
    for threads in (2, 1):
        system = MooringSystem(cfg.with_solver(threads=threads))
        assert system.parallel == (threads == 2 and numba.config.NUMBA_NUM_THREADS > 1)
        T = []
        for k in range(120):
            t = 0.02 * k
            x = 2.0 * (1 - math.cos(2 * math.pi * t / 5.0))
            o = system.step(t, Pose.from_euler(x, 0, 0, 0, 0, 0), Twist())
            T.append(np.concatenate([o.fairlead_tension, o.anchor_tension, o.force]))
        runs.append((np.array(T), system))
    (par, sp), (one, so) = runs
    assert numba.get_num_threads() >= 1 and sp.one_call_ticks == 0
    assert sp.steps == so.steps
    assert np.max(np.abs(par - one) / np.maximum(np.abs(one).max(axis=0), 1e-9)) < 1e-12


@pytest.mark.parametrize("value", [-1, 1.5, True, "two"])
def test_solver_threads_must_be_a_count(value):
    with pytest.raises(config.ConfigError, match=r"solver\.threads: expected an integer >= 0, "
                                                 f"got {value!r}"):
        config.load(CONFIG_DIR / "oc4_semisubmersible.yaml").with_solver(threads=value)


def test_automatic_threads_do_not_follow_another_systems_count():
    """solver.threads 0 (auto) on a system of PARALLEL_NODES nodes or more takes numba's thread
    count, whatever count another system set before (numba.set_num_threads is process-wide: a
    one-thread system forced parallel used to leave every later automatic system on one
    thread)."""
    import numba
    from mooring_ros.core import system as system_mod
    cfg = config.load(CONFIG_DIR / "oc4_semisubmersible.yaml")
    pose = Pose.from_euler(*cfg.initial_pose)
    small = MooringSystem(cfg.with_solver(integrator="central_difference", threads=0))
    assert small.threads == 1 and not small.parallel
    small.parallel = True                        # forced on with its one thread
    small.step(0.0, pose, Twist())
    small.step(0.01, pose, Twist())
    assert numba.get_num_threads() == 1
    per_line = -(-system_mod.PARALLEL_NODES // 3)
    big_cfg = cfg.with_segments(per_line).with_solver(integrator="central_difference", threads=0)
    big = MooringSystem(big_cfg)
    assert big.lines.n_nodes >= system_mod.PARALLEL_NODES
    assert big.threads == numba.config.NUMBA_NUM_THREADS
    assert big.parallel == (numba.config.NUMBA_NUM_THREADS > 1)
    big.step(0.0, pose, Twist())
    big.step(0.01, pose, Twist())
    assert numba.get_num_threads() == numba.config.NUMBA_NUM_THREADS
