"""Morison strip-theory wave excitation (core/excitation.py) against closed-form Airy results.

References (independent of the code): the linear (Airy) kinematics written out here, the
Morison inertia force rho (1 + Ca) A a_n integrated analytically over the wet length, and its
moment. Drag is checked on a fixed body in a current (closed form 1/2 rho Cd D L |U| U) and to
vanish in still water (the platform's B2 matrix holds the still-water drag).
"""
import math

import numpy as np
import pytest

from mooring_ros.core import waves as wv
from mooring_ros.core.excitation import Cylinder, MorisonExcitation, dynamic_pressure

RHO, G = 1025.0, 9.81


def _sea(H, T, depth, stretching="none", phase_deg=0.0, current=None):
    cur = wv.CurrentProfile.uniform(current) if current is not None else None
    return wv.Sea(wv.regular(H, T, 0.0, phase_deg), depth, G, stretching, cur)


def _column(d, D=6.5, Ca=0.63, top=10.0, x=0.0):
    return Cylinder("col", (x, 0.0, -d), (x, 0.0, top), D, Ca=Ca)


Q0 = np.zeros(6)


@pytest.mark.parametrize("depth", [50.0, 5000.0])
def test_vertical_column_inertia_force_and_moment_closed_form(depth):
    """F_x(t) = rho (1 + Ca) A a w^2 sin(psi) int_{-d}^0 cosh(k(z+h))/sinh(kh) dz and
    M_y = int z dF_x (about the still-water point on the axis), finite and deep water, the
    member wet up to min(eta, 0) (stretching none: no kinematics above the still water level,
    dry above the surface)."""
    H, T, d, D, Ca = 2.0, 9.0, 20.0, 6.5, 0.63
    a, w = H / 2, 2 * math.pi / T
    k = float(wv.wave_number(w, depth)[0])
    sea = _sea(H, T, depth)
    exc = MorisonExcitation([_column(d, D, Ca)], strip_length=0.25, rho=RHO)
    A = math.pi * D * D / 4

    def integrals(z1):
        """int_{-d}^{z1} Fc dz and int_{-d}^{z1} z Fc dz."""
        if k * depth > 20:      # deep water: Fc = e^{kz}
            e1, e0 = math.exp(k * z1), math.exp(-k * d)
            return ((e1 - e0) / k, e1 * (z1 / k - 1 / k ** 2) - e0 * (-d / k - 1 / k ** 2))
        s = math.sinh(k * depth)

        def f1(z):
            return (z * math.sinh(k * (z + depth)) / k - math.cosh(k * (z + depth)) / k ** 2) / s
        return ((math.sinh(k * (z1 + depth)) - math.sinh(k * (depth - d))) / (k * s),
                f1(z1) - f1(-d))

    scale = RHO * (1 + Ca) * A * a * w * w * integrals(0.0)[0]
    for t in np.linspace(0.0, T, 13):
        psi = -w * t
        F, M = exc.wrench(sea, t, Q0, np.zeros(6))
        i0, i1 = integrals(min(0.0, a * math.cos(psi)))   # wet to min(eta, 0)
        Fx = RHO * (1 + Ca) * A * a * w * w * math.sin(psi) * i0
        My = RHO * (1 + Ca) * A * a * w * w * math.sin(psi) * i1
        assert F[0] == pytest.approx(Fx, abs=2e-4 * scale)
        assert M[1] == pytest.approx(My, abs=2e-4 * scale * d)
        assert abs(F[1]) < 1e-9 * scale and abs(F[2]) < 1e-9 * scale
        assert abs(M[0]) < 1e-9 * scale * d and abs(M[2]) < 1e-9 * scale * d


def test_wheeler_column_at_zero_crossing_equals_linear_theory():
    """With Wheeler stretching the wet length goes to the instantaneous surface; where eta = 0
    (the zero crossing, the inertia force's maximum) the stretching is the identity, so the
    force equals the truncated linear one; elsewhere (a longer or shorter wet length, stretched
    kinematics) it differs."""
    H, T, depth, d = 4.0, 10.0, 200.0, 20.0
    w = 2 * math.pi / T
    lin = MorisonExcitation([_column(d)], 0.25, RHO)
    t0 = -0.5 * math.pi / w         # psi = pi/2: eta = 0, sin(psi) = 1
    F_w, _ = lin.wrench(_sea(H, T, depth, "wheeler"), t0, Q0, np.zeros(6))
    F_n, _ = lin.wrench(_sea(H, T, depth, "none"), t0, Q0, np.zeros(6))
    assert F_w[0] == pytest.approx(F_n[0], rel=1e-3)
    t1 = t0 + 0.2 * T
    F_w1, _ = lin.wrench(_sea(H, T, depth, "wheeler"), t1, Q0, np.zeros(6))
    F_n1, _ = lin.wrench(_sea(H, T, depth, "none"), t1, Q0, np.zeros(6))
    assert abs(F_w1[0] - F_n1[0]) > 1e-3 * abs(F_n1[0])


def test_horizontal_pontoon_heave_force_closed_form():
    """A horizontal pontoon at depth z0, along the waves (x) and across them (y):
    F_z = rho (1 + Ca) A int a_z dx with a_z = -a w^2 sinh(k(z0+h))/sinh(kh) cos(kx - wt);
    along x: int_{-L/2}^{L/2} cos(kx + c) dx = 2/k sin(kL/2) cos(c); across: L cos(c).
    The axial acceleration gives no force (F_x = 0 for the pontoon along x)."""
    H, T, depth, z0, L, D, Ca = 2.0, 8.0, 200.0, -17.0, 40.0, 1.6, 1.0
    a, w = H / 2, 2 * math.pi / T
    k = float(wv.wave_number(w, depth)[0])
    Fs = math.sinh(k * (z0 + depth)) / math.sinh(k * depth)
    sea = _sea(H, T, depth)
    along = MorisonExcitation([Cylinder("px", (-L / 2, 0, z0), (L / 2, 0, z0), D, Ca)], 0.25, RHO)
    across = MorisonExcitation([Cylinder("py", (0, -L / 2, z0), (0, L / 2, z0), D, Ca)], 0.25,
                               RHO)
    A = math.pi * D * D / 4
    amp = RHO * (1 + Ca) * A * a * w * w * Fs
    for t in np.linspace(0.0, T, 9):
        c = -w * t
        F, M = along.wrench(sea, t, Q0, np.zeros(6))
        assert F[2] == pytest.approx(-amp * 2 / k * math.sin(k * L / 2) * math.cos(c),
                                     abs=2e-4 * amp * L)
        assert abs(F[0]) < 1e-9 * amp * L
        # M_y = -int x dF_z = amp int x cos(kx + c) dx
        ix = ((L / 2) * math.sin(k * L / 2 + c) / k + math.cos(k * L / 2 + c) / k ** 2
              - ((-L / 2) * math.sin(-k * L / 2 + c) / k + math.cos(-k * L / 2 + c) / k ** 2))
        assert M[1] == pytest.approx(amp * ix, abs=2e-4 * amp * L * L)
        F, _ = across.wrench(sea, t, Q0, np.zeros(6))
        assert F[2] == pytest.approx(-amp * L * math.cos(c), abs=1e-9 * amp * L)
        # horizontal: a_x = a w^2 Fc(z0) sin(c) on the pontoon across the waves
        Fc = math.cosh(k * (z0 + depth)) / math.sinh(k * depth)
        assert F[0] == pytest.approx(RHO * (1 + Ca) * A * L * a * w * w * Fc * math.sin(c),
                                     abs=1e-9 * amp * L)


def test_end_face_dynamic_pressure_closed_form():
    """The flat bottom of a column at z = -d gets p A upward, p = rho g a cosh(k(h-d))/cosh(kh)
    cos(psi) (Froude-Krylov heave force of a truncated column)."""
    H, T, depth, d, D = 2.0, 12.0, 200.0, 20.0, 24.0
    a, w = H / 2, 2 * math.pi / T
    k = float(wv.wave_number(w, depth)[0])
    sea = _sea(H, T, depth)
    A = math.pi * D * D / 4
    exc = MorisonExcitation([Cylinder("c", (0, 0, -d), (0, 0, 10), D, 0.0,
                                      end_areas=(A, 0.0))], 1.0, RHO)
    for t in np.linspace(0, T, 7):
        p = RHO * G * a * math.cosh(k * (depth - d)) / math.cosh(k * depth) * math.cos(-w * t)
        F, _ = exc.wrench(sea, t, Q0, np.zeros(6))
        assert F[2] == pytest.approx(p * A, abs=1e-9 * RHO * G * a * A)
        assert dynamic_pressure(sea, np.array([[0, 0, -d]]), t, RHO)[0] == \
            pytest.approx(p, abs=1e-9 * RHO * G * a)
    # dry points have no pressure
    assert dynamic_pressure(sea, np.array([[0, 0, 5.0]]), 0.0, RHO)[0] == 0.0


def test_drag_current_closed_form_and_no_still_water_drag():
    """In a uniform current U on a fixed column: F = 1/2 rho Cd D d |U| U (the column to z=0);
    in still water, a moving body gets no force from the strips (its drag is the B2 matrix)."""
    U, d, D, Cd = 1.2, 20.0, 6.5, 0.56
    sea = wv.Sea(wv.Components.none(), 200.0, G, "none", wv.CurrentProfile.uniform((U, 0, 0)))
    exc = MorisonExcitation([Cylinder("c", (0, 0, -d), (0, 0, 10), D, 0.63, Cd)], 1.0, RHO)
    F, M = exc.wrench(sea, 3.0, Q0, np.zeros(6))
    assert F[0] == pytest.approx(0.5 * RHO * Cd * D * d * U * U, rel=1e-12)
    assert M[1] == pytest.approx(-0.5 * RHO * Cd * D * U * U * d * d / 2, rel=1e-12)
    still = wv.Sea(wv.Components.none(), 200.0, G, "none")
    F, M = exc.wrench(still, 0.0, Q0, np.array([0.5, 0.2, 0.1, 0.01, 0.02, 0.0]))
    assert np.all(F == 0) and np.all(M == 0)
    # the body moving at the current's velocity feels no drag at all: |u_r| u_r - |w| w with
    # u_r = 0, w = -v: the strips give +|v| v, cancelling the B2 matrix' -|v| v
    F, _ = exc.wrench(sea, 0.0, Q0, np.array([U, 0, 0, 0, 0, 0]))
    assert F[0] == pytest.approx(0.5 * RHO * Cd * D * d * U * U, rel=1e-12)


def test_moved_body_sees_the_wave_at_its_displaced_position():
    """A column displaced by x0 (surge) gets the force of the undisplaced column at x0."""
    H, T, depth, x0 = 2.0, 9.0, 200.0, 30.0
    sea = _sea(H, T, depth)
    here = MorisonExcitation([_column(20.0)], 0.5, RHO)
    there = MorisonExcitation([_column(20.0, x=x0)], 0.5, RHO)
    q = np.array([x0, 0, 0, 0, 0, 0])
    for t in (0.0, 1.3, 4.0):
        F1, M1 = here.wrench(sea, t, q, np.zeros(6))
        F2, M2 = there.wrench(sea, t, Q0, np.zeros(6))
        assert np.allclose(F1, F2, rtol=1e-12, atol=1e-6)
        # M2 is about the origin, M1 about the displaced reference point
        assert np.allclose(M1, M2 - np.cross([x0, 0, 0], F2), rtol=1e-9, atol=1e-3)


# --------------------------------------------------------------------------- the OC4 members

def _oc4():
    from mooring_ros.core import platform_config
    return platform_config.load(platform_config.platform_path("oc4_semisubmersible"))


def test_oc4_long_wave_surge_force_is_the_sum_over_the_columns():
    """In a wave much longer than the platform (T = 200 s, 200 m depth: kL ~ 0.04 over the
    platform) every member sees the same horizontal acceleration a_x, so the OC4 surge force is
    a_x sum rho (1 + Ca) A L_wet (1 - e_x^2): the three upper columns (12 m, 14 m draft), the
    three base columns (24 m, 6 m), the main column (6.5 m, 20 m) and the normal part of the
    submerged pontoons and braces (1.6 m), written out here from the OC4 geometry. Compared
    at the zero crossings (eta = 0, u = 0: no drag, the inertia force at its extremes)."""
    m = _oc4()
    H, T, depth = 2.0, 200.0, 200.0
    a, w = H / 2, 2 * math.pi / T
    k = float(wv.wave_number(w, depth)[0])
    sea = _sea(H, T, depth)
    A = lambda D: math.pi * D * D / 4   # noqa: E731
    columns = (RHO * (1 + 0.63) * A(6.5) * 20 + 3 * RHO * (1 + 0.63) * A(12) * 14
               + 3 * RHO * (1 + 0.4) * A(24) * 6)
    # lower pontoons at z = -17: delta (26 m, along the triangle's sides) and Y (13.6 m, radial)
    r_in, r_out = 3.25, 28.87 - 12.0     # radial Y pontoons from the main column to the plates
    pontoons = 0.0
    for ang in (60.0, 180.0, 300.0):     # Y pontoons: axis at angle ang from x
        ex = math.cos(math.radians(ang))
        pontoons += RHO * 2 * A(1.6) * (r_out - r_in) * (1 - ex * ex)
    for ang in (150.0, 270.0, 30.0):     # delta pontoons: perpendicular to the column radials
        ex = math.cos(math.radians(ang))
        pontoons += RHO * 2 * A(1.6) * 26.0 * (1 - ex * ex)
    # cross braces: from (r 3.25, z -16.2) to (r 22.87, z 9.13), wet up to z = 0
    Lb = math.hypot(22.87 - 3.25, 25.33)
    for ang in (60.0, 180.0, 300.0):
        e = np.array([math.cos(math.radians(ang)) * 19.62, math.sin(math.radians(ang)) * 19.62,
                      25.33]) / Lb
        pontoons += RHO * 2 * A(1.6) * Lb * 16.2 / 25.33 * (1 - e[0] ** 2)
    for t in (0.25 * T, 0.75 * T):
        psi = -w * t
        ax = a * w * w * math.cosh(k * (depth - 10.0)) / math.sinh(k * depth) * math.sin(psi)
        F, _ = m.morison.wrench(sea, t, Q0, np.zeros(6))
        assert F[0] == pytest.approx((columns + pontoons) * ax, rel=2e-3)
    assert columns / (columns + pontoons) > 0.95


def test_oc4_long_wave_heave_force_is_the_waterplane_stiffness():
    """Long-wave limit of the heave force: the dynamic pressure on the column bottoms minus the
    heave-plate tops tends to rho g eta times the net end area, which is the columns' waterplane
    area (3 pi 6^2 + pi 3.25^2 = 372.5 m^2): F_z / eta -> rho g A_wp, within 3 % of the
    hydrostatic heave stiffness C33 = 3.836e6 N/m of the OC4 definition [R14]."""
    m = _oc4()
    H, T, depth = 2.0, 400.0, 200.0
    a = H / 2
    sea = _sea(H, T, depth)
    awp = 3 * math.pi * 36 + math.pi * 3.25 ** 2
    t = 0.0                                       # crest over the platform: eta = a
    F, _ = m.morison.wrench(sea, t, Q0, np.zeros(6))
    assert F[2] / a == pytest.approx(RHO * G * awp, rel=5e-3)
    assert F[2] / a == pytest.approx(m.hydrostatic[2, 2], rel=0.03)


# --------------------------------------------------------------------------- coupled responses

def _harmonic(t, y, w):
    """Complex amplitude of y at angular frequency w (least squares with a quadratic trend for
    the slow surge drift): y ~ Re(c e^{i w t})."""
    B = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t), t, t * t])
    c, *_ = np.linalg.lstsq(B, y, rcond=None)
    return complex(c[0], -c[1])


@pytest.mark.slow
def test_oc4_coupled_regular_wave_response_matches_the_linear_frequency_domain():
    """The coupled run (lumped-mass moorings, ``CoupledRun``) in a regular wave H = 2 m, T = 10 s
    (ramped over 20 s): surge, heave and pitch respond at the wave frequency, and their complex
    amplitudes match the 6-DOF linear frequency-domain solution X = [C + K - w^2 (M + A)]^-1 F
    of the same model (K the statics' mooring stiffness, F the harmonic of the recorded Morison
    force) within 5 % (what differs: the quadratic damping, the lines' dynamics, the drag's
    nonlinearity). Measured: surge 0.416 m, heave 0.099 m, pitch 0.30 deg per m of amplitude,
    1.4 %, 1.6 % and 1.5 % from the frequency-domain values."""
    import dataclasses
    from mooring_ros.core.config import Waves, load_config
    from mooring_ros.core.coupling import CoupledRun
    m = _oc4()
    cfg = load_config("oc4_semisubmersible")
    T, a = 10.0, 1.0
    cfg = dataclasses.replace(cfg, environment=dataclasses.replace(
        cfg.environment, waves=Waves(type="regular", height=2 * a, period=T, ramp=20.0)))
    run = CoupledRun(m, cfg)
    ts, qs, fs = [], [], []
    while run.platform.t < 100.0 - 1e-9:
        ts.append(run.platform.t)
        qs.append(run.platform.state.q.copy())
        fs.append(run.platform.wave_force())
        run.step()
    ts, qs, fs = np.array(ts), np.array(qs), np.array(fs)
    w = 2 * math.pi / T
    sel = ts >= 50.0
    X = np.array([_harmonic(ts[sel], qs[sel, i], w) for i in range(6)])
    F = np.array([_harmonic(ts[sel], fs[sel, i], w) for i in range(6)])
    Z = m.restoring() + run.start.mooring_stiffness - w * w * m.total_mass_matrix()
    Xf = np.linalg.solve(Z, F)
    for i in (0, 2, 4):
        assert abs(X[i]) == pytest.approx(abs(Xf[i]), rel=0.05), (i, X[i], Xf[i])
        # the response is at the wave frequency: the harmonic holds most of the motion's
        # oscillation about its trend over the window
        resid = qs[sel, i] - np.polyval(np.polyfit(ts[sel], qs[sel, i], 2), ts[sel])
        assert abs(X[i]) / math.sqrt(2) > 0.9 * np.std(resid)
    assert 0.2 < abs(X[0]) / a < 1.0            # surge m/m
    assert 0.03 < abs(X[2]) / a < 0.3           # heave m/m
    assert 0.1 < math.degrees(abs(X[4])) / a < 1.0   # pitch deg/m


@pytest.mark.slow
def test_oc4_heave_resonance_at_the_free_decay_heave_period():
    """Heave response per unit heave force |X3 / F3| over wave periods 12-24 s (platform with its
    quadratic damping and the moorings' linear stiffness from the statics, H = 1 m, the force
    the Morison strips'): it peaks at the heave natural period (the undamped heave mode of the
    same model, 0.0583 Hz, 17.2 s, which its free decay matches in test_platform.py; the
    published OC4 value is 0.0578 Hz, thesis Ch. 6: 17.5 s), within the sweep's resolution (0.8 s; measured: 16.5 s, the neighbours
    17.2 s within a few %). The heave RAO |X3| / a peaks within 1 s of it too (measured 18 s,
    2.9 m/m; the force varies with the period and its drag part with the response). What is not
    checked:
    the RAO's magnitude against a potential-flow (WAMIT) RAO, which is not in reach."""
    from mooring_ros.core.config import load_config
    from mooring_ros.core.coupling import FloatingPlatform, MooringStatics, prepare
    m = _oc4()
    cfg = load_config("oc4_semisubmersible")
    st = prepare(m, cfg)
    K, q0 = st.mooring_stiffness, st.q_equilibrium
    F_eq = MooringStatics(cfg).force(q0)
    periods = [12.0, 14.0, 15.5, 16.5, 17.2, 18.0, 19.0, 21.0, 24.0]
    ratio, rao = [], []
    for T in periods:
        sea = wv.Sea(wv.regular(1.0, T), 200.0, G, "wheeler", ramp=3 * T)
        fp = FloatingPlatform(m, q0, st.dt, fluid=sea)
        n = int(round(14 * T / st.dt))
        ts, z, fz = np.empty(n), np.empty(n), np.empty(n)
        for k in range(n):
            s = fp.state
            fw = fp.wave_force()
            ts[k], z[k], fz[k] = s.t, s.q[2], fw[2]
            s.step(m, fp.dt, m.hydro_force(s.q, s.v) + F_eq - K @ (s.q - q0) + fw)
            fp.k += 1
            s.t = fp.k * fp.dt
        sel = ts >= 6 * T
        w = 2 * math.pi / T
        X, F = _harmonic(ts[sel], z[sel], w), _harmonic(ts[sel], fz[sel], w)
        ratio.append(abs(X) / abs(F))
        rao.append(abs(X) / 0.5)
    w_modes, phi = m.modes(K)
    heave_mode = int(np.argmax(np.abs(phi[2, :])))
    T_heave = 2 * math.pi / w_modes[heave_mode]
    assert T_heave == pytest.approx(1 / 0.0578, rel=0.02)
    peak = periods[int(np.argmax(ratio))]
    assert abs(peak - T_heave) <= 0.8
    assert abs(periods[int(np.argmax(rao))] - T_heave) <= 1.0
    assert ratio[int(np.argmax(ratio))] > 3 * ratio[0]      # a resonance, not a trend


@pytest.mark.parametrize("member, message", [
    ({"name": "c", "a": [0, 0, -1], "b": [0, 0, -1], "diameter": 1.0}, "morison.members[0].b: must differ"),
    ({"name": "c", "a": [0, 0, -1], "b": [0, 0, 1], "diameter": 0.0}, "morison.members[0].diameter: must be > 0"),
    ({"name": "c", "a": [0, 0, -1], "b": [0, 0, 1], "diameter": 1.0, "Cd": -1}, "morison.members[0].Cd: must be >= 0"),
    ({"name": "c", "a": [0, 0, -1], "b": [0, 0, 1], "diameter": 1.0, "Cm": 2}, "morison.members[0].Cm: unknown key"),
    ({"name": "c", "a": [0, 0], "b": [0, 0, 1], "diameter": 1.0}, "morison.members[0].a"),
    ({"name": "c", "a": [0, 0, -1], "b": [0, 0, 1], "diameter": 1.0, "end_areas": [1, -2]}, "morison.members[0].end_areas: must be >= 0"),
])
def test_morison_config_errors_name_the_field(member, message):
    import copy
    import yaml
    from mooring_ros.core import platform_config
    from mooring_ros.core.platform import PlatformError
    path = platform_config.platform_path("oc4_semisubmersible")
    d = copy.deepcopy(yaml.safe_load(path.read_text()))
    d["morison"] = {"members": [member]}
    with pytest.raises(PlatformError, match=message.replace("[", r"\[").replace("]", r"\]")):
        platform_config.from_dict(d)
