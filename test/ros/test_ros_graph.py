"""mooring_node in its own process on a loopback-only ROS graph."""
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from support import load
from support.ros_graph import (HUNG, ROOT, report, spin_until, start, stop, wait_outputs_matched,
                               wait_report)

rclpy = pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import PoseStamped, TwistStamped, Vector3Stamped, WrenchStamped  # noqa
from nav_msgs.msg import Odometry  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import PointCloud2  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402
from visualization_msgs.msg import MarkerArray  # noqa: E402

from mooring_ros.core import catenary  # noqa: E402
from mooring_ros.core.kinematics import Pose, Twist  # noqa: E402
from mooring_ros.core.system import MooringSystem  # noqa: E402
from mooring_ros.io.motion import Harmonic, HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402


SOLVER = "mooring_ros: solver"          # mooring_node's status on /diagnostics
RECORDER = "mooring_ros: recorder"
OUTPUTS = ("mooring/wrench", "mooring/tensions", "mooring/markers", "mooring/nodes")


class Graph:
    """A mooring_node process and the test's publishers and subscriptions."""

    def __init__(self, node, env, tmp_path, params, input_kind="odometry", preexec_fn=None):
        self.node, self.input_kind = node, input_kind
        params = dict(params)
        params.setdefault("input", input_kind)
        self.proc = start("mooring_ros.ros.node", params, env, tmp_path / "node.log",
                          preexec_fn=preexec_fn)
        self.log = tmp_path / "node.log"
        self.msgs = {k: [] for k in ("wrench", "tensions", "markers", "nodes", "diag", "fair")}
        self.subs = [
            node.create_subscription(WrenchStamped, "mooring/wrench",
                                     self.msgs["wrench"].append, 100),
            node.create_subscription(Float64MultiArray, "mooring/tensions",
                                     self.msgs["tensions"].append, 100),
            node.create_subscription(MarkerArray, "mooring/markers",
                                     self.msgs["markers"].append, 100),
            node.create_subscription(PointCloud2, "mooring/nodes",
                                     self.msgs["nodes"].append, 100),
            node.create_subscription(DiagnosticArray, "/diagnostics",
                                     self.msgs["diag"].append, 100),
        ]
        self.pub_odom = node.create_publisher(Odometry, "platform/odom", 100)
        self.pub_pose = node.create_publisher(PoseStamped, "platform/pose", 100)
        self.pub_twist = node.create_publisher(TwistStamped, "platform/twist", 100)
        self.pub_clock = node.create_publisher(Clock, "/clock", 100)

    def wait_matched(self):
        """Until the node's inputs and outputs are matched (within HUNG s: a hung node)."""
        node, sub = self.node, (self.pub_odom if self.input_kind == "odometry" else self.pub_pose)
        assert spin_until(node, lambda: sub.get_subscription_count() > 0, HUNG), \
            self.log.read_text()
        assert spin_until(node, lambda: self.pub_odom.get_subscription_count() > 0
                          or self.input_kind != "odometry", HUNG)
        assert spin_until(node, lambda: all(s.get_publisher_count() > 0 for s in self.subs[:4]),
                          HUNG), self.log.read_text()
        wait_outputs_matched(node, OUTPUTS, self.log)

    def close(self):
        if self.subs is None:
            return self.proc.returncode
        for s in self.subs:
            self.node.destroy_subscription(s)
        for p in (self.pub_odom, self.pub_pose, self.pub_twist, self.pub_clock):
            self.node.destroy_publisher(p)
        self.subs = None
        return stop(self.proc)

    def diag_values(self, predicate=lambda values: True, name=SOLVER, level=None):
        """The node's latest status ``name`` that satisfies ``predicate``, waited for."""
        return wait_report(self.node, self.msgs["diag"], name, predicate, level)

    def diag_at(self, t):
        """The first report that covers the input at stamp ``t`` (the solver is at ``t``)."""
        return self.diag_values(lambda v: v["sim_time"] == f"{t:.6f}")

    def send_and_wait(self, msg, t):
        n = len(self.msgs["wrench"])
        self.pub_odom.publish(msg)
        ok = spin_until(self.node, lambda: len(self.msgs["wrench"]) > n, 120.0)
        assert ok, f"no answer to the input at t={t}\n" + self.log.read_text()
        return self.msgs["wrench"][-1]


@pytest.fixture
def graph(rclpy_node, ros_env, tmp_path):
    made = []

    def make(params, input_kind="odometry", preexec_fn=None):
        g = Graph(rclpy_node, ros_env, tmp_path, params, input_kind, preexec_fn)
        made.append(g)          # stopped at the end even when the wait below fails
        g.wait_matched()
        return g
    yield make
    for g in made:
        g.close()


@pytest.mark.parametrize("options", [{}, "pinned"])
def test_input_tick_answers_every_input_and_equals_the_offline_simulator(graph, options):
    # also with the latency options (issue 12.6): collector between ticks, pinned to one CPU
    cpu = sorted(os.sched_getaffinity(0))[-1]
    if options == "pinned":
        options = {"gc": "between_ticks", "cpu_affinity": cpu}
    g = graph({"config": "ecn_conf2", **options})
    if options:
        allowed = [ln for ln in Path(f"/proc/{g.proc.pid}/status").read_text().splitlines()
                   if ln.startswith("Cpus_allowed_list:")]
        assert allowed == [f"Cpus_allowed_list:\t{cpu}"]
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58), Harmonic("pitch", 0.01, 3.0)])
    offline = MooringSystem(load("ecn_conf2"))
    t0 = 100.0
    for k in range(40):
        t = t0 + 0.01 * k
        msg = odometry(motion, 0.01 * k, cv.sec_to_stamp(t), "world", "platform")
        w = g.send_and_wait(msg, t)
        assert cv.stamp_to_sec(w.header.stamp) == pytest.approx(t, abs=1e-9)
        assert w.header.frame_id == "platform"
        # the same conversion of the same message, offline
        pose = cv.pose_from_msg(msg.pose.pose)
        out = offline.step(cv.stamp_to_sec(msg.header.stamp), pose,
                           cv.twist_from_msg(msg.twist.twist, pose))
        f, m = out.wrench_in_body(pose)
        got = np.array([w.wrench.force.x, w.wrench.force.y, w.wrench.force.z])
        assert got == pytest.approx(f, rel=1e-9, abs=1e-9 * np.linalg.norm(f))
        gm = np.array([w.wrench.torque.x, w.wrench.torque.y, w.wrench.torque.z])
        assert gm == pytest.approx(m, rel=1e-9, abs=1e-9 * max(np.linalg.norm(m), 1.0))
    assert spin_until(g.node, lambda: len(g.msgs["tensions"]) >= 40
                      and len(g.msgs["nodes"]) >= 40, 120.0)
    ten = g.msgs["tensions"][-1]
    assert ten.layout.dim[0].label == "line:chain" and ten.layout.dim[1].label == \
        "end:fairlead,anchor"
    assert ten.data[0] == pytest.approx(out.fairlead_tension[0], rel=1e-9)
    assert ten.data[1] == pytest.approx(out.anchor_tension[0], rel=1e-9)
    cloud = cv.cloud_to_array(g.msgs["nodes"][-1])
    assert len(cloud) == 31 and np.all(cloud["line"] == 0)
    assert cloud["z"][0] == pytest.approx(-5.0) and cloud["tension"][-1] == pytest.approx(
        out.fairlead_tension[0], rel=1e-6)
    strips = [m for m in g.msgs["markers"][-1].markers if m.ns == "lines"]
    assert len(strips) == 1 and len(strips[0].points) == 31


def test_an_output_subscribed_mid_run_gets_every_tick_from_then_on(graph):
    """mooring_node builds and publishes only the outputs that have a subscriber (all while
    recording): a subscriber that joins mid-run gets one message per input from its first one
    on, each equal to the offline simulator's, and the wrench one per input throughout."""
    g = graph({"config": "ecn_conf1", "wrench_axes": "world"})
    motion = HarmonicMotion([Harmonic("surge", 0.05, 2.0)])
    offline = MooringSystem(load("ecn_conf1"))
    got = []
    sub = None
    expected = {}
    k, seen_at = 0, None
    # on until the subscriber has had 20 inputs (discovery takes what it takes on a slow machine)
    while seen_at is None or k < seen_at + 20:
        t = 20.0 + 0.02 * k
        msg = odometry(motion, 0.02 * k, cv.sec_to_stamp(t), "world", "platform")
        g.send_and_wait(msg, t)
        pose = cv.pose_from_msg(msg.pose.pose)
        out = offline.step(t, pose, cv.twist_from_msg(msg.twist.twist, pose))
        expected[cv.stamp_ns(msg.header.stamp)] = out.fairlead_force[0].copy()
        if k == 10:
            sub = g.node.create_subscription(Vector3Stamped, "mooring/fairlead_force/chain",
                                             got.append, 100)
        if got and seen_at is None:
            seen_at = k
        k += 1
        assert k < 3000, "the late subscriber got nothing"
    n = k
    spin_until(g.node, lambda: False, 0.5)
    try:
        assert len(g.msgs["wrench"]) == n
        stamps = [cv.stamp_ns(m.header.stamp) for m in got]
        ticks = sorted(expected)
        first = ticks.index(stamps[0])
        assert first > 10 and stamps == ticks[first:]
        for m in got:
            f = expected[cv.stamp_ns(m.header.stamp)]
            assert [m.vector.x, m.vector.y, m.vector.z] == pytest.approx(
                f, rel=1e-9, abs=1e-9 * np.linalg.norm(f))
            assert m.header.frame_id == "world"
    finally:
        g.node.destroy_subscription(sub)


def test_outputs_carry_the_input_stamp_exactly_live_and_recorded(graph, tmp_path):
    from builtin_interfaces.msg import Time as TimeMsg
    from mooring_ros.bag import read_messages
    bag = tmp_path / "rec"
    g = graph({"config": "ecn_conf1", "record_path": str(bag)})
    motion = HarmonicMotion([Harmonic("surge", 0.05, 2.0)])
    stamps = []
    for k in range(20):                      # 50 Hz, epoch stamps, odd nanoseconds
        ns = 1_797_191_732_940_000_003 + 20_000_000 * k
        st = TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
        stamps.append(ns)
        w = g.send_and_wait(odometry(motion, 0.02 * k, st, "world", "platform"), k)
        assert (w.header.stamp.sec, w.header.stamp.nanosec) == (st.sec, st.nanosec)
    # the last tick's outputs all out before the node is stopped (a stop mid-callback skips
    # the outputs not yet published, by design)
    assert spin_until(g.node, lambda: len(g.msgs["nodes"]) >= len(stamps), 120.0)
    spin_until(g.node, lambda: False, 0.5)
    assert g.close() == 0
    rec = {}
    for tp, _, t_ns, m in read_messages(bag):
        rec.setdefault(tp, []).append((t_ns, cv.stamp_ns(m.header.stamp)
                                       if hasattr(m, "header") else t_ns))
    for tp in ("/platform/odom", "/mooring/wrench", "/mooring/nodes",
               "/mooring/fairlead_force/chain"):
        assert rec[tp] == [(s, s) for s in stamps], tp
    assert [t for t, _ in rec["/mooring/tensions"]] == stamps


def test_oc4_at_rest_vertical_force_is_sum_of_static_vertical_tensions(graph):
    cfg = load("oc4_semisubmersible")
    g = graph({"config": "oc4_semisubmersible", "wrench_axes": "world"})
    still = HarmonicMotion([])
    for k in range(3):
        w = g.send_and_wait(odometry(still, 0.0, cv.sec_to_stamp(10.0 + 0.1 * k), "world",
                                     "platform"), k)
    assert w.header.frame_id == "world"
    env = cfg.environment
    VF = 0.0
    for ln in cfg.lines:
        W = ln.type.submerged_mass_per_length(env.rho_w) * env.g
        XF = math.hypot(ln.fairlead[0] - ln.anchor[0], ln.fairlead[1] - ln.anchor[1])
        VF += catenary.solve(XF, ln.fairlead[2] - ln.anchor[2], ln.length, ln.type.EA, W).VF
    assert -w.wrench.force.z == pytest.approx(VF, rel=0.01)
    assert math.hypot(w.wrench.force.x, w.wrench.force.y) < 1e-6 * VF


def test_timer_mode_keeps_its_rate_on_sim_time(graph):
    """tick timer at 20 Hz on sim time: /clock advances in 0.01 s steps from 50 s to 52 s, and
    the node ticks once per 0.05 s of it, at the multiples of its period, stamped with the
    clock. The test waits for each tick's answer before moving the clock past it (the node's
    /clock subscription keeps only the latest sample: a node behind by more than a period
    would see fewer ticks, as any sim-time timer), so this holds on a loaded machine too."""
    from builtin_interfaces.msg import Time as TimeMsg

    def stamp(ns):
        return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
    g = graph({"config": "ecn_conf1", "tick": "timer", "rate": 20.0, "use_sim_time": True})
    still = HarmonicMotion([])
    # first the node has an input (its side of discovery may lag the test's): a second of
    # clock at a time, from 30 s, until a tick answers
    for j in range(19):
        ns = 30_000_000_000 + 1_000_000_000 * j
        g.pub_odom.publish(odometry(still, 0.0, stamp(ns - 500_000_000), "world", "platform"))
        g.pub_clock.publish(Clock(clock=stamp(ns)))
        if spin_until(g.node, lambda: len(g.msgs["wrench"]) > 0, 1.0):
            break
    assert g.msgs["wrench"], g.log.read_text()
    ticks = []                                       # the clock values a tick is due at
    for k in range(201):                             # 2 s of sim time at 100 Hz
        ns = 50_000_000_000 + 10_000_000 * k         # exact: no rounding of 50 + 0.01 k
        g.pub_odom.publish(odometry(still, 0.0, stamp(ns), "world", "platform"))
        g.pub_clock.publish(Clock(clock=stamp(ns)))
        if k % 5 == 0 and k > 0:                     # a multiple of the 0.05 s period
            ticks.append(ns)
            assert spin_until(g.node, lambda: any(cv.stamp_ns(m.header.stamp) == ns
                                                  for m in g.msgs["wrench"]), 120.0), \
                (k, [cv.stamp_ns(m.header.stamp) for m in g.msgs["wrench"]], g.log.read_text())
        else:
            spin_until(g.node, lambda: False, 0.01)
    spin_until(g.node, lambda: False, 0.5)
    stamps = [cv.stamp_ns(m.header.stamp) for m in g.msgs["wrench"]]
    stamps = [s for s in stamps if s >= 50_000_000_000]
    # at most two ticks before 50.05 s (after the clock's jump from the handshake to 50 s, rcl
    # moves the timer's next call to the jump's time, so it fires again at the next clock the
    # node has), then exactly one at each multiple of 0.05 s and none in between
    first = [s for s in stamps if s < ticks[0]]
    assert len(first) <= 2, stamps
    assert stamps[len(first):] == ticks and len(ticks) == 40


def test_timer_mode_on_the_wall_clock_accepts_fresh_inputs(graph):
    """Inputs stamped at the wall time minus 5 ms reach a node ticking at 100 Hz (issue 14.2:
    most were rejected as stamp_backwards)."""
    g = graph({"config": "ecn_conf1", "tick": "timer", "rate": 100.0})
    # from rest: an abrupt start snaps the slack chain, and the step control then refines the
    # first ticks; inputs keep coming until 50 wrenches are out (no wall-clock rate asserted:
    # a loaded machine may tick slower than 100 Hz)
    motion = HarmonicMotion([Harmonic("surge", 0.02, 2.0)], ramp=0.5)
    k, end = 0, time.monotonic() + HUNG
    while len(g.msgs["wrench"]) <= 50 and time.monotonic() < end:
        now = g.node.get_clock().now().nanoseconds - 5_000_000
        st = cv.sec_to_stamp(now * 1e-9)
        g.pub_odom.publish(odometry(motion, 0.01 * k, st, "world", "platform"))
        spin_until(g.node, lambda: False, 0.01)
        k += 1
    assert len(g.msgs["wrench"]) > 50
    st, values = g.diag_values(lambda v: int(v["ticks"]) > 50)     # a report after them
    assert values["rejected.stamp_backwards"] == "0", values


def test_bad_inputs_are_rejected_counted_and_reported(graph):
    g = graph({"config": "ecn_conf1", "max_stamp_gap": 0.5})
    still = HarmonicMotion([])

    def odom(t, **kw):
        m = odometry(still, 0.0, cv.sec_to_stamp(t), "world", "platform")
        for k, v in kw.items():
            obj, attr = k.rsplit("__", 1)
            target = m
            for part in obj.split("__"):
                target = getattr(target, part)
            setattr(target, attr, v)
        return m

    g.send_and_wait(odom(10.0), 10.0)
    n = len(g.msgs["wrench"])
    g.pub_odom.publish(odom(10.01, pose__pose__position__x=float("nan")))
    g.pub_odom.publish(odom(10.02, twist__twist__linear__y=float("inf")))
    g.pub_odom.publish(odom(10.03, pose__pose__orientation__w=1.5))
    g.pub_odom.publish(odom(9.8))               # backwards (by < max_stamp_gap; more: a reset)
    g.pub_odom.publish(odom(10.04, pose__pose__position__x=3.0))    # pulls the chain apart
    w = g.send_and_wait(odom(10.05), 10.05)                          # still alive
    # answered in order: the one answer since the bad inputs is this input's; all rejected
    assert len(g.msgs["wrench"]) == n + 1
    assert cv.stamp_to_sec(w.header.stamp) == pytest.approx(10.05, abs=1e-9)
    assert math.isfinite(w.wrench.force.x)
    w = g.send_and_wait(odom(20.0), 20.0)                            # a gap: restart
    assert cv.stamp_to_sec(w.header.stamp) == pytest.approx(20.0)
    st, values = g.diag_at(20.0)
    assert values["rejected.non_finite"] == "2"
    assert values["rejected.bad_quaternion"] == "1"
    assert values["rejected.stamp_backwards"] == "1"
    assert values["rejected.tearing_pose"] == "1"
    assert values["rejected.stamp_gap"] == "1"
    assert st.level == b"\x01"                                      # WARN
    log = g.log.read_text()
    assert log.count("input non_finite") == 1                        # logged once per kind
    assert g.proc.poll() is None


def test_implausible_poses_are_refused_and_the_next_input_is_answered(graph):
    """Issue 14.1 on the graph: z = +100 m and a 10 m teleport are refused, with counters of
    their own; the node answers the next input with sane loads."""
    g = graph({"config": "oc4_semisubmersible", "wrench_axes": "world"})
    still = HarmonicMotion([])

    def odom(t, dx=0.0, dz=0.0):
        m = odometry(still, 0.0, cv.sec_to_stamp(t), "world", "platform")
        m.pose.pose.position.x += dx
        m.pose.pose.position.z += dz
        return m
    w0 = g.send_and_wait(odom(5.0), 5.0)
    n = len(g.msgs["wrench"])
    g.pub_odom.publish(odom(5.05, dz=100.0))
    g.pub_odom.publish(odom(5.10, dx=10.0))
    g.pub_odom.publish(odom(5.15, dz=-236.0))
    w = g.send_and_wait(odom(5.20), 5.20)
    assert len(g.msgs["wrench"]) == n + 1                            # the three refused
    assert cv.stamp_to_sec(w.header.stamp) == pytest.approx(5.20, abs=1e-9)
    assert w.wrench.force.z == pytest.approx(w0.wrench.force.z, rel=1e-3)
    _, values = g.diag_at(5.20)
    assert (values["rejected.above_water"], values["rejected.implausible_speed"],
            values["rejected.below_seabed"], values["rejected.solver_diverged"]) == \
        ("1", "1", "1", "0")


def test_diagnostics_go_stale_when_inputs_stop(graph):
    """OK while inputs come, STALE once they stopped for input_timeout. Inputs keep coming
    until an OK report is out: on a loaded machine one report may come later than
    input_timeout after the input before it (and rightly say STALE)."""
    g = graph({"config": "ecn_conf1", "input_timeout": 1.5})
    k = 0
    while k < 1200 and not any(s.name == SOLVER and s.level == b"\x00" and s.message ==
                               "running" for d in g.msgs["diag"] for s in d.status):
        g.send_and_wait(odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(3.0 + 0.01 * k),
                                 "world", "platform"), 3.0 + 0.01 * k)
        spin_until(g.node, lambda: False, 0.1)
        k += 1
    st, values = g.diag_values(level=b"\x00")
    assert st.message == "running" and values["rejected.stamp_backwards"] == "0", values
    n = len(g.msgs["diag"])                                 # inputs stopped: STALE after
    assert spin_until(g.node, lambda: report(g.msgs["diag"][n:], SOLVER, level=b"\x03"), 120.0)
    st, values = report(g.msgs["diag"][n:], SOLVER, level=b"\x03")
    assert st.message.startswith("stale: no platform motion for")
    assert float({kv.key: kv.value for kv in st.values}["input_age"]) > 1.5


def test_a_flood_of_inputs_is_processed_or_counted_as_dropped(graph):
    """Issue 14.3: inputs faster than the node can take them overflow its queue; every one is
    either processed or counted in dropped_inputs."""
    g = graph({"config": "oc4_semisubmersible", "qos_depth": 2, "input_timeout": 0.0})
    still = HarmonicMotion([])
    n = 3000
    g.send_and_wait(odometry(still, 0.0, cv.sec_to_stamp(9.0), "world", "platform"), 9.0)
    for k in range(n - 1):
        g.pub_odom.publish(odometry(still, 0.0, cv.sec_to_stamp(10.0 + 0.001 * k), "world",
                                    "platform"))
    _, values = g.diag_at(10.0 + 0.001 * (n - 2))     # the last input is never dropped
    ticks, dropped = int(values["ticks"]), int(values["dropped_inputs"])
    assert dropped > 0 and ticks + dropped == n, values
    assert g.msgs["diag"][-1].status[0].level == b"\x01"


def recorder_status(g):
    st = [s for s in g.msgs["diag"][-1].status if s.name == RECORDER] if g.msgs["diag"] else []
    return st[0] if st else None


def test_an_unwritable_record_path_is_an_error_on_diagnostics(graph, tmp_path):
    (tmp_path / "a_file").write_text("not a directory")
    g = graph({"config": "ecn_conf1", "record_path": str(tmp_path / "a_file" / "bag")})
    w = g.send_and_wait(odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(2.0), "world",
                                 "platform"), 2.0)
    assert math.isfinite(w.wrench.force.x)            # simulating
    st, _ = g.diag_values(name=RECORDER)
    assert st.level == b"\x02" and "cannot write" in st.message and "goes on" in st.message


def test_a_full_disk_while_recording_is_an_error_on_diagnostics(graph, tmp_path):
    """The recording hits the file size limit (RLIMIT_FSIZE: EFBIG, as ENOSPC on a full disk);
    /diagnostics says ERROR on the recorder's status and the node keeps answering."""
    import resource

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (40_000, 40_000))
    g = graph({"config": "ecn_conf1", "record_path": str(tmp_path / "bag")}, preexec_fn=limit)
    motion = HarmonicMotion([Harmonic("surge", 0.05, 2.0)])
    g.send_and_wait(odometry(motion, 0.0, cv.sec_to_stamp(1.0), "world", "platform"), 1.0)
    st, _ = g.diag_values(name=RECORDER)          # the first report: recording
    assert st.level == b"\x00" and g.proc.poll() is None
    failed = False
    for k in range(1, 400):
        w = g.send_and_wait(odometry(motion, 0.02 * k, cv.sec_to_stamp(1.0 + 0.02 * k), "world",
                                     "platform"), k)
        st = recorder_status(g) if g.msgs["diag"] else None
        if st is not None and st.level == b"\x02":
            failed = True
            break
        if k % 50 == 0 and "recording stopped" in g.log.read_text():
            st, _ = g.diag_values(name=RECORDER, level=b"\x02")    # the report after it
            failed = True
            break
    assert failed, g.log.read_text()
    assert "recording" in st.message and "the simulation goes on" in st.message
    assert math.isfinite(w.wrench.force.x)
    g.send_and_wait(odometry(motion, 10.0, cv.sec_to_stamp(11.0), "world", "platform"), 11)
    assert g.proc.poll() is None


def test_standalone_recorder_reports_a_full_disk_on_diagnostics(rclpy_node, ros_env, tmp_path):
    import os
    import resource

    from std_msgs.msg import String

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (30_000, 30_000))
    proc = start("mooring_ros.ros.recorder", {"path": str(tmp_path / "bag"),
                                              "topics": "['/probe/big']"},
                 ros_env, tmp_path / "r.log", preexec_fn=limit)
    diag = []
    sub = rclpy_node.create_subscription(
        DiagnosticArray, "/diagnostics",
        lambda m: diag.extend(s for s in m.status if s.name == "mooring_recorder"), 10)
    pub = rclpy_node.create_publisher(String, "/probe/big", 100)
    try:
        assert spin_until(rclpy_node, lambda: pub.get_subscription_count() > 0, HUNG), \
            (tmp_path / "r.log").read_text()
        assert spin_until(rclpy_node, lambda: diag, 120.0)
        assert diag[-1].level == b"\x00"
        for k in range(40):                            # 40 x 8 kB of incompressible data
            pub.publish(String(data=os.urandom(4000).hex()))
            spin_until(rclpy_node, lambda: False, 0.02)
        assert spin_until(rclpy_node, lambda: diag[-1].level == b"\x02", 120.0), \
            (tmp_path / "r.log").read_text()
        assert "File too large" in diag[-1].message
        assert proc.poll() is None
    finally:
        rclpy_node.destroy_subscription(sub)
        rclpy_node.destroy_publisher(pub)
        stop(proc)


def test_missing_twist_falls_back_to_finite_differences(graph):
    g = graph({"config": "ecn_conf1", "input": "pose_twist"}, input_kind="pose_twist")
    offline = MooringSystem(load("ecn_conf1"))
    prev = None
    for k in range(5):
        t = 30.0 + 0.02 * k
        p = PoseStamped()
        p.header.stamp, p.header.frame_id = cv.sec_to_stamp(t), "world"
        p.pose.position.x = 0.01 * k
        p.pose.orientation.w = 1.0
        n = len(g.msgs["wrench"])
        g.pub_pose.publish(p)
        assert spin_until(g.node, lambda: len(g.msgs["wrench"]) > n, 120.0), g.log.read_text()
        pose = Pose(np.array([0.01 * k, 0.0, 0.0]))
        ts = cv.stamp_to_sec(p.header.stamp)
        if prev is not None:
            twist = cv.finite_difference_twist(prev[0], prev[1], Pose(pose.position), ts)
        else:
            twist = Twist()
        prev = (Pose(pose.position), ts)
        out = offline.step(ts, pose, twist)
        assert twist.linear[0] == pytest.approx(0.5 if k else 0.0)
        assert g.msgs["wrench"][-1].wrench.force.x == pytest.approx(out.force[0], rel=1e-9)
    _, values = g.diag_at(30.0 + 0.02 * 4)
    assert values["rejected.missing_twist"] == "5"


def test_reset_service_returns_to_static_equilibrium(graph):
    g = graph({"config": "ecn_conf2"})
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    for k in range(10):
        g.send_and_wait(odometry(motion, 0.05 * k, cv.sec_to_stamp(5.0 + 0.05 * k), "world",
                                 "platform"), k)
    client = g.node.create_client(Trigger, "/mooring_node/reset")
    assert client.wait_for_service(timeout_sec=HUNG)
    fut = client.call_async(Trigger.Request())
    assert spin_until(g.node, fut.done, HUNG)
    res = fut.result()
    assert res.success and "static equilibrium" in res.message
    pose = Pose.from_euler(0.125 * math.sin(2 * math.pi * 0.45 / 1.58), 0, 0)
    static = MooringSystem(load("ecn_conf2")).step(0.0, pose).fairlead_tension[0]
    value = float(res.message.split("chain=")[1].split(" N")[0])
    assert value == pytest.approx(static, rel=1e-5)
    g.node.destroy_client(client)


@pytest.mark.parametrize("params,message", [
    ({"config": "ecn_conf1", "tick": "sometimes"}, "parameter tick: must be one of"),
    ({"config": "ecn_conf1", "rate": -5.0}, "parameter rate: must be > 0, got -5.0"),
    ({"config": "no_such_config"}, "no shipped config named 'no_such_config'"),
    ({"config": "ecn_conf1", "dt": 0.5}, "solver.dt: 0.5 s exceeds the stable limit"),
    ({}, "parameter config: required"),
    ({"config": "ecn_conf1", "rate": -1}, "parameter rate: must be > 0, got -1.0"),
    ({"config": "ecn_conf1", "rate": "abc"}, "parameter rate: expected a number, got 'abc'"),
    ({"config": "ecn_conf1", "rate": "inf"}, "parameter rate: must be finite, got inf"),
    ({"config": "ecn_conf1", "dt": "nan"}, "parameter dt: must be finite, got nan"),
    ({"config": "ecn_conf1", "dt": 1}, "solver.dt: 1 s exceeds the stable limit"),
    ({"config": "ecn_conf1", "publish_every": 1.5},
     "parameter publish_every: expected an integer, got 1.5"),
    ({"config": "ecn_conf1", "gc": "never"}, "parameter gc: must be one of default, "
                                             "between_ticks, got 'never'"),
    ({"config": "ecn_conf1", "cpu_affinity": "0,x"},
     "parameter cpu_affinity: must be CPU numbers (1, [0, 1] or '0,1'), got '0,x'"),
    ({"config": "ecn_conf1", "cpu_affinity": 4095},
     "parameter cpu_affinity: CPU 4095 is not available"),
])
def test_bad_parameters_stop_start_up_with_a_message(ros_env, tmp_path, params, message):
    proc = start("mooring_ros.ros.node", params, ros_env, tmp_path / "bad.log")
    rc = proc.wait(HUNG)
    log = (tmp_path / "bad.log").read_text()
    assert rc == 2, log
    assert message in log and "Traceback" not in log


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signals_shut_down_cleanly(ros_env, tmp_path, sig):
    proc = start("mooring_ros.ros.node", {"config": "ecn_conf1"}, ros_env, tmp_path / "s.log")
    end = time.monotonic() + HUNG            # once it runs (not while Python imports)
    while "mooring_node: ecn_conf1" not in (tmp_path / "s.log").read_text() and \
            proc.poll() is None and time.monotonic() < end:
        time.sleep(0.1)
    assert proc.poll() is None, (tmp_path / "s.log").read_text()
    proc.send_signal(sig)
    assert proc.wait(60) == 0, (tmp_path / "s.log").read_text()
    assert "Traceback" not in (tmp_path / "s.log").read_text()


def test_integer_for_a_float_parameter_is_accepted(graph):
    g = graph({"config": "ecn_conf1", "tick": "timer", "rate": 50, "max_stamp_gap": 2})
    g.pub_odom.publish(odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(1.0), "world",
                                "platform"))
    assert spin_until(g.node, lambda: len(g.msgs["wrench"]) > 0, 120.0), g.log.read_text()


def test_params_file_starts_the_node(ros_env, tmp_path):
    import subprocess as sp
    log = tmp_path / "pf.log"
    proc = sp.Popen([sys.executable, "-m", "mooring_ros.ros.node", "--ros-args", "--params-file",
                     str(ROOT / "config" / "mooring_node.params.yaml")], env=ros_env,
                    stdout=log.open("w"), stderr=sp.STDOUT)
    try:
        end = time.monotonic() + HUNG
        while "oc4_semisubmersible, 3 lines" not in log.read_text() and proc.poll() is None \
                and time.monotonic() < end:
            time.sleep(0.2)
        assert proc.poll() is None, log.read_text()
        assert "oc4_semisubmersible, 3 lines" in log.read_text()
        proc.send_signal(signal.SIGINT)
        assert proc.wait(60) == 0
    finally:
        stop(proc)


def test_demo_graph_log_equals_the_offline_simulator(ros_env, tmp_path):
    log = tmp_path / "demo.csv"
    p = subprocess.run([sys.executable, "-m", "mooring_ros.ros.demo", "--motion", "prescribed",
                        "--duration", "3", "--real-time-factor", "2", "--log", str(log)], env=ros_env,
                       capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stdout + p.stderr
    from mooring_ros.io.results import read_csv
    header, data = read_csv(log)
    assert header[:3] == ["time", "line1.fairlead_tension", "line1.anchor_tension"]
    assert len(data) == 61 and data[0, 0] == 0.0
    assert np.all(np.diff(data[:, 0]) == pytest.approx(0.05))
    motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("surge", 0.5, 8),
                             Harmonic("heave", 3, 17.5)], ramp=20.0)
    offline = MooringSystem(load("oc4_semisubmersible"))
    for row in data:
        out = offline.step(row[0], *motion(row[0]))
        assert row[1:7:2] == pytest.approx(out.fairlead_tension, rel=1e-6)
        assert row[7:10] == pytest.approx(out.force, rel=1e-6, abs=1e-6 * abs(out.force[2]))
