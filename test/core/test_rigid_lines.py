"""Lines on rods and free bodies (issue 23 items 1-3): the reader's line ends on rod ends and
on points of free bodies, failures at rod ends, and the lines with the objects stepped in one
state against closed forms (a buoy rod on a vertical tether settles at its net buoyancy; once
its tether fails it rises at the terminal velocity of its end drag). The MoorDyn-C
cross-checks are in test_rigid_lines_moordyn.py (slow).

The tests that run the compiled rod, body and line terms together are slow: warm they take a
few seconds, on a fresh clone their first compilation costs some 60 CPU seconds."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import moordyn_file
from mooring_ros.core.moordyn_attach import Attachment

CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
RHO, G = 1025.0, 9.81

#: a buoy rod (d 1 m, 6 m, 200 kg/m, submerged) on a vertical tether of 5 segments to an anchor
#: 80 m below its end A; FAILURE rows are added by the tests
TETHER = """--------------------- MoorDyn Input File ------------------------------------
tethered buoy rod
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m    EA        BA/-zeta   EI    Cd     Ca    CdAx   CaAx
(-)
rope       0.1     10.0      1.0e8     -1.0       0     1.2    1.0   0.2    0.0
---------------------- ROD TYPES ------------------------------------
TypeName   Diam   Mass/m   Cd    Ca    CdEnd   CaEnd
(-)
buoy       1.0    200.0    1.0   1.0   0.8     0.6
---------------------- RODS ----------------------------------------
ID   RodType  Attachment  Xa    Ya    Za     Xb    Yb    Zb    NumSegs  RodOutputs
(-)
1    buoy     Free        0.0   0.0   -20.0  0.0   0.0   -14.0  2       -
---------------------- POINTS --------------------------------
ID  Attachment  X        Y        Z       Mass    Volume  CdA   Ca
(-)
1    Fixed      0.0      0.0      -100.0  0       0       0     0
---------------------- LINES --------------------------------------
ID  LineType   AttachA  AttachB  UnstrLen  NumSegs  Outputs
(-)
1    rope       1        R1A      80.0      5       -
---------------------- OPTIONS -----------------------------------------
0.0008    dtM
9.81      g
1025      rho
100       WtrDpth
------------------------- need this line ----------------------------------
"""
FAILURE = """---------------------- FAILURE ----------------------
ID  Point  Line(s)  FailTime  FailTen
(-)
1   R1A    1        {t}       0
------------------------- need this line"""

#: the rod's weight less its buoyancy (N, negative: it pulls up) and its end-cap area
A_ROD = math.pi / 4 * 1.0 ** 2
NET_UP = RHO * G * A_ROD * 6.0 - 200.0 * 6.0 * G


def test_line_ends_on_rods_and_free_bodies_become_fixed_points_that_the_objects_carry():
    """R<n>A / Rod<n>B ends and POINTS rows on a free body: fixed points where the objects are
    at their input poses (a rod on a body, a body point rotated with the body's pitch), named
    rod<n>A/B after the file's points, with the attachment the kernel moves them by."""
    text = (CASES / "body_three_lines.dat").read_text()
    parsed = moordyn_file.parse(text, "b.dat", rigid=True)
    pts = {p["name"]: p for p in parsed.config["points"]}
    c, s = math.cos(math.radians(10.0)), math.sin(math.radians(10.0))
    # point 1 at (8, 0, -15) in the body frame, the body at x = 3 pitched 10 degrees
    np.testing.assert_allclose(pts["point1"]["position"], [3 + 8 * c - 15 * s, 0.0,
                                                           -8 * s - 15 * c], atol=1e-12)
    assert pts["point1"]["type"] == "fixed"
    assert parsed.attachments["point1"] == Attachment(2, "body1", (8.0, 0.0, -15.0))
    text = (CASES / "buoy_rod_line.dat").read_text().replace(" R2B ", " Rod2b ")
    parsed = moordyn_file.parse(text, "r.dat", rigid=True)
    names = [p["name"] for p in parsed.config["points"]]
    assert names == ["point1", "point2", "rod1A", "rod2B"]
    assert parsed.config["points"][3]["position"] == [66.0, 0.0, -10.0]
    assert parsed.attachments["rod1A"] == Attachment(0, "rod1")
    assert parsed.attachments["rod2B"] == Attachment(1, "rod2")
    assert [ln["end_b"] for ln in parsed.config["lines"]] == ["rod1A", "rod2B"]


@pytest.mark.parametrize("edit,message", [
    ((" R1A ", " R7A "), "t.dat:22: line 1 AttachB 'R7A': no rod with that ID in RODS"),
    (("-- need this line", FAILURE.format(t=1.0).replace("R1A", "R1B")),
     "t.dat:31: failure 1 Point 'R1B': no line ends on that rod end"),
])
def test_bad_rod_ends_are_refused_naming_the_line(edit, message):
    with pytest.raises(moordyn_file.MoorDynFileError) as exc:
        moordyn_file.parse(TETHER.replace(*edit), "t.dat", rigid=True)
    assert str(exc.value).startswith(message)


def test_a_point_with_mass_on_a_free_body_is_refused():
    row = "1    Body1      8.0      0.0      -15.0   0 "
    text = (CASES / "body_three_lines.dat").read_text().replace(row, row[:-2] + "50 ")
    with pytest.raises(moordyn_file.MoorDynFileError, match="b.dat:26: point 1: Mass, Volume, "
                       "CdA and Ca of a point on body 1"):
        moordyn_file.parse(text, "b.dat", rigid=True)


def test_a_failure_at_a_rod_end_is_a_failure_at_its_point():
    text = TETHER.replace("-- need this line", FAILURE.format(t=2.5))
    cfg = moordyn_file.parse(text, "t.dat", rigid=True).config
    assert cfg["failures"] == [{"name": "failure1", "point": "rod1A", "lines": ["line1"],
                                "time": 2.5}]


def test_lines_alone_have_no_rods_nor_free_bodies():
    from mooring_ros.core.system import MooringSystem
    from support import load

    s = MooringSystem(load("ecn_conf1"))
    assert s.free_bodies() == () and s.rods() == () and s.cylinders() == ()
    with pytest.raises(ValueError, match="unknown rod 'Rod1'"):
        s.rod_nodes("Rod1")


def _tether(tmp_path, text):
    from mooring_ros.core import rigid_lines
    p = tmp_path / "t.dat"
    p.write_text(text)
    return rigid_lines.load(p)


@pytest.mark.slow
def test_a_tethered_buoy_rod_settles_at_its_net_buoyancy_and_rises_when_the_tether_fails(
        tmp_path):
    """Settled, the tether's end force on the rod (its end node's net force, MoorDyn's
    FAIRTEN) balances the rod's buoyancy less its weight and the rod's end A sits where the
    tether is stretched by its tension (that less its own wet weight, EA/L); the line's
    equilibrium at the start was solved with the rod held. After the failure at R1A the line
    end is a free node and the rod rises at the terminal velocity of its two end drags,
    v = sqrt(W / (rho A CdEnd))."""
    s = _tether(tmp_path, TETHER)
    out = s.advance(6.0)
    f_end = s.system.net_forces()[s.system.topology.end_nodes[1]]
    assert np.linalg.norm(f_end) == pytest.approx(NET_UP, rel=1e-4)
    assert s.channel("ROD1FZ") == pytest.approx(0.0, abs=1e-3 * NET_UP)
    w = (10.0 - RHO * math.pi / 4 * 0.01) * G                  # the rope's wet weight, N/m
    mean_t = NET_UP - 0.5 * w * 80.0             # the segments' mean tension (its weight)
    stretch = mean_t * 80.0 / 1.0e8
    assert s.channel("ROD1PZ") == pytest.approx(-20.0 + stretch, abs=1e-3 * stretch)
    assert out.fairlead_tension[0] > 0.9 * NET_UP
    s = _tether(tmp_path, TETHER.replace("-- need this line", FAILURE.format(t=1.0)))
    for _ in range(4):
        out = s.advance(0.5)
        if out.events:
            assert "line1 end B released from point 'rod1A' at t = 1 s" in out.events[0]
    end = s.system.topology.end_nodes[1]
    z_end = s.r[end, 2]
    s.advance(0.5)                       # 1.5 s after the release, still under water
    v = math.sqrt(NET_UP / (RHO * A_ROD * 0.8))
    assert s.channel("ROD1VZ") == pytest.approx(v, rel=1e-3)
    assert s.channel("ROD1PZ") + 6.0 < -1.0
    assert len(s.att_node) == 0          # the line's end is a free node, sinking
    assert s.r[end, 2] < z_end


@pytest.mark.slow
def test_simulate_writes_the_lines_and_the_rods_channels_together(tmp_path):
    """``mooring_ros simulate FILE.dat`` on a file with lines on rods: the lines' CSV and
    MoorDyn's channels, the rods' with the lines'."""
    from support import cli_main

    p = tmp_path / "t.dat"
    p.write_text(TETHER)
    out, ch = tmp_path / "o.csv", tmp_path / "c.csv"
    assert cli_main("simulate", p, "--duration", 0.2, "--output-dt", 0.1, "--output", out,
                    "--channels", ch, "--channel-names", "FAIRTEN1,ROD1PZ,ROD1FZ,LINE1N5PZ",
                    "--quiet") == 0
    rows = np.genfromtxt(ch, delimiter=",", names=True)
    assert list(rows["Time"]) == [0.0, 0.1, 0.2]
    np.testing.assert_allclose(rows["ROD1PZ"], rows["LINE1N5PZ"], rtol=1e-12)
    assert rows["ROD1PZ"][0] == -20.0
    lines = np.genfromtxt(out, delimiter=",", names=True)
    assert len(lines) == 3 and "line1fairlead_tension" in lines.dtype.names
    assert cli_main("simulate", p, "--duration", 1.0, "--harmonic", "surge", 1.0, 10.0,
                    "--output", tmp_path / "x.csv") == 2


@pytest.mark.slow
def test_line_ends_move_with_their_body_and_the_read_api_names_the_objects():
    """The floating body's three fairlead nodes stay on its points as it surges and pitches
    (p + R b of its odometry pose), the column rods' nodes with it; the read API's names are
    MoorDyn's ("Body1", "Rod1")."""
    from mooring_ros.core import rigid_lines
    from mooring_ros.core.kinematics import rotation_matrix

    s = rigid_lines.load(CASES / "body_three_lines.dat")
    s.advance(2.0)
    assert s.free_bodies() == ("Body1",) and s.rods() == ("Rod1", "Rod2")
    pose, twist = s.free_body_state("Body1")
    R = rotation_matrix(pose.orientation)
    top = s.system.topology
    for j, b in enumerate(([8.0, 0.0, -15.0], [-4.0, 6.9282, -15.0], [-4.0, -6.9282, -15.0])):
        node = top.end_nodes[2 * j + 1]
        np.testing.assert_allclose(s.r[node], pose.position + R @ b, atol=1e-9)
        np.testing.assert_allclose(s.v[node], twist.linear + np.cross(twist.angular, R @ b),
                                   atol=1e-9)
    np.testing.assert_allclose(s.rod_nodes("Rod2")[-1], pose.position + R @ [0, -4.0, 10.0],
                               atol=1e-9)
    assert abs(pose.position[0] - 3.0) > 0.01           # it has moved
    names = [c[0] for c in s.cylinders()]
    assert names == ["rod1", "rod2"]


def test_a_motion_input_for_lines_on_rods_with_nothing_coupled_is_refused(tmp_path, capsys):
    """``simulate --motion`` on a file of lines on rods that has no coupled body, rod or point
    to move is refused naming the option (exit 2), before anything is built."""
    from support import cli_main

    p = tmp_path / "t.dat"
    p.write_text(TETHER)
    m = tmp_path / "m.dat"
    m.write_text("Time x\n0 0\n1 0\n")
    assert cli_main("simulate", p, "--duration", 0.2, "--motion", m,
                    "--output", tmp_path / "o.csv") == 2
    assert "--motion" in capsys.readouterr().err


@pytest.mark.slow          # (its first compilation of the rods' wave terms: about a minute)
def test_waves_reach_the_lines_and_the_rods_of_a_file_of_lines_on_rods(tmp_path):
    """A regular wave (WaveKin 7, 1 m, 0.6 rad/s) on the tethered buoy rod's file runs (exit
    0): after 0.2 s the fluid velocity,
    acceleration and elevation at every line node and every rod node are the sea's Airy
    kinematics there (:meth:`.waves.Sea.kinematics`, an independent evaluation: the windows
    interpolate samples at predicted positions), and they are waves, not still water; so
    for the node's system 0.2 s after its start at t = 3 s (the sea's time zero)."""
    from mooring_ros.core import rigid_lines, rigid_lines_driven
    from mooring_ros.core.kinematics import Pose
    from support import cli_main

    p = tmp_path / "t.dat"
    head, _, rest = TETHER.partition("OPTIONS")
    eol = rest.index("\n") + 1
    p.write_text(head + "OPTIONS" + rest[:eol] + "7 WaveKin\n" + rest[eol:])
    (tmp_path / "wave_frequencies.txt").write_text("0.0 0.0 0.0\n0.6 0.0 1.0 0.0\n")
    s = rigid_lines.load(p)
    s.advance(0.2)
    node = rigid_lines_driven.build(p)          # the node's and replay's: sea time from its start
    node.initialize(3.0, Pose())
    node.step(3.2, Pose())
    for x in (s, node):
        L = x.system.lines
        for r, U, A, eta in ((x.r[:x.n], L.fluid_U, L.fluid_A, L.fluid_eta),
                             (x.rs.arrays["node_r"], x.rs.arrays["node_Uf"],
                              x.rs.arrays["node_Af"], x.rs.arrays["node_eta"])):
            k = x.system.sea.kinematics(r, 0.2)
            assert np.abs(k.u).max() > 0.05 and np.abs(k.a).max() > 0.02
            # (the window's end sample is at the predicted position r + v dt: within 1e-3 m/s)
            np.testing.assert_allclose(U, k.u, atol=1e-3)
            np.testing.assert_allclose(A, k.a, atol=1e-3)
            np.testing.assert_allclose(eta, k.eta, atol=1e-3)
    assert cli_main("simulate", p, "--duration", 0.2, "--output", tmp_path / "o.csv") == 0
