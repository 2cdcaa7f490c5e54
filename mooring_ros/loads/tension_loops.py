"""Post-processing used by the validation report and tests: harmonic runs and tension loops.

The thesis plots the fairlead tension against the fairlead position and, for the measured
signal, averages it in equally spaced position bins (20 or 25, section 5.4.2). :func:`loop`
does the same on each branch of the loop (fairlead moving away from or towards the anchor), so
that peaks are compared as the thesis compares them rather than on single samples of a snap.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core.config import MooringConfig
from ..core.system import MooringSystem
from ..io.motion import Harmonic, HarmonicMotion
from ..io.results import MemorySink, run


@dataclass
class HarmonicRun:
    t: np.ndarray
    x: np.ndarray                 # displacement of the harmonic DOF about the initial pose
    fairlead_tension: np.ndarray  # (n, lines)
    anchor_tension: np.ndarray
    wrench: np.ndarray            # (n, 6)
    period: float
    amplitude: float

    def settled(self, skip_periods: float) -> np.ndarray:
        return self.t >= skip_periods * self.period - 1e-9


def harmonic_run(cfg: MooringConfig, dof: str, amplitude: float, period: float,
                 periods: float, output_dt: float = 0.01) -> HarmonicRun:
    """Run ``cfg`` through ``A sin(2 pi t / T)`` on ``dof`` for ``periods`` periods."""
    system = MooringSystem(cfg)
    motion = HarmonicMotion([Harmonic(dof, amplitude, period)], cfg.initial_pose)
    times = motion.times(periods * period, output_dt)
    sink = MemorySink()
    run(system, motion, times, [sink])
    a = sink.array()
    n = len(cfg.lines)
    return HarmonicRun(t=a[:, 0], x=amplitude * np.sin(2 * math.pi * a[:, 0] / period),
                       fairlead_tension=a[:, 1:1 + 2 * n:2], anchor_tension=a[:, 2:2 + 2 * n:2],
                       wrench=a[:, 1 + 2 * n:], period=period, amplitude=amplitude)


def loop(res: HarmonicRun, line: int = 0, bins: int = 25, skip_periods: float = 3.0):
    """Bin-averaged tension loop: ``(centres, outward_mean, inward_mean)`` (NaN for empty bins).

    Outward is the branch with the fairlead moving in the +DOF direction.
    """
    m = res.settled(skip_periods)
    t, T = res.t[m], res.fairlead_tension[m, line]
    x = res.amplitude * np.sin(2 * math.pi * t / res.period)
    out = np.cos(2 * math.pi * t / res.period) >= 0.0
    edges = np.linspace(-res.amplitude, res.amplitude, bins + 1)
    idx = np.clip(np.digitize(x, edges) - 1, 0, bins - 1)
    means = []
    for branch in (out, ~out):
        s = np.bincount(idx[branch], weights=T[branch], minlength=bins)
        c = np.bincount(idx[branch], minlength=bins)
        with np.errstate(invalid="ignore", divide="ignore"):
            means.append(np.where(c > 0, s / np.maximum(c, 1), np.nan))
    return 0.5 * (edges[1:] + edges[:-1]), means[0], means[1]


def loop_peak(res: HarmonicRun, line: int = 0, bins: int = 25, skip_periods: float = 3.0) -> float:
    _, a, b = loop(res, line, bins, skip_periods)
    return float(np.nanmax(np.concatenate([a, b])))


def loop_min(res: HarmonicRun, line: int = 0, bins: int = 25, skip_periods: float = 3.0) -> float:
    _, a, b = loop(res, line, bins, skip_periods)
    return float(np.nanmin(np.concatenate([a, b])))


def mean_tension(res: HarmonicRun, line: int = 0, skip_periods: float = 3.0) -> float:
    return float(np.mean(res.fairlead_tension[res.settled(skip_periods), line]))
