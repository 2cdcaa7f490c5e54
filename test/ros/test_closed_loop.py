"""floating_platform + mooring_node in lockstep on sim time equal the offline coupled run."""
import subprocess
import sys

import numpy as np
import pytest

from support import load
from support.ros_graph import HUNG, start, stop

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")

from mooring_ros.core import coupling, platform_config  # noqa: E402
from mooring_ros.io.coupled import ExternalForce  # noqa: E402
from mooring_ros.io.results import read_csv  # noqa: E402

OFFSET = [4.0, 0.0, 1.0, 0.0, 0.03, 0.0]


def offline(duration, offset, external=None, mode="dynamic"):
    model = platform_config.load(platform_config.platform_path("oc4_semisubmersible"))
    run = coupling.CoupledRun(model, load("oc4_semisubmersible").with_solver(mode=mode),
                              offset=np.array(offset), external=external)
    rows = []
    run.run(duration, lambda out, q, v: rows.append([out.t, *q, *out.force, *out.moment]))
    return np.array(rows)


def ros_loop(env, tmp_path, duration, offset, rtf=0.0, csv=None, mode="dynamic"):
    log = tmp_path / "loop.csv"
    moor = start("mooring_ros.ros.node", {"config": "oc4_semisubmersible", "use_sim_time": True,
                                          "mode": mode, "markers_every": 100},
                 env, tmp_path / "mooring.log")
    params = {"platform": "oc4_semisubmersible", "config": "oc4_semisubmersible",
              "initial_offset": "[" + ", ".join(repr(float(v)) for v in offset) + "]",
              "duration": float(duration), "real_time_factor": float(rtf),
              "log_csv": str(log)}
    if csv:
        params["external_force_csv"] = str(csv)
    plat = start("mooring_ros.ros.floating_platform", params, env, tmp_path / "platform.log")
    try:
        rc = plat.wait(600)
    finally:
        stop(plat)
        stop(moor)
    text = (tmp_path / "platform.log").read_text()
    assert rc == 0, text + (tmp_path / "mooring.log").read_text()
    assert "Traceback" not in text
    header, data = read_csv(log)
    assert header[:7] == ["time", "platform.x", "platform.y", "platform.z", "platform.roll",
                          "platform.pitch", "platform.yaw"]
    return data


def assert_equal_runs(live, ref):
    """Equal to 1e-9 of each quantity's magnitude: translations, rotations, forces, moments
    (the symmetric DOFs, sway, roll and yaw, are round-off around zero on both sides)."""
    assert live.shape == ref.shape
    assert np.all(np.abs(live[:, 0] - ref[:, 0]) < 1e-9)
    for cols in ((1, 2, 3), (4, 5, 6), (7, 8, 9), (10, 11, 12)):
        c = list(cols)
        scale = np.max(np.abs(ref[:, c]))
        err = np.max(np.abs(live[:, c] - ref[:, c])) / scale
        assert err < 1e-9, (cols, err)


def test_lockstep_loop_with_thrust_step_equals_the_offline_coupled_run(ros_env, tmp_path):
    """20 s of a decay with a thrust step at 5 s (external_force_csv), every step: the
    platform coordinates and the mooring wrench equal the offline run to 1e-9."""
    f = tmp_path / "thrust.csv"
    f.write_text("time,force_x,force_y,force_z,moment_x,moment_y,moment_z\n"
                 "0,0,0,0,0,0,0\n5,0,0,0,0,0,0\n5.5,8e5,0,0,0,7.2e7,0\n")
    live = ros_loop(ros_env, tmp_path, 20.0, OFFSET, csv=f)
    ref = offline(20.0, OFFSET, ExternalForce.from_csv(f))
    assert len(ref) == 201
    assert_equal_runs(live, ref)
    assert np.ptp(ref[:, 1]) > 0.5          # the platform did move


def test_paced_loop_is_still_deterministic(ros_env, tmp_path):
    """real_time_factor 4: paced by the wall clock, the same answers as as-fast-as-possible."""
    live = ros_loop(ros_env, tmp_path, 2.0, OFFSET, rtf=4.0, mode="quasi-static")
    assert_equal_runs(live, offline(2.0, OFFSET, mode="quasi-static"))


@pytest.mark.slow
def test_lockstep_loop_equals_the_offline_coupled_run_over_200_s(ros_env, tmp_path):
    live = ros_loop(ros_env, tmp_path, 200.0, OFFSET)
    assert_equal_runs(live, offline(200.0, OFFSET))


def test_help_and_bad_parameters(ros_env, tmp_path):
    p = subprocess.run([sys.executable, "-m", "mooring_ros.ros.floating_platform", "--help"],
                       capture_output=True, text=True, env=ros_env, timeout=HUNG)
    assert p.returncode == 0 and "real_time_factor" in p.stdout and "platform/odom" in p.stdout
    for params, message in (({"config": "oc4_semisubmersible"}, "parameter platform: required"),
                            ({"platform": "oc4_semisubmersible", "config": "oc4_semisubmersible",
                              "initial_offset": "[1.0, 2.0]"},
                             "parameter initial_offset: expected 6 finite numbers"),
                            ({"platform": "nope", "config": "oc4_semisubmersible"},
                             "'nope' is neither a file nor a shipped platform")):
        proc = start("mooring_ros.ros.floating_platform", params, ros_env, tmp_path / "bad.log")
        assert proc.wait(HUNG) == 2
        assert message in (tmp_path / "bad.log").read_text()


def test_bad_wrenches_are_rejected_counted_and_the_external_wrench_applies(ros_env, rclpy_node,
                                                                           tmp_path):
    """The test plays mooring_node: a non-finite wrench and one with a wrong stamp are rejected
    and counted on /diagnostics, the loop goes on; an external wrench in platform axes enters
    the step exactly as in the offline FloatingPlatform."""
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry
    from support.ros_graph import HUNG, spin_until, wait_report
    from mooring_ros.ros import conversions as cv

    node = rclpy_node
    odoms, diags = [], []
    subs = [node.create_subscription(Odometry, "platform/odom", odoms.append, 100),
            node.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)]
    pub = node.create_publisher(WrenchStamped, "mooring/wrench", 100)
    ext = node.create_publisher(WrenchStamped, "platform/external_wrench", 100)
    # wrench_timeout 0: the platform never publishes a state again on its own, so every odometry
    # here answers one of the test's wrenches however slowly a loaded machine runs the test
    plat = start("mooring_ros.ros.floating_platform",
                 {"platform": "oc4_semisubmersible", "config": "oc4_semisubmersible",
                  "duration": 0.3, "wrench_timeout": 0.0, "log_csv": str(tmp_path / "p.csv")},
                 ros_env, tmp_path / "platform.log")

    def wrench(t, fx, frame="world"):
        m = WrenchStamped()
        m.header.stamp, m.header.frame_id = cv.sec_to_stamp(t), frame
        m.wrench.force.x = fx
        return m
    try:
        assert spin_until(node, lambda: len(odoms) >= 1, HUNG), (tmp_path /
                                                                 "platform.log").read_text()
        assert ext.get_subscription_count() > 0
        e = WrenchStamped()
        e.header.frame_id = "platform"
        e.wrench.force.x, e.wrench.torque.y = 1.0e6, 5.0e7
        ext.publish(e)
        bad = wrench(0.0, float("nan"))
        ext_bad = WrenchStamped()
        ext_bad.header.frame_id = "platform"
        ext_bad.wrench.force.y = float("inf")
        # the bad external wrench before the loop starts (rejected: e stays the one applied);
        # published later it could arrive after the platform's last step (duration 0.3 s)
        spin_until(node, lambda: False, 0.2)
        ext.publish(ext_bad)
        spin_until(node, lambda: False, 0.5)
        for m in (bad, wrench(7.0, 1.0)):
            pub.publish(m)
        spin_until(node, lambda: False, 0.5)
        assert len(odoms) == 1                      # still waiting for t = 0
        pub.publish(wrench(0.0, 0.0))
        assert spin_until(node, lambda: len(odoms) >= 2, 120.0)
        for k in (1, 2, 3):      # each wrench only once the platform waits for it (not stale)
            pub.publish(wrench(0.1 * k, 0.0))
            assert spin_until(node, lambda: len(odoms) >= k + 2 or plat.poll() is not None,
                              120.0)
        assert plat.wait(120) == 0
        # its final report (sent before it exits, acknowledged), whenever it arrives
        last, vals = wait_report(node, diags, "floating_platform",
                                 lambda v: v["sim_time"] == "0.300000")
        assert last.message == "done"
        assert vals["rejected.stale_wrench"] == "1"
        assert vals["rejected.non_finite_wrench"] == "1"
        assert vals["rejected.non_finite_external"] == "1"
        assert vals["rejected.wrench_timeout"] == "0"
        assert last.level == last.WARN
        assert len(odoms) == 4                      # t = 0, 0.1, 0.2, 0.3: no state sent twice
    finally:
        stop(plat)
        for s in subs:
            node.destroy_subscription(s)
        node.destroy_publisher(pub)
        node.destroy_publisher(ext)
    # offline: the same external wrench (platform axes at the start pose) on a free platform
    model = platform_config.load(platform_config.platform_path("oc4_semisubmersible"))
    st = coupling.prepare(model, load("oc4_semisubmersible"))
    body = coupling.FloatingPlatform(model, st.q_equilibrium, st.dt)
    R = body.pose_twist()[0].rotation()
    fe = np.concatenate([R @ [1.0e6, 0, 0], R @ [0, 5.0e7, 0]])
    body.advance(fe[:3], fe[3:])
    header, data = read_csv(tmp_path / "p.csv")
    assert data[1, 1:7] == pytest.approx(body.state.q, rel=1e-12, abs=1e-12)


def test_closed_loop_demo_in_a_sea_with_a_gust_equals_the_offline_coupled_run(ros_env, tmp_path):
    """The main demo (mooring_demo, --motion floating by default): floating_platform +
    mooring_node on the OC4 semisubmersible in its JONSWAP sea (Morison waves on the platform,
    the same sea on the lines) with a thrust step at 3 s, 8 s of sim time as fast as possible,
    recorded to a bag. Its platform log equals ``CoupledRun`` on the demo's own config and gust
    files to 1e-9 at every step (the waves took the same path), the summary log has every tick,
    the bag every input and output, and the gust moved the platform."""
    from mcap.reader import make_reader
    from mooring_ros.core.config import load_config
    bag = tmp_path / "bag"
    p = subprocess.run([sys.executable, "-m", "mooring_ros.ros.demo", "--duration", "8",
                        "--real-time-factor", "0", "--gust-time", "3", "--hs", "4", "--tp", "8",
                        "--log", str(tmp_path / "run.csv"), "--record", str(bag)],
                       env=ros_env, capture_output=True, text=True, timeout=3 * HUNG)
    assert p.returncode == 0, p.stdout + p.stderr
    # the closing status line (not the live one, whose motion waits on a 1 Hz report that a
    # run this short may end before): the platform's last logged state and the tensions
    closing = [ln for ln in p.stderr.replace("\r", "\n").splitlines()
               if ln.startswith("mooring_demo: done, t =")]
    assert len(closing) == 1, p.stderr
    assert "surge" in closing[0] and "pitch" in closing[0] and "fairlead line1" in closing[0]
    cfg = load_config(str(tmp_path / "demo_config.yaml"))
    assert cfg.environment.waves.type == "jonswap" and cfg.environment.waves.hs == 4.0
    model = platform_config.load(platform_config.platform_path("oc4_semisubmersible"))
    run = coupling.CoupledRun(model, cfg,
                              external=ExternalForce.from_csv(tmp_path / "demo_gust.csv"))
    rows = []

    def record(out, q, v):
        rows.append([out.t, *q, *out.force, *out.moment])
    run.run(8.0, record)
    ref = np.array(rows)
    header, live = read_csv(tmp_path / "demo_platform.csv")
    assert_equal_runs(live, ref)
    # the waves act on the platform: the same run without them differs
    still = coupling.CoupledRun(model, load("oc4_semisubmersible"),
                                external=ExternalForce.from_csv(tmp_path / "demo_gust.csv"))
    rows = []
    still.run(8.0, record)
    assert np.max(np.abs(np.array(rows)[:, 3] - ref[:, 3])) > 1e-3       # heave, m
    # the gust: 800 kN at 90 m pitches the platform downwind
    assert ref[-1, 5] - ref[30, 5] > 0.01                                  # rad
    # the closing line states the coupled run's last surge and pitch
    import re
    m = re.search(r"surge +(\S+) m, pitch +(\S+) deg", closing[0])
    assert float(m.group(1)) == pytest.approx(ref[-1, 1], abs=0.006)
    assert float(m.group(2)) == pytest.approx(np.degrees(ref[-1, 5]), abs=0.006)
    _, summary = read_csv(tmp_path / "run.csv")
    assert len(summary) == len(ref) and np.all(summary[:, 0] == pytest.approx(ref[:, 0]))
    with open(next(bag.glob("*.mcap")), "rb") as f:
        counts = {}
        stats = make_reader(f).get_summary()
        for cid, n in stats.statistics.channel_message_counts.items():
            counts[stats.channels[cid].topic] = n
        f.seek(0)
        odom = {m.log_time for _, _, m in make_reader(f).iter_messages(topics=["/platform/odom"])}
    # every state once: a state the platform published again (no wrench within its
    # wrench_timeout, a starved machine) is recorded again with the same stamp, not answered
    assert len(odom) == len(ref) and counts["/mooring/wrench"] == len(ref)
