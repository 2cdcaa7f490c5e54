"""Start-ups as MoorDyn offers them (start_up, core/start_up.py): the Newton equilibrium by
default, MoorDyn's relaxation where it fails or where asked, MoorDyn's unrelaxed start
(TmaxIC 0); the MoorDyn initial-condition options that choose them. Closed forms on
test/moordyn_cases/doubled_line.dat (a 120 m chain lying doubled on a frictionless bed) and
MoorDyn-C 2.7.2 on the same file (slow)."""
import numpy as np
import pytest
import yaml

from mooring_ros.core import config, moordyn_file
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.start_up import StartUp
from mooring_ros.core.system import MooringSystem
from support import CONFIG_DIR, ROOT, cli_main

DOUBLED = ROOT / "test" / "moordyn_cases" / "doubled_line.dat"
W = 100.0 * 9.81 - 1025.0 * np.pi * 0.1 ** 2 / 4 * 9.81     # wet weight, N/m (902.03)
H = 45.0                                                   # fairlead height above the bed, m


def _start(cfg, reports=None):
    system = MooringSystem(cfg)
    if reports is not None:
        system.set_start_reporter(reports.append)
    out = system.step(0.0, Pose.from_euler(*cfg.initial_pose))    # (the Vessel point: a body)
    return system, out


def _net_end_forces(system):
    """MoorDyn's output-file FAIRTEN and ANCHTEN: |net force| on the end nodes."""
    F = system.net_forces()
    rows = system.line_nodes(0)
    return float(np.linalg.norm(F[rows.stop - 1])), float(np.linalg.norm(F[rows.start]))


def test_moordyn_initial_condition_options_choose_the_start(tmp_path):
    cfg = config.load(DOUBLED)
    assert cfg.start_up == StartUp(method="equilibrium", relaxation="dynamic", tmax=300.0,
                                   threshold=1e-5, dt=1.0, cd_scale=5.0)
    text = DOUBLED.read_text()
    parsed = moordyn_file.parse(text.replace("300       TmaxIC", "0 TmaxIC")
                                .replace("1         ICgenDynamic\n", ""), "d.dat")
    assert config.from_dict(parsed.config).start_up == StartUp(
        method="unrelaxed", relaxation="stationary", threshold=1e-5, cd_scale=5.0)
    assert not any("IC" in w for w in parsed.warnings)      # they take effect now
    with pytest.raises(moordyn_file.MoorDynFileError,
                       match=r"d.dat:28: threshIC: expected a number, got 'abc'"):
        moordyn_file.parse(text.replace("1e-5      threshIC", "abc threshIC"), "d.dat")


def test_convert_carries_the_start_both_ways(tmp_path):
    yml, back = tmp_path / "d.yaml", tmp_path / "d.dat"
    assert cli_main("convert", DOUBLED, "--output", yml) == 0
    assert yaml.safe_load(yml.read_text())["start_up"]["relaxation"] == "dynamic"
    assert cli_main("convert", yml, "--output", back) == 0
    assert config.load(back).start_up == config.load(DOUBLED).start_up
    unrelaxed = yaml.safe_load(yml.read_text())
    unrelaxed["start_up"]["method"] = "unrelaxed"
    yml.write_text(yaml.safe_dump(unrelaxed))
    assert cli_main("convert", yml, "--output", back) == 0
    assert "0 TmaxIC" in back.read_text()
    assert config.load(back).start_up.method == "unrelaxed"


def test_yaml_start_up_is_checked_naming_the_field():
    data = yaml.safe_load((CONFIG_DIR / "ecn_conf1.yaml").read_text())
    assert config.from_dict(data).start_up == StartUp()
    for key, value, message in (("method", "newton", "start_up.method: must be one of "
                                 "equilibrium, relaxation, unrelaxed, got 'newton'"),
                                ("threshold", "abc", "start_up.threshold: expected a number"),
                                ("cd_scale", 0, "start_up.cd_scale: must be between"),
                                ("speed", 1, "start_up.speed: unknown key")):
        with pytest.raises(config.ConfigError, match=message):
            config.from_dict(dict(data, start_up={key: value}))


def test_unrelaxed_start_is_the_straight_chord_at_rest():
    """TmaxIC 0 on the doubled line: no catenary reaches (the line is longer than span plus
    height), so MoorDyn's initial profile is the chord A-B, nodes evenly spaced, all segments
    slack: each end carries only its node's half-segment wet weight, W l / 2 = 1,353 N."""
    reports = []
    system, out = _start(config.load(DOUBLED).with_start_up(method="unrelaxed"), reports)
    chord = np.linspace([0.0, 0.0, -50.0], [20.0, 0.0, -5.0], 41)
    np.testing.assert_allclose(out.nodes, chord, atol=1e-12)
    fair, anch = _net_end_forces(system)
    assert fair == pytest.approx(W * 1.5, rel=1e-9) and anch == pytest.approx(W * 1.5, rel=1e-9)
    assert np.all(system.node_velocities() == 0.0)
    assert reports == [system.start_report] and "unrelaxed start (TmaxIC 0)" in reports[0]


def test_converged_equilibrium_says_it_with_its_residual():
    """The default start says itself too, once, with how far from rest it is: the largest
    free-node acceleration at rest, tiny against g (Newton's tolerance is 1e-8 of a node's
    weight; without the seabed friction, which the start does not preload); a quasi-static run
    (catenaries at every step) has no start to say."""
    reports = []
    cfg = config.load(DOUBLED)
    text = DOUBLED.read_text().replace("120.0     40", "55.0      20")     # a plain catenary
    short = config.from_dict(moordyn_file.parse(text, "short.dat").config)
    system, _ = _start(short, reports)
    assert cfg.start_up.method == "equilibrium" and reports == [system.start_report]
    head = ("start: the static equilibrium (Newton-Raphson from each line's catenary) "
            "converged: largest node acceleration at rest ")
    assert reports[0].startswith(head) and reports[0].endswith(" m/s^2")
    assert float(reports[0][len(head):-len(" m/s^2")]) < 1e-6 * 9.81
    system.step(0.1, Pose.from_euler(*short.initial_pose))
    assert len(reports) == 1
    ecn = []       # (seabed friction: not in the residual, the start has no friction preload)
    _start(config.load(CONFIG_DIR / "ecn_conf1.yaml"), ecn)
    assert float(ecn[0][len(head):-len(" m/s^2")]) < 1e-6 * 9.81
    quiet = []
    _start(short.overridden(mode="quasi-static"), quiet)
    assert quiet == []


@pytest.mark.slow
def test_doubled_line_falls_back_on_the_relaxation_to_the_closed_form():
    """The default start: the Newton equilibrium has no catenary to start from, the file's
    dynamic relaxation (threshIC 1e-5) converges to rest. On the frictionless bed the hanging
    part is a vertical column (H -> 0) from the touchdown node, which the bed carries, to the
    fairlead, 45 m = 15 segments of l = 3 m above it: its 14 free nodes weigh W l each, the
    fairlead node adds its half segment, so the fairlead's net end-node force (MoorDyn's
    FAIRTEN) is W (h - l / 2) = 39,238 N (the continuous chain's W h less half a segment); the
    anchor's is its node's own half-segment weight; the lying chain sinks w / (kBot d) = 3.0 mm
    into the bed (MoorDyn's contact, the MoorDyn file's default)."""
    reports = []
    system, out = _start(config.load(DOUBLED), reports)
    assert len(reports) == 1
    assert reports[0].startswith("start: the static equilibrium failed (line 'line1': catenary:")
    assert "MoorDyn's dynamic relaxation: converged after" in reports[0]
    fair, anch = _net_end_forces(system)
    assert fair == pytest.approx(W * (H - 1.5), rel=1e-3)
    assert anch == pytest.approx(W * 1.5, rel=1e-2)
    z = out.nodes[:, 2]
    assert np.min(z) == pytest.approx(-50.0 - W / (3e6 * 0.1), abs=1e-5)
    assert np.sum(z < -50.0 + 1e-3) >= 24                   # 75 m of 120 m on the bed


@pytest.mark.slow
def test_unrelaxed_doubled_line_settles_as_moordyn(tmp_path):
    """The unrelaxed start held still for 30 s against MoorDyn-C 2.7.2 on the same file (its own
    start: the file's dynamic relaxation, which stops early on a tension plateau with the line
    still falling, then the same fall): FAIRTEN and ANCHTEN (MoorDyn's output-file channels,
    the net end-node forces) over 20-30 s within 1 %."""
    moordyn = pytest.importorskip("moordyn")
    from support.moordyn_runner import quiet_stdout
    x = np.array([20.0, 0.0, -5.0])
    dt, times = 0.05, np.arange(0.0, 30.0 + 1e-9, 0.05)
    (tmp_path / DOUBLED.name).write_text(DOUBLED.read_text())
    md = []
    with quiet_stdout():
        s = moordyn.Create(str(tmp_path / DOUBLED.name))
        moordyn.Init(s, x.tolist(), [0.0] * 3)
        ln = moordyn.GetLine(s, 1)
        n = moordyn.GetLineN(ln)
        for t in times[:-1]:
            moordyn.Step(s, x.tolist(), [0.0] * 3, float(t), dt)
            md.append((np.linalg.norm(moordyn.GetLineNodeForce(ln, n)),
                       np.linalg.norm(moordyn.GetLineNodeForce(ln, 0))))
        moordyn.Close(s)
    md = np.array(md)[times[1:] >= 20.0]
    system, _ = _start(config.load(DOUBLED).with_start_up(method="unrelaxed"))
    ours = []
    for t in times[1:]:
        system.step(float(t), Pose.from_euler(*system.cfg.initial_pose))
        if t >= 20.0:
            ours.append(_net_end_forces(system))
    ours = np.array(ours)
    assert ours[:, 0].mean() == pytest.approx(md[:, 0].mean(), rel=0.01)
    assert ours[:, 0].max() == pytest.approx(md[:, 0].max(), rel=0.01)
    assert ours[:, 1].mean() == pytest.approx(md[:, 1].mean(), rel=0.01)


@pytest.mark.slow
def test_relaxation_tends_to_the_newton_equilibrium():
    """Where the Newton equilibrium converges (a 55 m chain: a catenary with 15 m on the bed),
    the dynamic relaxation asked for, from MoorDyn's catenary profile, ends at it: fairlead
    tension within 0.01 %, every node within 3 cm (threshIC 1e-3 stops it on a tension plateau
    while it still swings by about 1 cm). MoorDyn-C's stationary solver gives up on
    such a line (it stops improving with nodes still falling); ours reports that, as MoorDyn
    logs its "remaining error"."""
    text = DOUBLED.read_text().replace("120.0     40", "55.0      20")
    cfg = config.from_dict(moordyn_file.parse(text, "short.dat").config)
    _, newton = _start(cfg)
    reports = []
    _, dyn = _start(cfg.with_start_up(method="relaxation", relaxation="dynamic",
                                      threshold=1e-3), reports)
    assert reports[0].startswith("start: MoorDyn's dynamic relaxation: converged after")
    assert dyn.fairlead_tension[0] == pytest.approx(newton.fairlead_tension[0], rel=1e-4)
    np.testing.assert_allclose(dyn.nodes, newton.nodes, atol=0.03)    # (still swinging)
    _start(cfg.with_start_up(method="relaxation", relaxation="stationary", threshold=1e-3),
           reports)
    assert reports[1].startswith("start: MoorDyn's stationary relaxation: not converged: "
                                 "stopped after")
    assert "largest node acceleration at rest" in reports[1]
