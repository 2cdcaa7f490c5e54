"""Several bodies, each with its own motion input (issue 8): ``simulate --motion BODY=FILE`` /
``--harmonic BODY:DOF``, the node's per-body input topics, and the shipped shared line with its
two platforms moving differently against MoorDyn (PyPI ``moordyn``)."""
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from support import moordyn_ref
from mooring_ros import cli
from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.system import MooringSystem
from mooring_ros.io.motion import Harmonic, HarmonicMotion
from mooring_ros.io.results import read_csv

ROOT = Path(__file__).resolve().parents[2]
SHARED = ROOT / "config" / "shared_line.yaml"
SHARED_DAT = ROOT / "config" / "moordyn" / "shared_line.dat"


def _still_csv(path, pose, t_end=0.2, dt=0.05):
    rows = ["time,x,y,z,roll,pitch,yaw"]
    for k in range(int(round(t_end / dt)) + 1):
        rows.append(",".join(repr(v) for v in [k * dt, *pose]))
    path.write_text("\n".join(rows) + "\n")


def test_simulate_moves_each_body_by_its_own_motion(tmp_path):
    """``--motion body2=FILE`` holding body 2 5 m further out and 2 m aside from t = 0 gives,
    row by row, the run of a config whose body 2 starts there (static equilibrium then rest);
    its lines (3, 4 and the shared line 5) differ from the unmoved system's, body 1's own
    lines (1, 2) barely: the motion reached body 2 and only body 2."""
    cfg = config.load(SHARED)
    moved = (1005.0, 2.0, 0.0, 0.0, 0.0, 0.0)
    still = tmp_path / "body2.csv"
    _still_csv(still, moved)
    a, b, c = (tmp_path / f"{n}.csv" for n in "abc")
    assert cli.main(["simulate", str(SHARED), "--motion", f"body2={still}", "--output", str(a),
                     "--quiet"]) == 0
    shifted = replace(cfg, bodies=(cfg.bodies[0], replace(cfg.bodies[1], initial_pose=moved)))
    system = MooringSystem(shifted)
    _, da = read_csv(a)
    assert len(da) == 5
    for row in da:
        out = system.step(row[0], Pose())
        np.testing.assert_allclose(row[1:11:2], out.fairlead_tension, rtol=1e-9)
        np.testing.assert_allclose(row[2:11:2], out.anchor_tension, rtol=1e-9)
    assert cli.main(["simulate", str(SHARED), "--duration", "0.2", "--output-dt", "0.05",
                     "--output", str(b), "--quiet"]) == 0
    _, db = read_csv(b)
    change = np.abs(da[-1, 1:11:2] / db[-1, 1:11:2] - 1.0)
    assert np.all(change[2:] > 1e-3) and np.all(change[:2] < 0.2 * change[2:].min())
    # the plain --harmonic is the first body's, BODY:DOF another's; together they add up
    assert cli.main(["simulate", str(SHARED), "--duration", "0.2", "--output-dt", "0.05",
                     "--harmonic", "body2:surge", "0.5", "4", "--harmonic", "sway", "0.3", "5",
                     "--output", str(c), "--quiet"]) == 0
    _, dc = read_csv(c)
    ref = MooringSystem(cfg)
    m1 = HarmonicMotion([Harmonic("sway", 0.3, 5.0)], cfg.bodies[0].initial_pose)
    m2 = HarmonicMotion([Harmonic("surge", 0.5, 4.0)], cfg.bodies[1].initial_pose)
    for row in dc:
        out = ref.step(row[0], *m1(row[0]), bodies={"body2": m2(row[0])})
        np.testing.assert_allclose(row[1:11:2], out.fairlead_tension, rtol=1e-9)


@pytest.mark.parametrize("flags, message", [
    (["--harmonic", "body3:surge", "1", "10"],
     "--harmonic: unknown body 'body3' in 'body3:surge' (the config's bodies: body1, body2)"),
    (["--motion", "body3=m.csv"],
     "--motion: unknown body 'body3' in 'body3=m.csv' (the config's bodies: body1, body2)"),
    (["--motion", "body2=m.csv", "--harmonic", "body2:sway", "1", "10"],
     "--motion and --harmonic: give one or the other for body 'body2'"),
    (["--motion", "body2=m.csv", "--motion", "body2=n.csv"],
     "--motion: body 'body2' is given twice ('m.csv' and 'n.csv')"),
    (["--harmonic", "body2:swing", "1", "10"], "--harmonic DOF: must be one of surge"),
])
def test_simulate_bad_body_flags_exit_2_naming_flag_and_value(flags, message, tmp_path,
                                                              capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _still_csv(tmp_path / "m.csv", (1000.0, 0, 0, 0, 0, 0))
    _still_csv(tmp_path / "n.csv", (1000.0, 0, 0, 0, 0, 0))
    rc = cli.main(["simulate", str(SHARED), "--duration", "0.1", "--output", "o.csv",
                   "--quiet"] + flags)
    err = capsys.readouterr().err
    assert rc == 2 and message in err and "Traceback" not in err


def test_simulate_single_body_config_names_its_body(tmp_path, capsys):
    rc = cli.main(["simulate", "ecn_conf1", "--duration", "0.1", "--harmonic", "body2:surge",
                   "0.1", "1", "--output", str(tmp_path / "o.csv"), "--quiet"])
    assert rc == 2
    assert "--harmonic: unknown body 'body2' in 'body2:surge' (the config's bodies: " \
           "platform)" in capsys.readouterr().err


# ---------------------------------------------------------------------------- node data path
def _pipe(**params):
    pytest.importorskip("rclpy")
    from mooring_ros.ros.pipeline import Pipeline
    answers, warnings = [], []
    pipe = Pipeline({"config": str(SHARED), **params}, warnings.append, lambda t, m: None)
    pipe.on_answer = lambda out, pose, stamp: answers.append(out)
    pipe.now = lambda: 1.8e9      # mooring_node's clock (wall time): a stamp jump is a restart
    return pipe, answers, warnings


def _odom(motion, t, child):
    from mooring_ros.ros import conversions as cv
    from mooring_ros.ros.motion_publisher import odometry
    return odometry(motion, t, cv.sec_to_stamp(t), "world", child)


def _diag(pipe, t=1.0):
    from mooring_ros.ros import conversions as cv
    st = pipe.diagnostics(cv.sec_to_stamp(t)).status[0]
    return st, {v.key: v.value for v in st.values}


def test_node_takes_a_pose_per_body_and_waits_for_each():
    """The first body's input is not answered until body 2 has an input at its stamp (no
    guessed pose): /diagnostics names the body and its topic meanwhile. Body 2's input at the
    same stamp answers it; at a first-body stamp between two inputs of body 2, body 2's pose is
    interpolated between them (linearly in position); a first-body input before body 2's first input is counted, not
    answered; body 2 in the wrong frame is refused like the first body's."""
    from diagnostic_msgs.msg import DiagnosticStatus
    pipe, answers, _ = _pipe()
    assert [t for t, _, _ in pipe.inputs()] == ["platform/odom", "body2/odom"]
    cfg = pipe.cfg
    m1 = HarmonicMotion([Harmonic("surge", 1.0, 10.0)], cfg.bodies[0].initial_pose)
    m2 = HarmonicMotion([Harmonic("sway", 2.0, 8.0)], cfg.bodies[1].initial_pose)
    pipe.on_odom(_odom(m2, 0.0, "body2"), body="body2")       # body 2 first: nothing to answer
    assert answers == []
    pipe.on_odom(_odom(m1, 0.1, "platform"))                   # waits for body 2 at 0.1
    pipe.on_odom(_odom(m1, 0.2, "platform"))
    assert answers == [] and len(pipe.pending) == 2
    st, values = _diag(pipe)
    assert st.level == DiagnosticStatus.WARN and "body 'body2' (body2/odom)" in st.message
    assert values["waiting_for_bodies"] == "body2" and values["waiting_inputs"] == "2"
    pipe.on_odom(_odom(m2, 0.1, "platform"), body="body2")    # wrong child frame: refused
    assert pipe.counters.counts["wrong_frame"] == 1 and answers == []
    pipe.on_odom(_odom(m2, 0.3, "body2"), body="body2")       # answers 0.1 and 0.2
    assert [round(o.t, 9) for o in answers] == [0.1, 0.2]
    p2 = pipe.system.body_state("body2")[0].position               # body 2 at 0.2, interpolated
    y0, y1 = m2(0.0)[0].position[1], m2(0.3)[0].position[1]    # between its inputs 0 and 0.3
    assert p2[1] == pytest.approx(y0 + (y1 - y0) * 2.0 / 3.0, rel=1e-12)
    assert p2[1] != pytest.approx(m2(0.2)[0].position[1], rel=1e-6)   # not its true pose
    st, values = _diag(pipe)
    assert values["waiting_for_bodies"] == "" and values["body.body2.inputs"] == "2"
    # same stamps, in either order: exact
    pipe.on_odom(_odom(m1, 0.35, "platform"))
    pipe.on_odom(_odom(m2, 0.35, "body2"), body="body2")
    assert round(answers[-1].t, 9) == 0.35
    np.testing.assert_allclose(pipe.system.body_state("body2")[0].position, m2(0.35)[0].position,
                               rtol=1e-12)


def test_first_body_input_before_the_other_bodys_first_is_counted_not_answered():
    pipe, answers, warnings = _pipe()
    cfg = pipe.cfg
    m1 = HarmonicMotion([], cfg.bodies[0].initial_pose)
    m2 = HarmonicMotion([], cfg.bodies[1].initial_pose)
    pipe.on_odom(_odom(m1, 0.0, "platform"))
    pipe.on_odom(_odom(m1, 0.1, "platform"))
    pipe.on_odom(_odom(m2, 0.05, "body2"), body="body2")
    assert pipe.counters.counts["missing_body_input"] == 1 and answers == []
    assert any("no input of body 'body2' at the first body's input at t=0.000000" in w
               for w in warnings)
    pipe.on_odom(_odom(m2, 0.1, "body2"), body="body2")
    assert [round(o.t, 9) for o in answers] == [0.1]


def test_timer_tick_uses_each_bodys_latest_input():
    from mooring_ros.ros import conversions as cv
    pipe, answers, _ = _pipe(tick="timer")
    cfg = pipe.cfg
    m1 = HarmonicMotion([], cfg.bodies[0].initial_pose)
    pose2 = (1003.0, 0, 0, 0, 0, 0)
    m2 = HarmonicMotion([], pose2)
    pipe.on_odom(_odom(m1, 0.0, "platform"))
    pipe.on_timer(cv.sec_to_stamp(0.05))
    assert answers == []                              # body 2 has no input: not guessed
    pipe.on_odom(_odom(m2, 0.0, "body2"), body="body2")
    pipe.on_timer(cv.sec_to_stamp(0.1))
    assert len(answers) == 1
    np.testing.assert_allclose(pipe.system.body_state("body2")[0].position, pose2[:3])


def _shared_dat_with_all_channels(path):
    """The shipped file with OUTPUTS asking for FAIRTEN and ANCHTEN of every line."""
    lines = SHARED_DAT.read_text().splitlines()
    i = next(k for k, ln in enumerate(lines) if "OUTPUTS" in ln)
    j = next(k for k in range(i + 1, len(lines)) if "---" in lines[k])
    chans = [f"FairTen{n}" for n in range(1, 6)] + [f"AnchTen{n}" for n in range(1, 6)]
    path.write_text("\n".join(lines[:i + 1] + chans + lines[j:]) + "\n")


@pytest.mark.slow
def test_shared_line_two_bodies_moving_differently_match_moordyn_and_the_node(tmp_path):
    """The shipped shared line (two platforms, config/moordyn/shared_line.dat) with platform 1
    surging 3 m (20 s period) and platform 2 swaying 2 m (16 s) and heaving 1 m (12 s), both
    from rest over a 20 s ramp (``simulate --harmonic surge 3 20 --harmonic body2:sway 2 16
    --harmonic body2:heave 1 12 --ramp 20``): the peak FAIRTEN and ANCHTEN of every line over
    20-40 s within 2 % of MoorDyn on the same file driven by the same motion of its two coupled
    bodies. Both sides RK4 at the file's dtM = 5e-4 s (solver.dt / MoorDyn's dtM), from a
    ramped start; converged: halving the step (2.5e-4 s on both sides) moved our peaks by
    1e-8 and MoorDyn's by 4e-7 (relative, measured on this motion); the peaks agree to 0.3 %
    (the largest difference, 0.27 %, on the shared line's FAIRTEN). Then the
    node's data path (Pipeline, Odometry on platform/odom and body2/odom, the two bodies'
    inputs arriving in either order) answers every input with the simulate rows to 1e-9."""
    dat = tmp_path / "shared_line.dat"
    _shared_dat_with_all_channels(dat)
    out, ch = tmp_path / "sim.csv", tmp_path / "ch.csv"
    assert cli.main(["simulate", str(dat), "--duration", "40", "--output-dt", "0.05",
                     "--harmonic", "surge", "3", "20", "--harmonic", "body2:sway", "2", "16",
                     "--harmonic", "body2:heave", "1", "12", "--ramp", "20",
                     "--output", str(out), "--channels", str(ch), "--quiet"]) == 0
    _, sim = read_csv(out)
    hc, chans = read_csv(ch)
    assert hc[1:] == [f"FAIRTEN{n}" for n in range(1, 6)] + [f"ANCHTEN{n}" for n in range(1, 6)]
    times = chans[:, 0]
    cfg = config.load(dat)
    m1 = HarmonicMotion([Harmonic("surge", 3.0, 20.0)], cfg.bodies[0].initial_pose, ramp=20.0)
    m2 = HarmonicMotion([Harmonic("sway", 2.0, 16.0), Harmonic("heave", 1.0, 12.0)],
                        cfg.bodies[1].initial_pose, ramp=20.0)

    def motion(t):
        return {"body1": m1(t), "body2": m2(t)}
    fa, an, _ = moordyn_ref.run(dat, cfg, motion, times, workdir=tmp_path, net=True)
    late = times >= 20.0
    for ours, md in ((chans[:, 1:6], fa), (chans[:, 6:11], an)):
        assert np.all(np.isfinite(ours))
        peak, md_peak = ours[late].max(axis=0), md[late].max(axis=0)
        np.testing.assert_allclose(peak, md_peak, rtol=0.02)
        swing = md[late].max(axis=0) - md[late].min(axis=0)
        assert np.all(swing > 0.01 * md_peak)        # every line is loaded by the motion
    # the two bodies move differently: body 2's lines see its sway, body 1's its surge
    f = chans[late, 1:6]
    assert abs(np.corrcoef(f[:, 0], f[:, 2])[0, 1]) < 0.9

    pipe, answers, warnings = _pipe(config=str(dat))
    for k, t in enumerate(times):
        a = (_odom(m1, t, "platform"), {})
        b = (_odom(m2, t, "body2"), {"body": "body2"})
        for msg, kw in ((a, b) if k % 2 else (b, a)):
            pipe.on_odom(msg, **kw)
    assert len(answers) == len(times) and not any(pipe.counters.counts.values()), warnings
    node = np.array([np.concatenate([[o.t], np.ravel(np.column_stack(
        [o.fairlead_tension, o.anchor_tension]))]) for o in answers])
    np.testing.assert_allclose(node[:, 0], sim[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(node[:, 1:], sim[:, 1:11], rtol=1e-9)
    assert math.isfinite(float(np.max(node)))


def _two_body_bag(bag, n=11):
    """/platform/odom and /body2/odom of the shared line at the same stamps, 50 Hz from 0."""
    from builtin_interfaces.msg import Time
    from mooring_ros.bag import BagWriter
    from mooring_ros.ros.motion_publisher import odometry
    cfg = config.load(SHARED)
    m1 = HarmonicMotion([Harmonic("surge", 0.4, 5.0)], cfg.bodies[0].initial_pose)
    m2 = HarmonicMotion([Harmonic("sway", 0.6, 4.0)], cfg.bodies[1].initial_pose)
    w = BagWriter(bag)
    w.add_config(SHARED.read_bytes())
    for k in range(n):
        ns = k * 20_000_000
        stamp = Time(sec=0, nanosec=ns)
        w.write("/body2/odom", odometry(m2, k * 0.02, stamp, "world", "body2"), ns)
        w.write("/platform/odom", odometry(m1, k * 0.02, stamp, "world", "platform"), ns)
    w.close()
    return bag


def test_replay_takes_every_bodys_recorded_input(tmp_path):
    """A bag with /platform/odom and /body2/odom (as mooring_node records them) replays to the
    rows of ``simulate`` with the same motion of each body: the other body's topic is found
    by its name and not taken for the first body's."""
    pytest.importorskip("rclpy")
    from mooring_ros.ros.replay import replay_offline
    bag = _two_body_bag(tmp_path / "bag")
    got, sim = tmp_path / "replay.csv", tmp_path / "sim.csv"
    assert replay_offline(bag, None, None, None, str(got), quiet=True,
                          wrench_axes="world") == 0
    assert cli.main(["simulate", str(SHARED), "--duration", "0.2", "--output-dt", "0.02",
                     "--harmonic", "surge", "0.4", "5", "--harmonic", "body2:sway", "0.6", "4",
                     "--output", str(sim), "--quiet"]) == 0
    (hr, dr), (hs, ds) = read_csv(got), read_csv(sim)
    assert hr == hs and dr.shape == ds.shape
    np.testing.assert_allclose(dr[:, 1:], ds[:, 1:], rtol=1e-9, atol=1e-6)


def test_node_process_takes_each_body_on_its_own_topic(rclpy_node, ros_env, tmp_path):
    """mooring_node in its own process on the shared line: the first body on platform/odom,
    body 2 on body2/odom. Before body 2 has an input nothing is answered and /diagnostics
    names it; then every pair of inputs is answered on mooring/wrench/body2 with the input's
    stamp and the wrench of the same data path run in this process (to 1e-9)."""
    pytest.importorskip("rclpy")
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from support.ros_graph import (HUNG, spin_until, start, stop, wait_outputs_matched,
                                   wait_report)
    node = rclpy_node
    proc = start("mooring_ros.ros.node", {"config": str(SHARED)}, ros_env, tmp_path / "n.log")
    got, diags = [], []
    subs = [node.create_subscription(WrenchStamped, "mooring/wrench/body2", got.append, 100),
            node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)]
    pubs = {b: node.create_publisher(Odometry, f"{b}/odom", 100) for b in ("platform", "body2")}
    try:
        def ready():
            return (all(p.get_subscription_count() > 0 for p in pubs.values())
                    and subs[0].get_publisher_count() > 0)
        assert spin_until(node, ready, HUNG), (tmp_path / "n.log").read_text()
        wait_outputs_matched(node, ["mooring/wrench/body2"], tmp_path / "n.log")
        cfg = config.load(SHARED)
        m1 = HarmonicMotion([Harmonic("surge", 0.5, 5.0)], cfg.bodies[0].initial_pose)
        m2 = HarmonicMotion([Harmonic("heave", 0.4, 4.0)], cfg.bodies[1].initial_pose)
        pubs["platform"].publish(_odom(m1, 0.0, "platform"))
        # the first report after the node took it: one first-body input waits for body 2
        st, _ = wait_report(node, diags, "mooring_ros: solver",
                            lambda v: v.get("waiting_inputs") == "1")
        assert st.level == DiagnosticStatus.WARN and "body 'body2' (body2/odom)" in st.message
        assert got == []
        pipe, answers, _ = _pipe()
        pipe.on_odom(_odom(m1, 0.0, "platform"))
        for k in range(8):
            t = 0.05 * k
            if k:
                pubs["platform"].publish(_odom(m1, t, "platform"))
                pipe.on_odom(_odom(m1, t, "platform"))
            pubs["body2"].publish(_odom(m2, t, "body2"))
            pipe.on_odom(_odom(m2, t, "body2"), body="body2")
            assert spin_until(node, lambda: len(got) > k, 120.0), (tmp_path / "n.log").read_text()
            w = got[-1]
            assert (w.header.stamp.sec, w.header.stamp.nanosec) == \
                (_odom(m1, t, "platform").header.stamp.sec,
                 _odom(m1, t, "platform").header.stamp.nanosec)
            assert w.header.frame_id == "body2"
            R = pipe.system.body_state("body2")[0].rotation()
            f = R.T @ answers[-1].body_force[1]
            assert [w.wrench.force.x, w.wrench.force.y, w.wrench.force.z] == pytest.approx(
                f, rel=1e-9, abs=1e-9 * np.linalg.norm(f))
        assert len(answers) == 8
    finally:
        for s in subs:
            node.destroy_subscription(s)
        for p in pubs.values():
            node.destroy_publisher(p)
        assert stop(proc) == 0


def test_network_checks_the_first_bodys_own_points(tmp_path):
    """A network line whose end B is its anchor (end A on the platform): the node's speed and
    water-column checks take the platform's own points, so a slow yaw (0.1 rad, 10 s: 0.063
    rad/s at the start, 2.6 m/s at the fairlead) is accepted (taken as a point of the platform,
    the anchor 838 m away would move at 53 m/s), and a fairlead lifted out of the water is
    refused, naming the point."""
    import yaml
    data = {"name": "reversed", "environment": {"depth": 200.0},
            "seabed": {"stiffness_per_area": 3e6, "damping_per_area": 3e5},
            "line_types": {"chain": {"mass_per_length": 113.35, "EA": 7.536e8,
                                     "diameter": 0.0766}},
            "bodies": [{"name": "platform"}],
            "points": [{"name": "fair", "type": "body", "body": "platform",
                        "position": [-40.868, 0.0, -14.0]},
                       {"name": "anchor", "type": "fixed", "position": [-837.6, 0.0, -200.0]}],
            "lines": [{"name": "l", "type": "chain", "length": 835.5, "segments": 20,
                       "end_a": "fair", "end_b": "anchor"}]}
    path = tmp_path / "reversed.yaml"
    path.write_text(yaml.safe_dump(data))
    pipe, answers, warnings = _pipe(config=str(path))
    yaw = HarmonicMotion([Harmonic("yaw", 0.1, 10.0)])
    for k in range(6):
        pipe.on_odom(_odom(yaw, 0.05 * k, "platform"))
    assert len(answers) == 6 and not any(pipe.counters.counts.values()), warnings
    lifted = HarmonicMotion([], (0.0, 0.0, 50.0, 0.0, 0.0, 0.0))
    pipe.on_odom(_odom(lifted, 3.0, "platform"))
    assert pipe.counters.counts["above_water"] == 1
    assert any("body 'platform' point 'fair' at z = 36" in w for w in warnings)


def test_live_replay_publishes_every_bodys_input(rclpy_node, ros_env, tmp_path):
    """``replay --publish`` of a two-body bag publishes both bodies' topics (the first body's
    /platform/odom as the motion topic, although /body2/odom sorts before it) and a
    mooring_node on the shared line answers every stamp on mooring/wrench/body2."""
    from support.ros_graph import live_replay
    from mooring_ros.ros import conversions as cv
    bag = _two_body_bag(tmp_path / "bag")
    rep, _, got = live_replay(rclpy_node, ros_env, tmp_path, bag, {"config": str(SHARED)},
                              "mooring/wrench/body2", 11)
    assert rep.returncode == 0, rep.stderr
    assert "published 22 messages from /platform/odom, /body2/odom with /clock" in rep.stderr
    assert [round(cv.stamp_to_sec(w.header.stamp), 9) for w in got] == \
        [round(0.02 * k, 9) for k in range(11)]


# ---------------------------------------------------------------------------- tearing check
def _span(cfg, line, poses):
    """Distance between the two ends of ``line`` with the bodies at ``poses`` (name -> x y z
    roll pitch yaw), from the config's coordinates (yaw-free poses: a translation)."""
    ln = next(x for x in cfg.lines if x.name == line)
    ends = []
    for name in (ln.end_a, ln.end_b):
        pt = cfg.point(name)
        offset = np.asarray(poses[pt.body][:3]) if pt.kind == "body" else 0.0
        ends.append(np.asarray(pt.position) + offset)
    return float(np.linalg.norm(ends[1] - ends[0])), ln.length


@pytest.mark.parametrize("surge, line", [(140.0, "line5"), (-120.0, "line3")])
def test_simulate_refuses_motion_that_tears_a_network_line(surge, line, tmp_path, capsys):
    """The shipped shared line with body 2 moved ``surge`` m along x from its initial pose:
    +140 m pulls the shared line 5 (body 1 to body 2) beyond its 1000 m stretched by 5 %, -120 m
    the anchor line 3 of body 2 beyond 835.5 m x 1.05. ``simulate`` stops with exit 2 at t = 0,
    naming the line and its span (from the coordinates of the config); the tearing check used
    to skip every network line."""
    cfg = config.load(SHARED)
    moved = (1000.0 + surge, 0.0, 0.0, 0.0, 0.0, 0.0)
    d, length = _span(cfg, line, {"body1": (0.0,) * 6, "body2": moved})
    assert d > 1.05 * length > _span(cfg, line, {"body1": (0.0,) * 6,
                                                 "body2": cfg.bodies[1].initial_pose})[0]
    still = tmp_path / "body2.csv"
    _still_csv(still, moved)
    rc = cli.main(["simulate", str(SHARED), "--motion", f"body2={still}", "--output",
                   str(tmp_path / "o.csv"), "--quiet"])
    err = capsys.readouterr().err
    assert rc == 2 and "Traceback" not in err
    assert (f"simulate: at t = 0 s the motion tears a line: line {line!r}: its ends "
            f"(points") in err
    assert f"{d:.4g} m apart, beyond its length {length:.4g} m stretched by 0.05" in err


def test_node_rejects_and_counts_inputs_that_tear_a_network_line():
    """The node's data path on the shipped shared line: body 2's input 120 m inside its
    anchors tears line 3 (body 2 to its anchor): refused on arrival; body 2 140 m out tears the
    shared line 5 (body 1 to body 2), which only the two bodies' inputs at one stamp tell:
    the step to that stamp is refused, not answered. Both are counted as tearing_pose (on
    /diagnostics) and the node goes on answering plausible inputs."""
    pipe, answers, warnings = _pipe()
    cfg = pipe.cfg
    m1 = HarmonicMotion([], cfg.bodies[0].initial_pose)
    inside = HarmonicMotion([], (880.0, 0, 0, 0, 0, 0))
    out = HarmonicMotion([], (1140.0, 0, 0, 0, 0, 0))
    home = HarmonicMotion([], cfg.bodies[1].initial_pose)
    pipe.on_odom(_odom(inside, 0.0, "body2"), body="body2")       # line 3: refused at once
    assert pipe.counters.counts["tearing_pose"] == 1
    assert any("input tearing_pose: line 'line3': its ends (points 'point5' and 'point6')"
               in w for w in warnings), warnings
    assert pipe.others.last("body2") is None                      # not kept
    pipe.on_odom(_odom(m1, 0.0, "platform"))
    pipe.on_odom(_odom(out, 0.0, "body2"), body="body2")          # accepted alone...
    assert pipe.others.last("body2") is not None
    assert answers == [] and pipe.counters.counts["tearing_pose"] == 2   # ...not the step
    d, _ = _span(cfg, "line5", {"body1": (0.0,) * 6, "body2": (1140.0, 0, 0, 0, 0, 0)})
    assert d > 1050.0
    pipe.on_odom(_odom(m1, 2.0, "platform"))          # back home after a stamp gap (the
    pipe.on_odom(_odom(home, 2.0, "body2"), body="body2")   # move itself is too fast)
    assert [round(o.t, 9) for o in answers] == [2.0]
    assert np.all(np.isfinite(answers[0].fairlead_tension))
    _, values = _diag(pipe)
    assert values["rejected.tearing_pose"] == "2"


def test_tearing_check_skips_lines_with_a_free_end():
    """The OC3 delta: every line has an end on a free point (the delta connections), where the
    solver, not an input, puts it; no line can be refused on its own span, even 500 m off.
    The same offset on a line between a body and a fixed point is refused."""
    from mooring_ros.core import plausibility
    delta = config.load_config("oc3_hywind_delta")
    far = {"platform": Pose.from_euler(500.0, 0.0, 0.0)}
    ends = plausibility.line_ends(delta, far)
    assert np.isnan(ends).any(axis=(1, 2)).all()
    assert plausibility.tearing(delta, None, 0.05, ends) == ""
    shared = config.load(SHARED)
    poses = {"body1": Pose.from_euler(500.0, 0.0, 0.0),
             "body2": Pose.from_euler(1000.0, 0.0, 0.0)}
    reason = plausibility.tearing(shared, None, 0.05, plausibility.line_ends(shared, poses))
    assert reason.startswith("line 'line1': fairlead")
