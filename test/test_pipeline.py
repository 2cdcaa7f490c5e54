"""The node's data path without a graph: a solver divergence is rolled back and reported."""
import numpy as np
import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from diagnostic_msgs.msg import DiagnosticStatus  # noqa: E402

from mooring_ros.io.motion import Harmonic, HarmonicMotion  # noqa: E402
from mooring_ros.ros import conversions as cv  # noqa: E402
from mooring_ros.ros.pipeline import PARAMS, Pipeline  # noqa: E402
from mooring_ros.ros.platform_motion import odometry  # noqa: E402


def test_solver_divergence_rolls_back_counts_and_reports_error():
    params = {k: v for k, (v, _) in PARAMS.items()}
    params["config"] = "ecn_conf2"
    out, warnings = [], []
    pipe = Pipeline(params, warnings.append, lambda topic, msg: out.append(topic))
    motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
    pipe.on_odom(odometry(motion, 0.0, cv.sec_to_stamp(0.0), "world", "platform"))
    good = pipe.system.r.copy()
    pipe.system.dt = 3.0 * pipe.system.dt_limit     # force the explicit scheme to blow up
    for k in range(1, 30):
        pipe.on_odom(odometry(motion, 0.05 * k, cv.sec_to_stamp(0.05 * k), "world", "platform"))
        if pipe.counters.counts["solver_diverged"]:
            break
    assert pipe.counters.counts["solver_diverged"] >= 1
    assert np.all(np.isfinite(pipe.system.r))
    assert pipe.system.t < 0.05 * k                 # rolled back to the last good state
    diag = pipe.diagnostics(cv.sec_to_stamp(1.0))
    assert diag.status[0].level == DiagnosticStatus.ERROR
    assert "rolled back" in diag.status[0].message
    assert any("solver_diverged" in w for w in warnings)
    # with a sane step again it recovers and reports OK
    pipe.system.dt = 0.8 * pipe.system.dt_limit
    pipe.on_odom(odometry(motion, 0.05 * k + 0.01, cv.sec_to_stamp(0.05 * k + 0.01), "world",
                          "platform"))
    assert pipe.diagnostics(cv.sec_to_stamp(2.0)).status[0].level != DiagnosticStatus.ERROR
    assert good.shape == pipe.system.r.shape
