"""Time integrators for X'' = a(t, X, X') (thesis eq. 4.87, section 4.4.5): what the solver
knows of each scheme besides its arithmetic, which is written once, compiled, in
:mod:`.kernel.schemes` (the tests hold a plain Python version as their reference:
test/reference_schemes.py): its name, its stability limit and order, and its history between
steps. ``stability`` is the largest omega*h for which the scheme is stable on an undamped
oscillator (the imaginary-axis limit); :class:`~mooring_ros.core.system.MooringSystem` turns it
into a stable time step.

- ``central_difference``: explicit central-difference scheme (velocity form, one evaluation per
  step), the thesis' first integrator;
- ``rkn``: 4th-order Runge-Kutta-Nystrom for y'' = f(t, y, y') (Kreyszig), four evaluations;
- ``abm``: 4th-order Adams-Bashforth predictor and Adams-Moulton corrector (PECE, two
  evaluations), started with RK4 and restarted whenever the step size changes. Its stability
  region does not contain the imaginary axis: an undamped oscillator grows slowly at any step
  (by 1.2x over 20,000 steps at omega h = 0.2, 7x at 0.3, 7e4x at 0.41), while the slightest
  damping (the lines' structural damping) makes it stable to about 0.6. Its limit is set at 0.3;
- ``rk4``: classic Runge-Kutta on the first-order system (X, X');
- ``generalized_alpha``: the implicit generalised-alpha scheme (Chung and Hulbert 1993),
  linearly implicit, the stiff terms through their Jacobian (:mod:`.kernel.implicit`), one
  evaluation per step: unconditionally stable, so its step is set by the accuracy control alone.
"""
from __future__ import annotations

import numpy as np


class Integrator:
    name = ""
    stability = 0.0      # omega h limit on an undamped oscillator
    evaluations = 0      # accelerations per step
    order = 2            # global order of accuracy (the step-doubling error estimate uses it)
    #: the last acceleration of a step is evaluated at the accepted state, so the friction
    #: state can be committed from it (RK4 and RKN end on a trial state: re-evaluated)
    ends_on_accepted_state = True
    #: unconditionally stable (no stable-step limit on a fixed ``solver.dt``)
    implicit = False

    def damped_factor(self, zeta: np.ndarray) -> np.ndarray:
        """Stable omega h on a damped oscillator, as a fraction of ``stability``.

        sqrt(1 + zeta^2) - zeta, the classic explicit bound; a scheme whose damped limit is
        tighter overrides it (checked against the measured limits in test_integrators).
        """
        return np.sqrt(1.0 + zeta ** 2) - zeta

    def reset(self) -> None:
        """Forget any history (after a reset of the state or a jump in the motion)."""


class CentralDifference(Integrator):
    """x_{n+1} = x_n + h v_{n+1/2}, v_{n+1/2} = v_n + h/2 a_n; one evaluation per step.

    The velocity-dependent forces (damping, drag) of a_{n+1} are evaluated on the predicted
    velocity v_{n+1/2} + h/2 a_n, which keeps the scheme second order with them.
    """

    name = "central_difference"
    stability = 2.0
    evaluations = 1

    def __init__(self):
        self._a = None           # the last acceleration (N, 3), None before the first step

    def damped_factor(self, zeta):
        # the predicted velocity is an explicit Euler step of the damping, which lowers the
        # classic bound: measured 0.91, 0.67, 0.57, 0.52, 0.50 of it at zeta = 0.1, 0.5, 1, 2,
        # 5; (1 + zeta) / (1 + 3 zeta) stays below those everywhere (test_integrators)
        return (np.sqrt(1.0 + zeta ** 2) - zeta) * (1.0 + zeta) / (1.0 + 3.0 * zeta)

    def reset(self) -> None:
        self._a = None


class RungeKuttaNystrom(Integrator):
    """4th-order Runge-Kutta-Nystrom for y'' = f(t, y, y') (Kreyszig), four evaluations."""

    name = "rkn"
    stability = 2.58
    evaluations = 4
    order = 4
    ends_on_accepted_state = False


class RK4(Integrator):
    """Classic Runge-Kutta on the first-order system (X, X'), four evaluations."""

    name = "rk4"
    stability = 2.82
    evaluations = 4
    order = 4
    ends_on_accepted_state = False


class AdamsBashforthMoulton(Integrator):
    """4th-order Adams-Bashforth predictor, Adams-Moulton corrector (PECE, two evaluations),
    started with RK4 and restarted whenever the step size changes; its history: the last four
    (velocity, acceleration) pairs and their step."""

    name = "abm"
    stability = 0.3      # no sharp limit: weakly unstable on the imaginary axis (see module doc)
    evaluations = 2
    order = 4

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self._hist: list[tuple[np.ndarray, np.ndarray]] = []   # (v, a), newest first
        self._h = None          # the step of the history

    def arrays(self, n_nodes: int, h: float) -> tuple[np.ndarray, np.ndarray, int]:
        """The history as arrays for the compiled scheme (kernel.advance_abm): velocities and
        accelerations (4, N, 3), newest first, and how many are valid; restarted (0) when the
        step size ``h`` differs from the history's."""
        hv, ha = np.zeros((4, n_nodes, 3)), np.zeros((4, n_nodes, 3))
        if self._h is None or abs(h - self._h) > 1e-12 * h:
            self._hist, self._h = [], h
        for k, (v, a) in enumerate(self._hist):
            hv[k], ha[k] = v, a
        return hv, ha, len(self._hist)

    def store(self, hv: np.ndarray, ha: np.ndarray, count: int) -> None:
        """Take back the history the compiled scheme left (see :meth:`arrays`)."""
        self._hist = [(hv[k].copy(), ha[k].copy()) for k in range(count)]


class GeneralizedAlpha(Integrator):
    """Generalised-alpha (Chung and Hulbert 1993) with the spectral radius ``RHO_INF`` at an
    infinite step, linearly implicit (:mod:`.kernel.implicit`); second order, one evaluation per
    step (two with seabed friction: the commit at the accepted state), its history the last
    acceleration variable like central difference's.

    It has no stability limit: ``stability`` is the largest step the accuracy control starts
    from, as omega h on the stiffest axial mode (``damped_factor`` 1: damping does not lower
    it), and the control halves it where a tick needs it (:mod:`.stepping`). On an undamped
    oscillator the scheme's dissipation per cycle is set by ``RHO_INF``: none at 1 (the
    trapezoidal rule), 1 - rho(omega h) at any step below 1.

    Lines only: free points and rigid objects (rods, free bodies) are refused, their couplings
    are not in the block-tridiagonal system.
    """

    name = "generalized_alpha"
    #: the spectral radius at an infinite step: 1 keeps every mode undamped (no numerical
    #: dissipation), below 1 the unresolved axial modes are damped
    RHO_INF = 0.9
    stability = 16.0
    evaluations = 1
    order = 2
    implicit = True

    def __init__(self):
        rho = self.RHO_INF
        self.alpha_m = (2.0 * rho - 1.0) / (rho + 1.0)
        self.alpha_f = rho / (rho + 1.0)
        self.gamma = 0.5 - self.alpha_m + self.alpha_f
        self.beta = 0.25 * (1.0 - self.alpha_m + self.alpha_f) ** 2
        #: (alpha_m, alpha_f, beta, gamma) for the compiled one-call tick
        self.parameters = np.array([self.alpha_m, self.alpha_f, self.beta, self.gamma])
        self._a = None
        #: force evaluations of the steps' Newton iterations so far (a diagnostic: one per
        #: step where no segment turns taut or slack)
        self.newton_evaluations = 0

    def damped_factor(self, zeta):
        return np.ones_like(np.asarray(zeta, dtype=float))

    def reset(self) -> None:
        self._a = None


_SCHEMES = {c.name: c for c in (CentralDifference, RungeKuttaNystrom, AdamsBashforthMoulton, RK4,
                                GeneralizedAlpha)}


def create(name: str) -> Integrator:
    """Create an integrator by its config name."""
    try:
        return _SCHEMES[name]()
    except KeyError:
        raise ValueError(f"solver.integrator: unknown integrator {name!r} "
                         f"(one of {', '.join(_SCHEMES)})") from None
