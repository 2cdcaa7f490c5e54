"""The node's data path (Pipeline) without a graph: input checks, stepping, outputs."""
import numpy as np
import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from builtin_interfaces.msg import Time as TimeMsg  # noqa: E402
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from conftest import CONFIG_DIR  # noqa: E402
from mooring_ros.io.motion import Harmonic, HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.pipeline import PARAMS, Pipeline  # noqa: E402
from mooring_ros.ros.platform_motion import odometry  # noqa: E402


def make_pipe(config="ecn_conf2", **changes):
    params = {k: v for k, (v, _) in PARAMS.items()}
    params.update(config=config, **changes)
    sent, warnings = [], []
    pipe = Pipeline(params, warnings.append, lambda topic, msg: sent.append((topic, msg)))
    return pipe, sent, warnings


def epoch_stamp(k, period_ns=20_000_000):
    """Epoch-like stamps (1.8e9 s) with odd nanoseconds: a float round trip changes them."""
    ns = 1_797_191_732_940_000_003 + k * period_ns
    return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)


def test_outputs_carry_the_input_stamp_unchanged():
    pipe, sent, _ = make_pipe()
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    stamps = [epoch_stamp(k) for k in range(30)]
    for k, st in enumerate(stamps):
        pipe.on_odom(odometry(motion, 0.02 * k, st, "world", "platform"))
    got = {}
    for topic, msg in sent:
        for m in getattr(msg, "markers", [msg]):
            if hasattr(m, "header"):
                got.setdefault(topic, []).append((m.header.stamp.sec, m.header.stamp.nanosec))
    want = [(s.sec, s.nanosec) for s in stamps]
    assert set(got) >= {"mooring/wrench", "mooring/nodes", "mooring/markers",
                        "mooring/fairlead_force/chain"}
    for topic in ("mooring/wrench", "mooring/nodes", "mooring/fairlead_force/chain"):
        assert got[topic] == want, topic
    assert set(got["mooring/markers"]) <= set(want)


def test_bad_nanosec_is_rejected_not_read_as_seconds():
    pipe, sent, _ = make_pipe()
    still = HarmonicMotion([])
    pipe.on_odom(odometry(still, 0.0, TimeMsg(sec=10, nanosec=0), "world", "platform"))
    n = len(sent)
    pipe.on_odom(odometry(still, 0.0, TimeMsg(sec=10, nanosec=1_999_999_999), "world",
                          "platform"))
    assert len(sent) == n and pipe.counters.counts["bad_stamp"] == 1
    assert pipe.system.t == 10.0


def test_replay_writes_the_input_stamps_into_the_output_bag(tmp_path):
    from mooring_ros import cli
    from mooring_ros.bag import BagWriter, read_messages
    bag = tmp_path / "epoch"
    w = BagWriter(bag)
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    stamps = [epoch_stamp(k, 10_000_000) for k in range(50)]
    for k, st in enumerate(stamps):
        w.write("/platform/odom", odometry(motion, 0.01 * k, st, "world", "platform"),
                cv.stamp_ns(st))
    w.close()
    out = tmp_path / "out"
    assert cli.main(["replay", str(bag), "--config", str(CONFIG_DIR / "ecn_conf2.yaml"),
                     "--output", str(out),
                     "--quiet"]) == 0
    want = [cv.stamp_ns(s) for s in stamps]
    wrench = [(t_ns, cv.stamp_ns(m.header.stamp)) for tp, _, t_ns, m in read_messages(out)
              if tp == "/mooring/wrench"]
    assert [s for _, s in wrench] == want           # header stamps, exactly
    assert [t for t, _ in wrench] == want           # and the bag's log times


def test_inputs_in_other_frames_are_rejected_and_counted():
    from geometry_msgs.msg import PoseStamped, TwistStamped
    pipe, sent, warnings = make_pipe("ecn_conf1", input="pose_twist")
    still = HarmonicMotion([])
    pipe.on_odom(odometry(still, 0.0, TimeMsg(sec=1), "world", "platform"))
    pipe.on_odom(odometry(still, 0.0, TimeMsg(sec=2), "map", "platform"))
    pipe.on_odom(odometry(still, 0.0, TimeMsg(sec=3), "world", "base_link"))
    assert [cv.stamp_to_sec(m.header.stamp) for t, m in sent if t == "mooring/wrench"] == [1.0]
    assert pipe.counters.counts["wrong_frame"] == 2

    def pose(t, frame):
        m = PoseStamped()
        m.header.stamp, m.header.frame_id = TimeMsg(sec=t), frame
        m.pose.orientation.w = 1.0
        return m

    def twist(t, frame, vx):
        m = TwistStamped()
        m.header.stamp, m.header.frame_id = TimeMsg(sec=t), frame
        m.twist.linear.x = vx
        return m
    pipe.on_pose(pose(4, "map"))
    assert pipe.counters.counts["wrong_frame"] == 3
    pipe.on_twist(twist(5, "map", 0.3))                 # not read as platform axes: rejected
    assert pipe.counters.counts["wrong_frame"] == 4 and pipe.last_twist is None
    pipe.on_twist(twist(5, "platform", 0.3))
    pipe.on_pose(pose(5, "world"))
    assert pipe.counters.counts["wrong_frame"] == 4
    assert pipe.system._flv[0][0] == pytest.approx(0.3)  # the fairlead moves with the twist
    assert any("'map' is not 'world'" in w for w in warnings)


@pytest.mark.parametrize("age", [0.0, 0.005, 0.02])
def test_timer_mode_accepts_inputs_older_than_the_solver_time(age):
    """The timer advances the solver to the clock; inputs stamped a few ms before it are fresh
    (issue 14.2): they are ordered against the previous input, not the solver."""
    pipe, sent, _ = make_pipe("ecn_conf1", tick="timer", rate=100.0)
    motion = HarmonicMotion([Harmonic("surge", 0.05, 2.0)])
    for k in range(50):
        now = 100.0 + 0.01 * k
        pipe.on_timer(cv.sec_to_stamp(now))        # the timer ticks, then the input arrives
        pipe.on_odom(odometry(motion, now - age, cv.sec_to_stamp(now - age), "world",
                              "platform"))
    assert pipe.counters.counts["stamp_backwards"] == 0
    assert pipe.ticks == 49
    assert pipe.target[1] == cv.sec_to_stamp(now - age)
    pipe.on_odom(odometry(motion, 0.0, cv.sec_to_stamp(99.0), "world", "platform"))
    assert pipe.counters.counts["stamp_backwards"] == 1      # really backwards: still refused


def wrenches(sent):
    return [(cv.stamp_ns(m.header.stamp), np.array([m.wrench.force.x, m.wrench.force.y,
                                                    m.wrench.force.z]))
            for t, m in sent if t == "mooring/wrench"]


def assert_sane(pipe, sent):
    """Nothing non-finite or beyond EA x breaking_strain was published."""
    limit = max(ln.type.EA for ln in pipe.cfg.lines) * pipe.p["breaking_strain"]
    for t, m in sent:
        if t == "mooring/tensions":
            assert np.all(np.isfinite(m.data)) and max(m.data) <= limit
        if t == "mooring/wrench":
            f = [m.wrench.force.x, m.wrench.force.y, m.wrench.force.z]
            assert np.all(np.isfinite(f)) and np.linalg.norm(f) <= 3 * limit


def test_solver_divergence_restarts_at_the_pose_and_every_input_is_answered():
    pipe, sent, warnings = make_pipe("ecn_conf2")
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    pipe.system.dt = 3.0 * pipe.system.dt_limit     # force the explicit scheme to blow up
    stamps = [cv.sec_to_stamp(0.05 * k) for k in range(40)]
    levels = []
    for k, st in enumerate(stamps):
        pipe.on_odom(odometry(motion, 0.05 * k, st, "world", "platform"))
        assert pipe.system.t == pytest.approx(0.05 * k)     # no rollback behind the input
        assert np.all(np.isfinite(pipe.system.r))
        levels.append(pipe.diagnostics(st).status[0].level)
    assert pipe.counters.counts["solver_diverged"] >= 1
    assert [s for s, _ in wrenches(sent)] == [cv.stamp_ns(s) for s in stamps]
    assert_sane(pipe, sent)
    assert DiagnosticStatus.ERROR in levels
    assert any("restarted from static equilibrium" in w for w in warnings)
    # with a sane step again: answered, and no ERROR once the divergence has been reported
    pipe.system.dt = 0.8 * pipe.system.dt_limit
    for k in range(40, 45):
        pipe.on_odom(odometry(motion, 0.05 * k, cv.sec_to_stamp(0.05 * k), "world",
                              "platform"))
    pipe.diagnostics(cv.sec_to_stamp(3.0))
    assert pipe.diagnostics(cv.sec_to_stamp(4.0)).status[0].level == DiagnosticStatus.WARN
    assert len(wrenches(sent)) == 45


def still_odom(t, dx=0.0, dz=0.0, vx=0.0):
    m = odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(t), "world", "platform")
    m.pose.pose.position.x += dx
    m.pose.pose.position.z += dz
    m.twist.twist.linear.x = vx
    return m


def test_implausible_poses_are_rejected_with_their_own_counters():
    """Issue 14.1 on OC4: z = +100 m, fairleads below the seabed, teleports."""
    pipe, sent, _ = make_pipe("oc4_semisubmersible")
    c = pipe.counters.counts
    pipe.on_odom(still_odom(1.0, dz=100.0))              # fairleads 86 m above the water
    assert c["above_water"] == 1 and not sent
    pipe.on_odom(still_odom(1.05))
    pipe.on_odom(still_odom(1.10, dz=-236.0))            # fairleads at z = -250
    assert c["below_seabed"] == 1
    pipe.on_odom(still_odom(1.15, dx=10.0))              # 10 m in 0.05 s: 200 m/s
    assert c["implausible_speed"] == 1
    pipe.on_odom(still_odom(1.20, vx=50.0))              # a twist of 50 m/s
    assert c["implausible_speed"] == 2
    pipe.on_odom(still_odom(1.25, dx=2.0))               # 0.2 s after 1.05: 300 m/s^2
    assert c["implausible_acceleration"] == 1
    pipe.on_odom(still_odom(1.30, dx=0.001))             # plausible
    pipe.on_odom(still_odom(9.0, dx=30.0))               # after a stamp gap: a restart
    assert c["stamp_gap"] == 1
    assert [s for s, _ in wrenches(sent)] == [cv.stamp_ns(cv.sec_to_stamp(t))
                                              for t in (1.05, 1.30, 9.0)]
    assert_sane(pipe, sent)
    assert c["solver_diverged"] == 0


def test_absurd_outputs_are_never_published():
    """With the plausibility limits off, a 55 m teleport in 0.05 s drives the lines to
    ~1e8 N (issue 14.1): treated as a divergence, restarted, never published."""
    pipe, sent, _ = make_pipe("oc4_semisubmersible", max_fairlead_speed=1e9,
                              max_fairlead_acceleration=1e12)
    for k in range(10):
        pipe.on_odom(still_odom(1.0 + 0.05 * k))
    pipe.on_odom(still_odom(1.5, dx=55.0))
    pipe.on_odom(still_odom(1.55, dx=55.0))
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
        m = odometry(motion, t, cv.sec_to_stamp(t), "world", "platform")
        if teleport and k == 200:
            m.pose.pose.position.x += teleport
            m.twist.twist.linear.x = 0.0
        pipe.on_odom(m)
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
    assert sum(pipe.counters.counts.values()) == (kind is not None)
    if kind:
        assert pipe.counters.counts[kind] == 1


def test_diagnostics_say_stale_after_input_timeout_without_input():
    now = [100.0]
    params = {k: v for k, (v, _) in PARAMS.items()}
    params.update(config="ecn_conf1", input_timeout=2.5)
    pipe = Pipeline(params, lambda w: None, lambda t, m: None, clock=lambda: now[0])
    for k in range(3):
        pipe.on_odom(still_odom(1.0 + 0.1 * k))
        now[0] += 0.1
    st = pipe.diagnostics(cv.sec_to_stamp(2.0)).status[0]
    assert st.level == DiagnosticStatus.OK
    now[0] += 2.0                                   # 2.1 s without input: not yet
    assert pipe.diagnostics(cv.sec_to_stamp(3.0)).status[0].level == DiagnosticStatus.OK
    now[0] += 28.0                                  # 30 s
    st = pipe.diagnostics(cv.sec_to_stamp(4.0)).status[0]
    assert st.level == DiagnosticStatus.STALE and "no platform motion for 30.1 s" in st.message
    assert {kv.key: kv.value for kv in st.values}["input_age"] == "30.100"
    pipe.on_odom(still_odom(40.0))                  # input again: fresh (a restart, counted)
    assert pipe.diagnostics(cv.sec_to_stamp(5.0)).status[0].level == DiagnosticStatus.WARN


def test_sequence_gaps_count_inputs_lost_before_the_node_took_them():
    from mooring_ros.ros.drops import SequenceGaps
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
        pipe.on_odom(still_odom(1.0 + 0.01 * seq))
    st = pipe.diagnostics(cv.sec_to_stamp(2.0)).status[0]
    assert {kv.key: kv.value for kv in st.values}["dropped_inputs"] == "3"
    assert st.level == DiagnosticStatus.WARN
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
    params = {k: v for k, (v, _) in PARAMS.items()}
    params["config"] = str(path)
    pipe = Pipeline(params, lambda w: None, lambda topic, msg: None)
    motion = HarmonicMotion([Harmonic("surge", 0.125, 3.16)])
    for k in range(0, 200):
        pipe.on_odom(odometry(motion, 0.01 * k, cv.sec_to_stamp(0.01 * k), "world", "platform"))
    status = pipe.diagnostics(cv.sec_to_stamp(2.0)).status[0]
    values = {kv.key: kv.value for kv in status.values}
    assert float(values["solver_dt"]) == pytest.approx(dt, rel=1e-3)
    assert int(values["accuracy_exceeded"]) > 0
    assert status.level == DiagnosticStatus.WARN and "solver.tolerance" in status.message
    # the default (step chosen by the tolerance) on a smooth start: no such warning
    params["config"] = "ecn_conf1"
    calm = Pipeline(params, lambda w: None, lambda topic, msg: None)
    ramped = HarmonicMotion([Harmonic("surge", 0.125, 3.16)], ramp=6.32)
    for k in range(0, 200):
        calm.on_odom(odometry(ramped, 0.01 * k, cv.sec_to_stamp(0.01 * k), "world", "platform"))
    status = calm.diagnostics(cv.sec_to_stamp(2.0)).status[0]
    assert status.level == DiagnosticStatus.OK
    assert {kv.key: kv.value for kv in status.values}["accuracy_exceeded"] == "0"


def test_odometry_fields_read_from_the_serialized_message_equal_rclpy_deserialization():
    """mooring_node reads an Odometry's fields from its CDR bytes (conversions.odometry_fields);
    the reference is rclpy's own deserialization of the same bytes, over frame ids of every
    length mod 8 (string alignment), non-ASCII ids, extreme stamps and non-finite values."""
    import math
    import random

    from nav_msgs.msg import Odometry
    from rclpy.serialization import deserialize_message, serialize_message
    rng = random.Random(12)
    for k in range(400):
        m = Odometry()
        m.header.stamp.sec = rng.choice([0, -1, 2 ** 31 - 1, -2 ** 31, rng.randint(0, 2 ** 31)])
        m.header.stamp.nanosec = rng.choice([0, 999_999_999, 2 ** 32 - 1, rng.randint(0, 10 ** 9)])
        m.header.frame_id = "".join(rng.choice("wörld_/1") for _ in range(k % 13))
        m.child_frame_id = "".join(rng.choice("platfom") for _ in range((k // 13) % 11))
        vals = [rng.uniform(-1e4, 1e4) for _ in range(13)]
        if k % 5 == 0:
            vals[k % 13] = rng.choice([math.nan, math.inf, -math.inf, 5e-324])
        p, q = m.pose.pose.position, m.pose.pose.orientation
        p.x, p.y, p.z, q.x, q.y, q.z, q.w = vals[:7]
        v, w = m.twist.twist.linear, m.twist.twist.angular
        v.x, v.y, v.z, w.x, w.y, w.z = vals[7:]
        m.pose.covariance = [rng.random() for _ in range(36)]
        m.twist.covariance = [rng.random() for _ in range(36)]
        data = serialize_message(m)
        ref = deserialize_message(data, Odometry)
        stamp, frame, child, pose, twist = cv.odometry_fields(data)
        assert (stamp.sec, stamp.nanosec) == (ref.header.stamp.sec, ref.header.stamp.nanosec)
        assert (frame, child) == (ref.header.frame_id, ref.child_frame_id)
        rp, rq = ref.pose.pose.position, ref.pose.pose.orientation
        rv, rw = ref.twist.twist.linear, ref.twist.twist.angular
        want = (rp.x, rp.y, rp.z, rq.x, rq.y, rq.z, rq.w, rv.x, rv.y, rv.z, rw.x, rw.y, rw.z)
        assert np.array_equal(np.array(pose + twist), np.array(want), equal_nan=True), k
    # another encoding (big-endian CDR) or a truncated message: not read, the caller
    # deserializes instead
    assert cv.odometry_fields(b"\x00\x00\x00\x00" + data[4:]) is None
    assert cv.odometry_fields(data[:100]) is None


def test_odometry_fields_give_the_outputs_of_the_message():
    """The node's path (the fields read from the bytes) and replay's (the message) through
    the same checks: equal outputs, and the same refusals."""
    from rclpy.serialization import serialize_message
    a, sent_a, _ = make_pipe()
    b, sent_b, _ = make_pipe()
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58), Harmonic("pitch", 0.02, 2.0)])
    for k in range(20):
        frame = "map" if k == 7 else "world"
        msg = odometry(motion, 0.02 * k, epoch_stamp(k), frame, "platform")
        if k == 11:
            msg.pose.pose.orientation.w = 2.0
        a.on_odom(msg)
        b.on_odom_fields(*cv.odometry_fields(serialize_message(msg)))
    assert a.counters.counts == b.counters.counts
    assert a.counters.counts["wrong_frame"] == 1 and a.counters.counts["bad_quaternion"] == 1
    wa = [m for t, m in sent_a if t == "mooring/wrench"]
    wb = [m for t, m in sent_b if t == "mooring/wrench"]
    assert len(wa) == len(wb) == 18
    assert wa == wb
