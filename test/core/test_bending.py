"""Bending stiffness EI (issue 24 item 4, MoorDyn's formulation, Hall et al. 2021): the nodal
forces of a sinusoidal bend against Euler-Bernoulli beam theory, no force on a straight line,
a stiff-enough line's statics, the stable step, MoorDyn's EI column, and MoorDyn-C on the same
file."""
import math

import numpy as np
import pytest

from mooring_ros.core import config, moordyn_file
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.system import MooringSystem
from support.one_line_file import one_line_file, settled_tensions


def beam(EI, N=40, L=10.0, EA=1.0):
    return MooringSystem(config.from_dict({
        "name": "b", "environment": {"depth": 50.0},
        "line_types": {"c": {"mass_per_length": 10.0, "diameter": 0.05, "EA": EA, "EI": EI}},
        "lines": [{"name": "l", "type": "c", "length": L, "segments": N,
                   "anchor": [-L, 0.0, -20.0], "fairlead": [0.0, 0.0, -20.0]}],
        "solver": {"integrator": "rk4"}}))          # (rk4's limit: no damped factor)


@pytest.mark.parametrize("N", [20, 40])
def test_a_sinusoidal_bend_is_held_by_beam_theorys_load(N):
    """Nodes on y = a sin(pi s / L) between the two pinned ends: beam theory's restoring load
    is -EI y'''' = -EI (pi / L)^4 y per unit length; each inner node's bending force (its y
    component; the weight is along z) is that times the segment length, to the discretisation's
    O((pi / N)^2)."""
    EI, L, a = 1e4, 10.0, 0.01
    system = beam(EI, N)
    x = np.linspace(-L, 0.0, N + 1)
    r = np.column_stack([x, a * np.sin(math.pi * (x + L) / L), np.full(N + 1, -20.0)])
    F = system.lines.forces(r, np.zeros_like(r))[0]
    ref = -EI * (math.pi / L) ** 4 * r[:, 1] * (L / N)
    np.testing.assert_allclose(F[2:-2, 1], ref[2:-2], rtol=1.5 * (math.pi / N) ** 2)
    straight = r.copy()
    straight[:, 1] = 0.0
    assert np.all(system.lines.forces(straight, np.zeros_like(r))[0][:, 1] == 0.0)


def test_the_bending_mode_bounds_the_stable_step():
    """The zigzag mode of the bending terms, omega = 4 sqrt(EI / gamma) / l^2, sets the stable
    step once it is the fastest: four times EI, half the step."""
    soft, stiff, stiffer = beam(0.0, EA=1e3), beam(1e6, EA=1e3), beam(4e6, EA=1e3)
    assert stiff.dt_limit < 0.1 * soft.dt_limit
    assert stiffer.dt_limit == pytest.approx(0.5 * stiff.dt_limit, rel=1e-9)


def test_the_statics_of_stiffer_cables_converge_and_carry_less_tension():
    """The banded Newton step of a line with EI converges for EI up to 1e7 N m^2 (1e8 too, slower) on a 265 m
    catenary; bending takes part of the line's weight off the suspended span, so the fairlead
    tension falls as EI grows."""
    tensions = []
    for EI in (0.0, 1e6, 1e7):
        cfg = config.from_dict({
            "name": "t", "environment": {"g": 9.81, "rho_w": 1025.0, "depth": 62.5},
            "line_types": {"c": {"mass_per_length": 100.0, "diameter": 0.1, "EA": 5e8,
                                 "damping_ratio": 0.5, "EI": EI}},
            "lines": [{"name": "l", "type": "c", "length": 265.0, "segments": 40,
                       "anchor": [-250.0, 0.0, -62.5], "fairlead": [0.0, 0.0, -10.0]}]})
        out = MooringSystem(cfg).step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0))
        tensions.append(out.fairlead_tension[0])
    assert tensions[0] > tensions[1] > tensions[2]
    assert tensions[1] == pytest.approx(tensions[0], rel=0.005)
    assert tensions[2] == pytest.approx(0.974 * tensions[0], rel=0.005)   # as MoorDyn-C (slow test)


DAT = one_line_file("l          0.1     100.0      5e8        -0.8        EIVAL 2.0    0.8    0.4     0.0")


def test_moordyns_ei_column_is_the_bending_stiffness():
    assert moordyn_file.parse(DAT.replace("EIVAL", "1e6"), "c.dat").config[
        "line_types"]["l"]["EI"] == 1e6
    with pytest.raises(moordyn_file.MoorDynFileError, match="c.dat:6: line type 'l' EI "
                                                            "'bend.txt': a bending stiffness"):
        moordyn_file.parse(DAT.replace("EIVAL", "bend.txt"), "c.dat")


@pytest.mark.slow
def test_a_line_with_ei_matches_moordyn(tmp_path):
    """MoorDyn-C 2.7 on the same file (EI 1e7 N m^2, dynamic relaxation settled to 1e-6): end
    tensions (net force on the end nodes) within 1 % (measured: 0.023 % and 0.071 %; EI moves
    them by -2.6 % and -3.7 % from EI 0)."""
    dat = tmp_path / "cable.dat"
    dat.write_text(DAT.replace("EIVAL", "1e7"))
    out = MooringSystem(config.load(dat)).step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0))
    fair, anch = settled_tensions(dat)
    assert out.fairlead_tension[0] == pytest.approx(fair, rel=0.01)
    assert out.anchor_tension[0] == pytest.approx(anch, rel=0.01)
