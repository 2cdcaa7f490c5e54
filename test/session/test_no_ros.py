"""The session and bag tests pass in a process where ROS cannot be imported.

A fresh interpreter blocks every import of rclpy and of the ROS message packages (a finder at
the front of ``sys.meta_path`` that raises ImportError), then runs pytest on the session and bag
test files: they must pass, run tests (not skip them all) and leave no ROS module imported.
"""
import re
import subprocess
import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
FILES = ["session/test_session.py", "bag/test_bag_layer.py", "session/test_plausibility.py"]
BLOCKED = ("rclpy", "rosidl_runtime_py", "builtin_interfaces", "geometry_msgs", "nav_msgs",
           "sensor_msgs", "std_msgs", "std_srvs", "diagnostic_msgs", "visualization_msgs",
           "rosgraph_msgs", "rcl_interfaces", "tf2_msgs", "mooring_ros.ros")

RUN = """
import importlib.abc, sys
BLOCKED = {blocked!r}

class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if any(name == b or name.startswith(b + ".") for b in BLOCKED):
            raise ImportError(f"{{name}} is blocked: this process runs without ROS")
        return None

sys.meta_path.insert(0, Block())
try:
    import rclpy  # noqa: F401
    sys.exit("rclpy was importable")
except ImportError:
    pass
import pytest
code = pytest.main(["-q", "-p", "no:cacheprovider", "-W", "ignore::DeprecationWarning",
                    *{files!r}])
ros = sorted(m for m in sys.modules if any(m == b or m.startswith(b + ".") for b in BLOCKED))
print("ROS MODULES:", ros)
sys.exit(int(code) or (3 if ros else 0))
"""


def test_session_and_bag_tests_pass_without_ros():
    files = [str(TESTS / f) for f in FILES]
    p = subprocess.run([sys.executable, "-c", RUN.format(blocked=BLOCKED, files=files)],
                       cwd=TESTS.parent, capture_output=True, text=True, timeout=1800)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-4000:]
    assert "ROS MODULES: []" in out
    passed = re.search(r"(\d+) passed", out)
    assert passed and int(passed.group(1)) >= 20, out[-2000:]
    assert not re.search(r"\d+ (skipped|failed|error)", out), out[-2000:]
