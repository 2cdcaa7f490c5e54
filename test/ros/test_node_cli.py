"""The console scripts' --help (usage, every parameter with its default, topics)."""
import shutil
import subprocess

import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from support.ros_graph import HUNG  # noqa: E402
from mooring_ros.ros import params  # noqa: E402
from mooring_ros.ros.node import PARAMS as NODE  # noqa: E402
from mooring_ros.ros.motion_publisher import PARAMS as MOTION  # noqa: E402
from mooring_ros.ros.recorder import PARAMS as RECORDER  # noqa: E402


@pytest.mark.parametrize("script,table,topics", [
    ("mooring_node", NODE, ["platform/odom", "platform/pose", "mooring/wrench",
                            "mooring/tensions", "/diagnostics", "~/reset"]),
    ("platform_motion", MOTION, ["platform/odom", "/clock"]),
    ("mooring_recorder", RECORDER, ["<topics>"]),
    ("mooring_demo", None, ["--config", "--duration", "--record", "mooring/wrench"]),
])
def test_every_console_script_has_a_real_help(ros_env, script, table, topics):
    exe = shutil.which(script, path=ros_env["PATH"])
    assert exe, f"{script} is not installed (pip install -e .)"
    p = subprocess.run([exe, "--help"], env=ros_env, capture_output=True, text=True, timeout=HUNG)
    assert p.returncode == 0, p.stderr
    out = p.stdout
    assert out.startswith("usage: " + script)
    assert "required" not in p.stderr and "Traceback" not in p.stderr
    for name, (default, _) in (table or {}).items():
        assert f"  {name} [{params.format_value(default)}]" in out, name
    for t in topics:
        assert t in out, t
    if script == "mooring_demo":
        assert "(default: oc4_semisubmersible)" in out and "(default: 200.0)" in out


def test_parameter_types_integers_for_floats_and_errors_naming_the_parameter():
    assert params.coerce("rate", 50, 20.0) == 50.0
    assert isinstance(params.coerce("rate", 50, 20.0), float)
    assert params.coerce("initial_pose", [0, 1, 0, 0, 0, 0], [0.0] * 6) == [0, 1.0, 0, 0, 0, 0]
    for value, default, message in [
            ("abc", 20.0, "parameter p: expected a number, got 'abc'"),
            (1.5, 1, "parameter p: expected an integer, got 1.5"),
            (True, 1.0, "parameter p: expected a number, got True"),
            (float("inf"), 20.0, "parameter p: must be finite, got inf"),
            (float("nan"), 0.0, "parameter p: must be finite, got nan"),
            (3, "", "parameter p: must be a string, got 3"),
            ("yes", False, "parameter p: must be true or false, got 'yes'"),
            (["a", 2], ["x"], "parameter p[1]: must be a string, got 2")]:
        with pytest.raises(params.ParameterError, match=message.replace("[", r"\[")
                           .replace("]", r"\]")):
            params.coerce("p", value, default)
