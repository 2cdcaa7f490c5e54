"""``mooring_ros replay`` of a bag whose recorded config is a MoorDyn file with lines and a
free body (issue 23 item 4): the session's system for such files (core.rigid_lines_driven)
behind replay, against simulate's RigidLineSystem over the same time (the same RK4 scheme and
step: to round-off), the lines' time from the first input's stamp."""
import csv
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
from support.bag_files import motion_bag  # noqa: E402
from mooring_ros import cli  # noqa: E402
from mooring_ros.core import rigid_lines  # noqa: E402

BODY = Path(__file__).resolve().parents[1] / "moordyn_cases" / "body_three_lines.dat"


@pytest.mark.slow          # (the first compilation of the lines-with-rods scheme: 20-40 s)
def test_replay_of_a_bag_recorded_on_a_free_body_file_steps_as_simulate(tmp_path):
    bag = tmp_path / "still"
    # 0.5 s from t = 10 s, the platform still (stamps on the epoch are resolved to 2.4e-7 s as
    # doubles: the lines' steps then differ from simulate's by that, not by round-off)
    motion_bag(bag, harmonics=(), n=26, t0_ns=10_000_000_000, attach=BODY.read_bytes())
    out = tmp_path / "o.csv"
    assert cli.main(["replay", str(bag), "--csv", str(out), "--quiet"]) == 0
    with out.open() as f:
        data = list(csv.reader(f))
    header, last = data[0], data[-1]
    assert len(data) == 27
    ref = rigid_lines.load(BODY)
    tension = ref.advance(0.5).fairlead_tension
    cols = [header.index(f"{n}.fairlead_tension") for n in ref.system.names]
    np.testing.assert_allclose([float(last[c]) for c in cols], tension, rtol=1e-9)


def test_the_view_reads_the_lines_and_depth_of_such_a_recorded_file():
    """``view`` of a bag the node recorded on such a file: the recorded MoorDyn text gives the
    lines' names and the depth (WtrDpth 100) as for a file of lines alone."""
    from mooring_ros.viz.rerun_view import config_names_depth
    assert config_names_depth(BODY.read_bytes()) == (["line1", "line2", "line3"], 100.0)
