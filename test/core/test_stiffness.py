"""Statics of the platforms: the 6x6 mooring stiffness matrix against MoorPy, offset curves,
the statics CLI."""
import json
import subprocess
import sys

import numpy as np
import pytest

from mooring_ros.core.stiffness import Statics
from support import load

PLATFORMS = ["oc4_semisubmersible", "umaine_spar", "umaine_tlp"]


def moorpy_system(cfg, pose):
    """The same lines in MoorPy: a coupled body at ``pose``, fixed anchors, fairleads on the
    body; the same submerged weight, EA and (frictionless) seabed."""
    import moorpy as mp
    env = cfg.environment
    ms = mp.System(depth=env.depth, rho=env.rho_w, g=env.g)
    ms.addBody(-1, np.array(pose, dtype=float))
    for ln in cfg.lines:
        t = ln.type
        w = t.submerged_mass_per_length(env.rho_w) * env.g
        ms.setLineType(name=ln.name, lineType=dict(m=t.mass_per_length, w=w, EA=t.EA,
                                                   d_vol=t.diameter, material="chain"))
        a = ms.addPoint(1, ln.anchor)
        f = ms.addPoint(1, ln.fairlead, body=1)
        ms.addLine(ln.length, ln.name, pointA=a.number, pointB=f.number)
    ms.initialize()
    return ms


def assert_matrix_close(K, ref, rel=0.01):
    """Entry by entry within ``rel``, with an absolute floor for entries that are zero by
    symmetry: 1e-3 of sqrt(K_ii K_jj) (units of both rows and columns)."""
    d = np.sqrt(np.abs(np.outer(np.diag(ref), np.diag(ref))))
    tol = rel * np.abs(ref) + 1e-3 * d
    bad = np.argwhere(np.abs(K - ref) > tol)
    assert len(bad) == 0, (f"K[{bad[0][0]},{bad[0][1]}] = {K[tuple(bad[0])]:.6g}, MoorPy "
                           f"{ref[tuple(bad[0])]:.6g}")


@pytest.mark.parametrize("name", PLATFORMS)
@pytest.mark.parametrize("pose", [(0, 0, 0, 0, 0, 0), (5.0, -2.0, 0.3, 0.005, 0.01, 0.02)])
def test_stiffness_matches_moorpy_getCoupledStiffness(name, pose):
    """MoorPy's central differences (its adaptive scheme) with a 5 cm / 1 mrad step (ours:
    1 mm / 0.1 mrad). At 1 cm MoorPy's catenary treats the TLP's vertical tendons as exactly
    vertical and loses their pendulum stiffness T / L; its catenary tolerance is tied to the
    step (0.05 dx), which sets the floor of the comparison of the near-zero couplings. The
    offset pose keeps every TLP tendon taut (larger pitch slackens one: a kink in the static
    solution that a finite step straddles)."""
    cfg = load(name)
    ref = moorpy_system(cfg, pose).getCoupledStiffness(dx=0.05, dth=0.001, lines_only=True)
    K = Statics(cfg).stiffness(pose)
    assert_matrix_close(K, ref)


def test_coupled_platform_stiffness_matches_moorpy_at_its_equilibrium():
    """The coupled platform's mooring stiffness (core.coupling.prepare: the generalized force's
    K by core.stiffness.stiffness, the one routine the statics command uses too) at the OC4
    static equilibrium against MoorPy's getCoupledStiffness of the same lines at that pose."""
    import math
    from mooring_ros.core import coupling, platform_config
    from mooring_ros.core.stiffness import STEPS, MooringStatics
    from support import CONFIG_DIR
    cfg = load("oc4_semisubmersible")
    model = platform_config.load(CONFIG_DIR / "platforms" / "oc4_semisubmersible.yaml")
    start = coupling.prepare(model, cfg)
    q = start.q_equilibrium
    assert np.all(np.abs(q[:3]) < 0.01) and np.all(np.abs(q[3:]) < math.radians(0.1))
    ref = moorpy_system(cfg, q).getCoupledStiffness(dx=0.05, dth=0.001, lines_only=True)
    assert_matrix_close(start.mooring_stiffness, ref)
    assert np.array_equal(start.mooring_stiffness, MooringStatics(cfg).stiffness(q))
    assert list(STEPS) == [1e-3] * 3 + [1e-4] * 3


@pytest.mark.parametrize("name", PLATFORMS)
def test_stiffness_physics(name):
    cfg = load(name)
    s = Statics(cfg)
    q = np.zeros(6)
    K = s.stiffness(q)
    # the translational block is the Hessian of the lines' energy: symmetric
    T = K[:3, :3]
    assert np.allclose(T, T.T, rtol=0, atol=1e-6 * np.max(np.abs(T)))
    assert np.all(np.diag(K) > 0.0)
    # symmetric layout: equal surge and sway, equal roll and pitch stiffness
    assert K[0, 0] == pytest.approx(K[1, 1], rel=1e-6)
    assert K[3, 3] == pytest.approx(K[4, 4], rel=1e-6)
    # a small surge offset: the restoring force is K dx
    off = s.sweep(q, "surge", [-0.1, 0.1])
    f0 = s.wrench(q)[0]
    assert (off[1, -1] - f0) == pytest.approx(-K[0, 0] * 0.1, rel=0.01)
    assert (off[0, -1] - f0) == pytest.approx(K[0, 0] * 0.1, rel=0.01)


def test_line_statics_against_moorpy():
    cfg = load("umaine_spar")
    pose = (10.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    ms = moorpy_system(cfg, pose)
    ms.solveEquilibrium()
    lines = Statics(cfg).lines(pose)
    for ln, mpl in zip(lines, ms.lineList):
        assert ln.fairlead_tension == pytest.approx(mpl.TB, rel=1e-4)
        assert ln.anchor_tension == pytest.approx(mpl.TA, rel=1e-4)
        assert ln.laid_length == pytest.approx(mpl.LBot, rel=1e-3, abs=1e-3)
    # moved towards line 1's anchor (+x): line 1 slackens (more of it laid, steeper at the
    # fairlead), lines 2 and 3 tighten
    assert lines[0].fairlead_tension < lines[1].fairlead_tension
    assert lines[0].laid_length > lines[1].laid_length
    assert lines[0].fairlead_angle > lines[1].fairlead_angle


def test_statics_cli(tmp_path):
    out = tmp_path / "st"
    p = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "statics", "oc4_semisubmersible",
                        "--offsets", "-10", "0", "10", "--output", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    res = json.loads((out / "statics.json").read_text())
    assert set(res["lines"]) == {"line1", "line2", "line3"}
    K = np.loadtxt(out / "stiffness.csv", delimiter=",")
    assert np.allclose(K, res["stiffness"], rtol=1e-9)
    rows = (out / "offsets.csv").read_text().splitlines()
    assert rows[0] == ("dof,offset,line1.fairlead_tension,line2.fairlead_tension,"
                       "line3.fairlead_tension,restoring_force")
    assert len(rows) == 1 + 3 * 3
    assert (out / "offsets.png").stat().st_size > 1000
    p = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "statics", "umaine_tlp",
                        "--pose", "0", "0", "0", "0", "0"], capture_output=True, text=True)
    assert p.returncode == 2
    # a fairlead pulled below the seabed: refused by the node's pose rule, naming the line and
    # the depth; past that rule (--no-tearing-check) the catenary refuses it as below its anchor
    p = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "statics", "umaine_tlp",
                        "--pose", "0", "0", "-175", "0", "0", "0"], capture_output=True, text=True)
    assert p.returncode == 2 and "3.5 m below the seabed" in p.stderr, p.stderr
    p = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "statics", "umaine_tlp",
                        "--pose", "0", "0", "-175", "0", "0", "0", "--no-tearing-check"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "above the anchor" in p.stderr, p.stderr
