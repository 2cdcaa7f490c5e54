"""The OC3-Hywind spar (config/platforms/oc3_hywind.yaml + config/oc3_hywind.yaml) and the
thesis' UMaine spar (umaine_spar.yaml, the same hull on the thesis' 200 m moorings).

References, none of them this code's output:
- the OC3-Hywind system's natural frequencies of Jonkman (2010), NREL/TP-500-47535 (FAST
  linearisation: surge 0.0080 Hz, heave 0.0324 Hz, pitch 0.0343 Hz, yaw 0.1210 Hz), as quoted
  in SMI-Lab-Inha/pyBModes tests/test_floating_weight_restoring.py;
- the OC3 mooring stiffness at the equilibrium (report eq. 5-3: K11 41,180 N/m, K33 11,940 N/m,
  K15 -2,821,000 N, K55 311,100,000 N m/rad, K66 11,560,000 N m/rad), as WISDEM/RAFT's OC3 spar
  test takes it (C_moor0) and as the BModes deck OC3Hywind.bmi has it (mooring_K, whose roll and
  pitch terms add the platform's weight 7,466,330 kg x g x 89.9155 m: 6,894,680,000 N m/rad);
- the Froude-Krylov and Morison integrals over a cone, done here by quadrature.
"""
import math

import numpy as np
import pytest

from mooring_ros import cli
from mooring_ros.core import coupling, platform_config
from mooring_ros.core import waves as wv
from mooring_ros.core.excitation import Cylinder, MorisonExcitation
from mooring_ros.io.results import read_csv
from support import CONFIG_DIR, load

JONKMAN_2010_HZ = {"surge": 0.0080, "heave": 0.0324, "pitch": 0.0343, "yaw": 0.1210}
OC3_MOORING_K = {(0, 0): 41180.0, (1, 1): 41180.0, (2, 2): 11940.0, (0, 4): -2.821e6,
                 (3, 3): 3.111e8, (4, 4): 3.111e8, (5, 5): 1.156e7}


def model(name):
    return platform_config.load(platform_config.platform_path(name))


@pytest.fixture(scope="module")
def oc3_start():
    return coupling.prepare(model("oc3_hywind"), load("oc3_hywind"))


def test_oc3_mooring_stiffness_matches_the_published_matrix(oc3_start):
    """The 6x6 stiffness of the three lines at the equilibrium, within 3 %; and the BModes
    deck's pitch term is the same one plus the platform's weight moment."""
    K = oc3_start.mooring_stiffness
    for (i, j), ref in OC3_MOORING_K.items():
        assert K[i, j] == pytest.approx(ref, rel=0.03), (i, j)
    assert 3.111e8 + 7466330.0 * 9.80665 * 89.9155 == pytest.approx(6.89468e9, rel=1e-4)


def test_system_restoring_includes_the_whole_weight():
    """Pitch restoring of the rigid system (platform + tower + RNA): hydrostatic -4.999e9 plus
    the weight moment of the whole system, -m g z_G with m = 8,066,048 kg and z_G = -77.97 m
    (WISDEM/RAFT's OC3 test: total mass and centre of mass, the latter of its own tower and RNA
    model, so to 0.1 %), not the platform's alone (which would give 1.58e9 N m/rad)."""
    m = model("oc3_hywind")
    assert m.mass == pytest.approx(8066048.0, rel=1e-6)
    assert m.cm[2] == pytest.approx(-77.97, rel=1e-3)
    C = m.restoring()
    assert C[4, 4] == pytest.approx(-4.999184e9 + 8066048.0 * 9.80665 * 77.97, rel=3e-3)
    assert C[4, 4] == pytest.approx(C[3, 3]) and C[2, 2] == 332941.0
    assert C[5, 5] == 9.834e7


def test_oc3_eigenfrequencies_match_the_published_ones(oc3_start):
    """The linearised system (rigid body + added mass + hydrostatics + weight + the yaw spring +
    the statics' mooring stiffness at the equilibrium): all six natural frequencies within 2 %
    of Jonkman's (roll 0.0342 Hz too)."""
    w, phi = model("oc3_hywind").modes(oc3_start.mooring_stiffness)
    published = {0: 0.0080, 1: 0.0080, 2: 0.0324, 3: 0.0342, 4: 0.0343, 5: 0.1210}
    for i, ref in published.items():
        k = int(np.argmax([abs(phi[i, n]) / np.linalg.norm(phi[:, n]) for n in range(6)]))
        assert w[k] / (2 * math.pi) == pytest.approx(ref, rel=0.02), i


def _decay(name, cfg, dof, offset, duration, start=None):
    i = ["surge", "sway", "heave", "roll", "pitch", "yaw"].index(dof)
    q = np.zeros(6)
    q[i] = offset
    run = coupling.CoupledRun(model(name), cfg, offset=q, start=start)
    xs = []
    run.run(duration, lambda out, qq, v: xs.append(qq[i]))
    x = np.array(xs) - run.start.q_equilibrium[i]
    up = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    tc = (up + (-x[up]) / (x[up + 1] - x[up])) * run.platform.dt
    return 1.0 / float(np.mean(np.diff(tc))), x


@pytest.mark.parametrize("dof, offset, duration", [
    ("heave", 2.0, 160.0), ("pitch", math.radians(3.0), 160.0),
    ("yaw", math.radians(5.0), 60.0)])
def test_oc3_free_decay_matches_the_published_frequency(dof, offset, duration, oc3_start):
    f, x = _decay("oc3_hywind", load("oc3_hywind"), dof, offset, duration, oc3_start)
    assert np.all(np.isfinite(x))
    assert f == pytest.approx(JONKMAN_2010_HZ[dof], rel=0.05)


@pytest.mark.slow
def test_oc3_surge_decay_matches_the_published_frequency(oc3_start):
    f, x = _decay("oc3_hywind", load("oc3_hywind"), "surge", 10.0, 400.0, oc3_start)
    assert f == pytest.approx(JONKMAN_2010_HZ["surge"], rel=0.05)


def test_umaine_spar_heave_and_yaw_frequencies_match_the_oc3_hull():
    """On the thesis' 200 m moorings the spar's heave (the waterplane) and yaw (the delta
    spring) hardly depend on the lines: within 5 % of the OC3 system's."""
    cfg = load("umaine_spar")
    start = coupling.prepare(model("umaine_spar"), cfg)
    w, phi = model("umaine_spar").modes(start.mooring_stiffness)
    yaw = w[int(np.argmax(np.abs(phi[5])))] / (2 * math.pi)
    assert yaw == pytest.approx(JONKMAN_2010_HZ["yaw"], rel=0.05)
    f, _ = _decay("umaine_spar", cfg, "heave", 1.0, 150.0, start)
    assert f == pytest.approx(JONKMAN_2010_HZ["heave"], rel=0.05)


# ------------------------------------------------------------------ the tapered member
def _quad(f, a, b, n=4000):
    z = np.linspace(a, b, n + 1)
    zm = 0.5 * (z[:-1] + z[1:])
    return float(np.sum(f(zm)) * (b - a) / n)


@pytest.mark.parametrize("depth", [320.0, 5000.0])
def test_taper_force_matches_the_quadrature_of_morison_and_froude_krylov(depth):
    """The OC3 taper alone (z = -12 to -4 m, D 9.4 to 6.5 m), fixed, in a regular wave: the
    horizontal force rho (1 + Ca) int A(z) a_x(z) dz and the vertical Froude-Krylov force on
    the conical face, -int p(z) (-dA/dz) dz (it faces up), by quadrature of the Airy
    kinematics written out here, within 0.5 % (1 m strips against the quadrature)."""
    H, T, Ca = 2.0, 10.0, 0.943
    a, w = H / 2, 2 * math.pi / T
    k = float(wv.wave_number(w, depth)[0])
    sea = wv.Sea(wv.regular(H, T, 0.0, 0.0), depth, 9.81, "none", None)
    exc = MorisonExcitation([Cylinder("taper", (0, 0, -12.0), (0, 0, -4.0), 9.4, Ca=Ca,
                                      diameter_b=6.5)], strip_length=1.0, rho=1025.0)

    def D(z):
        return 9.4 + (z + 12.0) / 8.0 * (6.5 - 9.4)

    def prof(z, sinh_like):
        if k * depth > 20:
            return np.exp(k * z)
        return (np.sinh if sinh_like else np.cosh)(k * (z + depth)) / np.sinh(k * depth)

    for t in np.linspace(0.0, T, 9):
        psi = -w * t
        F, M = exc.wrench(sea, t, np.zeros(6), np.zeros(6))
        # a_x = a w^2 cosh(k(z+h))/sinh(kh) sin(psi); p = rho g a cosh(k(z+h))/cosh(kh) cos psi
        fx = 1025.0 * (1 + Ca) * a * w * w * math.sin(psi) * _quad(
            lambda z: math.pi / 4 * D(z) ** 2 * prof(z, False), -12.0, -4.0)
        pz = (lambda z: np.exp(k * z)) if k * depth > 20 else \
            (lambda z: np.cosh(k * (z + depth)) / math.cosh(k * depth))
        dAdz = math.pi / 2 * (6.5 - 9.4) / 8.0            # d(pi D^2 / 4)/dz / D
        fz = 1025.0 * 9.81 * a * math.cos(psi) * _quad(lambda z: pz(z) * dAdz * D(z),
                                                       -12.0, -4.0)
        scale = 1025.0 * (1 + Ca) * a * w * w * 8029.0 / 120.0
        assert F[0] == pytest.approx(fx, abs=5e-3 * scale)
        assert F[2] == pytest.approx(fz, abs=5e-3 * abs(1025.0 * 9.81 * a * 36.2))
    # the cone's face: pi/4 (9.4^2 - 6.5^2) = 36.21 m^2 faces up, so a crest pushes it down
    F, _ = exc.wrench(sea, 0.0, np.zeros(6), np.zeros(6))
    assert F[2] < 0.0


def test_taper_in_the_platform_file_and_bad_diameter_named(tmp_path):
    m = model("oc3_hywind")
    (taper,) = [c for c in m.morison.members if c.name == "taper"]
    assert (taper.diameter, taper.diameter_b) == (9.4, 6.5)
    import yaml
    d = yaml.safe_load(platform_config.platform_path("oc3_hywind").read_text())
    d["morison"]["members"][1]["diameter"] = [9.4, 6.5, 1.0]
    with pytest.raises(platform_config.PlatformError,
                       match=r"morison\.members\[1\]\.diameter: expected a number or "):
        platform_config.from_dict(d)
    d["morison"]["members"][1]["diameter"] = [9.4, -6.5]
    with pytest.raises(platform_config.PlatformError, match=r"diameter\[1\]"):
        platform_config.from_dict(d)


# ------------------------------------------------------------------ the closed loop, offline
@pytest.mark.slow
def test_umaine_spar_closed_loop_in_a_sea_with_a_thrust_step(tmp_path):
    """`mooring_ros simulate umaine_spar --platform umaine_spar` in a JONSWAP sea (Hs 3 m,
    Tp 10 s) with 800 kN at hub height from 100 s: finite, the lines in tension, pitch and
    heave bounded, and the mean surge and pitch of the last 150 s within 15 % of the static
    equilibrium under the mean thrust (Newton on the catenary statics; the waves' mean drift is
    small on a spar)."""
    import yaml
    cfg = yaml.safe_load((CONFIG_DIR / "umaine_spar.yaml").read_text())
    cfg["environment"]["waves"] = {"type": "jonswap", "hs": 3.0, "tp": 10.0, "seed": 1,
                                   "ramp": 20.0}
    (tmp_path / "spar_sea.yaml").write_text(yaml.safe_dump(cfg))
    F, h = 8e5, 90.0
    (tmp_path / "gust.csv").write_text(
        "time,force_x,force_y,force_z,moment_x,moment_y,moment_z\n0,0,0,0,0,0,0\n"
        f"100,0,0,0,0,0,0\n101,{F},0,0,0,{F * h},0\n")
    out = tmp_path / "o.csv"
    assert cli.main(["simulate", str(tmp_path / "spar_sea.yaml"), "--platform", "umaine_spar",
                     "--duration", "500", "--external-force", str(tmp_path / "gust.csv"),
                     "--output", str(out), "--quiet"]) == 0
    header, data = read_csv(out)
    assert np.all(np.isfinite(data))
    tens = [j for j, n in enumerate(header) if n.endswith(".fairlead_tension")]
    assert tens and np.all(data[:, tens] > 0.0)
    col = {d: data[:, header.index(f"platform.{d}")] for d in ("x", "z", "pitch")}
    assert np.max(np.abs(col["pitch"])) < math.radians(10.0)
    assert np.max(np.abs(col["z"])) < 2.0
    q, _ = coupling.static_equilibrium(model("umaine_spar"), coupling.MooringStatics(
        load("umaine_spar")), load=np.array([F, 0, 0, 0, F * h, 0]))
    tail = data[data[:, 0] >= 350.0]
    assert q[0] > 1.0 and q[4] > 0.0
    assert tail[:, header.index("platform.x")].mean() == pytest.approx(q[0], rel=0.15)
    assert tail[:, header.index("platform.pitch")].mean() == pytest.approx(q[4], rel=0.15)
