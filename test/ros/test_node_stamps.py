"""Issue 26 items 8 and 9 on a loopback graph. A far-future stamp (sec = 2^31 - 1, ahead of
the node's wall clock) among inputs is refused and counted, and every later input is answered
(before: all refused as stamp_backwards). With tick timer on sim time, /clock jumping back
(13 s -> 5 s) with inputs going on: the ticks go on from 5 s (before: no output, sim_time
frozen, "OK running")."""
import pytest
from builtin_interfaces.msg import Time as TimeMsg

from support.ros_graph import HUNG, spin_until, start, stop, wait_outputs_matched, wait_report

rclpy = pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402

from mooring_ros.io.motion import HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402

SOLVER = "mooring_ros: solver"


class Probe:
    def __init__(self, node, env, tmp_path, params, ns):
        self.node, self.log = node, tmp_path / "n.log"
        self.proc = start("mooring_ros.ros.node", params, env, self.log, namespace=ns)
        self.got, self.diags = [], []
        self.subs = [node.create_subscription(WrenchStamped, f"{ns}/mooring/wrench",
                                              self.got.append, 100),
                     node.create_subscription(DiagnosticArray, "/diagnostics",
                                              self.diags.append, 100)]
        self.pub = node.create_publisher(Odometry, f"{ns}/platform/odom", 100)
        self.clock = node.create_publisher(Clock, "/clock", 100)
        assert spin_until(node, lambda: self.pub.get_subscription_count() > 0
                          and self.subs[0].get_publisher_count() > 0, HUNG), self.log.read_text()
        wait_outputs_matched(node, ["mooring/wrench"], self.log)

    def odom(self, t):
        self.pub.publish(odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(t), "world",
                                  "platform"))

    def stamps(self):
        return [cv.stamp_ns(m.header.stamp) for m in self.got]

    def close(self):
        for s in self.subs:
            self.node.destroy_subscription(s)
        self.node.destroy_publisher(self.pub)
        self.node.destroy_publisher(self.clock)
        return stop(self.proc)


@pytest.mark.slow      # a node process: beyond the fast tier's CPU budget
def test_a_far_future_stamp_does_not_lock_the_node(rclpy_node, ros_env, tmp_path):
    g = Probe(rclpy_node, ros_env, tmp_path, {"config": "ecn_conf1"}, "/future")
    try:
        for k in range(5):
            g.odom(10.0 + 0.02 * k)
        assert spin_until(g.node, lambda: len(g.got) >= 5, HUNG), g.log.read_text()
        g.odom(2.0 ** 31 - 1)
        for k in range(5, 10):
            g.odom(10.0 + 0.02 * k)
        assert spin_until(g.node, lambda: len(g.got) >= 10, HUNG), g.log.read_text()
        assert g.stamps() == [10_000_000_000 + 20_000_000 * k for k in range(10)]
        _, values = wait_report(g.node, g.diags, SOLVER, lambda v: v["sim_time"] == "10.180000")
        assert values["rejected.stamp_ahead"] == "1" and values["rejected.stamp_backwards"] == "0"
    finally:
        g.close()


@pytest.mark.slow      # a node process: beyond the fast tier's CPU budget
def test_timer_mode_goes_on_after_the_clock_jumps_back(rclpy_node, ros_env, tmp_path):
    def stamp(ns):
        return TimeMsg(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)
    g = Probe(rclpy_node, ros_env, tmp_path, {"config": "ecn_conf1", "tick": "timer",
                                              "rate": 20.0, "use_sim_time": True}, "/clockback")
    try:
        def run(start_ns, n):
            """Inputs and /clock at 100 Hz from start_ns; waits for the tick at the last."""
            for k in range(n):
                ns = start_ns + 10_000_000 * k
                g.odom(ns * 1e-9)
                g.clock.publish(Clock(clock=stamp(ns)))
                spin_until(g.node, lambda: False, 0.01)
            return spin_until(g.node, lambda: any(s >= start_ns + 10_000_000 * (n - 5)
                                                  and s < start_ns + 10_000_000 * n
                                                  for s in g.stamps()), 60.0)
        assert run(11_000_000_000, 200), g.log.read_text()           # 11 s .. 13 s
        n = len(g.got)
        assert run(5_000_000_000, 100), g.log.read_text()             # back to 5 s .. 6 s
        new = [s for s in g.stamps()[n:] if s < 10_000_000_000]
        assert len(new) >= 10 and max(new) >= 5_900_000_000
        assert "clock reset" in g.log.read_text()
        _, values = wait_report(g.node, g.diags, SOLVER,
                                lambda v: v["sim_time"] != "none" and float(v["sim_time"]) < 10)
    finally:
        g.close()


def test_replay_takes_a_pause_in_a_recorded_bag_at_its_first_input(tmp_path, capsys):
    """A recorded run with a 30-s pause in its inputs: replay measures the stamps against the
    bag's log times (its clock), so the first input after the pause is a stamp_gap restart
    and answered, as the live node answered it; every input gives a row."""
    from support import cli_main
    from support.bag_files import motion_bag
    from mooring_ros.bag import BagWriter, read_messages
    from mooring_ros.io.results import read_csv
    a, b = tmp_path / "a", tmp_path / "b"
    first = motion_bag(a, n=10)
    motion_bag(b, n=10, t0_ns=first[-1] + 30_000_000_000)
    bag = tmp_path / "paused"
    w = BagWriter(bag)
    for src in (a, b):
        for tp, typ, t_ns, m in read_messages(src):
            w.write(tp, m, t_ns, typ)
    w.close()
    out = tmp_path / "r.csv"
    assert cli_main("replay", bag, "--config", "ecn_conf1", "--csv", out, "--quiet") == 0
    _, data = read_csv(out)
    assert len(data) == 20
