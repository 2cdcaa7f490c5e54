"""Rods and free bodies against MoorDyn-C 2.7.2 (PyPI ``moordyn``) on the same files
(test/moordyn_cases, README there). Issue 23 asks for forces within 1 %, positions within 1 %
of their travel; the terms are MoorDyn's, so the runs agree to round-off (measured: 1e-14 of
the rods' velocities, 7e-8 deg of the body's pitch over 150 s) and the tests hold them to
TIGHT of those scales. Slow (MoorDyn runs)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core.rigid import RigidSystem, load_model
from support.moordyn_runner import probe_moordyn, quiet_stdout

pytestmark = pytest.mark.slow
CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
DTC = 0.05
TIGHT = 1e-6


def _copy(name: str) -> str:
    """The case file in a fresh folder (MoorDyn writes its .out files next to its input)."""
    import shutil
    import tempfile

    target = Path(tempfile.mkdtemp(prefix="md23_")) / name
    shutil.copy(CASES / name, target)
    return str(target)


def _moordyn(name: str, duration: float, probe):
    """MoorDyn on the file, stepped by DTC with no coupled input; ``probe(md, system)`` after
    every step returns the row kept."""
    pytest.importorskip("moordyn")
    return probe_moordyn(_copy(name), duration, DTC, probe)


def test_sinking_rods_follow_moordyn():
    def probe(md, system):
        r1, r2 = md.GetRod(system, 1), md.GetRod(system, 2)
        return [md.GetRodNodeVel(r1, 0)[2], md.GetRodNodeVel(r2, 0)[2],
                md.GetRodNodePos(r1, 0)[2], md.GetRodNodePos(r2, 0)[2]]

    ref = _moordyn("rod_sinking.dat", 20.0, probe)
    s = RigidSystem(load_model(CASES / "rod_sinking.dat"))
    _, ours = s.run(20.0, DTC, ["ROD1VZ", "ROD2VZ", "ROD1PZ", "ROD2PZ"])
    ours = ours[1:]
    for k in (0, 1):                                    # velocities, of the terminal one
        assert np.max(np.abs(ours[:, k] - ref[:, k])) < TIGHT * np.max(np.abs(ref[:, k]))
    for k in (2, 3):                                    # positions, of the travel
        travel = np.ptp(ref[:, k])
        assert np.max(np.abs(ours[:, k] - ref[:, k])) < TIGHT * travel


def test_surface_piercing_rods_carry_moordyns_forces():
    moordyn = pytest.importorskip("moordyn")
    with quiet_stdout():
        system = moordyn.Create(_copy("rod_surface_piercing.dat"))
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        x = []
        for i in (1, 2):
            rod = moordyn.GetRod(system, i)
            x += list(moordyn.GetRodNodePos(rod, 0)) + [0.0, 0.0, 0.0]
        moordyn.Init(system, x, [0.0] * len(x))
        f = np.array(moordyn.Step(system, x, [0.0] * len(x), 0.0, DTC)).reshape(2, 6)
        moordyn.Close(system)
    ours = RigidSystem(load_model(CASES / "rod_surface_piercing.dat")).arrays["rod_F6"]
    for i in (0, 1):
        scale = np.abs(f[i]).max()
        np.testing.assert_allclose(ours[i, [2, 4]], f[i, [2, 4]], rtol=TIGHT)
        assert np.abs(ours[i] - f[i]).max() < TIGHT * scale


def _peaks(t, x):
    i = [k for k in range(1, len(x) - 1)
         if abs(x[k]) > abs(x[k - 1]) and abs(x[k]) >= abs(x[k + 1])]
    return t[i], x[i]


def test_free_body_pitch_decay_follows_moordyn():
    """The body of two surface-piercing columns released at 45 degrees pitch: the peaks of the
    decay (amplitude and time) and the surge and heave it ends at, over 120 s."""
    def probe(md, system):
        b = md.GetBody(system, 1)
        r, _ = md.GetBodyState(b)
        return [np.degrees(r[4]), r[0], r[2]]

    T = 120.0
    ref = _moordyn("body_pitch_decay.dat", T, probe)
    s = RigidSystem(load_model(CASES / "body_pitch_decay.dat"))
    t, ours = s.run(T, DTC, ["BODY1RY", "BODY1PX", "BODY1PZ"])
    t, ours = t[1:], ours[1:]
    tp_ref, p_ref = _peaks(t, ref[:, 0])
    tp, p = _peaks(t, ours[:, 0])
    n = min(len(p), len(p_ref), 20)
    assert n >= 20
    assert np.max(np.abs(p[:n] - p_ref[:n])) < TIGHT * 45.0
    assert np.max(np.abs(tp[:n] - tp_ref[:n])) < 1e-9
    for k in (1, 2):
        travel = np.ptp(ref[:, k])
        assert np.max(np.abs(ours[:, k] - ref[:, k])) < TIGHT * travel
