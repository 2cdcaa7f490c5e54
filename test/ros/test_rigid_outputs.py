"""The node's outputs of rods and free bodies (issue 23 item 4) without a ROS graph: the free
bodies' nav_msgs/Odometry (twist in the child frame), the rods' CYLINDER markers and their
rows of the node cloud, against hand computations; the topics of a config of lines alone stay
today's. The session level with real rods and a free body (a RigidSystem behind the system's
read API) is slow: it compiles the rod and body terms."""
import math

import numpy as np
import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from builtin_interfaces.msg import Time as TimeMsg  # noqa: E402
from visualization_msgs.msg import Marker  # noqa: E402

from support import CONFIG_DIR  # noqa: E402
from mooring_ros.core.kinematics import Pose, Twist  # noqa: E402
from mooring_ros.io.message_fields import cloud_to_array  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402
from mooring_ros.ros.pipeline import PARAMS, Pipeline  # noqa: E402

STAMP = TimeMsg(sec=12, nanosec=345)
S = math.sqrt(0.5)


def make_pipe(config="ecn_conf2"):
    params = {k: v for k, (v, _) in PARAMS.items()}
    params.update(config=config)
    sent = []
    return Pipeline(params, lambda w: None, lambda topic, msg: sent.append((topic, msg))), sent


def rotate(q, v):
    """v rotated by the unit quaternion q (x, y, z, w): v + 2 u x (u x v + w v), by hand."""
    u, w = np.array(q[:3]), q[3]
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * np.asarray(v))


@pytest.mark.parametrize("quat, v_body, w_body", [
    # yawed 90 degrees: body x is world y, body y is world -x
    ((0.0, 0.0, S, S), (2.0, -1.0, 3.0), (0.0, -0.1, 0.5)),
    # rolled 90 degrees: body y is world z, body z is world -y
    ((S, 0.0, 0.0, S), (1.0, 3.0, -2.0), (0.1, 0.5, 0.0)),
])
def test_free_body_odometry_has_the_world_pose_and_the_twist_in_the_body_axes(
        quat, v_body, w_body):
    """World velocity (1, 2, 3) m/s and angular velocity (0.1, 0, 0.5) rad/s of a body turned
    90 degrees: the Odometry's twist is in the child frame (nav_msgs), i.e. the components
    along the body's axes, worked out by hand from the axes' world directions."""
    pose = Pose(np.array([5.0, -6.0, -7.5]), np.array(quat))
    m = cv.odometry_msg(pose, Twist(np.array([1.0, 2.0, 3.0]), np.array([0.1, 0.0, 0.5])),
                        "world", "Body1", STAMP)
    assert (m.header.frame_id, m.child_frame_id) == ("world", "Body1")
    assert (m.header.stamp.sec, m.header.stamp.nanosec) == (12, 345)
    p, q = m.pose.pose.position, m.pose.pose.orientation
    assert (p.x, p.y, p.z) == (5.0, -6.0, -7.5)
    assert (q.x, q.y, q.z, q.w) == quat
    t = m.twist.twist
    np.testing.assert_allclose([t.linear.x, t.linear.y, t.linear.z], v_body, atol=1e-15)
    np.testing.assert_allclose([t.angular.x, t.angular.y, t.angular.z], w_body, atol=1e-15)
    assert not any(m.pose.covariance) and not any(m.twist.covariance)


def test_rods_are_cylinder_markers_centred_on_their_axis():
    """A vertical rod (end A (0, 4, -15), end B (0, 4, 10), d 2 m) and a horizontal one along x
    ((0, 0, -5) to (10, 0, -5), d 0.5 m; z turned onto x: 90 degrees about y): CYLINDER markers
    whose pose's z axis runs from end A to end B, centre +- length / 2 on the ends, scale
    x = y = the diameter."""
    cyl = [("rod1", np.array([0.0, 4.0, -2.5]), np.array([0.0, 0.0, 0.0, 1.0]), 25.0, 2.0),
           ("rod2", np.array([5.0, 0.0, -5.0]), np.array([0.0, S, 0.0, S]), 10.0, 0.5)]
    ends = [((0.0, 4.0, -15.0), (0.0, 4.0, 10.0)), ((0.0, 0.0, -5.0), (10.0, 0.0, -5.0))]
    pipe, _ = make_pipe()
    pipe.system.step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0))
    out = pipe.system.step(0.1, Pose.from_euler(0, 0, 0, 0, 0, 0))
    L = pipe.system.topology
    arr = cv.markers_msg(out, L.first, L.last, "world", 1e6, STAMP, cyl)
    lines = cv.markers_msg(out, L.first, L.last, "world", 1e6, STAMP)
    assert len(arr.markers) == len(lines.markers) + 2
    rods = [m for m in arr.markers if m.ns == "rods"]
    assert [m.id for m in rods] == [0, 1]
    for m, (a, b), d in zip(rods, ends, (2.0, 0.5)):
        assert m.type == Marker.CYLINDER and m.action == Marker.ADD
        assert m.header.frame_id == "world"
        c = np.array([m.pose.position.x, m.pose.position.y, m.pose.position.z])
        o = m.pose.orientation
        axis = rotate((o.x, o.y, o.z, o.w), np.array([0.0, 0.0, 1.0]))
        np.testing.assert_allclose(c - 0.5 * m.scale.z * axis, a, atol=1e-12)
        np.testing.assert_allclose(c + 0.5 * m.scale.z * axis, b, atol=1e-12)
        assert (m.scale.x, m.scale.y) == (d, d)
        assert m.color.a == 1.0


def test_rod_nodes_follow_the_line_nodes_in_the_cloud():
    """The cloud's rows: the line nodes as before, then each rod's nodes (end A first) with
    line index = number of lines + the rod's index and tension 0."""
    pipe, _ = make_pipe()
    out = pipe.system.step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0))
    L = pipe.system.topology
    r1 = np.array([[0.0, 4.0, -15.0], [0.0, 4.0, -2.5], [0.0, 4.0, 10.0]])
    r2 = np.array([[1.0, 0.0, -5.0], [2.0, 0.0, -5.0]])
    base = cloud_to_array(cv.nodes_msg(out, L.first, L.last, L.node_line, "world", STAMP))
    msg = cv.nodes_msg(out, L.first, L.last, L.node_line, "world", STAMP,
                       rods=[("Rod1", r1), ("Rod2", r2)])
    pts = cloud_to_array(msg)
    n = len(base)
    assert msg.width == n + 5 and msg.row_step == msg.point_step * (n + 5)
    assert pts[:n].tobytes() == base.tobytes()
    nl = L.n_lines
    assert pts["line"][n:].tolist() == [nl] * 3 + [nl + 1] * 2
    np.testing.assert_array_equal(np.c_[pts["x"], pts["y"], pts["z"]][n:],
                                  np.vstack([r1, r2]).astype(np.float32))
    assert not pts["tension"][n:].any()


def test_a_config_of_lines_alone_has_no_new_topics():
    """A shipped YAML config: the node's output topics are today's, the system has no rods
    nor free bodies and its publications carry none."""
    from mooring_ros.ros.node import output_types
    pipe, sent = make_pipe("ecn_conf2")
    s = pipe.system
    assert (s.free_bodies(), s.rods(), s.cylinders()) == ((), (), ())
    with pytest.raises(ValueError, match="unknown free body 'Body1' .defined: none"):
        s.free_body_state("Body1")
    assert not pipe.has_rigid
    want = {"mooring/wrench", "mooring/tensions", "mooring/markers", "mooring/nodes",
            "mooring/wave_elevation"} | {f"mooring/fairlead_force/{n}" for n in s.names}
    assert set(output_types(s)) == want
    from mooring_ros.io.motion import Harmonic, HarmonicMotion
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    for k in range(3):
        pipe.on_odom(odometry(motion, 0.02 * k, cv.sec_to_stamp(0.02 * k), "world",
                              "platform"))
    assert {t for t, _ in sent} <= want
    two = make_pipe(str(CONFIG_DIR / "shared_line.yaml"))[0].system
    got = set(output_types(two))           # several coupled bodies: a wrench each, no odometry
    assert {f"mooring/wrench/{b}" for b in two.body_names} <= got
    assert not any(t.startswith("mooring/bodies/") for t in got)


@pytest.mark.slow
def test_the_session_publishes_a_free_body_and_rods_of_a_rigid_system():
    """The pipeline over a system whose read API is a RigidSystem's (MoorDyn's
    body_pitch_decay.dat: a free body pitched 45 degrees with two rods on it), stepped between
    the ticks: mooring/bodies/Body1/odom carries its state (the twist in the body's axes: for
    this pitch-only motion v_x' = cos(th) v_x - sin(th) v_z, v_z' = sin(th) v_x + cos(th) v_z,
    w_y' = w_y, th the pitch from the quaternion), the markers two CYLINDERs between the
    rods' end nodes, the cloud the rods' 2 x 26 nodes."""
    from pathlib import Path

    from mooring_ros.core.rigid import RigidSystem, load_model
    rigid = RigidSystem(load_model(Path(__file__).resolve().parents[1] / "moordyn_cases"
                                   / "body_pitch_decay.dat"))
    assert (rigid.free_bodies(), rigid.rods()) == (("Body1",), ("Rod1", "Rod2"))
    np.testing.assert_array_equal(rigid.rod_nodes("Rod2"), rigid.rod_nodes(1))
    with pytest.raises(ValueError, match="unknown rod 'Rod3' .defined: Rod1, Rod2"):
        rigid.rod_nodes("Rod3")
    with pytest.raises(ValueError, match="unknown body 'Body9' .defined: Body1"):
        rigid.free_body_state("Body9")
    pipe, sent = make_pipe()
    for name in ("free_bodies", "free_body_state", "rods", "rod_nodes", "cylinders"):
        setattr(pipe.system, name, getattr(rigid, name))
    pipe.has_rigid = True
    pipe.p["markers_every"] = 1
    for k in range(4):
        sent.clear()
        pipe.on_odom(_still_odom(0.1 * k))
        got = dict(sent)
        m = got["mooring/bodies/Body1/odom"]
        assert (m.header.frame_id, m.child_frame_id) == ("world", "Body1")
        p, o = m.pose.pose.position, m.pose.pose.orientation
        bp, bt = rigid.body_state(0)
        assert [p.x, p.y, p.z] == bp.position.tolist()
        assert abs(o.x) + abs(o.z) < 1e-12              # pitch only (symmetric in y)
        th = 2.0 * math.atan2(o.y, o.w)
        vx, vz, wy = bt.linear[0], bt.linear[2], bt.angular[1]
        t = m.twist.twist
        assert t.linear.x == pytest.approx(math.cos(th) * vx - math.sin(th) * vz, abs=1e-12)
        assert t.linear.z == pytest.approx(math.sin(th) * vx + math.cos(th) * vz, abs=1e-12)
        assert t.angular.y == pytest.approx(wy, abs=1e-12)
        rods = [x for x in got["mooring/markers"].markers if x.ns == "rods"]
        assert len(rods) == 2
        for i, x in enumerate(rods):
            nodes = rigid.rod_nodes(i)
            c = np.array([x.pose.position.x, x.pose.position.y, x.pose.position.z])
            o = x.pose.orientation
            axis = rotate((o.x, o.y, o.z, o.w), np.array([0.0, 0.0, 1.0]))
            np.testing.assert_allclose(c - 12.5 * axis, nodes[0], atol=1e-9)
            np.testing.assert_allclose(c + 12.5 * axis, nodes[-1], atol=1e-9)
            assert (x.scale.x, x.scale.z) == (2.0, 25.0)
        pts = cloud_to_array(got["mooring/nodes"])
        nl = pipe.system.topology.n_lines
        assert (pts["line"] >= nl).sum() == 52
        rigid.advance(0.1)
    assert vx != 0.0 and wy != 0.0            # it moved: the twist was not trivially zero


def _still_odom(t):
    """The platform at rest at the origin at ``t``."""
    from nav_msgs.msg import Odometry
    m = Odometry()
    m.header.stamp, m.header.frame_id, m.child_frame_id = cv.sec_to_stamp(t), "world", \
        "platform"
    m.pose.pose.orientation.w = 1.0
    return m


@pytest.mark.slow          # (the compiled lines-with-rods scheme)
def test_a_coupled_rods_wrench_is_published_on_its_own_topic():
    """rod_coupled_lines.dat (a Coupled rod and a Coupled point on chains, no BODIES): the node
    takes rod1's input on rod1/odom (end A's pose, as a body's) and publishes its load on its
    driver about end A on mooring/wrench/rod1 (world axes), after the default platform's."""
    from mooring_ros.io.motion import Harmonic, HarmonicMotion
    from mooring_ros.ros.node import output_types
    cases = CONFIG_DIR.parent / "test" / "moordyn_cases"
    pipe, sent = make_pipe(str(cases / "rod_coupled_lines.dat"))
    s = pipe.system
    assert s.body_names == ["platform", "rod1"]
    assert {"mooring/wrench/platform", "mooring/wrench/rod1"} <= set(output_types(s))
    still = HarmonicMotion([])
    rod = HarmonicMotion([Harmonic("surge", 0.5, 10.0)], (0.0, 0.0, -20.0, 0.0, 0.0, 0.0))
    point = HarmonicMotion([Harmonic("surge", 0.5, 10.0)], (0.0, -10.0, -5.0, 0.0, 0.0, 0.0))
    for k in range(4):
        t, st = 0.02 * k, cv.sec_to_stamp(0.02 * k)
        pipe.on_odom(odometry(rod, t, st, "world", "rod1"), body="rod1")
        pipe.on_odom(odometry(point, t, st, "world", "point1"), body="point1")
        pipe.on_odom(odometry(still, t, st, "world", "platform"))
    np.testing.assert_allclose(s.rod_nodes("Rod1")[0], rod(0.06)[0].position, atol=1e-9)
    msg = [m for topic, m in sent if topic == "mooring/wrench/rod1"][-1]
    F6 = s.rs.rod_force(0)
    got = [msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z,
           msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z]
    np.testing.assert_allclose(got, F6, rtol=1e-12)
    assert abs(F6[0]) > 1e3
