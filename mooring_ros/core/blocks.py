"""A block of output steps in one compiled call (issue 29): :func:`advance_block` runs the
rows of a block through :func:`~.kernel.block.block_central_difference` and leaves the
:class:`~.stepping.Stepper` as the tick-by-tick path (``Stepper.one_call_tick``, one call of
``MooringSystem.step`` a row) would have left it, with the same doubles (the implicit
scheme's steps may span rows instead, ``Stepper.spans``: then the rows inside a step are
interpolated, kernel/span.py); :class:`Block` holds the rows' loads as arrays (what a results
file writes), not an :class:`~.outputs.Outputs` a row.

It runs where the one-call tick runs (one body carrying every moving node, central
difference or generalised-alpha, still water or a uniform current, the compiled schemes) and
no line failure is configured (a failure is checked on each row's full outputs).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .kernel.block import CHECK_NOW, CHECKS, EXCEEDED, LEVEL, NEXT_CHECK, SPAN_STEPS, SWITCH, \
    block_central_difference
from .kinematics import Pose
from .outputs import Outputs
from .scheme_choice import CHECK_STEPS, SWITCH_LEVEL


@dataclass
class Block:
    """The rows of a block: ``t`` (n,), ``fairlead_tension`` and ``anchor_tension`` (n, L), the
    first body's ``force`` and ``moment`` (n, 3, world axes), the free-surface elevation above
    it (n,, zero: still water); ``last`` the :class:`Outputs` of its last row. ``done`` rows were
    taken (fewer than asked when a row's tick was not done: the caller steps that row on its
    own, which says why)."""

    t: np.ndarray
    fairlead_tension: np.ndarray
    anchor_tension: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    wave_elevation: np.ndarray
    last: Outputs | None
    done: int


def block_ready(stepper) -> bool:
    """Whether :func:`advance_block` can take the next rows."""
    return (stepper.t is not None and stepper.mode == "dynamic" and stepper.one_call_ready()
            and not stepper.out.failures)


def advance_block(stepper, times: np.ndarray, pos: np.ndarray, quat: np.ndarray,
                  lin: np.ndarray, ang: np.ndarray) -> Block:
    """The rows at ``times`` (increasing, after the state's time) with the body at ``pos``
    (n, 3), ``quat`` (n, 4, x y z w) moving with ``lin``, ``ang`` (n, 3, world); see the
    module's doc. Under ``integrator: auto`` the rows go in runs of one scheme each
    (:func:`_auto_runs`), as the tick-by-tick path would choose them."""
    if stepper.choice is None:
        return _advance(stepper, times, pos, quat, lin, ang, -1)[0]
    parts, i, n = [], 0, len(times)
    while i < n:
        j, explicit = _auto_run(stepper, times[i:], pos[i:], quat[i:], lin[i:], ang[i:])
        stepper._use(not explicit)
        stepper._coarsest(stepper.t)
        block, switch = _advance(stepper, times[i:i + j], pos[i:i + j], quat[i:i + j],
                                 lin[i:i + j], ang[i:i + j], -1 if explicit else SWITCH_LEVEL)
        parts.append(block)
        i += block.done
        if switch is not None:          # a snap the implicit step gave way to: the explicit
            c = stepper.choice          # scheme from the row it stopped at
            c.switches += 1
            c.hold("snap", stepper.t, switch, stepper.t_scale, least=True)
            stepper._use(False)
        elif block.done < j:
            break                       # (a row the tick-by-tick path redoes, naming why)
    if len(parts) == 1:
        return parts[0]
    done = [b for b in parts if b.done]
    last = done[-1].last if done else None
    return Block(*(np.concatenate([getattr(b, f) for b in parts]) for f in
                   ("t", "fairlead_tension", "anchor_tension", "force", "moment",
                    "wave_elevation")), last, sum(b.done for b in parts))


def _auto_run(st, times, pos, quat, lin, ang) -> tuple[int, bool]:
    """``auto``: how many of the rows from the first go to one scheme, and whether it is the
    explicit one, the holds of the rows' knot jumps applied (scheme_choice, as
    ``Stepper._choose`` a tick at a time). An implicit run also ends where its coarsest step
    level changes (SchemeChoice.coarsest_level), and at a knot that rings above the
    threshold at the coarsest step (which holds the coarser steps)."""
    c = st.choice
    rings = c.kink_ring(st.knot_jumps(times, pos, quat, lin, ang))
    flagged = np.flatnonzero(rings * 2.0 ** c.coarsest > c.threshold(st.t_scale))
    starts = np.concatenate([[st.t], times[:-1]])
    f = 0

    def holds_to(k):                     # the holds of the flagged rows up to k
        nonlocal f
        while f < len(flagged) and flagged[f] <= k:
            r = flagged[f]
            c.hold("input's acceleration jump", float(starts[r]), float(rings[r]), st.t_scale,
                   scales=True)
            f += 1

    holds_to(0)
    if not c.explicit_at(float(starts[0])):
        nxt = flagged[flagged > 0]
        j = int(nxt[0]) if len(nxt) else len(times)
        levels = c.coarsest_level(starts[:j])
        changed = np.flatnonzero(levels != levels[0])
        return (int(changed[0]) if len(changed) else j), False
    k = 0
    while True:                          # the first row past the hold, with the holds so far
        k = max(k + 1, int(np.searchsorted(starts, c.explicit_until * (1.0 - 1e-12) - 1e-9)))
        if k >= len(times):
            holds_to(len(times) - 1)
            return len(times), True
        holds_to(k)
        if not c.explicit_at(float(starts[k])):
            return k, True


def _advance(stepper, times, pos, quat, lin, ang, switch_level) -> tuple[Block, float | None]:
    """The rows by the scheme in use in one compiled call; and, when the implicit step gave way
    at a row (``switch_level``), that tick's largest change of a fairlead tension (N)."""
    st = stepper
    L = st.lines
    n, nl = len(times), L.n_lines
    fair, anch, wrench = np.empty((n, nl)), np.empty((n, nl)), np.empty((n, 6))
    a = st.integrator._a
    have = a is not None
    ictl = np.array([st.level, st.accuracy_checks, st.accuracy_exceeded, st.next_check,
                     int(st.check_now), 0], dtype=np.int64)
    fctl = np.array([st.error_estimate, 0.0])
    p = st.integrator.order
    ga = st.integrator.parameters if st.integrator.implicit else np.empty(0)
    evals = np.zeros(1, dtype=np.int64)
    done, r, v, a_new, have_new, last, steps, refined = block_central_difference(
        times, pos, quat, lin, ang, st.t, st.t_init, st.h_max, st.tolerance, st.fixed_dt,
        2.0 ** p / (2.0 ** p - 1.0), 2.0 ** p, st.WINDOW, st.CHECK_INTERVAL, st.SNAP_CHANGE,
        st.MAX_LEVEL, st.r, st.v, a if have else np.empty_like(st.r), have, st.fl, st.flv,
        st.last_tension.copy(), st.t_scale, ictl, fctl, L.kernel_args(), st.nodes.ends, fair,
        anch, wrench, ga, evals, SPAN_STEPS if st.integrator.implicit and st.spans else 0,
        switch_level,
        st.min_level, CHECK_STEPS if st.choice is not None and st.integrator.implicit else 0)
    st.level, st.accuracy_checks, st.accuracy_exceeded = (int(ictl[LEVEL]), int(ictl[CHECKS]),
                                                          int(ictl[EXCEEDED]))
    st.next_check, st.check_now = int(ictl[NEXT_CHECK]), bool(ictl[CHECK_NOW])
    st.error_estimate = float(fctl[0])
    if st.integrator.implicit:
        st.integrator.newton_evaluations += int(evals[0])
    out = None
    if done:
        i = done - 1
        t = float(times[i])
        st.r, st.v = r, v
        st.integrator._a = a_new if have_new else None
        st.steps += steps
        st.ticks += done
        st.one_call_ticks += done
        st.refined_ticks += refined
        st.t, st.fl, st.flv, st.acc = t, last.fl, last.vel, last.acc
        st.pose = Pose(pos[i].copy(), quat[i].copy())
        st.last_tension = last.fair_t.copy()
        st.out.loads = None
        out = st.out.of_tick(t, (0, r, v, a_new, None, last.fl, last.vel, last.arm, last.acc,
                                 last.wrench, last.f_fair, last.f_anchor, last.fair_t,
                                 last.anch_t, last.anch_lt, last.fair_lt, last.angle,
                                 last.vertical, last.uplift, last.T))
    return (Block(np.asarray(times[:done], dtype=float), fair[:done], anch[:done],
                  wrench[:done, :3], wrench[:done, 3:], np.zeros(done), out, done),
            float(fctl[1]) if ictl[SWITCH] else None)
