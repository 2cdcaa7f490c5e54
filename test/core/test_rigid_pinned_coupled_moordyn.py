"""A rod pinned to a coupled body and Vessel points in files with lines and rods (issue 23
item 1's last two refusals) against MoorDyn-C 2.7.2 (PyPI ``moordyn``) driven with the same
motion (test/moordyn_cases, their README's sections (m) and (n)). Slow (MoorDyn runs, the
compiled terms, 30 s of simulated time each).

body_pinned_rod_lines.dat: a Coupled body surging 3 m at 12 s (body_rod_lines_motion.dat)
with a pile pinned 5 m below it (Body1Pinned) tilted by a chain from its end B, and a chain on
the body. MoorDyn-C turns a pinned rod by its moments about the pin alone (M_rr w' = F_r: the
pin's acceleration gives it no inertial moment) and hands the body the rod's force less its
mass times the body's acceleration, as if the rod were fixed to it (no M_tr w' of its swing).
Here the pin's acceleration turns the rod (M_rr w' = F_r - M_rt a_pin: the pendulum on an
accelerating pivot, test_rigid_pinned_coupled.py) and the body takes the pin's force. Measured
over 12-30 s: the tilt's amplitude 6.31 degrees (MoorDyn-C 5.76), its mean 17.26 (16.85); with
the pin's acceleration taken out (MoorDyn-C's equations) 5.758 and 16.851, the body's load in
MoorDyn-C's form within 1 % of its amplitudes: the difference is that term, nothing else."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import rigid_coupled, rigid_lines
from mooring_ros.core.rigid_lines_driven import DrivenRigidLineSystem
from mooring_ros.io.driver_inputs import read_rigid_lines_inputs
from mooring_ros.io.motion import PointSeries, TimeSeriesMotion
from support import cli_main
from support.moordyn_runner import quiet_stdout, run_moordyn_out

pytestmark = pytest.mark.slow
CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
PIN = CASES / "body_pinned_rod_lines.dat"
MOTION = CASES / "body_rod_lines_motion.dat"
SETTLED = 12.0          # s
DTC, STEPS = 0.01, 3000


def _stats(x):
    return x.mean(), 0.5 * np.ptp(x), x.max()


def _agree(what, ref, ours, peak=False, rel=0.01):
    """Amplitude within ``rel`` and mean within ``rel`` of it (``peak``: peak and mean within
    ``rel``)."""
    (m, a, p), (mo, ao, po) = _stats(ref), _stats(ours)
    print(f"{what}: MoorDyn mean {m:.6g} amplitude {a:.6g} peak {p:.6g}; ours {mo:.6g} "
          f"{ao:.6g} {po:.6g}")
    if peak:
        assert po == pytest.approx(p, rel=rel) and mo == pytest.approx(m, rel=rel), what
    else:
        assert ao == pytest.approx(a, rel=rel) and abs(mo - m) < rel * a, what


def _tilt(a, b):
    """Degrees from hanging, + toward +x."""
    q = np.asarray(b) - np.asarray(a)
    return np.degrees(np.arctan2(q[..., 0], -q[..., 2]))


@pytest.fixture(scope="module")
def moordyn_pin(tmp_path_factory):
    """MoorDyn-C on body_pinned_rod_lines.dat, each coupling step fed the motion at its start:
    per step end (time, the body's load (6), the rod's tilt, the chains' end tensions)."""
    moordyn = pytest.importorskip("moordyn")
    path = tmp_path_factory.mktemp("mdpin") / PIN.name
    shutil.copyfile(PIN, path)
    data = np.loadtxt(MOTION)
    m = TimeSeriesMotion(data[:, 0], data[:, 1:])
    out = []
    with quiet_stdout():
        md = moordyn.Create(str(path))
        moordyn.SetVerbosity(md, moordyn.LEVEL_NONE)
        x, v = m.coordinates(0.0)
        moordyn.Init(md, list(x), list(v))
        rod = moordyn.GetRod(md, 1)
        lines = [moordyn.GetLine(md, k) for k in (1, 2)]
        for k in range(STEPS):
            x, v = m.coordinates(k * DTC)
            f = moordyn.Step(md, list(x), list(v), k * DTC, DTC)
            tilt = _tilt(moordyn.GetRodNodePos(rod, 0), moordyn.GetRodNodePos(rod, 20))
            out.append([(k + 1) * DTC, *f, tilt, *(moordyn.GetLineFairTen(ln) for ln in lines)])
        moordyn.Close(md)
    return np.array(out)


def _ours():
    """The same here (DrivenRigidLineSystem stepped to each coupling step's end), with the
    body's load in MoorDyn-C's form too: its chain's force on it and the rod's net force less
    the rod's mass times the body's acceleration."""
    s = rigid_lines.load(PIN, system=DrivenRigidLineSystem, driven=True)
    bodies, _, _ = read_rigid_lines_inputs(MOTION, s.system.cfg, s.rs.model)
    body = bodies["body1"]
    s.initialize(0.0, *body(0.0))
    A, R = s.rigid_arrays, s.rs
    on_body = A["att_kind"] == 2
    out = []
    for k in range(1, STEPS + 1):
        o = s.step(k * DTC, *body(k * DTC))
        n = R.rod_nodes(0)
        md_form = A["att_F"][on_body].sum(axis=0) + A["rod_F6"][0, :3] - (
            A["rod_M6"][0, :3, :3] @ R.body_a6[0, :3])
        out.append([k * DTC, *R.body_force(0), _tilt(n[0], n[-1]), *o.fairlead_line_tension,
                    *md_form])
    return np.array(out)


def test_a_rod_pinned_to_a_coupled_body_with_lines_against_moordyn(moordyn_pin):
    """The body's chain's tension at its peak and in mean, the rod's chain's and the body's
    heave load in mean within 1 % of MoorDyn-C; the rod's tilt in mean within 3 % and in
    amplitude 5-15 % above MoorDyn-C's (the pin's acceleration's inertial moment, which
    MoorDyn-C leaves out)."""
    ref, ours = moordyn_pin, _ours()
    np.testing.assert_allclose(ours[:, 0], ref[:, 0], atol=1e-9)
    keep = ref[:, 0] > SETTLED
    r, o = ref[keep], ours[keep]
    _agree("line 2 (the body's chain) tension", r[:, 9], o[:, 9], peak=True)
    assert o[:, 8].mean() == pytest.approx(r[:, 8].mean(), rel=0.01)
    assert o[:, 3].mean() == pytest.approx(r[:, 3].mean(), rel=0.01)
    assert o[:, 7].mean() == pytest.approx(r[:, 7].mean(), rel=0.03)
    ratio = 0.5 * np.ptp(o[:, 7]) / (0.5 * np.ptp(r[:, 7]))
    print(f"tilt amplitude: ours / MoorDyn-C {ratio:.4f}")
    assert 1.05 < ratio < 1.15


def test_without_the_pins_acceleration_a_rod_pinned_to_a_coupled_body_is_moordyns(
        moordyn_pin, monkeypatch):
    """MoorDyn-C's equations here (the pin's acceleration taken out of the rod's turning): the
    rod's tilt, its chain's tension (peak and mean) and the body's surge and heave load in
    MoorDyn-C's form (amplitude, mean) within 1 % of MoorDyn-C: what MoorDyn-C computes
    differs from this package's only by the pin's acceleration and the swing's inertia on
    the body."""
    monkeypatch.setattr(rigid_coupled, "pin_acceleration", lambda *a: np.zeros(3))
    ref, ours = moordyn_pin, _ours()
    keep = ref[:, 0] > SETTLED
    r, o = ref[keep], ours[keep]
    _agree("rod tilt (degrees)", r[:, 7], o[:, 7])
    _agree("line 1 (the rod's chain) tension", r[:, 8], o[:, 8], peak=True)
    _agree("body FX (MoorDyn-C's form)", r[:, 1], o[:, 10])
    _agree("body FZ (MoorDyn-C's form)", r[:, 3], o[:, 12])


def test_vessel_points_with_rods_driven_by_a_motion_file_follow_moordyn(tmp_path):
    """``simulate vessel_points_rod.dat --motion vessel_points_rod_motion.dat`` (the Vessel
    points one by one, 3 columns each, as MoorDyn-C takes them) writes FAIRTEN1 (the chain
    to the pile's top) and FAIRTEN2 as MoorDyn-C driven with the same file: at their peak and
    in mean within 1 %."""
    pytest.importorskip("moordyn")
    path, motion = CASES / "vessel_points_rod.dat", CASES / "vessel_points_rod_motion.dat"
    data = np.loadtxt(motion)
    m = PointSeries(data[:, 0], data[:, 1:])
    names, ref = run_moordyn_out(path, m.coordinates, data[:, 0], tmp_path / "md")
    channels = tmp_path / "c.csv"
    assert cli_main("simulate", path, "--motion", motion, "--output-dt", 0.01, "--output",
                    tmp_path / "o.csv", "--channels", channels, "--quiet") == 0
    with open(channels) as f:
        header = f.readline().strip().split(",")
    ours = np.loadtxt(channels, delimiter=",", skiprows=1)
    assert header == names == ["Time", "FAIRTEN1", "FAIRTEN2"] and ours.shape == ref.shape
    keep = ref[:, 0] > SETTLED
    for c in (1, 2):
        _agree(names[c], ref[keep, c], ours[keep, c], peak=True)
