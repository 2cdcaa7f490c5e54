"""Many output steps in one compiled call (issue 29): :func:`block_central_difference` runs the
one-call tick (:func:`~.tick.tick_central_difference`) for a block of output times, with the
accuracy control of :class:`~mooring_ros.core.stepping.Stepper` (windows of at most ``window``
stable steps, step doubling when a check is due, the step level moved up and down) done here
rather than in Python, so that a row of output costs no Python: the same arithmetic in the same
order as the tick-by-tick path (``Stepper.one_call_tick``, ``_check_accuracy``,
``_due_for_check``), hence the same doubles.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .implicit_tick import tick_generalized_alpha, tick_generalized_alpha_between
from .span import interpolated_loads
from .tick import TICK_DONE, TICK_NON_FINITE, hermite_point, max_relative_change, motion_ok, \
    rigid_points, tick_central_difference, whole_segment_forces

#: ``ictl`` (in and out): the step control's integers; SWITCH set when a row stopped the block
#: because the implicit step would be refined beyond ``switch_level`` (``integrator: auto``,
#: scheme_choice), ``fctl[1]`` then that tick's largest change of a fairlead tension
LEVEL, CHECKS, EXCEEDED, NEXT_CHECK, CHECK_NOW, SWITCH = 0, 1, 2, 3, 4, 5
#: the implicit scheme's ticks in a block span rows up to SPAN_STEPS of its steps (the block's
#: ``span``), which then end between rows (the step in use, not the rows' grid, sets them: at
#: the rows' grid a 26 ms step over 10 ms rows was a 20 ms one)
SPAN_STEPS = 4


@njit(cache=True)
def _run(k, t0, t1, ta, tb, r0, v0, a0, have, p00, pos, quat, lin, ang, fl0, flv0, data, ends,
         r, v, a, p0, ga, evals, given, gfl, gvel, garm):
    """The window [ta, tb] of the tick [t0, t1] in ``k`` steps from (r0, v0, a0 with ``have``,
    the seabed's stick origins p00) into (r, v, a, p0): ``Stepper._one_call_run``; central
    difference, or generalised-alpha of parameters ``ga`` when it has any (its Newton
    evaluations counted in ``evals[0]``). ``given``: the window [t0, t1] ends between rows,
    the body's points there ``gfl`` moving with ``gvel`` (offsets ``garm``) instead of the
    pose (implicit only)."""
    data.p0[:, :] = p00
    r[:, :] = r0
    v[:, :] = v0
    if have:
        a[:, :] = a0
    if given:
        res = tick_generalized_alpha_between(k, (t1 - t0) / k, t0, t1 - t0, r, v, a, have, gfl,
                                             gvel, garm, fl0, flv0, data, ends, ga, evals, True)
    elif ga.shape[0]:
        res = tick_generalized_alpha(k, (tb - ta) / k, t0, t1 - t0, ta, (tb - t0) / (t1 - t0),
                                     r, v, a, have, pos, quat, lin, ang, fl0, flv0, data, ends,
                                     ga, evals, True)
    else:
        res = tick_central_difference(k, (tb - ta) / k, t0, t1 - t0, ta, (tb - t0) / (t1 - t0),
                                      r, v, a, have, pos, quat, lin, ang, fl0, flv0, data, ends,
                                      None, True)
    p0[:, :] = data.p0
    return res


@njit(cache=True)
def _steps(span, h):
    """The number of steps of at most ``h`` (to round-off) that ``span`` takes."""
    return max(1, int(math.ceil(span / h - 1e-9)))


@njit(cache=True)
def _error(T_coarse, T_fine, t_scale, gain):
    """``Stepper._check_accuracy``'s estimate: max |T_coarse - T_fine| / max(t_scale, T_fine)
    times the Richardson gain (np.maximum's and np.max's arithmetic, NaN propagated)."""
    m = -np.inf
    for j in range(T_coarse.shape[0]):
        s = t_scale[j]
        f = T_fine[j]
        if not (s >= f):
            s = f
        x = abs(T_coarse[j] - f) / s
        if x != x:
            return x * gain
        if x > m:
            m = x
    return m * gain


@njit(cache=True)
def _interval(check_interval, check_steps, h_max, level):
    """``Stepper.check_interval``: the routine checks' grid at the step level ``level``."""
    if check_steps > 0:
        return max(check_interval, check_steps * (h_max / 2.0 ** level))
    return check_interval


@njit(cache=True)
def block_central_difference(times, pos, quat, lin, ang, t_prev, base, h_max, tol, fixed_dt,
                             gain, p2, window, check_interval, snap, max_level, r, v, a, have_a,
                             fl0, flv0, last_tension, t_scale, ictl, fctl, data, ends, fair_out,
                             anch_out, wrench_out, ga, evals, span, switch_level,
                             min_level=0, check_steps=0):
    """The rows ``times`` (after ``t_prev``; the body's motion ``pos``, ``quat``, ``lin``,
    ``ang`` a row each) from the state (r, v, a with ``have_a``; the body's points ``fl0``
    moving with ``flv0``), each as ``Stepper.one_call_tick`` does it: the tick in windows, a
    window checked by step doubling when due (``ictl``: level, checks, exceeded, next check,
    check now; ``fctl[0]``: the error estimate; ``last_tension``: the fairlead tensions of the
    last window, all updated in place). Row i's fairlead and anchor tensions and the first
    body's wrench go to ``fair_out[i]``, ``anch_out[i]``, ``wrench_out[i]``. The scheme is
    central difference, or generalised-alpha when ``ga`` holds its parameters (alpha_m,
    alpha_f, beta, gamma; its Newton evaluations counted in ``evals[0]``): the same step
    control for both. With ``span`` > 0 (the implicit scheme) a step may end beyond the next
    row: a tick then ends at the row within ``span`` steps in use (h_max / 2^level) after the
    last tick's end where its equal steps are the longest (the first such), in windows of one
    step each that end between rows (the body's points there on the rows' cubic Hermite path,
    :func:`~.tick.hermite_point`; each window its own path from its start), and the rows
    inside a window are the loads of the state interpolated over it
    (:func:`~.span.interpolated_loads`); without, each row is a tick.

    Stops at the first row whose tick is not done (a non-finite state, a motion that is not
    well formed): that row and those after it are not taken, the state and the control are as
    after the last row done (the caller redoes that row on the tick-by-tick path, which names
    the fault); and, with ``switch_level`` >= 0, at the first row whose step the control would
    refine beyond ``switch_level`` halvings (``ictl[SWITCH]`` set: the caller redoes it by the
    explicit scheme). Returns (rows done, r, v, a, whether a holds a history, the last row's
    :class:`~.tick.TickResult`, steps taken, rows at a refined step).

    ``min_level`` < 0 (``integrator: auto``'s implicit scheme): the control may take the step
    up to h_max * 2^-min_level where the error is well below the tolerance, and halves a step
    above h_max that breaks down (a non-finite state) and redoes it; ``check_steps`` > 0: the
    routine checks at least that many steps apart (``Stepper.check_interval``)."""
    sr, sv, sa = r.copy(), v.copy(), a.copy()              # the window's start
    kr, kv, ka = np.empty_like(r), np.empty_like(r), np.empty_like(r)   # its result kept
    fr, fv, fa = np.empty_like(r), np.empty_like(r), np.empty_like(r)   # the check's run
    rr, rv, ra = np.empty_like(r), np.empty_like(r), np.empty_like(r)   # the row's start
    sp0, kp0, fp0, rp0 = (data.p0.copy(), np.empty_like(data.p0), np.empty_like(data.p0),
                          np.empty_like(data.p0))
    fl_prev, flv_prev = fl0.copy(), flv0.copy()
    wfl, wflv = fl0.copy(), flv0.copy()                    # a window's start points
    gfl, gvel, garm = np.empty_like(fl0), np.empty_like(fl0), np.empty_like(fl0)
    pfl, pvel, parm = np.empty_like(fl0), np.empty_like(fl0), np.empty_like(fl0)
    saved_tension = np.empty_like(last_tension)
    have = have_a
    # a typed result for "the last row" before the first (a refused motion changes nothing)
    last = tick_central_difference(1, 1.0, 0.0, 1.0, 0.0, 1.0, sr, sv, sa, False,
                                   np.full(3, np.nan), quat[0], lin[0], ang[0], fl_prev,
                                   flv_prev, data, ends, None)
    t_last = t_prev
    done, steps_total, refined = 0, 0, 0
    i = 0
    while i < times.shape[0]:
        j = i                       # the row this tick ends at (after i with ``span``)
        per_window = False          # windows of a step each, each its own path
        h_now = h_max / 2.0 ** ictl[LEVEL]
        if span > 0 and have:
            # the row within ``span`` steps after which the steps are the longest (the first
            # such); a step ends before a row that is not well formed
            best = (times[i] - t_last) / _steps(times[i] - t_last, h_now)
            e = i
            while (e + 1 < times.shape[0]
                   and times[e + 1] - t_last <= span * h_now * (1.0 + 1e-9)
                   and motion_ok(pos[e], quat[e], lin[e], ang[e])
                   and motion_ok(pos[e + 1], quat[e + 1], lin[e + 1], ang[e + 1])):
                e += 1
                step = (times[e] - t_last) / _steps(times[e] - t_last, h_now)
                if step > best * (1.0 + 1e-9):
                    best, j = step, e
            per_window = j > i or times[j] - t_last <= h_now * (1.0 + 1e-9)
        t = times[j]
        t0, t1 = t_last - base, t - base
        m = 1
        if per_window:
            m = _steps(t1 - t0, h_now)
        elif tol > 0.0:
            m = max(1, int(math.ceil(max(1, int(math.ceil((t1 - t0) / h_max - 1e-9)))
                                     / window)))
        s_level, s_checks, s_exc = ictl[LEVEL], ictl[CHECKS], ictl[EXCEEDED]
        s_next, s_now, s_err = ictl[NEXT_CHECK], ictl[CHECK_NOW], fctl[0]
        saved_tension[:] = last_tension
        rr[:, :] = sr
        rv[:, :] = sv
        ra[:, :] = sa
        s_have = have
        sp0[:, :] = data.p0
        rp0[:, :] = sp0
        p, q, w_lin, w_ang = pos[j], quat[j], lin[j], ang[j]
        ta, steps, ok = t0, 0, True
        res = last
        wfl[:, :] = fl_prev
        wflv[:, :] = flv_prev
        row = i                     # the next row inside the tick to output
        for w in range(1, m + 1):
            tb = t1 if w == m else t0 + (t1 - t0) * w / m
            given = per_window and w < m
            if given:               # the points at tb on the rows' path
                k = row
                while times[k] - base < tb:
                    k += 1
                x0, v0, tk = fl_prev, flv_prev, t0     # (the tick's start: row i - 1)
                if k > i:
                    rigid_points(pos[k - 1], quat[k - 1], lin[k - 1], ang[k - 1], ends.local,
                                 pfl, pvel, parm)
                    x0, v0, tk = pfl, pvel, times[k - 1] - base
                rigid_points(pos[k], quat[k], lin[k], ang[k], ends.local, gfl, gvel, garm)
                hk = times[k] - base - tk
                hermite_point(x0, v0, gfl, gvel, hk, (tb - tk) / hk, gfl, gvel)
            wa, wb = (ta, tb) if per_window else (t0, t1)
            n = _steps(tb - ta, h_max / 2.0 ** ictl[LEVEL])
            res = _run(n, wa, wb, ta, tb, sr, sv, sa, have, sp0, p, q, w_lin, w_ang, wfl, wflv,
                       data, ends, kr, kv, ka, kp0, ga, evals, given, gfl, gvel, garm)
            while res.status == TICK_NON_FINITE and ictl[LEVEL] < 0:
                ictl[LEVEL] += 1                # (a coarse step that broke down: halved)
                n = _steps(tb - ta, h_max / 2.0 ** ictl[LEVEL])
                res = _run(n, wa, wb, ta, tb, sr, sv, sa, have, sp0, p, q, w_lin, w_ang, wfl,
                           wflv, data, ends, kr, kv, ka, kp0, ga, evals, given, gfl, gvel,
                           garm)
            if res.status != TICK_DONE:
                ok = False
                break
            k_kept = n
            tension = res.fair_t
            due = False
            if tol > 0.0:
                if ictl[CHECK_NOW] != 0 or ictl[LEVEL] > 0:
                    due = True
                elif tb / _interval(check_interval, check_steps, h_max,
                                    ictl[LEVEL]) >= ictl[NEXT_CHECK] - 1e-6:
                    due = True
                else:
                    due = max_relative_change(tension, last_tension, t_scale) > snap
            if due:
                ictl[CHECKS] += 1
                ictl[CHECK_NOW] = 0
                while True:
                    fine = _run(2 * n, wa, wb, ta, tb, sr, sv, sa, have, sp0, p, q, w_lin,
                                w_ang, wfl, wflv, data, ends, fr, fv, fa, fp0, ga, evals, given,
                                gfl, gvel, garm)
                    if fine.status != TICK_DONE:
                        ok = False
                        break
                    err = _error(tension, fine.fair_t, t_scale, gain)
                    if switch_level >= 0 and err > tol and ictl[LEVEL] >= switch_level:
                        ictl[SWITCH] = 1
                        ring = 0.0
                        for q_ in range(last_tension.shape[0]):
                            ring = max(ring, abs(fine.fair_t[q_] - last_tension[q_]))
                        fctl[1] = ring
                        ok = False
                        break
                    if fixed_dt:
                        fctl[0] = err
                        if err > tol:
                            ictl[EXCEEDED] += 1
                        break                                   # the coarse result kept
                    keep_fine = True
                    if err > tol and ictl[LEVEL] < max_level:
                        ictl[LEVEL] += 1
                    else:
                        fctl[0] = err / p2
                        if err > tol:
                            ictl[EXCEEDED] += 1
                        elif ictl[LEVEL] > min_level and err * p2 < 0.5 * tol:
                            ictl[LEVEL] -= 1
                        keep_fine = False
                    kr, fr = fr, kr
                    kv, fv = fv, kv
                    ka, fa = fa, ka
                    kp0, fp0 = fp0, kp0
                    res, tension, k_kept = fine, fine.fair_t, 2 * n
                    n = 2 * n
                    if not keep_fine:
                        break
                if not ok:
                    break
                ictl[NEXT_CHECK] = int(math.floor(
                    tb / _interval(check_interval, check_steps, h_max, ictl[LEVEL])
                    + 1e-6)) + 1
            steps += k_kept
            last_tension[:] = tension
            if span > 0:            # the rows inside the window (span.interpolated_loads)
                data.p0[:, :] = kp0
                while row < j and times[row] - base <= tb + 1e-9 * (tb - ta):
                    interpolated_loads((times[row] - base - ta) / (tb - ta), tb - ta, sr, sv,
                                       sa, kr, kv, ka, pos[row], quat[row], lin[row], ang[row],
                                       data, ends, fr, fv, fair_out[row], anch_out[row],
                                       wrench_out[row])
                    row += 1
                wfl[:, :] = res.fl
                wflv[:, :] = res.vel
            sr, kr = kr, sr
            sv, kv = kv, sv
            sa, ka = ka, sa
            sp0, kp0 = kp0, sp0
            have = True
            ta = tb
        if not ok:
            ictl[LEVEL], ictl[CHECKS], ictl[EXCEEDED] = s_level, s_checks, s_exc
            ictl[NEXT_CHECK], ictl[CHECK_NOW], fctl[0] = s_next, s_now, s_err
            last_tension[:] = saved_tension
            data.p0[:, :] = rp0
            sr[:, :] = rr
            sv[:, :] = rv
            sa[:, :] = ra
            have = s_have
            break
        data.p0[:, :] = sp0
        fl_prev[:, :] = res.fl
        flv_prev[:, :] = res.vel
        last_tension[:] = res.fair_t
        fair_out[j, :] = res.fair_t
        anch_out[j, :] = res.anch_t
        wrench_out[j, :] = res.wrench[0]
        last = res
        t_last = t
        steps_total += steps
        refined += (j - i + 1) * int(ictl[LEVEL] > 0)
        done += j - i + 1
        i = j + 1
    if done:                        # (the rows' end loads took the end segments alone)
        last = whole_segment_forces(last, sr, sv, data, ends)
    return done, sr, sv, sa, have, last, steps_total, refined
