"""MooringSystem.snapshot / restore (as MoorDyn's SaveState / LoadState) and reset.

The reference is the uninterrupted run itself: a run that snapshots its state at a tick, is
driven elsewhere (another motion, which changes every part of the state: nodes, integrator
history, step control, seabed stick origins, kinematics windows, failures), restored, and then
driven on with the original motion must give every output of every later tick bit for bit as
the run that was never interrupted (np.array_equal), on every tick path: the one-call compiled
central difference, the general path with RK4 under step control, quasi-static, a network with
free points and a line failure after the snapshot, and a sea with waves (kinematics windows).
"""
from dataclasses import fields, replace

import numpy as np
import pytest

from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.network import Failure
from mooring_ros.core.system import MooringSystem
from mooring_ros.io.motion import Harmonic, HarmonicMotion
from support import CONFIG_DIR, load

MOTION = HarmonicMotion([Harmonic("surge", 2.0, 8.0), Harmonic("heave", 1.0, 5.0),
                         Harmonic("pitch", 0.05, 9.0)])
OTHER = HarmonicMotion([Harmonic("sway", 4.0, 3.0), Harmonic("yaw", 0.1, 4.0)])


def _oc4(**solver):
    return load("oc4_semisubmersible").with_segments(20).with_solver(**solver)


def _waves():
    cfg = _oc4()
    waves = config.Waves(type="jonswap", hs=6.0, tp=10.0, seed=3, components=40, ramp=2.0)
    return replace(cfg, environment=replace(cfg.environment, waves=waves))


def _network():
    cfg = config.load(CONFIG_DIR / "moordyn" / "oc3_hywind_delta.dat")
    return replace(cfg, failures=(Failure("f1", point="point3", lines=("line2",), time=2.3),))


CASES = {
    "central_difference_one_call": _oc4(),
    "rk4_tolerance": _oc4(integrator="rk4", tolerance=1e-4),
    "quasi_static": _oc4(mode="quasi-static"),
    "network_free_points": config.load(CONFIG_DIR / "chain_polyester_clump.yaml"),
    "network_failure": _network(),
    "waves": _waves(),
}


def _poses(cfg, motion, t):
    """The first body moved by ``motion`` about its initial pose (the others at theirs)."""
    pose, twist = motion(t)
    p0 = Pose.from_euler(*cfg.bodies[0].initial_pose)
    return Pose(pose.position + p0.position, pose.orientation), twist


def _step(system, cfg, motion, t):
    return system.step(t, *_poses(cfg, motion, t))


def _assert_same(a, b):
    for f in fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray):
            assert x.dtype == y.dtype and np.array_equal(x, y), f.name
        else:
            assert x == y, f.name


@pytest.mark.parametrize("name", list(CASES))
def test_restored_run_equals_the_uninterrupted_run_bit_for_bit(name):
    cfg = CASES[name]
    times = np.round(np.arange(0.0, 4.0 + 1e-9, 0.05), 12)
    k = 30                                     # snapshot after tick k (t = 1.5 s)
    ref = MooringSystem(cfg)
    expected = [_step(ref, cfg, MOTION, t) for t in times]
    system = MooringSystem(cfg)
    for t in times[:k + 1]:
        _step(system, cfg, MOTION, t)
    state = system.snapshot()
    assert state.time == times[k] == system.time
    for t in times[k + 1:k + 40]:              # elsewhere: another motion, through the failure
        _step(system, cfg, OTHER, t)
    for attempt in range(2):                   # the snapshot stays valid after a restore
        system.restore(state)
        assert system.time == times[k] and system.started
        for t, out in zip(times[k + 1:], expected[k + 1:]):
            _assert_same(_step(system, cfg, MOTION, t), out)
    assert system.steps == ref.steps and system.ticks == ref.ticks
    if name == "central_difference_one_call":
        assert ref.one_call_ticks == ref.ticks > 0 and system.one_call_ticks == ref.one_call_ticks
    if name == "network_failure":
        assert expected[-1].released[1, 1] and not expected[k].released[1, 1]


def test_restore_refuses_another_systems_snapshot():
    a, b = MooringSystem(_oc4()), MooringSystem(load("umaine_spar"))
    a.step(0.0, Pose.from_euler(*a.cfg.initial_pose))
    with pytest.raises(ValueError, match="restore: not a snapshot of this system"):
        b.restore(a.snapshot())


def test_reset_starts_again_from_static_equilibrium():
    """After reset() the next step is the static equilibrium: the same outputs as the first
    step of a new system, and the counters start again."""
    cfg = _oc4()
    fresh = MooringSystem(cfg)
    first = _step(fresh, cfg, MOTION, 0.7)
    system = MooringSystem(cfg)
    assert not system.started and system.time is None
    for t in (0.0, 0.1, 0.2):
        _step(system, cfg, OTHER, t)
    assert system.started and system.steps > 0
    system.reset()
    assert not system.started and system.time is None and system.steps == 0
    _assert_same(_step(system, cfg, MOTION, 0.7), first)


def test_topology_is_read_only_and_names_the_lines():
    system = MooringSystem(config.load(CONFIG_DIR / "chain_polyester_clump.yaml"))
    top = system.topology
    assert top.line_names == tuple(ln.name for ln in system.cfg.lines)
    assert top.free_points == tuple(p.name for p in system.cfg.points if p.kind == "free")
    assert top.body_names == tuple(b.name for b in system.cfg.bodies)
    for j, ln in enumerate(system.cfg.lines):
        nodes = top.line_nodes(j)
        assert nodes.stop - nodes.start == ln.segments + 1
        assert np.all(top.node_line[nodes] == j)
    with pytest.raises(ValueError):
        top.first[0] = 3
    with pytest.raises(AttributeError):
        top.line_names = ()
    with pytest.raises(AttributeError):
        setattr(system, "t", None)            # the old "not started" write is refused


def test_body_state_is_the_last_pose_and_twist():
    cfg = _oc4()
    system = MooringSystem(cfg)
    name = system.topology.body_names[0]
    pose0, _ = system.body_state(name)
    np.testing.assert_array_equal(pose0.position, cfg.bodies[0].initial_pose[:3])
    pose, twist = Pose.from_euler(1.0, 0.0, 0.0), Twist(np.array([0.1, 0.0, 0.0]))
    system.step(0.0, pose, twist)
    assert system.body_state(name) == (pose, twist)
    with pytest.raises(ValueError, match="body: unknown body 'nope'"):
        system.body_state("nope")
