"""Platform motion sources: prescribed harmonic motion and CSV time series.

A source gives ``(pose, twist)`` at any time and the times at which it is sampled. Both are
about the platform's initial pose ``(x, y, z, roll, pitch, yaw)``; angles in radians. The
coupled points of a network (:class:`PointSeries`, :class:`PointHarmonic`) give a world
position and velocity instead.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.kinematics import DOFS, Pose, Twist, euler_rates_to_omega
from ..core.table import read_table
from ..core.schema import MooringInputError

CSV_COLUMNS = ("time", "x", "y", "z", "roll", "pitch", "yaw")


class MotionError(MooringInputError, ValueError):
    """A motion specification or file is invalid."""


@dataclass(frozen=True)
class Harmonic:
    dof: str
    amplitude: float   # m or rad
    period: float      # s

    def __post_init__(self):
        if self.dof not in DOFS:
            raise MotionError(f"--harmonic DOF: must be one of {', '.join(DOFS)}, got "
                              f"{self.dof!r}")
        if not math.isfinite(self.amplitude):
            raise MotionError(f"--harmonic AMPLITUDE: must be finite, got {self.amplitude!r}")
        if not (self.period > 0.0 and math.isfinite(self.period)):
            raise MotionError(f"--harmonic PERIOD: must be > 0, got {self.period!r}")


def _pose_twist(q: np.ndarray, qd: np.ndarray) -> tuple[Pose, Twist]:
    """Pose and world twist from the 6 coordinates (x y z roll pitch yaw) and their rates."""
    pose = Pose.from_euler(*q)
    omega = euler_rates_to_omega(q[3], q[4], q[5], qd[3:])
    return pose, Twist(np.array(qd[:3], dtype=float), omega)


class HarmonicMotion:
    """Sum of A sin(2 pi t / T) per degree of freedom about ``initial``, from t = 0.

    With ``ramp`` > 0 the sum is multiplied by a smooth step r(t) = 3 s^2 - 2 s^3,
    s = min(t / ramp, 1), so that the platform starts from rest instead of jerking into motion.
    """

    def __init__(self, harmonics: list[Harmonic], initial=(0.0,) * 6, ramp: float = 0.0):
        self.harmonics = list(harmonics)
        self.initial = np.asarray(initial, dtype=float)
        if not (ramp >= 0.0 and math.isfinite(ramp)):
            raise MotionError(f"--ramp: must be >= 0, got {ramp!r}")
        self.ramp = ramp

    def coordinates(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        q = np.zeros(6)
        qd = np.zeros(6)
        for h in self.harmonics:
            i = DOFS.index(h.dof)
            w = 2 * math.pi / h.period
            q[i] += h.amplitude * math.sin(w * t)
            qd[i] += h.amplitude * w * math.cos(w * t)
        if self.ramp > 0.0 and t < self.ramp:
            s = max(t, 0.0) / self.ramp
            r, dr = 3 * s * s - 2 * s ** 3, (6 * s - 6 * s * s) / self.ramp
            q, qd = r * q, r * qd + dr * q
        return self.initial + q, qd

    def __call__(self, t: float) -> tuple[Pose, Twist]:
        return _pose_twist(*self.coordinates(t))

    def times(self, duration: float, step: float) -> np.ndarray:
        n = int(math.floor(duration / step + 1e-9))
        return np.arange(n + 1) * step


def read_series(path: str | Path, columns: tuple[str, ...], what: str = "") -> np.ndarray:
    """The rows of a motion CSV with the columns ``columns`` (:func:`~mooring_ros.core.table.
    read_table`: UTF-8, finite numbers, increasing time; here at least two rows), read by name:
    the header may give them in any order and by the aliases of :data:`ALIASES` (``t`` for
    ``time``, ``surge``/``sway``/``heave`` for ``x``/``y``/``z``); a name that is none of them,
    a column given twice or missing is refused. Errors name ``--motion``, the file, the line,
    the column and, if given, ``what`` the file is for."""
    p = Path(path)
    header = _header(p)
    about = f" ({what})" if what else ""
    if header is None:
        return read_table(path, columns, "--motion", error=MotionError, min_rows=2,
                          about=what)
    names = []
    for h in header:
        c = ALIASES.get(h.strip().lower())
        if c not in columns:
            raise MotionError(f"--motion: {str(p)!r}{about}: line 1: column {h.strip()!r} is not "
                              f"one of {','.join(columns)} (aliases: t, surge, sway, heave)")
        if c in names:
            raise MotionError(f"--motion: {str(p)!r}{about}: line 1: column {c!r} is given "
                              "twice")
        names.append(c)
    missing = [c for c in columns if c not in names]
    if missing:
        raise MotionError(f"--motion: {str(p)!r}{about}: line 1: column {missing[0]!r} is "
                          f"missing (header must name {','.join(columns)})")
    a = read_table(path, tuple(h.strip() for h in header), "--motion", error=MotionError,
                   min_rows=2, about=what)
    if names[0] != "time":
        raise MotionError(f"--motion: {str(p)!r}{about}: line 1: the first column must be the "
                          f"time, got {header[0].strip()!r}")
    return a[:, [names.index(c) for c in columns]]


ALIASES = {"time": "time", "t": "time", "x": "x", "surge": "x", "y": "y", "sway": "y",
           "z": "z", "heave": "z", "roll": "roll", "pitch": "pitch", "yaw": "yaw"}


def _header(p: Path) -> list[str] | None:
    """The CSV's first row if it is a header of names (not numbers), else None; unreadable
    files are left to :func:`read_table`'s messages."""
    try:
        with p.open(newline="", encoding="utf-8") as f:
            for row in csv.reader(f):
                if row and any(x.strip() for x in row):
                    try:
                        [float(x) for x in row]
                        return None
                    except ValueError:
                        return row
    except (OSError, UnicodeDecodeError, csv.Error):
        return None
    return None


def is_named_csv(path: str | Path) -> bool:
    """Whether ``path`` is a CSV with a header of names (``time,x,...``): the first line that
    is not blank or a ``#`` comment has commas and is not a row of numbers."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return True                  # the CSV reader names the problem
    first = next((ln.strip() for ln in text.splitlines()
                  if ln.strip() and not ln.lstrip().startswith("#")), "")
    if not first:
        return True
    parts = first.split(",")
    try:
        [float(x) for x in parts]
        return False
    except ValueError:
        return "," in first


def read_rows(path: str | Path, flag: str = "--motion"):
    """(header tokens or None, header line, comment header tokens or None, rows, row lines)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise MotionError(f"{flag}: {str(p)!r} is not a UTF-8 text file (byte "
                          f"0x{exc.object[exc.start]:02x} at offset {exc.start})") from None
    except OSError as exc:
        raise MotionError(f"{flag}: cannot read {str(p)!r}: {exc.strerror}") from None
    header, head_line, comment, rows, lines = None, 0, None, [], []
    for n, raw in enumerate(text.splitlines(), start=1):
        body = raw.split("#", 1)[0].strip()
        if not body:
            c = raw.strip().lstrip("#").strip()
            if not rows and c.lower().startswith("time"):
                comment = (n, c.replace(",", " ").split())
            continue
        parts = body.replace(",", " ").split()
        try:
            vals = [float(v) for v in parts]
        except ValueError:
            if not rows and header is None:
                header, head_line = parts, n
                continue
            bad = next(v for v in parts if not _is_number(v))
            raise MotionError(f"{flag}: {p.name} line {n}: not a number: {bad!r}") from None
        if not all(np.isfinite(vals)):
            raise MotionError(f"{flag}: {p.name} line {n}: non-finite value in {body!r}")
        rows.append(vals)
        lines.append(n)
    return header, head_line, comment, rows, lines


def _is_number(v: str) -> bool:
    try:
        float(v)
        return True
    except ValueError:
        return False


class TimeSeriesMotion:
    """Piecewise-linear pose between samples; rates by central differences of the samples."""

    def __init__(self, t: np.ndarray, q: np.ndarray):
        self.t = np.asarray(t, dtype=float)
        self.q = np.asarray(q, dtype=float)
        self.qd = np.gradient(self.q, self.t, axis=0) if len(self.t) > 1 else np.zeros_like(q)

    @classmethod
    def from_csv(cls, path: str | Path) -> "TimeSeriesMotion":
        a = read_series(path, CSV_COLUMNS)
        return cls(a[:, 0], a[:, 1:])

    @classmethod
    def from_file(cls, path: str | Path, body_names: list[str] | None = None
                  ) -> "TimeSeriesMotion":
        """A ``time,x,y,z,roll,pitch,yaw`` CSV, or a MoorDyn driver platform-motion file.

        The driver format (MoorDyn's ``InputsFile``): whitespace-separated rows of time (s)
        then six DOFs per coupled body (m, rad), ``#`` lines are comments; with several
        ``body_names`` each body takes its six columns in order (the first one drives the
        ``pose`` of ``MooringSystem.step``, the others its ``bodies``).
        """
        p = Path(path)
        if is_named_csv(p):
            return cls.from_csv(p)
        _, _, _, data, lines = read_rows(p)
        nb = max(1, len(body_names or []))
        for vals, n in zip(data, lines):
            if len(vals) != 1 + 6 * nb:
                raise MotionError(f"--motion: {p.name} line {n}: expected time and 6 DOFs for "
                                  f"each of {nb} bodies ({1 + 6 * nb} values), got {len(vals)}")
        if len(data) < 2:
            raise MotionError(f"--motion: {p.name} needs at least two samples")
        a = np.array(data)
        if np.any(np.diff(a[:, 0]) <= 0.0):
            raise MotionError(f"--motion: {p.name}: time must increase")
        m = cls(a[:, 0], a[:, 1:7])
        if nb > 1:
            m.others = {name: cls(a[:, 0], a[:, 1 + 6 * i:7 + 6 * i])
                        for i, name in enumerate(body_names[1:], start=1)}
        return m

    def bodies(self, t: float) -> dict:
        """(Pose, Twist) of the other bodies at ``t`` (a multi-body driver file)."""
        return {name: m(t) for name, m in getattr(self, "others", {}).items()}

    def coordinates(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        n = self.q.shape[1]
        q = np.array([np.interp(t, self.t, self.q[:, i]) for i in range(n)])
        qd = np.array([np.interp(t, self.t, self.qd[:, i]) for i in range(n)])
        return q, qd

    def __call__(self, t: float) -> tuple[Pose, Twist]:
        return _pose_twist(*self.coordinates(t))

    @property
    def length(self) -> float:
        """Time from the first sample to the last, s."""
        return float(self.t[-1] - self.t[0])

    def times(self, duration: float | None = None, step: float | None = None) -> np.ndarray:
        """The sample times within ``duration`` of the first (default: all of them). A duration
        beyond the series is refused: the motion is not extrapolated."""
        if duration is None:
            return self.t.copy()
        if duration > self.length * (1 + 1e-12) + 1e-9:
            raise MotionError(f"--duration: {float(duration)!r} s is longer than the motion, "
                              f"which lasts {self.length!r} s (from t = {float(self.t[0])!r} to "
                              f"{float(self.t[-1])!r} s); omit --duration to run all of it")
        t = self.t - self.t[0]
        return self.t[t <= duration + 1e-9]


POINT_COLUMNS = ("time", "x", "y", "z")
POINT_AXES = ("x", "y", "z")


class PointSeries(TimeSeriesMotion):
    """A coupled point's world position (m) from a ``time,x,y,z`` CSV: linear between samples,
    the velocity by central differences of the samples (as the body motion files)."""

    @classmethod
    def from_csv(cls, path: str | Path, name: str = "") -> "PointSeries":
        a = read_series(path, POINT_COLUMNS, f"coupled point {name!r}" if name else "")
        return cls(a[:, 0], a[:, 1:])

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """(position, velocity) at ``t``, world frame."""
        return self.coordinates(t)


class PointHarmonic:
    """A coupled point moved by A sin(2 pi t / T) terms along world x, y, z about
    ``position``, with the smooth start of :class:`HarmonicMotion` over ``ramp`` s."""

    def __init__(self, terms: list[tuple[str, float, float]], position, ramp: float = 0.0):
        to_dof = dict(zip(POINT_AXES, DOFS[:3]))
        self.motion = HarmonicMotion([Harmonic(to_dof[a], amp, per) for a, amp, per in terms],
                                     tuple(position) + (0.0, 0.0, 0.0), ramp=ramp)

    def __call__(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        q, qd = self.motion.coordinates(t)
        return q[:3], qd[:3]


RAO_COLUMNS = ("frequency",) + tuple(f"{d}_{q}" for d in DOFS for q in ("amplitude", "phase"))


class RaoMotion:
    """Linear platform response to the sea that acts on the lines (same components, phases).

    The RAO table gives per frequency (Hz) and DOF an amplitude per unit wave amplitude (m/m
    for surge, sway, heave; rad/m for roll, pitch, yaw) and a phase (deg): if the elevation at
    the platform's initial position is a cos(w t + theta), the DOF moves |R| a cos(w t + theta
    + phase) about ``initial`` (a positive phase leads the wave). Amplitude and unwrapped phase
    are interpolated linearly in frequency; components outside the table's range give no
    motion. The same RAO is applied to every direction of a spread sea.
    """

    def __init__(self, sea, table: np.ndarray, initial=(0.0,) * 6):
        self.initial = np.asarray(initial, dtype=float)
        c = sea.components
        theta = sea.phases_at(self.initial[0], self.initial[1])   # eta = sum a cos(w t + theta)
        f = c.omega / (2.0 * math.pi)
        inside = (f >= table[0, 0]) & (f <= table[-1, 0])
        self.omega = c.omega
        self.amp = np.zeros((6, len(f)))
        self.phase = np.zeros((6, len(f)))
        for i in range(6):
            gain = np.interp(f, table[:, 0], table[:, 1 + 2 * i])
            ph = np.interp(f, table[:, 0], np.unwrap(np.radians(table[:, 2 + 2 * i])))
            self.amp[i] = np.where(inside, gain * c.amplitude, 0.0)
            self.phase[i] = theta + ph
        self.sea = sea

    @classmethod
    def from_csv(cls, path: str | Path, sea, initial=(0.0,) * 6) -> "RaoMotion":
        a, lines = read_table(path, RAO_COLUMNS, "--rao", error=MotionError, min_rows=2,
                              with_lines=True)
        if a[0, 0] < 0.0:
            raise MotionError(f"--rao: {str(Path(path))!r}: line {lines[0]}: column frequency: "
                              f"must be >= 0 (Hz), got {float(a[0, 0])!r}")
        return cls(sea, a, initial)

    def coordinates(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        r, dr, _ = self.sea.ramp_factor(t)
        arg = self.omega * t + self.phase
        q = np.sum(self.amp * np.cos(arg), axis=1)
        qd = -np.sum(self.amp * self.omega * np.sin(arg), axis=1)
        return self.initial + r * q, r * qd + dr * q

    def __call__(self, t: float) -> tuple[Pose, Twist]:
        return _pose_twist(*self.coordinates(t))

    def times(self, duration: float, step: float) -> np.ndarray:
        n = int(math.floor(duration / step + 1e-9))
        return np.arange(n + 1) * step


class MultiBodyMotion:
    """Prescribed motion of several bodies: ``motions`` maps body name -> a source (harmonic or
    time series, each about its own body's initial pose). Called at ``t`` it gives the first
    body's ``(pose, twist)`` (``first``) and :meth:`bodies` the others', as
    ``MooringSystem.step(t, pose, twist, bodies=...)`` takes them; a body without a source is
    held at ``initial`` (its configured initial pose). :meth:`times` are the sample times of
    the first time series given (in body order, then the coupled points'), else every ``step``
    s. ``points`` maps coupled point name -> a source of (position, velocity) (a
    :class:`PointSeries` or :class:`PointHarmonic`); ``point_initial`` gives every coupled
    point's configured position in the order of ``MooringSystem.topology.coupled_points``, at
    which a point without a source is held; :meth:`coupled` is ``step``'s ``coupled``."""

    def __init__(self, first: str, motions: dict, initial: dict, points: dict | None = None,
                 point_initial: dict | None = None):
        self.first = first
        self.motions = dict(motions)
        self.initial = {name: (Pose.from_euler(*pose), Twist()) for name, pose in initial.items()}
        self.points = dict(points or {})
        self.point_initial = {k: np.asarray(v, dtype=float)
                              for k, v in (point_initial or {}).items()}

    def coupled(self, t: float) -> tuple[np.ndarray, np.ndarray] | None:
        """Positions and velocities (K, 3) of the coupled points at ``t``, or None (none)."""
        if not self.point_initial:
            return None
        pos, vel = [], []
        for name, at in self.point_initial.items():
            m = self.points.get(name)
            p, v = m(t) if m is not None else (at, np.zeros(3))
            pos.append(p)
            vel.append(v)
        return np.array(pos), np.array(vel)

    def state(self, name: str, t: float) -> tuple[Pose, Twist]:
        m = self.motions.get(name)
        return m(t) if m is not None else self.initial[name]

    def __call__(self, t: float) -> tuple[Pose, Twist]:
        return self.state(self.first, t)

    def bodies(self, t: float) -> dict:
        """(Pose, Twist) of every body but the first at ``t``."""
        first = self.motions.get(self.first)
        out = dict(first.bodies(t)) if hasattr(first, "bodies") else {}   # a driver file
        for name in self.initial:
            if name != self.first:
                m = self.motions.get(name)
                if m is not None:
                    out[name] = m(t)
                elif name not in out:
                    out[name] = self.initial[name]
        return out

    def times(self, duration: float | None, step: float) -> np.ndarray:
        series = [(name, m) for name, m in list(self.motions.items()) + list(self.points.items())
                  if isinstance(m, TimeSeriesMotion)]
        if not series:
            if duration is None:
                raise MotionError("--duration: required with --harmonic motion (or give "
                                  "--motion)")
            return HarmonicMotion([]).times(duration, step)
        name, lead = series[0]
        times = lead.times(duration)
        for other, m in series[1:]:
            if m.t[0] > times[0] + 1e-9 or m.t[-1] < times[-1] - 1e-9:
                raise MotionError(f"--motion {other}=...: the motion of {self._what(other)} "
                                  f"runs from t = {float(m.t[0])!r} to {float(m.t[-1])!r} s, not "
                                  f"over the run's t = {float(times[0])!r} to "
                                  f"{float(times[-1])!r} s (the times of {self._what(name)}); "
                                  "it is not extrapolated")
        return times

    def _what(self, name: str) -> str:
        return f"coupled point {name!r}" if name in self.points else f"body {name!r}"
