"""Lines on rods and free bodies against MoorDyn-C 2.7.2 (PyPI ``moordyn``) on the same files
(test/moordyn_cases/buoy_rod_line.dat, a variant of it with a free point, body_three_lines.dat
and buoy_in_waves.dat; README there). Issue 23 asks for
settled forces' peak and mean within 1 % and positions within 1 % of their travel; the runs
agree far closer (measured: the buoy rod's end A within 5e-5 of its travel over 30 s, the
floating body's surge, heave and pitch within 4e-4 to 5e-3 of theirs and the fairleads' end
segment tensions within 0.2 % of their range over 60 s), and the tests hold them to 1 %.
Slow (MoorDyn runs and the compiled terms)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import rigid_lines
from support.moordyn_runner import probe_moordyn

pytestmark = pytest.mark.slow
CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
DTC = 0.05


def _copy(name: str, text: str | None = None) -> Path:
    """The case file (or ``text``) in a fresh folder: MoorDyn writes its .out files there."""
    import tempfile

    target = Path(tempfile.mkdtemp(prefix="md23_")) / name
    target.write_text((CASES / name).read_text() if text is None else text)
    return target


def _moordyn(target: Path, duration: float, probe):
    """MoorDyn on the file ``target``, stepped by DTC; ``probe(md, system)`` after every step
    returns the row kept."""
    pytest.importorskip("moordyn")
    return probe_moordyn(target, duration, DTC, probe)


def _ours(target: Path, duration: float, probe):
    s = rigid_lines.load(target)
    return np.array([probe(s, s.advance(DTC)) for _ in range(int(round(duration / DTC)))])


def _check(ours, ref, positions, forces, settled):
    """Positions within 1 % of their travel over the run; forces after ``settled`` rows: their
    mean and peak within 1 %."""
    for k in positions:
        travel = np.ptp(ref[:, k])
        assert np.max(np.abs(ours[:, k] - ref[:, k])) < 0.01 * travel, k
    for k in forces:
        a, b = ours[settled:, k], ref[settled:, k]
        assert abs(a.mean() - b.mean()) < 0.01 * abs(b.mean()), k
        assert abs(np.abs(a).max() - np.abs(b).max()) < 0.01 * np.abs(b).max(), k


def _end_tension(md, line, node):
    return float(np.linalg.norm(md.GetLineNodeTen(line, node)))


def _md_end_a_and_tensions(md, system):
    """Rod 1's end A (x, z) and lines 1 and 2's end segment tensions at their node 20."""
    a = md.GetRodNodePos(md.GetRod(system, 1), 0)
    return [a[0], a[2], _end_tension(md, md.GetLine(system, 1), 20),
            _end_tension(md, md.GetLine(system, 2), 20)]


def _end_a_and_tensions(s, out):
    a = s.rod_nodes("Rod1")[0]
    return [a[0], a[2], *out.fairlead_line_tension]


def test_buoy_rod_on_a_line_and_a_chain_hung_from_a_fixed_rod_follow_moordyn():
    """The free buoy rod pulled over its anchor by its line from end A, and the chain hung
    from the fixed rod's end B: the rod's end A (x, z) and the two lines' end segment tensions
    at the rods (MoorDyn's GetLineNodeTen of the end node)."""
    T = 30.0
    target = _copy("buoy_rod_line.dat")
    ref = _moordyn(target, T, _md_end_a_and_tensions)
    ours = _ours(target, T, _end_a_and_tensions)
    _check(ours, ref, (0, 1), (2, 3), int(20.0 / DTC))
    assert ref[-1, 0] > 7.0                         # it moved over its anchor (x = 8 m)


def test_a_line_through_a_free_point_to_a_rod_end_follows_moordyn():
    """The buoy rod's line split in two at a free point of 100 kg (a network of lines ending
    on the rod): the rod's end A and the rope's end segment tension at the rod."""
    text = (CASES / "buoy_rod_line.dat").read_text()
    text = text.replace(
        "2    Fixed      100.0    0.0      -100.0  0       0       0     0\n",
        "2    Fixed      100.0    0.0      -100.0  0       0       0     0\n"
        "3    Free       4.0      0.0      -60.0   100     0       0     0\n")
    text = text.replace(
        "1    rope       1        R1A      80.3      20       -\n"
        "2    chain      2        R2B      100.0     20       -\n",
        "1    rope       1        3        40.3      10       -\n"
        "2    rope       3        R1A      40.3      10       -\n"
        "3    chain      2        R2B      100.0     20       -\n").replace(
        "LINE1N20PX\nLINE1N20PZ\n", "")
    assert "3    Free" in text and "R1A      40.3" in text

    def md_probe(md, system):
        a = md.GetRodNodePos(md.GetRod(system, 1), 0)
        return [a[0], a[2], _end_tension(md, md.GetLine(system, 2), 10)]

    def probe(s, out):
        a = s.rod_nodes("Rod1")[0]
        return [a[0], a[2], out.fairlead_line_tension[1]]

    target = _copy("buoy_rod_line.dat", text)
    ref = _moordyn(target, 30.0, md_probe)
    ours = _ours(target, 30.0, probe)
    _check(ours, ref, (0, 1), (2,), int(20.0 / DTC))


def test_floating_body_on_three_catenaries_follows_moordyn():
    """The free body with two surface-piercing columns on three chains from its points to the
    seabed, released 3 m off and pitched 10 degrees: its surge, heave and pitch over 60 s and
    the fairleads' end segment tensions once the decay has settled (the last 20 s)."""
    def md_probe(md, system):
        r, _ = md.GetBodyState(md.GetBody(system, 1))
        return [r[0], r[2], np.degrees(r[4])] + [
            _end_tension(md, md.GetLine(system, j), 30) for j in (1, 2, 3)]

    def probe(s, out):
        return [s.channel("BODY1PX"), s.channel("BODY1PZ"), s.channel("BODY1RY"),
                *out.fairlead_line_tension]

    T = 60.0
    target = _copy("body_three_lines.dat")
    ref = _moordyn(target, T, md_probe)
    ours = _ours(target, T, probe)
    _check(ours, ref, (0, 1, 2), (3, 4, 5), int(40.0 / DTC))
    assert abs(ref[-1, 2]) < 0.1 * 10.0                  # the pitch has decayed


def test_channels_of_the_body_and_its_points_follow_moordyns_output_file(tmp_path):
    """``simulate --channels`` on the moored body against MoorDyn-C's own output file: the
    fairlead tensions, the body's pose and net force and its points' net forces (MoorDyn's Fnet
    of a point a body carries: its lines' end forces) over 5 s, within 1 % of their range."""
    from support import cli_main
    from support.moordyn_runner import run_moordyn_out

    pytest.importorskip("moordyn")
    text = (CASES / "body_three_lines.dat").read_text().replace(
        "BODY1RY\n", "BODY1RY\nBODY1FZ\nPOINT1FX\nPOINT1FZ\nPOINT2FZ\n")
    path = _copy("body_three_lines.dat", text)
    names, ref = run_moordyn_out(path, lambda t: ([], []), np.arange(0.0, 5.0 + 1e-9, DTC),
                                 tmp_path / "md")
    ch = tmp_path / "c.csv"
    assert cli_main("simulate", path, "--duration", 5.0, "--output", tmp_path / "o.csv",
                    "--channels", ch, "--quiet") == 0
    ours = np.genfromtxt(ch, delimiter=",", names=True)
    assert list(ours.dtype.names) == names
    assert len(ours) == len(ref)
    for k, name in enumerate(names[1:], start=1):     # (MoorDyn's row at 0 has no forces)
        scale = np.ptp(ref[1:, k])
        assert np.max(np.abs(ours[name][1:] - ref[1:, k])) < 0.01 * scale, name


def test_buoy_rod_on_two_catenaries_in_a_regular_wave_follows_moordyn(tmp_path, monkeypatch):
    """Waves on the lines and the rods of one file (buoy_in_waves.dat: a free surface-piercing
    buoy rod on two catenary chains from its end A, a regular wave of 1 m and 10 s, WaveKin 7):
    over 30-60 s (after the start's transients) the buoy's surge and heave (end A and end B)
    and both chains' end segment tensions at the buoy, their mean and amplitude (half the range)
    within 1 % (positions: of their travel over the run; tensions: of MoorDyn's mean and
    amplitude), every sample of the positions within 1 % of their travel. Measured: surge
    within 2e-4 of its travel (amplitude 1.45 m), heave within 7e-3 (amplitude 0.05 m),
    the tension amplitudes (1.4 kN, 1.2 kN) within 0.4 %. Without the waves on the chains the
    first amplitude is 18 % short (1.17 kN): the lines see the wave."""
    import math

    monkeypatch.chdir(tmp_path)
    w = 2.0 * math.pi / 10.0
    (tmp_path / "wave_frequencies.txt").write_text(f"0.0 0.0 0.0\n{w!r} 0.0 1.0 0.0\n")
    target = tmp_path / "buoy_in_waves.dat"
    target.write_text((CASES / "buoy_in_waves.dat").read_text())

    def md_probe(md, system):
        rod = md.GetRod(system, 1)
        a, b = md.GetRodNodePos(rod, 0), md.GetRodNodePos(rod, 12)
        return [a[0], a[2], b[0], b[2], _end_tension(md, md.GetLine(system, 1), 20),
                _end_tension(md, md.GetLine(system, 2), 20)]

    def probe(s, out):
        n = s.rod_nodes("Rod1")
        return [n[0][0], n[0][2], n[-1][0], n[-1][2], *out.fairlead_line_tension]

    T = 60.0
    ref = _moordyn(target, T, md_probe)
    ours = _ours(target, T, probe)
    late = int(30.0 / DTC)
    for k in range(4):
        a, b = ref[:, k], ours[:, k]
        travel = np.ptp(a)
        assert np.max(np.abs(b - a)) < 0.01 * travel, k
        assert abs(b[late:].mean() - a[late:].mean()) < 0.01 * travel, k
        assert abs(np.ptp(b[late:]) - np.ptp(a[late:])) / 2 < 0.01 * travel, k
    assert 0.5 * np.ptp(ref[late:, 0]) > 1.0             # it surges in the wave
    for k in (4, 5):
        a, b = ref[late:, k], ours[late:, k]
        assert abs(b.mean() - a.mean()) < 0.01 * a.mean(), k
        assert np.ptp(b) == pytest.approx(np.ptp(a), rel=0.01), k


def test_buoy_rod_on_two_catenaries_in_a_sheared_current_follows_moordyn(
        tmp_path, monkeypatch):
    """A current profile on the lines and the rod of one file (buoy_in_waves.dat without its
    wave, ``Currents 1``: 1 m/s at the surface, 0.5 m/s at -50 m, 0.2 m/s at the seabed): the
    buoy drifts 3.1 m downstream (MoorDyn-C 2.7.2), its surge and heave within 1 % of their
    travel over the whole run, the chains' tensions' mean and peak over 30-60 s within 1 %.
    Measured: 4e-5 and 1.2e-3 of the travel, tensions within 3e-6. (MoorDyn reads the
    profile's rows in ascending z only: the file here lists them so.)"""
    monkeypatch.chdir(tmp_path)
    text = (CASES / "buoy_in_waves.dat").read_text()
    text = text.replace("7         WaveKin", "0         WaveKin\n1         Currents")
    target = tmp_path / "buoy_in_current.dat"
    target.write_text(text)
    (tmp_path / "current_profile.txt").write_text(
        "MoorDyn steady currents\nz ux uy uz\n(m) (m/s) (m/s) (m/s)\n"
        "-100.0 0.2 0.0 0.0\n-50.0 0.5 0.0 0.0\n0.0 1.0 0.0 0.0\n")
    T = 60.0
    ref = _moordyn(target, T, _md_end_a_and_tensions)
    ours = _ours(target, T, _end_a_and_tensions)
    assert ref[-1, 0] > 3.0                             # it drifts downstream
    _check(ours, ref, (0, 1), (2, 3), int(30.0 / DTC))
