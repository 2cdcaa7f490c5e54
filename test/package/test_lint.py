"""flake8 over the package, scripts, benchmark, launch file and tests (setup.cfg [flake8])."""
import subprocess
import sys

from support import ROOT


def test_flake8_clean():
    p = subprocess.run([sys.executable, "-m", "flake8", "mooring_ros", "scripts", "bench",
                        "launch", "test"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
