"""Issue 26, "Also": a node whose input topic has publishers of another type (no DDS match,
no message) says so, once. Offline on rclpy's endpoint infos, and on a loopback graph: a
PoseStamped publisher on mooring_node's platform/odom (nav_msgs/Odometry)."""
from types import SimpleNamespace

import pytest

from support.ros_graph import HUNG, spin_until, start, stop

rclpy = pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from geometry_msgs.msg import PoseStamped  # noqa: E402

from mooring_ros.ros.topic_types import TypeWatch, foreign  # noqa: E402


def info(typ, node="sim", ns="/"):
    return SimpleNamespace(topic_type=typ, node_name=node, node_namespace=ns)


def test_foreign_publishers_are_named_and_warned_once():
    infos = [info("nav_msgs/msg/Odometry"), info("geometry_msgs/msg/PoseStamped", "gz", "/a")]
    assert foreign(infos, "nav_msgs/msg/Odometry") == [("geometry_msgs/msg/PoseStamped", "/a/gz")]
    from nav_msgs.msg import Odometry
    node = SimpleNamespace(get_publishers_info_by_topic=lambda topic: infos)
    warnings = []
    watch = TypeWatch(node, {"platform/odom": Odometry}, warnings.append)
    watch.check()
    watch.check()
    assert len(warnings) == 1
    assert "platform/odom" in warnings[0] and "geometry_msgs/msg/PoseStamped" in warnings[0] \
        and "nav_msgs/msg/Odometry" in warnings[0]


def test_a_publisher_not_named_yet_is_warned_about_once_named_or_after_three_checks():
    from nav_msgs.msg import Odometry
    from mooring_ros.ros.topic_types import UNKNOWN
    unnamed = info("geometry_msgs/msg/PoseStamped", UNKNOWN, "_NODE_NAMESPACE_UNKNOWN_")
    infos = [unnamed]
    node = SimpleNamespace(get_publishers_info_by_topic=lambda topic: infos)
    warnings = []
    watch = TypeWatch(node, {"platform/odom": Odometry}, warnings.append)
    watch.check()
    assert warnings == []                  # DDS found the endpoint before its node's name
    infos[0] = info("geometry_msgs/msg/PoseStamped", "sim", "/gz")
    watch.check()
    watch.check()
    assert len(warnings) == 1 and "publisher /gz/sim sends" in warnings[0]
    other = TypeWatch(SimpleNamespace(get_publishers_info_by_topic=lambda topic: [unnamed]),
                      {"platform/odom": Odometry}, warnings.append)
    for _ in range(5):
        other.check()
    assert len(warnings) == 2 and "whose name the ROS graph does not give" in warnings[1]


@pytest.mark.slow      # a node process: beyond the fast tier's CPU budget
def test_the_node_warns_of_a_publisher_of_another_type(rclpy_node, ros_env, tmp_path):
    log = tmp_path / "node.log"
    proc = start("mooring_ros.ros.node", {"config": "ecn_conf1"}, ros_env, log)
    pub = rclpy_node.create_publisher(PoseStamped, "platform/odom", 10)
    try:
        assert spin_until(rclpy_node, lambda: "publisher /mooring_test_probe sends "
                          "geometry_msgs/msg/PoseStamped" in log.read_text()
                          or proc.poll() is not None, HUNG), log.read_text()
        spin_until(rclpy_node, lambda: False, 2.5)              # two more reports: once
        text = log.read_text()
        assert text.count("geometry_msgs/msg/PoseStamped") == 1, text
        assert "takes nav_msgs/msg/Odometry" in text and proc.poll() is None
    finally:
        rclpy_node.destroy_publisher(pub)
        stop(proc)
