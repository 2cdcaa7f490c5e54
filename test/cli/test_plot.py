"""``mooring_ros plot``: a run's figure from a simulate CSV (with a platform log) or a bag;
the panels checked on the matplotlib figure itself, the bad inputs refused."""
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from support import CONFIG_DIR, cli_main
from support.bag_files import results_bag

PNG = b"\x89PNG\r\n\x1a\n"


def _data_lines(ax):
    """The plotted series of ``ax`` (without the vertical event lines)."""
    return [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]


@pytest.fixture(scope="module")
def failed_run(tmp_path_factory):
    """OC4 in surge with line2 released from its fairlead at t = 3 s, and a platform log."""
    d = tmp_path_factory.mktemp("plot")
    cfg = yaml.safe_load((CONFIG_DIR / "oc4_semisubmersible.yaml").read_text())
    cfg["failures"] = [{"name": "cut", "point": "line2.fairlead", "lines": ["line2"],
                        "time": 3.0}]
    (d / "cut.yaml").write_text(yaml.safe_dump(cfg))
    assert cli_main("simulate", d / "cut.yaml", "--duration", "6", "--harmonic", "surge", "2",
                    "10", "--output-dt", "0.05", "--output", d / "run.csv", "--quiet") == 0
    t = np.linspace(0.0, 6.0, 121)
    rows = ["time,platform.x,platform.y,platform.z,platform.roll,platform.pitch,platform.yaw"]
    rows += [f"{x},{2 * math.sin(x)},0,0,0,{0.05 * math.sin(x)},0" for x in t]
    (d / "platform.csv").write_text("\n".join(rows) + "\n")
    return d


def test_plot_of_a_simulate_csv_with_a_failure_and_a_platform_log(failed_run, tmp_path):
    from mooring_ros.loads.run_plot import figure
    from mooring_ros.loads.run_series import read_run
    fig_png = tmp_path / "fig.png"
    assert cli_main("plot", failed_run / "run.csv", "--platform", failed_run / "platform.csv",
                    "--output", fig_png) == 0
    assert fig_png.read_bytes()[:8] == PNG
    run = read_run(failed_run / "run.csv", failed_run / "platform.csv")
    # the release: line2's fairlead end is unloaded from the first step at or after t = 3 s
    assert [text for _t, text in run.events] == ["line2.fairlead released"]
    assert run.events[0][0] == pytest.approx(3.0, abs=0.051)
    fig = figure(run)
    axes = fig.axes
    assert [a.get_title() for a in axes] == [
        "fairlead tension of every line", "anchor tension of every line",
        "mooring force on the platform", "mooring moment on the platform",
        "platform translations", "platform rotations"]
    units = [a.get_ylabel() for a in axes]
    assert units[0].endswith("(kN)") or units[0].endswith("(MN)")
    assert units[2] in ("force (kN)", "force (MN)") and units[3] in ("moment (kN m)",
                                                                     "moment (MN m)")
    assert units[4:] == ["translation (m)", "rotation (deg)"]
    for a in axes:
        assert len(_data_lines(a)) == 3
        # the failure marked on every panel
        assert sum(1 for ln in a.get_lines() if len(ln.get_xdata()) == 2) == 1
    assert "line2.fairlead released" in [t.get_text() for t in axes[0].texts]
    # symmetric lines (surge: line1 and line3 carry the same tension) are distinguishable
    fl = _data_lines(axes[0])
    labels = [ln.get_label() for ln in fl]
    assert labels == ["line1", "line2", "line3 (= line1)"]
    assert fl[0].get_linestyle() != fl[2].get_linestyle()
    assert fl[2].get_marker() not in ("", "None")
    # the pitch in degrees: 0.05 rad sin(t)
    pitch = _data_lines(axes[5])[1]
    assert float(np.max(pitch.get_ydata())) == pytest.approx(math.degrees(0.05), rel=1e-3)
    assert "run.csv" in fig._suptitle.get_text() and "1 line failure" in fig._suptitle.get_text()
    assert axes[-1].get_xlabel() == "time (s)"


def test_plot_of_a_bag(tmp_path):
    """A bag as the node records it: tensions, the wrench and the platform odometry."""
    from mooring_ros.loads.run_plot import figure
    from mooring_ros.loads.run_series import read_run
    t = 1_797_191_732.0 + np.arange(0.0, 10.0, 0.1)
    s = np.sin(2 * math.pi * (t - t[0]) / 5.0)
    ten = np.stack([1e6 + 1e5 * s, 9e5 + 1e4 * s, 1e6 - 1e5 * s, 9e5 - 1e4 * s], axis=1)
    wrench = np.stack([2e5 * s, 0 * s, -1.8e6 + 0 * s, 0 * s, 3e5 * s, 0 * s], axis=1)
    poses = np.stack([s, 0 * s, 0.1 * s, 0.02 * s, 0.04 * s, -0.03 * s], axis=1)
    bag = tmp_path / "run_bag"
    results_bag(bag, t, ["a", "b"], ten, wrench=wrench, poses=poses, config="ecn_conf1")
    assert cli_main("plot", bag) == 0
    assert (tmp_path / "run_bag.png").read_bytes()[:8] == PNG
    fig = figure(read_run(bag))
    assert len(fig.axes) == 6 and all(len(_data_lines(a)) in (2, 3) for a in fig.axes)
    roll, pitch, yaw = _data_lines(fig.axes[5])
    for line, rad in ((roll, 0.02), (pitch, 0.04), (yaw, -0.03)):
        assert line.get_ydata() == pytest.approx(np.degrees(rad * s), abs=1e-9)
    assert _data_lines(fig.axes[2])[0].get_ydata() == pytest.approx(200.0 * s)   # kN
    assert "run_bag (config ecn_conf1)" in fig._suptitle.get_text()
    assert fig.axes[-1].get_xlabel().startswith("time from 1797191732 s")


@pytest.mark.parametrize("args, words", [
    (["missing.csv"], ["RUN", "missing.csv"]),
    (["motion.csv"], ["RUN", "fairlead_tension"]),
    (["run.csv", "--output", "fig.jpg"], ["--output", "fig.jpg"]),
    (["run.csv", "--platform", "run.csv"], ["--platform", "platform.x"]),
    (["run.csv", "--platform", "missing.csv"], ["--platform", "missing.csv"]),
])
def test_plot_bad_input_exit_2(args, words, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "motion.csv").write_text("time,x\n0,1\n1,2\n")
    (tmp_path / "run.csv").write_text("time,a.fairlead_tension\n0,1\n1,2\n")
    assert cli_main("plot", *args) == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words), err
    assert not list(tmp_path.glob("*.png")) and not list(tmp_path.glob("*.jpg"))


def test_the_command_line_imports_no_plotting_module_until_a_figure():
    code = ("import sys, mooring_ros.cli.command, mooring_ros.loads.run_plot, "
            "mooring_ros.loads.run_series; print('matplotlib' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "False"
