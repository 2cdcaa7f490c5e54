"""``mooring_ros simulate``: output format, first row static, motion inputs, clear errors."""
import csv
import math
import subprocess
import sys

import numpy as np
import pytest

from mooring_ros import cli
from mooring_ros.core import catenary
from mooring_ros.io.results import read_csv
from support import CONFIG_DIR


def test_quasi_static_harmonic_run_header_and_static_first_row(tmp_path):
    out = tmp_path / "out.csv"
    rc = cli.main(["simulate", str(CONFIG_DIR / "ecn_conf1.yaml"), "--duration", "1.58",
                   "--harmonic", "surge", "0.125", "1.58", "--mode", "quasi-static",
                   "--output", str(out), "--quiet"])
    assert rc == 0
    header, data = read_csv(out)
    assert header == ["time", "chain.fairlead_tension", "chain.anchor_tension", "force_x",
                      "force_y", "force_z", "moment_x", "moment_y", "moment_z", "wave_elevation",
                      "time_from_start"]
    assert np.all(data[:, -2] == 0.0)                     # still water
    assert data[0, 0] == 0.0 and data[-1, 0] == pytest.approx(1.58)
    assert len(data) == 159
    # row at a quarter period: the fairlead is 0.125 m further from the anchor
    W = 0.069 * 9.81 * (7850 - 1000) / 7850
    ref0 = catenary.solve(19.364, 5.0, 21.0, 3.4e5, W, CB=0.5)
    ref1 = catenary.solve(19.364 + 0.125 * math.sin(2 * math.pi * 0.4 / 1.58), 5.0, 21.0,
                          3.4e5, W, CB=0.5)
    assert data[0, 1] == pytest.approx(ref0.fairlead_tension, rel=1e-8)
    assert data[40, 1] == pytest.approx(ref1.fairlead_tension, rel=1e-8)
    assert data[40, 3] == pytest.approx(-ref1.HF, rel=1e-8)      # the line pulls towards -x
    assert data[40, 5] == pytest.approx(-ref1.VF, rel=1e-8)


def test_dynamic_run_by_shipped_name_and_motion_csv(tmp_path):
    motion = tmp_path / "motion.csv"
    t = np.arange(0, 51) * 0.02
    with motion.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "x", "y", "z", "roll", "pitch", "yaw"])
        for ti in t:
            w.writerow([ti, 0.05 * math.sin(2 * math.pi * ti / 3.16), 0, 0, 0, 0, 0])
    out = tmp_path / "dyn.csv"
    rc = cli.main(["simulate", "ecn_conf2", "--duration", "1.0", "--motion", str(motion),
                   "--output", str(out), "--quiet"])
    assert rc == 0
    _, data = read_csv(out)
    assert data[:, 0] == pytest.approx(t)
    assert np.all(np.isfinite(data))
    assert data[0, 1] == pytest.approx(14.83, rel=0.01)      # the static state (test_statics)
    assert np.mean(data[25:, 1]) == pytest.approx(data[0, 1], rel=0.15)


@pytest.mark.parametrize("args,message", [
    (["--harmonic", "heaving", "1", "2"], "--harmonic DOF: must be one of surge, sway, heave"),
    (["--harmonic", "surge", "1", "-2"], "--harmonic PERIOD: must be > 0"),
    (["--dt", "0.01"], "solver.dt: 0.01 s exceeds the stable limit"),
    (["--harmonic", "surge", "1", "2", "--breaking-strain", "-0.1"],
     "--breaking-strain: must be > 0, got -0.1"),
    (["--duration", "-1"], "--duration: must be > 0"),
])
def test_errors_name_the_field(tmp_path, capsys, args, message):
    base = ["simulate", "ecn_conf1", "--duration", "0.1", "--output", str(tmp_path / "o.csv")]
    if "--duration" in args:
        base = base[:2] + base[4:]
    assert cli.main(base + args) == 2
    assert message in capsys.readouterr().err


def test_missing_config_and_unwritable_output(tmp_path, capsys):
    assert cli.main(["simulate", "no_such_config", "--duration", "1", "--output",
                     str(tmp_path / "o.csv")]) == 2
    assert "no shipped config named 'no_such_config'" in capsys.readouterr().err
    (tmp_path / "a_file").write_text("")
    assert cli.main(["simulate", "ecn_conf1", "--duration", "0.1", "--output",
                     str(tmp_path / "a_file" / "o.csv")]) == 2
    assert "--output: cannot write" in capsys.readouterr().err
    # a missing parent directory is created
    assert cli.main(["simulate", "ecn_conf1", "--duration", "0.1", "--quiet", "--output",
                     str(tmp_path / "new" / "sub" / "o.csv")]) == 0
    assert len(read_csv(tmp_path / "new" / "sub" / "o.csv")[1]) == 11


def test_console_script_shows_progress(tmp_path):
    out = tmp_path / "o.csv"
    p = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "simulate", "ecn_conf1",
                        "--duration", "0.5", "--harmonic", "surge", "0.1", "1.58",
                        "--output", str(out)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "simulate ecn_conf1: t = 0.50 / 0.50 s (100 %)" in p.stderr
    assert "wrote 51 rows" in p.stderr


def test_ramp_starts_the_platform_from_rest():
    from mooring_ros.io.motion import Harmonic, HarmonicMotion
    m = HarmonicMotion([Harmonic("heave", 3.0, 17.5)], ramp=20.0)
    q0, qd0 = m.coordinates(0.0)
    assert np.all(q0 == 0.0) and np.all(qd0 == 0.0)
    h = 1e-6
    for t in (5.0, 19.0, 25.0):
        (qa, _), (qb, _) = m.coordinates(t - h), m.coordinates(t + h)
        assert m.coordinates(t)[1] == pytest.approx((qb - qa) / (2 * h), abs=1e-6)
    assert m.coordinates(25.0)[0][2] == pytest.approx(3.0 * math.sin(2 * math.pi * 25 / 17.5))


def _motion_csv(path, t, pitch=0.0, surge=0.05):
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "x", "y", "z", "roll", "pitch", "yaw"])
        for ti in t:
            w.writerow([ti, surge * math.sin(2 * math.pi * ti / 3.16), 0, 0, 0,
                        pitch * math.sin(2 * math.pi * ti / 5.0), 0])


def test_duration_defaults_to_the_motion_and_a_longer_one_is_refused(tmp_path, capsys):
    motion = tmp_path / "m.csv"
    _motion_csv(motion, np.arange(51) * 0.02)
    out = tmp_path / "o.csv"
    assert cli.main(["simulate", "ecn_conf1", "--motion", str(motion), "--output", str(out),
                     "--quiet"]) == 0
    _, data = read_csv(out)
    assert len(data) == 51 and data[-1, 0] == pytest.approx(1.0)
    assert cli.main(["simulate", "ecn_conf1", "--motion", str(motion), "--duration", "0.5",
                     "--output", str(out), "--quiet"]) == 0
    assert len(read_csv(out)[1]) == 26
    assert cli.main(["simulate", "ecn_conf1", "--motion", str(motion), "--duration", "1.5",
                     "--output", str(out), "--quiet"]) == 2
    assert "--duration: 1.5 s is longer than the motion, which lasts 1.0 s" in \
        capsys.readouterr().err
    assert cli.main(["simulate", "ecn_conf1", "--output", str(out), "--quiet"]) == 2
    assert "--duration: required with --harmonic" in capsys.readouterr().err


def test_simulate_wrench_axes(tmp_path):
    """--wrench-axes platform is the world wrench rotated into the body axes (scipy)."""
    from scipy.spatial.transform import Rotation
    motion = tmp_path / "m.csv"
    t = np.arange(26) * 0.04
    _motion_csv(motion, t, pitch=0.05, surge=1.0)
    w, p = tmp_path / "w.csv", tmp_path / "p.csv"
    for axes, out in (("world", w), ("platform", p)):
        assert cli.main(["simulate", "umaine_spar", "--motion", str(motion), "--wrench-axes",
                         axes, "--output", str(out), "--quiet"]) == 0
    (_, dw), (_, dp) = read_csv(w), read_csv(p)
    assert np.array_equal(dw[:, :7], dp[:, :7])
    for k, ti in enumerate(t):
        R = Rotation.from_euler("xyz", [0, 0.05 * math.sin(2 * math.pi * ti / 5.0), 0]).as_matrix()
        assert dp[k, 7:10] == pytest.approx(R.T @ dw[k, 7:10], rel=1e-9, abs=1e-6)
        assert dp[k, 10:13] == pytest.approx(R.T @ dw[k, 10:13], rel=1e-9, abs=1e-6)
    assert np.max(np.abs(dp[:, 7] - dw[:, 7])) > 1e3       # pitch moves kN between the axes


def test_simulate_applies_the_tearing_check_unless_disabled(tmp_path, capsys):
    out = tmp_path / "o.csv"
    args = ["simulate", "ecn_conf1", "--duration", "2", "--harmonic", "surge", "3", "10",
            "--output-dt", "0.05", "--output", str(out), "--quiet"]
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    # the first output time at which the fairlead is beyond 21 m * 1.05 from (-19.364, 0, -5)
    t = np.arange(41) * 0.05
    d = np.hypot(3 * np.sin(2 * np.pi * t / 10) + 19.364, 5.0)
    first = t[np.argmax(d > 21.0 * 1.05)]
    assert f"simulate: at t = {first:.6g} s the motion tears a line: line 'chain'" in err
    assert "--no-tearing-check" in err
    assert cli.main(args + ["--no-tearing-check"]) == 0
    _, data = read_csv(out)
    assert len(data) == 41
    # the line was held taut: its tension at least EA times the strain of the span
    k = int(np.argmax(d))
    assert data[k, 1] > 3.4e5 * (d[k] / 21.0 - 1.0) * 0.9


@pytest.mark.parametrize("args,message", [
    (["--duration", "inf"], "--duration: must be finite, got 'inf'"),
    (["--duration", "nan"], "--duration: must be finite, got 'nan'"),
    (["--output-dt", "inf"], "--output-dt: must be finite"),
])
def test_non_finite_numbers_are_refused(tmp_path, capsys, args, message):
    base = ["simulate", "ecn_conf1", "--harmonic", "surge", "0.1", "1.58", "--output",
            str(tmp_path / "o.csv")]
    if "--duration" not in args:
        base += ["--duration", "0.1"]
    with pytest.raises(SystemExit) as e:
        cli.main(base + args)
    assert e.value.code == 2
    assert message in capsys.readouterr().err


def test_binary_motion_csv_and_decreasing_times(tmp_path, capsys):
    motion = tmp_path / "m.csv"
    motion.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe binary")
    assert cli.main(["simulate", "ecn_conf1", "--motion", str(motion), "--output",
                     str(tmp_path / "o.csv")]) == 2
    err = capsys.readouterr().err
    assert "--motion: " in err and "is not a UTF-8 text file (byte 0x89 at offset 0)" in err
    motion.write_text("time,x,y,z,roll,pitch,yaw\n0.2,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n")
    assert cli.main(["simulate", "ecn_conf1", "--motion", str(motion), "--output",
                     str(tmp_path / "o.csv")]) == 2
    err = capsys.readouterr().err
    assert "line 3: column time: 0.1 does not increase (after 0.2 on line 2)" in err
    assert "np.float64" not in err


def test_binary_config_file(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_bytes(b"name: x\n\xff\xfe\x00\x01")
    assert cli.main(["simulate", str(cfg), "--duration", "1", "--output",
                     str(tmp_path / "o.csv")]) == 2
    assert "is not a UTF-8 text file (byte 0xff at offset 8)" in capsys.readouterr().err


def test_a_run_whose_error_estimate_exceeds_the_tolerance_is_warned_about(tmp_path, capsys):
    """The step control's checks above solver.tolerance are told on stderr (the node counts
    them on /diagnostics): the implicit scheme at a fixed step 8 times the explicit one on the
    ECN snap case gives loop peaks far above central difference's converged ~48 N (thesis
    Table 5.5's case 6) and is warned about; the default run of the same case is not."""
    base = ["simulate", "ecn_conf2", "--harmonic", "surge", "0.125", "1.58", "--duration",
            "6.32", "--quiet"]
    assert cli.main(base + ["--output", str(tmp_path / "cd.csv")]) == 0
    assert "warning" not in capsys.readouterr().err
    out = tmp_path / "ga.csv"
    assert cli.main(base + ["--integrator", "generalized_alpha", "--dt", "0.00227",
                            "--output", str(out)]) == 0
    err = capsys.readouterr().err
    assert "warning: the step control's error estimate stayed above solver.tolerance 0.001" \
        in err and "at --dt (0.00227 s)" in err and "solver.dt: auto" in err
    head, data = read_csv(out)
    col = next(i for i, h in enumerate(head) if h.endswith("fairlead_tension"))
    assert data[:, col].max() > 1000.0                  # far off the converged ~48 N: warned
