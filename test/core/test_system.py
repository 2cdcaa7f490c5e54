"""MooringSystem.step: input checks, frame invariances, rigid-body kinematics, quasi-static mode."""
import math
from dataclasses import replace

import numpy as np
import pytest

from mooring_ros.core.kinematics import (Pose, Twist, euler_rates_to_omega, quaternion_from_euler,
                                         rotation_matrix)
from mooring_ros.core.system import MooringSystem
from support import load


def test_quaternion_matches_fixed_axis_rpy():
    roll, pitch, yaw = 0.1, -0.2, 0.7
    Rx = np.array([[1, 0, 0], [0, math.cos(roll), -math.sin(roll)], [0, math.sin(roll), math.cos(roll)]])
    Ry = np.array([[math.cos(pitch), 0, math.sin(pitch)], [0, 1, 0], [-math.sin(pitch), 0, math.cos(pitch)]])
    Rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
    assert np.allclose(rotation_matrix(quaternion_from_euler(roll, pitch, yaw)), Rz @ Ry @ Rx)


def test_euler_rates_to_angular_velocity_by_finite_difference():
    q = np.array([0.1, -0.2, 0.7])
    rates = np.array([0.3, -0.1, 0.2])
    h = 1e-6
    R0 = rotation_matrix(quaternion_from_euler(*(q - h * rates)))
    R1 = rotation_matrix(quaternion_from_euler(*(q + h * rates)))
    Rm = rotation_matrix(quaternion_from_euler(*q))
    W = (R1 - R0) / (2 * h) @ Rm.T            # skew matrix of omega (world)
    omega = np.array([W[2, 1], W[0, 2], W[1, 0]])
    assert np.allclose(euler_rates_to_omega(*q, rates), omega, atol=1e-8)


@pytest.mark.parametrize("pose,twist,message", [
    (Pose(np.array([0.0, np.nan, 0.0])), Twist(), "pose.position: must be finite"),
    (Pose(orientation=np.array([0.0, 0.0, 0.0, 1.1])), Twist(), "pose.orientation: quaternion norm"),
    (Pose(), Twist(np.array([np.inf, 0, 0])), "twist.linear: must be finite"),
    (Pose(), Twist(angular=np.zeros(2)), "twist.angular: expected 3 values"),
])
def test_bad_motion_is_rejected_by_field(pose, twist, message):
    s = MooringSystem(load("ecn_conf1"))
    s.step(0.0, Pose())
    s.step(0.1, Pose())
    assert s.one_call_ticks == 1           # the compiled tick, which checks the motion itself
    r = s.r.copy()
    with pytest.raises(ValueError, match=message):
        s.step(0.2, pose, twist)
    assert s.time == 0.1 and np.array_equal(s.r, r)    # nothing was advanced
    s.step(0.2, Pose())
    assert s.one_call_ticks == 2


def test_motion_of_lists_and_other_floats_steps_as_arrays():
    """A pose of lists or float32 arrays is the same motion as one of float64 arrays."""
    ref, other = MooringSystem(load("ecn_conf1")), MooringSystem(load("ecn_conf1"))
    for t in (0.0, 0.05, 0.1):
        x = 0.01 * t
        a = ref.step(t, Pose(np.array([x, 0.0, 0.0])), Twist(np.array([0.01, 0.0, 0.0])))
        b = other.step(t, Pose([x, 0, 0], np.array([0, 0, 0, 1], dtype=np.float32)),
                       Twist([0.01, 0.0, 0.0], np.zeros(3, dtype=np.float32)))
        assert np.array_equal(a.fairlead_force, b.fairlead_force)


def test_time_must_advance():
    s = MooringSystem(load("ecn_conf1"))
    s.step(1.0, Pose())
    with pytest.raises(ValueError, match="t: 1.0 does not advance past the previous time 1.0"):
        s.step(1.0, Pose())


def _shifted(cfg, dx, dy):
    lines = tuple(replace(ln, anchor=(ln.anchor[0] + dx, ln.anchor[1] + dy, ln.anchor[2]))
                  for ln in cfg.lines)
    return replace(cfg, lines=lines)


def _rotated_anchors(cfg, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    rot = lambda p: (c * p[0] - s * p[1], s * p[0] + c * p[1], p[2])   # noqa: E731
    return replace(cfg, lines=tuple(replace(ln, anchor=rot(ln.anchor)) for ln in cfg.lines))


def _drive(cfg, pose_at, twist_at, times):
    s = MooringSystem(cfg)
    return [s.step(t, pose_at(t), twist_at(t)) for t in times]


def test_translation_invariance():
    """Moving anchors and platform together by (dx, dy) leaves every tension unchanged.

    With compression stiffness (as OPASS): slack chain is chaotic in the start-up jerk and
    would amplify the round-off differences between the two frames.
    """
    cfg = load("ecn_conf2").with_line_type("din5685a_chain", compression=True)
    dx, dy = 37.0, -12.0
    w, A = 2 * math.pi / 1.58, 0.125
    times = np.arange(0, 80) * 0.01
    a = _drive(cfg, lambda t: Pose.from_euler(A * math.sin(w * t), 0, 0),
               lambda t: Twist(np.array([A * w * math.cos(w * t), 0, 0])), times)
    b = _drive(_shifted(cfg, dx, dy), lambda t: Pose.from_euler(dx + A * math.sin(w * t), dy, 0),
               lambda t: Twist(np.array([A * w * math.cos(w * t), 0, 0])), times)
    for oa, ob in zip(a, b):
        scale = 1e-6 * max(oa.fairlead_tension)
        assert ob.fairlead_tension == pytest.approx(oa.fairlead_tension, abs=scale)
        assert ob.force == pytest.approx(oa.force, abs=scale)


def test_yaw_rotation_invariance_of_the_platform():
    """Rotating the mooring layout by psi and yawing the platform by psi rotates the wrench.

    With compression stiffness, so that no segment goes slack in the start-up jerk: slack
    chain is chaotic and would amplify round-off differences between the two frames.
    """
    cfg = load("oc4_semisubmersible").with_segments(20).with_line_type("chain", compression=True)
    psi = 0.6
    Rz = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
    w, A = 2 * math.pi / 8.0, 2.0
    times = np.arange(0, 21) * 0.1
    surge = lambda t: np.array([A * math.sin(w * t), 0.0, 0.0])          # noqa: E731
    vel = lambda t: np.array([A * w * math.cos(w * t), 0.0, 0.0])        # noqa: E731
    a = _drive(cfg, lambda t: Pose.from_euler(*surge(t), 0.0, 0.05, 0.0),
               lambda t: Twist(vel(t)), times)
    q = lambda: quaternion_from_euler(0.0, 0.05, 0.0)                    # noqa: E731
    yawed = lambda t: Pose(Rz @ surge(t), _compose(psi, q()))            # noqa: E731
    b = _drive(_rotated_anchors(cfg, psi), yawed, lambda t: Twist(Rz @ vel(t)), times)
    for oa, ob in zip(a, b):
        assert ob.fairlead_tension == pytest.approx(oa.fairlead_tension, rel=1e-7)
        assert ob.force == pytest.approx(Rz @ oa.force, abs=1e-7 * np.linalg.norm(oa.force))
        assert ob.moment == pytest.approx(Rz @ oa.moment, abs=1e-7 * np.linalg.norm(oa.moment))


def _compose(yaw, q):
    """Quaternion of Rz(yaw) * R(q)."""
    z = np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)])
    x1, y1, z1, w1 = z
    x2, y2, z2, w2 = q
    return np.array([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
                     w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2])


def test_moment_is_sum_of_arm_cross_fairlead_force():
    cfg = load("oc4_semisubmersible").with_solver(mode="quasi-static")
    pose = Pose.from_euler(3.0, -1.0, 0.5, 0.02, 0.04, -0.1)
    s = MooringSystem(cfg)
    out = s.step(0.0, pose)
    R = pose.rotation()
    arms = np.array([R @ np.array(ln.fairlead) for ln in cfg.lines])
    expected = sum(np.cross(a, f) for a, f in zip(arms, out.fairlead_force))
    assert out.moment == pytest.approx(expected, rel=1e-12)
    fb, mb = out.wrench_in_body(pose)
    assert fb == pytest.approx(R.T @ out.force) and mb == pytest.approx(R.T @ out.moment)


def test_dynamic_approaches_quasi_static_for_slow_motion():
    """OC4 surge of 5 m over 200 s: the dynamic tension follows the catenary within 1 %."""
    cfg = load("oc4_semisubmersible").with_segments(30)
    w, A = 2 * math.pi / 200.0, 5.0
    pose = lambda t: Pose.from_euler(A * math.sin(w * t), 0, 0)         # noqa: E731
    twist = lambda t: Twist(np.array([A * w * math.cos(w * t), 0, 0]))   # noqa: E731
    times = np.arange(0, 51) * 1.0
    dyn = _drive(cfg, pose, twist, times)[-1]
    qs = _drive(cfg.with_solver(mode="quasi-static"), pose, twist, times)[-1]
    assert dyn.fairlead_tension == pytest.approx(qs.fairlead_tension, rel=0.01)
    assert np.max(np.abs(dyn.force - qs.force)) < 0.01 * np.max(np.abs(qs.force))


def test_first_step_is_the_static_state_and_reports_shape():
    cfg = load("umaine_spar")
    s = MooringSystem(cfg)
    out = s.step(0.0, Pose())
    assert out.nodes.shape == (sum(ln.segments + 1 for ln in cfg.lines), 3)
    for j, ln in enumerate(cfg.lines):
        nodes = out.nodes[s.line_nodes(j)]
        assert nodes[0] == pytest.approx(np.array(ln.anchor))
        assert nodes[-1] == pytest.approx(np.array(ln.fairlead))
    assert np.all(out.nodes[:, 2] >= -200.0 - 1e-6)


@pytest.mark.parametrize("integrator", ["central_difference", "rk4"])
def test_progress_within_a_long_output_interval(integrator):
    """Issue 26 item 6: a long tick reports its progress as it goes (the command line prints
    it at most once a second of wall time), not only between output rows; the results are
    those of a run without it."""
    cfg = load("ecn_conf1").overridden(integrator=integrator)
    seen = []
    runs = []
    for report in (True, False):
        s = MooringSystem(cfg)
        if report:
            s.set_step_progress(seen.append)
        pose = Pose.from_euler(*cfg.initial_pose)
        s.step(0.0, pose, Twist())
        runs.append(s.step(0.5, Pose.from_euler(0.01, 0, 0, 0, 0, 0), Twist()))
    assert len(seen) > 3
    assert all(0.0 < t <= 0.5 for t in seen) and seen == sorted(seen)
    assert np.array_equal(runs[0].fairlead_tension, runs[1].fairlead_tension)
