"""Statistics and extremes of a load time series.

- zero-up-crossing period: the mean time between up-crossings of the mean level, counted on the
  record;
- spectral moments m_n = sum omega^n S(omega) of the one-sided periodogram (m_0 is the variance);
- the most probable maximum (MPM) of a narrow-band Gaussian process over a duration D: its peaks
  are Rayleigh distributed, there are N = D / T_z,s of them with T_z,s = 2 pi sqrt(m_0 / m_2),
  and the mode of the largest is mean + sqrt(2 m_0 ln N);
- a Gumbel (type I extreme value) fit of the maxima of several seeds, by the method of moments.
"""
from __future__ import annotations

import math

import numpy as np

from ..core.schema import UsageError

EULER_GAMMA = 0.5772156649015329


def uniform(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The record on a uniform grid (its median step); unchanged if it is uniform already."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    dt = np.diff(t)
    h = float(np.median(dt))
    if np.all(np.abs(dt - h) <= 1e-6 * h):
        return t, x
    n = int(math.floor((t[-1] - t[0]) / h + 1e-9)) + 1
    tu = t[0] + h * np.arange(n)
    return tu, np.interp(tu, t, x)


def upcrossings(x: np.ndarray, level: float) -> np.ndarray:
    """Indices i where x[i] < level <= x[i + 1]."""
    x = np.asarray(x, dtype=float)
    return np.nonzero((x[:-1] < level) & (x[1:] >= level))[0]


def zero_upcrossing_period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period between up-crossings of the mean (s); NaN with fewer than two crossings."""
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    level = float(np.mean(x))
    i = upcrossings(x, level)
    if len(i) < 2:
        return float("nan")
    # crossing times by linear interpolation between the samples
    tc = t[i] + (level - x[i]) / (x[i + 1] - x[i]) * (t[i + 1] - t[i])
    return float((tc[-1] - tc[0]) / (len(tc) - 1))


def spectral_moments(t: np.ndarray, x: np.ndarray, orders=(0, 2)) -> dict[int, float]:
    """Moments of the one-sided periodogram of the demeaned record, omega in rad/s.

    Parseval makes m_0 the variance of the record exactly; m_2 is the variance of its
    (spectral) derivative.
    """
    t, x = uniform(t, x)
    n = len(x)
    h = float(t[1] - t[0])
    X = np.fft.rfft(x - np.mean(x))
    p = np.abs(X) ** 2 / n ** 2
    p[1:] *= 2.0
    if n % 2 == 0:
        p[-1] /= 2.0            # the Nyquist term is not doubled
    omega = 2 * math.pi * np.fft.rfftfreq(n, h)
    return {k: float(np.sum(omega ** k * p)) for k in orders}


def rayleigh_mpm(mean: float, m0: float, m2: float, duration: float) -> float:
    """Most probable maximum over ``duration`` of a narrow-band Gaussian process (N); NaN when
    the moments overflow."""
    if not (math.isfinite(m0) and math.isfinite(m2)):
        return float("nan")
    if not (m0 > 0.0 and m2 > 0.0):
        return float(mean)
    tz = 2 * math.pi * math.sqrt(m0 / m2)
    n = duration / tz
    return float(mean + math.sqrt(2.0 * m0 * math.log(n))) if n > 1.0 else float(mean)


def gumbel_fit(maxima) -> dict[str, float]:
    """Method-of-moments Gumbel fit: location ``mu`` (the mode: the most probable maximum),
    scale ``beta``, and the 90 % quantile, from the maxima of independent seeds."""
    a = np.asarray(maxima, dtype=float)
    if len(a) < 2:
        raise UsageError(f"gumbel fit: needs the maxima of at least two seeds, got {len(a)}")
    beta = float(np.std(a, ddof=1)) * math.sqrt(6.0) / math.pi
    mu = float(np.mean(a)) - EULER_GAMMA * beta
    return {"mu": mu, "beta": beta, "p90": mu - beta * math.log(-math.log(0.9)),
            "seeds": int(len(a))}
