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


def test_rods_in_regular_waves_carry_moordyns_forces(tmp_path, monkeypatch):
    """Three held surface-piercing rods in a regular wave (WaveKin 7, 1 m, 8 s, depth 100 m):
    each rod's force and moment about end A (MoorDyn: what ``Step`` returns for a coupled rod)
    over 8-24 s, its mean and amplitude (half the range) within 1 % of MoorDyn's amplitude,
    and every sample within 1 % of it. The vertical force of the vertical rods is the end's
    axial inertia term alone on both sides (MoorDyn 2.7 has no dynamic pressure on the caps),
    their horizontal force transverse inertia and drag below the moving surface."""
    import math
    import shutil

    moordyn = pytest.importorskip("moordyn")
    shutil.copy(CASES / "rod_in_waves.dat", tmp_path)
    w = 2.0 * math.pi / 8.0
    (tmp_path / "wave_frequencies.txt").write_text(f"0.0 0.0 0.0\n{w!r} 0.0 1.0 0.0\n")
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "rod_in_waves.dat"
    dtc, T = 0.01, 24.0
    with quiet_stdout():
        system = moordyn.Create(str(path))
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        x = []
        for i in (1, 2, 3):
            x += list(moordyn.GetRodNodePos(moordyn.GetRod(system, i), 0)) + [0.0] * 3
        moordyn.Init(system, x, [0.0] * len(x))
        ref = []
        for k in range(int(round(T / dtc))):
            ref.append(moordyn.Step(system, x, [0.0] * len(x), k * dtc, dtc))
        moordyn.Close(system)
    ref = np.array(ref).reshape(-1, 3, 6)
    s = RigidSystem(load_model(path))
    ours = []
    for _ in range(len(ref)):
        s.advance(dtc)
        ours.append(s.arrays["rod_F6"].copy())
    ours = np.array(ours)
    keep = dtc * np.arange(1, len(ref) + 1) > 8.0
    for i in range(3):
        for c in (0, 2, 4):
            a, b = ref[keep, i, c], ours[keep, i, c]
            amp = 0.5 * np.ptp(a)
            if amp < 1.0:                   # (none: FZ of a vertical rod is 226 N)
                continue
            print(f"rod {i + 1} F6[{c}]: amplitude {amp:.6g} (MoorDyn) {0.5 * np.ptp(b):.6g} "
                  f"(ours), means {a.mean():.6g} {b.mean():.6g}, largest difference "
                  f"{np.abs(b - a).max() / amp:.2%} of the amplitude")
            assert 0.5 * np.ptp(b) == pytest.approx(amp, rel=0.01), (i, c)
            assert abs(b.mean() - a.mean()) < 0.01 * amp, (i, c)
            assert np.abs(b - a).max() < 0.01 * amp, (i, c)


def _driven(name: str, motion_name: str, objects, rod: int, node: int, T: float = 30.0):
    """The file driven by its motion file (read as ``simulate --motion`` reads it) in MoorDyn-C,
    fed the same processed inputs (position and velocity at each 0.01 s coupling step's start),
    and here: (MoorDyn's Step returns, its rod ``rod``'s node ``node``, the system, ours of
    the latter) per step."""
    from mooring_ros.io.driver_inputs import read_rigid_inputs

    moordyn = pytest.importorskip("moordyn")
    path = _copy(name)
    model = load_model(path)
    motion = read_rigid_inputs(CASES / motion_name, model)
    dtc = 0.01

    def coupled(t):
        x, v = [], []
        for obj in objects:
            c, d = motion[obj].coordinates(t)
            x += list(c)
            v += list(d)
        return x, v

    with quiet_stdout():
        system = moordyn.Create(path)
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        moordyn.Init(system, *coupled(0.0))
        ref, ref_b = [], []
        for k in range(int(round(T / dtc))):
            ref.append(moordyn.Step(system, *coupled(k * dtc), k * dtc, dtc))
            ref_b.append(moordyn.GetRodNodePos(moordyn.GetRod(system, rod), node))
        moordyn.Close(system)
    s = RigidSystem(model, motion=motion)
    ours_b = []
    ours = []
    for _ in range(len(ref)):
        s.advance(dtc)
        ours.append(s.body_force(0) if model.bodies else s.rod_force(0))
        ours_b.append(s.rod_nodes(rod - 1)[node])
    keep = dtc * np.arange(1, len(ref) + 1) > 6.0
    return np.array(ref), np.array(ref_b), np.array(ours), np.array(ours_b), keep


def _agree(what, ref, ours, keep, ref_b, ours_b):
    """End B within 1e-4 of its travel; surge force, heave force and pitch moment: amplitude
    and mean within 1 % of the amplitude, every sample within 1.5 %; nothing out of plane."""
    for c in (0, 2):
        assert np.abs(ours_b[:, c] - ref_b[:, c]).max() < 1e-4 * np.ptp(ref_b[:, c])
    for c in (0, 2, 4):
        a, b = ref[keep, c], ours[keep, c]
        amp = 0.5 * np.ptp(a)
        print(f"{what} F6[{c}]: amplitude {amp:.6g} (MoorDyn) {0.5 * np.ptp(b):.6g} (ours), "
              f"means {a.mean():.6g} {b.mean():.6g}, largest difference "
              f"{np.abs(b - a).max() / amp:.2%} of the amplitude")
        assert 0.5 * np.ptp(b) == pytest.approx(amp, rel=0.01)
        assert abs(b.mean() - a.mean()) < 0.01 * amp
        assert np.abs(b - a).max() < 0.015 * amp
    assert np.abs(ours[:, [1, 3, 5]]).max() < 1e-6 * np.abs(ours).max()     # in its plane


def test_coupled_rod_driven_by_a_motion_file_follows_moordyn():
    """rods_driven.dat with rods_driven_motion.dat (MoorDyn's driver order: time, 6 columns of
    Coupled rod 1, 3 of CoupledPinned rod 2). Rod 1 surges 2 m and pitches 5 degrees: its end
    B follows MoorDyn's, and the force and moment it returns to its driver (F6 less its
    inertial reaction M6 a6: MoorDyn-C's ``Step``) agree over 6-30 s (:func:`_agree`; every
    sample within 1.5 %: MoorDyn's acceleration is the input velocity's change over the
    previous coupling step, ours over the last time step). Rod 2 is not compared: MoorDyn-C
    2.7.2 keeps a CoupledPinned rod's axis at its input orientation (a heavy one tilted 30
    degrees does not swing: see test_rigid.py for its check)."""
    ref, ref_b, ours, ours_b, keep = _driven("rods_driven.dat", "rods_driven_motion.dat",
                                             ("rod1", "rod2"), 1, 25)
    assert ref.shape[1] == 9
    _agree("rod 1", ref[:, :6], ours, keep, ref_b, ours_b)


def test_coupled_body_driven_by_a_motion_file_follows_moordyn():
    """body_driven.dat with body_driven_motion.dat (time, 6 columns of Coupled body 1): the
    body surges 2 m and pitches 5 degrees with a surface-piercing column fixed to it; the
    column's end B follows MoorDyn's, and the load the body returns to its driver agrees
    (:func:`_agree`): its rods' loads less their inertial reaction, without the body's own
    weight and mass (MoorDyn-C 2.7.2's ``Step``: a coupled body's own mass is the driver's)."""
    ref, ref_b, ours, ours_b, keep = _driven("body_driven.dat", "body_driven_motion.dat",
                                             ("body1",), 1, 25)
    _agree("body 1", ref, ours, keep, ref_b, ours_b)


def test_rod_pinned_to_a_body_swings_as_moordyns():
    """rod_pinned_to_body.dat: a heavy rod pinned to a Fixed body (Body1Pinned) and the same
    rod Pinned in place 30 m away, released 30 degrees from hanging in still water: both ends
    B follow MoorDyn's over 10 s within TIGHT of their travel."""
    def probe(md, system):
        return (list(md.GetRodNodePos(md.GetRod(system, 1), 20))
                + list(md.GetRodNodePos(md.GetRod(system, 2), 20)))

    ref = _moordyn("rod_pinned_to_body.dat", 10.0, probe)
    s = RigidSystem(load_model(CASES / "rod_pinned_to_body.dat"))
    ours = []
    for _ in range(len(ref)):
        s.advance(DTC)
        ours.append(np.concatenate([s.rod_nodes(0)[-1], s.rod_nodes(1)[-1]]))
    ours = np.array(ours)
    for c in (0, 2, 3, 5):
        assert np.ptp(ref[:, c]) > 1.0
        assert np.abs(ours[:, c] - ref[:, c]).max() < TIGHT * np.ptp(ref[:, c])
