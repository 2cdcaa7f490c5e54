"""Rods and free bodies (issue 23): the reader of ROD TYPES, RODS and free BODIES, and the rod
physics against closed forms (Archimedes on fixed rods, the terminal velocity of free rods
under their drag law). The cross-checks with MoorDyn-C are in test_rigid_moordyn.py (slow).

The tests that run the compiled rod and body terms are marked slow: warm they take about a
second together, but on a fresh clone their first compilation costs some 50 CPU seconds
(the lines' fast tests do not compile these terms: lines alone prune them)."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import moordyn_file
from mooring_ros.core.kernel.rigid import _add_mass3, shift6
from mooring_ros.core.rigid import RigidSystem, load_model
from mooring_ros.core.rigid_model import RigidModel, Rod, RodType

CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
RHO, G = 1025.0, 9.81


def _held(rods) -> RigidSystem:
    return RigidSystem(RigidModel(tuple(rods), (), g=G, rho_w=RHO, depth=100.0))


@pytest.mark.slow
def test_vertical_surface_piercing_rod_carries_archimedes_buoyancy():
    """A held vertical rod, 10 m of its 15 m under water: rho g A 10 m upwards, no moment
    (the bottom cap's pressure rho g 10 m over A; the sides carry none)."""
    s = RigidSystem(load_model(CASES / "rod_surface_piercing.dat"))
    F = s.arrays["rod_F6"]
    arch = RHO * G * math.pi / 4 * 10.0
    assert F[0, 2] == pytest.approx(arch, rel=1e-12)
    assert np.abs(F[0, [0, 1, 3, 4, 5]]).max() < 1e-9 * arch
    # inclined 30 degrees, 11.547 m submerged: within 0.1 % (the waterline node's share of
    # the section), a horizontal remainder under 0.2 % of it
    arch2 = RHO * G * math.pi / 4 * 10.0 / math.cos(math.radians(30.0))
    assert F[1, 2] == pytest.approx(arch2, rel=1e-3)
    assert abs(F[1, 0]) < 2e-3 * arch2
    assert s.channel("ROD1SUB") == pytest.approx(10.5 / 16, rel=1e-12)   # 15 segs, 10 m wet


@pytest.mark.slow
@pytest.mark.parametrize("tilt", [0.0, 37.0, 90.0])
def test_submerged_rod_buoyancy_is_exact_at_any_angle(tilt):
    """Fully under water at any inclination the side and cap pressures sum to rho g V upwards
    acting at the rod's middle (closed form: Archimedes on the cylinder)."""
    d, L = 0.5, 6.0
    t = math.radians(tilt)
    a = (1.0, 2.0, -40.0)
    b = (a[0] + L * math.sin(t), a[1], a[2] + L * math.cos(t))
    rod = Rod("rod1", RodType("t", d, 0.0, 1.0, 1.0, 0.5, 0.5), "fixed", a, b, 12)
    F = _held([rod]).arrays["rod_F6"][0]
    V = math.pi / 4 * d * d * L
    f = np.array([0.0, 0.0, RHO * G * V])
    mid = 0.5 * (np.array(b) - np.array(a))
    np.testing.assert_allclose(F[:3], f, atol=1e-9 * f[2])
    np.testing.assert_allclose(F[3:], np.cross(mid, f), atol=1e-9 * f[2] * L)


@pytest.mark.slow
def test_free_rods_sink_at_the_terminal_velocity_of_their_drag_law():
    """Two free rods (d 0.2 m, 40 kg/m, 10 m) sinking from rest in deep water: axially
    (vertical rod) only the two end drags 1/2 rho A CdEnd v^2 resist, v = sqrt(W / (rho A
    CdEnd)); transversely (horizontal rod) 1/2 rho Cd d L v^2 = W. W: the wet weight."""
    s = RigidSystem(load_model(CASES / "rod_sinking.dat"))
    s.advance(12.0)
    A = math.pi / 4 * 0.2 ** 2
    W = (40.0 - RHO * A) * G * 10.0
    v_axial = math.sqrt(W / (RHO * A * 1.0))
    v_cross = math.sqrt(W / (0.5 * RHO * 1.2 * 0.2 * 10.0))
    assert -s.channel("ROD1VZ") == pytest.approx(v_axial, rel=2e-3)      # still approaching
    assert -s.channel("ROD2VZ") == pytest.approx(v_cross, rel=1e-5)
    assert s.channel("ROD2RY") == pytest.approx(90.0, abs=1e-9)          # stays level
    assert s.channel("ROD2VX") == pytest.approx(0.0, abs=1e-12)
    nodes = s.rod_nodes(1)
    assert np.ptp(nodes[:, 2]) < 1e-9


@pytest.mark.slow
def test_mass_blocks_translate_as_rigid_offsets():
    """The 3x3 point mass at offset d about a reference point is [[M, -M D], [D M, -D M D]]
    (a_p = a + alpha x d); a 6x6 mass about a point at offset d is T^T M6 T."""
    rng = np.random.default_rng(3)
    M, d = rng.normal(size=(3, 3)), rng.normal(size=3)
    D = np.array([[0, -d[2], d[1]], [d[2], 0, -d[0]], [-d[1], d[0], 0]])
    M6 = np.zeros((6, 6))
    _add_mass3(M6, M, d)
    np.testing.assert_allclose(M6, np.block([[M, -M @ D], [D @ M, -D @ M @ D]]), atol=1e-14)
    # shifting the point mass at the origin by d gives the same
    P = np.zeros((6, 6))
    _add_mass3(P, M, np.zeros(3))
    out = np.zeros((6, 6))
    shift6(P, d, out)
    np.testing.assert_allclose(out, M6, atol=1e-14)


ROD_FILE = """--------------------- MoorDyn Input File ------------------------------------
rods of every attachment
---------------------- ROD TYPES ------------------------------------
TypeName   Diam   Mass/m   Cd    Ca    CdEnd   CaEnd
(name)     (m)    (kg/m)   (-)   (-)   (-)     (-)
pipe       0.2    40.0     1.2   1.0   1.0     0.6
---------------------- BODIES ---------------------------------------
ID   Attachment  X0  Y0  Z0  r0  p0  y0  Mass  CG   I        Volume  CdA  Ca
(#)  (word)      (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)
1    Free        0   0   -5  0   10  0   1e4   0|0|-1  2e4|2e4|1e4  8  2|2|1  1
---------------------- RODS ----------------------------------------
ID   RodType  Attachment  Xa   Ya   Za     Xb   Yb   Zb    NumSegs  RodOutputs
(#)  (name)   (word/ID)   (m)  (m)  (m)    (m)  (m)  (m)   (-)      (-)
1    pipe     Fixed       0    0    -20    0    0    -10   4        -
2    pipe     Pinned      5    0    -20    5    0    -10   4        -
3    pipe     Free        10   0    -20    10   0    -10   4        -
4    pipe     Coupled     15   0    -20    15   0    -10   4        -
5    pipe     CoupledPinned 20 0    -20    20   0    -10   4        -
6    pipe     Body1       0    0    -3     0    0    1     4        -
---------------------- OPTIONS -----------------------------------------
9.81      g
1025      rho
100       WtrDpth
------------------------- need this line ----------------------------------
"""


def test_reader_takes_every_rod_attachment_and_free_bodies():
    parsed = moordyn_file.parse(ROD_FILE, "rods.dat", rigid=True)
    rods, bodies = parsed.rigid
    assert [r.kind for r in rods.values()] == ["fixed", "pinned", "free", "coupled",
                                               "coupled_pinned", "fixed"]
    assert rods[6].body == "body1" and rods[1].body == ""
    b = bodies[1]
    assert b.kind == "free" and b.cg == (0.0, 0.0, -1.0)
    assert b.inertia == (2e4, 2e4, 1e4) and b.CdA == (2.0, 2.0, 1.0, 0.0, 0.0, 0.0)
    assert b.Ca == (1.0, 1.0, 1.0, 0.0, 0.0, 0.0)
    assert b.pose[4] == pytest.approx(math.radians(10.0))
    pinned = moordyn_file.parse(ROD_FILE.replace("6    pipe     Body1 ", "6    pipe     Body1Pinned "),
                                "rods.dat", rigid=True).rigid[0][6]
    assert (pinned.kind, pinned.body) == ("pinned", "body1")


@pytest.mark.parametrize("edit,message", [
    (("6    pipe     Body1 ", "6    pipe     Body2 "),
     "rods.dat:19: rod 6: attachment 'Body2' names body 2, which is not in a BODIES section"),
    (("3    pipe     Free        10   0    -20    10   0    -10   4",
      "3    pipe     Free        10   0    -20    10   0    -10   0"),
     "rods.dat:16: rod 3 NumSegs: zero-length rods (NumSegs 0) are not supported"),
    (("1    pipe     Fixed ", "1    pipe     Floating "),
     "rods.dat:14: rod 1: unknown attachment 'Floating'"),
    (("1    pipe     Fixed ", "1    tube     Fixed "),
     "rods.dat:14: rod 1 RodType: unknown rod type 'tube' (defined: pipe)"),
    (("pipe       0.2    40.0", "pipe       0.2    -4.0"),
     "rods.dat:6: rod type 'pipe' Mass/m: "),
])
def test_reader_refuses_what_is_not_modelled_naming_the_line(edit, message):
    with pytest.raises(moordyn_file.MoorDynFileError) as exc:
        moordyn_file.parse(ROD_FILE.replace(*edit), "rods.dat", rigid=True)
    assert str(exc.value).startswith(message)


@pytest.mark.slow
def test_simulate_runs_a_file_of_rods_and_refuses_platform_motion_inputs(tmp_path):
    """``mooring_ros simulate`` on a MoorDyn file of rods without lines: a CSV of the rods'
    channels from rest (the file's OUTPUTS, or each rod's end A, angles and submergence);
    platform motion inputs are refused (exit 2), naming the option."""
    from support import cli_main

    out = tmp_path / "rods.csv"
    assert cli_main("simulate", CASES / "rod_sinking.dat", "--duration", 1.0, "--output-dt",
                    0.5, "--output", out, "--quiet") == 0
    rows = np.genfromtxt(out, delimiter=",", names=True)
    assert list(rows["time"]) == [0.0, 0.5, 1.0]
    assert rows["ROD1PZ"][0] == -110.0 and rows["ROD1PZ"][-1] < -110.5
    assert rows["ROD2RY"][-1] == pytest.approx(90.0)
    assert cli_main("simulate", CASES / "rod_sinking.dat", "--duration", 1.0, "--harmonic",
                    "surge", 1.0, 10.0, "--output", tmp_path / "x.csv") == 2


@pytest.mark.slow
def test_body_state_and_rod_cylinders_for_the_node_and_the_views():
    """A free body's state as odometry (pose of its reference point, world-axes twist) and each
    rod as a cylinder: its centre at mid-length and a quaternion turning z onto its axis."""
    from mooring_ros.core.kinematics import rotation_matrix

    rods, bodies = moordyn_file.parse(ROD_FILE, "rods.dat", rigid=True).rigid
    s = RigidSystem(RigidModel(tuple(rods.values()), tuple(bodies.values()), depth=100.0))
    a = s.rod_nodes(5)[0]                   # the body carries its rod: end A at its pose
    np.testing.assert_allclose(a, [-3 * math.sin(math.radians(10)), 0,
                                   -5 - 3 * math.cos(math.radians(10))], atol=1e-12)
    s = RigidSystem(load_model(CASES / "body_pitch_decay.dat"))
    s.advance(1.0)
    pose, twist = s.body_state(0)
    np.testing.assert_allclose(pose.position, s.r[0])
    R = rotation_matrix(pose.orientation)
    np.testing.assert_allclose(R[:, 0], s.r[1], atol=1e-12)
    np.testing.assert_allclose(R[:, 2], s.r[2], atol=1e-12)
    assert twist.angular[1] == pytest.approx(math.radians(s.channel("BODY1RVY")))
    for name, centre, quat, length, d in s.cylinders():
        i = int(name[3:]) - 1
        nodes = s.rod_nodes(i)
        np.testing.assert_allclose(centre, nodes.mean(axis=0), atol=1e-9)
        axis = (nodes[-1] - nodes[0]) / length
        np.testing.assert_allclose(rotation_matrix(quat)[:, 2], axis, atol=1e-12)
        assert length == pytest.approx(25.0) and d == 2.0


@pytest.mark.slow
def test_submerged_vertical_cylinder_carries_morisons_inertia_force_in_deep_water():
    """A held vertical cylinder from 20 m to 5 m below the still water level in a linear deep
    water wave (1 m, 8 s, 1000 m deep, no stretching), no drag: the horizontal force is
    Morison's inertia term integrated over the length, rho (1 + Ca) A a w^2
    (e^{-k 5} - e^{-k 20}) / k sin(-w t) at x = 0 (k = w^2 / g); within 0.1 % of its amplitude
    at every sample of one period (the lumped nodes sum it by the trapezoidal rule)."""
    from mooring_ros.core import waves as wv

    d, Ca, a, T, depth = 2.0, 1.0, 1.0, 8.0, 1000.0
    rt = RodType("c", d, 0.0, 0.0, Ca, 0.0, 0.0)
    rod = Rod("rod1", rt, "coupled", (0.0, 0.0, -20.0), (0.0, 0.0, -5.0), 60)
    sea = wv.Sea(wv.regular(2 * a, T), depth, G, "none")
    s = RigidSystem(RigidModel((rod,), (), g=G, rho_w=RHO, depth=depth, sea=sea))
    w = 2 * math.pi / T
    k = float(sea.k[0])
    assert k == pytest.approx(w * w / G, rel=1e-12)              # deep water
    amp = RHO * (1 + Ca) * math.pi / 4 * d * d * a * w * w * (
        math.exp(-5 * k) - math.exp(-20 * k)) / k
    t, fx = [], []
    for _ in range(80):
        s.advance(0.1)
        t.append(s.t)
        fx.append(s.arrays["rod_F6"][0, 0])
    exact = amp * np.sin(-w * np.array(t))
    assert np.abs(np.array(fx) - exact).max() < 1e-3 * amp


@pytest.mark.slow
def test_coupled_pinned_rod_driven_in_air_swings_as_a_driven_pendulum():
    """A CoupledPinned rod hanging in air (20 m, from 30 m above the water), its pin driven
    along x by X sin(W t) from rest: the linear driven pendulum
    theta'' + w0^2 theta = (m L / 2) / I X W^2 sin(W t) (I = m (L^2 / 3 + d^2 / 16) about the
    pin: the lumped nodes and MoorDyn's cross-section term; w0^2 = m g L / 2 / I), whose
    solution from rest is B / (w0^2 - W^2) (sin W t - W / w0 sin w0 t): within 0.1 % of its
    amplitude (0.9 degrees) over 20 s (measured 0.03 %; the pin's acceleration enters the
    rod's rotation)."""
    L, d, m_l, X, W = 20.0, 0.5, 400.0, 0.05, 1.5
    rt = RodType("p", d, m_l, 1.0, 1.0, 0.5, 0.5)
    rod = Rod("rod1", rt, "coupled_pinned", (0.0, 0.0, 30.0), (0.0, 0.0, 10.0), 20)

    class Pivot:
        def coordinates(self, t):
            return (np.array([X * math.sin(W * t), 0.0, 30.0]),
                    np.array([X * W * math.cos(W * t), 0.0, 0.0]))

    s = RigidSystem(RigidModel((rod,), (), g=G, rho_w=RHO, depth=100.0),
                    motion={"rod1": Pivot()})
    inertia = L * L / 3 + d * d / 16          # per unit mass
    w0 = math.sqrt(G * L / 2 / inertia)
    B = L / 2 / inertia * X * W * W
    t, theta = [], []
    for _ in range(200):
        s.advance(0.1)
        n = s.rod_nodes(0)
        t.append(s.t)
        theta.append(math.asin((n[-1, 0] - n[0, 0]) / L))
    t = np.array(t)
    exact = B / (w0 * w0 - W * W) * (np.sin(W * t) - W / w0 * np.sin(w0 * t))
    assert np.abs(np.array(theta) - exact).max() < 1e-3 * np.abs(exact).max()
    assert s.channel("ROD1PX") == pytest.approx(X * math.sin(W * s.t), abs=1e-9)


def test_rod_motion_files_are_read_in_moordyns_order_and_checked(tmp_path):
    """A driver inputs file for the rods (time, 6 columns of each Coupled rod, 3 of each
    CoupledPinned one, by number): read into one source per rod; a wrong column count, a
    header naming another rod, or a model without coupled rods are refused naming what was
    expected."""
    from mooring_ros.io.driver_inputs import read_rigid_inputs
    from mooring_ros.io.motion import MotionError

    model = load_model(CASES / "rods_driven.dat")
    motion = read_rigid_inputs(CASES / "rods_driven_motion.dat", model)
    c1, _ = motion["rod1"].coordinates(12.34)
    c2, _ = motion["rod2"].coordinates(12.34)
    assert len(c1) == 6 and len(c2) == 3 and c2[2] == -5.0
    bad = tmp_path / "bad.dat"
    bad.write_text("0 0 0 -20 0 0 0 30 0\n1 0 0 -20 0 0 0 30 0\n")
    with pytest.raises(MotionError, match=r"bad.dat line 1: 9 values, expected 10 columns: "
                                          r"time, rod1 \(6\), rod2 \(3\)"):
        read_rigid_inputs(bad, model)
    bad.write_text("Time Rod1x Rod1y Rod1z Rod1roll Rod1pitch Rod1yaw Rod3x Rod3y Rod3z\n"
                   "0 0 0 -20 0 0 0 30 0 -5\n1 0 0 -20 0 0 0 30 0 -5\n")
    with pytest.raises(MotionError, match=r"column 8 'Rod3x': expected rod2.x"):
        read_rigid_inputs(bad, model)
    with pytest.raises(MotionError, match="no coupled bodies or rods"):
        read_rigid_inputs(CASES / "rods_driven_motion.dat", load_model(CASES / "rod_sinking.dat"))


@pytest.mark.slow
def test_simulate_moves_coupled_rods_by_a_motion_file(tmp_path):
    """``simulate FILE.dat --motion M.dat``: the coupled rods follow the file (end A of both
    rods as its columns), for all of it without --duration; a longer --duration is refused
    (exit 2)."""
    from support import cli_main

    out = tmp_path / "rods.csv"
    assert cli_main("simulate", CASES / "rods_driven.dat", "--motion",
                    CASES / "rods_driven_motion.dat", "--duration", 8.0, "--output-dt", 0.5,
                    "--output", out, "--quiet") == 0
    rows = np.genfromtxt(out, delimiter=",", names=True)
    ref = np.loadtxt(CASES / "rods_driven_motion.dat")
    at = [int(round(t / 0.01)) for t in rows["time"]]
    np.testing.assert_allclose(rows["ROD1PX"], ref[at, 1], atol=1e-9)
    np.testing.assert_allclose(rows["ROD2PX"], ref[at, 7], atol=1e-9)
    assert np.ptp(rows["ROD1RY"]) > 4.0                       # it pitches (degrees)
    assert cli_main("simulate", CASES / "rods_driven.dat", "--motion",
                    CASES / "rods_driven_motion.dat", "--duration", 40.0, "--output",
                    tmp_path / "x.csv") == 2


@pytest.mark.slow
def test_rod_pinned_to_a_free_body_keeps_the_systems_mass_centre():
    """A free body (5 t, its weight and the rod's carried by its own volume, no drag) in air
    with a heavy rod (8 t) pinned to it, released 30 degrees from hanging: the rod swings and
    the body moves back and forth against it, the pin carrying no moment; no external force
    acts on the pair but the body's constant net buoyancy, zero, so the mass centre of body
    and rod stays where it was (to 1e-6 of the rod's swing) while the body travels metres."""
    from mooring_ros.core.rigid_model import RigidBody

    M, L, m_l = 5000.0, 20.0, 400.0
    m = m_l * L
    body = RigidBody("body1", "free", (0.0, 0.0, 60.0, 0.0, 0.0, 0.0), M, (0.0, 0.0, 0.0),
                     (1e4, 1e4, 1e4), (M + m) / RHO)
    rt = RodType("p", 0.5, m_l, 1.0, 1.0, 0.5, 0.5)
    rod = Rod("rod1", rt, "pinned", (0.0, 0.0, 0.0), (L * 0.5, 0.0, -L * math.sqrt(0.75)), 20,
              "body1")
    s = RigidSystem(RigidModel((rod,), (body,), g=G, rho_w=RHO, depth=100.0))

    def centre():
        n = s.rod_nodes(0)
        return (M * s.body_pose(0)[:3] + m * 0.5 * (n[0] + n[-1])) / (M + m)

    c0 = centre()
    xb, xr = [], []
    for _ in range(60):
        s.advance(0.1)
        np.testing.assert_allclose(centre(), c0, atol=1e-6 * L)
        xb.append(s.body_pose(0)[0])
        xr.append(s.rod_nodes(0)[-1, 0])
    assert np.ptp(xb) > 2.0 and np.ptp(xr) > 10.0           # both move, against each other
    assert abs(s.body_pose(0)[4]) < 1e-9                     # the pin turns no moment over


def test_coupled_bodies_of_a_file_without_lines_take_the_first_columns():
    """In a file of rods and bodies without lines a Coupled body is read with its rods (here a
    column fixed to it) and moved by the motion file's first 6 columns, before any rod's."""
    from mooring_ros.io.driver_inputs import rigid_layout

    model = load_model(CASES / "body_driven.dat")
    assert [b.kind for b in model.bodies] == ["coupled"] and model.rods[0].body == "body1"
    assert rigid_layout(model).describe() == "7 columns: time, body1 (6)"
    both = moordyn_file.parse((CASES / "body_driven.dat").read_text().replace(
        "1    column   Body1 ", "1    column   Coupled "), "b.dat", rigid=True).rigid
    assert rigid_layout(type(model)(tuple(both[0].values()), tuple(both[1].values()))
                        ).describe() == "13 columns: time, body1 (6), rod1 (6)"
    rods = moordyn_file.parse((CASES / "body_driven.dat").read_text().replace(
        "1    column   Body1 ", "1    column   Body1Pinned "), "b.dat", rigid=True).rigid[0]
    assert (rods[1].kind, rods[1].body) == ("pinned", "body1")      # (test_rigid_pinned_coupled)
