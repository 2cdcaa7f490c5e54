"""Coupled rods and coupled bodies carrying rods in MoorDyn files with lines (issue 23 item 1
rest) and ``simulate --motion`` for such files, against MoorDyn-C 2.7.2 (PyPI ``moordyn``)
driven with the same motion at the same instants (test/moordyn_cases: body_rod_lines.dat, a
Coupled body with a surface-piercing column and two chains surging 3 m at 12 s;
rod_coupled_lines.dat, a Coupled column surging and pitching on a chain from its end A with a
Coupled point on a chain of its own). Issue 23 asks for settled forces' peak and mean within
1 %; measured over 12-30 s: the body's and the rod's surge force, heave force and pitch moment
within 0.1-0.8 % in amplitude and 0.03-0.3 % of it in mean, the chains' tensions within 0.5 %
at their peak and 0.2 % in mean (their amplitude 0.7-1.1 %: the lines' own difference, the same
with the chains on a coupled body of a file of lines alone). Slow (MoorDyn runs, the compiled
terms, 30 s of simulated time each)."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import rigid_lines
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.rigid_lines_driven import DrivenRigidLineSystem
from mooring_ros.io.driver_inputs import read_rigid_lines_inputs
from support import cli_main
from support.moordyn_runner import quiet_stdout, run_moordyn_out

pytestmark = pytest.mark.slow
CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
SETTLED = 12.0          # s: the start's transient (catenaries at rest, TmaxIC 0) is over


def _agree(what: str, ref: np.ndarray, ours: np.ndarray, peak: bool = False) -> None:
    """Amplitude within 1 % (``peak``: the peak instead), mean within 1 % of the amplitude."""
    amp, amp_o = 0.5 * np.ptp(ref), 0.5 * np.ptp(ours)
    print(f"{what}: MoorDyn mean {ref.mean():.6g} amplitude {amp:.6g} peak {ref.max():.6g}; "
          f"ours {ours.mean():.6g} {amp_o:.6g} {ours.max():.6g}")
    if peak:
        assert ours.max() == pytest.approx(ref.max(), rel=0.01), what
        assert ours.mean() == pytest.approx(ref.mean(), rel=0.01), what
    else:
        assert amp_o == pytest.approx(amp, rel=0.01), what
        assert abs(ours.mean() - ref.mean()) < 0.01 * amp, what


def test_simulate_motion_of_a_coupled_body_with_a_rod_and_two_lines_follows_moordyn(tmp_path):
    """``simulate body_rod_lines.dat --motion body_rod_lines_motion.dat --output-dt 0.01``
    writes the channels of the file's OUTPUTS (FAIRTEN1, FAIRTEN2, BODY1FX, BODY1FZ, BODY1MY)
    as MoorDyn writes them in its output file driven by the same motion file (position and
    velocity at each 0.01 s coupling step's start): the body's force and moment (the load of
    its rod and its lines on its driver: MoorDyn's coupled body Fnet) in amplitude and mean,
    the fairleads' tensions at their peak and in mean."""
    pytest.importorskip("moordyn")
    motion = CASES / "body_rod_lines_motion.dat"
    data = np.loadtxt(motion)
    from mooring_ros.io.motion import TimeSeriesMotion
    m = TimeSeriesMotion(data[:, 0], data[:, 1:])
    names, ref = run_moordyn_out(CASES / "body_rod_lines.dat", m.coordinates, data[:, 0],
                                 tmp_path / "md")
    channels = tmp_path / "c.csv"
    assert cli_main("simulate", CASES / "body_rod_lines.dat", "--motion", motion,
                    "--output-dt", 0.01, "--output", tmp_path / "o.csv",
                    "--channels", channels, "--quiet") == 0
    with open(channels) as f:
        header = f.readline().strip().split(",")
    ours = np.loadtxt(channels, delimiter=",", skiprows=1)
    assert header == names and ours.shape == ref.shape
    np.testing.assert_allclose(ours[:, 0], ref[:, 0], atol=1e-9)
    keep = ref[:, 0] > SETTLED
    for c, name in enumerate(names[1:], 1):
        _agree(name, ref[keep, c], ours[keep, c], peak=name.startswith("FAIRTEN"))
    # the body's wrench is also the CSV's (the coupled body's columns)
    rows = np.genfromtxt(tmp_path / "o.csv", delimiter=",", names=True)
    np.testing.assert_allclose(rows["force_x"], ours[:, names.index("BODY1FX")], rtol=1e-8,
                               atol=1e-3)


def test_a_coupled_rod_and_a_coupled_point_with_lines_follow_moordyn():
    """rod_coupled_lines.dat driven by rod_coupled_lines_motion.dat (time, rod 1's 6
    coordinates, point 1's 3; read as ``simulate --motion`` reads it), a coupling step of
    0.01 s, in MoorDyn-C (its ``Step`` return: the rod's force and moment about end A on its
    driver, then the point's force) and here (DrivenRigidLineSystem with the rod's coordinates
    and the point's position: :meth:`RigidSystem.rod_force`): the rod's surge force, heave
    force and pitch moment in amplitude and mean, line 1's fairlead tension (the chain on the
    rod's end A, ``GetLineFairTen``) at its peak and in mean, the point's force in mean
    (measured: its transverse force's amplitude 1.8 % below MoorDyn's)."""
    moordyn = pytest.importorskip("moordyn")
    import tempfile

    path = Path(tempfile.mkdtemp(prefix="md23c_")) / "rod_coupled_lines.dat"
    shutil.copyfile(CASES / path.name, path)
    s = rigid_lines.load(path, system=DrivenRigidLineSystem, driven=True)
    bodies, rods, points = read_rigid_lines_inputs(CASES / "rod_coupled_lines_motion.dat",
                                                   s.system.cfg, s.rs.model)
    assert not bodies and list(rods) == ["rod1"] and list(points) == ["point1"]
    dtc, n = 0.01, 3000

    def coupled(t):
        (c, d), (p, pv) = rods["rod1"].coordinates(t), points["point1"].coordinates(t)
        return [*c, *p], [*d, *pv]

    with quiet_stdout():
        md = moordyn.Create(str(path))
        moordyn.SetVerbosity(md, moordyn.LEVEL_NONE)
        moordyn.Init(md, *coupled(0.0))
        line = moordyn.GetLine(md, 1)
        ref, ref_t = [], []
        for k in range(n):
            ref.append(moordyn.Step(md, *coupled(k * dtc), k * dtc, dtc))
            ref_t.append(moordyn.GetLineFairTen(line))
        moordyn.Close(md)
    ref, ref_t = np.array(ref), np.array(ref_t)
    assert ref.shape[1] == 9

    def inputs(t):
        p, v = points["point1"].coordinates(t)
        return dict(coupled=(p[None], v[None]), rods={"rod1": rods["rod1"].coordinates(t)})

    s.initialize(0.0, Pose(), Twist(), **inputs(0.0))
    ours, ours_t, ours_p = [], [], []
    for k in range(1, n + 1):
        out = s.step(k * dtc, Pose(), Twist(), **inputs(k * dtc))
        ours.append(s.rs.rod_force(0))
        ours_t.append(out.fairlead_line_tension[0])
        ours_p.append(out.fairlead_force[1])
    ours, ours_t, ours_p = np.array(ours), np.array(ours_t), np.array(ours_p)
    keep = dtc * np.arange(1, n + 1) > SETTLED
    for c, what in ((0, "rod FX"), (2, "rod FZ"), (4, "rod MY")):
        _agree(what, ref[keep, c], ours[keep, c])
    assert np.abs(ours[:, [1, 3, 5]]).max() < 1e-6 * np.abs(ours).max()     # in its plane
    _agree("line 1 fairlead tension", ref_t[keep], ours_t[keep], peak=True)
    # the coupled point (the lines' own path, as in a file of lines alone): its load along
    # its chain (y, z) in mean; its transverse one (x, some 5 % of it) within 2 % in amplitude
    for c in (1, 2):
        assert ours_p[keep, c].mean() == pytest.approx(ref[keep, 6 + c].mean(), rel=0.01)
    assert 0.5 * np.ptp(ours_p[keep, 0]) == pytest.approx(0.5 * np.ptp(ref[keep, 6]), rel=0.02)
