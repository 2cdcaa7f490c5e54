"""Rods and free bodies in a recorded bag and its Rerun view (issue 23 item 4): the pipeline's
outputs of a MoorDyn-file system with one rod and one free body (fixed states behind the
system's read API: no compilation of the rod terms) recorded as mooring_node records them,
then ``view`` of the bag: the rods as Cylinders3D between their ends, the body's frame, the
lines without the rods' rows; replay's motion topic is still the input, not the odometry."""
import math

import numpy as np
import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from nav_msgs.msg import Odometry  # noqa: E402

from support import CONFIG_DIR  # noqa: E402
from mooring_ros.bag.topics import pick_topics  # noqa: E402
from mooring_ros.core.kinematics import Pose, Twist  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.bag import RosBagWriter  # noqa: E402
from mooring_ros.ros.pipeline import PARAMS, Pipeline  # noqa: E402

DAT = CONFIG_DIR / "moordyn" / "lazy_wave_buoy.dat"
S = math.sqrt(0.5)
# a rod along x from (-30, 0, -20) to (-10, 0, -20), d 1 m: centre (-20, 0, -20), z onto x
ROD = ("rod1", np.array([-20.0, 0.0, -20.0]), np.array([0.0, S, 0.0, S]), 20.0, 1.0)
ROD_NODES = np.array([[-30.0, 0.0, -20.0], [-20.0, 0.0, -20.0], [-10.0, 0.0, -20.0]])
BODY = (Pose(np.array([-20.0, 0.0, -20.0]), np.array([0.0, 0.0, S, S])),
        Twist(np.array([0.5, 0.0, 0.0]), np.zeros(3)))


def _record(bag) -> None:
    params = {k: v for k, (v, _) in PARAMS.items()}
    params.update(config=str(DAT), markers_every=1)
    w = RosBagWriter(bag)
    w.add_config(DAT.read_bytes())

    def emit(topic, msg):
        w.write("/" + topic, msg, cv.stamp_ns(msg.header.stamp) if hasattr(msg, "header")
                else 0)
    pipe = Pipeline(params, lambda m: None, emit)
    s = pipe.system
    s.free_bodies, s.rods, s.cylinders = (lambda: ("Body1",)), (lambda: ("Rod1",)), \
        (lambda: (ROD,))
    s.free_body_state = {"Body1": BODY}.__getitem__
    s.rod_nodes = {"Rod1": ROD_NODES}.__getitem__
    pipe.has_rigid = True
    for k in range(3):
        m = Odometry()
        m.header.stamp, m.header.frame_id = cv.sec_to_stamp(0.05 * k), "world"
        m.child_frame_id = "platform"
        m.pose.pose.orientation.w = 1.0
        w.write("/platform/odom", m, cv.stamp_ns(m.header.stamp))
        pipe.on_odom(m)
    w.close()
    return pipe


def test_view_draws_rods_as_cylinders_and_free_bodies_as_frames(tmp_path):
    from rerun.chunk import RrdReader

    from mooring_ros.viz.rerun_view import view
    bag, rrd = tmp_path / "b", tmp_path / "v.rrd"
    pipe = _record(bag)
    assert pick_topics(bag, None)[0] == "/platform/odom"     # not /mooring/bodies/Body1/odom
    assert view(bag, save=str(rrd), progress=False) == 0
    cols = {}
    for c in RrdReader(str(rrd)).stream().to_chunks():
        b = c.to_record_batch()
        for name in (n for n in b.schema.names if ":" in n):     # (not the timelines)
            cols.setdefault((str(c.entity_path), name), []).extend(
                b.column(b.schema.names.index(name)).to_pylist())
    centres = cols[("/world/rods", "Cylinders3D:centers")]
    assert len(centres) == 3 and all(len(x) == 1 for x in centres)   # one rod, each tick
    np.testing.assert_allclose(centres[-1][0], ROD[1])
    assert cols[("/world/rods", "Cylinders3D:lengths")][-1] == [20.0]
    assert cols[("/world/rods", "Cylinders3D:radii")][-1] == [0.5]
    q = cols[("/world/rods", "Cylinders3D:quaternions")][-1][0]
    np.testing.assert_allclose(q, ROD[2], atol=1e-7)
    tr = cols[("/world/bodies/Body1", "Transform3D:translation")]
    np.testing.assert_allclose(tr[-1][0], BODY[0].position)
    np.testing.assert_allclose(cols[("/world/bodies/Body1", "Transform3D:quaternion")][-1][0],
                               BODY[0].orientation, atol=1e-7)
    assert ("/world/bodies/Body1", "TransformAxes3D:axis_length") in cols
    strips = cols[("/world/rod_axes", "LineStrips3D:strips")][-1]
    np.testing.assert_allclose(strips[0], ROD_NODES)
    # the lines: each its own nodes' segments (the rod's rows are not a third line)
    L = pipe.system.topology
    lines = sorted({e for e, _ in cols if e.startswith("/world/lines/")})
    assert lines == [f"/world/lines/{n}" for n in sorted(pipe.system.names)]
    for j, n in enumerate(pipe.system.names):
        segs = cols[(f"/world/lines/{n}", "LineStrips3D:strips")][-1]
        assert len(segs) == L.last[j] - L.first[j]


def test_the_view_reads_the_line_names_and_depth_of_a_recorded_moordyn_file():
    from mooring_ros.core.config import load_config
    from mooring_ros.viz.rerun_view import config_names_depth
    cfg = load_config(str(DAT))
    assert config_names_depth(DAT.read_bytes()) == ([ln.name for ln in cfg.lines], 100.0)
