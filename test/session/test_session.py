"""The node's and replay's data path without ROS (mooring_ros.session.Session): input checks,
multi-body stepping, restarts, rejection counters and the diagnostics values. Plain values in,
publications out; runs where rclpy is not installed (test_layers runs it with rclpy blocked).
The message side (decoding, encoding) is test_pipeline's."""
import numpy as np
import pytest

from support.bag_files import odometry
from support import CONFIG_DIR
from mooring_ros.io.message_fields import Stamp, stamp_ns, stamp_to_sec
from mooring_ros.io.motion import Harmonic, HarmonicMotion
from mooring_ros.session import ERROR, OK, STALE, WARN, Session, defaults


class Collect(Session):
    """A session that keeps its publications."""

    def __init__(self, *args, **kwargs):
        self.sent = []
        super().__init__(*args, **kwargs)

    def publish(self, pub):
        self.sent.append(pub)


def make_pipe(config="ecn_conf2", **changes):
    warnings = []
    pipe = Collect(defaults(config=config, **changes), warnings.append)
    return pipe, pipe.sent, warnings


def feed(pipe, m, body=None):
    """An Odometry (any object with its fields) into the session, as the ROS layer does."""
    p, q = m.pose.pose.position, m.pose.pose.orientation
    v, w = m.twist.twist.linear, m.twist.twist.angular
    pipe.odometry(m.header.stamp, m.header.frame_id, m.child_frame_id,
                  (p.x, p.y, p.z, q.x, q.y, q.z, q.w), (v.x, v.y, v.z, w.x, w.y, w.z), body)


def sec_to_stamp(t):
    ns = int(round(t * 1e9))
    return Stamp(ns // 1_000_000_000, ns % 1_000_000_000)


def test_bad_nanosec_is_rejected_not_read_as_seconds():
    pipe, sent, _ = make_pipe()
    still = HarmonicMotion([])
    feed(pipe, odometry(still, 0.0, Stamp(10, 0), "world", "platform"))
    n = len(sent)
    feed(pipe, odometry(still, 0.0, Stamp(10, 1_999_999_999), "world",
                        "platform"))
    assert len(sent) == n and pipe.counters.counts["bad_stamp"] == 1
    assert pipe.system.time == 10.0


def test_inputs_in_other_frames_are_rejected_and_counted():
    # (stamps a second or more apart: within max_stamp_gap, not a jump)
    pipe, sent, warnings = make_pipe("ecn_conf1", input="pose_twist", max_stamp_gap=10.0)
    still = HarmonicMotion([])
    feed(pipe, odometry(still, 0.0, Stamp(1, 0), "world", "platform"))
    feed(pipe, odometry(still, 0.0, Stamp(2, 0), "map", "platform"))
    feed(pipe, odometry(still, 0.0, Stamp(3, 0), "world", "base_link"))
    assert [stamp_to_sec(p.stamp) for p in sent] == [1.0]
    assert pipe.counters.counts["wrong_frame"] == 2

    def pose(t, frame):
        pipe.pose(Stamp(t, 0), frame, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))

    def twist(t, frame, vx):
        pipe.twist(Stamp(t, 0), frame, (vx, 0.0, 0.0), (0.0, 0.0, 0.0))
    pose(4, "map")
    assert pipe.counters.counts["wrong_frame"] == 3
    twist(5, "map", 0.3)                 # not read as platform axes: rejected
    assert pipe.counters.counts["wrong_frame"] == 4 and pipe.last_twist is None
    twist(5, "platform", 0.3)
    pose(5, "world")
    assert pipe.counters.counts["wrong_frame"] == 4
    assert pipe.system.body_state("platform")[1].linear[0] == pytest.approx(0.3)  # the twist's
    assert any("'map' is not 'world'" in w for w in warnings)


@pytest.mark.parametrize("age", [0.0, 0.005, 0.02])
def test_timer_mode_accepts_inputs_older_than_the_solver_time(age):
    """The timer advances the solver to the clock; inputs stamped a few ms before it are fresh
    (issue 14.2): they are ordered against the previous input, not the solver."""
    pipe, sent, _ = make_pipe("ecn_conf1", tick="timer", rate=100.0)
    motion = HarmonicMotion([Harmonic("surge", 0.05, 2.0)])
    for k in range(50):
        now = 100.0 + 0.01 * k
        pipe.on_timer(sec_to_stamp(now))        # the timer ticks, then the input arrives
        feed(pipe, odometry(motion, now - age, sec_to_stamp(now - age), "world",
                            "platform"))
    assert pipe.counters.counts["stamp_backwards"] == 0
    assert pipe.ticks == 49
    assert pipe.target[1] == sec_to_stamp(now - age)
    feed(pipe, odometry(motion, 0.0, sec_to_stamp(100.0), "world", "platform"))
    assert pipe.counters.counts["stamp_backwards"] == 1      # really backwards: still refused
    # (by more than max_stamp_gap: a clock reset, a restart; test_a_clock_reset_back...)


def wrenches(sent):
    """(stamp ns, force in platform axes) of every publication: mooring/wrench's values."""
    return [(stamp_ns(p.stamp), p.out.wrench_in_body(p.pose)[0]) for p in sent]


def assert_sane(pipe, sent):
    """Nothing non-finite or beyond EA x breaking_strain was published."""
    limit = max(ln.type.EA for ln in pipe.cfg.lines) * pipe.p["breaking_strain"]
    for p in sent:
        data = np.r_[p.out.fairlead_tension, p.out.anchor_tension]
        assert np.all(np.isfinite(data)) and max(data) <= limit
        f = p.out.wrench_in_body(p.pose)[0]
        assert np.all(np.isfinite(f)) and np.linalg.norm(f) <= 3 * limit


def test_solver_divergence_restarts_at_the_pose_and_every_input_is_answered():
    pipe, sent, warnings = make_pipe("ecn_conf2")
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    pipe.system.set_dt(3.0 * pipe.system.dt_limit, check=False)   # force the explicit scheme to blow up
    stamps = [sec_to_stamp(0.05 * k) for k in range(40)]
    levels = []
    for k, st in enumerate(stamps):
        feed(pipe, odometry(motion, 0.05 * k, st, "world", "platform"))
        assert pipe.system.time == pytest.approx(0.05 * k)     # no rollback behind the input
        assert np.all(np.isfinite(pipe.system.r))
        levels.append(pipe.report().level)
    assert pipe.counters.counts["solver_diverged"] >= 1
    assert [s for s, _ in wrenches(sent)] == [stamp_ns(s) for s in stamps]
    assert_sane(pipe, sent)
    assert ERROR in levels
    assert any("restarted from static equilibrium" in w for w in warnings)
    # with a sane step again: answered, and no ERROR once the divergence has been reported
    pipe.system.set_dt(0.8 * pipe.system.dt_limit)
    for k in range(40, 45):
        feed(pipe, odometry(motion, 0.05 * k, sec_to_stamp(0.05 * k), "world",
                            "platform"))
    pipe.report()
    assert pipe.report().level == WARN
    assert len(wrenches(sent)) == 45


def still_odom(t, dx=0.0, dz=0.0, vx=0.0):
    m = odometry(HarmonicMotion([]), 0.0, sec_to_stamp(t), "world", "platform")
    m.pose.pose.position.x += dx
    m.pose.pose.position.z += dz
    m.twist.twist.linear.x = vx
    return m


def test_implausible_poses_are_rejected_with_their_own_counters():
    """Issue 14.1 on OC4: z = +100 m, fairleads below the seabed, teleports."""
    pipe, sent, _ = make_pipe("oc4_semisubmersible")
    c = pipe.counters.counts
    feed(pipe, still_odom(1.0, dz=100.0))              # fairleads 86 m above the water
    assert c["above_water"] == 1 and not sent
    feed(pipe, still_odom(1.05))
    feed(pipe, still_odom(1.10, dz=-236.0))            # fairleads at z = -250
    assert c["below_seabed"] == 1
    feed(pipe, still_odom(1.15, dx=10.0))              # 10 m in 0.05 s: 200 m/s
    assert c["implausible_speed"] == 1
    feed(pipe, still_odom(1.20, vx=50.0))              # a twist of 50 m/s
    assert c["implausible_speed"] == 2
    feed(pipe, still_odom(1.25, dx=2.0))               # 0.2 s after 1.05: 300 m/s^2
    assert c["implausible_acceleration"] == 1
    feed(pipe, still_odom(1.30, dx=0.001))             # plausible
    feed(pipe, still_odom(9.0, dx=30.0))               # 7.7 s ahead at once: not taken ...
    assert c["stamp_ahead"] == 1
    feed(pipe, still_odom(9.05, dx=30.0))              # ... it goes on from there: a restart
    assert c["stamp_gap"] == 1
    assert [s for s, _ in wrenches(sent)] == [stamp_ns(sec_to_stamp(t))
                                              for t in (1.05, 1.30, 9.05)]
    assert_sane(pipe, sent)
    assert c["solver_diverged"] == 0


def test_absurd_outputs_are_never_published():
    """With the plausibility limits off, a 55 m teleport in 0.05 s drives the lines to
    ~1e8 N (issue 14.1): treated as a divergence, restarted, never published."""
    pipe, sent, _ = make_pipe("oc4_semisubmersible", max_fairlead_speed=1e9,
                              max_fairlead_acceleration=1e12)
    for k in range(10):
        feed(pipe, still_odom(1.0 + 0.05 * k))
    feed(pipe, still_odom(1.5, dx=55.0))
    feed(pipe, still_odom(1.55, dx=55.0))
    assert pipe.counters.counts["solver_diverged"] >= 1
    assert len(wrenches(sent)) == 12
    assert_sane(pipe, sent)


def surge_sway(pipe, sent, teleport=0.0, gap=None):
    """OC4 in pure surge (2 m, 20 s) at 20 Hz for 40 s, with a surge teleport of ``teleport`` m
    at t = 10 s (and back) or no inputs over ``gap``; the largest sway and surge forces after
    30 s."""
    motion = HarmonicMotion([Harmonic("surge", 2.0, 20.0)])
    for k in range(801):
        t = 0.05 * k
        if gap and gap[0] < t < gap[1]:
            continue
        m = odometry(motion, t, sec_to_stamp(t), "world", "platform")
        if teleport and k == 200:
            m.pose.pose.position.x += teleport
            m.twist.twist.linear.x = 0.0
        feed(pipe, m)
    late = [f for s, f in wrenches(sent) if s >= 30e9]
    return max(abs(f[1]) for f in late), max(abs(f[0]) for f in late)


@pytest.mark.parametrize("case", ["teleport", "stamp_jump", "accepted_jump"])
def test_a_teleport_or_stamp_jump_leaves_no_lasting_sway(case):
    """Issue 14.1: after a 10 m teleport in 0.05 s a pure surge showed +-45 kN of sway 30 s
    later. The teleport excited the node-to-node (zig-zag) modes of the lines, which the Morison
    drag at segment midpoints (mean of two node velocities) does not see and nothing else
    damps; the mirror lines 1 and 3 then drift apart from round-off. Such a teleport is now
    refused as implausible; a stamp jump restarts from static equilibrium; a 5 cm jump (120
    m/s^2, under the limits) is accepted and leaves nothing behind. Reference: the mirror
    symmetry of OC4 about the x-z plane (no sway force in pure surge)."""
    pipe, sent, _ = make_pipe("oc4_semisubmersible", markers_every=1000)
    sway, surge = surge_sway(pipe, sent, teleport={"teleport": 10.0, "accepted_jump": 0.05}
                             .get(case, 0.0), gap=(5.0, 10.0) if case == "stamp_jump" else None)
    assert surge > 1e4
    assert sway < 1e-6 * surge, (sway, surge)
    kind = {"teleport": "implausible_speed", "stamp_jump": "stamp_gap"}.get(case)
    # after the jump (fed at once, no clock): its first input is refused as stamp_ahead, the
    # second restarts (item 8)
    assert sum(pipe.counters.counts.values()) == {None: 0, "stamp_gap": 2}.get(kind, 1)
    if kind:
        assert pipe.counters.counts[kind] == 1


def test_diagnostics_say_stale_after_input_timeout_without_input():
    now = [100.0]
    pipe = Collect(defaults(config="ecn_conf1", input_timeout=2.5), lambda w: None,
                   clock=lambda: now[0])
    for k in range(3):
        feed(pipe, still_odom(1.0 + 0.1 * k))
        now[0] += 0.1
    st = pipe.report()
    assert st.level == OK
    now[0] += 2.0                                   # 2.1 s without input: not yet
    assert pipe.report().level == OK
    now[0] += 28.0                                  # 30 s
    st = pipe.report()
    assert st.level == STALE and "no platform motion for 30.1 s" in st.message
    assert st.values["input_age"] == "30.100"
    feed(pipe, still_odom(40.0))                  # input again: fresh (a restart, counted)
    assert pipe.report().level == WARN


def test_sequence_gaps_count_inputs_lost_before_the_node_took_them():
    from mooring_ros.session.drops import SequenceGaps
    g = SequenceGaps()
    assert [g.seen(s) for s in (5, 6, 9, 10, 14)] == [0, 0, 2, 0, 3] and g.lost == 5
    # a second publisher interleaved: its numbers start again at 1
    for a, b in zip(range(15, 25), range(1, 11)):
        g.seen(a)
        g.seen(b)
    assert g.lost == 5
    g.seen(30)
    g.seen(13)
    assert g.lost == 5 + 5 + 2
    assert g.seen(None) == 0                           # middleware without numbers
    pipe, _, warnings = make_pipe("ecn_conf1")
    for seq in (1, 2, 3, 7, 8):
        pipe.note_sequence("platform/odom", seq)
        feed(pipe, still_odom(1.0 + 0.01 * seq))
    st = pipe.report()
    assert st.values["dropped_inputs"] == 3
    assert st.level == WARN
    assert any("3 inputs on platform/odom were dropped" in w for w in warnings)


def test_diagnostics_report_the_step_and_warn_when_the_tolerance_is_not_met(tmp_path):
    """Issue 9: the node reports the step in use and raises a WARN when the error estimate
    exceeds solver.tolerance (here a fixed expert dt, with an abrupt start that snaps)."""
    import yaml
    from mooring_ros.core.system import MooringSystem
    from mooring_ros.core.config import load
    cfg_data = yaml.safe_load((CONFIG_DIR / "ecn_conf1.yaml").read_text())
    dt = 0.8 * MooringSystem(load(CONFIG_DIR / "ecn_conf1.yaml")).dt_limit
    cfg_data["solver"].update(dt=dt, tolerance=1e-4)
    path = tmp_path / "fixed.yaml"
    path.write_text(yaml.safe_dump(cfg_data))
    params = defaults(config=str(path))
    pipe = Collect(params, lambda w: None)
    motion = HarmonicMotion([Harmonic("surge", 0.125, 3.16)])
    for k in range(0, 200):
        feed(pipe, odometry(motion, 0.01 * k, sec_to_stamp(0.01 * k), "world", "platform"))
    status = pipe.report()
    values = status.values
    assert float(values["solver_dt"]) == pytest.approx(dt, rel=1e-3)
    assert values["accuracy_exceeded"] > 0
    assert status.level == WARN and "solver.tolerance" in status.message
    # the default (step chosen by the tolerance) on a smooth start: no such warning
    params["config"] = "ecn_conf1"
    calm = Collect(params, lambda w: None)
    ramped = HarmonicMotion([Harmonic("surge", 0.125, 3.16)], ramp=6.32)
    for k in range(0, 200):
        feed(calm, odometry(ramped, 0.01 * k, sec_to_stamp(0.01 * k), "world", "platform"))
    status = calm.report()
    assert status.level == OK
    assert status.values["accuracy_exceeded"] == 0


def test_start_up_parameter_chooses_the_start_and_the_log_says_it():
    """The node's start_up parameter overrides the config's start_up.method; each start is
    said in the log once (the first input's, not the warm-up's): a start other than the
    converged equilibrium as a warning, the converged equilibrium as information."""
    pipe, sent, warnings = make_pipe("ecn_conf1", start_up="unrelaxed")
    assert pipe.cfg.start_up.method == "unrelaxed"
    feed(pipe, odometry(HarmonicMotion([]), 0.0, Stamp(1, 0), "world", "platform"))
    said = [w for w in warnings if w.startswith("start:")]
    assert said == [pipe.system.start_report]
    assert said[0].startswith("start: MoorDyn's unrelaxed start")
    infos, warnings = [], []
    quiet = Collect(defaults(config="ecn_conf1"), warnings.append, info=infos.append)
    feed(quiet, odometry(HarmonicMotion([]), 0.0, Stamp(1, 0), "world", "platform"))
    assert not [w for w in warnings if w.startswith("start:")]
    assert infos == [quiet.system.start_report]
    assert infos[0].startswith("start: the static equilibrium (Newton-Raphson from each line's "
                               "catenary) converged: largest node acceleration at rest ")
