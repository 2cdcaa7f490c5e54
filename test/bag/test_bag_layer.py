"""The bag layer without rclpy: write, read back with independent readers, odd bags.

Runs where ROS is not installed (test_layers runs it with rclpy blocked)."""
import re

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rosbags.highlevel import AnyReader

from support.bag_files import EPOCH_NS, ODOMETRY, cut_bags, motion_bag
from mooring_ros.bag import (BagError, BagWriter, ReadReport, codec, read_attachment,
                             read_messages, topics_of)
from mooring_ros.bag.topics import pick_topics
from mooring_ros.core.config import config_path, load_config
from mooring_ros.io import message_fields as mf
from mooring_ros.io.motion import Harmonic, HarmonicMotion


def test_a_written_bag_reads_back_with_mcap_and_rosbags(tmp_path):
    bag = tmp_path / "b"
    stamps = motion_bag(bag, n=20)
    motion = HarmonicMotion([Harmonic("surge", 0.1, 1.58)], load_config("ecn_conf1").initial_pose)
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] == 20 and meta["storage_identifier"] == "mcap"
    assert meta["topics_with_message_count"][0]["topic_metadata"]["type"] == ODOMETRY
    with open(next(bag.glob("*.mcap")), "rb") as f:     # the mcap reader, its own decoder
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        got = [(m.log_time, d, s.encoding) for s, _, m, d in reader.iter_decoded_messages()]
    assert [t for t, _, _ in got] == stamps and {e for _, _, e in got} == {"ros2msg"}
    with AnyReader([bag]) as r:                           # rosbags, its own CDR parser
        rb = [(t, r.deserialize(raw, c.msgtype)) for c, t, raw in r.messages()]
    assert [t for t, _ in rb] == stamps
    for k, ((_, a, _), (_, b)) in enumerate(zip(got, rb)):
        pose, twist = motion(k * 20_000_000 * 1e-9)
        ref = mf.twist_from_msg(a.twist.twist, mf.pose_from_msg(a.pose.pose))
        assert [a.pose.pose.position.x, b.pose.pose.position.x] == [pose.position[0]] * 2
        assert b.twist.twist.linear.x == a.twist.twist.linear.x
        np.testing.assert_allclose(ref.linear, twist.linear, atol=1e-12)
        assert a.header.stamp.sec * 10**9 + a.header.stamp.nanosec == stamps[k]
        assert b.header.frame_id == "world" and b.child_frame_id == "platform"
    assert topics_of(bag) == {"/platform/odom": ODOMETRY}
    assert read_attachment(bag, "mooring_config.yaml") == config_path("ecn_conf1").read_bytes()
    assert pick_topics(bag, None) == ("/platform/odom", ODOMETRY, None)


def test_the_layer_reads_what_it_wrote_field_by_field(tmp_path):
    bag = tmp_path / "b"
    w = BagWriter(bag)
    t = codec.message("std_msgs/msg/Float64MultiArray")
    dim = codec.message("std_msgs/msg/Float64MultiArray").layout
    t.layout.dim = [dict(label="line:a,b", size=2, stride=4),
                    dict(label="end:fairlead,anchor", size=2, stride=2)]
    t.data = [1.5, 2.5, 3.5, 4.5]
    w.write("/mooring/tensions", t, 7)
    c = codec.message("sensor_msgs/msg/PointCloud2")
    pts = np.zeros(3, dtype=mf._CLOUD)
    pts["x"], pts["line"] = [1.0, 2.0, 3.0], [0, 0, 1]
    c.width, c.height, c.point_step, c.data = 3, 1, mf._CLOUD.itemsize, pts.tobytes()
    w.write("/mooring/nodes", c, 8)
    w.close()
    assert dim.dim == [] and dim.data_offset == 0
    msgs = list(read_messages(bag))
    assert [m[:3] for m in msgs] == [("/mooring/tensions", "std_msgs/msg/Float64MultiArray", 7),
                                     ("/mooring/nodes", "sensor_msgs/msg/PointCloud2", 8)]
    m = msgs[0][3]
    assert m.layout.dim[0].label == "line:a,b" and list(m.data) == [1.5, 2.5, 3.5, 4.5]
    assert codec.type_name(m) == "std_msgs/msg/Float64MultiArray"
    got = mf.cloud_to_array(msgs[1][3])
    assert list(got["x"]) == [1.0, 2.0, 3.0] and list(got["line"]) == [0, 0, 1]
    raw = list(read_messages(bag, ["/mooring/tensions"], decode="raw"))
    assert raw[0][3] == codec.encode("std_msgs/msg/Float64MultiArray", m)
    with pytest.raises(BagError, match="unknown message type 'tf2_msgs/msg/TFMessage'"):
        codec.schema("tf2_msgs/msg/TFMessage")


def _cut(tmp_path):
    bag = tmp_path / "cut"
    stamps = motion_bag(bag, n=200, chunk_size=8 * 1024)
    mcap = next(bag.glob("*.mcap"))
    with open(mcap, "rb") as f:
        chunks = list(make_reader(f).get_summary().chunk_indexes)
    return bag, mcap, stamps, chunks


def test_a_truncated_bag_reads_up_to_its_last_complete_chunk(tmp_path):
    bag, mcap, stamps, chunks = _cut(tmp_path)
    c = chunks[len(chunks) // 2]
    size = c.chunk_start_offset + c.chunk_length // 2
    mcap.write_bytes(mcap.read_bytes()[:size])
    report = ReadReport()
    got = [t for _, _, t, _ in read_messages(bag, report=report)]
    assert got == [s for s in stamps if s < c.message_start_time]
    assert report.truncated == "it ends inside a record" and report.size == size
    (w,) = report.warnings()
    assert "is truncated" in w and f"{len(got)} messages; the rest is lost" in w


def test_a_corrupt_chunk_stops_the_read_or_is_skipped(tmp_path):
    bag, mcap, stamps, chunks = _cut(tmp_path)
    c = chunks[2]
    data = bytearray(mcap.read_bytes())
    mid = c.chunk_start_offset + c.chunk_length // 2
    data[mid:mid + 64] = bytes(b ^ 0x5A for b in data[mid:mid + 64])
    mcap.write_bytes(bytes(data))
    with pytest.raises(BagError, match=r"chunk 3 \(log times .*--skip-bad-chunks"):
        list(read_messages(bag))
    report = ReadReport()
    got = [t for _, _, t, _ in read_messages(bag, skip_bad_chunks=True, report=report)]
    assert got == [s for s in stamps if not c.message_start_time <= s <= c.message_end_time]
    assert report.bad_chunks == ["chunk 3"] and "skipped 1 of" in report.warnings()[0]


@pytest.mark.parametrize("content,message", [
    (b"", "is empty (0 bytes)"), (b"\x89MCAP0\r\n", "holds only the MCAP magic"),
    (bytes(range(256)) * 4, "is not an MCAP file")])
def test_odd_files_are_clear_errors(tmp_path, content, message):
    f = tmp_path / "bad.mcap"
    f.write_bytes(content)
    with pytest.raises(BagError, match=re.escape(message)):
        list(read_messages(f))


def test_a_payload_that_is_not_its_type_names_the_message(tmp_path):
    bag = tmp_path / "p"
    w = BagWriter(bag)
    w.write_raw("/platform/odom", ODOMETRY, b"\x00\x01\x00\x00garbage", 5)
    w.close()
    with pytest.raises(BagError, match="message 0 on /platform/odom .* does not decode as "
                                       "nav_msgs/msg/Odometry"):
        list(read_messages(bag))
    with pytest.raises(BagError, match="exists and is not an empty directory"):
        BagWriter(bag)


def test_loads_and_batch_read_a_bag_without_the_ros_layer(tmp_path):
    from mooring_ros.batch.sources import BagMotion
    from mooring_ros.loads.record import read_bag
    bag = tmp_path / "m"
    stamps = motion_bag(bag, n=10)
    src = BagMotion(bag)
    assert list(src.t) == [s // 10**9 + (s % 10**9) * 1e-9 for s in stamps]   # sec + nanosec
    pose, _ = src(src.t[3])
    assert pose.position[0] == next(m for i, (_, _, _, m) in enumerate(read_messages(bag))
                                    if i == 3).pose.pose.position.x
    t = tmp_path / "t"
    w = BagWriter(t)
    for k in range(3):
        m = codec.message("std_msgs/msg/Float64MultiArray")
        m.layout.dim = [dict(label="line:a", size=1, stride=2), dict(label="end:x", size=2)]
        m.data = [10.0 + k, 1.0]
        w.write("/mooring/tensions", m, EPOCH_NS + k * 10**8)
    w.close()
    rec = read_bag(t)
    assert list(rec.series["a.fairlead"]) == [10.0, 11.0, 12.0]
    assert list(rec.series["a.anchor"]) == [1.0] * 3


def test_truncated_bags_are_read_to_the_last_whole_chunk_or_refused(tmp_path):
    """Issue 26 item 4: a bag cut at 11, 12, 16, 18 bytes, in the middle or one byte short of
    the whole is read up to its last whole chunk with the loss reported, or refused with a
    BagError; never a struct.error."""
    full = 200
    for cut, d, size in cut_bags(tmp_path):
        rep = ReadReport()
        try:
            n = len(list(read_messages(d, report=rep)))
        except BagError:
            continue
        assert rep.truncated, cut
        assert any("truncated" in w for w in rep.warnings())
        assert n <= full
        if cut == size - 1:          # only the closing magic is cut: every message is there
            assert n == full
        topics_of(d)
        read_attachment(d, "config.yaml")
