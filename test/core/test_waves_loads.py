"""Wave and current loads on the lines: a sheared current against the analytic taut string,
the windowed kinematics against evaluation at every step, and fairlead tension in regular and
irregular waves against MoorDyn v2 (PyPI ``moordyn``, WaveKin 1) fed the same kinematics."""
import math

import numpy as np
import pytest

from mooring_ros.core import config
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.system import MooringSystem
from support.moordyn_runner import run_moordyn
from mooring_ros.io.motion import HarmonicMotion
from support import load

RHO, CDN, D, H, U0 = 1025.0, 1.2, 0.2, 100.0, 1.0
HT = H - D     # the tether's span: its top node one diameter below the surface, fully wet


def tether(current, segments=40):
    """A light vertical tether from the seabed to one diameter below the surface (a node at
    the surface is half wet: its buoyancy and drag fade over its size), pretensioned by 0.5 %
    strain (T = 5e5 N, weight 670 N)."""
    return config.from_dict({
        "name": "tether", "environment": {"depth": H, "rho_w": RHO, "current": current},
        "line_types": {"t": {"mass_per_length": 10.0, "EA": 1e8, "diameter": D, "density": 1100.0,
                             "Cdn": CDN, "Cdt": 0.0, "Cmn": 1.0, "damping_ratio": 0.05}},
        "lines": [{"name": "t", "type": "t", "length": HT / 1.005, "segments": segments,
                   "anchor": [0, 0, -H], "fairlead": [0, 0, HT - H]}]})


def steady(cfg, duration=40.0):
    system = MooringSystem(cfg)
    out = None
    for t in np.arange(0.0, duration + 1e-9, 0.5):
        out = system.step(t, Pose())
    return out


@pytest.mark.slow          # (14 s)
def test_sheared_current_against_taut_string():
    """Linear shear u = U0 (z + h) / h (h the depth) on a taut string of span b from the
    seabed: T x'' = -f, f = c u^2 with c = rho Cdn D / 2, pinned at both ends. The platform's
    horizontal reaction is (1/b) int f s ds = c U0^2 b^3 / (4 h^2), the anchor's
    c U0^2 b^3 / (12 h^2), the deflection x(s) = c U0^2 (b^3 s - s^4) / (12 T h^2)
    (s = z + h). A uniform current of U0 would give c U0^2 b / 2 at the top."""
    c = 0.5 * RHO * CDN * D
    out = steady(tether({"profile": [[-H, 0.0, 0.0, 0.0], [0.0, U0, 0.0, 0.0]]}))
    T = out.fairlead_tension[0]
    assert out.fairlead_force[0, 0] == pytest.approx(c * U0 ** 2 * HT ** 3 / (4 * H ** 2),
                                                     rel=0.01)
    assert out.anchor_force[0, 0] == pytest.approx(c * U0 ** 2 * HT ** 3 / (12 * H ** 2),
                                                   rel=0.02)
    s = out.nodes[:, 2] + H
    x = c * U0 ** 2 * (HT ** 3 * s - s ** 4) / (12 * T * H ** 2)
    assert np.max(np.abs(out.nodes[:, 0] - x)) < 0.01 * np.max(x)
    uniform = steady(tether([U0, 0.0, 0.0]))
    assert uniform.fairlead_force[0, 0] == pytest.approx(c * U0 ** 2 * HT / 2, rel=0.01)
    power = steady(tether({"surface": [U0, 0.0, 0.0], "exponent": 1.0}))   # p = 1: linear
    assert power.fairlead_force[0, 0] == pytest.approx(out.fairlead_force[0, 0], rel=2e-3)


def wave_cfg(waves, segments=20, **solver):
    """OC4 lines in the sea ``waves`` (the keys of environment.waves; {}: still water)."""
    from dataclasses import replace
    cfg = load("oc4_semisubmersible").with_segments(segments)
    w = dict(waves) or {"type": "none"}
    if "frequency_range" in w:
        w["frequency_range"] = tuple(w["frequency_range"])
    cfg = replace(cfg, environment=replace(cfg.environment, waves=config.Waves(**w)))
    return cfg.with_solver(**solver) if solver else cfg


def run_ours(cfg, times):
    system = MooringSystem(cfg)
    motion = HarmonicMotion([])
    return np.array([system.step(t, *motion(t)).fairlead_tension for t in times]), system


REGULAR = {"type": "regular", "height": 10.0, "period": 10.0, "direction": 0.0, "ramp": 20.0}
IRREGULAR = {"type": "jonswap", "hs": 8.0, "tp": 12.0, "seed": 1, "components": 200,
             "ramp": 20.0}


@pytest.mark.slow          # (11 s)
def test_windowed_kinematics_match_evaluation_at_every_step():
    """The default kinematics_dt (0.2 s, Hermite in between) against the sea evaluated at the
    nodes at every solver step (kinematics_dt = dt): fairlead tension within 0.5 % of its
    wave-induced range, and the fluid velocity at the nodes within 0.5 % of its amplitude."""
    times = np.arange(0.0, 40.0 + 1e-9, 0.05)
    fast, sys_fast = run_ours(wave_cfg(IRREGULAR), times)
    exact, sys_exact = run_ours(wave_cfg(dict(IRREGULAR, kinematics_dt=sys_fast.dt)), times)
    m = times > 20.0
    wave_range = np.ptp(exact[m], axis=0)
    assert np.all(wave_range > 1e-4 * np.mean(exact[m], axis=0))     # the waves act (> 100 N)
    err = np.max(np.abs(fast[m] - exact[m]) / wave_range)
    print(f"windowed vs every-step kinematics: {100 * err:.3f} % of the wave-induced range")
    assert err < 0.005
    # the interpolated fluid velocity at the nodes against the sea evaluated there, mid-window
    sys_fast.step(40.1, Pose())
    L = sys_fast.lines
    u_ref = sys_fast.sea.kinematics(sys_fast.r, sys_fast.time - sys_fast.sea_t0).u
    err_u = np.max(np.abs(L.fluid_U - u_ref)) / np.max(np.abs(u_ref))
    print(f"fluid velocity at the nodes: {100 * err_u:.3f} % of its largest value")
    assert err_u < 0.005


def run_ours_both(cfg, times):
    """Our end-B tensions: the load on the fairlead (``fairlead_tension``, the end node's own
    weight, drag and fluid inertia included) and the last segment's axial tension
    (``fairlead_line_tension``, MoorDyn's API ``GetLineFairTen``)."""
    system = MooringSystem(cfg)
    motion = HarmonicMotion([])
    outs = [system.step(t, *motion(t)) for t in times]
    return (np.array([o.fairlead_tension for o in outs]),
            np.array([o.fairlead_line_tension for o in outs]), system)


@pytest.mark.slow
@pytest.mark.parametrize("waves", [REGULAR, IRREGULAR], ids=["regular", "jonswap"])
def test_fairlead_tension_in_waves_agrees_with_moordyn(waves):
    """OC4 (3 x 80 elements), platform held at rest, the sea ramped in over 20 s; MoorDyn is
    given the same sea at its own nodes every 0.02 s (WaveKin 1, held over the step), its
    initial-condition solve converged (threshIC 1e-7, TmaxIC 300 s: its still-water tension then
    varies by 1 N std, where TmaxIC 60 s with the default threshold leaves a 0.2 Hz line
    oscillation of 200 N std, at the waves' second harmonic, on a wave-induced std of 600-900
    N). The same quantities on both sides: MoorDyn's GetLineFairTen is the last segment's tension
    (our ``fairlead_line_tension``), and the force of a line on its coupled point is our end
    load (``fairlead_tension``): they differ by the end node's half-segment weight, drag and
    fluid inertia, about 1 % of the wave-induced std. Over 40-80 s (after the ramp): peak and
    standard deviation of each within 2 % on all three lines, each code at a converged step
    (ours against half of it; MoorDyn's in the next test)."""
    cfg = wave_cfg(waves, segments=80)
    times = np.arange(0.0, 80.0 + 1e-9, 0.02)
    m = times > 40.0
    end, seg, system = run_ours_both(cfg, times)
    end2, seg2, _ = run_ours_both(cfg.with_solver(dt=0.5 * system.dt), times)
    md, md_force, _ = run_moordyn(cfg, HarmonicMotion([]), times, dt=1e-3, sea=system.sea,
                                  tmax_ic=300, thresh_ic=1e-7, per_line=True)
    md_end = np.linalg.norm(md_force, axis=2)
    for ours, ours2, ref, what in ((seg, seg2, md, "GetLineFairTen"), (end, end2, md_end, "end load")):
        std, std_ref = np.std(ours[m], axis=0), np.std(ref[m], axis=0)
        print(f"{what}: std mooring_ros {std}, MoorDyn {std_ref}, "
              f"difference {100 * (std / std_ref - 1)} %; peak difference "
              f"{100 * (ours[m].max(axis=0) / ref[m].max(axis=0) - 1)} %")
        assert np.std(ours2[m], axis=0) == pytest.approx(std, rel=0.002)      # converged
        assert np.all(std > 1e-4 * np.mean(ours[m], axis=0))                  # waves act
        assert std == pytest.approx(std_ref, rel=0.02)
        assert ours[m].max(axis=0) == pytest.approx(ref[m].max(axis=0), rel=0.02)


@pytest.mark.slow
def test_moordyn_step_converged_in_waves():
    """MoorDyn in waves at dtM = 1 ms (the step of the test above) against 0.5 ms: the two
    tension histories differ by less than 1 % of the tension's variation."""
    cfg = wave_cfg(REGULAR, segments=80)
    times = np.arange(0.0, 60.0 + 1e-9, 0.02)
    sea = MooringSystem(cfg).sea
    a, _, _ = run_moordyn(cfg, HarmonicMotion([]), times, dt=1e-3, sea=sea, tmax_ic=300,
                          thresh_ic=1e-7)
    b, _, _ = run_moordyn(cfg, HarmonicMotion([]), times, dt=5e-4, sea=sea, tmax_ic=300,
                          thresh_ic=1e-7)
    m = times > 40.0
    assert np.all(np.std(a[m] - b[m], axis=0) < 0.01 * np.std(b[m], axis=0))


def test_fluid_loads_at_nodes_and_free_points_against_morison():
    """The kernel's fluid loads, the network arrays included: at rest in a given fluid state
    (velocity U, acceleration A, surface elevation eta), an interior node of a line gets
    Morison's drag 1/2 rho Cd D l |u| u on the normal and tangential parts of U, plus
    rho V A + Cmn rho V A_normal (V = pi D^2 / 4 l); a free point 1/2 rho CdA |U| U +
    rho V (1 + Ca) A; a node or point above the surface gets none of them (nor buoyancy)."""
    from mooring_ros.core.line import LineSet
    cfg = load("lazy_wave_buoy")
    L = LineSet(cfg)
    env = cfg.environment
    r = np.zeros((L.n_nodes, 3))
    for j, ln in enumerate(cfg.lines):        # straight lines along x, deep under water
        n = ln.segments + 1
        r[L.first[j]:L.last[j] + 1, 0] = 1000.0 * j + np.linspace(0.0, ln.length, n)
        r[L.first[j]:L.last[j] + 1, 2] = -50.0
    zero = np.zeros_like(r)
    F0 = L.forces(r, zero, friction=False)[0].copy()
    Fg0 = L.Fg.copy()
    U, A = np.array([0.7, -0.4, 0.3]), np.array([0.2, 0.5, -0.6])
    L.fluid_U[:] = U
    L.fluid_A[:] = A
    F1 = L.forces(r, zero, friction=False)[0].copy()
    Fg1 = L.Fg.copy()
    j, k = 0, 3
    ln = cfg.lines[j]
    node = int(L.first[j]) + k
    lt, seg = ln.type, ln.length / ln.segments
    t = np.array([1.0, 0.0, 0.0])
    ut = U @ t * t
    un = U - ut
    V = math.pi * lt.diameter ** 2 / 4 * seg
    drag = 0.5 * env.rho_w * seg * lt.diameter * (
        lt.Cdn * np.linalg.norm(un) * un + lt.Cdt * np.linalg.norm(ut) * ut)
    inertia = env.rho_w * V * (A + lt.Cmn * (A - A @ t * t))
    np.testing.assert_allclose(F1[node] - F0[node], drag + inertia, rtol=1e-10)
    p = cfg.point("point2")
    g = L.free_points.index("point2")
    expected = 0.5 * env.rho_w * p.CdA * np.linalg.norm(U) * U + env.rho_w * p.volume * (
        1.0 + p.Ca) * A
    np.testing.assert_allclose(Fg1[g] - Fg0[g], expected, rtol=1e-10)
    # the surface 60 m below the lines and the point: all dry, in air
    L.fluid_eta[:] = -110.0
    F2 = L.forces(r, zero, friction=False)[0].copy()
    np.testing.assert_allclose(F2[node], F0[node] - [0, 0, L.buoy[node]], rtol=1e-12,
                               atol=1e-9)
    assert L.Fg[g, 2] == pytest.approx(-p.mass * env.g)
    assert np.all(L.Fg[g, :2] == 0.0)


def test_kinematics_windows_reused_by_a_rerun():
    """A re-run of an interval from a restored state (the accuracy control's) gets the windows
    the first run opened, whatever its node positions; after forget() they are sampled anew."""
    from mooring_ros.core.waves import NodeKinematics, Sea, regular
    sea = Sea(regular(4.0, 8.0), 50.0)
    r = np.array([[0.0, 0.0, -5.0], [30.0, 0.0, -20.0]])
    kin = NodeKinematics(sea, 2, 0.2, 0.0)
    kin.start(0.0, r)
    s0 = kin.state()
    kin.advance(r, np.zeros_like(r))
    first = kin.coef.copy()
    kin.restore(s0)
    kin.advance(r + 3.0, np.ones_like(r))          # another run, other positions
    np.testing.assert_array_equal(kin.coef, first)
    kin.restore(s0)
    kin.forget()
    kin.advance(r + 3.0, np.ones_like(r))
    assert np.max(np.abs(kin.coef - first)) > 1e-3


def test_nodal_fluid_loads_equal_moordyns_at_its_own_state(tmp_path):
    """The kernel against MoorDyn at the same state: OC4 (3 x 20 elements) run by MoorDyn for
    30 s in the regular sea (WaveKin 1, the kinematics set at its nodes every 0.02 s), then its
    node positions, velocities and the fluid kinematics of its last step given to our kernel.
    At every suspended node the net force (tension, damping, weight, drag, Froude-Krylov and
    added-mass fluid inertia) equals MoorDyn's within 0.3 % of the node's fluid load (drag plus
    fluid inertia, as MoorDyn reports them, plus 10 N): the difference is the thesis' (1 + eps) on the
    drag and added mass (stretched length, eqs. 4.9-4.11; MoorDyn uses the unstretched one),
    the strain being 0.14 % at the fairlead."""
    import os
    import moordyn
    from support.moordyn_runner import quiet_stdout
    from mooring_ros.io.moordyn_export import moordyn_input
    cfg = wave_cfg(REGULAR, segments=20)
    system = MooringSystem(cfg)
    sea, L = system.sea, system.lines
    fl = np.array([ln.fairlead for ln in cfg.lines], dtype=float)
    path = os.path.join(tmp_path, "oc4.txt")
    with open(path, "w") as f:
        f.write(moordyn_input(cfg, fl, 2e-3, "RK4", tmax_ic=300.0, wave_kin=1, thresh_ic=1e-7))
    n = 21
    r, v = np.zeros((L.n_nodes, 3)), np.zeros((L.n_nodes, 3))
    F_md, load_md = np.zeros((L.n_nodes, 3)), np.zeros(L.n_nodes)
    with quiet_stdout():
        s = moordyn.Create(path)
        moordyn.SetVerbosity(s, moordyn.LEVEL_NONE)
        moordyn.Init(s, fl.ravel().tolist(), [0.0] * fl.size)
        moordyn.ExternalWaveKinInit(s)
        times = np.arange(0.0, 30.0 + 1e-9, 0.02)
        for t0, t1 in zip(times[:-1], times[1:]):
            X = np.asarray(moordyn.ExternalWaveKinGetCoordinates(s), dtype=float)
            kin = sea.kinematics(X, 0.5 * (t0 + t1))
            moordyn.ExternalWaveKinSet(s, kin.u.tolist(), kin.a.tolist(), float(t0))
            moordyn.Step(s, fl.ravel().tolist(), [0.0] * fl.size, float(t0), float(t1 - t0))
        for j in range(3):
            line = moordyn.GetLine(s, j + 1)
            for i in range(n):
                k = L.first[j] + i
                r[k] = moordyn.GetLineNodePos(line, i)
                v[k] = moordyn.GetLineNodeVel(line, i)
                F_md[k] = moordyn.GetLineNodeForce(line, i)
                load_md[k] = (np.linalg.norm(moordyn.GetLineNodeDrag(line, i))
                              + np.linalg.norm(moordyn.GetLineNodeFroudeKrilov(line, i)))
        moordyn.Close(s)
    for j in range(3):               # the kinematics of MoorDyn's last step, lines first
        L.fluid_U[L.first[j]:L.last[j] + 1] = kin.u[j * n:(j + 1) * n]
        L.fluid_A[L.first[j]:L.last[j] + 1] = kin.a[j * n:(j + 1) * n]
        L.fluid_eta[L.first[j]:L.last[j] + 1] = kin.eta[j * n:(j + 1) * n]
    F = L.forces(r, v, friction=False)[0]
    inner = np.concatenate([np.arange(L.first[j] + 1, L.last[j]) for j in range(3)])
    hanging = inner[r[inner, 2] > -199.0]           # off the seabed (its preloads differ)
    assert len(hanging) > 30 and np.max(load_md[hanging]) > 500.0      # the waves load them
    # (plus 10 N, 1e-5 of the tension: the net force is a small difference of large tensions)
    err = np.linalg.norm(F[hanging] - F_md[hanging], axis=1) / (load_md[hanging] + 10.0)
    print(f"nodal force vs MoorDyn: largest difference {100 * np.max(err):.3f} % of the "
          "node's fluid load")
    assert np.max(err) < 3e-3
