"""``statics`` of mooring networks: the lumped-mass static equilibrium the dynamics start from
(core/network_stiffness.py, slow) and the catenary per section with free points in
equilibrium (``--mode quasi-static``, core/catenary_network.py) against MoorPy's solution of
the same MoorDyn files (two sections through a free junction with a clump weight, a buoy
network, a shared line), a closed form (the sway stiffness H / R of a single leg on a
frictionless seabed), and the command line (networks no longer refused;
--water-depth/--gravity/--water-density)."""
import json
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import config
from mooring_ros.core.network_stiffness import NetworkStatics
from support import CONFIG_DIR, cli_main

FILES = CONFIG_DIR / "moordyn"


def _moorpy(name):
    moorpy = pytest.importorskip("moorpy")
    ms = moorpy.System(file=str(FILES / f"{name}.dat"))
    ms.initialize()
    ms.solveEquilibrium(tol=1e-5, maxIter=2000)
    return ms


@pytest.mark.slow
@pytest.mark.parametrize("name, n", [("chain_polyester_clump", 3), ("lazy_wave_buoy", 3),
                                     ("shared_line", 6)])
def test_network_statics_match_moorpy(name, n):
    """End tensions (the load on each attachment; MoorPy's TA, TB) within 0.5 % (measured
    0.005-0.12 %), free points within 0.1 m; the stiffness of the first coupled object against
    MoorPy's analytic one (getCoupledStiffnessA, free points re-equilibrated): translational
    diagonal within 4 % (measured: clump +0.4, +0.1, +2.0 %; buoy +0.5, 0.0, +3.3 %; shared
    line +2.1, +2.7, +3.6 %, with 4x the segments -0.7, -0.9, -1.3 %), rotational diagonal
    (shared line) within 0.5 % (measured 0.03 %). The translational difference is the lumped-
    mass touch-down (test_lumped_touchdown_sawtooth_is_first_order_in_the_segments): the
    tangent stiffness of lumped masses at one pose is the continuous one plus a sawtooth of
    the touch-down node's lift-off, not an error of the solve; averaged over offsets it is the
    continuous catenary's within 0.2 % (test_network_stiffness_over_offsets_is_the_catenarys)."""
    cfg = config.load(FILES / f"{name}.dat")
    ns = NetworkStatics(cfg)
    q = np.array(cfg.bodies[0].initial_pose)
    lines = ns.lines(q)
    ms = _moorpy(name)
    for ln, mp in zip(lines, ms.lineList):
        assert ln.fairlead_tension == pytest.approx(mp.TB, rel=0.005)
        assert ln.anchor_tension == pytest.approx(mp.TA, rel=0.005)
    free = [p for p in ms.pointList if p.type == 0]
    pts = ns.points(q)
    assert len(pts) == len(free)
    for p in free:
        np.testing.assert_allclose(pts[f"point{p.number}"], p.r, atol=0.1)
    K = ns.stiffness(q)
    KA = np.asarray(ms.getCoupledStiffnessA(lines_only=True))[:n, :n]
    np.testing.assert_allclose(np.diag(K)[:3], np.diag(KA)[:3], rtol=0.04)
    if n == 6:
        np.testing.assert_allclose(np.diag(K)[3:], np.diag(KA)[3:], rtol=0.005)
    np.testing.assert_allclose(K[:3, :3], K[:3, :3].T, rtol=0, atol=1e-3 * np.max(np.abs(K)))


def _secants(statics, q0, span):
    """The translational stiffness over +-``span`` m about ``q0``: -(F(q0 + d) - F(q0 - d)) / 2d
    per axis, N/m."""
    out = []
    for d in range(3):
        up, down = q0.copy(), q0.copy()
        up[d] += span
        down[d] -= span
        out.append(-(statics.wrench(up)[d] - statics.wrench(down)[d]) / (2.0 * span))
    return np.array(out)


def _with_segments(name, factor):
    """The MoorDyn file's network with ``factor`` times the segments on every line."""
    from mooring_ros.core import moordyn_file
    d = moordyn_file.parse((FILES / f"{name}.dat").read_text(), f"{name}.dat").config
    for ln in d["lines"]:
        ln["segments"] *= factor
    return config.from_dict(d)


def test_network_stiffness_over_offsets_is_the_catenarys():
    """The lumped-mass network's stiffness (the shipped segments) over +-4 m of offset (a few
    touch-down node passages) is the continuous catenary network's (core/catenary_network.py,
    within 0.04 % of MoorPy: test_catenary_network_statics_match_moorpy) over the same offsets,
    within 0.5 % (measured clump -0.07, +0.11, +0.07 %; buoy -0.16, -0.04, +0.01 %; shared line
    -0.10, -0.25, -0.62 %), though the tangent at the pose differs by up to 1.5 % (the
    touch-down's sawtooth: test_lumped_touchdown_sawtooth_is_first_order_in_the_segments)."""
    from mooring_ros.core.catenary_network import CatenaryNetworkStatics
    cfg = config.load(FILES / "chain_polyester_clump.dat")
    q0 = np.array(cfg.bodies[0].initial_pose, dtype=float)
    lumped = _secants(NetworkStatics(cfg), q0, 4.0)
    continuous = _secants(CatenaryNetworkStatics(cfg), q0, 4.0)
    np.testing.assert_allclose(lumped, continuous, rtol=0.005)


@pytest.mark.slow
def test_lumped_touchdown_sawtooth_is_first_order_in_the_segments():
    """The shared line's heave stiffness at offsets -8..8 m (0.2 m apart) of lumped masses
    against the continuous catenary network's: each node leaving the bed at the touch-down
    makes the tangent stiffness a sawtooth about the continuous one, whose range falls as the
    segments double (measured 17.3, 7.5, 3.3 % at 1x, 2x, 4x the segments: order 1.1-1.2) and
    whose mean over the offsets is the continuous stiffness (measured -0.56, +0.03, +0.03 %).
    The lumped-mass network's tangent at one pose is therefore within the sawtooth's half range
    of MoorPy's continuous one (the 4 % of test_network_statics_match_moorpy), not 0.5 %."""
    from mooring_ros.core.catenary_network import CatenaryNetworkStatics
    cfg = config.load(FILES / "shared_line.dat")
    q0 = np.array(cfg.bodies[0].initial_pose, dtype=float)
    xs = np.linspace(-8.0, 8.0, 81)

    def local(statics):
        F = []
        for x in xs:
            q = q0.copy()
            q[2] += x
            F.append(statics.wrench(q)[2])
        return -np.gradient(np.array(F), xs)[1:-1]

    continuous = local(CatenaryNetworkStatics(cfg))
    ranges, means = [], []
    for factor in (1, 2, 4):
        dev = local(NetworkStatics(_with_segments("shared_line", factor))) / continuous - 1.0
        ranges.append(float(np.ptp(dev)))
        means.append(float(np.mean(dev)))
    assert ranges[0] == pytest.approx(0.173, rel=0.05)
    order = np.log2(np.array(ranges[:-1]) / np.array(ranges[1:]))
    assert np.all(order > 1.0) and np.all(order < 1.4)
    assert abs(means[0]) < 0.007 and max(abs(m) for m in means[1:]) < 0.001


def test_single_leg_sway_stiffness_is_h_over_r():
    """A single leg on a frictionless seabed turns about its anchor in plan view: the sway
    stiffness is H / R (H the horizontal tension, the same in every section; R = 710 m from
    the anchor to the fairlead)."""
    ns = NetworkStatics(config.load(FILES / "chain_polyester_clump.dat"))
    lines = ns.lines(np.zeros(6))
    H = [ln.horizontal_tension for ln in lines]
    assert H == pytest.approx([H[0]] * 3, rel=1e-9)
    assert ns.stiffness(np.zeros(6))[1, 1] == pytest.approx(H[0] / 710.0, rel=1e-3)


def test_statics_command_on_a_network(tmp_path, capsys):
    assert cli_main("statics", "chain_polyester_clump", "--output", tmp_path) == 0
    out = capsys.readouterr().out
    assert "quasi-static supports" not in out and "free points (world, m): point2" in out
    data = json.loads((tmp_path / "statics.json").read_text())
    assert set(data["points"]) == {"point2", "point3"}
    assert np.array(data["stiffness"]).shape == (6, 6)
    assert data["lines"]["line3"]["fairlead_tension"] == pytest.approx(2.713e5, rel=1e-3)


def test_statics_environment_flags(tmp_path, capsys):
    text = (FILES / "chain_polyester_clump.dat").read_text()
    f = tmp_path / "no_depth.dat"
    f.write_text(text.replace("150       WtrDpth\n", "").replace("9.81      g\n", ""))
    assert cli_main("statics", f) == 2
    assert "--water-depth" in capsys.readouterr().err
    assert cli_main("statics", f, "--water-depth", "150", "--gravity", "9.81",
                    "--water-density", "1025", "--output", tmp_path / "a") == 0
    a = json.loads((tmp_path / "a" / "statics.json").read_text())
    assert cli_main("statics", FILES / "chain_polyester_clump.dat", "--output",
                    tmp_path / "b") == 0
    b = json.loads((tmp_path / "b" / "statics.json").read_text())
    assert a["force"] == pytest.approx(b["force"], rel=1e-9)
    assert cli_main("statics", f, "--water-depth", "150", "--gravity", "0") == 2
    assert "--gravity: must be > 0" in capsys.readouterr().err
    assert Path(tmp_path / "a" / "stiffness.csv").is_file()


@pytest.mark.parametrize("name", ["chain_polyester_clump", "lazy_wave_buoy", "shared_line",
                                  "oc3_hywind_delta"])
def test_catenary_network_statics_match_moorpy(name, capsys):
    """``statics --mode quasi-static`` (a catenary per section, free points in equilibrium, as
    MoorPy; the OC3 delta connection too, tensions only): end tensions within 0.5 % of MoorPy
    (measured < 2e-5 %), free points within 1 mm, the stiffness (translational block; the shared line's rotational block too) within
    0.5 % of the block's largest term of MoorPy's analytic one (getCoupledStiffnessA):
    measured within 0.04 % term by term, except the clump network's heave term, +0.57 % of
    itself (MoorPy's own central differences of its equilibrium, 1 cm steps, give 265.65 N/m,
    ours 265.68 N/m: MoorPy's analytic value is the one off there)."""
    from mooring_ros.core.catenary_network import CatenaryNetworkStatics
    cfg = config.load(FILES / f"{name}.dat")
    cs = CatenaryNetworkStatics(cfg)
    q = np.array(cfg.bodies[0].initial_pose)
    ms = _moorpy(name)
    for ln, mp in zip(cs.lines(q), ms.lineList):
        assert ln.fairlead_tension == pytest.approx(mp.TB, rel=0.005)
        assert ln.anchor_tension == pytest.approx(mp.TA, rel=0.005)
    for p in (p for p in ms.pointList if p.type == 0):
        np.testing.assert_allclose(cs.points(q)[f"point{p.number}"], p.r, atol=1e-3)
    if name == "oc3_hywind_delta":     # (MoorPy couples its nine Vessel points, not a body)
        return
    K = cs.stiffness(q)
    n = 6 if name == "shared_line" else 3
    ref = np.asarray(ms.getCoupledStiffnessA(lines_only=True))[:n, :n]
    for k in range(n // 3):      # translations, rotations
        b = slice(3 * k, 3 * k + 3)
        np.testing.assert_allclose(K[b, b], ref[b, b], rtol=0,
                                   atol=0.005 * np.max(np.abs(ref[b, b])))
    assert cli_main("statics", FILES / f"{name}.dat", "--mode", "quasi-static") == 0
    assert "stiffness K" in capsys.readouterr().out


def test_quasi_static_network_run_matches_moorpy_at_a_moved_pose(tmp_path):
    """``simulate --mode quasi-static`` on the clump network: at t = 2.5 s of surge 2 sin(2 pi
    t / 10) the fairlead is 2 m further out; the end tensions are MoorPy's equilibrium with its
    Vessel point moved there, within 0.5 % (measured < 1e-4 %); the wrench is the fairlead
    line's pull."""
    out = tmp_path / "qs.csv"
    assert cli_main("simulate", FILES / "chain_polyester_clump.dat", "--mode", "quasi-static",
                    "--harmonic", "surge", "2", "10", "--duration", "2.5", "--output-dt",
                    "0.5", "--output", out, "--quiet") == 0
    from mooring_ros.io.results import read_csv
    head, rows = read_csv(out)
    last = dict(zip(head, rows[-1]))
    assert last["time"] == pytest.approx(2.5)
    ms = _moorpy("chain_polyester_clump")
    cp = [p for p in ms.pointList if p.type == -1][0]
    cp.setPosition(np.array(cp.r, dtype=float) + [2.0, 0.0, 0.0])
    ms.solveEquilibrium(tol=1e-7, maxIter=5000)
    for j, mp in enumerate(ms.lineList):
        assert last[f"line{j + 1}.fairlead_tension"] == pytest.approx(mp.TB, rel=0.005)
        assert last[f"line{j + 1}.anchor_tension"] == pytest.approx(mp.TA, rel=0.005)
    f = np.array([last["force_x"], last["force_y"], last["force_z"]])
    assert np.linalg.norm(f) == pytest.approx(last["line3.fairlead_tension"], rel=1e-9)
    assert cli_main("simulate", FILES / "chain_polyester_clump.dat", "--mode", "quasi-static",
                    "--harmonic", "surge", "2", "10", "--duration", "1", "--output",
                    tmp_path / "o.csv", "--channels", tmp_path / "c.csv", "--quiet") == 2


@pytest.mark.slow
def test_compare_runs_on_a_network(tmp_path):
    """``compare`` on a network (no longer refused): both runs written; the quasi-static run's
    static start is the dynamic one's within 0.2 % (catenary against lumped mass), but at the
    moving fairlead (1.26 m/s at t = 0: the fairlead segment's damping in the dynamic run)."""
    from mooring_ros.io.results import read_csv
    assert cli_main("compare", "chain_polyester_clump", "--harmonic", "surge", "2", "10",
                    "--duration", "2", "--output-dt", "0.1", "--output", tmp_path,
                    "--quiet") == 0
    _, dyn = read_csv(tmp_path / "dynamic.csv")
    _, qs = read_csv(tmp_path / "quasi_static.csv")
    keep = [1, 2, 3, 4, 6]     # not line3's fairlead: the damping of the moving fairlead
    np.testing.assert_allclose(qs[0, keep], dyn[0, keep], rtol=0.002)
