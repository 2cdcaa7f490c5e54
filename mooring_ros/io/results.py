"""The run loop shared by every front end, and the CSV sink of ``mooring_ros simulate``."""
from __future__ import annotations

import csv
import sys
import time
from dataclasses import replace
from pathlib import Path
from typing import Callable, Iterable, Protocol

import numpy as np

from ..core.schema import MooringInputError
from ..core.system import MooringSystem, Outputs
from . import csv_text
from .run_blocks import BlockRunner

WRENCH_COLUMNS = ("force_x", "force_y", "force_z", "moment_x", "moment_y", "moment_z")


class Sink(Protocol):
    def write(self, out: Outputs) -> None: ...

    def close(self) -> None: ...


def csv_header(names: Iterable[str], wave_elevation: bool = False,
               bodies: Iterable[str] = ()) -> list[str]:
    """time, ``<line>.fairlead_tension``, ``<line>.anchor_tension`` per line, the first body's
    wrench ``force_x`` ... ``moment_z``, then ``<body>.force_x`` ... ``<body>.moment_z`` of
    every other body of ``bodies`` (all the bodies, the first one first), then
    ``wave_elevation``."""
    cols = ["time"]
    for n in names:
        cols += [f"{n}.fairlead_tension", f"{n}.anchor_tension"]
    others = [f"{b}.{c}" for b in list(bodies)[1:] for c in WRENCH_COLUMNS]
    return (cols + list(WRENCH_COLUMNS) + others
            + (["wave_elevation"] if wave_elevation else []))


def csv_row(out: Outputs, wave_elevation: bool = False) -> list[float]:
    """time, per line fairlead and anchor tension, force, moment (and the wave elevation) as
    Python floats, in CsvSink's column order."""
    row = [float(out.t)]
    row += np.stack([out.fairlead_tension, out.anchor_tension], axis=1).ravel().tolist()
    row += np.concatenate([out.force, out.moment]).tolist()
    if wave_elevation:
        row.append(float(out.wave_elevation))
    return row


def stamp_text(ns: int) -> str:
    """An integer stamp in ns as exact decimal seconds ('1797191732.940000000')."""
    sign, ns = ("-", -ns) if ns < 0 else ("", ns)
    return f"{sign}{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}"


class CsvSink:
    """time, per line fairlead and anchor tension (N), the wrench (N, N m; world axes unless
    the caller rotated it, see :func:`wrench_in_axes`), with ``bodies`` (every body's name, the
    first one first) each other body's wrench (``<body>.force_x`` ... ``<body>.moment_z``, about
    its own reference point), the wave elevation above the platform
    origin (m), ``time_from_start`` (s since the first row), then any ``extra_columns``, whose
    values ``write`` takes as ``extra``. Every value is written at full double precision (the
    shortest text that reads back to the same double, Python's ``repr``); ``time`` is the
    exact input stamp when the writer is given it (``stamp_ns``), so epoch stamps keep their
    nanoseconds.

    With ``time_step`` (the output interval, s) a ``time`` (and ``time_from_start``) on that
    interval's decimal grid is written at the interval's precision (``10.1``, not
    ``10.100000000000001``, at 0.1 s: the decimal nearest the computed time, within 1e-6 of
    the interval of it); a time off the grid (a motion file's own samples) keeps full
    precision (:func:`time_decimals`). The other columns keep full precision.

    Rows are gathered in blocks of ``block`` rows and formatted and written a block at a time;
    the header and the first row (the static equilibrium) are flushed at once, and
    :meth:`close` writes what is gathered. A ``path`` of ``-`` writes to standard output
    (``path`` is then None: there is no file to keep or remove)."""

    BLOCK = 1024

    def __init__(self, path: str | Path, line_names: list[str], extra_columns=(),
                 block: int | None = None, bodies=(), time_step: float | None = None):
        self.path = None if str(path) == "-" else Path(path)
        self.header = (csv_header(line_names, wave_elevation=True, bodies=bodies)
                       + ["time_from_start"] + list(extra_columns))
        self._n_others = max(len(bodies) - 1, 0)
        self._decimals = time_decimals(time_step)
        self._tol = 1e-6 * time_step if self._decimals is not None else 0.0
        try:
            if self.path is not None:
                self.path.parent.mkdir(parents=True, exist_ok=True)
            self._open()
        except OSError as exc:
            raise OSError(f"--output: cannot write {str(self.path)!r}: {exc.strerror}") from None
        self._n_lines, self._n_extra = len(line_names), len(extra_columns)
        self._block = np.empty((block or self.BLOCK, len(self.header)))
        self._stamps: list[str | None] = []
        self._rows = 0               # rows gathered in the block
        self.written = 0             # rows written to the file
        self._start: float | int | None = None

    def _open(self) -> None:
        self._f = sys.stdout if self.path is None else self.path.open("w", newline="")
        csv.writer(self._f).writerow(self.header)

    def write(self, out: Outputs, extra=(), stamp_ns: int | None = None) -> None:
        b, i = self._block, self._rows
        row = b[i]
        t = float(out.t)
        k = self._put_loads(b[i:i + 1], t, out.fairlead_tension, out.anchor_tension, out.force,
                            out.moment)
        if self._n_others:          # the other bodies' wrenches, a body after the other
            w = np.concatenate([out.body_force[1:], out.body_moment[1:]], axis=1)
            row[k:k + 6 * self._n_others] = w.ravel()
            k += 6 * self._n_others
        row[k] = float(out.wave_elevation)
        if stamp_ns is not None:
            stamp_ns = int(stamp_ns)
            if self._start is None:
                self._start = stamp_ns
            self._stamps.append(stamp_text(stamp_ns))
            row[k + 1] = (stamp_ns - self._start) * 1e-9
        else:
            if self._start is None:
                self._start = t
            self._stamps.append(None)
            row[k + 1] = t - self._start
        if self._n_extra:
            row[k + 2:] = [float(v) for v in extra]
        self._rows = i + 1
        if self.written == 0 or self._rows == len(b):   # the first row (the static
            self.flush()                                 # equilibrium) at once

    def _put_loads(self, rows: np.ndarray, t, fair, anch, force, moment) -> int:
        """``time``, the line ends' tensions and the first body's wrench into ``rows`` (one or
        many, a value or an array a row); returns the column after them."""
        n = self._n_lines
        rows[:, 0] = t
        rows[:, 1:2 * n + 1:2] = fair
        rows[:, 2:2 * n + 2:2] = anch
        rows[:, 2 * n + 1:2 * n + 4] = force
        rows[:, 2 * n + 4:2 * n + 7] = moment
        return 2 * n + 7

    def write_block(self, block) -> None:
        """The rows of a :class:`~mooring_ros.core.blocks.Block` (no input stamps, no extra
        columns), as :meth:`write` a row at a time would gather them."""
        if self._n_extra or self._n_others:
            raise ValueError("CsvSink.write_block: rows with extra columns or other bodies' "
                             "wrenches are written by write")
        done = 0
        if self._start is None and len(block.t):
            self._start = float(block.t[0])
        while done < len(block.t):
            k = min(len(self._block) - self._rows, len(block.t) - done)
            rows = self._block[self._rows:self._rows + k]
            part = slice(done, done + k)
            c = self._put_loads(rows, block.t[part], block.fairlead_tension[part],
                                block.anchor_tension[part], block.force[part],
                                block.moment[part])
            rows[:, c] = block.wave_elevation[part]
            rows[:, c + 1] = block.t[part] - self._start
            self._stamps.extend([None] * k)
            self._rows += k
            done += k
            if self.written == 0 or self._rows == len(self._block):
                self.flush()

    def flush(self) -> None:
        """Format and write the rows gathered so far."""
        if not self._rows:
            return
        self._emit(self._block[:self._rows])
        self.written += self._rows
        self._rows = 0
        self._stamps.clear()

    def _emit(self, block: np.ndarray) -> None:
        self._on_grid(block)
        if any(s is not None for s in self._stamps):
            rows = block.tolist()
            for r, s in zip(rows, self._stamps):
                if s is not None:
                    r[0] = s
            self._f.write(csv_text.python_text(rows))
        else:
            self._f.write(csv_text.rows_text(block))
        self._f.flush()

    def _on_grid(self, block: np.ndarray) -> None:
        """``time`` and ``time_from_start`` of ``block`` on the output interval's decimal grid
        (in place; see the class): np.round's quotient of two exact numbers is the double
        nearest the decimal."""
        if self._decimals is None:
            return
        for j in (0, 2 * self._n_lines + 8 + 6 * self._n_others):   # time, time_from_start
            col = block[:, j]
            x = np.round(col, self._decimals)
            on = np.abs(x - col) <= self._tol
            col[on] = x[on]

    def close(self) -> None:
        if self._f.closed:
            return
        try:
            self.flush()
        finally:
            if self._f is sys.stdout:
                self._f.flush()
            else:
                self._f.close()


def time_decimals(step: float | None) -> int | None:
    """The decimals of an output interval: the fewest (0 to 9) that write ``step`` itself
    (0.1 -> 1, 0.025 -> 3, 2 -> 0); None for no interval or one with no such text (1/3)."""
    if step is None or not (step > 0.0):
        return None
    for d in range(10):
        if abs(round(step, d) - step) <= 1e-12 * step:
            return d
    return None


def wrench_in_axes(out: Outputs, pose, axes: str, poses=None) -> Outputs:
    """``out`` with its wrench in ``axes``: 'world' (as computed) or 'platform' (the body axes
    of ``pose``, as mooring_node publishes by default); the moment is about the platform origin
    in both. ``poses`` (every body's pose, the first body's first): each body's wrench
    (``body_force``, ``body_moment``) in its own body axes too, as mooring_node publishes
    ``mooring/wrench/<body>``."""
    if axes == "world":
        return out
    if axes != "platform":
        raise ValueError(f"--wrench-axes: must be platform or world, got {axes!r}")
    f, m = out.wrench_in_body(pose)
    if poses is None or out.body_force is None or len(out.body_force) < 2:
        return replace(out, force=f, moment=m)
    R = [p.rotation() for p in poses]
    bf = np.array([r.T @ v for r, v in zip(R, out.body_force)])
    bm = np.array([r.T @ v for r, v in zip(R, out.body_moment)])
    return replace(out, force=f, moment=m, body_force=bf, body_moment=bm)


def read_csv(path: str | Path) -> tuple[list[str], np.ndarray]:
    """Read a results CSV back: (header, data)."""
    with Path(path).open(newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:] if r])


class Progress:
    """One status line on stderr at most every ``every`` seconds of wall time. Times are shown
    from the start of the run (``start``, else the first time given), so that epoch stamps read
    ``t = 2.00 / 10.00 s``."""

    def __init__(self, label: str, end: float, every: float = 1.0, stream=None,
                 enabled: bool = True, start: float | None = None):
        self.label, self.end, self.every = label, end, every
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.t0 = time.monotonic()
        self.last = self.t0
        self.sim0: float | None = start

    def update(self, t: float, extra="", force: bool = False) -> None:
        """``extra``: text after the line, or a function giving it (called only when the line
        is printed)."""
        if self.sim0 is None:
            self.sim0 = t
        if not self.enabled:
            return
        now = time.monotonic()
        if not force and now - self.last < self.every:
            return
        self.last = now
        wall = max(now - self.t0, 1e-9)
        done = t - self.sim0
        total = max(self.end - self.sim0, 1e-12)
        rtf = done / wall
        eta = (total - done) / rtf if rtf > 0 else float("inf")
        if callable(extra):
            extra = extra()
        self.stream.write(f"\r{self.label}: t = {done:.2f} / {total:.2f} s "
                          f"({100 * done / total:3.0f} %), {rtf:.1f}x real time, "
                          f"ETA {eta:.0f} s {extra}")
        self.stream.flush()

    def finish(self, t: float) -> None:
        self.update(t, force=True)
        if self.enabled:
            self.stream.write("\n")


def run(system: MooringSystem, motion: Callable, times: np.ndarray, sinks: list,
        progress: Progress | None = None, axes: str = "world",
        guard: Callable | None = None, stops: bool = False) -> Outputs:
    """Drive ``system`` through ``motion`` at ``times``; every output goes to every sink, its
    wrench in ``axes`` (:func:`wrench_in_axes`). A ``motion`` with ``bodies(t)`` and
    ``coupled(t)`` (:class:`~mooring_ros.io.motion.MultiBodyMotion`) also moves the other
    bodies and the coupled points. ``guard(t, pose, bodies, coupled)``, if given, is called
    before each step and may raise to stop the run (the tearing check of ``simulate``).
    The sinks are closed however the run ends (the rows written so far are kept, flushed).

    With ``stops`` (the command line's rule, issue 26 item 15): SIGINT and SIGTERM are taken
    between steps (:class:`StopSignals`); an interrupt, or a refused input (MooringInputError,
    OSError) after the first row, raises :class:`RunStopped` naming where and why (other
    exceptions, bugs, go on as they are); a run stopped before its first row removes the sinks'
    files (:func:`close_sinks`)."""
    out = None
    others = getattr(motion, "bodies", None)
    points = getattr(motion, "coupled", None)
    try:
        with StopSignals(enabled=stops) as stop:
            times = np.asarray(times, dtype=float)
            ts = times.tolist()
            blocks = BlockRunner(system, motion, times, sinks, axes, guard)
            i = 0
            while i < len(ts):
                if out is not None:
                    taken = blocks.take(i)
                    if taken is not None:
                        out, i = taken
                        if progress:
                            progress.update(out.t, lambda: f"fairlead tension "
                                                           f"{np.max(out.fairlead_tension):.4g} N "
                                                           "(largest line)")
                        stop.check()
                        continue
                t = ts[i]
                i += 1
                pose, twist = motion(t)
                bodies = others(t) if others else None
                coupled = points(t) if points else None
                if guard is not None:
                    guard(t, pose, bodies, coupled)
                stop.check()
                out = system.step(t, pose, twist, bodies=bodies or None, coupled=coupled)
                poses = ([system.body_state(b)[0] for b in system.body_names]
                         if axes != "world" and len(getattr(system, "body_names", ())) > 1
                         else None)
                written = wrench_in_axes(out, pose, axes, poses)
                for s in sinks:
                    s.write(written)
                if progress:
                    progress.update(t, lambda: f"fairlead tension "
                                               f"{np.max(out.fairlead_tension):.4g} N "
                                               "(largest line)")
            stop.check()
    except BaseException as exc:
        if progress and progress.enabled and progress.last > progress.t0:
            progress.stream.write("\n")           # (after the status line)
        close_sinks(sinks, keep=out is not None or not stops)
        if stops and (isinstance(exc, (KeyboardInterrupt, Terminated)) or (
                out is not None and isinstance(exc, (MooringInputError, OSError)))):
            raise RunStopped(exc, None if out is None else float(out.t),
                             [s for s in sinks if getattr(s, "path", None)]) from exc
        raise
    close_sinks(sinks, keep=True)
    if progress and out is not None:
        progress.finish(out.t)
    return out


def close_sinks(sinks: list, keep: bool = True) -> None:
    """Close every sink (all of them, even when one fails; the first failure is raised);
    with ``keep`` False (a run refused before its first row) the files of the sinks that have
    a ``path`` are removed: such a run writes no file."""
    err = None
    for s in sinks:
        try:
            s.close()
            if not keep and getattr(s, "path", None) is not None:
                Path(s.path).unlink(missing_ok=True)
        except Exception as exc:        # noqa: BLE001 (closing the others first)
            err = err or exc
    if err is not None:
        raise err


class Terminated(BaseException):
    """SIGTERM during a run (see :class:`StopSignals`): stops it as KeyboardInterrupt does."""


class StopSignals:
    """SIGINT and SIGTERM, while a run is in this context (main thread only; nothing unless
    ``enabled``), only note that they came; :meth:`check`, called between steps, raises
    KeyboardInterrupt or :class:`Terminated` then. (An exception raised by a handler at any
    point of the step, in the middle of a compiled call's dispatch, can crash the
    interpreter.)"""

    def __init__(self, enabled: bool = True):
        self.got: int | None = None
        self._old: dict = {}
        self.enabled = enabled

    def __enter__(self) -> "StopSignals":
        import signal
        import threading
        if self.enabled and threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                if signal.getsignal(sig) in (signal.default_int_handler, signal.SIG_DFL):
                    self._old[sig] = signal.signal(sig, self._note)
        return self

    def _note(self, signum, frame) -> None:
        self.got = self.got or signum

    def check(self) -> None:
        import signal
        if self.got is not None:
            got, self.got = self.got, None
            raise KeyboardInterrupt() if got == signal.SIGINT else Terminated()

    def __exit__(self, *exc) -> None:
        import signal
        for sig, old in self._old.items():
            signal.signal(sig, old)
        self._old.clear()


class RunStopped(Exception):
    """A run that stopped: ``cause`` (the exception), ``t`` (the time of the
    last row written, s; None before the first), the files that keep the rows (``sinks`` with
    a ``path``); ``code`` is the exit status (130 Ctrl-C, 143 SIGTERM, 2 an error: ``error``
    True, reported as the command's other errors are)."""

    def __init__(self, cause: BaseException, t: float | None, sinks=()):
        self.cause, self.t = cause, t
        self.files = [str(s.path) for s in sinks]
        rows = [getattr(s, "written", None) for s in sinks]
        where = "before its first row" if t is None else f"after the row at t = {t:.6g} s"
        kept = ", ".join(f"{f} ({n} rows)" if n is not None else f
                         for f, n in zip(self.files, rows))
        kept = f"; kept {kept}" if kept and t is not None else ""
        if isinstance(cause, (KeyboardInterrupt, Terminated)):
            self.code = 130 if isinstance(cause, KeyboardInterrupt) else 143
            self.error = False
            why = "interrupted (SIGINT)" if self.code == 130 else "terminated (SIGTERM)"
            text = f"{why} {where}{kept}"
        else:
            self.code, self.error = 2, True
            text = f"{cause} (stopped {where}{kept})"
        super().__init__(text)


class MemorySink:
    """Keeps the time, tensions and wrench of every output in arrays (for analysis and tests)."""

    def __init__(self):
        self.rows: list[list[float]] = []

    def write(self, out: Outputs) -> None:
        self.rows.append(csv_row(out))

    def write_block(self, block) -> None:
        """The rows of a :class:`~mooring_ros.core.blocks.Block`, as :meth:`write` keeps them."""
        ends = np.stack([block.fairlead_tension, block.anchor_tension], axis=2)
        rows = np.concatenate([block.t[:, None], ends.reshape(len(block.t), -1), block.force,
                               block.moment], axis=1)
        self.rows.extend(rows.tolist())

    def close(self) -> None:
        pass

    def array(self) -> np.ndarray:
        return np.array(self.rows)
