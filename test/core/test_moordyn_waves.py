"""MoorDyn's own wave files (WaveKin 2, 3, 7) read into environment.waves: the sea of the file
against MoorDyn itself (PyPI ``moordyn``) evaluating the same files (its wave kinematics at
points and times, ``GetWavesKin``), and errors that name the option, the file and the line."""
import math

import numpy as np
import pytest

from mooring_ros import cli
from mooring_ros.core import config, moordyn_file
from support.moordyn_runner import quiet_stdout

DEPTH = 50.0

# one chain from a fixed anchor to a coupled fairlead (MoorDyn's v2 layout); WaveKin and dtWave
# are appended to the options
SYSTEM = """--------------------- MoorDyn Input File ------------------------------------
one line in waves
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI    Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)   (N-m^2) (-)    (-)    (-)     (-)
chain      0.1     20.0       1.0E8      -0.8        0     1.2    1.0    0.0     0.0
---------------------- POINTS --------------------------------
ID  Attachment  X        Y         Z      Mass  Volume  CdA  Ca
(#)   (-)      (m)      (m)       (m)     (kg)  (m^3)  (m^2) (-)
1    Fixed    -150.0    0.0      -50.0   0     0      0    0
2    Coupled     0.0    0.0      -10.0   0     0      0    0
---------------------- LINES --------------------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)  (name)    (#)      (#)      (m)       (-)      (-)
1    chain     1        2        160.0     8        -
---------------------- OPTIONS -----------------------------------------
0.001     dtM
9.81      g
1025      rho
50        WtrDpth
0         TmaxIC
"""
END = "------------------------- need this line ----------------------------------\n"

# a two-direction spectrum of MoorDyn's documented form: omega re im [beta], from 0 rad/s
FREQUENCIES = """0.0 0.0 0.0
0.4 0.3 -0.2 0.0
0.6 -0.5 0.4 0.5
0.8 0.2 0.6 -0.3
1.0 0.1 0.05 0.0
"""

# water_grid.txt (3 header lines, then x, y, z: type 1 = list of coordinates)
GRID = """--------------------- MoorDyn Waves grid File ----------------------------------
List of grid points, in 3 blocks (x, y, z)
Each block starts with a 1 (a list of coordinates) and then the coordinates (m)
1
-60.0 0.0 30.0
1
-20.0 0.0 10.0
1
-50.0 -40.0 -30.0 -20.0 -10.0 -5.0 0.0
"""


def _folder(tmp_path, wave_kin, files, extra=""):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    path = tmp_path / "sys.dat"
    path.write_text(SYSTEM + f"{wave_kin}         WaveKin\n" + extra + END)
    return path


def _moordyn_kinematics(path, times, points):
    """MoorDyn's own sea of the file: elevation, velocity and acceleration at ``points`` at
    ``times`` (its integrator stepped to each time; GetWavesKin evaluates at that time)."""
    import moordyn
    fair = [0.0, 0.0, -10.0]
    eta, u, a = [], [], []
    with quiet_stdout():
        s = moordyn.Create(str(path))
        moordyn.SetVerbosity(s, moordyn.LEVEL_NONE)
        moordyn.Init(s, fair, [0.0, 0.0, 0.0])
        waves = moordyn.GetWaves(s)
        t = 0.0
        for t1 in times:
            if t1 > t:
                moordyn.Step(s, fair, [0.0, 0.0, 0.0], t, t1 - t)
                t = t1
            for p in points:
                U, Ud, zeta, _ = moordyn.GetWavesKin(waves, *p)
                eta.append(zeta)
                u.append(U)
                a.append(Ud)
        moordyn.Close(s)
    n = (len(times), len(points))
    return (np.array(eta).reshape(n), np.array(u).reshape(n + (3,)),
            np.array(a).reshape(n + (3,)))


def _ours(cfg, times, points):
    sea = cfg.environment.sea()
    ks = [sea.kinematics(np.asarray(points, float), t) for t in times]
    return (np.array([k.eta for k in ks]), np.array([k.u for k in ks]),
            np.array([k.a for k in ks]))


POINTS = [(-60.0, -20.0, -30.0), (0.0, 0.0, -10.0), (30.0, 10.0, -50.0), (-60.0, 0.0, -5.0)]


def test_wavekin_7_component_sea_matches_moordyn(tmp_path):
    """WaveKin 7: the components of wave_frequencies.txt (two directions) become a components
    sea whose elevation, velocity and acceleration at points across the water column equal
    MoorDyn's own summation of the same file (to 1e-5 of their amplitudes: MoorDyn's
    dispersion solution is good to about 7 digits); the 0 rad/s row is dropped."""
    path = _folder(tmp_path, 7, {"wave_frequencies.txt": FREQUENCIES})
    parsed = moordyn_file.parse(path.read_text(), "sys.dat", folder=tmp_path)
    w = parsed.config["environment"]["waves"]
    assert w["type"] == "components" and len(w["table"]) == 4
    cfg = config.from_dict(parsed.config)
    times = np.arange(0.0, 12.0 + 1e-9, 0.75)
    eta_md, u_md, a_md = _moordyn_kinematics(path, times, POINTS)
    eta, u, a = _ours(cfg, times, POINTS)
    assert np.ptp(eta_md) > 1.0                       # a sea, not still water
    np.testing.assert_allclose(eta, eta_md, atol=1e-5 * np.max(np.abs(eta_md)))
    np.testing.assert_allclose(u, u_md, atol=1e-5 * np.max(np.abs(u_md)))
    np.testing.assert_allclose(a, a_md, atol=1e-5 * np.max(np.abs(a_md)))


def test_wavekin_2_fft_grid_matches_moordyn_at_its_grid_points(tmp_path):
    """WaveKin 2: wave_frequencies.txt interpolated onto evenly spaced frequencies (MoorDyn's
    documented step) and MoorDyn's inverse-FFT convention; at MoorDyn's grid points and its
    grid's sample times (where its linear interpolation is exact) the two seas agree."""
    # uneven frequencies, binary-exact (MoorDyn's number of bins is floor(max / dw) + 1)
    uneven = "0.0 0.0 0.0\n0.5 0.3 -0.2\n0.875 -0.5 0.4\n1.0 0.2 0.6\n1.25 0.1 0.05\n"
    path = _folder(tmp_path, 2, {"wave_frequencies.txt": uneven, "water_grid.txt": GRID})
    parsed = moordyn_file.parse(path.read_text(), "sys.dat", folder=tmp_path)
    assert any("water_grid.txt" in m for m in parsed.warnings)
    table = parsed.config["environment"]["waves"]["table"]
    assert len(table) == 10                           # 0.125 rad/s spacing up to 1.25 rad/s
    cfg = config.from_dict(parsed.config)
    dw = 0.125
    dt_grid = 2.0 * math.pi / dw / (2 * 10)            # MoorDyn's IFFT sample spacing
    # the samples of one period but its last (there MoorDyn 2.7.2 returns the first sample's
    # value: its grid wraps around one sample early)
    times = dt_grid * np.arange(0, 19)
    points = [(-60.0, 0.0, -30.0), (0.0, -20.0, -10.0), (30.0, 10.0, -50.0), (-60.0, 10.0, -50.0)]
    eta_md, u_md, a_md = _moordyn_kinematics(path, times, points)
    eta, u, a = _ours(cfg, times, points)
    assert np.ptp(eta_md) > 0.5
    np.testing.assert_allclose(eta, eta_md, atol=1e-5 * np.max(np.abs(eta_md)))
    # the kinematics on the seabed, a grid level also after MoorDyn's Wheeler stretching (above
    # it MoorDyn interpolates linearly between its grid's z levels)
    bed = [2, 3]
    for ours, ref in ((u, u_md), (a, a_md)):
        np.testing.assert_allclose(ours[:, bed], ref[:, bed],
                                   atol=1e-5 * np.max(np.abs(ref[:, bed])))


def test_wavekin_3_elevation_record_matches_moordyn(tmp_path):
    """WaveKin 3: wave_elevation.txt (time elevation rows, sampled every 0.1 s) resampled at
    dtWave 0.2 s, components above 0.5 Hz dropped, travelling toward +x, as MoorDyn does: the
    elevation at MoorDyn's grid points and sample times, and the velocity on the seabed (a
    grid level also after its stretching), agree with MoorDyn."""
    t = np.arange(0.0, 60.0 + 1e-9, 0.1)
    eta = (1.5 * np.cos(2 * math.pi * t / 12.0 + 0.3) + 0.6 * np.sin(2 * math.pi * t / 7.5)
           + 0.05 * np.cos(2 * math.pi * 0.8 * t))      # the 0.8 Hz part is cut
    rec = "".join(f"{a:.6f} {b:.12f}\n" for a, b in zip(t, eta))
    path = _folder(tmp_path, 3, {"wave_elevation.txt": rec, "water_grid.txt": GRID},
                   "0.2       dtWave\n")
    cfg = config.load(path)
    assert cfg.environment.waves.type == "components"
    assert max(r[0] for r in cfg.environment.waves.table) <= 0.5
    times = 0.2 * np.arange(0, 200, 7)
    points = [(0.0, 0.0, -5.0), (-60.0, 0.0, -30.0), (30.0, 10.0, -50.0)]
    eta_md, u_md, _ = _moordyn_kinematics(path, times, points)
    eta_ours, u, _ = _ours(cfg, times, points)
    assert np.ptp(eta_md) > 2.0
    np.testing.assert_allclose(eta_ours, eta_md, atol=1e-5 * np.max(np.abs(eta_md)))
    np.testing.assert_allclose(u[:, 2], u_md[:, 2], atol=1e-5 * np.max(np.abs(u_md[:, 2])))
    # convert carries the sea into the YAML config
    yml = tmp_path / "sys.yaml"
    assert cli.main(["convert", str(path), "--output", str(yml)]) == 0
    assert config.load(yml).environment.waves == cfg.environment.waves


@pytest.mark.parametrize("value,files,message", [
    ("4", {}, "sys.dat:22: option WaveKin = 4: is not implemented in MoorDyn either"),
    ("9", {}, "sys.dat:22: option WaveKin = 9: is not a MoorDyn wave option (0 to 7)"),
    ("7", {}, "sys.dat:22: option WaveKin = 7: wave_frequencies.txt: cannot read"),
    ("7", {"wave_frequencies.txt": "0.0 0 0\n0.5 0.2 x\n"},
     "sys.dat:22: option WaveKin = 7: wave_frequencies.txt:2: expected numbers, got '0.5 0.2 x'"),
    ("7", {"wave_frequencies.txt": "0.1 0 0\n0.5 0.2 0.1\n"},
     "sys.dat:22: option WaveKin = 7: wave_frequencies.txt:1: the first frequency must be 0"),
    ("7", {"wave_frequencies.txt": "0.0 0 0\n0.5 0.2 0.1 30\n"},
     "sys.dat:22: option WaveKin = 7: wave_frequencies.txt:2: direction 30.0 rad is outside"),
    ("3", {"wave_elevation.txt": "0 0\n1 0.5\n0.5 0.2\n"},
     "sys.dat:22: option WaveKin = 3: wave_elevation.txt:3: time 0.5 s not after 1.0 s"),
])
def test_wave_files_errors_name_option_file_and_line(tmp_path, value, files, message):
    path = _folder(tmp_path, value, files)
    with pytest.raises(moordyn_file.MoorDynFileError) as exc:
        moordyn_file.parse(path.read_text(), "sys.dat", folder=tmp_path)
    assert str(exc.value).startswith(message)


def test_components_sea_in_yaml():
    """environment.waves type components: rows [frequency Hz, amplitude m, direction deg,
    phase deg] of eta = a cos(k x' - 2 pi f t + phase); a bad row names its index."""
    d = {"type": "components", "table": [[0.1, 1.0, 0.0, 30.0], [0.2, 0.5, 90.0, 0.0]]}
    w = config.waves_from_dict(d, 200.0, None)
    sea = config.Environment(depth=200.0, waves=w).sea()
    k = sea.k
    x, y, t = 40.0, -25.0, 3.0
    expected = (1.0 * math.cos(k[0] * x - 2 * math.pi * 0.1 * t + math.radians(30.0))
                + 0.5 * math.cos(k[1] * y - 2 * math.pi * 0.2 * t))
    eta = sea.elevation(np.array([x]), np.array([y]), t)[0]
    assert eta == pytest.approx(expected, abs=1e-12)
    bad = {"type": "components", "table": [[0.1, 1.0, 0.0, 30.0], [0.0, 0.5, 0.0, 0.0]]}
    with pytest.raises(config.ConfigError, match=r"environment.waves.table\[1\]: frequency"):
        config.waves_from_dict(bad, 200.0, None)


# a taut vertical tether (0.5 % strain) from the seabed to 0.2 m below the surface, in 100 m of
# water, in MoorDyn's documented Currents 1 profile format: linear shear from 0 at the seabed to
# 1 m/s at the surface
TETHER = """--------------------- MoorDyn Input File ------------------------------------
taut tether in a sheared current
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI    Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)   (N-m^2) (-)    (-)    (-)     (-)
tether     0.1     40.0       1.0E8      -0.8        0     1.2    1.0    0.0     0.0
---------------------- POINTS --------------------------------
ID  Attachment  X        Y         Z      Mass  Volume  CdA  Ca
(#)   (-)      (m)      (m)       (m)     (kg)  (m^3)  (m^2) (-)
1    Fixed      0.0      0.0    -100.0   0     0      0    0
2    Vessel     0.0      0.0      -0.2   0     0      0    0
---------------------- LINES --------------------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)  (name)    (#)      (#)      (m)       (-)      (-)
1    tether    1        2        99.30348  20       -
---------------------- OPTIONS -----------------------------------------
0.001     dtM
9.81      g
1025      rho
100       WtrDpth
0         TmaxIC
1         Currents
------------------------- need this line ----------------------------------
"""
SHEAR = """--------------------- MoorDyn steady currents File ----------------------------------
Tabulated file with the water currents components
z (m), ux (m/s), uy (m/s), uz (m/s)
-100.0 0.0 0 0
0.0 1.0 0 0
"""


def test_currents_1_steady_offset_matches_moordyn(tmp_path):
    """Currents 1 on a taut tether: the steady horizontal pull on the top point and the
    deflection of the line against MoorDyn running the same file (its dynamics, 40 s from
    rest, until the drag has settled the line: the last 5 s vary by < 1e-6). Within 1 %: the
    codes differ by the tether's strain, 0.5 %, since the drag here acts on the stretched
    length (thesis eqs. 4.9-4.10, as the analytic string of test_waves_loads) and on the
    unstretched one in MoorDyn."""
    import moordyn
    from mooring_ros.core.kinematics import Pose
    from mooring_ros.core.system import MooringSystem
    (tmp_path / "current_profile.txt").write_text(SHEAR)
    path = tmp_path / "tether.dat"
    path.write_text(TETHER)
    cfg = config.load(path)
    system = MooringSystem(cfg)
    for t in np.arange(0.0, 40.0 + 1e-9, 0.5):
        out = system.step(t, Pose())
    top = [0.0, 0.0, -0.2]
    pull = []
    with quiet_stdout():
        s = moordyn.Create(str(path))
        moordyn.SetVerbosity(s, moordyn.LEVEL_NONE)
        moordyn.Init(s, top, [0.0, 0.0, 0.0])
        t = 0.0
        for _ in range(400):
            pull.append(moordyn.Step(s, top, [0.0, 0.0, 0.0], t, 0.1)[0])
            t += 0.1
        line = moordyn.GetLine(s, 1)
        nodes = np.array([moordyn.GetLineNodePos(line, i) for i in range(21)])
        moordyn.Close(s)
    pull = np.array(pull)
    print(f"top pull: mooring_ros {out.fairlead_force[0, 0]:.2f} N, MoorDyn {pull[-1]:.2f} N; "
          f"largest deflection {np.max(out.nodes[:, 0]):.5f} m, {np.max(nodes[:, 0]):.5f} m")
    assert np.ptp(pull[-50:]) < 1e-6 * abs(pull[-1])             # MoorDyn has settled
    assert pull[-1] > 1000.0                                       # the current does pull
    assert out.fairlead_force[0, 0] == pytest.approx(pull[-1], rel=0.01)
    x = out.nodes[:, 0]
    assert np.max(np.abs(x - nodes[:, 0])) < 0.01 * np.max(nodes[:, 0])


def test_wavekin_with_currents_1_warns_about_the_stretched_current(tmp_path):
    """WaveKin 7 with Currents 1: both are read; the one modelling difference (where the current
    is evaluated under the waves) is warned about."""
    (tmp_path / "current_profile.txt").write_text(SHEAR.replace("-100.0", "-50.0"))
    path = _folder(tmp_path, 7, {"wave_frequencies.txt": FREQUENCIES}, "1         Currents\n")
    parsed = moordyn_file.parse(path.read_text(), "sys.dat", folder=tmp_path)
    env = config.from_dict(parsed.config).environment
    assert env.waves.type == "components" and len(env.current_profile) == 2
    assert any("Wheeler-stretched" in w for w in parsed.warnings)
