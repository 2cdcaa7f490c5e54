"""mooring_node in its own process on a MoorDyn file with lines and a free body (issue 23 item
4): it publishes the free body's nav_msgs/Odometry on mooring/bodies/Body1/odom with the pose
of simulate's RigidLineSystem over the same time, and the rods' nodes after the line nodes in
mooring/nodes. Slow: a node process, the rod and body terms compiled in it."""
from pathlib import Path

import numpy as np
import pytest

CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
BODY = CASES / "body_three_lines.dat"


@pytest.mark.slow
def test_node_publishes_the_free_bodys_odometry_and_the_rods_nodes(rclpy_node, ros_env,
                                                                   tmp_path):
    pytest.importorskip("rclpy")
    from nav_msgs.msg import Odometry
    from sensor_msgs.msg import PointCloud2
    from support.ros_graph import HUNG, spin_until, start, stop, wait_outputs_matched
    from mooring_ros.core import rigid_lines
    from mooring_ros.core.kinematics import Pose, Twist
    from mooring_ros.io.message_fields import cloud_to_array
    from mooring_ros.ros import conversions as cv
    from mooring_ros.ros.motion_publisher import odometry
    node = rclpy_node
    log = tmp_path / "n.log"
    proc = start("mooring_ros.ros.node", {"config": str(BODY)}, ros_env, log)
    odoms, clouds = [], []
    subs = [node.create_subscription(Odometry, "mooring/bodies/Body1/odom", odoms.append, 100),
            node.create_subscription(PointCloud2, "mooring/nodes", clouds.append, 100)]
    pub = node.create_publisher(Odometry, "platform/odom", 100)
    still = lambda t: (Pose(), Twist())      # noqa: E731  (the platform at rest)
    try:
        def ready():
            return (pub.get_subscription_count() > 0
                    and all(s.get_publisher_count() > 0 for s in subs))
        assert spin_until(node, ready, HUNG), log.read_text()
        wait_outputs_matched(node, ["mooring/bodies/Body1/odom", "mooring/nodes"], log)
        t0, n = 10.0, 6
        for k in range(n + 1):
            t = t0 + 0.05 * k
            pub.publish(odometry(still, t, cv.sec_to_stamp(t), "world", "platform"))
            assert spin_until(node, lambda: len(odoms) > k and len(clouds) > k, 120.0), \
                log.read_text()
        ref = rigid_lines.load(BODY)
        ref.advance(0.05 * n)
        pose, twist = ref.free_body_state("Body1")
        m = odoms[-1]
        assert (m.header.frame_id, m.child_frame_id) == ("world", "Body1")
        stamp = cv.sec_to_stamp(t0 + 0.05 * n)
        assert (m.header.stamp.sec, m.header.stamp.nanosec) == (stamp.sec, stamp.nanosec)
        p, q = m.pose.pose.position, m.pose.pose.orientation
        np.testing.assert_allclose([p.x, p.y, p.z], pose.position, rtol=0, atol=1e-9)
        np.testing.assert_allclose([q.x, q.y, q.z, q.w], pose.orientation, rtol=0, atol=1e-12)
        assert abs(p.x - 3.0) > 1e-3                  # released 3 m off: it moved
        pts = cloud_to_array(clouds[-1])
        nl, rows = ref.system.topology.n_lines, ref.system.topology.n_nodes
        assert len(pts) == rows + 2 * 26            # two rods of 25 segments after the lines
        for i, r in enumerate(ref.rods()):
            mine = pts[pts["line"] == nl + i]
            xyz = np.column_stack([mine["x"], mine["y"], mine["z"]]).astype(float)
            np.testing.assert_allclose(xyz, ref.rod_nodes(r), rtol=0, atol=1e-4)
    finally:
        for s in subs:
            node.destroy_subscription(s)
        node.destroy_publisher(pub)
        assert stop(proc) == 0
