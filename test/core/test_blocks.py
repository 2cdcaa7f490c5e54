"""Many output steps in one compiled call (issue 29): ``MooringSystem.step_block`` against the
same rows taken by ``step`` one at a time, bit for bit (tensions, wrench, the state, the
step control and its counters), on a smooth case (OC4, the control's windows and checks), a
snapping slack chain (ECN Conf. 2 at 1.58 s, where the control refines the step and so the
level moves within a block), a fixed step (checked, not refined), the implicit scheme (its
steps within the rows; across them: test_implicit_spans); a block stops at a row whose
motion is not well formed, with the state of the row before it. The reference is the
tick-by-tick path (`Stepper.one_call_tick`), which the rest of the suite validates against
MoorDyn, the thesis and closed forms; the sampled motion (``motion_block.sample``) against the
motion sources called one time at a time; ``simulate``'s CSV bytes with and without blocks.
"""
import filecmp
import os

import numpy as np
import pytest

from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.system import MooringSystem
from mooring_ros.io import motion_block, run_blocks
from mooring_ros.io.motion import Harmonic, HarmonicMotion, TimeSeriesMotion
from support import cli_main, load

OC4 = HarmonicMotion([Harmonic("surge", 5.0, 10.0), Harmonic("heave", 1.0, 7.0),
                      Harmonic("pitch", 0.04, 9.0)], ramp=1.5)
SNAP = HarmonicMotion([Harmonic("surge", 0.1, 1.58)], ramp=1.0)


def _cases():
    return {
        # (central difference: the OC4 config's auto would take the implicit scheme here)
        "oc4_control": (load("oc4_semisubmersible").with_segments(20).with_solver(
            integrator="central_difference"), OC4, 0.01),
        "ecn_snap_refined": (load("ecn_conf2"), SNAP, 0.02),
        "oc4_fixed_dt": (load("oc4_semisubmersible").with_segments(20).with_solver(
            integrator="central_difference", dt=0.002),
                         OC4, 0.05),
        "oc4_generalized_alpha": (load("oc4_semisubmersible").with_segments(20).with_solver(
            integrator="generalized_alpha"), OC4, 0.01),
    }


def _rows(cfg, motion, times):
    """The first body's poses at ``times`` (motion about its initial pose) as Pose/Twist and
    as step_block's arrays."""
    p0 = np.array(cfg.bodies[0].initial_pose, dtype=float)
    m = HarmonicMotion(motion.harmonics, p0, ramp=motion.ramp)
    return [m(t) for t in times], motion_block.sample(m, times)


@pytest.mark.parametrize("name", ["oc4_control", "ecn_snap_refined", "oc4_fixed_dt",
                                  "oc4_generalized_alpha"])
def test_a_block_equals_its_rows_stepped_one_at_a_time_bit_for_bit(name):
    cfg, motion, dt_out = _cases()[name]
    times = np.arange(0, 201) * dt_out
    rows, arrays = _rows(cfg, motion, times)
    ref = MooringSystem(cfg)
    expected = [ref.step(t, *pt) for t, pt in zip(times.tolist(), rows)]
    system = MooringSystem(cfg)
    system.stepper.spans = False      # (the implicit scheme's steps across rows: test_spans)
    system.step(float(times[0]), *rows[0])
    blocks, i = [], 1
    while i < len(times):                      # blocks of 37 rows, the last one shorter
        j = min(len(times), i + 37)
        b = system.step_block(times[i:j], *(a[i:j] for a in arrays))
        assert b is not None and b.done == j - i
        blocks.append(b)
        i = j
    got = {k: np.concatenate([getattr(b, k) for b in blocks])
           for k in ("t", "fairlead_tension", "anchor_tension", "force", "moment")}
    exp = expected[1:]
    assert np.array_equal(got["t"], times[1:])
    assert np.array_equal(got["fairlead_tension"], [o.fairlead_tension for o in exp])
    assert np.array_equal(got["anchor_tension"], [o.anchor_tension for o in exp])
    assert np.array_equal(got["force"], [o.force for o in exp])
    assert np.array_equal(got["moment"], [o.moment for o in exp])
    last = blocks[-1].last
    assert np.array_equal(last.nodes, exp[-1].nodes)
    assert np.array_equal(last.segment_tension, exp[-1].segment_tension)
    for k in ("steps", "ticks", "refined_ticks", "one_call_ticks", "level", "error_estimate",
              "accuracy_checks", "accuracy_exceeded", "time"):
        assert getattr(system, k) == getattr(ref, k), k
    assert np.array_equal(system.r, ref.r) and np.array_equal(system.v, ref.v)
    if name == "ecn_snap_refined":
        assert ref.refined_ticks > 0            # the level moved within the blocks
    # and the next row, by step, from the block's state, equals the reference's
    t = float(times[-1]) + dt_out
    pose, twist = _rows(cfg, motion, [t])[0][0]
    assert np.array_equal(system.step(t, pose, twist).fairlead_tension,
                          ref.step(t, pose, twist).fairlead_tension)


def test_a_block_stops_at_a_motion_that_is_not_well_formed():
    cfg, motion, dt_out = _cases()["oc4_control"]
    times = np.arange(0, 21) * dt_out
    rows, arrays = _rows(cfg, motion, times)
    ref = MooringSystem(cfg)
    for t, pt in zip(times[:8].tolist(), rows[:8]):
        ref.step(t, *pt)
    system = MooringSystem(cfg)
    system.step(0.0, *rows[0])
    bad = [a.copy() for a in arrays]
    bad[1][8] = [0.0, 0.0, 0.5, 0.5]            # a quaternion of norm 0.71
    b = system.step_block(times[1:], *(a[1:] for a in bad))
    assert b.done == 7 and system.time == ref.time == times[7]
    assert np.array_equal(system.r, ref.r) and np.array_equal(system.v, ref.v)
    assert system.steps == ref.steps and system.accuracy_checks == ref.accuracy_checks
    with pytest.raises(ValueError, match="orientation"):
        system.step(float(times[8]), Pose(bad[0][8], bad[1][8]), Twist(bad[2][8], bad[3][8]))


def test_an_implicit_block_stops_before_a_motion_that_is_not_well_formed():
    """The implicit scheme's steps span rows in a block (20 segments a line: about 8 rows a
    step): a step ends before a row that is not well formed, so the rows before it are taken
    (it once stopped after the first row, the next step reaching the bad one), every one
    finite, and that row is refused by step() naming the field."""
    cfg, motion, dt_out = _cases()["oc4_generalized_alpha"]
    times = np.arange(0, 21) * dt_out
    rows, arrays = _rows(cfg, motion, times)
    system = MooringSystem(cfg)
    system.step(0.0, *rows[0])
    assert system.stepper.spans and system.dt > 5 * dt_out
    bad = [a.copy() for a in arrays]
    bad[1][8] = [0.0, 0.0, 0.5, 0.5]            # a quaternion of norm 0.71
    b = system.step_block(times[1:], *(a[1:] for a in bad))
    assert b.done == 7 and system.time == times[7]
    assert np.all(np.isfinite(b.fairlead_tension))
    with pytest.raises(ValueError, match="orientation"):
        system.step(float(times[8]), Pose(bad[0][8], bad[1][8]), Twist(bad[2][8], bad[3][8]))


def test_step_block_declines_what_only_step_runs():
    cfg, motion, dt_out = _cases()["oc4_control"]
    times = np.arange(1, 5) * dt_out
    _, arrays = _rows(cfg, motion, times)
    system = MooringSystem(cfg)
    assert system.step_block(times, *arrays) is None              # not started
    qs = MooringSystem(cfg.with_solver(mode="quasi-static"))
    qs.step(0.0, Pose.from_euler(*cfg.bodies[0].initial_pose))
    assert qs.step_block(times, *arrays) is None                  # quasi-static
    rk = MooringSystem(cfg.with_solver(integrator="rk4"))
    rk.step(0.0, Pose.from_euler(*cfg.bodies[0].initial_pose))
    assert rk.step_block(times, *arrays) is None                  # another scheme
    system.step(0.02, Pose.from_euler(*cfg.bodies[0].initial_pose))
    assert system.step_block(times, *arrays) is None              # rows not after the state


def test_the_sampled_motion_equals_the_sources_one_time_at_a_time(tmp_path):
    t = np.linspace(-0.3, 40.0, 2001)
    harmonic = HarmonicMotion([Harmonic("surge", 3.0, 11.0), Harmonic("roll", 0.2, 7.0),
                               Harmonic("pitch", -0.1, 5.0), Harmonic("yaw", 0.3, 13.0),
                               Harmonic("surge", 0.4, 2.0)], (1.0, -2.0, 0.5, 0.01, 0.02, 0.3),
                              ramp=6.0)
    ts = np.linspace(0.0, 40.0, 97)
    q = np.stack([np.sin(ts), np.cos(ts), 0.1 * ts, 0.1 * np.sin(ts), 0.05 * ts / 40,
                  np.cos(2 * ts)], axis=1)
    series = TimeSeriesMotion(ts, q)
    for m, tt in ((harmonic, t), (series, t[t >= 0.0])):
        pos, quat, lin, ang = motion_block.sample(m, tt)
        for i, ti in enumerate(tt.tolist()):
            pose, twist = m(ti)
            assert np.array_equal(pos[i], pose.position), (type(m), ti)
            assert np.array_equal(quat[i], pose.orientation), (type(m), ti)
            assert np.array_equal(lin[i], twist.linear), (type(m), ti)
            assert np.array_equal(ang[i], twist.angular), (type(m), ti)


@pytest.mark.parametrize("argv", [
    ["oc4_semisubmersible", "--duration", "8", "--harmonic", "surge", "5", "100",
     "--harmonic", "surge", "0.5", "8", "--harmonic", "heave", "3", "17.5"],
    ["ecn_conf2", "--duration", "4", "--harmonic", "surge", "0.1", "1.58", "--ramp", "2",
     "--output-dt", "0.005"],
])
def test_simulate_writes_the_same_bytes_with_and_without_blocks(tmp_path, monkeypatch, argv):
    with_blocks, rows = tmp_path / "blocks.csv", tmp_path / "rows.csv"
    take = run_blocks.BlockRunner.take
    in_blocks = []

    def counted(self, i):
        got = take(self, i)
        in_blocks.append(0 if got is None else got[1] - i)
        return got
    monkeypatch.setattr(run_blocks.BlockRunner, "take", counted)
    assert cli_main("simulate", *argv, "--output", with_blocks, "--quiet") == 0
    n_rows = len(with_blocks.read_text().splitlines()) - 1
    assert sum(in_blocks) == n_rows - 1                # every row but the first in blocks
    taken = []
    monkeypatch.setattr(run_blocks.BlockRunner, "take",
                        lambda self, i: taken.append(i) or None)
    assert cli_main("simulate", *argv, "--output", rows, "--quiet") == 0
    assert taken                                  # the row path was asked, and declined
    monkeypatch.setattr(run_blocks.BlockRunner, "take", take)
    assert filecmp.cmp(with_blocks, rows, shallow=False)


def test_simulate_refuses_a_tearing_row_within_a_block_as_row_by_row(tmp_path, monkeypatch,
                                                                     capsys):
    argv = ["simulate", "oc4_semisubmersible", "--duration", "30", "--harmonic", "surge",
            "120", "100", "--output"]
    codes, errs, files = [], [], []
    for blocks in (True, False):
        if not blocks:
            monkeypatch.setattr(run_blocks.BlockRunner, "take", lambda self, i: None)
        (tmp_path / str(blocks)).mkdir()
        out = tmp_path / str(blocks) / "run.csv"
        codes.append(cli_main(*argv, out))
        errs.append(capsys.readouterr().err.splitlines()[-1])
        files.append(out.read_bytes())
    assert codes == [2, 2] and "tears a line" in errs[0]
    assert errs[0] == errs[1].replace(f"{False}{os.sep}", f"{True}{os.sep}")
    assert files[0] == files[1] and len(files[0].splitlines()) > 100
