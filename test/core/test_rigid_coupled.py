"""Coupled rods and coupled bodies carrying rods in MoorDyn files with lines (issue 23 item 1
rest) and ``simulate --motion`` for such files (item 2 of the brief): the reader (a Coupled
body that rods attach to is a rigid object too, its points on it), the driver inputs' layout
(MoorDyn's order: coupled bodies, rods, points) and its refusals, and a CoupledPinned rod
tilted by its line: its free rotation settles where the moments about its pin balance, and
its line's tension there is MoorDyn-C's for a line ending at that point. The MoorDyn-C
cross-checks of the driven runs are in test_rigid_coupled_moordyn.py (slow)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import moordyn_file, rigid_lines
from mooring_ros.core.moordyn_attach import Attachment
from mooring_ros.io.driver_inputs import rigid_lines_layout
from support import cli_main

CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
BODY = CASES / "body_rod_lines.dat"
ROD = CASES / "rod_coupled_lines.dat"
PIN = CASES / "rod_pinned_line.dat"


def test_a_coupled_body_carrying_a_rod_is_a_rigid_object_with_its_points_on_it():
    """In a file with lines, a Coupled body that a rod attaches to (Body1) is read as a
    coupled rigid body (the rod on it, its POINTS rows ``Body1`` line ends it carries) and stays
    the lines' body of that name (its motion input); a rod pinned to it (``Body1Pinned``) too,
    a pinned rod on it."""
    p = moordyn_file.parse(BODY.read_text(), BODY.name, folder=BODY.parent, rigid=True)
    rods, bodies = p.rigid
    assert bodies[1].kind == "coupled" and rods[1].body == "body1" and rods[1].kind == "fixed"
    assert p.attachments == {"point1": Attachment(2, "body1", (6.0, 0.0, -10.0)),
                             "point2": Attachment(2, "body1", (-6.0, 0.0, -10.0))}
    assert [b["name"] for b in p.config["bodies"]] == ["body1"]
    assert {q["name"]: q["type"] for q in p.config["points"]}["point1"] == "fixed"
    text = BODY.read_text().replace("column   Body1 ", "column   Body1Pinned ")
    rods, bodies = moordyn_file.parse(text, BODY.name, rigid=True).rigid
    assert bodies[1].kind == "coupled" and (rods[1].kind, rods[1].body) == ("pinned", "body1")


@pytest.mark.parametrize("path, layout", [
    (BODY, [("body", "body1", 6)]),
    (ROD, [("rod", "rod1", 6), ("point", "point1", 3)]),
    (PIN, [("rod", "rod1", 3)])])          # (no BODIES: the config's default body is not one)
def test_the_motion_columns_of_lines_with_rods_are_moordyns(path, layout):
    cfg, model, _ = rigid_lines.read(path, driven=True)
    assert list(rigid_lines_layout(cfg, model).objects) == layout


def test_vessel_points_with_rods_are_coupled_points_one_by_one_as_moordyn_c_takes_them():
    """vessel_points_rod.dat (two Vessel points, a pile): MoorDyn-C's driver takes each Vessel
    point as a coupled point, 3 columns in point order; the config to drive makes them
    coupled points where they are (the platform they were on carries nothing, no columns)."""
    from mooring_ros.io.driver_inputs import read_rigid_lines_inputs, rigid_lines_config

    path = CASES / "vessel_points_rod.dat"
    cfg, model, _ = rigid_lines.read(path, driven=True)
    with pytest.raises(ValueError, match="rigid_lines_config"):
        read_rigid_lines_inputs(CASES / "vessel_points_rod_motion.dat", cfg, model)
    cfg = rigid_lines_config(cfg)
    pts = {p.name: p for p in cfg.points}
    assert (pts["point1"].kind, pts["point1"].position) == ("coupled", (6.0, 0.0, -10.0))
    assert list(rigid_lines_layout(cfg, model).objects) == [("point", "point1", 3),
                                                            ("point", "point2", 3)]
    bodies, rods, points = read_rigid_lines_inputs(CASES / "vessel_points_rod_motion.dat", cfg,
                                                   model)
    assert not bodies and not rods and list(points) == ["point1", "point2"]
    np.testing.assert_allclose(points["point2"].coordinates(0.0)[0], [-6.0, 0.0, -10.0])


def test_the_coupled_bodies_columns_go_by_number(tmp_path):
    """Body2 carrying the chains (its points first in POINTS) and Body1 the column: MoorDyn's
    columns are body1's, then body2's (by number), whatever the order the lines met them."""
    text = BODY.read_text().replace(
        "1    Coupled     0     0     0     0     0      0     0        0      0       0       0 "
        "    0\n",
        "1    Coupled     50    0     0     0     0      0     0        0      0       0       0 "
        "    0\n2    Coupled     0     0     0     0     0      0     0        0      0       0 "
        "      0     0\n").replace("1    Body1      6.0", "1    Body2      6.0").replace(
        "2    Body1     -6.0", "2    Body2     -6.0")
    path = tmp_path / "two.dat"
    path.write_text(text)
    cfg, model, _ = rigid_lines.read(path, driven=True)
    assert [b.name for b in cfg.bodies] == ["body2", "body1"]
    assert list(rigid_lines_layout(cfg, model).objects) == [("body", "body1", 6),
                                                            ("body", "body2", 6)]


def _motion(tmp_path, rows, header="# Time Body1x Body1y Body1z Body1roll Body1pitch Body1yaw"):
    m = tmp_path / "m.dat"
    m.write_text(header + "\n" + "\n".join(" ".join(map(str, r)) for r in rows) + "\n")
    return m


@pytest.mark.parametrize("rows, header, message", [
    ([(0, 0, 0, 0), (1, 0, 0, 0)], "# Time", "4 values, expected 7 columns: time, body1 (6)"),
    ([(0, 0, 0, 0, 0, 0, 0), (1, 0, 0, 0, 0, 0, 0)],
     "Time Rod1x Rod1y Rod1z Rod1roll Rod1pitch Rod1yaw", "column 2 'Rod1x': expected body1.x"),
    ([(0, 0, 0, 0, 0, 0, 0), (0.5, 0, 0, 0, 0, 0, 0)], None,
     "--duration: 1.0 s is longer than the motion")])
def test_a_bad_motion_input_is_refused_naming_what_was_expected(tmp_path, capsys, rows, header,
                                                                message):
    """Refused before anything is built (exit 2, no traceback)."""
    m = _motion(tmp_path, rows, *([header] if header else []))
    assert cli_main("simulate", BODY, "--duration", 1.0, "--motion", m,
                    "--output", tmp_path / "o.csv") == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "o.csv").exists()


def test_two_motion_files_for_lines_with_rods_are_refused(tmp_path, capsys):
    m = _motion(tmp_path, [(0, 0, 0, 0, 0, 0, 0), (1, 0, 0, 0, 0, 0, 0)])
    assert cli_main("simulate", BODY, "--motion", m, "--motion", m,
                    "--output", tmp_path / "o.csv") == 2
    assert "takes one driver inputs file" in capsys.readouterr().err


@pytest.mark.slow          # (MoorDyn, and the compiled rods' and lines' terms: 90 s of a run)
def test_a_coupled_pinned_rod_tilted_by_its_line_settles_where_its_moments_balance():
    """rod_pinned_line.dat: a heavy pile (400 kg/m, 0.5 m, 20 m) hanging from its CoupledPinned
    end A (held by its input) with a chain from its end B to an anchor 120 m off: its axis is
    free, the chain tilts it some 17 degrees. Averaged over 30-120 s (it still swings a
    fraction of a degree): the moment about the pin of the chain's load on end B and of the
    pile's weight less its buoyancy at its middle vanishes (within 1 % of the weight's moment),
    and the chain's end tension is MoorDyn-C's for the same chain ending at a fixed point at
    that mean end B (within 1 %). (MoorDyn-C 2.7.2 itself keeps a CoupledPinned rod's axis at
    its input orientation: its pile stays vertical.)"""
    from mooring_ros.core.kinematics import Pose, Twist
    from mooring_ros.core.rigid_lines_driven import DrivenRigidLineSystem
    from support.moordyn_runner import probe_moordyn

    s = rigid_lines.load(PIN, system=DrivenRigidLineSystem, driven=True)
    held = {"rod1": (np.array([0.0, 0.0, -5.0]), np.zeros(3))}
    s.initialize(0.0, Pose(), Twist(), rods=held)
    t = 0.0
    for _ in range(30):
        t += 1.0
        s.step(t, Pose(), Twist(), rods=held)
    W = (400.0 - 1025.0 * math.pi * 0.25 ** 2) * 9.81 * 20.0       # wet weight, N
    moment, ends, tension = [], [], []
    for _ in range(900):
        t += 0.1
        out = s.step(t, Pose(), Twist(), rods=held)
        nodes = s.rod_nodes("Rod1")
        a, b = nodes[0], nodes[-1]
        np.testing.assert_allclose(a, held["rod1"][0], atol=1e-9)         # end A held
        moment.append(np.cross(b - a, out.fairlead_force[0])[1]
                      + np.cross(0.5 * (b - a), [0.0, 0.0, -W])[1])
        ends.append(b)
        tension.append(out.fairlead_line_tension[0])
    b = np.mean(ends, axis=0)
    tilt = math.atan2(b[0], -5.0 - b[2])
    assert 15.0 < math.degrees(tilt) < 20.0
    assert abs(np.mean(moment)) < 0.01 * W * 10.0 * math.sin(tilt)
    pytest.importorskip("moordyn")
    import tempfile
    text = PIN.read_text()
    text = text[:text.index("---------------------- ROD TYPES")] + text[text.index(
        "---------------------- POINTS"):]
    text = text.replace("R1B      150.0", "2        150.0").replace("ROD1RY\n", "").replace(
        "1    Fixed      120.0    0.0      -100.0  0       0       0     0\n",
        "1    Fixed      120.0    0.0      -100.0  0       0       0     0\n"
        f"2    Fixed      {b[0]:.6f}  0.0  {b[2]:.6f}  0  0  0  0\n")
    fixed = Path(tempfile.mkdtemp(prefix="md23p_")) / "pin_fixed.dat"
    fixed.write_text(text)
    ref = probe_moordyn(fixed, 20.0, 0.1, lambda md, sy: md.GetLineFairTen(md.GetLine(sy, 1)))
    assert np.mean(tension) == pytest.approx(ref[-1], rel=0.01)


@pytest.mark.slow          # (the compiled rods' and lines' terms)
def test_simulate_motion_moves_a_coupled_pinned_rods_end_a_and_leaves_its_axis_free(tmp_path):
    """``simulate rod_pinned_line.dat --motion rod_pinned_line_motion.dat`` (time, end A's 3
    columns: a 2 m surge at 10 s): every row's ROD1P{X,Y,Z} is the input's end A, the pile
    tilts (its chain pulls end B) and swings with the surge."""
    channels = tmp_path / "c.csv"
    assert cli_main("simulate", PIN, "--motion", CASES / "rod_pinned_line_motion.dat",
                    "--duration", 8.0, "--output", tmp_path / "o.csv", "--channels", channels,
                    "--channel-names", "ROD1PX,ROD1PY,ROD1PZ,ROD1RY,FAIRTEN1", "--quiet") == 0
    rows = np.loadtxt(channels, delimiter=",", skiprows=1)
    m = np.loadtxt(CASES / "rod_pinned_line_motion.dat")
    want = np.column_stack([np.interp(rows[:, 0], m[:, 0], m[:, c]) for c in (1, 2, 3)])
    np.testing.assert_allclose(rows[:, 1:4], want, rtol=0, atol=1e-8)
    tilt = 180.0 - np.abs(rows[:, 4])
    assert tilt[0] == pytest.approx(0.0, abs=1e-9) and tilt[-1] > 5.0
    assert np.ptp(tilt[rows[:, 0] > 4.0]) > 0.1


@pytest.mark.slow          # (the compiled rods' and lines' terms)
def test_the_lines_start_where_the_first_input_puts_a_coupled_body_carrying_rods(tmp_path):
    """A first input 3 m from the file's pose of body1 (body_rod_lines.dat): the lines' start
    is solved with the ends it carries there, as MoorDyn's Init starts from the coupled
    objects' first positions: the run is the one of the file with body1 at that pose (X0 3 m),
    to round-off, at the start and 0.1 s later."""
    from mooring_ros.core.kinematics import Pose, Twist
    from mooring_ros.core.rigid_lines_driven import DrivenRigidLineSystem

    moved = tmp_path / "body_moved.dat"
    moved.write_text(BODY.read_text().replace("1    Coupled     0     0     0",
                                              "1    Coupled     3     0     0"))
    a, b = (rigid_lines.load(p, system=DrivenRigidLineSystem, driven=True) for p in (BODY, moved))
    pose = Pose(np.array([3.0, 0.0, 0.0]))
    for s in (a, b):
        s.initialize(0.0, pose, Twist())
    np.testing.assert_allclose(a.r, b.r, rtol=0, atol=1e-9)
    for k in range(1, 11):
        oa, ob = (s.step(0.01 * k, pose, Twist()) for s in (a, b))
    np.testing.assert_allclose(a.r, b.r, rtol=0, atol=1e-9)
    np.testing.assert_allclose(oa.force, ob.force, rtol=1e-9)
