"""Wave and current kinematics (core/waves.py) against the analytic Airy solution, the
definitions of the spectra, and the config keys of environment.waves / environment.current."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.signal import periodogram, welch

from mooring_ros.core import config, waves as wv

G = 9.81


def airy(a, T, beta, phi, h, x, y, z, t):
    """Textbook linear wave (Dean & Dalrymple ch. 3) with cosh/sinh written out; k by brentq."""
    w = 2 * math.pi / T
    k = brentq(lambda k: G * k * math.tanh(k * h) - w * w, 1e-9, 100.0, xtol=1e-15, rtol=1e-15)
    psi = k * (x * math.cos(beta) + y * math.sin(beta)) - w * t + phi
    ch, sh = math.cosh(k * (z + h)) / math.sinh(k * h), math.sinh(k * (z + h)) / math.sinh(k * h)
    eta = a * math.cos(psi)
    u = np.array([a * w * ch * math.cos(psi) * math.cos(beta),
                  a * w * ch * math.cos(psi) * math.sin(beta), a * w * sh * math.sin(psi)])
    acc = np.array([a * w * w * ch * math.sin(psi) * math.cos(beta),
                    a * w * w * ch * math.sin(psi) * math.sin(beta),
                    -a * w * w * sh * math.cos(psi)])
    return eta, u, acc, k


@pytest.mark.parametrize("h", [2.0, 20.0, 200.0, 5000.0])
def test_dispersion_machine_precision_and_limits(h):
    w = np.linspace(0.05, 8.0, 300)
    k = wv.wave_number(w, h, G)
    res = np.abs(G * k * np.tanh(k * h) - w * w) / (w * w)
    assert np.max(res) < 5e-15
    ref = np.array([brentq(lambda kk: G * kk * math.tanh(kk * h) - ww * ww, 1e-12, 1e3,
                           xtol=1e-16, rtol=1e-15) for ww in w[::30]])
    np.testing.assert_allclose(k[::30], ref, rtol=1e-13)
    deep = k * h > 20
    np.testing.assert_allclose(k[deep], w[deep] ** 2 / G, rtol=1e-15)   # deep water: w^2 = g k
    if h == 2.0:   # shallow: w = k sqrt(g h) as k h -> 0
        assert abs(k[0] / (w[0] / math.sqrt(G * h)) - 1.0) < 1e-3


@pytest.mark.parametrize("h", [15.0, 80.0])
def test_regular_wave_against_analytic_airy(h):
    a, T, beta, phi = 1.2, 7.0, math.radians(30.0), math.radians(40.0)
    sea = wv.Sea(wv.regular(2 * a, T, 30.0, 40.0), h, G, stretching="none")
    rng = np.random.default_rng(1)
    pts = np.column_stack([rng.uniform(-100, 100, 40), rng.uniform(-100, 100, 40),
                           rng.uniform(-h, -1.3, 40)])
    for t in (0.0, 3.3, 11.9):
        kin = sea.kinematics(pts, t)
        for n, (x, y, z) in enumerate(pts):
            eta, u, acc, _ = airy(a, T, beta, phi, h, x, y, z, t)
            assert kin.eta[n] == pytest.approx(eta, abs=1e-12)
            np.testing.assert_allclose(kin.u[n], u, atol=1e-12)
            np.testing.assert_allclose(kin.a[n], acc, atol=1e-12)
    # jerk and eta rate against central differences in time
    d = 1e-4
    k1, k0, km = sea.kinematics(pts, 5.0 + d), sea.kinematics(pts, 5.0), sea.kinematics(pts, 5 - d)
    np.testing.assert_allclose(k0.jerk, (k1.a - km.a) / (2 * d), atol=1e-7)
    np.testing.assert_allclose(k0.deta, (k1.eta - km.eta) / (2 * d), atol=1e-7)


def test_airy_field_equations_and_boundaries():
    """Continuity, no flow through the seabed, kinematic surface condition (independent of the
    formulas: finite differences of the evaluated field)."""
    h = 30.0
    sea = wv.Sea(wv.regular(1.0, 6.0, 0.0), h, G, stretching="none")
    x, z, t, d = 13.0, -7.0, 2.0, 1e-4
    f = lambda x, z: sea.kinematics(np.array([[x, 0.0, z]]), t).u[0]   # noqa: E731
    div = (f(x + d, z)[0] - f(x - d, z)[0] + f(x, z + d)[2] - f(x, z - d)[2]) / (2 * d)
    curl = (f(x, z + d)[0] - f(x, z - d)[0] - f(x + d, z)[2] + f(x - d, z)[2]) / (2 * d)
    assert abs(div) < 1e-7 and abs(curl) < 1e-7
    assert abs(f(x, -h)[2]) < 1e-13
    kin0 = sea.kinematics(np.array([[x, 0.0, 0.0]]), t)
    assert kin0.u[0, 2] == pytest.approx(kin0.deta[0], abs=1e-12)


def test_deep_water_limit():
    h = 4000.0
    sea = wv.Sea(wv.regular(2.0, 9.0), h, G, stretching="none")
    w = 2 * math.pi / 9.0
    k = w * w / G
    z = np.array([-1.0, -20.0, -60.0])
    kin = sea.kinematics(np.column_stack([np.zeros(3), np.zeros(3), z]), 0.0)
    np.testing.assert_allclose(kin.u[:, 0], 1.0 * w * np.exp(k * z), rtol=1e-13)


def test_wheeler_stretching_and_dry_points():
    h, a, T = 25.0, 1.5, 8.0
    stretched = wv.Sea(wv.regular(2 * a, T), h, G)            # wheeler is the default
    t = 0.0                                                   # crest at x = 0: eta = a
    pts = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, a], [0.0, 0.0, a + 0.01], [0.0, 0.0, -h]])
    kin = stretched.kinematics(pts, t)
    # the crest point has the still-water surface value; z -> z_s = h (z - eta) / (h + eta)
    for n in (0, 1, 3):
        zs = h * (pts[n, 2] - a) / (h + a)
        _, u, acc, _ = airy(a, T, 0.0, 0.0, h, 0.0, 0.0, zs, t)
        np.testing.assert_allclose(kin.u[n], u, atol=1e-12)
    assert np.all(kin.u[2] == 0.0) and np.all(kin.a[2] == 0.0)     # above the crest: dry
    # a trough: a point at z = -0.5 m is above eta = -a / 2 ... dry
    kin = stretched.kinematics(np.array([[0.0, 0.0, -0.5]]), T / 2)
    assert kin.eta[0] == pytest.approx(-a) and np.all(kin.u == 0.0)


@pytest.mark.parametrize("kind,gamma", [("pierson_moskowitz", 1.0), ("jonswap", 3.3),
                                        ("jonswap", 2.0)])
def test_spectrum_definitions(kind, gamma):
    hs, tp = 3.0, 11.0
    w = np.linspace(1e-3, 12.0, 600001)
    s = wv.spectrum(kind, w, hs, tp, gamma)
    assert 2 * math.pi / w[np.argmax(s)] == pytest.approx(tp, rel=1e-4)   # peak at Tp
    assert np.trapezoid(s, w) == pytest.approx(hs ** 2 / 16, rel=0.01)   # m0 = Hs^2 / 16
    if kind == "jonswap":   # JONSWAP / PM at the peak: A_gamma * gamma
        pm = wv.spectrum("pierson_moskowitz", w, hs, tp)
        wp = 2 * math.pi / tp
        ip = np.argmin(abs(w - wp))
        assert s[ip] / pm[ip] == pytest.approx((1 - 0.287 * math.log(gamma)) * gamma, rel=1e-6)


@pytest.mark.parametrize("disc", ["equal_frequency", "equal_energy"])
def test_generated_sea_variance_and_peak(disc):
    """A long record of the generated sea at a point: variance Hs^2 / 16 to 1 %, spectral peak
    at Tp (Welch estimate of the record)."""
    hs, tp = 2.5, 9.0
    comps = wv.irregular("jonswap", hs, tp, 3.3, 0.0, seed=7, components=200,
                         discretisation=disc)
    sea = wv.Sea(comps, 150.0, G)
    dt = 0.25
    dw = (2 * math.pi * (4.0 - 0.5) / tp) / 200
    duration = 2 * math.pi / dw if disc == "equal_frequency" else 6 * 3600.0
    t = np.arange(0.0, duration, dt)
    c = sea.components
    eta = np.sum(c.amplitude[:, None] * np.cos(-c.omega[:, None] * t + sea.phase[:, None]), 0)
    np.testing.assert_allclose(sea.elevation(0.0, 0.0, 123.0),
                               np.interp(123.0, t, eta), atol=5e-2)
    assert np.var(eta) == pytest.approx(hs ** 2 / 16, rel=0.01)
    # one repeat period: the periodogram's bins are the components; else Welch's estimate
    f, p = periodogram(eta, fs=1 / dt) if disc == "equal_frequency" else welch(
        eta, fs=1 / dt, nperseg=4096)
    assert 1.0 / f[np.argmax(p)] == pytest.approx(tp, rel=0.05)


def test_seed_and_spreading():
    a = wv.irregular("pierson_moskowitz", 2.0, 8.0, seed=3, components=500, spreading=2.0)
    b = wv.irregular("pierson_moskowitz", 2.0, 8.0, seed=3, components=500, spreading=2.0)
    c = wv.irregular("pierson_moskowitz", 2.0, 8.0, seed=4, components=500, spreading=2.0)
    np.testing.assert_array_equal(a.phase, b.phase)
    assert not np.allclose(a.phase, c.phase)
    # E[cos d] under D ~ cos^2 d on |d| < pi/2 is (4/3) / (pi/2) = 8 / (3 pi)
    assert np.mean(np.cos(a.direction)) == pytest.approx(8 / (3 * math.pi), abs=2e-3)
    assert np.all(wv.irregular("jonswap", 2.0, 8.0, direction_deg=20.0).direction
                  == pytest.approx(math.radians(20.0)))


def test_record_reproduced_and_propagated(tmp_path):
    h, dt, n = 40.0, 0.1, 1000
    t = 5.0 + np.arange(n) * dt                # the record's time zero is its first sample
    T1, T2 = n * dt / 37, n * dt / 91          # periodic in the record: exact components
    eta = 0.3 + 0.8 * np.cos(2 * math.pi * (t - 5) / T1 + 0.4) + 0.2 * np.sin(
        2 * math.pi * (t - 5) / T2)
    f = tmp_path / "rec.csv"
    f.write_text("time,elevation\n" + "".join(f"{a:.17g},{b:.17g}\n" for a, b in zip(t, eta)))
    tt, ee = wv.read_record(f)
    comps = wv.from_record(tt, ee, h, G, direction_deg=0.0, position=(50.0, 0.0))
    sea = wv.Sea(comps, h, G)
    got = np.array([sea.elevation(50.0, 0.0, s) for s in t - 5.0])
    np.testing.assert_allclose(got, eta - 0.3, atol=1e-10)
    # 100 m further along: each Airy component shifted by k dx (analytic)
    e1, u1, _, k1 = airy(0.8, T1, 0.0, -0.4, h, 100.0, 0.0, -3.0, 2.0)
    _, u2, _, k2 = airy(0.2, T2, 0.0, math.pi / 2, h, 100.0, 0.0, -3.0, 2.0)
    kin = wv.Sea(comps, h, G, stretching="none").kinematics(np.array([[150.0, 0, -3.0]]), 2.0)
    np.testing.assert_allclose(kin.u[0], u1 + u2, atol=1e-9)
    e2 = 0.2 * math.cos(k2 * 100.0 - 2 * math.pi / T2 * 2.0 + math.pi / 2)
    assert kin.eta[0] == pytest.approx(e1 + e2, abs=1e-9)
    comps_cut = wv.from_record(tt, ee, h, G, max_frequency=1.5 / T1)
    assert len(comps_cut) == 1


def test_record_errors_name_the_line(tmp_path):
    f = tmp_path / "bad.csv"
    f.write_text("time,elevation\n0,0\n0.1,0\n0.3,0\n0.4,0\n0.5,0\n")
    with pytest.raises(wv.WaveError, match="line 4.*uniformly"):
        wv.read_record(f)
    f.write_text("time,eta\n0,0\n")
    with pytest.raises(wv.WaveError, match="header must be time,elevation"):
        wv.read_record(f)
    f.write_text("time,elevation\n0,0\n0.1,x\n")
    with pytest.raises(wv.WaveError, match="line 3"):
        wv.read_record(f)


def test_current_profiles():
    prof = wv.CurrentProfile([-100.0, -10.0, 0.0], [[0.1, 0, 0], [0.5, 0.2, 0], [1.0, 0.2, 0]])
    np.testing.assert_allclose(prof(np.array([-200.0, -55.0, -5.0, 0.0])),
                               [[0.1, 0, 0], [0.3, 0.1, 0], [0.75, 0.2, 0], [1.0, 0.2, 0]])
    pl = wv.CurrentProfile.power_law([1.2, 0.0, 0.0], 1 / 7, 50.0)
    z = np.array([-49.0, -25.0, -3.0])
    np.testing.assert_allclose(pl(z)[:, 0], 1.2 * ((z + 50) / 50) ** (1 / 7), rtol=2e-3)
    sea = wv.Sea(wv.Components.none(), 100.0, G, current=prof)
    kin = sea.kinematics(np.array([[0, 0, -55.0]]), 0.0)
    np.testing.assert_allclose(kin.u[0], [0.3, 0.1, 0.0])


def test_ramp():
    sea = wv.Sea(wv.regular(2.0, 10.0), 50.0, G, ramp=20.0, stretching="none")
    full = wv.Sea(wv.regular(2.0, 10.0), 50.0, G, stretching="none")
    p = np.array([[3.0, 0.0, -2.0]])
    assert sea.kinematics(p, 0.0).eta[0] == 0.0
    r = 3 * 0.25 - 2 * 0.125
    assert sea.kinematics(p, 10.0).eta[0] == pytest.approx(r * full.kinematics(p, 10.0).eta[0])
    d = 1e-4
    num = (sea.kinematics(p, 7 + d).u - sea.kinematics(p, 7 - d).u) / (2 * d)
    np.testing.assert_allclose(sea.kinematics(p, 7.0).a, num, atol=1e-7)
    assert sea.kinematics(p, 25.0).eta[0] == full.kinematics(p, 25.0).eta[0]


# --------------------------------------------------------------------------- config

def _cfg(env_extra):
    d = {"name": "t", "environment": dict({"depth": 50.0}, **env_extra),
         "line_types": {"c": {"mass_per_length": 10.0, "EA": 1e7, "diameter": 0.05}},
         "lines": [{"type": "c", "length": 100.0, "anchor": [-90, 0, -50], "fairlead": [0, 0, 0]}]}
    return config.from_dict(d)


def test_config_waves_keys():
    c = _cfg({"waves": {"type": "regular", "height": 2.0, "period": 8.0, "direction": 30}})
    sea = c.environment.sea()
    assert sea.components.amplitude[0] == 1.0 and sea.stretching == "wheeler"
    assert sea.components.direction[0] == pytest.approx(math.radians(30))
    c = _cfg({"waves": {"type": "regular", "height": 2.0, "frequency": 0.125}})
    assert c.environment.waves.period == 8.0
    c = _cfg({"waves": {"type": "jonswap", "hs": 3, "tp": 10, "gamma": 3.3, "direction": 0,
                        "seed": 5, "components": 50}, "current": {"profile": [[-50, 0, 0, 0],
                                                                              [0, 1, 0, 0]]}})
    sea = c.environment.sea()
    assert len(sea.components) == 50
    assert sea.current(np.array([-25.0]))[0, 0] == pytest.approx(0.5)
    c = _cfg({"waves": {"type": "pierson_moskowitz", "hs": 3, "tp": 10,
                        "frequency_range": [0.05, 0.3], "discretisation": "equal_energy"},
              "current": {"surface": [1.0, 0, 0]}})
    assert c.environment.current_exponent == pytest.approx(1 / 7)
    assert _cfg({}).environment.sea().still


@pytest.mark.parametrize("waves,match", [
    ({"type": "sea"}, r"environment.waves.type: must be one of"),
    ({"type": "regular", "height": 1}, r"environment.waves: give period or frequency"),
    ({"type": "regular", "period": 5}, r"environment.waves.height: required"),
    ({"type": "jonswap", "hs": 2, "tp": 8, "height": 1}, r"environment.waves.height: unknown"),
    ({"type": "jonswap", "hs": 2, "tp": -8}, r"environment.waves.tp: must be > 0"),
    ({"type": "jonswap", "hs": 2, "tp": 8, "gamma": 0.5}, r"environment.waves.gamma: must be"),
    ({"type": "jonswap", "hs": 2, "tp": 8, "components": 0}, r"waves.components: expected an"),
    ({"type": "jonswap", "hs": 2, "tp": 8, "frequency_range": [0.3, 0.1]}, r"frequency_range"),
    ({"type": "regular", "height": 1, "period": 5, "stretching": "linear"}, r"stretching"),
    ({"type": "record", "file": "nope.csv"}, r"environment.waves.file: cannot read"),
])
def test_config_waves_errors(waves, match):
    with pytest.raises(config.ConfigError, match=match):
        _cfg({"waves": waves})


def test_config_current_errors():
    with pytest.raises(config.ConfigError, match=r"current.profile\[1\]\[0\]: z = 5"):
        _cfg({"current": {"profile": [[-50, 0, 0, 0], [5, 1, 0, 0]]}})
    with pytest.raises(config.ConfigError, match=r"current.profile\[0\]: expected a list of 4"):
        _cfg({"current": {"profile": [[-50, 0, 0]]}})
    with pytest.raises(config.ConfigError, match=r"environment.current.speed: unknown key"):
        _cfg({"current": {"surface": [1, 0, 0], "speed": 1}})


def test_config_record_relative_to_config_file(tmp_path):
    (tmp_path / "sea.csv").write_text("time,elevation\n0,0\n0.5,0.2\n1.0,0\n1.5,-0.2\n")
    y = tmp_path / "c.yaml"
    y.write_text("name: t\nenvironment:\n  depth: 30\n  waves: {type: record, file: sea.csv}\n"
                 "line_types: {c: {mass_per_length: 10, EA: 1.0e7, diameter: 0.05}}\n"
                 "lines: [{type: c, length: 60, anchor: [-50, 0, -30], fairlead: [0, 0, 0]}]\n")
    sea = config.load(y).environment.sea()
    assert sea.elevation(0.0, 0.0, 0.5) == pytest.approx(0.2, abs=1e-12)
