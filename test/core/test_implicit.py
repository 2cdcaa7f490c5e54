"""The implicit scheme (issue 30): generalised-alpha, linearly implicit, its system solved along
the lines by the block-tridiagonal solve. References: a dense solve (numpy), the analytic
amplification matrix of generalised-alpha (Chung and Hulbert 1993) on an undamped oscillator,
an exact solution (the damped oscillator's order), and the explicit central difference at a
converged step on the shipped lines."""
import math

import numpy as np
import pytest

from mooring_ros.core import integrators
from mooring_ros.core.kernel.banded import block_tridiagonal_solve
from mooring_ros.core.kinematics import Pose
from mooring_ros.core.schema import MooringInputError
from mooring_ros.core.system import MooringSystem
from support import load
from support import reference_schemes
from test_compiled_schemes import run

GA = "generalized_alpha"


def test_block_tridiagonal_solve_equals_a_dense_solve():
    rng = np.random.default_rng(3)
    N = 40
    A = np.zeros((N, 3, 3))
    B = np.zeros((N, 3, 3))
    for n in range(N):
        X = rng.normal(size=(3, 3))
        A[n] = X @ X.T + 6.0 * np.eye(3)
        Y = rng.normal(size=(3, 3))
        B[n] = 0.5 * (Y + Y.T)
    B[N - 1] = 0.0
    B[10] = 0.0                                   # two lines: no coupling across
    B[25] = 0.0
    A[25] = np.eye(3)                             # a prescribed node's row
    B[24] = 0.0
    y = rng.normal(size=(N, 3))
    T = np.zeros((3 * N, 3 * N))
    for n in range(N):
        T[3 * n:3 * n + 3, 3 * n:3 * n + 3] = A[n]
        if n < N - 1:
            T[3 * n:3 * n + 3, 3 * n + 3:3 * n + 6] = B[n]
            T[3 * n + 3:3 * n + 6, 3 * n:3 * n + 3] = B[n]
    expected = np.linalg.solve(T, y.ravel()).reshape(N, 3)
    x = np.empty((N, 3))
    block_tridiagonal_solve(A.copy(), B, y.copy(), x, np.empty((N, 3, 3)), np.empty((N, 3, 3)))
    assert np.max(np.abs(x - expected)) < 1e-12 * np.max(np.abs(expected))


def amplification(wh, scheme):
    """The generalised-alpha recurrence on x'' = -w^2 x as a matrix on (x, h v, h^2 a)."""
    am, af, b, g = scheme.alpha_m, scheme.alpha_f, scheme.beta, scheme.gamma
    W = wh * wh
    # unknowns (x1, hv1, h^2 a1): L y1 = R y0
    L = np.array([[1.0, 0.0, -b], [0.0, 1.0, -g], [W * (1 - af), 0.0, 1 - am]])
    R = np.array([[1.0, 1.0, 0.5 - b], [0.0, 1.0, 1.0 - g], [-W * af, 0.0, -am]])
    return np.linalg.solve(L, R)


def test_declared_parameters_are_second_order_with_the_declared_spectral_radius():
    s = integrators.create(GA)
    assert s.gamma == pytest.approx(0.5 - s.alpha_m + s.alpha_f)     # second order
    assert max(abs(np.linalg.eigvals(amplification(1e6, s)))) == pytest.approx(s.RHO_INF,
                                                                               rel=1e-3)
    for wh in (0.1, 1.0, 10.0, 1e3):                                  # unconditionally stable
        assert max(abs(np.linalg.eigvals(amplification(wh, s)))) <= 1.0 + 1e-12


def test_order_of_accuracy_on_the_damped_oscillator():
    from test_integrators import damped_error
    e1, e2 = damped_error(GA, 400), damped_error(GA, 800)
    assert math.log2(e1 / e2) == pytest.approx(2.0, abs=0.2)


@pytest.mark.parametrize("wh", [0.1, 0.5, 1.0, 3.0])
def test_dissipation_per_cycle_on_an_undamped_oscillator(wh):
    """The energy an undamped oscillator loses per cycle at omega h: the scheme (the Python
    reference, solved to round-off) against the analytic amplification matrix's principal
    eigenvalue; at the resolved steps (omega h <= 0.5) under 0.1 % of the amplitude per cycle,
    central difference's (an explicit reference: none) next to it."""
    s = integrators.create(GA)
    lam = np.linalg.eigvals(amplification(wh, s))
    pair = lam[np.imag(lam) > 0.0]                               # the oscillating pair
    principal = pair[np.argmax(np.abs(pair))]
    steps_per_cycle = 2 * math.pi / abs(np.angle(principal))
    per_cycle = abs(principal) ** steps_per_cycle                  # amplitude kept per cycle
    it = reference_schemes.create(GA)
    r, v = np.array([[1.0]]), np.array([[0.0]])
    cycles = 20
    n = int(round(cycles * steps_per_cycle))
    energy = []
    for _ in range(n):
        r, v = it.step(0.0, wh, r, v, lambda t, r, v: -r)
        energy.append(r[0, 0] ** 2 + (v[0, 0] / 1.0) ** 2)
    # the energy's mean over the last cycle against the first's: per_cycle^(2 (cycles - 1))
    m = int(round(steps_per_cycle))
    measured = (np.mean(energy[-m:]) / np.mean(energy[:m])) ** (0.5 / (cycles - 1))
    assert measured == pytest.approx(per_cycle, abs=2e-3)
    if wh <= 0.5:
        assert 1.0 - per_cycle < 1e-3
    cd = reference_schemes.create("central_difference")
    if wh < 2.0:
        r, v = np.array([[1.0]]), np.array([[0.0]])
        peak = 0.0
        for k in range(n):
            r, v = cd.step(0.0, wh, r, v, lambda t, r, v: -r)
            if k > n - 2 * m:
                peak = max(peak, abs(r[0, 0]))
        assert peak == pytest.approx(1.0, abs=0.05 * wh)              # no dissipation


@pytest.mark.parametrize("name,amplitude,period,ticks,dt_out,fraction,tol", [
    pytest.param("oc4_semisubmersible", 2.0, 10.0, 40, 0.05, 0.25, 2e-3,
                 marks=pytest.mark.slow),                # (8 s; ECN's below is the fast one)
    ("ecn_conf1", 0.1, 1.58, 80, 0.01, 0.25, 3e-3),           # seabed friction
])
def test_implicit_equals_the_explicit_scheme_at_converged_steps(name, amplitude, period, ticks,
                                                                dt_out, fraction, tol):
    """The compiled implicit scheme at a quarter of the explicit stable step against central
    difference at a sixteenth (converged): every fairlead and anchor tension and the body's
    force and moment within ``tol`` of its largest value, over a start from rest."""
    cfg = load(name)
    limit = MooringSystem(cfg.with_solver(integrator="central_difference")).dt_limit
    ref, _ = run(cfg.with_solver(integrator="central_difference", dt=limit / 16, tolerance=0.0),
                 True, amplitude, period, ticks, dt_out)
    got, system = run(cfg.with_solver(integrator=GA, dt=fraction * limit, tolerance=0.0),
                      True, amplitude, period, ticks, dt_out)
    assert system.steps >= ticks
    scale = np.maximum(np.abs(ref).max(axis=0), 1e-3 * np.abs(ref).max())
    err = np.max(np.abs(got - ref) / scale)
    print(f"{name}: largest difference {err:.2e} of the largest value")
    assert err < tol


def _general_path(system):
    """``system`` stepping on the general path (``Stepper.tick``: the compiled substeps, the
    step control in Python), never in the one-call tick."""
    system.stepper.one_call_ready = lambda: False


@pytest.mark.parametrize("name,dt,tolerance,amplitude,period,ticks,dt_out", [
    ("oc4_semisubmersible", 0.0, 1e-3, 2.0, 10.0, 150, 0.01),  # the step control's checks
    ("ecn_conf1", 2e-4, 0.0, 0.1, 1.58, 100, 0.002),           # a fixed step, seabed friction
    ("ecn_conf2", 0.0, 1e-3, 0.125, 1.58, 40, 0.01),           # a snap: the step refined
])
def test_one_call_tick_equals_the_general_path_bit_for_bit(name, dt, tolerance, amplitude,
                                                           period, ticks, dt_out):
    """Issue 30 item 1: the implicit scheme's tick in one compiled call a window (the body's
    points, the Hermite path, the steps, the end loads: kernel.implicit_tick) against the same
    scheme on the general path, driven piece by piece in Python (the same steps, the same
    accuracy checks), to the last bit."""
    cfg = load(name).with_solver(integrator=GA, dt=dt, tolerance=tolerance)
    fast, sf = run(cfg, True, amplitude, period, ticks, dt_out)
    ref, sr = run(cfg, True, amplitude, period, ticks, dt_out, prepare=_general_path)
    assert sf.one_call_ticks == ticks - 1 and sr.one_call_ticks == 0
    assert sf.steps == sr.steps >= ticks - 1
    assert sf.accuracy_checks == sr.accuracy_checks and sf.level == sr.level
    if name == "ecn_conf2":
        assert sr.refined_ticks > 0
    assert np.array_equal(fast, ref)
    assert np.array_equal(sf.r, sr.r) and np.array_equal(sf.v, sr.v)


def test_a_step_above_the_explicit_limit_is_accepted_and_stable():
    cfg = load("ecn_conf1")
    limit = MooringSystem(cfg.with_solver(integrator="central_difference")).dt_limit
    system = MooringSystem(cfg.with_solver(integrator=GA, dt=8 * limit, tolerance=0.0))
    pose = Pose.from_euler(0, 0, 0)
    T0 = system.step(0.0, pose).fairlead_tension[0]
    system.r[5, 2] += 1e-4                         # a disturbance of the top mode
    T = [system.step(0.02 * k, pose).fairlead_tension[0] for k in range(1, 51)]
    assert np.all(np.isfinite(T))
    assert T[-1] == pytest.approx(T0, rel=1e-3)


def test_free_points_are_refused_naming_the_field():
    with pytest.raises(MooringInputError, match="solver.integrator: generalized_alpha"):
        MooringSystem(load("chain_polyester_clump").with_solver(integrator=GA))


def test_simulate_refuses_free_points_with_exit_2(tmp_path, capsys):
    from support import cli_main
    code = cli_main("simulate", "chain_polyester_clump", "--integrator", GA, "--duration", 1,
                    "--harmonic", "surge", 1, 10, "--output", tmp_path / "x.csv")
    err = capsys.readouterr().err
    assert code == 2
    assert "solver.integrator: generalized_alpha" in err and "Traceback" not in err


def test_the_step_matrix_is_the_stiffness_and_damping_by_finite_differences():
    """The implicit step's matrix (kernel.implicit._assemble, written from each symmetric
    block's six entries) against an independent reference: the stiffness -dF/dx and damping
    -dF/dv of the nodal forces (thesis eqs. 4.4-4.6, the seabed's 4.80-4.82) by central
    differences, on OC4's lines displaced from rest (taut segments, nodes pressed into the
    seabed, the rest hanging), the fluid still and the nodes at rest (the drag's terms are
    zero there); the mass blocks (1 - alpha_m)(m I + m_a (I - q q^T)) (eq. 4.11)."""
    from mooring_ros.core.kernel.forces import _accel
    from mooring_ros.core.kernel.implicit import _assemble
    system = MooringSystem(load("oc4_semisubmersible"))
    system.step(0.0, Pose.from_euler(3.0, 1.0, 0.5, 0.0, 0.02, 0.0), None)
    lines = system.stepper.lines
    r = system.stepper.r.copy()
    v = np.zeros_like(r)
    data = lines.kernel_args()
    free = np.asarray(lines.free, dtype=bool)
    N = r.shape[0]

    def forces(x, u):
        return lines.forces(x, u, False)[0]

    def assembled(ck, cc, mfac):
        _accel(r, v, data, np.empty_like(r))          # tensions and mass blocks at (r, v)
        A, B, y = np.empty((N, 3, 3)), np.empty((N, 3, 3)), np.empty_like(r)
        _assemble(r, v, np.zeros_like(r), np.zeros_like(r), data, ck, cc, mfac, A, B, y)
        return A, B

    def by_differences(wrt_velocity):
        J = np.zeros((N, 3, N, 3))
        for n in np.flatnonzero(free):
            for c in range(3):
                d = 1e-6 if wrt_velocity else 1e-7 * float(np.min(lines.l0))
                xp, xm, up, um = r.copy(), r.copy(), v.copy(), v.copy()
                (up if wrt_velocity else xp)[n, c] += d
                (um if wrt_velocity else xm)[n, c] -= d
                J[:, :, n, c] = -(forces(xp, up) - forces(xm, um)) / (2 * d)
        return J

    K, C = by_differences(False), by_differences(True)
    _, am, q, _ = lines.forces(r, v, False)
    pressed = r[:, 2] < np.asarray(lines.seabed.z_contact)     # into the seabed
    assert np.count_nonzero(pressed[free]) > 10 and np.count_nonzero(~pressed[free]) > 10
    for J, coef in ((K, (1.0, 0.0, 0.0)), (C, (0.0, 1.0, 0.0))):
        A, B = assembled(*coef)
        scale = max(np.max(np.abs(A[free])), 1.0)
        for n in np.flatnonzero(free):
            assert np.max(np.abs(A[n] - J[n, :, n, :])) < 1e-5 * scale, n
            if n + 1 < N and free[n + 1]:
                assert np.max(np.abs(B[n] - J[n, :, n + 1, :])) < 1e-5 * scale, n
                assert np.allclose(B[n], B[n].T, rtol=0, atol=1e-12 * scale)
    A, _ = assembled(0.0, 0.0, 0.6)
    for n in np.flatnonzero(free):
        M = lines.mass[n] * np.eye(3) + am[n] * (np.eye(3) - np.outer(q[n], q[n]))
        assert np.allclose(A[n], 0.6 * M, rtol=1e-12, atol=0)
    assert all(np.array_equal(A[n], np.eye(3)) for n in np.flatnonzero(~free))
