"""The time schemes in Python, a reference for the compiled ones (core/kernel/schemes.py).

The package runs every scheme compiled; these are the same schemes written plainly for
X'' = a(t, X, X') (thesis eq. 4.87, section 4.4.5), each combining accelerations of an
``accel(t, r, v)`` callable that also imposes the prescribed motion: the tests check them against
exact solutions (test_integrators) and the compiled schemes against them (test_compiled_schemes).
Each subclasses the package's scheme (its name, stability limit, order and history state).

:func:`use_python_schemes` makes a :class:`~mooring_ros.core.system.MooringSystem` step with
them: its substeps (:func:`advance`, in place of ``core.substeps.advance``) call the scheme's
:meth:`step` piece by piece.
"""
from __future__ import annotations

import math

import numpy as np

from mooring_ros.core import integrators


class CentralDifference(integrators.CentralDifference):
    """x_{n+1} = x_n + h v_{n+1/2}, v_{n+1/2} = v_n + h/2 a_n; one evaluation per step.

    The velocity-dependent forces (damping, drag) of a_{n+1} are evaluated on the predicted
    velocity v_{n+1/2} + h/2 a_n, which keeps the scheme second order with them.
    """

    def step(self, t, h, r, v, accel):
        if self._a is None:
            self._a = accel(t, r, v)
        v_half = v + 0.5 * h * self._a
        r1 = r + h * v_half
        a1 = accel(t + h, r1, v_half + 0.5 * h * self._a)
        self._a = a1
        return r1, v_half + 0.5 * h * a1


class RungeKuttaNystrom(integrators.RungeKuttaNystrom):
    """4th-order Runge-Kutta-Nystrom for y'' = f(t, y, y') (Kreyszig), four evaluations."""

    def step(self, t, h, r, v, accel):
        hh = 0.5 * h
        k1 = accel(t, r.copy(), v.copy())
        rm = r + hh * v + (h * h / 8.0) * k1
        k2 = accel(t + hh, rm.copy(), v + hh * k1)
        k3 = accel(t + hh, rm, v + hh * k2)
        k4 = accel(t + h, r + h * v + (h * h / 2.0) * k3, v + h * k3)
        r1 = r + h * v + (h * h / 6.0) * (k1 + k2 + k3)
        v1 = v + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        return r1, v1


class RK4(integrators.RK4):
    """Classic Runge-Kutta on the first-order system (X, X')."""

    def step(self, t, h, r, v, accel):
        hh = 0.5 * h
        a1 = accel(t, r.copy(), v.copy())
        r2, v2 = r + hh * v, v + hh * a1
        a2 = accel(t + hh, r2, v2)
        r3, v3 = r + hh * v2, v + hh * a2
        a3 = accel(t + hh, r3, v3)
        r4, v4 = r + h * v3, v + h * a3
        a4 = accel(t + h, r4, v4)
        r1 = r + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4)
        v1 = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        return r1, v1


class AdamsBashforthMoulton(integrators.AdamsBashforthMoulton):
    """4th-order Adams-Bashforth predictor, Adams-Moulton corrector (PECE), started with RK4
    and restarted whenever the step size changes."""

    _AB = np.array([55.0, -59.0, 37.0, -9.0]) / 24.0
    _AM = np.array([9.0, 19.0, -5.0, 1.0]) / 24.0

    def __init__(self):
        super().__init__()
        self._rk = RK4()

    def step(self, t, h, r, v, accel):
        if self._h is None or abs(h - self._h) > 1e-12 * h:
            self._hist, self._h = [], h
        if not self._hist:
            self._hist.insert(0, (v.copy(), accel(t, r.copy(), v.copy())))
        if len(self._hist) < 4:
            r1, v1 = self._rk.step(t, h, r, v, accel)
            self._hist.insert(0, (v1.copy(), accel(t + h, r1.copy(), v1.copy())))
            return r1, v1
        vs = [hv for hv, _ in self._hist]
        as_ = [ha for _, ha in self._hist]
        b = self._AB
        rp = r + h * (b[0] * vs[0] + b[1] * vs[1] + b[2] * vs[2] + b[3] * vs[3])
        vp = v + h * (b[0] * as_[0] + b[1] * as_[1] + b[2] * as_[2] + b[3] * as_[3])
        ap = accel(t + h, rp, vp)
        m = self._AM
        r1 = r + h * (m[0] * vp + m[1] * vs[0] + m[2] * vs[1] + m[3] * vs[2])
        v1 = v + h * (m[0] * ap + m[1] * as_[0] + m[2] * as_[1] + m[3] * as_[2])
        a1 = accel(t + h, r1.copy(), v1.copy())
        self._hist.insert(0, (v1.copy(), a1))
        del self._hist[4:]
        return r1, v1


class GeneralizedAlpha(integrators.GeneralizedAlpha):
    """Generalised-alpha (Chung and Hulbert 1993) solved fully: Newton on A_{n+1} with a
    finite-difference Jacobian of ``accel`` to round-off (the package's compiled scheme is
    linearly implicit with the analytic Jacobian of the stiff terms: one iteration). For small
    systems (the oscillators of test_implicit)."""

    def step(self, t, h, r, v, accel):
        am, af, b, g = self.alpha_m, self.alpha_f, self.beta, self.gamma
        if self._a is None:
            self._a = accel(t, r.copy(), v.copy())
        a0 = self._a

        def state(a1):
            r1 = r + h * v + h * h * ((0.5 - b) * a0 + b * a1)
            v1 = v + h * ((1.0 - g) * a0 + g * a1)
            return r1, v1

        def residual(a1):
            r1, v1 = state(a1)
            ra, va = (1.0 - af) * r1 + af * r, (1.0 - af) * v1 + af * v
            return (1.0 - am) * a1 + am * a0 - accel(t + (1.0 - af) * h, ra, va)

        a1 = a0.copy()
        for _ in range(50):
            R = residual(a1)
            J = np.empty((R.size, R.size))
            for k in range(R.size):
                d = np.zeros(R.size)
                d[k] = 1e-6 * max(1.0, float(np.max(np.abs(a1))))
                J[:, k] = (residual(a1 + d.reshape(a1.shape)) - R).ravel() / d[k]
            step = np.linalg.solve(J, -R.ravel()).reshape(a1.shape)
            a1 = a1 + step
            if np.max(np.abs(step)) <= 1e-13 * max(1.0, float(np.max(np.abs(a1)))):
                break
        self._a = a1
        return state(a1)


SCHEMES = {c.name: c for c in (CentralDifference, RungeKuttaNystrom, AdamsBashforthMoulton, RK4,
                               GeneralizedAlpha)}


def create(name: str):
    """The Python scheme of config name ``name``."""
    return SCHEMES[name]()


def advance(lines, kin, start, path, t0, t, n, integrator, lines_ptr=None):
    """``n`` steps of the Python scheme ``integrator`` from ``start`` (r, v, stick origins,
    ..., kinematics windows' state) at ``t0`` to ``t`` along ``path``, in pieces ending at the
    kinematics windows' edges: core.substeps.advance's contract, stepped in Python."""
    r, v, p0 = start[:3]
    r, v = r.copy(), v.copy()
    fair, anch = lines.moving, lines.fixed
    lines.seabed.p0[:] = p0
    anchor_pos = np.ascontiguousarray(lines.fixed_pos)
    h = (t - t0) / n
    if kin is not None:
        kin.restore(start[5])

    def accel(tau, r, v):
        p, pv, _ = path(tau)
        r[fair], v[fair] = p, pv
        r[anch], v[anch] = anchor_pos, 0.0
        if kin is not None:
            lines.fluid_at(tau, kin)
        return lines.accelerations(r, v)

    tk, tol, count = t0, 1e-6 * h, 0
    while tk < t - tol:
        if kin is not None and tk >= kin.t1 - tol:
            kin.advance(r, v)
        tb = t if kin is None or kin.t1 >= t - tol else kin.t1
        m = max(1, int(math.ceil((tb - tk) / h - 1e-6)))
        hp = (tb - tk) / m
        t_s = tk
        for _ in range(m):
            r, v = integrator.step(t_s, hp, r, v, accel)
            t_s += hp
            r[fair], v[fair] = path(t_s)[:2]
            r[anch], v[anch] = anchor_pos, 0.0
            if kin is not None:
                lines.fluid_at(t_s, kin)
            lines.commit(r, None if integrator.ends_on_accepted_state else v)
        tk = tb
        count += m
    new_p0 = lines.seabed.p0.copy()
    lines.seabed.p0[:] = p0
    return r, v, new_p0, integrator, count


def use_python_schemes(system) -> None:
    """Make ``system`` (not started) step with the Python scheme of its integrator."""
    assert not system.started
    system.stepper.integrator = create(system.stepper.integrator.name)
    system.stepper.substeps = advance
