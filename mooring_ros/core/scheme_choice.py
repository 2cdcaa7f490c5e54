"""``solver.integrator: auto``: the step control chooses the scheme (issue 30).

The implicit scheme (generalised-alpha, :mod:`.kernel.implicit`) takes steps set by accuracy
(it starts from 8 times the explicit stable step); central difference takes steps set by its
stability limit. The implicit step is cheaper per unit of simulated time only where it is
several times the explicit one (it costs 2.7-5 explicit steps, docs/performance.md), and it is
right only where the modes it does not resolve carry nothing: above omega h = 1 the axial
modes ring at the scheme's frequency, not theirs, which step doubling does not see (it measures
a tick's error, not the dephasing of a ringing mode; docs/validation.md 5a). So:

- **implicit where the motion is smooth**: generalised-alpha at its step, refined by the step
  control down to ``SWITCH_LEVEL`` halvings;
- **explicit where a snap needs it**: when the control would refine the implicit step further
  (a slack-taut snap, a bed strike), the tick is redone by central difference;
- **explicit while unresolved modes ring**: an excitation rings the line's axial modes with a
  tension amplitude of about its impedance times the velocity it imposes,
  dT = sqrt(EA gamma) dv (a step of velocity dv on a string); the modes above omega = 1/h of the
  implicit step h then decay by the Rayleigh damping (thesis eq. 4.6) at the rate
  sigma = beta omega^2 / 2, slowest at omega = 1/h. Central difference integrates until
  dT exp(-sigma t) is below ``solver.tolerance`` times the smallest static fairlead tension.
  The excitations: the start (the static lines at rest, the fairleads moving at v: dv = |v|),
  a jump of the moving nodes' acceleration at an input's knot (dv = |da| h, the part of a kink
  the unresolved modes see), and a snap that made the implicit step give way (dT the tick's
  largest change of a fairlead tension). Without Rayleigh damping (beta = 0) they never decay:
  the run stays explicit.

- **coarser where the error is small**: once the ringing has decayed below the tolerance for
  the longer step too (sigma falls as 1/h^2: a step 2^k times longer waits 4^k times the hold,
  and a knot's ring, dv = |da| h, grows with it), the step control may take the implicit step
  up to 2^COARSEST times its start step where its error estimate is well below the tolerance
  (:meth:`coarsest_level`); a coarse step that breaks down (a non-finite state) is halved and
  redone. Only where no line lies on the seabed at the start (:attr:`coarsest`): with
  lines on the bed (OC4) the longer steps' checks escalated within 10-50 s to a step the
  explicit scheme had to take over (bench/results/auto.md), the taut TLP ran them clean.

Systems the implicit scheme does not integrate (free points, rods, free bodies, viscoelastic
lines) and those whose ticks take the general path (a sea's kinematics, several bodies or
coupled points, the lines' forces in parallel threads: the implicit scheme runs in the one-call
tick and the blocks only) run central difference throughout; a fixed ``solver.dt`` runs
central difference at or below its stable limit and generalised-alpha above it, without
switching.
"""
from __future__ import annotations

import math

import numpy as np

#: the implicit step's halvings the step control may take before the tick is left to central
#: difference (at 2 halvings the implicit step is twice the explicit one, where the explicit
#: scheme is the cheaper)
SWITCH_LEVEL = 1
#: the implicit step may grow to 2**COARSEST times its start step (the step level down to
#: -COARSEST) where the step control finds its error well below the tolerance
COARSEST = 2
#: under ``auto``, the implicit scheme's ticks are checked at least every CHECK_STEPS of its
#: steps (and at least every Stepper.CHECK_INTERVAL s; at every tick while refined or in a snap)
CHECK_STEPS = 16


class SchemeChoice:
    """The choice of ``integrator: auto`` for one system (see the module's doc).

    ``impedance`` and ``beta``: the largest sqrt(EA gamma) and the smallest Rayleigh beta of
    the segments; ``h_implicit`` the implicit scheme's largest step, s.
    """

    def __init__(self, impedance: float, beta: float, h_implicit: float, tolerance: float):
        self.impedance = float(impedance)
        self.beta = float(beta)
        self.h_implicit = float(h_implicit)
        self.tolerance = float(tolerance)
        #: decay rate of the slowest unresolved axial mode, 1/s
        self.sigma = 0.5 * self.beta / self.h_implicit ** 2
        #: the explicit scheme runs until this time (s, the stepper's clock)
        self.explicit_until = -math.inf
        #: what set the last hold: (cause, its time, the ringing amplitude N, the hold s)
        self.last_hold: tuple[str, float, float, float] | None = None
        #: ``coarse_until[k]``: the implicit step may be 2^k times its start step from then
        #: (k >= 1; [0] unused: explicit_until)
        self.coarse_until = [-math.inf] * (COARSEST + 1)
        #: the coarsest step 2^coarsest times the start step this system may take (set at
        #: each start: 0 where a line lies on the seabed)
        self.coarsest = COARSEST
        self.holds = 0          # excitations that held the explicit scheme
        self.switches = 0       # implicit ticks left to the explicit scheme by a snap

    @classmethod
    def of(cls, lines, h_implicit: float, tolerance: float) -> "SchemeChoice":
        """The choice for a :class:`~.line.LineSet` (segments' EA, Rayleigh damping, mass)."""
        ea = np.asarray(lines.EA_stiffest, dtype=float)
        impedance = float(np.max(np.sqrt(ea * lines.gamma)))
        ok = lines.EA > 0.0
        beta = float(np.min(lines.cEA[ok] / lines.EA[ok])) if np.any(ok) else 0.0
        return cls(impedance, max(beta, 0.0), h_implicit, tolerance)

    def threshold(self, t_scale: np.ndarray) -> float:
        """The ringing amplitude the implicit scheme may leave unresolved, N."""
        return self.tolerance * float(np.min(t_scale))

    def hold(self, cause: str, t: float, ring: float, t_scale: np.ndarray,
             least: bool = False, scales: bool = False) -> bool:
        """An excitation at ``t`` ringing at ``ring`` N (at the start step; with ``scales``
        a ring proportional to the step, a knot's): the explicit scheme until it has decayed
        below :meth:`threshold` (with ``least``, for one decay time 1/sigma at least: a snap,
        which the implicit step could not take), and the coarser implicit steps until it has
        decayed below it at their own rate (:meth:`coarsest_level`). Returns whether it holds
        the explicit scheme."""
        thr = self.threshold(t_scale)
        held = False
        for k in range(COARSEST + 1):
            ratio = ring * (2.0 ** k if scales else 1.0) / thr
            if least:
                ratio = max(ratio, math.e)
            if not ratio > 1.0:
                continue
            sigma = self.sigma / 4.0 ** k
            until = t + (math.log(ratio) / sigma if sigma > 0.0 else math.inf)
            if k:
                self.coarse_until[k] = max(self.coarse_until[k], until)
                continue
            held = True
            if until > self.explicit_until:
                self.explicit_until = until
                self.last_hold = (cause, t, ring, until - t)
                self.holds += 1
        return held

    def restart(self, on_seabed: bool) -> None:
        """No excitation yet (a new start); ``on_seabed``: a line lies on the bed (no step
        coarser than the start step)."""
        self.explicit_until, self.last_hold = -math.inf, None
        self.coarse_until = [-math.inf] * (COARSEST + 1)
        self.coarsest = 0 if on_seabed else COARSEST

    def coarsest_level(self, t) -> np.ndarray | int:
        """The lowest step level (-k: 2^k times the start step) the implicit step may take in
        a tick starting at ``t`` (s, or an array of starts)."""
        t = np.asarray(t, dtype=float)
        level = np.zeros(t.shape, dtype=np.int64)
        for k in range(1, self.coarsest + 1):
            level -= t >= self.coarse_until[k] * (1.0 - 1e-12) - 1e-9
        return int(level) if t.ndim == 0 else level

    def start_ring(self, velocities: np.ndarray) -> float:
        """The ringing of a start: the lines at rest, the fairleads at ``velocities`` (K, 3)."""
        v = np.asarray(velocities, dtype=float).reshape(-1, 3)
        return self.impedance * (float(np.max(np.linalg.norm(v, axis=1))) if len(v) else 0.0)

    def kink_ring(self, jump: float) -> float:
        """The ringing of an acceleration jump ``jump`` (m/s^2) at a knot."""
        return self.impedance * jump * self.h_implicit

    def explicit_at(self, t: float) -> bool:
        """Whether a tick starting at ``t`` is the explicit scheme's."""
        return t < self.explicit_until * (1.0 - 1e-12) - 1e-9

    def report(self) -> str:
        """One line: the choice's state (for the start's report and the diagnostics)."""
        if self.sigma <= 0.0:
            return ("auto: central difference throughout (no Rayleigh damping: the implicit "
                    "step's unresolved axial modes would never decay)")
        if self.last_hold is None:
            return "auto: generalized_alpha (no excitation above the tolerance)"
        cause, t, ring, held = self.last_hold
        coarse = (f" (steps up to {2 ** self.coarsest} times its start step from "
                  f"t={self.coarse_until[self.coarsest]:.6g} s)" if self.coarsest else "")
        return (f"auto: central difference for {held:.3g} s after the {cause} at t={t:.6g} s "
                f"(ringing {ring:.3g} N, decaying at {self.sigma:.3g} 1/s), then "
                f"generalized_alpha{coarse}")
