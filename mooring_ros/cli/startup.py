"""Start-up of the ``mooring_ros`` command: the cyclic garbage collector rests while it starts.

Importing numpy, numba and mooring_ros and loading numba's cached kernels creates some 10^5
long-lived objects and next to no cyclic garbage, yet the collector walks them again and again
(bench/startup.py measured 0.1-0.2 s of CPU of a ``simulate`` process' start-up in its passes),
and once more, several times, while the interpreter exits. :mod:`mooring_ros.cli` imports this
module before anything else, which :func:`pause` s the collector, and :func:`resume` s it once
its imports are done; ``simulate`` pauses it again until its first output row is written.
:func:`freeze_at_exit` has the exit skip the start-up's objects (``gc.freeze``; an exiting
process' memory goes back whole).
"""
from __future__ import annotations

import atexit
import gc

_paused: list[bool] = []


def pause() -> None:
    """Turn the collector off; :func:`resume` restores it as it was."""
    _paused.append(gc.isenabled())
    gc.disable()


def resume() -> None:
    """Undo the last :func:`pause` (a second call without a pause does nothing)."""
    if _paused and _paused.pop():
        gc.enable()


def freeze_at_exit() -> None:
    """At the interpreter's exit, move every object out of the collector's sight first (once)."""
    if not getattr(freeze_at_exit, "registered", False):
        atexit.register(gc.freeze)
        freeze_at_exit.registered = True


pause()
