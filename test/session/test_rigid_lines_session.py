"""The session (the node's and replay's data path) on MoorDyn files with lines and rods or free
bodies (issue 23 item 4): core.rigid_lines_driven behind the session, against the offline
RigidLineSystem of ``simulate`` (the same RK4 scheme and step: to round-off) and against the
input motion itself (a coupled body's line end on the cubic Hermite path through its inputs)."""
import math
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.core import rigid_lines
from mooring_ros.core.choose_system import node_system
from mooring_ros.core.rigid_lines_driven import DrivenRigidLineSystem
from mooring_ros.core.schema import MooringInputError
from mooring_ros.io.message_fields import Stamp
from mooring_ros.session import Session, defaults

CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"
BODY = CASES / "body_three_lines.dat"


def session(config, warn=lambda w: None, **changes):
    """A Session of ``config`` that keeps its publications in ``sent``."""
    s = Session(defaults(config=str(config), **changes), warn)
    s.sent = []
    s.publish = s.sent.append
    return s


def stamp(t):
    ns = int(round(t * 1e9))
    return Stamp(ns // 1_000_000_000, ns % 1_000_000_000)


def send(s, t, x=(0.0, 0.0, 0.0), v=(0.0, 0.0, 0.0)):
    """The first body at position ``x`` (no rotation) moving with ``v`` at time ``t``."""
    s.odometry(stamp(t), "world", "platform", (*x, 0.0, 0.0, 0.0, 1.0), (*v, 0.0, 0.0, 0.0))


@pytest.mark.slow          # (the first compilation of the lines-with-rods scheme: 20-40 s)
def test_the_session_on_a_free_body_steps_as_simulate_does():
    """body_three_lines.dat (a free body on three chains) tick by tick through the session
    (inputs every 10 ms from t = 100 s, a still platform) equals RigidLineSystem.advance over
    the same 0.3 s (simulate's path) to round-off: the line nodes, the body's pose and
    twist, the fairlead tensions; every tick published with the body's odometry and the rods'
    nodes."""
    warnings = []
    s = session(BODY, warnings.append)
    assert isinstance(s.system, DrivenRigidLineSystem)
    t0, n = 100.0, 30
    for k in range(n + 1):
        send(s, t0 + 0.01 * k)
    assert s.ticks == n + 1 and not s.errors, warnings
    ref = rigid_lines.load(BODY)
    out = ref.advance(0.01 * n)
    np.testing.assert_allclose(s.system.r, ref.r, rtol=0, atol=1e-9)
    np.testing.assert_allclose(s.last_out.fairlead_tension, out.fairlead_tension, rtol=1e-9)
    pub = s.sent[-1]
    (name, pose, twist), = pub.rigid.bodies
    p_ref, tw_ref = ref.free_body_state("Body1")
    assert name == "Body1"
    np.testing.assert_allclose(pose.position, p_ref.position, rtol=0, atol=1e-9)
    np.testing.assert_allclose(pose.orientation, p_ref.orientation, rtol=0, atol=1e-12)
    np.testing.assert_allclose(twist.linear, tw_ref.linear, rtol=0, atol=1e-8)
    # the body moves (it was released 3 m off and pitched): not held at its start
    assert abs(pose.position[0] - 3.0) > 1e-3
    assert [r for r, _ in pub.rigid.rods] == list(ref.rods())
    for (_, nodes), r in zip(pub.rigid.rods, ref.rods()):
        np.testing.assert_allclose(nodes, ref.rod_nodes(r), rtol=0, atol=1e-9)
    assert s.system.time == pytest.approx(t0 + 0.01 * n, abs=1e-12)
    assert s.system.steps == 10 * n


def coupled_file(tmp_path):
    """buoy_rod_line.dat with the chain's end B on a point of a coupled body (at 66, 0, -10)
    instead of the fixed rod's end."""
    text = (CASES / "buoy_rod_line.dat").read_text()
    text = text.replace("---------------------- RODS", (
        "---------------------- BODIES ---------------------------------------\n"
        "ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG I Volume CdA Ca\n"
        "(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)\n"
        "1 Coupled 66.0 0.0 -10.0 0 0 0 0 0 0 0 0 0\n"
        "---------------------- RODS"))
    text = text.replace("2    Fixed      100.0    0.0      -100.0  0       0       0     0\n",
                        "2    Fixed      100.0    0.0      -100.0  0       0       0     0\n"
                        "3    Body1      0.0      0.0      0.0     0       0       0     0\n")
    text = text.replace("R2B      100.0", "3        100.0")
    path = tmp_path / "buoy_coupled.dat"
    path.write_text(text)
    return path


@pytest.mark.slow          # (the first compilation of the lines-with-rods scheme: 20-40 s)
def test_the_coupled_bodys_line_end_follows_the_platform_input(tmp_path):
    """A coupled body in surge (0.5 m amplitude, 2 s period) carrying the chain's end B, with a
    free buoy rod on the other line: at every tick the end node is at the input position and
    moves with the input velocity (the end of the Hermite path), the rod is stepped with the
    lines."""
    s = session(coupled_file(tmp_path), platform_frame="body1")
    assert isinstance(s.system, DrivenRigidLineSystem)
    w, a = math.pi, 0.5
    top = s.system.topology
    end_b = int(top.last[1])
    rows = []
    for k in range(41):
        t = 0.025 * k
        x = (66.0 + a * math.sin(w * t), 0.0, -10.0)
        v = (a * w * math.cos(w * t), 0.0, 0.0)
        s.odometry(stamp(t), "world", "body1", (*x, 0.0, 0.0, 0.0, 1.0), (*v, 0.0, 0.0, 0.0))
        assert s.system.time == pytest.approx(t, abs=1e-12)
        np.testing.assert_allclose(s.system.r[end_b], x, rtol=0, atol=1e-9)
        np.testing.assert_allclose(s.system.v[end_b], v, rtol=0, atol=1e-9)
        rows.append(s.system.rod_nodes("Rod1")[0].copy())
    assert s.ticks == 41
    assert np.ptp(s.system.r[top.line_nodes(1)][:, 0]) > 0.0
    assert np.ptp(np.array(rows)[:, 2]) > 1e-4          # the free buoy moves


@pytest.mark.slow          # (it builds the systems it refuses: the scheme's first compilation)
def test_what_the_node_cannot_run_on_such_files_is_refused_naming_the_option():
    refused = ((dict(mode="quasi-static"), "mode"), (dict(integrator="rkn"), "integrator"),
               (dict(dt=0.0), "dt"))
    for kw, field in refused:
        with pytest.raises(MooringInputError, match=f"^{field}: "):
            node_system(BODY, **kw)


@pytest.mark.slow          # (the first compilation of the lines-with-rods scheme: 20-40 s)
def test_a_coupled_body_carrying_a_rod_follows_its_input_and_answers_its_load():
    """body_rod_lines.dat through the session (its coupled body1 in surge, 3 m at 12 s, inputs
    every 25 ms): at every tick the column on the body and the chains' ends on it are where
    the input pose puts them (end B 5 m above the reference point, the ends at (+-6, 0, -10) in
    the body frame) and move with it; the wrench answered is the body's load on its driver
    (its rod's and lines' loads less their inertial reaction, MoorDyn's coupled body Fnet:
    RigidSystem.body_force; its MoorDyn-C check is test_rigid_coupled_moordyn.py)."""
    s = session(CASES / "body_rod_lines.dat", platform_frame="body1")
    assert isinstance(s.system, DrivenRigidLineSystem)
    top = s.system.topology
    ends = [int(top.last[0]), int(top.last[1])]
    for x, v in _surge_body1(s):
        nodes = s.system.rod_nodes("Rod1")
        np.testing.assert_allclose(nodes[-1], x + [0.0, 0.0, 5.0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(s.system.r[ends], x + [[6.0, 0.0, -10.0],
                                                          [-6.0, 0.0, -10.0]], atol=1e-9)
        np.testing.assert_allclose(s.system.v[ends], [v, v], rtol=0, atol=1e-9)
        F6 = s.system.rs.body_force(0)
        np.testing.assert_allclose(s.sent[-1].out.force, F6[:3], rtol=1e-12)
        np.testing.assert_allclose(s.sent[-1].out.moment, F6[3:], rtol=1e-12)
    assert s.ticks == 41 and not s.errors
    assert abs(s.sent[-1].out.force[0]) > 1e3            # the surge loads it


@pytest.mark.slow          # (the first compilation of the lines-with-rods scheme: 20-40 s)
def test_a_coupled_rod_follows_its_pose_input_and_answers_its_load():
    """rod_coupled_lines.dat through the session: the Coupled column rod1 is an input of its own
    (``rod1/odom``: end A's position and the rotation of its input axis, as a body's; here a
    surge of 2 m and a pitch of 3 degrees at 12 s), the Coupled point point1 another: at every
    tick end A and the axis are the input's, the chain's end on end A is there, and the
    wrench answered for rod1 (after the first body's, the default platform carrying nothing)
    is its load on its driver about end A (RigidSystem.rod_force, MoorDyn-C's ``Step`` return
    of a coupled rod: its check is test_rigid_coupled_moordyn.py)."""
    s = session(CASES / "rod_coupled_lines.dat")
    assert isinstance(s.system, DrivenRigidLineSystem)
    assert s.system.body_names == ["platform", "rod1"]
    w = 2 * math.pi / 12
    end_a = int(s.system.topology.last[0])
    for k in range(41):
        t = 0.025 * k
        x, xd = 2.0 * math.sin(w * t), 2.0 * w * math.cos(w * t)
        th, thd = math.radians(3.0) * math.sin(w * t), math.radians(3.0) * w * math.cos(w * t)
        q = (0.0, math.sin(th / 2), 0.0, math.cos(th / 2))
        # the twist in body axes (the rod's): a pitch rate about y, the surge rotated into them
        v_body = (xd * math.cos(th), 0.0, xd * math.sin(th))
        s.odometry(stamp(t), "world", "rod1", (x, 0.0, -20.0, *q), (*v_body, 0.0, thd, 0.0),
                   body="rod1")
        s.odometry(stamp(t), "world", "point1", (x, -10.0, -5.0, 0.0, 0.0, 0.0, 1.0),
                   (xd, 0.0, 0.0, 0.0, 0.0, 0.0), body="point1")
        send(s, t)
        nodes = s.system.rod_nodes("Rod1")
        axis = (nodes[-1] - nodes[0]) / 25.0
        np.testing.assert_allclose(nodes[0], [x, 0.0, -20.0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(axis, [math.sin(th), 0.0, math.cos(th)], rtol=0, atol=1e-9)
        np.testing.assert_allclose(s.system.r[end_a], [x, 0.0, -20.0], rtol=0, atol=1e-9)
        out = s.sent[-1].out
        F6 = s.system.rs.rod_force(0)
        np.testing.assert_allclose(out.body_force[1], F6[:3], rtol=1e-12)
        np.testing.assert_allclose(out.body_moment[1], F6[3:], rtol=1e-12)
    assert s.ticks == 41 and not s.errors
    assert abs(s.sent[-1].out.body_force[1][0]) > 1e3


@pytest.mark.slow          # (the first compilation of the lines-with-rods scheme: 20-40 s)
def test_a_rod_pinned_to_a_coupled_body_follows_it_through_the_session():
    """body_pinned_rod_lines.dat through the session (its coupled body1 surging, inputs every
    25 ms): the pile's end A is where the input pose puts its pin (5 m below the reference
    point) at every tick, its end B stays 20 m from it and swings toward its chain's anchor
    (+x: the tilt is free), and the wrench answered is the body's load on its driver (RigidSystem.body_force; its
    MoorDyn-C check is test_rigid_pinned_coupled_moordyn.py)."""
    s = session(CASES / "body_pinned_rod_lines.dat", platform_frame="body1")
    assert isinstance(s.system, DrivenRigidLineSystem)
    for x, v in _surge_body1(s):
        nodes = s.system.rod_nodes("Rod1")
        np.testing.assert_allclose(nodes[0], x + [0.0, 0.0, -5.0], rtol=0, atol=1e-9)
        assert np.linalg.norm(nodes[-1] - nodes[0]) == pytest.approx(20.0, rel=1e-9)
        F6 = s.system.rs.body_force(0)
        np.testing.assert_allclose(s.sent[-1].out.force, F6[:3], rtol=1e-12)
    assert s.ticks == 41 and not s.errors
    assert nodes[-1][0] - nodes[0][0] > 0.1              # turned toward the anchor


def _surge_body1(s, ticks=41, dt=0.025, a=3.0, period=12.0):
    """Odometry of body1 surging x = a sin(w t) into session ``s``, a tick each 25 ms; yields
    each tick's position and velocity after it was sent."""
    w = 2 * math.pi / period
    for k in range(ticks):
        t = dt * k
        x = np.array([a * math.sin(w * t), 0.0, 0.0])
        v = np.array([a * w * math.cos(w * t), 0.0, 0.0])
        s.odometry(stamp(t), "world", "body1", (*x, 0.0, 0.0, 0.0, 1.0), (*v, 0.0, 0.0, 0.0))
        yield x, v
