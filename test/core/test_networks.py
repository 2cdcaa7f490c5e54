"""Mooring networks against MoorDyn running the same (shipped) MoorDyn files, MoorPy statics of a
multi-section line, line failure and the anchor check.

Tensions compared with MoorDyn are the end segments' axial tensions (MoorDyn's API
``GetLineFairTen`` / ``GetLineNodeTen``, our ``fairlead_line_tension``: they exclude the end
node's lumped weight, which our ``fairlead_tension``, the load on the attachment, and MoorDyn's
output channels FAIRTEN/ANCHTEN include). The physics is made equal: same discretisation (the
files' NumSegs), MoorDyn's per-area seabed (kBot, cBot), no friction; MoorDyn's seabed has no
self-weight preload, ours does (resting nodes differ by w / kBot d, millimetres).
"""
import math
from pathlib import Path

import numpy as np
import pytest

from support import moordyn_ref
from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.statics import StaticsError
from mooring_ros.core.system import MooringSystem

FILES = Path(__file__).resolve().parents[2] / "config" / "moordyn"
CASES = ["chain_polyester_clump", "lazy_wave_buoy", "oc3_hywind_delta", "shared_line"]


def _poses(cfg):
    return {b.name: (Pose.from_euler(*b.initial_pose), Twist()) for b in cfg.bodies}


def _step(system, t, poses):
    first = system.body_names[0]
    pose, tw = poses[first]
    return system.step(t, pose, tw, bodies={k: v for k, v in poses.items() if k != first})


def _statics(name):
    cfg = config.load(FILES / f"{name}.dat")
    system = MooringSystem(cfg)
    out = _step(system, 0.0, _poses(cfg))
    pts = {n: out.point_positions[i] for i, n in enumerate(system.topology.free_points)}
    return cfg, system, out, pts


@pytest.mark.slow          # (a MoorDyn cross-check: 10-13 s each)
@pytest.mark.parametrize("name", CASES)
def test_network_statics_match_moordyn(name, tmp_path):
    """Static FAIRTEN and ANCHTEN of every line within 1 % of MoorDyn on the same file, and the
    free points where MoorDyn's initial-condition solve puts them (started from ours, run to
    threshIC 1e-6)."""
    cfg, system, out, pts = _statics(name)
    fa, an, md_pts = moordyn_ref.run(FILES / f"{name}.dat", cfg, lambda t: _poses(cfg), [0.0],
                                     points=pts, workdir=tmp_path)
    np.testing.assert_allclose(out.fairlead_line_tension, fa[0], rtol=0.01)
    np.testing.assert_allclose(out.anchor_line_tension, an[0], rtol=0.01)
    for k, p in pts.items():
        np.testing.assert_allclose(p, md_pts[k], atol=0.05)
    assert np.all(out.fairlead_line_tension > 0.0)


@pytest.mark.slow
@pytest.mark.parametrize("name", CASES)
def test_network_dynamics_match_moordyn(name, tmp_path):
    """Peak end tensions of every line within 2 % of MoorDyn under a ramped surge of the first
    body (3 m, 20 s period, 20 s ramp; peaks over 20-40 s, sampled every 0.05 s). Both sides
    RK4 at the files' dtM = 5e-4 s (the file's tScheme and dtM map to solver.integrator and
    solver.dt); converged: halving the step moves the peaks by < 1e-7 here and < 2e-5 in
    MoorDyn (checked on the lazy wave and the OC3 delta), and the peaks agree to 0.3 %."""
    cfg, system, out, pts = _statics(name)
    motion = moordyn_ref.surge(cfg, 3.0, 20.0, 20.0)
    times = np.arange(0.0, 40.0 + 1e-9, 0.05)
    ours_f, ours_a = [out.fairlead_line_tension], [out.anchor_line_tension]
    for t in times[1:]:
        o = _step(system, t, motion(t))
        ours_f.append(o.fairlead_line_tension)
        ours_a.append(o.anchor_line_tension)
    fa, an, _ = moordyn_ref.run(FILES / f"{name}.dat", cfg, motion, times, points=pts,
                                workdir=tmp_path)
    late = times >= 20.0
    for ours, md in ((np.array(ours_f), fa), (np.array(ours_a), an)):
        assert np.all(np.isfinite(ours))
        peak, md_peak = ours[late].max(axis=0), md[late].max(axis=0)
        np.testing.assert_allclose(peak, md_peak, rtol=0.02)
        swing = md[late].max(axis=0) - md[late].min(axis=0)
        assert np.any(swing > 0.02 * md_peak)       # the motion does load the lines


def test_refined_network_statics_converge_at_the_round_off_floor():
    """Chain-polyester-clump with four times the segments: the force residual of the finely
    divided stiff chain cannot get below its round-off floor (EA / l0 times 2.2e-16 |r|, about
    6e-5 N here, above 1e-9 of the weights), which used to stop the Newton solve; the fairlead
    tensions then stay within 0.2 % of the 20-24-8 segment solution (discretisation) with the
    thesis' preloaded seabed spring, within 0.5 % with MoorDyn's (the file's: its chain sinks
    3.8 mm into the bed, which the coarse touchdown resolves less well)."""
    from dataclasses import replace
    for contact, rtol in (("preloaded", 2e-3), ("surface", 5e-3)):
        cfg = config.load(FILES / "chain_polyester_clump.dat").with_seabed(contact=contact)
        fine = replace(cfg, lines=tuple(replace(ln, segments=4 * ln.segments)
                                        for ln in cfg.lines))
        coarse_out = _step(MooringSystem(cfg), 0.0, _poses(cfg))
        fine_out = _step(MooringSystem(fine), 0.0, _poses(fine))
        np.testing.assert_allclose(fine_out.fairlead_tension, coarse_out.fairlead_tension,
                                   rtol=rtol)


def test_multi_section_statics_match_moorpy():
    """Chain-polyester-chain with a clump weight: the end loads of every line (the tension at
    the line's true end, which MoorPy's catenary gives as TA, TB) and the two free points
    against MoorPy's quasi-static solution of the same MoorDyn file, solved to 1e-5 m (its
    default 0.05 m leaves 2 % force imbalances at the points). MoorPy: rigid seabed, no
    friction; here 20-24-8 segments and a stiff seabed: within 1 % and 0.05 m."""
    moorpy = pytest.importorskip("moorpy")
    cfg, system, out, pts = _statics("chain_polyester_clump")
    ms = moorpy.System(file=str(FILES / "chain_polyester_clump.dat"))
    ms.initialize()
    ms.solveEquilibrium(tol=1e-5, maxIter=2000)
    L = system.topology
    for j, line in enumerate(ms.lineList):   # horizontal tension, constant along each line
        k = L.first_seg[j]
        d = out.nodes[L.first[j] + 1] - out.nodes[L.first[j]]
        H = abs(out.segment_tension[k]) * math.hypot(d[0], d[1]) / np.linalg.norm(d)
        assert H == pytest.approx(math.hypot(*line.fA[:2]), rel=0.01)
    for j, end in ((1, "B"), (2, "A"), (2, "B")):    # the ends that hang (not on the seabed)
        ours = out.anchor_tension[j] if end == "A" else out.fairlead_tension[j]
        assert ours == pytest.approx(getattr(ms.lineList[j], "T" + end), rel=0.01)
    n_free = 0
    for i, p in enumerate(ms.pointList):
        if p.type == 0:        # free
            np.testing.assert_allclose(pts[f"point{i + 1}"], p.r, atol=0.05)
            n_free += 1
    assert n_free == 2


def _oc3():
    return config.load(FILES / "oc3_hywind_delta.dat")


def _with_failure(cfg, **failure):
    from dataclasses import replace
    from mooring_ros.core.network import Failure
    return replace(cfg, failures=(Failure("f1", **failure),))


def _run(system, cfg, times, motion):
    outs = []
    for t in times:
        outs.append(_step(system, t, motion(t)))
    return outs


def test_failure_at_time_releases_the_bridle():
    """A bridle of the OC3 delta released from its fairlead at t = 2 s: its end-B tension is 0
    from then on, its end keeps moving (free), the platform force changes by about the
    bridle's former pull, nothing becomes NaN, and the event is reported once."""
    cfg = _with_failure(_oc3(), point="point3", lines=("line2",), time=2.0)
    system = MooringSystem(cfg)
    times = np.arange(0.0, 6.0 + 1e-9, 0.1)
    outs = _run(system, cfg, times, lambda t: _poses(cfg))
    before = [o for o in outs if o.t < 2.0 - 1e-9]
    after = [o for o in outs if o.t >= 2.0 - 1e-9]
    assert all(o.fairlead_tension[1] > 1e5 for o in before)
    assert all(o.fairlead_tension[1] == 0.0 and o.fairlead_line_tension[1] == 0.0
               for o in after)
    assert all(o.released[1, 1] and not o.released[1, 0] for o in after)
    events = [e for o in outs for e in o.events]
    assert len(events) == 1 and "line2 end B released from point 'point3'" in events[0]
    assert after[0].events and after[0].t == pytest.approx(2.0)
    f0, f1 = before[-1].fairlead_force[1], before[-1].force
    df = after[0].force - f1
    assert np.linalg.norm(df + f0) < 0.2 * np.linalg.norm(f0)   # lost about the bridle's pull
    node = system.topology.last[1]
    assert np.linalg.norm(after[-1].nodes[node] - before[-1].nodes[node]) > 0.1   # it moves
    for o in after:
        assert np.all(np.isfinite(o.nodes)) and np.all(np.isfinite(o.force))


def test_failure_by_tension_threshold():
    """The main line of the OC3 delta fails at its anchor when its anchor tension exceeds a
    threshold between the static value and the peak under a surge; not before."""
    cfg0 = _oc3()
    _, _, out0, _ = _statics("oc3_hywind_delta")
    limit = 1.02 * out0.anchor_tension[3]
    cfg = _with_failure(cfg0, point="point5", lines=("line4",), tension=limit)
    system = MooringSystem(cfg)
    motion = moordyn_ref.surge(cfg, -8.0, 30.0, 5.0)     # towards -x: line 4 at 60 deg loads
    times = np.arange(0.0, 20.0 + 1e-9, 0.1)
    outs = _run(system, cfg, times, motion)
    k = next(i for i, o in enumerate(outs) if o.events)
    assert max(o.anchor_tension[3] for o in outs[:k]) <= limit
    assert "tension" in outs[k].events[0] and "above" in outs[k].events[0]
    assert all(o.anchor_tension[3] == 0.0 for o in outs[k:])
    assert all(np.all(np.isfinite(o.nodes)) for o in outs[k:])


def test_anchor_uplift_flag():
    """OC4-like chain: no uplift at rest (line on the seabed at the anchor); pulled far enough
    that the line lifts off at the anchor, the angle is positive and the flag set."""
    data = {"name": "uplift", "environment": {"depth": 200.0},
            "seabed": {"stiffness_per_area": 3e6, "damping_per_area": 3e5},
            "line_types": {"chain": {"mass_per_length": 113.35, "EA": 7.536e8,
                                     "diameter": 0.0766}},
            "lines": [{"name": "l", "type": "chain", "length": 835.5, "segments": 40,
                       "anchor": [-837.6, 0, -200], "fairlead": [-40.868, 0, -14]}]}
    system = MooringSystem(config.from_dict(data))
    rest = system.step(0.0, Pose())
    assert not rest.anchor_uplift[0] and abs(math.degrees(rest.anchor_uplift_angle[0])) < 0.5
    system2 = MooringSystem(config.from_dict(data))
    far = system2.step(0.0, Pose.from_euler(60.0, 0, 0))
    assert far.anchor_uplift[0] and far.anchor_uplift_angle[0] > math.radians(1.0)
    assert far.anchor_vertical_force[0] == pytest.approx(
        far.anchor_line_tension[0] * math.sin(far.anchor_uplift_angle[0]), rel=1e-9)


def test_unconverged_statics_name_the_point():
    """A chain between two free points with no seabed has no static equilibrium: the error
    names where the residual is and its size, never a silent state."""
    data = {"name": "adrift", "environment": {"depth": 100.0}, "seabed": "none",
            "line_types": {"chain": {"mass_per_length": 100.0, "EA": 1e9, "diameter": 0.1}},
            "points": [{"name": "p", "type": "free", "position": [0, 0, -50]},
                       {"name": "q", "type": "free", "position": [50, 0, -50]},
                       {"name": "a", "type": "fixed", "position": [0, 50, -100]},
                       {"name": "b", "type": "fixed", "position": [50, 50, -100]}],
            "lines": [{"name": "adrift", "type": "chain", "length": 60.0, "segments": 10,
                       "end_a": "p", "end_b": "q"},
                      {"name": "held", "type": "chain", "length": 60.0, "segments": 10,
                       "end_a": "a", "end_b": "b"}]}
    system = MooringSystem(config.from_dict(data))
    with pytest.raises(StaticsError) as exc:
        system.step(0.0, Pose())
    msg = str(exc.value)
    assert "did not converge" in msg and "largest residual" in msg
    assert "free point 'p'" in msg or "free point 'q'" in msg or "line 'adrift'" in msg


@pytest.mark.parametrize("name", CASES)
def test_shipped_network_configs_are_their_moordyn_files(name):
    """config/<name>.yaml is `mooring_ros convert config/moordyn/<name>.dat` (same system) but
    for the seabed spring: the MoorDyn file gets MoorDyn's (from the bed surface), the YAML
    config keeps the thesis' preloaded one, the YAML default."""
    from dataclasses import replace
    a = config.load(FILES / f"{name}.dat")
    b = config.load(FILES.parent / f"{name}.yaml")
    assert (a.seabed.contact, b.seabed.contact) == ("surface", "preloaded")
    assert (a.lines, a.points, a.bodies, replace(a.seabed, contact="preloaded"), a.environment,
            a.solver) == (b.lines, b.points, b.bodies, b.seabed, b.environment, b.solver)
    assert a.is_network


def test_simulate_channels_and_driver_motion_file(tmp_path, capsys):
    """``--channels`` writes the file's OUTPUTS under MoorDyn's names, equal to the outputs;
    ``--motion`` reads a MoorDyn driver motion file (whitespace, # comments, six DOFs) to the
    same result as the CSV form of the same motion; a channel not supported is warned about and
    skipped, one naming a line the model does not have exits 2 naming it."""
    from mooring_ros import cli
    from mooring_ros.io.results import read_csv
    t = np.arange(0.0, 1.0001, 0.05)
    q = np.zeros((len(t), 6))
    q[:, 0] = 2.0 * np.sin(2 * np.pi * t / 10.0)
    drv = tmp_path / "PtfmMotions.dat"
    drv.write_text("# Time(s) PtfmSurge(m) PtfmSway(m) PtfmHeave(m) PtfmRoll(rad) "
                   "PtfmPitch(rad) PtfmYaw(rad)\n"
                   + "".join(" ".join(f"{v:.10g}" for v in [ti, *qi]) + "\n"
                             for ti, qi in zip(t, q)))
    csvm = tmp_path / "m.csv"
    csvm.write_text("time,x,y,z,roll,pitch,yaw\n" + "".join(
        ",".join(f"{v:.10g}" for v in [ti, *qi]) + "\n" for ti, qi in zip(t, q)))
    dat = str(FILES / "lazy_wave_buoy.dat")
    a, b, ch = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "ch.csv"
    assert cli.main(["simulate", dat, "--duration", "1", "--motion", str(drv), "--output",
                     str(a), "--channels", str(ch), "--quiet"]) == 0
    assert cli.main(["simulate", dat, "--duration", "1", "--motion", str(csvm), "--output",
                     str(b), "--quiet"]) == 0
    ha, da = read_csv(a)
    hb, db = read_csv(b)
    assert ha == hb and np.array_equal(da, db)
    hc, dc = read_csv(ch)
    assert hc == ["Time", "FAIRTEN2", "ANCHTEN1", "POINT2PZ"]
    from mooring_ros.io.motion import TimeSeriesMotion
    cfg = config.load(dat)
    system = MooringSystem(cfg)
    out = system.step(0.0, *TimeSeriesMotion.from_file(drv)(0.0))
    net = system.net_forces()            # MoorDyn's channels: |Fnet| of the end nodes
    top = system.topology
    assert dc[0, 1] == pytest.approx(np.linalg.norm(net[top.last[1]]), rel=1e-9)
    assert dc[0, 2] == pytest.approx(np.linalg.norm(net[top.first[0]]), rel=1e-9)
    assert dc[0, 1] > out.fairlead_line_tension[1]
    assert dc[0, 3] == pytest.approx(out.point_positions[0, 2], abs=1e-7)
    bad = tmp_path / "bad.dat"
    bad.write_text(Path(dat).read_text().replace("Point2pz", "Rod1PX"))
    assert cli.main(["simulate", str(bad), "--duration", "0.1", "--output", str(a),
                     "--channels", str(ch), "--quiet"]) == 0          # warned and skipped
    assert read_csv(ch)[0] == ["Time", "FAIRTEN2", "ANCHTEN1"]
    assert cli.main(["simulate", str(bad), "--duration", "0.1", "--output", str(a),
                     "--channels", str(ch), "--channel-names", "+LINE9N1T", "--quiet"]) == 2
    assert "LINE9N1T: there is no line 9 (1..2)" in capsys.readouterr().err


def test_buoyant_line_floats_up():
    """A rope lighter than water between an anchor and a point 10 m down (lines lighter than
    water are allowed): its static shape rises above the chord, and its end-segment tensions
    differ by the net buoyancy per length times the height between them, as on a catenary."""
    data = {"name": "float", "environment": {"depth": 50.0, "rho_w": 1025.0},
            "line_types": {"rope": {"mass_per_length": 5.0, "EA": 1e7, "diameter": 0.2}},
            "points": [{"name": "a", "type": "fixed", "position": [0, 0, -50]},
                       {"name": "b", "type": "fixed", "position": [80, 0, -10]}],
            "lines": [{"name": "rope", "type": "rope", "length": 95.0, "segments": 40,
                       "end_a": "a", "end_b": "b"}]}
    cfg = config.from_dict(data)
    out = MooringSystem(cfg).step(0.0, Pose())
    z = out.nodes[:, 2]
    chord = np.interp(out.nodes[1:-1, 0], [0, 80], [-50, -10])
    assert np.all(z[1:-1] > chord + 0.1) and z.max() < -1.0
    w = (5.0 - 1025.0 * math.pi * 0.2 ** 2 / 4) * 9.81          # N/m, < 0: buoyant
    dz = 0.5 * (z[39] + z[40]) - 0.5 * (z[0] + z[1])              # between the end segments
    T = out.segment_tension
    assert T[39] - T[0] == pytest.approx(w * dz, rel=0.01)


def test_network_node_outputs():
    """The node's data path carries a network: a wrench per body (named by body) when there are
    several (each body on its own input), and a line failure count on /diagnostics."""
    pytest.importorskip("rclpy")
    from mooring_ros.ros import conversions as cv
    from mooring_ros.ros.pipeline import Pipeline
    from nav_msgs.msg import Odometry
    emitted, warnings = [], []
    pipe = Pipeline({"config": str(FILES.parent / "shared_line.yaml")}, warnings.append,
                    lambda topic, msg: emitted.append((topic, msg)))
    for k in range(3):
        for body, child, x in ((None, "platform", 0.0), ("body2", "body2", 1000.0)):
            msg = Odometry()
            msg.header.stamp = cv.sec_to_stamp(0.1 * k)
            msg.header.frame_id, msg.child_frame_id = "world", child
            msg.pose.pose.position.x = x
            msg.pose.pose.orientation.w = 1.0
            pipe.on_odom(msg, body=body)
    topics = {t for t, _ in emitted}
    assert {"mooring/wrench/body1", "mooring/wrench/body2", "mooring/wrench"} <= topics
    w2 = [m for t, m in emitted if t == "mooring/wrench/body2"][-1]
    out = pipe.last_out
    R = pipe.system.body_state("body2")[0].rotation()
    f2 = R.T @ out.body_force[1]
    assert w2.header.frame_id == "body2"
    assert (w2.wrench.force.x, w2.wrench.force.z) == pytest.approx((f2[0], f2[2]), rel=1e-9)
    diag = pipe.diagnostics(cv.sec_to_stamp(0.3))
    values = {v.key: v.value for v in diag.status[0].values}
    assert values["line_failures"] == "0"
