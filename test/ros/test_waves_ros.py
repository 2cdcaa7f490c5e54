"""The sea through the ROS data path: mooring/wave_elevation (PointStamped), the sea recorded in
bags, replay reproducing the same sea, and the free surface in the Rerun view."""
import json

import numpy as np
import pytest
import yaml

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from rosbags.highlevel import AnyReader  # noqa: E402

from mooring_ros import cli  # noqa: E402
from mooring_ros.core import config, waves as wv  # noqa: E402
from mooring_ros.io.motion import Harmonic, HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.bag import BagWriter, read_attachment  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402
from support import CONFIG_DIR  # noqa: E402

T0 = 1000.0          # the first input stamp: the sea's time zero


def wavy_config(tmp_path, waves, name="oc4_waves.yaml"):
    data = yaml.safe_load((CONFIG_DIR / "oc4_semisubmersible.yaml").read_text())
    data["environment"]["waves"] = waves
    for ln in data["lines"]:
        ln["segments"] = 10
    f = tmp_path / name
    f.write_text(yaml.safe_dump(data))
    return f


def motion_bag(tmp_path, n=41, dt=0.05):
    motion = HarmonicMotion([Harmonic("surge", 4.0, 20.0)])
    w = BagWriter(tmp_path / "in")
    for k in range(n):
        t = k * dt
        w.write("/platform/odom", odometry(motion, t, cv.sec_to_stamp(T0 + t), "world", "platform"),
                int(round((T0 + t) * 1e9)))
    w.close()
    return tmp_path / "in", motion


def read(bag):
    out = {}
    with AnyReader([bag]) as reader:
        for conn, t, raw in reader.messages():
            out.setdefault(conn.topic, []).append(reader.deserialize(raw, conn.msgtype))
    return out


def elevations(bag):
    return np.array([(cv.stamp_to_sec(m.header.stamp), m.point.x, m.point.y, m.point.z)
                     for m in read(bag)["/mooring/wave_elevation"]])


def test_wave_elevation_topic_bag_replay_and_view(tmp_path):
    cfg_file = wavy_config(tmp_path, {"type": "regular", "height": 3.0, "period": 8.0,
                                      "direction": 30.0})
    bag_in, motion = motion_bag(tmp_path)
    out1 = tmp_path / "out1"
    assert cli.main(["replay", str(bag_in), "--config", str(cfg_file), "--output", str(out1),
                     "--quiet"]) == 0
    e = elevations(out1)
    assert len(e) == 41 and e[0, 0] == pytest.approx(T0)
    sea = config.load(cfg_file).environment.sea()
    for t, x, y, z in e:       # above the (surging) platform origin, sea time from the first input
        assert x == pytest.approx(motion.coordinates(t - T0)[0][0], abs=1e-9)
        assert z == pytest.approx(sea.elevation(x, y, t - T0), abs=1e-9)
    assert np.ptp(e[:, 3]) > 0.5
    # the bag carries the sea; replayed from the bag alone it is the same sea
    recorded = wv.sea_from_description(json.loads(read_attachment(out1, "sea_state.json")))
    assert recorded.elevation(3.0, 4.0, 1.7) == pytest.approx(sea.elevation(3.0, 4.0, 1.7))
    out2 = tmp_path / "out2"
    assert cli.main(["replay", str(out1), "--output", str(out2), "--quiet"]) == 0
    np.testing.assert_array_equal(elevations(out2), e)
    # the Rerun view draws the free surface from the recorded sea
    from rerun.chunk import RrdReader
    rrd = tmp_path / "run.rrd"
    assert cli.main(["view", str(out1), "--save", str(rrd)]) == 0
    entities = {str(c.entity_path) for c in RrdReader(str(rrd)).stream().to_chunks()}
    assert {"/world/sea_surface", "/wave_elevation"} <= entities


def test_record_sea_replays_from_the_bag_without_the_file(tmp_path):
    t = np.arange(0.0, 60.0, 0.1)
    (tmp_path / "tank.csv").write_text("time,elevation\n" + "".join(
        f"{a:.17g},{0.5 * np.cos(2 * np.pi * a / 6.0):.17g}\n" for a in t))
    cfg_file = wavy_config(tmp_path, {"type": "record", "file": "tank.csv"})
    bag_in, _ = motion_bag(tmp_path, n=21)
    out1 = tmp_path / "out1"
    assert cli.main(["replay", str(bag_in), "--config", str(cfg_file), "--output", str(out1),
                     "--quiet"]) == 0
    e1 = elevations(out1)
    (tmp_path / "tank.csv").unlink()
    out2 = tmp_path / "out2"
    assert cli.main(["replay", str(out1), "--output", str(out2), "--quiet"]) == 0
    np.testing.assert_array_equal(elevations(out2), e1)
    assert np.ptp(e1[:, 3]) > 0.1
