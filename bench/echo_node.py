"""Latency baseline: an rclpy node that answers each Odometry with an empty WrenchStamped.

Same topics and QoS depth as mooring_node, no work: what rclpy and the DDS transport alone cost
on this machine (bench/run.py runs the same probe against it).
"""
import rclpy
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry


def main() -> None:
    rclpy.init()
    node = rclpy.create_node("mooring_node")
    pub = node.create_publisher(WrenchStamped, "mooring/wrench", 100)

    def answer(msg):
        w = WrenchStamped()
        w.header = msg.header
        pub.publish(w)
    node.create_subscription(Odometry, "platform/odom", answer, 100)
    try:
        rclpy.spin(node)
    except BaseException:
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()


if __name__ == "__main__":
    main()
