"""MoorDyn-C's own wave files (``WaveKin`` 2, 3 and 7) as ``environment.waves`` components.

MoorDyn v2 reads its seas from files in the input file's folder (moordyn.readthedocs.io, "Water
Kinematics"); the ones that describe the same linear sea as :mod:`mooring_ros.core.waves` map
to a ``components`` table (rows frequency Hz, amplitude m, direction deg, phase deg of
eta = a cos(k x' - omega t + phase)):

- ``WaveKin 7`` (summing component waves): ``wave_frequencies.txt``, rows
  ``omega re im [beta]`` (rad/s, the complex amplitude c in m, the direction of travel in rad),
  the first at 0 rad/s; MoorDyn sums eta = sum |c| sin(omega t - k x' + arg c) at the nodes
  (its SpectrumKin), so here a = |c| and phase = pi/2 - arg c;
- ``WaveKin 2`` (wave FFT grid): the same file, first interpolated linearly (complex amplitude
  and direction) onto evenly spaced frequencies i dw, dw the smallest spacing of the file, as
  MoorDyn documents; MoorDyn's inverse FFT gives eta = sum |c| cos(omega t - k x' + arg c), so
  phase = -arg c (its last, Nyquist, bin with half its amplitude, as in MoorDyn's samples);
- ``WaveKin 3`` (wave grid): ``wave_elevation.txt``, rows ``time elevation`` at the origin,
  resampled linearly at ``dtWave`` (MoorDyn's default 0.25 s) from t = 0 to the last time, cut
  to an even number of samples, FFT'd with the components above 0.5 Hz dropped and waves
  travelling toward +x, as MoorDyn does: here :func:`~mooring_ros.core.waves.from_record` of
  the resampled record at (0, 0) with ``max_frequency`` 0.5 Hz.

What does not carry over is warned about: MoorDyn evaluates the grid modes (2, 3) on the points
of ``water_grid.txt`` and interpolates linearly in space and time (here the sea is evaluated
at the nodes themselves), and a 0 rad/s component (a mean elevation) is dropped (the still
water level stays z = 0 here).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .schema import ConfigError, row

FREQUENCIES = "wave_frequencies.txt"
ELEVATION = "wave_elevation.txt"
GRID = "water_grid.txt"
#: MoorDyn's default dtWave (s) and the frequency above which WaveKin 3 drops components (Hz)
DT_WAVE = 0.25
RECORD_CUTOFF = 0.5


class WaveFileError(ConfigError):
    """A MoorDyn wave file is missing or malformed (the message names the file and line)."""


def _lines(path: Path, what: str) -> list[tuple[int, list[float]]]:
    """Numeric rows of a headerless whitespace table: (line number, values)."""
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise WaveFileError(f"{what}: cannot read {str(path)!r}: "
                            f"{getattr(exc, 'strerror', None) or exc}") from None
    rows = []
    for n, raw in enumerate(text.splitlines(), start=1):
        if not raw.strip():
            continue
        rows.append((n, row(raw.strip(), f"{path.name}:{n}", error=WaveFileError)))
    if not rows:
        raise WaveFileError(f"{path.name}: no rows")
    return rows


def read_frequencies(path: Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``wave_frequencies.txt``: omega (rad/s), complex amplitude c (m), direction (rad)."""
    rows = _lines(path, FREQUENCIES)
    omega, amp, beta = [], [], []
    for n, v in rows:
        if len(v) not in (3, 4):
            raise WaveFileError(f"{path.name}:{n}: expected omega re im [beta], got {len(v)} "
                                "numbers")
        b = v[3] if len(v) == 4 else 0.0
        if abs(b) > 2.0 * math.pi:
            raise WaveFileError(f"{path.name}:{n}: direction {b!r} rad is outside [-2 pi, 2 pi] "
                                "(MoorDyn wants radians)")
        if omega and v[0] < omega[-1]:
            raise WaveFileError(f"{path.name}:{n}: frequency {v[0]!r} rad/s below the one "
                                f"before it ({omega[-1]!r}); they must ascend")
        omega.append(v[0])
        amp.append(complex(v[1], v[2]))
        beta.append(b)
    if len(rows) < 2:
        raise WaveFileError(f"{path.name}: MoorDyn needs at least 2 rows, got {len(rows)}")
    if omega[0] != 0.0:
        raise WaveFileError(f"{path.name}:{rows[0][0]}: the first frequency must be 0 rad/s, "
                            f"got {omega[0]!r}")
    return np.array(omega), np.array(amp), np.array(beta)


def _even(omega, amp, beta, path: Path):
    """MoorDyn's interpolation of a spectrum onto frequencies i dw (WaveKin 2)."""
    d = np.diff(omega)
    dw = float(np.min(d))
    if not dw > 0.0:
        i = int(np.argmin(d)) + 1
        raise WaveFileError(f"{path.name}: frequency {omega[i]!r} rad/s appears twice; WaveKin "
                            "2 needs distinct frequencies (WaveKin 7 takes repeated ones)")
    w = np.arange(int(math.floor(omega[-1] / dw)) + 1) * dw      # MoorDyn's arithmetic
    c = np.interp(w, omega, amp.real) + 1j * np.interp(w, omega, amp.imag)
    return w, c, np.interp(w, omega, beta)


def _table(omega, amp, beta, phase, mean: float, source: str, warn) -> list[list[float]]:
    """Table rows of the components with omega > 0 and c != 0; the mean elevation (the 0 rad/s
    component, ``mean`` m) is dropped with a warning."""
    if mean != 0.0:
        warn(f"{source}: the 0 rad/s component (a mean elevation of {mean:.6g} m) is dropped; "
             "the still water level stays at z = 0")
    keep = (omega > 0.0) & (np.abs(amp) > 0.0)
    return [[float(w / (2.0 * math.pi)), float(abs(c)), math.degrees(float(b)),
             math.degrees(float(p))]
            for w, c, b, p in zip(omega[keep], amp[keep], beta[keep], phase[keep])]


def read_record(path: Path, dt_wave: float) -> tuple[np.ndarray, np.ndarray]:
    """``wave_elevation.txt`` resampled as MoorDyn does: linearly at ``dt_wave`` from 0 to the
    last time, an even number of samples."""
    rows = _lines(path, ELEVATION)
    for n, v in rows:
        if len(v) < 2:
            raise WaveFileError(f"{path.name}:{n}: expected time elevation, got {len(v)} "
                                "number")
    t = np.array([v[0] for _, v in rows])
    eta = np.array([v[1] for _, v in rows])
    bad = np.flatnonzero(np.diff(t) <= 0.0)
    if bad.size:
        n = rows[int(bad[0]) + 1][0]
        raise WaveFileError(f"{path.name}:{n}: time {float(t[bad[0] + 1])!r} s not after "
                            f"{float(t[bad[0]])!r} s")
    nt = int(math.floor(t[-1] / dt_wave + 1e-9)) + 1
    nt -= nt % 2
    if nt < 4:
        raise WaveFileError(f"{path.name}: {t[-1]!r} s of record give {nt} samples at dtWave "
                            f"{dt_wave!r} s; at least 4 are needed")
    tt = np.arange(nt) * dt_wave
    return tt, np.interp(tt, t, eta)


def waves_of(kind: int, folder: Path, dt_wave: float | None, warn) -> dict:
    """The ``environment.waves`` mapping of MoorDyn's ``WaveKin kind`` (2, 3 or 7) whose files
    are in ``folder``; notes go to ``warn(text)``."""
    from . import waves as wv
    folder = Path(folder)
    source = f"WaveKin {kind}"
    if kind in (2, 7):
        path = folder / FREQUENCIES
        omega, amp, beta = read_frequencies(path)
        if kind == 2:
            omega, amp, beta = _even(omega, amp, beta, path)
            # MoorDyn's real inverse FFT: the 0 rad/s bin enters with half its real part; the
            # last (Nyquist) one as half its amplitude at its sample times
            mean = 0.5 * float(amp[0].real)
            amp[-1] = 0.5 * amp[-1]
            phase = -np.angle(amp)
        else:
            mean = float(amp[0].imag)
            phase = 0.5 * math.pi - np.angle(amp)
        table = _table(omega, amp, beta, phase, mean, source, warn)
    elif kind == 3:
        dt = DT_WAVE if dt_wave is None else dt_wave
        t, eta = read_record(folder / ELEVATION, dt)
        mean = float(np.mean(eta))
        if mean != 0.0:
            warn(f"{source}: the record's mean elevation {mean:.6g} m is dropped; the still "
                 "water level stays at z = 0")
        # at the origin, toward +x: the depth does not enter the phases there
        c = wv.from_record(t, eta, 1.0, max_frequency=RECORD_CUTOFF)
        table = [[float(w / (2.0 * math.pi)), float(a), 0.0, math.degrees(float(p))]
                 for w, a, p in zip(c.omega, c.amplitude, c.phase)]
    else:
        raise ValueError(kind)
    if not table:
        raise WaveFileError(f"{source}: no wave component with a non-zero amplitude")
    if kind in (2, 3):
        warn(f"{source}: MoorDyn interpolates these kinematics on the grid of {GRID} (linear "
             "in space and time); mooring_ros evaluates the same components at the nodes")
    return {"type": "components", "table": table}
