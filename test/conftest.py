"""Shared fixtures: repository paths and shipped configs."""
from pathlib import Path

import pytest

from mooring_ros.core import config

ROOT = Path(__file__).resolve().parent.parent
CONFIG_DIR = ROOT / "config"
SHIPPED = ("ecn_conf1", "ecn_conf2", "oc4_semisubmersible", "umaine_spar", "umaine_tlp")


def load(name: str) -> config.MooringConfig:
    return config.load(CONFIG_DIR / f"{name}.yaml")


def cli_main(*args) -> int:
    """``mooring_ros ARGS`` run in this process: the command line's entry point without a new
    interpreter's start-up and imports (about 0.8 CPU s a call), for tests that use a command
    only to make their reference; its exit code."""
    from mooring_ros import cli
    return cli.main([str(a) for a in args])


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def ros_env():
    """Loopback-only ROS settings with a fresh domain id, applied to this process too."""
    import os
    from ros_graph import loopback_env
    env = loopback_env()
    for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "RMW_IMPLEMENTATION", "ROS_DOMAIN_ID",
              "FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE"):
        os.environ[k] = env[k]
    return env


@pytest.fixture(scope="session")
def rclpy_node(ros_env):
    import rclpy
    rclpy.init()
    node = rclpy.create_node("mooring_test_probe")
    yield node
    node.destroy_node()
    rclpy.shutdown()
