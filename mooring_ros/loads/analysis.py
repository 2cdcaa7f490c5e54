"""Loads of line-end tension records: statistics, extremes and fatigue, as the JSON of
``mooring_ros loads``::

    {"<line>.<end>": {"max", "min", "mean", "std", "tz", "mpm", "del": {"3", "4"}, "damage"}}

(``"gumbel"`` is added when several seeds are analysed together.) Forces in N, periods in s.

A statistic that cannot be computed from a record is NaN here and null in the JSON; the reason
is kept (:attr:`EndLoads.reasons`) for the table: a period needs two up-crossings of the mean, a
line end with a NaN sample has no statistic, and a record whose values overflow double
precision (1e300 N) has none of those that overflow.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import fatigue, stats, strength
from .record import Record
from ..core.schema import UsageError

DEFAULT_SLOPES = (3.0, 4.0)
SLOPE_RANGE = (1.0, 20.0)       # S-N / T-N inverse slopes: 3 to 5 for steel, up to ~14 for fibres


@dataclass(frozen=True)
class LoadSettings:
    slopes: tuple[float, ...] = DEFAULT_SLOPES
    n_eq: float | None = None           # equivalent cycles; None: the duration x 1 Hz
    mpm_duration: float | None = None   # None: the (mean) duration of the records
    tn_curve: str = "studless_chain"
    diameters: dict[str, float] | None = None   # line -> nominal diameter (m); None: no damage
    mbs: dict[str, float] | None = None         # line -> minimum breaking strength (N)
    consequence_class: int = 1                  # DNV-OS-E301: 1 or 2
    dff: float = 5.0                            # design fatigue factor of the fatigue life

    def __post_init__(self):
        lo, hi = SLOPE_RANGE
        for m in self.slopes:
            if not lo <= m <= hi:
                raise UsageError(f"--m: S-N slopes must be between {lo:g} and {hi:g}, got {m!r}")
        if self.n_eq is not None and not (self.n_eq > 0.0 and math.isfinite(self.n_eq)):
            raise UsageError(f"--neq: must be > 0 and finite, got {self.n_eq!r}")
        if self.mpm_duration is not None and not (self.mpm_duration > 0.0
                                                  and math.isfinite(self.mpm_duration)):
            raise UsageError(f"--mpm-duration: must be > 0 s and finite, got "
                             f"{self.mpm_duration!r}")
        fatigue.tn_curve(self.tn_curve)
        strength.check_class(self.consequence_class)
        strength.check_dff(self.dff)
        for line, v in (self.mbs or {}).items():
            if not (v > 0.0 and math.isfinite(v)):
                raise UsageError(f"MBS of {line}: must be > 0 N and finite, got {v!r}")


def slope_key(m: float) -> str:
    return f"{m:g}"


@dataclass
class EndLoads:
    """Everything of one line end over one or several records (seeds)."""

    name: str
    values: dict
    ranges: np.ndarray
    counts: np.ndarray
    reasons: dict = field(default_factory=dict)     # statistic -> why it is undefined (NaN)


def _undefined(name: str, records: list[Record], s: LoadSettings, reason: str) -> EndLoads:
    nan = float("nan")
    values = {k: nan for k in ("max", "min", "mean", "std", "tz", "mpm")}
    values.update({"del": {slope_key(m): nan for m in s.slopes},
                   "damage": None if not (s.diameters and name.rsplit(".", 1)[0]
                                          in s.diameters) else nan})
    values["utilisation"] = None
    values["fatigue"] = None
    if len(records) > 1:
        values["gumbel"] = {"mu": nan, "beta": nan, "p90": nan, "seeds": len(records)}
    return EndLoads(name, values, np.zeros(0), np.zeros(0), {"all": reason})


def _not_finite(name: str, records: list[Record]) -> str | None:
    for r in records:
        bad = ~np.isfinite(r.series[name])
        if bad.any():
            k = int(np.argmax(bad))
            x = float(r.series[name][k])
            return (f"{'NaN' if math.isnan(x) else x} value at t = {r.t[k]:g} s"
                    + (f" of {r.source}" if r.source else ""))
    return None


def _reasons(values: dict, tz_crossings: bool) -> dict:
    """Why each NaN statistic of ``values`` is undefined."""
    out = {}
    for k, v in values.items():
        if k in ("utilisation", "fatigue"):     # undefined with the statistics they use
            continue
        flat = v.items() if isinstance(v, dict) else [(None, v)]
        for sub, x in flat:
            if isinstance(x, float) and not math.isfinite(x):
                key = k if sub is None else (f"DEL m={sub}" if k == "del" else f"{k} {sub}")
                out[key] = ("fewer than two up-crossings of the mean"
                            if k == "tz" and not tz_crossings
                            else "overflows double precision (values too large)")
    return out


def _end(name: str, records: list[Record], s: LoadSettings) -> EndLoads:
    bad = _not_finite(name, records)
    if bad:
        return _undefined(name, records, s, f"a {bad}")
    with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
        return _end_finite(name, records, s)


def _end_finite(name: str, records: list[Record], s: LoadSettings) -> EndLoads:
    xs = [r.series[name] for r in records]
    allx = np.concatenate(xs)
    duration = float(sum(r.duration for r in records))
    mean = float(np.mean(allx))
    # zero-up-crossing period: crossings of all records over their total span
    tz_each = [stats.zero_upcrossing_period(r.t, x) for r, x in zip(records, xs)]
    tz = float(np.nanmean(tz_each)) if np.any(np.isfinite(tz_each)) else float("nan")
    mom = [stats.spectral_moments(r.t, x) for r, x in zip(records, xs)]
    m0 = float(np.mean([m[0] for m in mom]))
    m2 = float(np.mean([m[2] for m in mom]))
    D = s.mpm_duration or duration / len(records)
    rc = [fatigue.cycles(x) for x in xs]
    ranges = np.concatenate([r for r, _ in rc])
    counts = np.concatenate([c for _, c in rc])
    n_eq = s.n_eq if s.n_eq is not None else duration * 1.0
    dels = {slope_key(m): fatigue.damage_equivalent_load(ranges, counts, m, n_eq)
            for m in s.slopes}
    line = name.rsplit(".", 1)[0]
    damage = None
    if s.diameters and line in s.diameters:
        damage = fatigue.tn_damage(ranges, counts, fatigue.tn_curve(s.tn_curve),
                                   s.diameters[line])
    values = {"max": float(np.max(allx)), "min": float(np.min(allx)), "mean": mean,
              "std": float(np.std(allx)), "tz": tz,
              "mpm": stats.rayleigh_mpm(mean, m0, m2, D), "del": dels, "damage": damage}
    values["utilisation"] = (strength.utilisation(mean, values["mpm"], s.mbs[line],
                                                  s.consequence_class)
                             if s.mbs and line in s.mbs else None)
    values["fatigue"] = (strength.fatigue_life(damage, duration, s.dff)
                         if damage is not None else None)
    if len(records) > 1:
        values["gumbel"] = stats.gumbel_fit([np.max(x) for x in xs])
    values = {k: (float("nan") if isinstance(v, float) and not math.isfinite(v) else v)
              for k, v in values.items()}
    return EndLoads(name, values, ranges, counts,
                    _reasons(values, tz_crossings=bool(np.any(np.isfinite(tz_each)))))


def analyse_ends(records: list[Record], settings: LoadSettings | None = None,
                 skip: float = 0.0) -> dict[str, EndLoads]:
    """Per line end, over ``records`` (several seeds of one case are pooled)."""
    if not records:
        raise UsageError("RESULTS: no record given")
    settings = settings or LoadSettings()
    records = [r.skipped(skip) for r in records]
    names = list(records[0].series)
    for r in records[1:]:
        if list(r.series) != names:
            raise UsageError(f"RESULTS: {r.source} has line ends {', '.join(r.series)}, not "
                             f"those of {records[0].source} ({', '.join(names)})")
    return {n: _end(n, records, settings) for n in names}


def analyse(records: list[Record], settings: LoadSettings | None = None,
            skip: float = 0.0) -> dict:
    """The ``loads`` JSON content (a dict; NaN where a quantity is undefined)."""
    return {n: e.values for n, e in analyse_ends(records, settings, skip).items()}


def json_safe(obj):
    """NaN and inf as null, so that the JSON is standard."""
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def diameters_from_config(cfg) -> dict[str, float]:
    """Nominal diameter per line: the line type's ``nominal_diameter``, else its ``diameter``
    (m)."""
    return {ln.name: float(ln.type.nominal_diameter if ln.type.nominal_diameter is not None
                           else ln.type.diameter) for ln in cfg.lines}


def mbs_from_config(cfg) -> dict[str, tuple[float, str]]:
    """(MBS in N, its source) per line whose type has an ``mbl`` or a chain ``grade``."""
    out = {}
    for ln in cfg.lines:
        m = strength.line_type_mbs(ln.type)
        if m is not None:
            out[ln.name] = m
    return out
