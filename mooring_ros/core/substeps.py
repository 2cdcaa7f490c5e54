"""The general path's substeps: an integrator's steps over an interval along the moving nodes'
path, in pieces that end at the kinematics windows' edges (:class:`~.waves.NodeKinematics`),
the substep loops compiled (kernel.advance_*)."""
from __future__ import annotations

import copy
import math

import numpy as np

from . import integrators, kernel
from .kinematics import Hermite

_NO_KIN = np.zeros((4, 0, 7))                  # the compiled step's window without kinematics
#: schemes whose substep loop runs in the compiled kernel (central difference has its own branch)
_COMPILED = {integrators.RK4: kernel.advance_rk4,
             integrators.RungeKuttaNystrom: kernel.advance_rkn,
             integrators.AdamsBashforthMoulton: kernel.advance_abm}


def advance(lines, kin, start, path: Hermite, t0: float, t: float, n: int, integrator,
            lines_ptr):
    """``n`` steps of ``integrator`` from the state ``start`` (r, v, stick origins p0, ...,
    kinematics windows' state) at ``t0`` to ``t`` along ``path``; ``start`` is left as it was,
    and so are the seabed's stick origins; the substep loops are compiled (kernel.advance_*,
    each scheme written once). ``lines_ptr()``: the parallel force kernel's ranges or None.
    Returns (r, v, the new stick origins, the integrator with its history, the steps taken);
    the caller checks the state is finite."""
    r, v, p0 = start[:3]
    r, v = r.copy(), v.copy()
    fair, anch = lines.moving, lines.fixed
    lines.seabed.p0[:] = p0
    anchor_pos = np.ascontiguousarray(lines.fixed_pos)
    h = (t - t0) / n
    if kin is not None:
        kin.restore(start[5])
    cd = isinstance(integrator, integrators.CentralDifference)
    ga = isinstance(integrator, integrators.GeneralizedAlpha)
    if ga:
        # the implicit scheme (kernel.advance_generalized_alpha), its history as central
        # difference's: the last acceleration variable
        have = integrator._a is not None
        a = integrator._a.copy() if have else np.zeros_like(r)
        integrator = copy.copy(integrator)
        data = lines.kernel_args()
    elif cd:
        # the same scheme, its substep loop compiled (kernel.advance_central_difference)
        have = integrator._a is not None
        a = integrator._a.copy() if have else np.zeros_like(r)
        integrator = integrators.CentralDifference()
        data = lines.kernel_args()
    else:
        # RK4, RKN and ABM: their substep loops compiled too (kernel.advance_rk4,
        # advance_rkn, advance_abm)
        data = lines.kernel_args()
        compiled = _COMPILED[type(integrator)]

    tk, tol, count = t0, 1e-6 * h, 0
    while tk < t - tol:
        # pieces end at the kinematics windows' edges (waves.NodeKinematics)
        if kin is not None and tk >= kin.t1 - tol:
            kin.advance(r, v)
        tb = t if kin is None or kin.t1 >= t - tol else kin.t1
        m = max(1, int(math.ceil((tb - tk) / h - 1e-6)))
        hp = (tb - tk) / m
        if ga:
            a, evals = kernel.advance_generalized_alpha(
                m, hp, tk, r, v, a, have, path.c0, path.c1, path.c2, path.c3, path.t0,
                path.h, fair, anch, anchor_pos, data, kin is not None,
                kin.coef if kin is not None else _NO_KIN, kin.t0 if kin else 0.0,
                max(kin.t1 - kin.t0, 1e-300) if kin else 1.0, integrator.alpha_m,
                integrator.alpha_f, integrator.beta, integrator.gamma)
            integrator.newton_evaluations += evals
            have = True
        elif cd:
            a = kernel.advance_central_difference(
                m, hp, tk, r, v, a, have, path.c0, path.c1, path.c2, path.c3, path.t0,
                path.h, fair, anch, anchor_pos, data, kin is not None,
                kin.coef if kin is not None else _NO_KIN, kin.t0 if kin else 0.0,
                max(kin.t1 - kin.t0, 1e-300) if kin else 1.0, lines_ptr())
            have = True
        elif compiled is kernel.advance_abm:
            hv, ha, count_h = integrator.arrays(r.shape[0], hp)
            count_h = compiled(m, hp, tk, r, v, hv, ha, count_h, path.c0, path.c1, path.c2,
                               path.c3, path.t0, path.h, fair, anch, anchor_pos, data,
                               kin is not None, kin.coef if kin is not None else _NO_KIN,
                               kin.t0 if kin else 0.0,
                               max(kin.t1 - kin.t0, 1e-300) if kin else 1.0)
            integrator.store(hv, ha, count_h)
        else:
            compiled(m, hp, tk, r, v, path.c0, path.c1, path.c2, path.c3, path.t0, path.h,
                     fair, anch, anchor_pos, data, kin is not None,
                     kin.coef if kin is not None else _NO_KIN, kin.t0 if kin else 0.0,
                     max(kin.t1 - kin.t0, 1e-300) if kin else 1.0)
        tk = tb
        count += m
    if cd or ga:
        integrator._a = a
    new_p0 = lines.seabed.p0.copy()
    lines.seabed.p0[:] = p0
    return r, v, new_p0, integrator, count
