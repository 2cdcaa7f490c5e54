"""The start of a dynamic run, as MoorDyn offers it (``start_up`` in a config; MoorDyn's
initial-condition options TmaxIC, CdScaleIC, threshIC, dtIC, ICgenDynamic; docs/
moordyn_internals.md section 3).

- ``equilibrium`` (the default): the static equilibrium of the lumped-mass lines by Newton-
  Raphson from each line's catenary (:meth:`InitialState.equilibrium`: the thesis' section 4.4.2
  reference shape, what MoorDyn's relaxation tends to). Where it has no solution or does not
  converge (a line longer than its span plus height lies doubled on the seabed: no catenary),
  the run falls back on the relaxation below and says so (other failures stay errors).
- ``relaxation``: MoorDyn's initial-condition stage from MoorDyn's initial profiles (each line on
  its catenary where the catenary routine places it, else straight between its ends; free points
  where the config puts them), the moving ends held: with ``relaxation: dynamic``
  (ICgenDynamic 1) the lines' drag is multiplied by ``cd_scale`` (CdScaleIC) and the dynamics
  run in chunks of ``dt`` (dtIC) until every line's fairlead tension has stayed within
  ``threshold`` (threshIC, relative) of each of its last ten chunks' values, or ``tmax`` (TmaxIC)
  has passed; with ``relaxation: stationary`` (ICgenDynamic 0, MoorDyn-C's default) pseudo-time
  steps of MoorDyn's stationary solver (positions moved by a dt^2 / 2 at zero velocity, the
  step grown while the residual falls) until the largest node acceleration is below
  ``threshold`` (m/s^2) or ``tmax`` of pseudo-time has passed. The run then starts at rest from
  the relaxed shape.
- ``unrelaxed``: MoorDyn's ``TmaxIC 0``: the initial profiles at rest, no relaxation (for
  reproducing MoorDyn's transients).

:func:`initial_shape` puts the start's node positions into the stepper and returns one line that
says which start was used and how well it converged (every dynamic start, the converged default
too: it begins with :data:`EQUILIBRIUM`; a quasi-static run has no start to say: its lines are
their catenaries at every step).
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from . import catenary, schema
from .statics import StaticsError

METHODS = ("equilibrium", "relaxation", "unrelaxed")
RELAXATIONS = ("dynamic", "stationary")
#: the head of the converged default start's report line
EQUILIBRIUM = "start: the static equilibrium (Newton-Raphson from each line's catenary)"


@dataclass(frozen=True)
class StartUp:
    """How a dynamic run starts (module doc); the numbers default to MoorDyn-C 2.7's."""

    method: str = "equilibrium"
    relaxation: str = "dynamic"     # ICgenDynamic 1 (dynamic) or 0 (stationary)
    tmax: float = 120.0             # TmaxIC, s
    threshold: float = 0.001        # threshIC: relative tension change, or m/s^2 (stationary)
    dt: float = 1.0                 # dtIC, s: the chunk of the convergence check
    cd_scale: float = 5.0           # CdScaleIC: drag multiplier while relaxing


#: the allowed range of each number (docs/configuration.md's start_up rows)
LIMITS = {"tmax": (0.0, 1.0e5, "s"), "threshold": (1.0e-12, 1.0e3, ""), "dt": (1.0e-4, 1.0e4, "s"),
          "cd_scale": (1.0e-3, 1.0e4, "")}


def parse(value: Any, field: str = "start_up", error=schema.ConfigError) -> StartUp:
    """The ``start_up`` section of a config (absent or empty: the defaults)."""
    s = schema.take({} if value is None else value, field, asdict(StartUp()), error=error)
    out = {"method": schema.choice(s["method"], f"{field}.method", METHODS, error=error),
           "relaxation": schema.choice(s["relaxation"], f"{field}.relaxation", RELAXATIONS,
                                       error=error)}
    for k, (lo, hi, unit) in LIMITS.items():
        out[k] = schema.number(s[k], f"{field}.{k}", minimum=lo, maximum=hi, unit=unit,
                               error=error)
    return StartUp(**out)


def _fallback(exc: Exception) -> bool:
    """Whether the Newton start's failure ``exc`` is the one a relaxation gets past: a line too
    long for a catenary, which lies doubled on the seabed (a single line: no catenary; in a
    network: a compressed Newton solution). Any other failure (no equilibrium at all, a
    line too short) stays an error that names it."""
    if isinstance(exc, StaticsError):
        return "compressed shape" in str(exc)
    return isinstance(exc, catenary.CatenaryError) and "double back" in str(exc)


def initial_shape(start: StartUp, statics, st, fl: np.ndarray, sweeps: int, t: float, pose,
                  arm: np.ndarray) -> str:
    """The start's node positions into ``st.r`` (the stepper, not started: its ``start`` follows)
    with the moving nodes at ``fl``; returns the report line (empty in quasi-static mode)."""
    if start.method == "equilibrium" or st.mode != "dynamic":
        try:
            statics.equilibrium(st, fl, sweeps)
        except (StaticsError, catenary.CatenaryError) as exc:
            if st.mode != "dynamic" or not _fallback(exc):
                raise
            why = f"the static equilibrium failed ({exc}); "
        else:
            if st.mode != "dynamic":
                return ""
            return f"{EQUILIBRIUM} converged: {_residual(statics.lines, st)}"
    else:
        why = ""
    profiles(statics, st, fl)
    if start.method == "unrelaxed":
        return ("start: MoorDyn's unrelaxed start (TmaxIC 0): each line on its initial profile "
                "at rest, no relaxation")
    if start.relaxation == "stationary":
        report = _stationary(start, statics, st)
    else:
        report = _dynamic(start, statics, st, fl, t, pose, arm)
    return f"start: {why}MoorDyn's {start.relaxation} relaxation: {report}"


def profiles(statics, st, fl: np.ndarray) -> None:
    """MoorDyn's initial line profiles (Line::initialize) into ``st.r``: each line on its
    elastic catenary (the fairlead the higher end, on the seabed when the lower end is on it)
    where that has a solution, else straight between its ends; free points at their configured
    positions, moving ends at ``fl``."""
    L, cfg = statics.lines, statics.cfg
    known = {int(n): np.asarray(p, dtype=float) for n, p in zip(L.fixed, L.fixed_pos)}
    known.update({int(n): np.asarray(p, dtype=float) for n, p in zip(L.moving, fl)})
    for g, ms in enumerate(L.groups):
        if g < len(L.free_points):
            for n in ms:
                known[int(n)] = np.asarray(cfg.point(L.free_points[g]).position, dtype=float)
    depth = cfg.environment.depth
    for j, ln in enumerate(cfg.lines):
        a, b = int(L.first[j]), int(L.last[j])
        A, B = known[a], known[b]
        s = np.linspace(0.0, 1.0, ln.segments + 1)
        pts = A + np.outer(s, B - A)
        lo, hi = (B, A) if B[2] < A[2] else (A, B)
        dxy = hi[:2] - lo[:2]
        XF, ZF = float(np.hypot(*dxy)), float(hi[2] - lo[2])
        W = float(L.w_seg[L.seg_line == j][0])
        if XF > 0.0 and ZF > 0.0 and W > 0.0:
            try:
                res = catenary.solve(XF, ZF, ln.length, ln.type.EA, W,
                                     seabed=abs(lo[2] + depth) < 1e-6 * ln.length)
                x, z, _ = res.profile(s * ln.length)
                e = dxy / XF
                cat = np.column_stack([lo[0] + x * e[0], lo[1] + x * e[1], lo[2] + z])
                cat[0], cat[-1] = lo, hi
                pts = cat[::-1] if B[2] < A[2] else cat
            except (catenary.CatenaryError, FloatingPointError, ValueError, ZeroDivisionError):
                pass
        st.r[a:b + 1] = pts
    statics.still_fluid(st.r)


def _scaled_drag(L, scale: float):
    """Multiply the lines' and free points' drag by ``scale``; returns what restores them."""
    saved = (L.C2.copy(), L.C3.copy(), L.g_load[:, 3].copy())
    L.C2 *= scale
    L.C3 *= scale
    L.g_load[:, 3] *= scale

    def restore():
        L.C2[:], L.C3[:], L.g_load[:, 3] = saved
    return restore


def _dynamic(start: StartUp, statics, st, fl, t: float, pose, arm) -> str:
    """MoorDyn's dynamic relaxation (ICgenDynamic 1) from the profiles in ``st.r``."""
    L = statics.lines
    restore = _scaled_drag(L, start.cd_scale)
    varies, st.fluid_varies = st.fluid_varies, False      # still water, as MoorDyn's IC stage
    progress, st.progress = st.progress, None             # (its times are not the run's)
    still = np.zeros_like(fl)
    history, done, score = [], False, math.inf
    try:
        st.start(t, fl, still, pose, arm)
        n_chunks = max(1, int(math.ceil(start.tmax / start.dt - 1e-9)))
        for k in range(1, n_chunks + 1):
            out = st.tick(t + k * start.dt, fl, still, pose, arm, None)
            history.append(np.asarray(out.fairlead_tension, dtype=float).copy())
            if len(history) > 10:
                now = history[-1]
                past = np.array(history[-11:-1])
                change = np.max(np.abs(now / np.where(past > 0.0, past, np.inf) - 1.0))
                score = min(score, float(change))
                if change < start.threshold:
                    done = True
                    break
        speed = float(np.max(np.linalg.norm(st.v[L.free], axis=1), initial=0.0))
    finally:
        restore()
        st.fluid_varies, st.progress = varies, progress
        st.reset()
    elapsed = k * start.dt
    head = (f"converged after {elapsed:g} s (fairlead tensions within threshIC {start.threshold:g}"
            f" of the last ten dtIC = {start.dt:g} s chunks)" if done else
            f"not converged in TmaxIC = {start.tmax:g} s (best relative tension change "
            f"{score:.3g} over ten chunks, threshIC {start.threshold:g})")
    return (f"{head}, drag x {start.cd_scale:g}; largest node speed then {speed:.3g} m/s, "
            f"{_residual(L, st)}; started at rest from there")


def _stationary(start: StartUp, statics, st) -> str:
    """MoorDyn-C's stationary solver (ICgenDynamic 0, MoorDyn2.cpp/Time.cpp): pseudo-time steps
    r += a dt^2 / 2 at zero velocity, dt grown 1 % a step (up to 50 times the stable step) while
    the largest free-node acceleration falls, halved back towards the last state (a 50/50 mix)
    and the growth undone when it rises; done below ``threshold`` m/s^2 or after ``tmax``."""
    L = statics.lines
    zero = np.zeros_like(st.r)
    free = L.free.copy()
    base = float(st.h_max)
    boost, elapsed, steps = 1.0, 0.0, 0
    r = st.r.copy()
    a = L.accelerations(r, zero)
    err = float(np.max(np.linalg.norm(a[free], axis=1), initial=0.0))
    best, best_at = err, 0.0
    # (MoorDyn gives up too when it stops improving: no new best in ten dtIC of pseudo-time)
    while (err > start.threshold and elapsed < start.tmax and steps < 2_000_000
           and elapsed - best_at <= 10.0 * start.dt):
        h = base * boost
        trial = r + 0.5 * a * h * h
        a_new = L.accelerations(trial, zero)
        e_new = float(np.max(np.linalg.norm(a_new[free], axis=1), initial=0.0))
        if not math.isfinite(e_new):
            raise StaticsError("start: the stationary relaxation diverged (non-finite "
                               "accelerations)")
        if e_new <= err:
            boost = min(boost * 1.01, 50.0)
            r, a, err = trial, a_new, e_new
        else:
            boost = max(boost / 1.01, 1.0)
            r = 0.5 * (r + trial)
            a = L.accelerations(r, zero)
            err = float(np.max(np.linalg.norm(a[free], axis=1), initial=0.0))
        elapsed += h
        if err < 0.99 * best:
            best, best_at = err, elapsed
        steps += 1
    st.r[:] = r
    head = (f"converged after {elapsed:.3g} s of pseudo-time ({steps} steps; largest node "
            f"acceleration {err:.3g} m/s^2 < threshIC {start.threshold:g})"
            if err <= start.threshold else
            f"not converged: stopped after {elapsed:.3g} s of pseudo-time of TmaxIC = "
            f"{start.tmax:g} s ({steps} steps; largest node acceleration {err:.3g} m/s^2, best "
            f"{best:.3g} at {best_at:.3g} s, threshIC {start.threshold:g})")
    return f"{head}; {_residual(L, st)}; started at rest from there"


def _residual(L, st) -> str:
    """The largest acceleration of a free node (a free point's with its lines) at rest at
    ``st.r`` without seabed friction (the start has no friction preload: the stick springs'
    origins are set when the run starts): how far the start is from equilibrium (MoorDyn's
    stationary measure)."""
    a = L.accelerations(st.r, np.zeros_like(st.r), friction=False)
    return (f"largest node acceleration at rest "
            f"{float(np.max(np.linalg.norm(a[L.free], axis=1), initial=0.0)):.3g} m/s^2")
