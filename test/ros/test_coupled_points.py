"""Coupled points (issue 8: points "driven directly by a position input") driven everywhere the
bodies are: ``simulate --motion POINT=FILE`` / ``--harmonic POINT:x A T``, the node's
``<point>/odom`` input, bags and replay; against MoorDyn (PyPI ``moordyn``) driving the same
coupled point of the same file.

The system is the shipped chain-polyester-chain line with its clump weight
(config/moordyn/chain_polyester_clump.dat) with its fairlead, point 4, a Coupled point instead of
a Vessel one: the top chain ends on the coupled point, which nothing but its own input moves.
"""
import math
from pathlib import Path

import numpy as np
import pytest

from support import moordyn_ref
from mooring_ros import cli
from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.system import MooringSystem
from support.moordyn_runner import run_moordyn_file
from mooring_ros.io.results import read_csv

ROOT = Path(__file__).resolve().parents[2]
CLUMP = ROOT / "config" / "moordyn" / "chain_polyester_clump.dat"
AT = np.array([-40.0, 0.0, -15.0])        # point 4 of the file


def _coupled_clump(folder):
    """The shipped clump file with point 4 Coupled and FAIRTEN/ANCHTEN of every line in
    OUTPUTS."""
    lines = CLUMP.read_text().splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split()[:2] == ["4", "Vessel"])
    lines[k] = lines[k].replace("Vessel", "Coupled")
    i = next(k for k, ln in enumerate(lines) if "OUTPUTS" in ln)
    j = next(k for k in range(i + 1, len(lines)) if "---" in lines[k])
    chans = [f"FairTen{n}" for n in (1, 2, 3)] + [f"AnchTen{n}" for n in (1, 2, 3)]
    path = Path(folder) / "clump_coupled.dat"
    path.write_text("\n".join(lines[:i + 1] + chans + lines[j:]) + "\n")
    return path


def _write_points(path, t, xyz):
    rows = ["time,x,y,z"] + [",".join(repr(float(v)) for v in (tk, *p)) for tk, p in zip(t, xyz)]
    path.write_text("\n".join(rows) + "\n")


def _central(t, x):
    """Central differences of samples at the uniform times ``t`` (one-sided at the ends)."""
    h = t[1] - t[0]
    v = np.empty_like(x)
    v[1:-1] = (x[2:] - x[:-2]) / (2 * h)
    v[0], v[-1] = (x[1] - x[0]) / h, (x[-1] - x[-2]) / h
    return v


def test_simulate_moves_a_coupled_point_by_its_file_and_harmonics(tmp_path, caplog):
    """``--motion point4=FILE`` (time,x,y,z in world axes) drives the coupled point: every row
    equals ``MooringSystem.step`` with the file's positions and their central differences as
    velocities (the rule of the body motion files); ``--harmonic point4:x A T`` and
    ``point4:z`` equal A sin(2 pi t / T) about the configured position with velocity
    A (2 pi / T) cos(2 pi t / T). A point given no input stays where the config puts it, and
    ``simulate`` says so."""
    dat = _coupled_clump(tmp_path)
    cfg = config.load(dat)
    assert [p.name for p in cfg.points if p.kind == "coupled"] == ["point4"]
    t = np.arange(5) * 0.05
    xyz = AT + np.column_stack([-25.0 * t ** 2, 0.0 * t, 2.0 * t])     # out and up
    series = tmp_path / "point4.csv"
    _write_points(series, t, xyz)
    a, b, c = (tmp_path / f"{n}.csv" for n in "abc")
    assert cli.main(["simulate", str(dat), "--motion", f"point4={series}", "--output", str(a),
                     "--quiet"]) == 0
    _, da = read_csv(a)
    ref = MooringSystem(cfg)
    vel = _central(t, xyz)
    for row, tk, p, v in zip(da, t, xyz, vel):
        out = ref.step(tk, Pose(), coupled=(p[None], v[None]))
        np.testing.assert_allclose(row[1:7:2], out.fairlead_tension, rtol=1e-9)
        np.testing.assert_allclose(row[2:7:2], out.anchor_tension, rtol=1e-9)

    caplog.clear()
    assert cli.main(["simulate", str(dat), "--duration", "0.2", "--output-dt", "0.05",
                     "--output", str(b), "--quiet"]) == 0
    assert ("coupled point 'point4' has no --motion point4=FILE or --harmonic point4:AXIS: it "
            "stays at its configured position (-40, 0, -15) m") in caplog.text
    _, db = read_csv(b)
    still = MooringSystem(cfg)
    for row in db:
        np.testing.assert_allclose(row[1:7:2], still.step(row[0], Pose()).fairlead_tension,
                                   rtol=1e-9)
    change = abs(da[-1, 5] / db[-1, 5] - 1.0)            # the top chain felt the motion
    assert change > 1e-3

    caplog.clear()
    assert cli.main(["simulate", str(dat), "--duration", "0.2", "--output-dt", "0.05",
                     "--harmonic", "point4:x", "0.5", "4", "--harmonic", "point4:z", "0.2", "3",
                     "--output", str(c), "--quiet"]) == 0
    assert "point4" not in caplog.text
    _, dc = read_csv(c)
    ref = MooringSystem(cfg)
    for row in dc:
        tk = row[0]
        w1, w3 = 2 * math.pi / 4, 2 * math.pi / 3
        p = AT + [0.5 * math.sin(w1 * tk), 0.0, 0.2 * math.sin(w3 * tk)]
        v = np.array([0.5 * w1 * math.cos(w1 * tk), 0.0, 0.2 * w3 * math.cos(w3 * tk)])
        out = ref.step(tk, Pose(), coupled=(p[None], v[None]))
        np.testing.assert_allclose(row[1:7:2], out.fairlead_tension, rtol=1e-9)


@pytest.mark.parametrize("flags, message", [
    (["--motion", "point9=m.csv"],
     "--motion: unknown body or coupled point 'point9' in 'point9=m.csv' (the config's "
     "bodies: platform; coupled points: point4)"),
    (["--harmonic", "point4:surge", "1", "10"],
     "--harmonic: coupled point 'point4' moves along x, y or z, got 'surge' in 'point4:surge'"),
    (["--harmonic", "point4:x", "1", "-2"], "--harmonic PERIOD: must be > 0, got -2.0"),
    (["--motion", "point4=m.csv", "--motion", "point4=m.csv"],
     "--motion: coupled point 'point4' is given twice ('m.csv' and 'm.csv')"),
    (["--motion", "point4=m.csv", "--harmonic", "point4:y", "1", "10"],
     "--motion and --harmonic: give one or the other for coupled point 'point4'"),
    (["--motion", "point4=body.csv"],
     "--motion: 'body.csv' (coupled point 'point4'): line 1: column 'roll' is not one of "
     "time,x,y,z (aliases: t, surge, sway, heave)"),
    (["--motion", "point4=short.csv"],
     "--motion: 'short.csv' (coupled point 'point4'): line 3: expected 4 values (time,x,y,z), "
     "got 3"),
])
def test_simulate_bad_coupled_point_flags_exit_2_naming_flag_and_value(flags, message, tmp_path,
                                                                       capsys, monkeypatch):
    dat = _coupled_clump(tmp_path)
    monkeypatch.chdir(tmp_path)
    _write_points(tmp_path / "m.csv", [0.0, 0.1], [AT, AT])
    (tmp_path / "body.csv").write_text("time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n"
                                       "1,0,0,0,0,0,0\n")
    (tmp_path / "short.csv").write_text("time,x,y,z\n0,-40,0,-15\n1,-40,0\n")
    rc = cli.main(["simulate", str(dat), "--duration", "0.1", "--output", "o.csv",
                   "--quiet"] + flags)
    err = capsys.readouterr().err
    assert rc == 2 and message in err and "Traceback" not in err


def test_a_point_series_must_cover_the_run(tmp_path, capsys):
    """A coupled point's file that ends before the first body's does is refused (not
    extrapolated), naming the point."""
    dat = _coupled_clump(tmp_path)
    _write_points(tmp_path / "p.csv", [0.0, 0.1], [AT, AT])
    body = tmp_path / "b.csv"
    body.write_text("time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n"
                    "0.2,0,0,0,0,0,0\n")
    rc = cli.main(["simulate", str(dat), "--motion", str(body), "--motion",
                   f"point4={tmp_path / 'p.csv'}", "--output", str(tmp_path / "o.csv"),
                   "--quiet"])
    assert rc == 2
    assert "--motion point4=...: the motion of coupled point 'point4' runs from t = 0.0 to 0.1 " \
           "s" in capsys.readouterr().err


# ---------------------------------------------------------------------------- node data path
def _pipe(path, **params):
    pytest.importorskip("rclpy")
    from mooring_ros.ros.pipeline import Pipeline
    answers, warnings = [], []
    pipe = Pipeline({"config": str(path), **params}, warnings.append, lambda t, m: None)
    pipe.on_answer = lambda out, pose, stamp: answers.append(out)
    return pipe, answers, warnings


def _point_odom(position, velocity, t, child="point4"):
    """nav_msgs/Odometry of a point: pose at ``position``, identity orientation, the twist's
    linear part ``velocity`` (child axes = world axes)."""
    from mooring_ros.ros import conversions as cv
    from mooring_ros.ros.motion_publisher import odometry
    motion = (lambda _t: (Pose(np.asarray(position, dtype=float)),
                          Twist(np.asarray(velocity, dtype=float))))
    return odometry(motion, t, cv.sec_to_stamp(t), "world", child)


def _still_odom(t):
    from mooring_ros.ros import conversions as cv
    from mooring_ros.ros.motion_publisher import odometry
    return odometry(lambda _t: (Pose(), Twist()), t, cv.sec_to_stamp(t), "world", "platform")


def _diag(pipe, t=1.0):
    from mooring_ros.ros import conversions as cv
    st = pipe.diagnostics(cv.sec_to_stamp(t)).status[0]
    return st, {v.key: v.value for v in st.values}


def test_node_takes_the_coupled_point_on_its_own_topic(tmp_path):
    """The node's data path: the coupled point's input is ``point4/odom`` (frame world, child
    frame point4), matched to the first body's stamps as another body's input is; the
    answers equal the rows of ``simulate --motion point4=FILE`` with the same samples (to
    1e-9). Before the point has an input at a stamp, /diagnostics says WARN naming its topic;
    a point in the wrong child frame or below the seabed is refused like a body's input."""
    from diagnostic_msgs.msg import DiagnosticStatus
    dat = _coupled_clump(tmp_path)
    t = np.arange(6) * 0.04
    xyz = AT + np.column_stack([0.5 * np.sin(2 * np.pi * t / 2.0), 0.0 * t, -3.0 * t])
    series = tmp_path / "point4.csv"
    _write_points(series, t, xyz)
    sim = tmp_path / "sim.csv"
    assert cli.main(["simulate", str(dat), "--motion", f"point4={series}", "--output",
                     str(sim), "--quiet"]) == 0
    _, rows = read_csv(sim)
    vel = _central(t, xyz)

    pipe, answers, warnings = _pipe(dat)
    assert [name for name, _, _ in pipe.inputs()] == ["platform/odom", "point4/odom"]
    pipe.on_odom(_still_odom(t[0]))
    st, values = _diag(pipe)
    assert st.level == DiagnosticStatus.WARN and "coupled point 'point4' (point4/odom)" in \
        st.message
    assert values["waiting_for_bodies"] == "point4" and values["point.point4.inputs"] == "0"
    pipe.on_odom(_point_odom(xyz[0], vel[0], t[0], child="platform"), body="point4")
    assert pipe.counters.counts["wrong_frame"] == 1 and answers == []
    pipe.on_odom(_point_odom(AT - [0, 0, 200.0], vel[0], t[0]), body="point4")
    assert pipe.counters.counts["below_seabed"] == 1 and answers == []
    assert any("coupled point 'point4' at z = -215" in w for w in warnings), warnings
    for k in range(len(t)):
        if k:
            pipe.on_odom(_still_odom(t[k]))
        pipe.on_odom(_point_odom(xyz[k], vel[k], t[k]), body="point4")
    assert len(answers) == len(t)
    node = np.array([np.concatenate([[o.t], np.ravel(np.column_stack(
        [o.fairlead_tension, o.anchor_tension]))]) for o in answers])
    np.testing.assert_allclose(node[:, 0], rows[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(node[:, 1:], rows[:, 1:7], rtol=1e-9)
    top = pipe.system.topology             # the point's line end is where the last input put it
    node = top.end_nodes[top.end_points.index("point4")]
    np.testing.assert_allclose(answers[-1].nodes[node], xyz[-1], rtol=1e-12)
    _, values = _diag(pipe)
    assert values["point.point4.inputs"] == str(len(t)) and values["waiting_for_bodies"] == ""


def test_pose_twist_input_of_a_coupled_point(tmp_path):
    """With ``input: pose_twist`` the point takes PoseStamped on ``point4/pose`` and
    TwistStamped on ``point4/twist`` (its velocity in world axes, ``frame_id`` world): the same
    answers as its Odometry."""
    pytest.importorskip("rclpy")
    from geometry_msgs.msg import PoseStamped, TwistStamped
    from mooring_ros.ros import conversions as cv
    dat = _coupled_clump(tmp_path)
    pipe, answers, warnings = _pipe(dat, input="pose_twist")
    ref, expected, _ = _pipe(dat)
    assert [name for name, _, _ in pipe.inputs()] == ["platform/pose", "platform/twist",
                                                      "point4/pose", "point4/twist"]
    for k in range(3):
        t = 0.05 * k
        p, v = AT + [0.2 * k, 0.0, -0.1 * k], [4.0, 0.0, -2.0]
        stamp = cv.sec_to_stamp(t)
        for name, frame in (("platform", "platform"), ("point4", "point4")):
            pose, twist = PoseStamped(), TwistStamped()
            pose.header.stamp = twist.header.stamp = stamp
            pose.header.frame_id, twist.header.frame_id = "world", "world"
            pose.pose.orientation.w = 1.0
            if name == "point4":
                pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = map(float, p)
                twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z = map(float, v)
            body = {} if name == "platform" else {"body": "point4"}
            pipe.on_twist(twist, **body)
            pipe.on_pose(pose, **body)
        ref.on_odom(_still_odom(t))
        ref.on_odom(_point_odom(p, v, t), body="point4")
    assert len(answers) == 3 and not any(pipe.counters.counts.values()), warnings
    for a, b in zip(answers, expected):
        np.testing.assert_allclose(a.fairlead_tension, b.fairlead_tension, rtol=1e-12)


def test_node_refuses_coupled_point_names_that_are_no_topic(tmp_path):
    """A coupled point's input topic is ``<point>/odom``: a point named like a body, or with
    characters a ROS name cannot have, stops the node's start-up naming the point (the config
    itself is valid)."""
    pytest.importorskip("rclpy")
    import yaml
    from mooring_ros.ros.pipeline import Pipeline
    for bad, why in (("platform", "has the name of a body"), ("winch.1", "is not a ROS name")):
        data = yaml.safe_load((ROOT / "config" / "chain_polyester_clump.yaml").read_text())
        data["points"][3] = {"name": bad, "type": "coupled", "position": [-40.0, 0.0, -15.0]}
        data["lines"][2]["end_b"] = bad
        path = tmp_path / "bad.yaml"
        path.write_text(yaml.safe_dump(data))
        assert config.load(path).point(bad).kind == "coupled"
        with pytest.raises(config.ConfigError, match=f"coupled point '{bad}'.*{why}"):
            Pipeline({"config": str(path)}, lambda w: None, lambda t, m: None)


def _point_bag(bag, dat, n=11):
    """/platform/odom (at rest) and /point4/odom (the point swaying 0.4 m, 3 s period) at the
    same stamps, 50 Hz from 0, as mooring_node records them; the config attached."""
    from builtin_interfaces.msg import Time
    from mooring_ros.bag import BagWriter
    w = BagWriter(bag)
    w.add_config(Path(dat).read_bytes())
    for k in range(n):
        t, ns = k * 0.02, k * 20_000_000
        om = 2 * math.pi / 3.0
        p = AT + [0.0, 0.4 * math.sin(om * t), 0.0]
        v = [0.0, 0.4 * om * math.cos(om * t), 0.0]
        m = _point_odom(p, v, t)
        m.header.stamp = Time(sec=0, nanosec=ns)
        w.write("/point4/odom", m, ns)
        s = _still_odom(t)
        s.header.stamp = Time(sec=0, nanosec=ns)
        w.write("/platform/odom", s, ns)
    w.close()
    return bag


def test_replay_feeds_the_recorded_coupled_point_input(tmp_path):
    """A bag with /platform/odom and /point4/odom replays to the rows of ``simulate
    --harmonic point4:y 0.4 3`` (the same motion of the point): the point's topic is found by
    its name, fed to the point and not taken for the platform's motion."""
    pytest.importorskip("rclpy")
    from mooring_ros.ros.replay import replay_offline
    dat = _coupled_clump(tmp_path)
    bag = _point_bag(tmp_path / "bag", dat)
    got, sim = tmp_path / "replay.csv", tmp_path / "sim.csv"
    assert replay_offline(bag, None, None, None, str(got), quiet=True,
                          wrench_axes="world") == 0
    assert cli.main(["simulate", str(dat), "--duration", "0.2", "--output-dt", "0.02",
                     "--harmonic", "point4:y", "0.4", "3", "--output", str(sim), "--quiet"]) == 0
    (hr, dr), (hs, ds) = read_csv(got), read_csv(sim)
    assert hr == hs and dr.shape == ds.shape == (11, len(hs))
    np.testing.assert_allclose(dr[:, 1:], ds[:, 1:], rtol=1e-9, atol=1e-6)
    assert np.ptp(ds[:, 5]) > 1.0           # the point's sway loads the top chain


def test_node_records_and_live_replay_publishes_the_coupled_point(rclpy_node, ros_env, tmp_path):
    """``replay --publish`` of the bag publishes /point4/odom beside /platform/odom; a
    mooring_node on the coupled-point file, recording, answers every stamp, and its bag holds
    the point's input: replayed offline it gives the rows of ``simulate`` again."""
    from support.ros_graph import live_replay
    from mooring_ros.ros import conversions as cv
    from mooring_ros.bag import read_messages, topics_of
    from mooring_ros.ros.replay import replay_offline
    dat = _coupled_clump(tmp_path)
    bag = _point_bag(tmp_path / "bag", dat)
    rec = tmp_path / "rec"
    rep, code, got = live_replay(rclpy_node, ros_env, tmp_path, bag,
                                 {"config": str(dat), "record_path": str(rec)},
                                 "mooring/wrench", 11)
    assert code == 0
    assert rep.returncode == 0, rep.stderr
    assert "published 22 messages from /platform/odom, /point4/odom with /clock" in rep.stderr
    assert [round(cv.stamp_to_sec(w.header.stamp), 9) for w in got] == \
        [round(0.02 * k, 9) for k in range(11)]
    assert topics_of(rec)["/point4/odom"] == "nav_msgs/msg/Odometry"
    assert len(list(read_messages(rec, ["/point4/odom"]))) == 11
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    assert replay_offline(rec, None, None, None, str(a), quiet=True, wrench_axes="world") == 0
    assert replay_offline(bag, None, None, None, str(b), quiet=True, wrench_axes="world") == 0
    np.testing.assert_allclose(read_csv(a)[1][:, 1:], read_csv(b)[1][:, 1:], rtol=1e-9,
                               atol=1e-6)


# ---------------------------------------------------------------------------- against MoorDyn
@pytest.mark.slow
def test_coupled_point_driven_by_a_csv_matches_moordyn_and_the_node(tmp_path):
    """The top chain of the clump line ends on coupled point 4, driven from a CSV (every
    0.05 s) by x = 3 m sin(2 pi t / 20 s) and z = 1 m sin(2 pi t / 12 s) about its configured
    position, from rest over a 20 s ramp (3 s^2 - 2 s^3): the peak FAIRTEN and ANCHTEN of all
    three lines over 20-40 s within 2 % of MoorDyn on the same file with the same point driven
    by the same samples (positions, and the central-difference velocities simulate takes).
    Both sides RK4 at the file's dtM = 5e-4 s, MoorDyn's initial-condition solve started from
    our static free points and run to threshIC 1e-6 (moordyn_ref); converged: halving the step
    (2.5e-4 s on both sides) moved our peaks by 1.1e-9 and MoorDyn's by 7.6e-6 (relative,
    measured on this motion); the peaks agree to 0.66 % (FAIRTEN of the top chain, at the
    coupled point; the other five within 0.13 %). Then the node's data path
    (Pipeline, platform/odom at rest and point4/odom) answers every input with the simulate
    rows to 1e-9."""
    dat = _coupled_clump(tmp_path)
    cfg = config.load(dat)
    times = np.round(np.arange(801) * 0.05, 10)
    s = np.minimum(times / 20.0, 1.0)
    ramp = 3 * s ** 2 - 2 * s ** 3
    xyz = AT + np.column_stack([3.0 * ramp * np.sin(2 * np.pi * times / 20.0), 0.0 * times,
                                1.0 * ramp * np.sin(2 * np.pi * times / 12.0)])
    series = tmp_path / "point4.csv"
    _write_points(series, times, xyz)
    out, ch = tmp_path / "sim.csv", tmp_path / "ch.csv"
    assert cli.main(["simulate", str(dat), "--motion", f"point4={series}", "--output", str(out),
                     "--channels", str(ch), "--quiet"]) == 0
    _, sim = read_csv(out)
    hc, chans = read_csv(ch)
    assert hc[1:] == [f"FAIRTEN{n}" for n in (1, 2, 3)] + [f"ANCHTEN{n}" for n in (1, 2, 3)]
    vel = _central(times, xyz)

    system = MooringSystem(cfg)
    first = system.step(0.0, Pose(), coupled=(xyz[:1], vel[:1]))
    pts = {n: first.point_positions[i] for i, n in enumerate(system.topology.free_points)}
    md_file = tmp_path / "md_clump.dat"
    moordyn_ref.with_points(dat, md_file, pts)
    index = {round(float(tk), 6): k for k, tk in enumerate(times)}

    def coupled(t):
        k = index[round(t, 6)]
        return xyz[k:k + 1], vel[k:k + 1]
    fa, an = run_moordyn_file(md_file, coupled, times, 3, net=True)
    late = times >= 20.0
    for ours, md in ((chans[:, 1:4], fa), (chans[:, 4:7], an)):
        assert np.all(np.isfinite(ours))
        peak, md_peak = ours[late].max(axis=0), md[late].max(axis=0)
        np.testing.assert_allclose(peak, md_peak, rtol=0.02)
    swing = fa[late].max(axis=0) - fa[late].min(axis=0)
    assert swing[2] > 0.05 * fa[late, 2].max()          # the point's motion loads the top chain

    pipe, answers, warnings = _pipe(dat)
    for k, tk in enumerate(times):
        msgs = [(_still_odom(tk), {}), (_point_odom(xyz[k], vel[k], tk), {"body": "point4"})]
        for msg, kw in (msgs if k % 2 else msgs[::-1]):
            pipe.on_odom(msg, **kw)
    assert len(answers) == len(times) and not any(pipe.counters.counts.values()), warnings
    node = np.array([np.concatenate([[o.t], np.ravel(np.column_stack(
        [o.fairlead_tension, o.anchor_tension]))]) for o in answers])
    np.testing.assert_allclose(node[:, 0], sim[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(node[:, 1:], sim[:, 1:7], rtol=1e-9)
