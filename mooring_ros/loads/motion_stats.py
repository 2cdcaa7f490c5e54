"""Platform motion of coupled runs: statistics of the six DOFs, dynamic against quasi-static
(``mooring_ros compare --platform``), and their time-series plot.

The thesis (Ch. 6) compares dynamic and quasi-static moorings in FAST on the platform motion as
well as on the loads: the lines' drag damps the motion. Per DOF (``x, y, z`` in m, ``roll,
pitch, yaw`` in rad, the columns ``platform.<dof>`` of a coupled CSV) the statistics are the
mean, standard deviation, minimum, maximum, the amplitude ``(max - min) / 2`` and the
zero-up-crossing period about the mean; the comparison gives the standard deviation and the
amplitude of both runs and the difference of the dynamic from the quasi-static one in per cent.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..io.coupled import PLATFORM_COLUMNS
from . import stats
from .compare import pct
from .record import RecordError

DOFS = tuple(c.split(".", 1)[1] for c in PLATFORM_COLUMNS)
COMPARED = ("std", "amplitude")


def read_motion(header: list[str], data: np.ndarray,
                source: str = "") -> tuple[np.ndarray, np.ndarray]:
    """Time (s) and the six DOFs (n x 6) from the columns of a coupled CSV."""
    missing = [c for c in PLATFORM_COLUMNS if c not in header]
    if missing:
        raise RecordError(f"{source or 'results'}: no {missing[0]!r} column (not a coupled "
                          "run)")
    return data[:, header.index("time")], data[:, [header.index(c) for c in PLATFORM_COLUMNS]]


def motion_stats(t: np.ndarray, q: np.ndarray, skip: float = 0.0) -> dict:
    """``{dof: {"mean", "std", "min", "max", "amplitude", "tz"}}`` after the first ``skip``
    seconds."""
    keep = t >= t[0] + skip - 1e-9
    if np.count_nonzero(keep) < 2:
        raise RecordError(f"--skip: {skip:g} s leaves fewer than two samples of the platform "
                          "motion")
    t, q = t[keep], q[keep]
    out = {}
    for i, dof in enumerate(DOFS):
        x = q[:, i]
        out[dof] = {"mean": float(np.mean(x)), "std": float(np.std(x)),
                    "min": float(np.min(x)), "max": float(np.max(x)),
                    "amplitude": float(0.5 * (np.max(x) - np.min(x))),
                    "tz": stats.zero_upcrossing_period(t, x)}
    return out


def compare_motion(dynamic: dict, quasi_static: dict) -> dict:
    """``{dof: {"std": {"dynamic", "quasi_static", "diff_pct"}, "amplitude": ...}}``."""
    return {dof: {k: {"dynamic": dynamic[dof][k], "quasi_static": quasi_static[dof][k],
                      "diff_pct": pct(dynamic[dof][k], quasi_static[dof][k])}
                  for k in COMPARED} for dof in DOFS}


def plot_motion(runs: dict[str, tuple[np.ndarray, np.ndarray]], path: str | Path,
                title: str = "") -> Path:
    """The six DOFs of every run (``{label: (t, q)}``) against time, angles in degrees."""
    from .plots import _pyplot
    plt = _pyplot()
    fig, axes = plt.subplots(3, 2, figsize=(11, 8), sharex=True)
    for i, (ax, dof) in enumerate(zip(axes.T.ravel(), DOFS)):
        scale, unit = (1.0, "m") if i < 3 else (180.0 / math.pi, "deg")
        for label, (t, q) in runs.items():
            ax.plot(t, q[:, i] * scale, lw=0.9, label=label)
        ax.set_ylabel(f"{dof} ({unit})")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(title or "platform motion")
    fig.tight_layout()
    p = Path(path)
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p
