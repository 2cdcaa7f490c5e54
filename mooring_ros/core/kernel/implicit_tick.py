"""The one-call tick of the implicit scheme (issue 30): :func:`tick_generalized_alpha` is
:func:`~.tick.tick_central_difference` with generalised-alpha's steps
(:func:`~.implicit.advance_generalized_alpha`) in place of central difference's: the motion's
check, the body's points and their Hermite path (:func:`~.tick.tick_start`), the steps, then the
loads of the state (:func:`~.tick.tick_end`), in one compiled call, the same arithmetic as the
general path's (``Stepper.tick`` over :func:`~mooring_ros.core.substeps.advance`)."""
from __future__ import annotations

from numba import njit

from .implicit import advance_generalized_alpha
import numpy as np

from .tick import TICK_DONE, _NO_COEF, hermite_path, tick_end, tick_start


@njit(cache=True)
def tick_generalized_alpha(n, h, t0, H, ta, s, r, v, a, have_a, pos, quat, lin, ang, fl0, flv0,
                           data, ends, ga, evals, quick=False):
    """One output step (or one window of it) of a single body in still water: ``n`` steps of
    ``h`` from (r, v) at ``ta`` to t0 + s H, ``a`` the scheme's acceleration history (in
    place), ``ga`` its parameters (alpha_m, alpha_f, beta, gamma), ``evals[0]`` counts the
    Newton iteration's force evaluations; the rest as :func:`~.tick.tick_central_difference`,
    whose :class:`~.tick.TickResult` it returns."""
    fl, vel, arm, acc, status = tick_start(pos, quat, lin, ang, fl0, flv0, H, s, ends)
    return _steps(status, n, h, t0, H, ta, r, v, a, have_a, fl, vel, arm, acc, data, ends, ga,
                  evals, quick)


@njit(cache=True)
def tick_generalized_alpha_between(n, h, t0, H, r, v, a, have_a, fl, vel, arm, fl0, flv0, data,
                                   ends, ga, evals, quick=False):
    """:func:`tick_generalized_alpha` over a span [t0, t0 + H] that ends between two rows of
    output (kernel/block.py): the body's points at its end given (``fl`` moving with ``vel``,
    their offsets ``arm``: the rows' path there) instead of a pose; their Hermite path from
    ``fl0``, ``flv0`` over the span, ``n`` steps of ``h`` from t0 to its end."""
    acc = np.empty_like(fl)
    hermite_path(fl0, flv0, fl, vel, H, 1.0, ends.C, acc)
    return _steps(TICK_DONE, n, h, t0, H, t0, r, v, a, have_a, fl, vel, arm, acc, data, ends,
                  ga, evals, quick)


@njit(cache=True)
def _steps(status, n, h, t0, H, ta, r, v, a, have_a, fl, vel, arm, acc, data, ends, ga, evals,
           quick):
    """The steps on the path ``ends.C`` (when ``status`` is TICK_DONE), then the loads
    (``quick``: :func:`~.tick.tick_end`'s)."""
    if status == TICK_DONE:
        C = ends.C
        a, e = advance_generalized_alpha(n, h, ta, r, v, a, have_a, C[0], C[1], C[2], C[3], t0,
                                         H, ends.fair, ends.anch, ends.anchor_pos, data, False,
                                         _NO_COEF, 0.0, 1.0, ga[0], ga[1], ga[2], ga[3])
        evals[0] += e
    return tick_end(status, r, v, data, ends, fl, vel, arm, acc, quick)
