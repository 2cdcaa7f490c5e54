"""Platform motion from response amplitude operators in the same sea as the lines (io.motion)."""
import math

import numpy as np
import pytest

from mooring_ros.core import waves as wv
from mooring_ros.io.motion import RAO_COLUMNS, MotionError, RaoMotion


def table(rows):
    return np.array(rows, dtype=float)


def flat_rao(dof, gain, phase_deg, f=(0.0, 1.0)):
    t = np.zeros((2, len(RAO_COLUMNS)))
    t[:, 0] = f
    i = ("surge", "sway", "heave", "roll", "pitch", "yaw").index(dof)
    t[:, 1 + 2 * i] = gain
    t[:, 2 + 2 * i] = phase_deg
    return t


def test_regular_wave_response_amplitude_and_phase():
    a, T, h = 1.5, 9.0, 60.0
    sea = wv.Sea(wv.regular(2 * a, T, 0.0, 25.0), h)
    x0 = 12.0
    m = RaoMotion(sea, flat_rao("surge", 0.4, 30.0), initial=(x0, 0, 0, 0, 0, 0))
    w = 2 * math.pi / T
    k = wv.wave_number(w, h)[0]
    for t in (0.0, 3.1, 7.7):
        q, qd = m.coordinates(t)
        # eta(x0, t) = a cos(w t - k x0 - phi); the surge leads it by 30 degrees
        ref = 0.4 * a * math.cos(w * t - k * x0 - math.radians(25) + math.radians(30))
        assert q[0] == pytest.approx(x0 + ref, abs=1e-12)
        assert sea.elevation(x0, 0.0, t) == pytest.approx(
            a * math.cos(w * t - k * x0 - math.radians(25)), abs=1e-12)
        d = 1e-5
        num = (m.coordinates(t + d)[0][0] - m.coordinates(t - d)[0][0]) / (2 * d)
        assert qd[0] == pytest.approx(num, abs=1e-7)
        assert np.all(q[1:] == 0.0)


def test_heave_follows_the_same_irregular_sea():
    """Heave RAO 1 at phase 0 (a platform that rides the waves): heave equals the elevation of
    the sea that acts on the lines, component by component (same seed, same phases)."""
    sea = wv.Sea(wv.irregular("jonswap", 4.0, 10.0, seed=11, components=200), 200.0)
    m = RaoMotion(sea, flat_rao("heave", 1.0, 0.0, f=(0.0, 2.0)), initial=(5.0, -3.0, 0, 0, 0, 0))
    for t in np.linspace(0, 300, 7):
        assert m.coordinates(t)[0][2] == pytest.approx(sea.elevation(5.0, -3.0, t), abs=1e-9)


def test_interpolation_and_range():
    sea = wv.Sea(wv.Components(np.array([1.0, 1.0]), 2 * math.pi * np.array([0.1, 0.5]),
                               np.zeros(2), np.zeros(2)), 100.0)
    t = np.zeros((2, len(RAO_COLUMNS)))
    t[:, 0] = (0.05, 0.15)
    t[:, 5] = (1.0, 3.0)          # heave amplitude 1 -> 3 between 0.05 and 0.15 Hz
    m = RaoMotion(sea, t)
    assert m.amp[2, 0] == pytest.approx(2.0)    # 0.1 Hz: halfway
    assert m.amp[2, 1] == 0.0                   # 0.5 Hz: outside the table, no response


def test_rao_csv_errors(tmp_path):
    sea = wv.Sea(wv.regular(1.0, 8.0), 50.0)
    f = tmp_path / "r.csv"
    f.write_text("frequency,surge\n0,1\n")
    with pytest.raises(MotionError, match="header must be frequency,surge_amplitude"):
        RaoMotion.from_csv(f, sea)
    f.write_text(",".join(RAO_COLUMNS) + "\n" + ",".join(["0.1"] * 12) + "\n")
    with pytest.raises(MotionError, match="line 2: expected 13"):
        RaoMotion.from_csv(f, sea)
    f.write_text(",".join(RAO_COLUMNS) + "\n" + ",".join(["0.1"] * 13) + "\n"
                 + ",".join(["0.05"] * 13) + "\n")
    with pytest.raises(MotionError, match="line 3: column frequency: 0.05 does not increase"):
        RaoMotion.from_csv(f, sea)


def test_simulate_with_rao_writes_the_wave_elevation(tmp_path):
    """mooring_ros simulate --rao: the platform surges in the config's sea; the wave_elevation
    column is that sea's elevation above the moving platform origin."""
    import yaml

    from mooring_ros import cli
    from mooring_ros.core import config
    from mooring_ros.io.results import read_csv
    from support import CONFIG_DIR
    data = yaml.safe_load((CONFIG_DIR / "oc4_semisubmersible.yaml").read_text())
    data["environment"]["waves"] = {"type": "jonswap", "hs": 4.0, "tp": 9.0, "seed": 3,
                                    "components": 50, "ramp": 5.0}
    for ln in data["lines"]:
        ln["segments"] = 10
    cfg_file = tmp_path / "oc4_waves.yaml"
    cfg_file.write_text(yaml.safe_dump(data))
    rao = tmp_path / "rao.csv"
    rows = flat_rao("surge", 0.8, -40.0, f=(0.01, 1.0))
    rao.write_text(",".join(RAO_COLUMNS) + "\n" + "".join(
        ",".join(f"{v:.17g}" for v in r) + "\n" for r in rows))
    out = tmp_path / "out.csv"
    assert cli.main(["simulate", str(cfg_file), "--duration", "10", "--rao", str(rao),
                     "--output-dt", "0.5", "--output", str(out), "--quiet"]) == 0
    header, res = read_csv(out)
    col = header.index("wave_elevation")
    assert header[col + 1:] == ["time_from_start"]
    sea = config.load(cfg_file).environment.sea()
    motion = RaoMotion(sea, rows)
    for t, eta in zip(res[:, 0], res[:, col]):
        x = motion.coordinates(t)[0][0]
        assert eta == pytest.approx(sea.elevation(x, 0.0, t), abs=1e-9)
    assert np.ptp(res[:, col]) > 0.5
    assert cli.main(["simulate", "ecn_conf1", "--duration", "1", "--rao", str(rao),
                     "--output", str(out), "--quiet"]) == 2


def test_platform_components_are_the_sea_on_the_lines():
    """The Sea's Airy form a cos(k x' - w t + phi) against the platform's a cos(w t + theta)
    (core/platform.py, its force RAO tables): components_from_sea gives theta = -(k x' + phi),
    so the platform's elevation at its reference point is the Sea's elevation there, and a
    force RAO X on a regular wave drives F(t) = a |X| cos(w t + theta + arg X)
    = Re(X) eta(t) + Im(X) / w d(eta)/dt, checked on the Sea's own elevation (its derivative
    by central differences). With theta = +phi (no sign change) the elevations disagree."""
    from mooring_ros.core.platform import WaveExcitation, components_from_sea
    h, x0, y0 = 80.0, 7.0, -4.0
    sea = wv.Sea(wv.irregular("jonswap", 3.0, 9.0, direction_deg=30.0, seed=5, components=40,
                              spreading=4.0), h)
    comps = components_from_sea(sea, x0, y0)
    assert len(comps) == 40
    for t in (0.0, 3.3, 41.7, 250.0):
        eta = sum(c.amplitude * math.cos(c.omega * t + c.phase) for c in comps)
        assert eta == pytest.approx(float(sea.elevation(x0, y0, t)), abs=1e-10)
    wrong = sum(c.amplitude * math.cos(c.omega * 3.3 + sea.phase[i])    # theta = +phi
                for i, c in enumerate(components_from_sea(sea)))
    assert abs(wrong - float(sea.elevation(0.0, 0.0, 3.3))) > 1e-2

    T = 8.0
    w = 2 * math.pi / T
    reg = wv.Sea(wv.regular(2.0, T, direction_deg=60.0, phase_deg=40.0), h)
    X = 2.0e5 * np.exp(0.7j)
    table = np.zeros((6, 1, 2), dtype=complex)
    table[2, 0, :] = X
    exc = WaveExcitation(np.array([0.0, 10.0]), np.array([0.0]), table)
    force = exc.prepare(components_from_sea(reg, x0, y0))
    d = 1e-5
    for t in (0.0, 1.9, 5.2, 33.0):
        eta = float(reg.elevation(x0, y0, t))
        deta = float(reg.elevation(x0, y0, t + d) - reg.elevation(x0, y0, t - d)) / (2 * d)
        assert force.force(t)[2] == pytest.approx(X.real * eta + X.imag / w * deta,
                                                  abs=1e-6 * abs(X))
