"""A rod pinned to a coupled body (``Body<n>Pinned``, body n Coupled; issue 23 item 1): its
end A on the body's driven path, its tilt free, the pin's acceleration the body's motion's,
its load on the body through the pin.

Fast: a pendulum on an accelerating pivot (a file of rods alone, in air): released hanging
from a body that starts accelerating at a constant a, the rod swings about the direction of
the effective gravity (g, -a) and reaches twice its angle, 2 atan(a / g) (energy in the
accelerating frame, any rigid rod); at the start the pin's load on the driver is the rod's
weight and -m (a - (L / 2) alpha), alpha = m (L / 2) a / I_A (its moment balance about the
pin), I_A = m (L^2 / 3 + d^2 / 16) as MoorDyn's lumped nodes and inertia supplement give it.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from mooring_ros.core.rigid import RigidSystem, load_model

D, L, MPL = 0.5, 20.0, 400.0                       # the pile: diameter, length, mass per metre
PENDULUM = f"""--------------------- MoorDyn Input File ------------------------------------
A pile hanging in air from a Coupled body, pinned (Body1Pinned).
---------------------- ROD TYPES ------------------------------------
TypeName   Diam   Mass/m   Cd    Ca    CdEnd   CaEnd
(name)     (m)    (kg/m)   (-)   (-)   (-)     (-)
pile       {D}    {MPL}    1.2   1.0   0.8     0.6
---------------------- BODIES ---------------------------------------
ID   Attachment  X0    Y0    Z0    r0    p0     y0    Mass     CG     I       Volume  CdA   Ca
(#)  (word)      (m)   (m)   (m)   (deg) (deg)  (deg) (kg)     (m)    (kg-m^2) (m^3)   (m^2) (-)
1    Coupled     0     0     50    0     0      0     0        0      0       0       0     0
---------------------- RODS ----------------------------------------
ID   RodType  Attachment   Xa    Ya    Za     Xb    Yb    Zb     NumSegs  RodOutputs
(#)  (name)   (word/ID)    (m)   (m)   (m)    (m)   (m)   (m)    (-)      (-)
1    pile     Body1Pinned  0.0   0.0   0.0    0.0   0.0   -{L}   10       -
---------------------- OPTIONS -----------------------------------------
0.002     dtM
9.81      g
1025      rho
100       WtrDpth
------------------------- need this line ----------------------------------
"""


class Accelerating:
    """A body's 6 coordinates and rates: from (0, 0, z0) at rest, x = a t^2 / 2."""

    def __init__(self, a: float, z0: float):
        self.a, self.z0 = a, z0

    def coordinates(self, t: float):
        return (np.array([0.5 * self.a * t * t, 0.0, self.z0, 0.0, 0.0, 0.0]),
                np.array([self.a * t, 0.0, 0.0, 0.0, 0.0, 0.0]))


def test_a_rod_pinned_to_an_accelerating_coupled_body_swings_to_twice_the_tilt_of_a_over_g(
        tmp_path):
    path = tmp_path / "pendulum.dat"
    path.write_text(PENDULUM)
    model = load_model(path)
    assert model.bodies[0].kind == "coupled" and model.rods[0].kind == "pinned"
    g, a = 9.81, 1.5
    s = RigidSystem(model, motion={"body1": Accelerating(a, 50.0)})
    s.advance(0.002)
    m = MPL * L
    I_A = m * (L * L / 3 + D * D / 16)
    alpha = m * 0.5 * L * a / I_A
    F = s.body_force(0)
    assert F[0] == pytest.approx(-m * (a - 0.5 * L * alpha), rel=1e-3)
    assert F[2] == pytest.approx(-m * g, rel=1e-3)
    assert F[4] == pytest.approx(0.0, abs=1e-6 * m * g * L)     # a pin turns no moment over
    tilt = []
    for _ in range(250):                  # 5 s: past the far end of the swing (3.6 s)
        s.advance(0.02)
        A, B = s.rod_nodes(0)[[0, -1]]
        np.testing.assert_allclose(A, [0.5 * a * s.t ** 2, 0.0, 50.0], atol=1e-9)
        tilt.append(math.atan2(A[0] - B[0], A[2] - B[2]))       # back from hanging, + trailing
    assert max(tilt) == pytest.approx(2 * math.atan(a / g), rel=1e-3)
    assert min(tilt) > -1e-3
