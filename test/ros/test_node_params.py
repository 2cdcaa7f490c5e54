"""Issue 26 item 7: parameters of a running mooring_node. Offline, Pipeline.set_parameters (the
checks of start-up, the refusals, the session applying the change); on a loopback ROS graph,
rclpy's parameter service of the node process (a parameter client in the test graph).
Reference: a 1 cm move in 0.02 s is a fairlead speed of 0.5 m/s, beyond a limit of 1 mm/s."""
import pytest

from support.ros_graph import HUNG, spin_until, start, stop, wait_outputs_matched, wait_report

rclpy = pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from diagnostic_msgs.msg import DiagnosticArray  # noqa: E402
from geometry_msgs.msg import WrenchStamped  # noqa: E402
from nav_msgs.msg import Odometry  # noqa: E402

from mooring_ros.io.motion import HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402
from mooring_ros.ros.pipeline import Pipeline  # noqa: E402
from mooring_ros.session import defaults  # noqa: E402

REFUSED = [
    ({"rate": "abc"}, "parameter rate: expected a number, got 'abc'"),
    ({"qos_depth": 0}, "parameter qos_depth: must be an integer >= 1, got 0"),
    ({"input": "bogus"}, "parameter input: must be one of odometry, pose_twist, got 'bogus'"),
    ({"max_fairlead_speed": -1.0}, "parameter max_fairlead_speed: must be > 0, got -1.0"),
    ({"rate": 50.0}, "parameter rate: the tick: the timer's period is set at start-up; needs "
                     "a restart"),
    ({"qos_depth": 5}, "parameter qos_depth: QoS"),
    ({"config": "oc4_semisubmersible"}, "parameter config: the config"),
]


def odom(t, x=0.0):
    m = odometry(HarmonicMotion([]), 0.0, cv.sec_to_stamp(t), "world", "platform")
    m.pose.pose.position.x += x
    return m


def test_bad_or_start_up_values_are_refused_naming_parameter_and_value():
    pipe = Pipeline(defaults(config="ecn_conf1"), lambda w: None, lambda t, m: None)
    before = dict(pipe.p)
    for changes, message in REFUSED:
        ok, reason = pipe.set_parameters(changes)
        assert not ok and reason.startswith(message), (changes, reason)
        assert pipe.p == before


def test_runtime_values_are_applied_offline():
    sent = []
    pipe = Pipeline(defaults(config="ecn_conf1"), lambda w: None,
                    lambda t, m: sent.append((t, m)))
    assert pipe.set_parameters({"wrench_axes": "world", "max_fairlead_speed": 0.001,
                                "use_sim_time": True, "rate": 20}) == (True, "")
    pipe.on_odom(odom(10.0))
    pipe.on_odom(odom(10.02, x=0.01))
    wrenches = [m for t, m in sent if t == "mooring/wrench"]
    assert len(wrenches) == 1 and wrenches[0].header.frame_id == "world"
    assert pipe.counters.counts["implausible_speed"] == 1


@pytest.mark.slow      # a node process: beyond the fast tier's CPU budget
def test_set_parameters_on_the_running_node(rclpy_node, ros_env, tmp_path):
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    node = rclpy_node
    log = tmp_path / "node.log"
    proc = start("mooring_ros.ros.node", {"config": "ecn_conf1"}, ros_env, log)
    got, diags = [], []
    subs = [node.create_subscription(WrenchStamped, "mooring/wrench", got.append, 100),
            node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)]
    pub = node.create_publisher(Odometry, "platform/odom", 100)
    client = AsyncParameterClient(node, "mooring_node")
    try:
        assert client.wait_for_services(timeout_sec=HUNG), log.read_text()
        assert spin_until(node, lambda: pub.get_subscription_count() > 0
                          and subs[0].get_publisher_count() > 0, HUNG), log.read_text()
        wait_outputs_matched(node, ["mooring/wrench"], log)

        def set_(name, value):
            fut = client.set_parameters([Parameter(name, value=value)])
            assert spin_until(node, fut.done, HUNG)
            return fut.result().results[0]

        def answer(msg, timeout=HUNG):
            n = len(got)
            pub.publish(msg)
            return spin_until(node, lambda: len(got) > n, timeout)
        assert answer(odom(10.0)) and answer(odom(10.02, x=0.01))     # 0.5 m/s: answered
        for name, value in (("rate", "abc"), ("qos_depth", 0), ("input", "bogus")):
            r = set_(name, value)
            assert not r.successful and f"parameter {name}" in r.reason and \
                repr(value) in r.reason, r.reason
        r = set_("tick", "timer")
        assert not r.successful and "needs a restart" in r.reason
        r = set_("max_fairlead_speed", 0.001)
        assert r.successful, r.reason
        fut = client.get_parameters(["max_fairlead_speed", "rate", "qos_depth", "input"])
        assert spin_until(node, fut.done, HUNG)
        values = [v.double_value for v in fut.result().values[:2]]
        assert values == [0.001, 20.0]
        assert fut.result().values[2].integer_value == 100
        assert fut.result().values[3].string_value == "odometry"
        pub.publish(odom(10.04, x=0.02))                               # 0.5 m/s: refused now
        assert not answer(odom(10.06, x=0.03), 2.0)
        _, values = wait_report(node, diags, "mooring_ros: solver",
                                lambda v: v["rejected.implausible_speed"] == "2")
        assert values["sim_time"] == "10.020000"
    finally:
        stop(proc)
        for s in subs:
            node.destroy_subscription(s)
        node.destroy_publisher(pub)
        for c in [v for k, v in vars(client).items() if k.endswith("_client")]:
            node.destroy_client(c)
