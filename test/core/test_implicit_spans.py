"""The implicit scheme's steps across output rows (issue 30 item 2): in a block of rows
(``MooringSystem.step_block``, what ``simulate`` runs) a generalised-alpha step may be longer
than the output interval; the rows inside a step are the loads of the state interpolated over
it (kernel/span.py). Reference: central difference at an eighth of its stable step (converged)
through the same ramped motion, row by row: the peak and mean fairlead tensions after the ramp
within 1 %, and the rows inside the steps as close to it as the rows at the steps' ends in
every fairlead and anchor tension and the force on the body (the interpolant adds no error of
its own to the scheme's)."""
import math

import numpy as np
import pytest

from mooring_ros.core.system import MooringSystem
from mooring_ros.io import motion_block
from mooring_ros.io.motion import Harmonic, HarmonicMotion
from support import load

GA, CD = "generalized_alpha", "central_difference"
#: the motions, ramped in over RAMP s: OC4's heaves its slack catenaries off and onto the seabed,
#: the TLP's keeps its tendons taut
RAMP = 10.0
MOTIONS = {"oc4_semisubmersible": 1.0, "umaine_tlp": 0.05}


def _motion(name, p0):
    return HarmonicMotion([Harmonic("surge", 4.0, 20.0), Harmonic("surge", 0.5, 8.0),
                           Harmonic("heave", MOTIONS[name], 9.0)], p0, ramp=RAMP)


def _run(name, cfg, times, spans=True, block=50):
    """The fairlead and anchor tensions and the force on the body of the rows at ``times``
    (the first one the start) by blocks."""
    m = _motion(name, np.array(cfg.bodies[0].initial_pose, dtype=float))
    arrays = motion_block.sample(m, times)
    system = MooringSystem(cfg)
    system.stepper.spans = spans
    system.step(float(times[0]), *m(float(times[0])))
    rows, i = [], 1
    while i < len(times):
        j = min(len(times), i + block)
        b = system.step_block(times[i:j], *(a[i:j] for a in arrays))
        assert b is not None and b.done == j - i
        rows.append(np.hstack([b.fairlead_tension, b.anchor_tension, b.force]))
        i = j
    return np.concatenate(rows), system


def _errors(got, ref, times, lines):
    """The rows after the ramp and their errors against ``ref`` relative to its largest value
    of each column, once the peak and mean fairlead tensions are asserted within 1 %."""
    after = times[1:] >= RAMP
    peak, mean = ref[after, :lines].max(axis=0), ref[after, :lines].mean(axis=0)
    assert np.all(np.abs(got[after, :lines].max(axis=0) / peak - 1.0) < 0.01)
    assert np.all(np.abs(got[after, :lines].mean(axis=0) / mean - 1.0) < 0.01)
    scale = np.abs(ref[after]).max(axis=0)
    return after, np.abs(got - ref)[after] / np.maximum(scale, 1e-6 * scale.max())


@pytest.mark.parametrize("name,dt,per_step", [
    ("oc4_semisubmersible", 0.02, 2),           # slack catenaries on the seabed, 2 rows a step
    ("umaine_tlp", 0.03, 3),                    # taut tendons, 3 rows a step
    ("oc4_semisubmersible", 0.0, 0),            # the step control's own step (5 rows)
])
def test_steps_across_rows_keep_the_rows_right(name, dt, per_step):
    cfg = load(name).with_segments(20 if name.startswith("oc4") else 10)
    times = np.arange(0, 1601) * 0.01
    limit = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    ref, _ = _run(name, cfg.with_solver(integrator=CD, dt=limit / 8, tolerance=0.0), times)
    # (one block: its first row a step of its own, the scheme's history not started, then
    # steps of ``per_step`` rows, ending at the rows k = 0 mod per_step of times[1:])
    got, system = _run(name, cfg.with_solver(integrator=GA, dt=dt), times, block=len(times))
    rows = len(times) - 1
    if per_step:
        assert system.steps == 1 + math.ceil((rows - 1) / per_step)
    else:
        assert system.dt > 0.04 and system.steps < 0.5 * rows
    after, err = _errors(got, ref, times, len(cfg.lines))
    if per_step:
        # the rows inside the steps as right as those at their ends (the scheme's own error)
        inside = np.arange(rows)[after] % per_step != 0
        print(f"{name}: rows inside the steps {err[inside].max(axis=0)}, at their ends "
              f"{err[~inside].max(axis=0)} of the largest value (tensions, force)")
        assert inside.any()
        assert np.all(err[inside].max(axis=0) <= 1.2 * err[~inside].max(axis=0) + 1e-6)


def test_steps_end_between_rows_at_the_step_in_use():
    """A 25 ms step over 10 ms rows: the ticks span five rows in two steps that end between
    rows (at the rows' grid the step would be 20 ms: a fifth more steps), the body's points
    there on the rows' own path. Against the converged reference (central difference at an
    eighth of its stable step): the peak and mean within 1 %, the rows inside the ticks as right
    as those at their ends (root mean square), and the error of the 25 ms steps that of 20 ms steps at the rows'
    grid grown no more than h^2 (x 1.56) allows, with 15 % to spare."""
    name = "oc4_semisubmersible"
    cfg = load(name).with_segments(20)
    times = np.arange(0, 1601) * 0.01
    limit = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    ref, _ = _run(name, cfg.with_solver(integrator=CD, dt=limit / 8, tolerance=0.0), times)
    got, system = _run(name, cfg.with_solver(integrator=GA, dt=0.025), times, block=len(times))
    grid, _ = _run(name, cfg.with_solver(integrator=GA, dt=0.02), times, block=len(times))
    # the first row on its own, then ticks of 5 rows in 2 steps; the last 4 rows: 2 x 20 ms
    assert system.steps == 1 + 2 * (1595 // 5) + 2
    after, err = _errors(got, ref, times, len(cfg.lines))
    err_grid = _errors(grid, ref, times, len(cfg.lines))[1].max(axis=0)
    inside = np.arange(len(times) - 1)[after] % 5 != 0
    print(f"25 ms steps between rows: inside the ticks {err[inside].max(axis=0)}, at their "
          f"ends {err[~inside].max(axis=0)}; 20 ms steps at the rows: {err_grid}")
    # (root mean squares: the ends are a fifth of the rows, their maximum a coarser sample)
    rms_in = np.sqrt((err[inside] ** 2).mean(axis=0))
    rms_end = np.sqrt((err[~inside] ** 2).mean(axis=0))
    print(f"rms inside {rms_in}, at the ends {rms_end}")
    assert np.all(rms_in <= 1.2 * rms_end + 1e-6)
    assert np.all(err.max(axis=0) <= 1.15 * 1.5625 * err_grid + 1e-6)
