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

from .kernel.block import CHECK_NOW, CHECKS, EXCEEDED, LEVEL, NEXT_CHECK, \
    block_central_difference
from .kinematics import Pose
from .outputs import Outputs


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
    module's doc."""
    st = stepper
    L = st.lines
    n, nl = len(times), L.n_lines
    fair, anch, wrench = np.empty((n, nl)), np.empty((n, nl)), np.empty((n, 6))
    a = st.integrator._a
    have = a is not None
    ictl = np.array([st.level, st.accuracy_checks, st.accuracy_exceeded, st.next_check,
                     int(st.check_now)], dtype=np.int64)
    fctl = np.array([st.error_estimate])
    p = st.integrator.order
    ga = st.integrator.parameters if st.integrator.implicit else np.empty(0)
    evals = np.zeros(1, dtype=np.int64)
    done, r, v, a_new, have_new, last, steps, refined = block_central_difference(
        times, pos, quat, lin, ang, st.t, st.t_init, st.h_max, st.tolerance, st.fixed_dt,
        2.0 ** p / (2.0 ** p - 1.0), 2.0 ** p, st.WINDOW, st.CHECK_INTERVAL, st.SNAP_CHANGE,
        st.MAX_LEVEL, st.r, st.v, a if have else np.empty_like(st.r), have, st.fl, st.flv,
        st.last_tension.copy(), st.t_scale, ictl, fctl, L.kernel_args(), st.nodes.ends, fair,
        anch, wrench, ga, evals, st.integrator.implicit and st.spans)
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
    return Block(np.asarray(times[:done], dtype=float), fair[:done], anch[:done],
                 wrench[:done, :3], wrench[:done, 3:], np.zeros(done), out, done)
