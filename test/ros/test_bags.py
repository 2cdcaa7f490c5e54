"""Recording, replay and the Rerun view, read back with independent readers."""
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from mcap.reader import make_reader  # noqa: E402
from mcap_ros2.decoder import DecoderFactory  # noqa: E402
from rosbags.highlevel import AnyReader  # noqa: E402

from mooring_ros import cli  # noqa: E402
from mooring_ros.core.config import config_path  # noqa: E402
from mooring_ros.io.motion import HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.motion_publisher import odometry  # noqa: E402
from support.ros_graph import HUNG, ROOT, spin_until, start, stop, wait_outputs_matched  # noqa: E402

SOLVER = "mooring_ros: solver"          # mooring_node's status on /diagnostics
OUTPUT_TOPICS = ["/platform/odom", "/mooring/wrench", "/mooring/tensions", "/mooring/nodes", "/mooring/fairlead_force/line1",
                 "/mooring/fairlead_force/line2", "/mooring/fairlead_force/line3", "/clock"]


@pytest.fixture(scope="module")
def demo_bag(tmp_path_factory, ros_env):
    d = tmp_path_factory.mktemp("demo")
    bag = d / "run"
    p = subprocess.run([sys.executable, "-m", "mooring_ros.ros.demo", "--motion", "prescribed",
                        "--duration", "3", "--real-time-factor", "2", "--log", str(d / "live.csv"), "--record",
                        str(bag)], env=ros_env, capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stdout + p.stderr
    return bag


def mcap_read(bag: Path):
    """Every message with the mcap reader and mcap-ros2 decoding: {topic: [(log_time, msg)]}."""
    out = {}
    with open(next(bag.glob("*.mcap")), "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        header = reader.get_header()
        assert header.profile == "ros2"
        summary = reader.get_summary()
        assert summary.chunk_indexes and all(c.compression == "zstd"
                                             for c in summary.chunk_indexes)
        assert {s.encoding for s in summary.schemas.values()} == {"ros2msg"}
        assert {c.message_encoding for c in summary.channels.values()} == {"cdr"}
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            out.setdefault(channel.topic, []).append((message.log_time, decoded, schema.name))
    return out


def rosbags_read(bag: Path):
    out = {}
    with AnyReader([bag]) as reader:
        for conn, t, raw in reader.messages():
            out.setdefault(conn.topic, []).append((t, reader.deserialize(raw, conn.msgtype),
                                                   conn.msgtype))
    return out


def test_recorded_demo_reads_back_with_two_independent_readers(demo_bag):
    a, b = mcap_read(demo_bag), rosbags_read(demo_bag)
    meta = yaml.safe_load((demo_bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    counts = {t["topic_metadata"]["name"]: t["message_count"]
              for t in meta["topics_with_message_count"]}
    types = {t["topic_metadata"]["name"]: t["topic_metadata"]["type"]
             for t in meta["topics_with_message_count"]}
    assert meta["storage_identifier"] == "mcap" and meta["message_count"] == sum(counts.values())
    for topic in OUTPUT_TOPICS:
        assert len(a[topic]) == len(b[topic]) == counts[topic] == 61, topic
        assert a[topic][0][2] == b[topic][0][2] == types[topic]
    assert len(a["/diagnostics"]) == counts["/diagnostics"] >= 1
    # markers every 5th tick (parameter markers_every)
    assert len(a["/mooring/markers"]) == len(b["/mooring/markers"]) == counts["/mooring/markers"] \
        == 13
    for topic in ("/platform/odom", "/mooring/wrench", "/mooring/nodes"):
        for (ta, ma, _), (tb, mb, _) in zip(a[topic], b[topic]):
            stamp = ma.header.stamp.sec * 10 ** 9 + ma.header.stamp.nanosec
            assert ta == tb == stamp
            assert mb.header.stamp.sec * 10 ** 9 + mb.header.stamp.nanosec == stamp
    # the sim time runs 0, 0.05, ... 3.0 s on /clock, and the wrench values agree
    clock = [m.clock.sec + m.clock.nanosec * 1e-9 for _, m, _ in a["/clock"]]
    assert clock == pytest.approx(np.arange(61) * 0.05)
    for (_, ma, _), (_, mb, _) in zip(a["/mooring/wrench"], b["/mooring/wrench"]):
        assert ma.wrench.force.z == mb.wrench.force.z < -1.8e6
    assert yaml.safe_load(config_path("oc4_semisubmersible").read_text())["name"] == \
        "oc4_semisubmersible"


def test_rerun_cli_validates_the_mcap(demo_bag):
    rerun = shutil.which("rerun", path=os.path.dirname(sys.executable) + os.pathsep +
                         os.environ.get("PATH", ""))
    assert rerun, "rerun-sdk's CLI is a test dependency"
    p = subprocess.run([rerun, "mcap", "check", str(next(demo_bag.glob("*.mcap")))],
                       capture_output=True, text=True, timeout=120, env=dict(os.environ, CI="true"))
    assert p.returncode == 0, p.stdout + p.stderr
    text = p.stdout + p.stderr
    for topic in OUTPUT_TOPICS + ["/mooring/markers"]:
        assert topic in text


def test_offline_replay_reproduces_the_live_tensions(demo_bag, tmp_path):
    out_bag, out_csv = tmp_path / "replayed", tmp_path / "replayed.csv"
    assert cli.main(["replay", str(demo_bag), "--output", str(out_bag), "--csv", str(out_csv),
                     "--quiet"]) == 0
    live = {t: [m for _, m, _ in v] for t, v in rosbags_read(demo_bag).items()}
    again = {t: [m for _, m, _ in v] for t, v in rosbags_read(out_bag).items()}
    assert len(again["/mooring/tensions"]) == len(live["/mooring/tensions"]) == 61
    for a, b in zip(live["/mooring/tensions"], again["/mooring/tensions"]):
        assert np.asarray(b.data) == pytest.approx(np.asarray(a.data), rel=1e-9)
    for a, b in zip(live["/mooring/wrench"], again["/mooring/wrench"]):
        assert (b.header.stamp.sec, b.header.stamp.nanosec) == (a.header.stamp.sec,
                                                                a.header.stamp.nanosec)
        assert b.wrench.force.x == pytest.approx(a.wrench.force.x, rel=1e-9, abs=1e-6)
    assert len(again["/platform/odom"]) == 61            # the inputs are in the output bag
    from mooring_ros.io.results import read_csv
    _, data = read_csv(out_csv)
    assert len(data) == 61 and data[-1, 0] == pytest.approx(3.0)
    assert data[:, 1] == pytest.approx([np.asarray(m.data)[0] for m in live["/mooring/tensions"]],
                                       rel=1e-9)


def test_replay_errors_are_clear(demo_bag, tmp_path, capsys):
    assert cli.main(["replay", str(demo_bag), "--topic", "/nope", "--csv",
                     str(tmp_path / "x.csv")]) == 2
    assert "--topic: '/nope' is not in the bag" in capsys.readouterr().err
    assert cli.main(["replay", str(tmp_path / "missing"), "--csv", str(tmp_path / "x.csv")]) == 2
    assert "no .mcap file" in capsys.readouterr().err


def test_view_makes_a_rerun_recording_with_the_bag_values(demo_bag, tmp_path):
    from rerun.chunk import RrdReader
    rrd = tmp_path / "run.rrd"
    assert cli.main(["view", str(demo_bag), "--save", str(rrd)]) == 0
    chunks = RrdReader(str(rrd)).stream().to_chunks()
    by_entity = {}
    for c in chunks:
        by_entity.setdefault(str(c.entity_path), []).append(c.to_record_batch())
    for e in ("/world/lines/line1", "/world/lines/line2", "/world/lines/line3",
              "/world/anchors", "/world/fairleads", "/world/seabed", "/world/platform",
              "/tension/line2/fairlead", "/tension/line2/anchor",
              "/diagnostics/real_time_factor"):
        assert e in by_entity, e
    t, v = [], []
    for b in by_entity["/tension/line2/fairlead"]:
        if "Scalars:scalars" not in b.schema.names:      # the static legend name
            continue
        t += b.column(b.schema.names.index("time_from_start")).to_pylist()
        v += [x[0] for x in b.column(b.schema.names.index("Scalars:scalars")).to_pylist()]
    live = [(m.data[2], ts) for ts, m, _ in rosbags_read(demo_bag)["/mooring/tensions"]]
    assert v == pytest.approx([x for x, _ in live], rel=1e-12)
    assert [x.total_seconds() for x in t] == pytest.approx(np.arange(61) * 0.05, abs=1e-6)
    seabed = by_entity["/world/seabed"][0]
    centres = seabed.column(seabed.schema.names.index("Boxes3D:centers")).to_pylist()
    assert centres[0][0][2] == pytest.approx(-200.0)


def _feed(node, pub, motion, t0, n, dt, wait=None):
    for k in range(n):
        pub.publish(odometry(motion, k * dt, cv.sec_to_stamp(t0 + k * dt), "world", "platform"))
        spin_until(node, lambda: False, wait or dt)


def test_kill_minus_9_keeps_everything_up_to_the_last_chunk(rclpy_node, ros_env, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from mooring_ros.bag import read_messages
    from nav_msgs.msg import Odometry
    from support.ros_graph import wait_report
    bag = tmp_path / "killed"
    # in a namespace of its own: a killed participant lingers in discovery for a while
    proc = start("mooring_ros.ros.node", {"config": "ecn_conf1", "record_path": str(bag)},
                 ros_env, tmp_path / "k.log", namespace="/killed")
    pub = rclpy_node.create_publisher(Odometry, "/killed/platform/odom", 100)
    got, diags = [], []
    subs = [rclpy_node.create_subscription(WrenchStamped, "/killed/mooring/wrench", got.append,
                                           100),
            rclpy_node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)]
    try:
        assert spin_until(rclpy_node, lambda: pub.get_subscription_count() > 0
                          and subs[0].get_publisher_count() > 0, HUNG)
        wait_outputs_matched(rclpy_node, ["mooring/wrench"], tmp_path / "k.log")
        _feed(rclpy_node, pub, HarmonicMotion([]), 100.0, 60, 0.01, wait=0.05)
        assert spin_until(rclpy_node, lambda: len(got) >= 60, 120.0)
        # the node flushes the bag just before each report: the first report after the last
        # input (the solver at its stamp) follows a flush that holds all 60 inputs and answers
        wait_report(rclpy_node, diags, SOLVER, lambda v: v["sim_time"] == f"{100.0 + 0.59:.6f}")
        proc.send_signal(signal.SIGKILL)
        proc.wait(10)
    finally:
        rclpy_node.destroy_publisher(pub)
        for sub in subs:
            rclpy_node.destroy_subscription(sub)
        stop(proc)
    msgs = list(read_messages(bag))
    odom = [m for t, _, _, m in msgs if t == "/platform/odom"]
    wrench = [m for t, _, _, m in msgs if t == "/mooring/wrench"]
    assert len(odom) == 60 and len(wrench) == 60
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] >= 120


def test_sigterm_finalises_and_unwritable_path_keeps_running(rclpy_node, ros_env, tmp_path):
    from nav_msgs.msg import Odometry
    from geometry_msgs.msg import WrenchStamped
    bag = tmp_path / "ok"
    good = start("mooring_ros.ros.node", {"config": "ecn_conf1", "record_path": str(bag)},
                 ros_env, tmp_path / "g.log")
    pub = rclpy_node.create_publisher(Odometry, "platform/odom", 100)
    got = []
    sub = rclpy_node.create_subscription(WrenchStamped, "mooring/wrench", got.append, 100)
    try:
        assert spin_until(rclpy_node, lambda: pub.get_subscription_count() > 0, HUNG)
        assert spin_until(rclpy_node, lambda: sub.get_publisher_count() > 0, HUNG)
        wait_outputs_matched(rclpy_node, ["mooring/wrench"], tmp_path / "g.log")
        _feed(rclpy_node, pub, HarmonicMotion([]), 10.0, 20, 0.01, wait=0.05)
        assert spin_until(rclpy_node, lambda: len(got) >= 20, 120.0), \
            (tmp_path / "g.log").read_text()
        good.send_signal(signal.SIGTERM)
        assert good.wait(60) == 0
        r = rosbags_read(bag)
        assert len(r["/platform/odom"]) == 20 and len(r["/mooring/wrench"]) == 20

        bad = start("mooring_ros.ros.node", {"config": "ecn_conf1",
                                             "record_path": "/proc/no_such_dir/bag"},
                    ros_env, tmp_path / "b.log")
        assert spin_until(rclpy_node, lambda: pub.get_subscription_count() > 0, HUNG)
        wait_outputs_matched(rclpy_node, ["mooring/wrench"], tmp_path / "b.log")
        n = len(got)
        _feed(rclpy_node, pub, HarmonicMotion([]), 20.0, 5, 0.01, wait=0.1)
        assert spin_until(rclpy_node, lambda: len(got) >= n + 5, 120.0)
        assert bad.poll() is None
        log = (tmp_path / "b.log").read_text()
        assert "record_path: cannot write '/proc/no_such_dir/bag'" in log
        assert "not recording, the simulation goes on" in log
        stop(bad)
    finally:
        rclpy_node.destroy_subscription(sub)
        rclpy_node.destroy_publisher(pub)
        stop(good)


def test_standalone_recorder_records_chosen_topics(rclpy_node, ros_env, tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import String
    from support.ros_graph import wait_report
    diags = []
    dsub = rclpy_node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)
    bag = tmp_path / "rec"
    proc = start("mooring_ros.ros.recorder", {"path": str(bag), "topics": "['/probe/wrench']"},
                 ros_env, tmp_path / "r.log")
    pub = rclpy_node.create_publisher(WrenchStamped, "/probe/wrench", 100)
    other = rclpy_node.create_publisher(String, "/probe/other", 10)
    try:
        assert spin_until(rclpy_node, lambda: pub.get_subscription_count() > 0, HUNG), \
            (tmp_path / "r.log").read_text()
        for k in range(25):
            m = WrenchStamped()
            m.header.stamp = cv.sec_to_stamp(1.0 + k)
            m.wrench.force.x = float(k)
            pub.publish(m)
            other.publish(String(data="x"))
            spin_until(rclpy_node, lambda: False, 0.02)
        # stopped once it has all 25 (its report counts them), however long that took
        wait_report(rclpy_node, diags, "mooring_recorder", lambda v: v["messages"] == "25")
        proc.send_signal(signal.SIGINT)
        assert proc.wait(60) == 0
    finally:
        rclpy_node.destroy_publisher(pub)
        rclpy_node.destroy_publisher(other)
        rclpy_node.destroy_subscription(dsub)
        stop(proc)
    r = rosbags_read(bag)
    assert set(r) == {"/probe/wrench"}
    assert [m.wrench.force.x for _, m, _ in r["/probe/wrench"]] == [float(k) for k in range(25)]


def test_shipped_ecn_motion_bag_replays_like_simulate(tmp_path):
    """The shipped bag of case 7 through replay equals the same harmonic run through simulate.

    (Not case 6: on real chain its snaps are chaotic, and the last-bit differences between the
    message path and the harmonic's own pose grow there from the first snap on.)"""
    from mooring_ros.loads import tension_loops
    from mooring_ros.io.results import read_csv
    from support import load
    out = tmp_path / "case7.csv"
    assert cli.main(["replay", str(ROOT / "bags" / "ecn_conf2_T3.16_motion"), "--csv", str(out),
                     "--quiet"]) == 0
    _, data = read_csv(out)
    ref = tension_loops.harmonic_run(load("ecn_conf2"), "surge", 0.125, 3.16, 8, output_dt=0.02)
    assert data[:, 0] == pytest.approx(ref.t, abs=1e-9)
    # after the abrupt start's slack jerk (the first period), where the chain's response to
    # last-bit input differences is not yet damped
    m = ref.t >= 3.16
    assert data[m, 1] == pytest.approx(ref.fairlead_tension[m, 0], rel=1e-6, abs=1e-6)


def test_shipped_bags_are_small_and_readable():
    total = sum(f.stat().st_size for f in (ROOT / "bags").rglob("*") if f.is_file())
    assert total < 5e6
    for bag in sorted(p for p in (ROOT / "bags").iterdir() if p.is_dir()):
        r = rosbags_read(bag)
        assert "/platform/odom" in r and len(r["/platform/odom"]) > 100
        from mooring_ros.bag import read_attachment
        assert b"line_types" in read_attachment(bag, "mooring_config.yaml")


def test_mooring_node_logs_live_to_rerun(rclpy_node, ros_env, tmp_path):
    from nav_msgs.msg import Odometry
    from geometry_msgs.msg import WrenchStamped
    from rerun.chunk import RrdReader
    rrd = tmp_path / "live.rrd"
    proc = start("mooring_ros.ros.node", {"config": "ecn_conf1", "rerun": str(rrd)},
                 ros_env, tmp_path / "rr.log")
    pub = rclpy_node.create_publisher(Odometry, "platform/odom", 100)
    got = []
    sub = rclpy_node.create_subscription(WrenchStamped, "mooring/wrench", got.append, 100)
    try:
        assert spin_until(rclpy_node, lambda: pub.get_subscription_count() > 0
                          and sub.get_publisher_count() > 0, HUNG), (tmp_path / "rr.log").read_text()
        wait_outputs_matched(rclpy_node, ["mooring/wrench"], tmp_path / "rr.log")
        _feed(rclpy_node, pub, HarmonicMotion([]), 5.0, 10, 0.01, wait=0.05)
        assert spin_until(rclpy_node, lambda: len(got) >= 10, 120.0)
        proc.send_signal(signal.SIGINT)
        assert proc.wait(60) == 0
    finally:
        rclpy_node.destroy_subscription(sub)
        rclpy_node.destroy_publisher(pub)
        stop(proc)
    entities = {str(c.entity_path) for c in RrdReader(str(rrd)).stream().to_chunks()}
    for e in ("/world/lines/chain", "/world/platform", "/tension/chain/fairlead", "/world/seabed"):
        assert e in entities, (e, entities)


def test_live_replay_drives_mooring_node_on_bag_time(rclpy_node, ros_env, tmp_path):
    """replay --publish plays the motion with /clock; mooring_node answers on bag time.

    Case 7 (harmonic): in the snap case 6 the node's default accuracy control refines the step
    through every snap. At 4 times real time (200 inputs/s) the node's speed is the machine's:
    with the default queue a loaded 2-core machine made it drop a fifth of the inputs, a starved
    one (CI, the node's step 20 times its usual cost) nine tenths. The node's queue here holds the
    whole bag (qos_depth 2000), so that what it answers does not depend on how fast it runs, only
    on the graph: every input answered, none lost silently (answered + the node's own
    dropped_inputs = every input), in stamp order, from the bag's first stamp to its last, with
    the settled peak of case 7. (Drops from a full queue: test_ros_graph, qos_depth 2.)"""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from rosgraph_msgs.msg import Clock
    from mooring_ros.bag import read_messages
    from support.ros_graph import report
    bag = ROOT / "bags" / "ecn_conf2_T3.16_motion"
    inputs = [cv.stamp_to_sec(m.header.stamp) for _, _, _, m in
              read_messages(bag, ["/platform/odom"])]
    assert len(inputs) == 1265
    got, diags = [], []
    sub = rclpy_node.create_subscription(WrenchStamped, "mooring/wrench", got.append, 2000)
    dsub = rclpy_node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)
    clock = rclpy_node.create_publisher(Clock, "/clock", 10)
    node = start("mooring_ros.ros.node", {"config": "ecn_conf2", "use_sim_time": True,
                                          "qos_depth": 2000}, ros_env, tmp_path / "n.log")
    try:
        assert spin_until(rclpy_node, lambda: sub.get_publisher_count() > 0, HUNG)
        wait_outputs_matched(rclpy_node, ["mooring/wrench"], tmp_path / "n.log")
        rep = subprocess.Popen([sys.executable, "-m", "mooring_ros.cli", "replay", str(bag),
                                "--publish", "--rate", "4"], env=ros_env,
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        end = time.monotonic() + 300.0                   # a hung replay, not a slow one
        while rep.poll() is None and time.monotonic() < end:
            spin_until(rclpy_node, lambda: False, 0.1)
        out = rep.communicate(timeout=10)[0]

        def covers_the_end(values):
            return values.get("sim_time") == f"{inputs[-1]:.6f}"
        # the node reports on its (sim) clock, which stopped with the bag: move it on, a second
        # at a time, until a report covers the last input (never the one a full queue drops)
        for j in range(240):
            clock.publish(Clock(clock=cv.sec_to_stamp(inputs[-1] + 1.0 + j)))
            if spin_until(rclpy_node, lambda: report(diags, SOLVER, covers_the_end), 0.5):
                break
        assert report(diags, SOLVER, covers_the_end), (tmp_path / "n.log").read_text()
        st, values = report(diags, SOLVER, covers_the_end)
        spin_until(rclpy_node, lambda: len(got) >= int(values["ticks"]), HUNG)
    finally:
        rclpy_node.destroy_subscription(sub)
        rclpy_node.destroy_subscription(dsub)
        rclpy_node.destroy_publisher(clock)
        stop(node)
    assert rep.returncode == 0, out
    assert "published 1265 messages from /platform/odom with /clock" in out
    answered, dropped = int(values["ticks"]), int(values["dropped_inputs"])
    rejected = {k: v for k, v in values.items() if k.startswith("rejected.") and v != "0"}
    assert not rejected, values
    assert answered + dropped == 1265, values             # nothing lost silently
    # the queue holds every input: the node takes them all, however slowly it runs (a drop
    # here would be the transport's, which reliable delivery into a deep reader does not do)
    assert dropped == 0 and answered == 1265, values
    assert len(got) == answered                           # every answer published
    stamps = [cv.stamp_to_sec(m.header.stamp) for m in got]
    assert all(b > a for a, b in zip(stamps, stamps[1:]))     # in stamp order
    assert set(stamps) <= set(inputs)                     # each one an input's stamp
    assert stamps[0] == inputs[0] == 0.0
    assert stamps[-1] == inputs[-1] == pytest.approx(8 * 3.16, abs=0.02)
    settled = [m for m, t in zip(got, stamps) if t >= 3 * 3.16]    # after the start transient
    peak = max(-m.wrench.force.x for m in settled)    # the line pulls towards the anchor (-x)
    assert 20.0 < peak < 30.0            # case 7's loop (thesis Fig. 5.6; 24.6 N offline)


def test_the_rclpy_free_codec_agrees_with_rclpy():
    """The bag layer's shipped schemas are rclpy's introspection (what RosBagWriter writes),
    and its encoding and decoding give rclpy's values; the tests' rclpy-free odometry is
    platform_motion's."""
    from rclpy.serialization import deserialize_message, serialize_message

    from support import bag_files
    from mooring_ros.bag import codec
    from mooring_ros.ros import bag as rosbag
    for typ, text in codec.schemas().items():
        assert rosbag.schema_of(typ) == text, typ
    from mooring_ros.io.motion import Harmonic
    motion = HarmonicMotion([Harmonic("surge", 2.0, 10.0), Harmonic("pitch", 0.05, 7.0)],
                            (0.0,) * 6)
    stamp = cv.sec_to_stamp(3.25)
    ref = odometry(motion, 1.3, stamp, "world", "platform")
    mine = bag_files.odometry(motion, 1.3, stamp, "world", "platform")
    typ = "nav_msgs/msg/Odometry"
    assert deserialize_message(codec.encode(typ, mine), type(ref)) == ref
    decoded = codec.decode(typ, codec.schema(typ), serialize_message(ref))
    assert decoded == mine
    assert codec.decode(typ, codec.schema(typ), codec.encode(typ, ref)) == mine
