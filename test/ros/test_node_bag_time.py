"""Issue 26 item 14 on the graph: the node's own bag has one time base. Its /diagnostics are
stamped with the node clock (here the wall clock, 2026) among inputs stamped from 10 s (a
simulator's time): recorded at the inputs' time, the bag lasts as long as its inputs (before:
57 years). Reference: the stamps the test sent."""
import signal

import yaml

from support.ros_graph import HUNG, spin_until, start, stop, wait_outputs_matched

import pytest

rclpy = pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from mooring_ros.bag import read_messages  # noqa: E402
from mooring_ros.io.motion import HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402


@pytest.mark.slow      # a node process: beyond the fast tier's CPU budget
def test_the_node_bag_has_the_inputs_time_base(rclpy_node, ros_env, tmp_path):
    node, bag = rclpy_node, tmp_path / "rec"
    proc = start("mooring_ros.ros.node", {"config": "ecn_conf1", "record_path": str(bag)},
                 ros_env, tmp_path / "n.log", namespace="/timebase")
    pub = node.create_publisher(Odometry, "/timebase/platform/odom", 100)
    got, diags = [], []
    subs = [node.create_subscription(WrenchStamped, "/timebase/mooring/wrench", got.append, 100),
            node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)]
    try:
        assert spin_until(node, lambda: pub.get_subscription_count() > 0
                          and subs[0].get_publisher_count() > 0, HUNG)
        wait_outputs_matched(node, ["mooring/wrench"], tmp_path / "n.log")
        for k in range(20):
            pub.publish(odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(10.0 + 0.02 * k),
                                 "world", "platform"))
            spin_until(node, lambda: False, 0.02)
        assert spin_until(node, lambda: len(got) >= 20, HUNG)
        n = len(diags)                                   # two reports after the last input
        assert spin_until(node, lambda: len(diags) >= n + 2, HUNG)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(60) == 0
    finally:
        node.destroy_publisher(pub)
        for s in subs:
            node.destroy_subscription(s)
        stop(proc)
    times = {}
    for topic, _, t_ns, _ in read_messages(bag):
        times.setdefault(topic, []).append(t_ns)
    assert len(times["/diagnostics"]) >= 2
    assert all(10_000_000_000 <= t <= 10_380_000_000 for ts in times.values() for t in ts)
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["starting_time"]["nanoseconds_since_epoch"] == 10_000_000_000
    assert meta["duration"]["nanoseconds"] == 380_000_000
