"""Floating platform model and the offline coupled run, against analytic solutions and the
published OC4 DeepCwind numbers (Robertson et al. 2014, NREL/TP-5000-60601; OC4 Phase II)."""
import math

import numpy as np
import pytest
import yaml

from mooring_ros import cli
from mooring_ros.core import coupling, platform, platform_config
from mooring_ros.core.platform import PlatformError, WaveComponent
from mooring_ros.io.results import read_csv
from support import CONFIG_DIR, load

OC4 = CONFIG_DIR / "platforms" / "oc4_semisubmersible.yaml"
# OC4 Phase II natural frequencies of the moored system (Hz)
PUBLISHED = {"surge": 0.0093, "heave": 0.0578, "pitch": 0.0373}


def oc4_dict() -> dict:
    return yaml.safe_load(OC4.read_text())


def oc4_model(**changes) -> platform.PlatformModel:
    d = oc4_dict()
    d.update(changes)
    return platform_config.from_dict(d)


# ------------------------------------------------------------------ schema
@pytest.mark.parametrize("mutate, message", [
    (lambda d: d.update(colour="red"), "platform.colour: unknown key"),
    (lambda d: d["components"][0].update(mass=-1.0), "components[0].mass: must be > 0, got -1.0"),
    (lambda d: d["components"][1].update(cm=[0, 43.4]), "components[1].cm: expected a list of 3 numbers"),
    (lambda d: d["hydrostatics"]["stiffness"].update(heav=1.0),
     "hydrostatics.stiffness.heav: unknown DOF"),
    (lambda d: d["added_mass"].update(surge="big"), "added_mass.surge: expected a number, got "
                                                    "'big'"),
    (lambda d: d["quadratic_damping"].update(heave=-3.0), "quadratic_damping.heave: must be >= 0"),
    (lambda d: d.pop("hydrostatics"), "platform.hydrostatics: required"),
    (lambda d: d.update(simulation={"dt": -0.1}), "simulation.dt: must be >= 0, got -0.1"),
    (lambda d: d.update(linear_damping=[[0] * 6] * 5), "linear_damping: expected a mapping"),
    (lambda d: d.update(wave_excitation={"frequencies": [0.5, 0.4], "dofs": {}}),
     "wave_excitation.frequencies: must be >= 0 and increasing"),
])
def test_schema_errors_name_field_and_value(mutate, message):
    d = oc4_dict()
    mutate(d)
    with pytest.raises(PlatformError, match=message.replace("[", r"\[").replace("]", r"\]")):
        platform_config.from_dict(d)


def test_yaml_error_names_file_and_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ncomponents: [\n")
    with pytest.raises(PlatformError, match=r"bad.yaml line \d+: invalid YAML"):
        platform_config.load(bad)


def test_cli_errors_exit_2_with_message(tmp_path, capsys):
    out = str(tmp_path / "o.csv")
    base = ["simulate", "oc4_semisubmersible", "--duration", "1", "--output", out, "--quiet"]
    assert cli.main(base + ["--platform", "no_such_platform"]) == 2
    assert "no_such_platform" in capsys.readouterr().err
    assert cli.main(base + ["--platform", "oc4_semisubmersible", "--initial-offset", "surgeon",
                            "1"]) == 2
    assert "--initial-offset DOF: must be one of" in capsys.readouterr().err
    assert cli.main(base + ["--initial-offset", "surge", "1"]) == 2
    assert "need --platform" in capsys.readouterr().err
    f = tmp_path / "f.csv"
    f.write_text("time,force_x,force_y,force_z,moment_x,moment_y,moment_z\n0,1,0,0,0,0,0\n"
                 "1,x,0,0,0,0,0\n")
    assert cli.main(base + ["--platform", "oc4_semisubmersible", "--external-force",
                            str(f)]) == 2
    assert "line 3: column force_x: not a number: 'x'" in capsys.readouterr().err


# ------------------------------------------------------------------ rigid body
def test_system_inertia_combines_components_about_the_system_cm():
    """Parallel-axis sums written out by hand for the three bodies of the OC4 file."""
    m = oc4_model()
    bodies = [(1.3473e7, -0.0, -13.46, 6.827e9, 1.226e10),
              (249718.0, 0.0, 43.4, 1.253e8, 0.0),
              (350000.0, -0.414, 89.567, 2.353e7, 2.542e7)]
    M = sum(b[0] for b in bodies)
    zg = sum(b[0] * b[2] for b in bodies) / M
    xg = sum(b[0] * b[1] for b in bodies) / M
    Iyy = sum(b[3] + b[0] * ((b[1] - xg) ** 2 + (b[2] - zg) ** 2) for b in bodies)
    Izz = sum(b[4] + b[0] * (b[1] - xg) ** 2 for b in bodies)
    assert m.mass == pytest.approx(M, rel=1e-12)
    assert m.cm[2] == pytest.approx(zg, rel=1e-12)
    assert m.inertia_about_cm()[1, 1] == pytest.approx(Iyy, rel=1e-10)
    assert m.inertia_about_cm()[2, 2] == pytest.approx(Izz, rel=1e-10)
    # the pitch restoring contains the whole system's weight: C55 = C55_hydro - m g z_G
    assert m.restoring()[4, 4] == pytest.approx(-3.776e8 - M * 9.81 * zg, rel=1e-10)


def test_pitch_needs_tower_and_rotor_nacelle_in_the_rigid_body():
    """With tower and rotor-nacelle in the body, the uncoupled pitch estimate on the published
    mooring stiffness (8.73e7 N m/rad) is within 5 % of 0.0373 Hz; the platform alone is more
    than 20 % off (its weight's restoring is too large and its inertia too small). (The
    0.023 Hz of a platform-only estimate on the NREL forum, forums.nrel.gov/t/1730/7, comes
    from taking |C55_hydro| = 3.776e8 without the weight: sqrt(2.903e8 / 1.404e10) / 2 pi.)"""
    assert math.sqrt((3.776e8 - 8.73e7) / (6.827e9 + 7.21e9)) / (2 * math.pi) == \
        pytest.approx(0.0229, abs=1e-4)

    def pitch_hz(model):
        return math.sqrt((model.restoring()[4, 4] + 8.73e7) /
                         model.total_mass_matrix()[4, 4]) / (2 * math.pi)

    d = oc4_dict()
    d["components"] = d["components"][:1]
    only = platform_config.from_dict(d)
    assert abs(pitch_hz(only) / PUBLISHED["pitch"] - 1.0) > 0.2
    assert pitch_hz(oc4_model()) == pytest.approx(PUBLISHED["pitch"], rel=0.05)


def free_platform(model, q0, dt):
    return coupling.FloatingPlatform(model, q0, dt)


def undamped(model):
    return platform.PlatformModel(**{**model.__dict__, "linear_damping": np.zeros((6, 6)),
                                     "quadratic_damping": np.zeros((6, 6)), "_cache": {}})


def test_energy_conserved_without_damping_waves_and_moorings():
    """Heave and pitch oscillate about their equilibrium without drift at the analytic periods
    of the linear system. Symplectic Euler conserves the modified energy
    E - (h/2) dq^T C v exactly (to round-off); the energy itself oscillates by at most about
    omega h around a constant, with no secular trend."""
    m = undamped(oc4_model())
    C = m.restoring()
    q_eq = np.linalg.solve(C[2:5, 2:5], m.constant_force()[2:5])
    q0 = np.zeros(6)
    q0[2:5] = q_eq
    q0[2] += 1.0
    q0[4] += 0.05
    h = 0.05
    p = free_platform(m, q0, h)
    q_rest = np.zeros(6)
    q_rest[2:5] = q_eq
    E, Emod, z = [], [], []
    for _ in range(int(1000 / h)):
        s = p.state
        E.append(m.energy(s.q, s.v))
        dq = s.q - q_rest
        Emod.append(0.5 * s.v @ m.total_mass_matrix() @ s.v + 0.5 * dq @ C @ dq
                    - 0.5 * h * dq @ C @ s.v)
        z.append(s.q[2] - q_eq[0])
        p.advance(np.zeros(3), np.zeros(3))
    E, Emod = np.array(E), np.array(Emod)
    E0 = E[0] - m.energy(q_rest, np.zeros(6))      # the energy of the oscillation
    assert (Emod.max() - Emod.min()) / E0 < 1e-9
    w_max = 2.0 / platform.stability_limit(m)
    assert (E.max() - E.min()) / E0 < w_max * h     # bounded
    # no drift: E - E_mod = -(h/2) dq^T C v is bounded, E_mod is constant (above)
    z = np.array(z)
    assert np.max(np.abs(z[-2000:])) == pytest.approx(1.0, rel=2e-3)   # amplitude kept
    Minv = m.inverse_mass()
    w3 = math.sqrt(C[2, 2] * Minv[2, 2])
    assert period(np.array(z), 0.05) == pytest.approx(2 * math.pi / w3, rel=1e-3)


def period(x: np.ndarray, dt: float) -> float:
    """Mean period between upward zero crossings (linear interpolation)."""
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    tc = (i + (-x[i]) / (x[i + 1] - x[i])) * dt
    return float(np.mean(np.diff(tc)))


def test_stability_limit_is_the_documented_bound():
    """A step just below 2/omega (heave, no damping, no moorings) stays bounded; just above it
    grows: the limit of the staggered explicit scheme."""
    m = undamped(oc4_model())
    lim = platform.stability_limit(m)
    w3 = math.sqrt(m.restoring()[2, 2] * m.inverse_mass()[2, 2])
    assert lim == pytest.approx(2.0 / w3, rel=1e-4)       # heave is the fastest mode
    for dt, bounded in ((0.95 * lim, True), (1.05 * lim, False)):
        q0 = np.zeros(6)
        q0[2] = 1.0
        p = free_platform(m, q0, dt)
        for _ in range(100):
            p.advance(np.zeros(3), np.zeros(3))
        assert (abs(p.state.q[2]) < 100.0) == bounded
    with pytest.raises(PlatformError, match="simulation.dt: 6 s is beyond the stability limit"):
        platform.choose_dt(oc4_model(simulation={"dt": 6.0}), lim)


def test_wave_excitation_forced_response_matches_the_analytic_oscillator():
    """Regular wave on a heave RAO table: the steady heave amplitude equals
    a |X| / sqrt((C - (M+A) w^2)^2 + (B w)^2), and the phase lag the oscillator's."""
    d = oc4_dict()
    d["quadratic_damping"] = {}
    d["linear_damping"] = {"heave": 2.0e6}
    d["wave_excitation"] = {"frequencies": [0.2, 0.6, 1.0], "headings": [0.0, math.pi / 2],
                            "dofs": {"heave": {"amplitude": [[1e6, 3e6, 2e6], [0, 0, 0]],
                                               "phase": [[0.0, 0.4, 0.8], [0, 0, 0]]}}}
    m = platform_config.from_dict(d)
    w, a, direction = 0.5, 1.5, math.pi / 8       # between table points in both axes
    # frequency weight (0.5 - 0.2) / 0.4 = 0.75 towards 0.6 rad/s; heading weight 1/4 towards
    # pi/2 (where the table is zero)
    expected = 0.75 * (0.25 * 1e6 + 0.75 * 3e6 * np.exp(0.4j))
    coef = m.excitation.coefficients(w, direction)
    assert abs(coef[2] - expected) < 1e-9 * abs(expected)
    assert np.all(coef[[0, 1, 3, 4, 5]] == 0)
    assert np.all(m.excitation.coefficients(1.2, 0.0) == 0)     # beyond the table
    C33 = m.restoring()[2, 2]
    M33 = m.total_mass_matrix()[2, 2]
    B33 = 2.0e6
    resp = a * abs(coef[2]) / abs(C33 - M33 * w * w + 1j * B33 * w)
    C = m.restoring()
    q0 = np.zeros(6)
    q0[2:5] = np.linalg.solve(C[2:5, 2:5], m.constant_force()[2:5])
    dt = 0.01
    p = coupling.FloatingPlatform(m, q0, dt, sea=[WaveComponent(w, a, 0.0, direction)])
    z = []
    while p.t < 400.0:
        z.append(p.state.q[2] - q0[2])
        p.advance(np.zeros(3), np.zeros(3))
    z = np.array(z[-int(4 * 2 * math.pi / w / dt):])   # the last four periods: steady
    assert 0.5 * (z.max() - z.min()) == pytest.approx(resp, rel=5e-3)


# ------------------------------------------------------------------ coupled with the moorings
@pytest.fixture(scope="module")
def oc4_start():
    return coupling.prepare(oc4_model(), load("oc4_semisubmersible"))


def test_mooring_stiffness_matches_the_published_oc4_matrix(oc4_start):
    """6x6 stiffness of the shipped moorings at the equilibrium against Robertson et al. (2014)
    eq. 5-15 (surge 7.08e4 N/m, heave 1.91e4 N/m, pitch 8.73e7 N m/rad, surge-pitch
    -1.08e5 N/rad, yaw 1.17e8 N m/rad); within 3 % (the thesis lines are the OC4 ones)."""
    K = oc4_start.mooring_stiffness
    for (i, j), ref in {(0, 0): 7.08e4, (1, 1): 7.08e4, (2, 2): 1.91e4, (4, 4): 8.73e7,
                        (3, 3): 8.73e7, (5, 5): 1.17e8, (0, 4): -1.08e5}.items():
        assert K[i, j] == pytest.approx(ref, rel=0.03), (i, j)
    assert oc4_start.dt == pytest.approx(0.1)
    assert oc4_start.stability_limit > 1.0


def decay(dof: str, offset: float, duration: float, mode: str = "dynamic"):
    cfg = load("oc4_semisubmersible").with_solver(mode=mode)
    i = platform.dof_index(dof)
    q = np.zeros(6)
    q[i] = offset
    run = coupling.CoupledRun(oc4_model(), cfg, offset=q)
    xs = []
    run.run(duration, lambda out, qq, v: xs.append(qq[i]))
    return run, np.array(xs) - run.start.q_equilibrium[i]


def natural_frequency_of_stiffness(start, i) -> float:
    """Frequency of the linear mode dominated by DOF i with the statics' 6x6 stiffness."""
    w, phi = oc4_model().modes(start.mooring_stiffness)
    k = int(np.argmax([abs(phi[i, n]) / np.linalg.norm(phi[:, n]) for n in range(6)]))
    return w[k] / (2 * math.pi)


@pytest.mark.parametrize("dof, offset, duration",
                         [("heave", 2.0, 120.0), ("pitch", math.radians(4.0), 150.0)])
def test_free_decay_frequency_matches_oc4_phase2(dof, offset, duration, oc4_start):
    _, x = decay(dof, offset, duration)
    f = 1.0 / period(x, 0.1)
    assert f == pytest.approx(PUBLISHED[dof], rel=0.05)
    # and the small-offset frequency of the statics' stiffness (eigenanalysis)
    assert f == pytest.approx(natural_frequency_of_stiffness(oc4_start, platform.dof_index(dof)),
                              rel=0.02)


@pytest.mark.slow
def test_surge_decay_frequency_and_dynamic_mooring_damping(oc4_start, capsys):
    """Surge decay from 10 m: frequency within 5 % of 0.0093 Hz, and the dynamic lines (drag
    on the chain) damp it more than the quasi-static ones (thesis Ch. 6)."""
    zeta = {}
    for mode in ("dynamic", "quasi-static"):
        _, x = decay("surge", 10.0, 450.0, mode)
        f = 1.0 / period(x, 0.1)
        assert f == pytest.approx(PUBLISHED["surge"], rel=0.05)
        assert f == pytest.approx(natural_frequency_of_stiffness(oc4_start, 0), rel=0.03)
        pk = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
        peaks = x[pk][x[pk] > 0]
        delta = math.log(x[0] / peaks[0])      # the release (at rest) to the next peak
        zeta[mode] = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    with capsys.disabled():
        print(f"\nOC4 surge decay from 10 m, damping ratio of the first cycle: dynamic "
              f"{zeta['dynamic']:.4f}, quasi-static {zeta['quasi-static']:.4f}")
    assert zeta["dynamic"] > 1.2 * zeta["quasi-static"]


@pytest.mark.slow
def test_cli_coupled_run_writes_platform_columns_and_settles_under_external_force(tmp_path):
    """An external surge force ramped to F over 300 s: the platform settles at the static
    equilibrium of F on the catenary statics (Newton, independent of the time integration);
    seen in the platform.x column."""
    f = tmp_path / "thrust.csv"
    F = 5.0e5
    f.write_text("time,force_x,force_y,force_z,moment_x,moment_y,moment_z\n"
                 f"0,0,0,0,0,0,0\n300,{F},0,0,0,0,0\n")
    out = tmp_path / "o.csv"
    assert cli.main(["simulate", "oc4_semisubmersible", "--platform", "oc4_semisubmersible",
                     "--duration", "700", "--external-force", str(f), "--mode", "quasi-static",
                     "--output", str(out), "--quiet"]) == 0
    header, data = read_csv(out)
    assert header[-6:] == ["platform.x", "platform.y", "platform.z", "platform.roll",
                           "platform.pitch", "platform.yaw"]
    assert data[0, 0] == 0.0 and data[1, 0] == pytest.approx(0.1)
    q, _ = coupling.static_equilibrium(oc4_model(), coupling.MooringStatics(
        load("oc4_semisubmersible")), load=np.array([F, 0, 0, 0, 0, 0]))
    tail = data[-int(2 * 107.5 / 0.1):]          # the last two surge periods
    for j, dof in ((0, "x"), (4, "pitch")):
        col = tail[:, header.index(f"platform.{dof}")]
        assert col.mean() == pytest.approx(q[j], rel=0.02), dof
    assert q[0] > 5.0


def _rpy_matrix(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll), written out (fixed-axis roll, pitch, yaw)."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch),
                              math.sin(pitch), math.cos(yaw), math.sin(yaw))
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx


def test_cli_coupled_run_writes_the_wrench_in_the_chosen_axes(tmp_path, capsys):
    """simulate --platform --wrench-axes platform: every row's force and moment are the
    world-axes ones of the same run rotated into the platform axes of that row's pose
    (R^T F, R = Rz Ry Rx of the row's platform.roll/pitch/yaw); world is the default. Before
    the fix the flag was ignored with --platform (both files equal)."""
    base = ["simulate", "oc4_semisubmersible", "--platform", "oc4_semisubmersible",
            "--duration", "5", "--initial-offset", "pitch", "0.08", "--initial-offset", "roll",
            "-0.05", "--initial-offset", "yaw", "0.1", "--mode", "quasi-static", "--quiet"]
    files = {}
    for axes in ("world", "platform", None):
        out = tmp_path / f"{axes}.csv"
        assert cli.main(base + ["--output", str(out)]
                        + ([] if axes is None else ["--wrench-axes", axes])) == 0
        files[axes] = read_csv(out)
    header, world = files["world"]
    _, body = files["platform"]
    np.testing.assert_array_equal(files[None][1], world)            # default: world axes
    f = [header.index(c) for c in ("force_x", "force_y", "force_z")]
    m = [header.index(c) for c in ("moment_x", "moment_y", "moment_z")]
    a = [header.index(f"platform.{d}") for d in ("roll", "pitch", "yaw")]
    np.testing.assert_array_equal(body[:, a], world[:, a])           # the same motion
    for row_w, row_b in zip(world, body):
        R = _rpy_matrix(*row_w[a])
        np.testing.assert_allclose(row_b[f], R.T @ row_w[f], rtol=0, atol=1e-6 * 2e6)
        np.testing.assert_allclose(row_b[m], R.T @ row_w[m], rtol=0,
                                   atol=1e-6 * np.abs(row_w[m]).max() + 1e-6)
    # the rotation is not trivial: the weight-carrying vertical force tilts into x by ~8 %
    assert abs(body[0, f[0]] - world[0, f[0]]) > 1e5


# OC4's WAMIT yaw added mass at infinite frequency: OpenFAST r-test 5MW_Baseline/HydroData/
# marin_semi.1, row PER = 0, (6, 6): 4.750372e6 (non-dimensional, times rho L^5, L = 1 m)
OC4_A66_INF = 4.750372e6 * 1025.0


def test_oc4_yaw_decay_frequency_includes_the_wamit_yaw_added_mass(oc4_start):
    """Yaw free decay from 5 deg: its frequency equals sqrt(K66 / (I_zz + A66)) / 2 pi within
    2 %, with K66 of the statics tool at the equilibrium, the yaw inertia about the centreline
    summed from the platform file's components by hand (parallel axes) and A66 the published
    WAMIT value above (0.0131 Hz; without it 0.0155 Hz, as before the file had it). The
    OC4 Phase II yaw frequency itself (Robertson et al., OMAE2014-24040, Fig. 3) could not be
    read in a reachable source, so it is not compared here."""
    from mooring_ros.core.stiffness import Statics
    d = oc4_dict()
    izz = sum(c["inertia"][2] + c["mass"] * (c["cm"][0] ** 2 + c["cm"][1] ** 2)
              for c in d["components"])
    K66 = Statics(load("oc4_semisubmersible")).stiffness(oc4_start.q_equilibrium)[5, 5]
    expected = math.sqrt(K66 / (izz + OC4_A66_INF)) / (2 * math.pi)
    assert expected == pytest.approx(0.0131, abs=2e-4)
    _, x = decay("yaw", math.radians(5.0), 240.0)
    assert 1.0 / period(x, 0.1) == pytest.approx(expected, rel=0.02)
