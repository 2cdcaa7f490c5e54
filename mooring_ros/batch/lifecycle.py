"""The batch's process life: Dask's logs, Ctrl-C and SIGTERM, the temporary files.

- Dask's own loggers (``distributed``, ``dask``) are held at WARNING unless ``--log-level``
  asks for more: a run prints its progress bar and its result, not the nannies' start and close;
- the worker processes of a local cluster ignore SIGINT (a Ctrl-C in the terminal reaches the
  whole process group): the client alone takes it, cancels what is left, closes the cluster and
  reports once (:class:`BatchStopped`: ``interrupted; N of M cases done; run the same command to
  resume``), exit 130 (SIGTERM: 143), as ``simulate`` does (issue 26 item 15);
- the temporary files of a case (``cases/.NAME.*.tmp-PID``) are removed when its worker dies
  and whenever the study stops, however it stops (issue 26 item 16).
"""
from __future__ import annotations

import logging
import signal
from contextlib import contextmanager
from pathlib import Path

from distributed import WorkerPlugin
from ..io.results import Terminated  # noqa: F401  (SIGTERM, as a run of simulate: re-exported)

DASK_LOGGERS = ("distributed", "dask", "tornado", "bokeh")
LEVELS = ("debug", "info", "warning", "error")


def set_dask_logging(level: str = "warning") -> None:
    """Dask's loggers at ``level``; the command line's handler lets them through at that
    level (and labels each record with its own level)."""
    n = getattr(logging, level.upper())
    for name in DASK_LOGGERS:
        logging.getLogger(name).setLevel(n)
    for h in logging.getLogger().handlers:
        if n < h.level:
            h.setLevel(n)


def quiet_close() -> None:
    """After an interrupt: the cluster's close kills the busy workers and forgets their
    results, which Dask reports as warnings and errors ("Couldn't gather keys ... forgotten")
    while the client shuts down; the study's own record is its case files (the "N of M cases
    done" line counts them), so Dask is silent then (unless a lower level was asked for)."""
    if logging.getLogger("distributed").getEffectiveLevel() >= logging.WARNING:
        for name in DASK_LOGGERS:
            logging.getLogger(name).setLevel(logging.CRITICAL + 1)


@contextmanager
def sigint_ignored():
    """SIGINT ignored while the local cluster starts its worker processes: they inherit the
    ignored signal (Python keeps an inherited SIG_IGN), the client then takes Ctrl-C alone."""
    try:
        old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    except ValueError:            # not the main thread: nothing to arrange
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


class IgnoreSigint(WorkerPlugin):
    """A worker plugin (local clusters only): a worker the nanny restarts after a crash ignores
    SIGINT too (it is spawned after :func:`sigint_ignored` has ended)."""

    name = "mooring-ros-ignore-sigint"

    def setup(self, worker) -> None:
        try:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        except ValueError:        # the worker's loop is not on its main thread
            pass


@contextmanager
def stop_signals():
    """While the study runs, SIGTERM raises :class:`Terminated` and SIGINT KeyboardInterrupt in
    the client, and each is also recorded in the set this yields: the study's loop checks it,
    so a signal whose exception a library caught in flight (in Dask's client code) still stops
    the study (CI once saw a Ctrl-C mid-case lost, the study run to its end, exit 0)."""
    got: set[int] = set()

    def _term(signum, frame):
        got.add(signum)
        raise Terminated()

    def _int(signum, frame):
        got.add(signum)
        raise KeyboardInterrupt()
    try:
        old = {s: signal.signal(s, h) for s, h in ((signal.SIGTERM, _term),
                                                   (signal.SIGINT, _int))}
    except ValueError:            # not the main thread: nothing to arrange
        yield got
        return
    try:
        yield got
    finally:
        for s, h in old.items():
            signal.signal(s, h)


def raise_stop(got: set[int]) -> None:
    """Raise the exception of a signal :func:`stop_signals` recorded, if any."""
    if signal.SIGTERM in got:
        raise Terminated()
    if signal.SIGINT in got:
        raise KeyboardInterrupt()


class BatchStopped(Exception):
    """The study stopped by a signal after ``done`` of ``total`` cases; ``code`` 130 (SIGINT)
    or 143 (SIGTERM)."""

    def __init__(self, cause: BaseException, done: int, total: int):
        self.code = 143 if isinstance(cause, Terminated) else 130
        self.done, self.total = done, total
        why = "terminated" if self.code == 143 else "interrupted"
        super().__init__(f"{why}; {done} of {total} cases done; "
                         "run the same command to resume")


def remove_temporaries(outdir: Path, name: str | None = None) -> list[Path]:
    """Remove the temporary files of case ``name`` (``cases/.NAME.csv.tmp-PID`` and those of
    its ``.loads.json`` and ``.case.json``), or every case's when ``name`` is None; return
    them."""
    patterns = ([f".{name}.{s}.tmp-*" for s in ("csv", "loads.json", "case.json")] if name
                else [".*.tmp-*"])
    gone = []
    for pattern in patterns:
        for f in (Path(outdir) / "cases").glob(pattern):
            f.unlink(missing_ok=True)
            gone.append(f)
    return gone
