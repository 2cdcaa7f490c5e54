"""Shared fixtures (the helpers are in the ``support`` package beside this file)."""
import os
from pathlib import Path

import pytest

from support import ROOT


def pytest_configure():
    """Under pytest-xdist (``-n N``) each worker gets its own ROS domain, the session's
    (scripts/ros_env.sh) plus the worker's index, so that the ROS graph tests of two workers
    never see each other's topics; set before any test starts a process or rclpy, so every
    ROS process of the worker inherits it."""
    worker = os.environ.get("PYTEST_XDIST_WORKER", "")         # gw0, gw1, ...
    if worker.startswith("gw") and "ROS_DOMAIN_ID" in os.environ:
        base = int(os.environ["ROS_DOMAIN_ID"])
        os.environ["ROS_DOMAIN_ID"] = str((base - 1 + int(worker[2:])) % 100 + 1)


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def ros_env():
    """Loopback-only ROS settings with a fresh domain id, applied to this process too."""
    from support.ros_graph import loopback_env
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
