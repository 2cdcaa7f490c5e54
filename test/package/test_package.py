"""ament_python packaging: package.xml, script install dir, colcon build; core has no ROS import."""
import configparser
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from support import ROOT
from support.ros_graph import HUNG


def test_package_xml_format_3_with_runtime_dependencies():
    root = ET.parse(ROOT / "package.xml").getroot()
    assert root.tag == "package" and root.get("format") == "3"
    assert root.findtext("name") == "mooring_ros"
    assert root.findtext("export/build_type") == "ament_python"
    deps = {e.text for e in root.findall("exec_depend")}
    for d in ("rclpy", "geometry_msgs", "nav_msgs", "std_msgs", "sensor_msgs", "std_srvs",
              "visualization_msgs", "diagnostic_msgs", "python3-numpy", "python3-yaml"):
        assert d in deps


def test_scripts_install_where_ros2_run_looks():
    cfg = configparser.ConfigParser()
    cfg.read(ROOT / "setup.cfg")
    assert cfg["develop"]["script_dir"] == "$base/lib/mooring_ros"
    assert cfg["install"]["install_scripts"] == "$base/lib/mooring_ros"
    assert (ROOT / "resource" / "mooring_ros").is_file()


def test_ros_wheels_are_not_install_requires():
    text = (ROOT / "setup.py").read_text()
    start = text.index("install_requires")
    line = text[start:text.index("\n", start)]
    assert "ros-jazzy" not in line and "rclpy" not in line


def test_core_imports_no_ros_rerun_or_matplotlib():
    code = ("import sys, mooring_ros.core.system, mooring_ros.core.catenary, mooring_ros.cli, "
            "mooring_ros.loads.tension_loops\n"
            "bad = [m for m in ('rclpy', 'rerun', 'matplotlib', 'moordyn', 'moorpy') "
            "if m in sys.modules]\n"
            "print(','.join(bad))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=HUNG)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == ""


@pytest.mark.slow
def test_colcon_build_installs_the_package(tmp_path):
    colcon = shutil.which("colcon")
    assert colcon, "colcon (colcon-core, colcon-ros) is a test dependency: requirements/test.txt"
    ws = tmp_path / "ws" / "src"
    ws.mkdir(parents=True)
    os.symlink(ROOT, ws / "mooring_ros")
    p = subprocess.run([colcon, "build", "--base-paths", str(ws), "--build-base",
                        str(tmp_path / "build"), "--install-base", str(tmp_path / "install")],
                       cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    inst = tmp_path / "install" / "mooring_ros"
    assert (inst / "lib" / "mooring_ros" / "mooring_ros").is_file()
    assert (inst / "lib" / "mooring_ros" / "floating_platform").is_file()
    assert (inst / "share" / "mooring_ros" / "config" / "platforms" /
            "oc4_semisubmersible.yaml").is_file()
    assert (inst / "share" / "mooring_ros" / "package.xml").is_file()
    assert (inst / "share" / "mooring_ros" / "launch" / "demo.launch.py").is_file()
    assert (inst / "share" / "mooring_ros" / "config" / "ecn_conf1.yaml").is_file()
    assert (inst / "share" / "mooring_ros" / "config" / "fastdds_localhost.xml").is_file()
    assert (inst / "share" / "ament_index" / "resource_index" / "packages" / "mooring_ros").is_file()
