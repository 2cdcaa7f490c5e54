"""The demo's and the motion node's edges (issue 28 item 4): platform_motion exits at the end of
its duration or motion file; the demo's live line keeps the solver's real-time factor when the
recorder's /diagnostics status comes in between, and the closing line the real-time factor of
the run, not that of the node's last report interval, which the run's end cut short."""
import shutil
import subprocess
import time

import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue  # noqa: E402

from mooring_ros.ros import demo  # noqa: E402
from support.ros_graph import HUNG  # noqa: E402


def _status(name, **values):
    return DiagnosticStatus(name=name, values=[KeyValue(key=k, value=str(v))
                                               for k, v in values.items()])


def test_the_recorders_status_does_not_blank_the_real_time_factor():
    state = {"rtf": "", "platform": None}
    demo.take_diagnostics(state, [_status("mooring_ros: solver", real_time_factor="12.5",
                                          sim_time="3.0")])
    assert state["rtf"] == "12.5"
    # mooring_node's recorder status comes in an array of its own (node.py), no RTF in it
    demo.take_diagnostics(state, [_status("mooring_ros: recorder", messages=120)])
    assert state["rtf"] == "12.5"
    demo.take_diagnostics(state, [_status("floating_platform", **{"q.surge": "1.5"})])
    assert state["rtf"] == "12.5" and state["platform"] == {"q.surge": "1.5"}


def test_the_closing_line_keeps_the_real_time_factor_of_the_run():
    def solver(rtf, t):
        return [_status("mooring_ros: solver", real_time_factor=rtf, sim_time=t)]
    state = {"rtf": "", "platform": None, "tensions": None, "names": None}
    for t in ("4.200000", "5.200000"):
        demo.take_diagnostics(state, solver("1.000", t), 6.0)
    # mooring_node's reports over 1 s of wall time each, as a 6-s run at RTF 1 sent them: the
    # run stopped 0.7 s into the next interval (0.700), the one after it stood still (0.000)
    demo.take_diagnostics(state, solver("0.700", "6.000000"), 6.0)
    demo.take_diagnostics(state, solver("0.000", "6.000000"), 6.0)
    assert "RTF 1.000," in demo.status_text(state, 6.0, 6.0)
    # a run shorter than one interval: its only factor is shown, none is made up
    state["rtf"] = ""
    demo.take_diagnostics(state, solver("0.400", "0.400000"), 0.4)
    assert state["rtf"] == "0.400"


def _run_motion(ros_env, tmp_path, *params):
    exe = shutil.which("platform_motion", path=ros_env["PATH"])
    assert exe, "platform_motion is not installed (pip install -e .)"
    args = [exe, "--ros-args", "-p", "wait_for_subscriber:=false", "-p", "rate:=20.0"]
    for p in params:
        args += ["-p", p]
    t0 = time.monotonic()
    p = subprocess.run(args, env=ros_env, capture_output=True, text=True, timeout=HUNG,
                       cwd=tmp_path)
    return p, time.monotonic() - t0


def test_platform_motion_exits_at_the_end_of_its_duration(ros_env, tmp_path):
    p, _ = _run_motion(ros_env, tmp_path, "duration:=0.5")
    assert p.returncode == 0, p.stderr
    assert "motion done: 11 messages to t = 0.5 s; exiting" in p.stderr
    assert "Traceback" not in p.stderr


@pytest.mark.slow
def test_platform_motion_exits_at_the_end_of_its_motion_file(ros_env, tmp_path):
    csv = tmp_path / "m.csv"
    csv.write_text("time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.25,0.01,0,0,0,0,0\n"
                   "0.5,0.02,0,0,0,0,0\n")
    p, _ = _run_motion(ros_env, tmp_path, f"motion_csv:={csv}")
    assert p.returncode == 0, p.stderr
    assert "motion done: 11 messages to t = 0.5 s; exiting" in p.stderr


def test_a_recording_demo_waits_for_the_recorders_clock_subscription(tmp_path):
    """The node that records its bag on sim time subscribes to /clock twice (its time source,
    then its recorder): the prescribed motion waits for both, or the bag may lose the first
    /clock message; without a recording it waits for one, as before."""
    rec = demo.graph(demo.parse(["--motion", "prescribed", "--record", str(tmp_path / "b")]))
    assert rec[1][0] == "platform_motion" and rec[1][1]["clock_subscribers"] == 2
    plain = demo.graph(demo.parse(["--motion", "prescribed"]))
    assert "clock_subscribers" not in plain[1][1]
