"""MoorDyn v2 input files: parsing (files written here in MoorDyn's documented format), the unit
conventions checked against MoorDyn itself running the same file, errors with line numbers, and
``mooring_ros convert`` both ways."""
import math

import numpy as np
import pytest
import yaml

from mooring_ros import cli
from mooring_ros.core import config, moordyn_file
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.start_up import StartUp
from mooring_ros.core.system import MooringSystem
from support.moordyn_runner import run_moordyn_file

# Three OC4-like chain lines in 200 m of water (MoorDyn's v2 layout, comment characters !, #, %)
OC4 = """--------------------- MoorDyn Input File ------------------------------------
Three catenary chains   ! free-form front matter
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI    Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)   (N-m^2) (-)    (-)    (-)     (-)
chain      0.0766  113.35     7.536E8    -0.8        0     2.0    0.8    0.4     0.0
---------------------- POINTS --------------------------------
ID  Attachment  X        Y         Z      Mass  Volume  CdA  Ca
(#)   (-)      (m)      (m)       (m)     (kg)  (m^3)  (m^2) (-)
1    Fixed    418.8    725.383   -200.0  0     0      0    0
2    Fixed   -837.6      0.0     -200.0  0     0      0    0
3    Fixed    418.8   -725.383   -200.0  0     0      0    0
4    Vessel    20.434   35.393    -14.0  0     0      0    0   ! fairleads
5    Vessel   -40.868    0.0      -14.0  0     0      0    0
6    Vessel    20.434  -35.393    -14.0  0     0      0    0
---------------------- LINES --------------------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)  (name)    (#)      (#)      (m)       (-)      (-)
1    chain     1        4        835.5     40       p
2    chain     2        5        835.5     40       -      % no outputs
3    chain     3        6        835.5     40       -
---------------------- OPTIONS -----------------------------------------
2         writeLog
0.0005    dtM
RK4       tScheme
9.81      g
1025      rho
200       WtrDpth
3e6       kBot
3e5       cBot
1.0       dtIC
60        TmaxIC
4.0       CdScaleIC
0.0005    threshIC
------------------------- OUTPUTS -----------------------------------------
FairTen1
FairTen2
AnchTen1
END
------------------------- need this line ----------------------------------
"""

# The same system in MoorDyn v1's layout, with the legacy CONNECTION header
LEGACY = """MoorDyn input file...
v1 layout
---------------------- LINE DICTIONARY ---------------------------------------
LineType  Diam    MassDenInAir    EA        BA/-zeta    Can   Cat   Cdn   Cdt
(-)       (m)       (kg/m)        (N)       (N-s/-)     (-)   (-)   (-)   (-)
chain     0.0766    113.35       7.536E8    -0.8        0.8   0.0   2.0   0.4
---------------------- CONNECTION PROPERTIES ----------------------------------
Node   Type     X        Y        Z       M     V     FX   FY   FZ   CdA   CA
(-)    (-)     (m)      (m)      (m)     (kg)  (m^3) (kN) (kN) (kN) (m^2) (-)
! a comment line, then a blank one (read here; MoorDyn 2.7.2 itself refuses both in tables)

1      Fix    418.8    725.383  -200.0   0     0     0    0    0    0     0
2      Vessel  20.434   35.393   -14.0   0     0     0    0    0    0     0
3      Connect 200.0   300.0    -150.0  50    0.01   0    0    0    1.0   1.0
---------------------- LINE PROPERTIES ----------------------------------------
Line   LineType  UnstrLen  NumSegs  NodeAnch  NodeFair  Flags/Outputs
(-)    (-)       (m)       (-)      (-)       (-)       (-)
1      chain     400       20       1         3         p
2      chain     435.5     20       3         2         p
---------------------- SOLVER OPTIONS -----------------------------------------
0.001    dtM
1025     rhoW
9.81     g
200      WtrDpth
3.0e6    kb
3.0e5    cb
---------------------- OUTPUTS ------------------------------------------------
FairTen1
END
"""


def _write(tmp_path, text, name="sys.dat"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_v2_file_maps_with_moordyn_conventions():
    parsed = moordyn_file.parse(OC4, "oc4.dat")
    # every option is used or named: writeLog (logging) is warned about; the initial-condition
    # options are the start-up's (the relaxation where the Newton equilibrium fails)
    assert [w.split(":")[1] + w.split("=")[0].split("option")[1] for w in parsed.warnings] == \
        ["23 writeLog "]
    cfg = config.from_dict(parsed.config)
    assert cfg.start_up == StartUp(method="equilibrium", relaxation="stationary", tmax=60.0,
                                   threshold=0.0005, dt=1.0, cd_scale=4.0)
    assert cfg.seabed.contact == "surface"
    assert [ln.name for ln in cfg.lines] == ["line1", "line2", "line3"]
    ln = cfg.lines[1]
    assert (ln.end_a, ln.end_b) == ("point2", "point5")
    assert ln.anchor == (-837.6, 0.0, -200.0) and ln.fairlead == (-40.868, 0.0, -14.0)
    assert ln.length == 835.5 and ln.segments == 40
    lt = cfg.line_types["chain"]
    assert (lt.mass_per_length, lt.EA, lt.diameter, lt.Cdn, lt.Cmn) == \
        (113.35, 7.536e8, 0.0766, 2.0, 0.8)
    assert lt.Cdt == pytest.approx(math.pi * 0.4)          # CdAx is on the surface pi d l
    assert lt.rho_c == pytest.approx(113.35 / (math.pi * 0.0766 ** 2 / 4))  # volume-equivalent
    assert lt.damping_ratio == pytest.approx(0.4)           # MoorDyn's zeta is twice ours
    assert (cfg.seabed.stiffness_per_area, cfg.seabed.damping_per_area) == (3e6, 3e5)
    assert (cfg.environment.g, cfg.environment.rho_w, cfg.environment.depth) == \
        (9.81, 1025.0, 200.0)
    assert (cfg.solver.dt, cfg.solver.integrator) == (0.0005, "rk4")
    assert cfg.outputs == ("FAIRTEN1", "FAIRTEN2", "ANCHTEN1")
    assert not cfg.is_network


def test_legacy_connection_header_and_v1_columns():
    parsed = moordyn_file.parse(LEGACY, "legacy.dat")
    cfg = config.from_dict(parsed.config)
    lt = cfg.line_types["chain"]
    assert (lt.Cdn, lt.Cmn, lt.Cdt) == (2.0, 0.8, pytest.approx(math.pi * 0.4))
    p3 = cfg.point("point3")
    assert (p3.kind, p3.position, p3.mass, p3.volume, p3.CdA, p3.Ca) == \
        ("free", (200.0, 300.0, -150.0), 50.0, 0.01, 1.0, 1.0)
    assert [(ln.end_a, ln.end_b, ln.length) for ln in cfg.lines] == \
        [("point1", "point3", 400.0), ("point3", "point2", 435.5)]
    assert cfg.point("point2").kind == "body" and cfg.point("point2").body == "platform"
    assert cfg.seabed.stiffness_per_area == 3e6 and cfg.environment.rho_w == 1025.0
    assert cfg.is_network


def test_damping_ratio_convention_is_moordyns(tmp_path):
    """A negative BA read here gives the internal damping MoorDyn gives it: MoorDyn running the
    file with BA = -zeta and with the explicit BA (N s) this reader derives agree to 1e-9."""
    cfg = config.from_dict(moordyn_file.parse(OC4, "oc4.dat").config)
    ln = cfg.lines[0]
    BA = ln.type.rayleigh_beta(ln.length / ln.segments) * ln.type.EA
    a = _write(tmp_path, OC4.replace("7.536E8    -0.8", "7.536E8    -0.8"), "a.dat")
    b = _write(tmp_path, OC4.replace("7.536E8    -0.8", f"7.536E8    {BA:.12g}"), "b.dat")
    fair = np.array([[20.434, 35.393, -14.0], [-40.868, 0.0, -14.0], [20.434, -35.393, -14.0]])

    def coupled(t):   # a 2 m surge at 0.1 Hz
        s = 2.0 * math.sin(2 * math.pi * 0.1 * t)
        sd = 2.0 * 2 * math.pi * 0.1 * math.cos(2 * math.pi * 0.1 * t)
        return fair + [s, 0, 0], np.tile([sd, 0, 0], (3, 1))

    times = np.arange(0, 3.0 + 1e-9, 0.05)
    fa, _ = run_moordyn_file(a, coupled, times, 3)
    fb, _ = run_moordyn_file(b, coupled, times, 3)
    assert np.max(np.abs(fa - fb)) / np.max(fa) < 1e-9
    assert np.max(np.abs(fa[1:] - fa[0])) > 1e3     # the motion does load the lines


# MoorDyn's documented example of Currents 1 (docs/waterkinematics.rst, "Example
# current_profile.txt file"): the current at (10, -6, -5.5) is (0.65, 0, 0), and below z = -10 it
# is held at 1.25 m/s
CURRENT_PROFILE = """--------------------- MoorDyn steady currents File ----------------------------------
Tabulated file with the water currents components
z (m), ux (m/s), uy (m/s), uz (m/s)
-10.0 1.25 0 0
-9.0 1.1 0 0
-8.0 0.9 0 0
-7.0 0.8 0 0
-6.0 0.7 0 0
-5.0 0.6 0 0
-4.0 0.4 0 0
-3.0 0.3 0 0
-2.0 0.1 0 0
-1.0 0.0 0 0
0.0 0.0 0 0
"""


def test_currents_1_reads_the_steady_profile_next_to_the_file(tmp_path):
    """Currents 1: current_profile.txt of the file's folder becomes environment.current's
    profile, with MoorDyn's interpolation (the values of MoorDyn's documented example); the
    lines then hang in it (the profile evaluated at the nodes)."""
    (tmp_path / "current_profile.txt").write_text(CURRENT_PROFILE)
    path = _write(tmp_path, OC4.replace("3e6       kBot", "3e6       kBot\n1         Currents"))
    cfg = config.load(path)
    assert len(cfg.environment.current_profile) == 11
    system = MooringSystem(cfg)
    u = system.sea.current(np.array([-5.5, -150.0, -0.5]))
    np.testing.assert_allclose(u, [[0.65, 0, 0], [1.25, 0, 0], [0.0, 0, 0]], atol=1e-12)
    system.step(0.0, Pose())
    L = system.lines
    np.testing.assert_allclose(L.fluid_U, system.sea.current(system.r[:, 2]), atol=1e-12)
    # convert carries it into the YAML config
    yml = tmp_path / "sys.yaml"
    assert cli.main(["convert", str(path), "--output", str(yml)]) == 0
    assert config.load(yml).environment.current_profile == cfg.environment.current_profile
    (tmp_path / "current_profile.txt").write_text(CURRENT_PROFILE.replace("-7.0 0.8", "-7.0 x"))
    with pytest.raises(moordyn_file.MoorDynFileError,
                       match="current_profile.txt:7: expected four numbers z ux uy uz"):
        config.load(path)
    (tmp_path / "current_profile.txt").unlink()
    with pytest.raises(moordyn_file.MoorDynFileError,
                       match=r"sys.dat:30: option Currents = 1: cannot read .*current_profile"):
        config.load(path)


def test_wavekin_1_takes_the_sea_of_a_yaml_overlay(tmp_path, caplog):
    """WaveKin 1 (the caller sets the kinematics): accepted with a warning; the caller's sea is
    environment.waves of an overlay."""
    path = _write(tmp_path, OC4.replace("3e6       kBot", "3e6       kBot\n1         WaveKin"))
    parsed = moordyn_file.parse(path.read_text(), "sys.dat", folder=tmp_path)
    assert any("WaveKin = 1" in w and "environment.waves" in w for w in parsed.warnings)
    assert not config.from_dict(parsed.config).environment.sea().has_waves
    ov = tmp_path / "overlay.yaml"
    ov.write_text("moordyn_file: sys.dat\nenvironment:\n  waves: {type: regular, height: 4, "
                  "period: 9}\n")
    sea = config.load(ov).environment.sea()
    assert sea.has_waves and sea.components.amplitude[0] == 2.0


def test_static_tensions_match_moordyn_on_the_same_file(tmp_path):
    """Static end-segment tensions at end B and end A (MoorDyn's API GetLineFairTen and
    |GetLineNodeTen(l, 0)|) of every line within 1 % of MoorDyn
    running the same file (MoorDyn's initial-condition solve, TmaxIC 60 s, threshIC 5e-4; here
    the Newton statics of the discretised lines)."""
    path = _write(tmp_path, OC4)
    system = MooringSystem(config.load(path))
    out = system.step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0))
    fair = np.array([system.cfg.point(f"point{i}").position for i in (4, 5, 6)])
    md_fair, md_anch = run_moordyn_file(path, lambda t: (fair, np.zeros_like(fair)), [0.0], 3)
    np.testing.assert_allclose(out.fairlead_tension, md_fair[0], rtol=0.01)
    np.testing.assert_allclose(out.anchor_tension, md_anch[0], rtol=0.01)


@pytest.mark.parametrize("edit,message", [
    (("7.536E8    -0.8", "7.536E8|5e8|0.4 -0.8"), "oc4.dat:6: line type 'chain' EA "
     "'7.536E8|5e8|0.4': the dynamic stiffness at no load alphaMBL must exceed the static EAs"),
    (("2.0    0.8    0.4", "2.0    0.8    x"), "oc4.dat:6: line type 'chain' CdAx: expected a "
     "number, got 'x'"),
    (("4    Vessel", "4    Rubber"), "oc4.dat:13: point 4: unknown attachment 'Rubber'"),
    (("1    chain     1        4", "1    wire      1        4"),
     "oc4.dat:19: line 1 LineType: unknown line type 'wire' (defined: chain)"),
    (("1    chain     1        4", "1    chain     1        9"),
     "oc4.dat:19: line 1 AttachB: no point with ID 9"),
    (("1    chain     1        4", "1    chain     1        R1A"),
     "oc4.dat:19: line 1 AttachB 'R1A': no rod with that ID (the file has no RODS)"),
    (("200       WtrDpth", "bathy.txt WtrDpth"),
     "oc4.dat:28: option WtrDpth = bathy.txt: the file is read from the input file's folder, "
     "which is not known here"),
    (("3e6       kBot", "3e6 kBot\n3 WaveKin"), "oc4.dat:30: option WaveKin = 3: its files are "
     "read from the input file's folder, which is not known here"),
    (("3e6       kBot", "3e6 kBot\n5 WaveKin"), "oc4.dat:30: option WaveKin = 5: is not "
     "implemented in MoorDyn either"),
    (("3e6       kBot", "3e6 kBot\n2 Currents"), "oc4.dat:30: option Currents = 2: only 0 and 1"),
    (("3e6       kBot", "3e6 kBot\n1 Currents"), "oc4.dat:30: option Currents = 1: "
     "current_profile.txt is read from the input file's folder, which is not known here"),
    (("40       p", "40.5       p"), "oc4.dat:19: line 1 NumSegs: expected an integer, got "
     "'40.5'"),
])
def test_malformed_files_name_the_line(edit, message):
    with pytest.raises(moordyn_file.MoorDynFileError) as exc:
        moordyn_file.parse(OC4.replace(*edit), "oc4.dat")
    assert str(exc.value).startswith(message)


RODS = """---------------------- RODS ----------------------------------------
ID   RodType  Attachment  Xa    Ya    Za    Xb    Yb    Zb   NumSegs  RodOutputs
(#)  (name)   (word/ID)   (m)   (m)   (m)   (m)   (m)   (m)  (-)       (-)
1    Can      Fixed       0     0     -10   0     0     -5   8         p
"""
BODIES = """---------------------- BODIES ---------------------------------------
ID   Attachment  X0  Y0  Z0  r0  p0  y0  Mass  CG*  I*  Volume  CdA*  Ca*
(#)  (word)      (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)
1    Free        0   0   0   0   0   0   1e6   0    0   1000    0     0
"""


@pytest.mark.parametrize("section,message", [
    (RODS, "oc4.dat:10: section 'RODS' (line 7): rods are simulated by `mooring_ros simulate "
     "FILE.dat` only (mooring_ros.core.rigid, with lines mooring_ros.core.rigid_lines); not "
     "supported here yet"),
    (BODIES, "oc4.dat:10: section BODIES (line 7): body 1 has attachment 'Free': bodies with "
     "their own dynamics are simulated by `mooring_ros simulate FILE.dat` only (mooring_ros."
     "core.rigid, with lines mooring_ros.core.rigid_lines); not supported here yet"),
])
def test_unsupported_sections_are_refused_with_section_and_line(section, message):
    text = OC4.replace("---------------------- POINTS", section + "---------------------- POINTS")
    with pytest.raises(moordyn_file.MoorDynFileError) as exc:
        moordyn_file.parse(text, "oc4.dat")
    assert str(exc.value) == message


OPENFAST = "\n".join(ln for ln in OC4.splitlines()
                     if not ln.split()[1:2] in (["g"], ["rho"], ["WtrDpth"]))


@pytest.mark.parametrize("given", [{}, {"g": 9.80665}, {"g": 9.81, "rho_w": 1000.0}])
def test_openfast_file_takes_moordyns_defaults_and_requires_the_depth(given):
    """A file without g, rho and WtrDpth (written for OpenFAST): g and rho take MoorDyn's
    defaults (9.80665, 1025) with a note naming each, unless given; the depth has no default
    (MoorDyn-C's 0 is no sea) and is refused, naming it."""
    with pytest.raises(moordyn_file.MoorDynFileError) as exc:
        moordyn_file.parse(OPENFAST, "of.dat", environment=given)
    assert "of.dat: no water depth (WtrDpth) in OPTIONS" in str(exc.value)
    assert "--water-depth" in str(exc.value)
    parsed = moordyn_file.parse(OPENFAST, "of.dat", environment=dict(given, depth=200.0))
    env = parsed.config["environment"]
    assert env["g"] == given.get("g", 9.80665) and env["rho_w"] == given.get("rho_w", 1025.0)
    notes = [w for w in parsed.warnings if "MoorDyn's default" in w]
    assert len(notes) == 2 - len(given)
    if not given:
        assert notes == ["of.dat: no gravity (g) in OPTIONS: MoorDyn's default 9.80665 (give "
                         "it with --gravity or environment.g)",
                         "of.dat: no water density (rho) in OPTIONS: MoorDyn's default 1025 "
                         "(give it with --water-density or environment.rho_w)"]


@pytest.mark.parametrize("option, message", [
    ("abc       threshIC", "oc4.dat:34: threshIC: "),
    ("-1        TmaxIC", "oc4.dat:34: TmaxIC: "),
    ("2         ICgenDynamic", "oc4.dat:34: ICgenDynamic '2': must be 0 or 1"),
    ("x         dtOut", "oc4.dat:34: dtOut: ")])
def test_start_up_and_output_options_are_checked_with_file_and_line(option, message):
    with pytest.raises(moordyn_file.MoorDynFileError, match=message):
        moordyn_file.parse(OC4.replace("0.0005    threshIC", option), "oc4.dat")


def test_dt_out_sets_the_output_interval(tmp_path):
    """dtOut 0.05 makes simulate write every 0.05 s (the harmonic motion's output interval);
    --output-dt overrides it; dtOut 0 (every coupling step) leaves simulate's default."""
    dat = _write(tmp_path, OC4.replace("2         writeLog", "0.05      dtOut"))
    assert config.load(dat).output_dt == 0.05
    out = tmp_path / "o.csv"
    assert cli.main(["simulate", str(dat), "--duration", "0.2", "--harmonic", "surge", "1",
                     "10", "--output", str(out), "--quiet"]) == 0
    t = [float(ln.split(",")[0]) for ln in out.read_text().splitlines()[1:]]
    assert t == pytest.approx([0.0, 0.05, 0.1, 0.15, 0.2])
    assert cli.main(["simulate", str(dat), "--duration", "0.2", "--harmonic", "surge", "1",
                     "10", "--output-dt", "0.1", "--output", str(out), "--quiet"]) == 0
    assert len(out.read_text().splitlines()) == 4


def test_environment_from_command_line_and_overlay(tmp_path, capsys):
    dat = _write(tmp_path, OPENFAST, "of.dat")
    out = tmp_path / "out.csv"
    assert cli.main(["simulate", str(dat), "--duration", "0.02", "--output", str(out),
                     "--quiet"]) == 2
    assert "no water depth (WtrDpth) in OPTIONS" in capsys.readouterr().err
    assert cli.main(["simulate", str(dat), "--duration", "0.02", "--output", str(out),
                     "--quiet", "--gravity", "9.80665", "--water-density", "1025",
                     "--water-depth", "200"]) == 0
    header = out.read_text().splitlines()[0].split(",")
    assert header[:3] == ["time", "line1.fairlead_tension", "line1.anchor_tension"]
    ov = tmp_path / "overlay.yaml"
    ov.write_text(yaml.safe_dump({"moordyn_file": "of.dat", "name": "hywind_like",
                                  "environment": {"g": 9.80665, "rho_w": 1025.0,
                                                  "depth": 200.0}}))
    cfg = config.load(ov)
    assert cfg.name == "hywind_like" and cfg.environment.g == 9.80665
    assert cfg.environment.depth == 200.0 and len(cfg.lines) == 3


def test_convert_round_trip(tmp_path, capsys):
    dat = _write(tmp_path, OC4)
    yml, back = tmp_path / "sys.yaml", tmp_path / "back.dat"
    assert cli.main(["convert", str(dat), "--output", str(yml)]) == 0
    assert cli.main(["convert", str(yml), "--output", str(back)]) == 0
    a, b, c = config.load(dat), config.load(yml), config.load(back)
    assert a.lines == b.lines and a.points == b.points and a.seabed == b.seabed
    assert a.environment == b.environment
    for la, lc in zip(a.lines, c.lines):
        assert (la.name, la.end_a, la.end_b, la.length, la.segments) == \
            (lc.name, lc.end_a, lc.end_b, lc.length, lc.segments)
        assert la.type.damping_ratio == pytest.approx(lc.type.damping_ratio)
        assert la.type.Cdt == pytest.approx(lc.type.Cdt)
    assert c.points == a.points and c.seabed == a.seabed and c.outputs == a.outputs


def test_convert_errors_exit_2(tmp_path, capsys):
    bad = _write(tmp_path, OC4.replace("4    Vessel", "4    Rubber"))
    assert cli.main(["convert", str(bad), "--output", str(tmp_path / "x.yaml")]) == 2
    assert "sys.dat:13: point 4: unknown attachment 'Rubber'" in capsys.readouterr().err
    assert not (tmp_path / "x.yaml").exists()


def test_seabed_options_left_out_are_moordyns_defaults(tmp_path):
    """MoorDyn's seabed is always there (input file documentation, Options: kBot 3.0e6 Pa/m,
    cBot 3.0e5 Pa s/m when not given): a file without kBot or cBot gets that seabed, one with
    only kBot gets MoorDyn's cBot with it, kBot 0 is no seabed, and an overlay's `seabed: none`
    removes the file's seabed."""
    bare = OC4.replace("3e6       kBot\n", "").replace("3e5       cBot\n", "")
    for text, expect in ((bare, (3e6, 3e5)), (OC4.replace("3e5       cBot\n", ""), (3e6, 3e5)),
                         (OC4.replace("3e6       kBot", "1e6       kBot"), (1e6, 3e5)),
                         (OC4.replace("3e6       kBot", "0         kBot"), (0.0, 3e5))):
        cfg = config.from_dict(moordyn_file.parse(text, "sys.dat").config)
        assert (cfg.seabed.stiffness_per_area, cfg.seabed.damping_per_area) == expect
        assert cfg.seabed.stiffness == 0.0 and not cfg.seabed.has_friction
    assert not config.from_dict(moordyn_file.parse(
        OC4.replace("3e6       kBot", "0         kBot"), "sys.dat").config).seabed.has_contact
    _write(tmp_path, OC4)
    ov = tmp_path / "overlay.yaml"
    ov.write_text("moordyn_file: sys.dat\nseabed: none\n")
    assert config.load(ov).seabed == config.Seabed()
    ov.write_text("moordyn_file: sys.dat\nseabed: {stiffness_per_area: 5.0e+6}\n")
    sb = config.load(ov).seabed
    assert (sb.stiffness_per_area, sb.damping_per_area) == (5e6, 3e5)
