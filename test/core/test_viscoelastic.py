"""MoorDyn-C's viscoelastic line model (issue 24 item 4: ``EA`` as ``EAs|EAd`` or
``EAs|alphaMBL|vbeta``, ``BA`` as ``BAs|BAd``): the file's forms, the refusals, the closed form
of a one-segment line after a fast stretch (an instantaneous stiffness EAd relaxing to the
static EAs at the rate (EAd + EA_1) / BAs; with the mean-load form EAd = alphaMBL + vbeta
T_mean) and MoorDyn-C 2.7.2 on a polyester line driven at its fairlead, from its unrelaxed
start (TmaxIC 0) on."""
import math

import numpy as np
import pytest

from mooring_ros.core import config, moordyn_file
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.moordyn_text import MoorDynFileError
from mooring_ros.core.schema import ConfigError, MooringInputError
from mooring_ros.core.system import MooringSystem
from mooring_ros.io import moordyn_export
from support.one_line_file import one_line_file

EAS, EAD, BAS = 1e8, 3e8, 4.5e7          # EA_1 = 1.5e8: relaxation rate (EAd + EA_1) / BAs = 10/s


def _type(text):
    return next(iter(moordyn_file.parse(one_line_file(text), "v.dat").config["line_types"]
                     .values()))


def _warnings(text):
    return " ".join(moordyn_file.parse(one_line_file(text), "v.dat").warnings)


def test_moordyns_pairs_are_the_static_and_dynamic_stiffness_and_damping():
    lt = _type("l  0.2  30.0  1.0e8|3.0e8  1.0e7|2.0e7  0  1.2  1.0  0.2  0")
    assert "no damping" not in _warnings("l  0.2  30.0  1.0e8|3.0e8  1.0e7|2.0e7  0  1.2  1.0  "
                                         "0.2  0")
    assert (lt["EA"], lt["EA_d"], lt["BA_d"]) == (1e8, 3e8, 2e7)
    assert lt["beta"] * lt["EA"] == pytest.approx(1e7)           # BAs: the static branch's
    lt = _type("l  0.2  30.0  1.0e8|3.0e8  -0.8  0  1.2  1.0  0.2  0")
    assert (lt["EA_d"], lt["BA_d"], lt["damping_ratio"]) == (3e8, 0.0, 0.4)
    assert "no damping on the dynamic stiffness (BAd = 0)" in _warnings(   # (as MoorDyn-C)
        "l  0.2  30.0  1.0e8|3.0e8  -0.8  0  1.2  1.0  0.2  0")


def test_moordyns_mean_load_form_is_the_no_load_stiffness_and_its_slope():
    lt = _type("l  0.2  30.0  1.0e8|2.0e8|50  5.0e8|1.0e7  0  1.2  1.0  0.2  0")
    assert (lt["EA"], lt["EA_d"], lt["EA_d_beta"], lt["BA_d"]) == (1e8, 2e8, 50.0, 1e7)
    lt = _type("l  0.2  30.0  1.0e8|2.0e8|0  5.0e8|1.0e7  0  1.2  1.0  0.2  0")
    assert lt["EA_d"] == 2e8 and "EA_d_beta" not in lt      # vbeta 0: ElasticMod 2's EAs|EAd
    cfg = config.from_dict(moordyn_file.parse(one_line_file(
        "l  0.2  30.0  1.0e8|2.0e8|50  5.0e8|1.0e7  0  1.2  1.0  0.2  0"), "v.dat").config)
    assert "100000000|200000000|50 500000000|10000000 " in moordyn_export.moordyn_text(cfg)


@pytest.mark.parametrize("ea, ba, message", [
    ("1e8|2e8|0.4|1", "1e7", "a viscoelastic EA is EAs|EAd or EAs|alphaMBL|vbeta"),
    ("1e8|0.5e8|10", "1e7", "at no load alphaMBL must exceed the static EAs"),
    ("1e8|2e8|-1", "1e7", "vbeta"),
    ("1e8|1e8", "1e7", "must exceed the static"),
    ("1e8", "1e7|2e7", "needs EA as EAs|EAd"),
    ("1e8|3e8", "0|0", "needs damping"),
])
def test_unsupported_viscoelastic_input_is_refused_by_name(ea, ba, message):
    with pytest.raises(MoorDynFileError, match=message):
        _type(f"l  0.2  30.0  {ea}  {ba}  0  1.2  1.0  0.2  0")


def _segment(mode="dynamic", integrator="rk4", **env):
    """One nearly neutrally buoyant segment without fluid loads, 99 m, between an anchor and a
    fairlead 100.005 m apart (1 % strain): its force is the segment law alone."""
    d = math.sqrt(4.0 * 100.0 / (math.pi * 1030.0))
    return config.from_dict({
        "name": "v", "environment": dict({"g": 9.81, "rho_w": 1025.0, "depth": 200.0}, **env),
        "seabed": "none", "solver": {"mode": mode, "integrator": integrator},
        "line_types": {"p": {"mass_per_length": 100.0, "diameter": d, "density": 1030.0,
                             "EA": EAS, "EA_d": EAD, "beta": BAS / EAS,
                             "Cdn": 0.0, "Cdt": 0.0, "Cmn": 0.0}},
        "lines": [{"name": "l", "type": "p", "length": 99.0, "segments": 1,
                   "anchor": [-100.0, 0.0, -51.0], "fairlead": [0.0, 0.0, -50.0]}]})


@pytest.mark.parametrize("integrator, rel", [("rk4", 2e-4), ("rkn", 2e-4), ("abm", 2e-5),
                                             ("central_difference", 2e-3)])
def test_a_fast_stretch_meets_ead_and_relaxes_to_eas_as_the_closed_form(integrator, rel):
    """Each scheme advances the state rows by its own rule (the central difference's second
    order at its stable step, a twentieth of the relaxation time, within 0.1 %)."""
    s = MooringSystem(_segment(integrator=integrator))
    D0 = math.hypot(100.0, 1.0)
    T0 = s.step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0)).segment_tension[0]
    assert T0 == pytest.approx(EAS * (D0 - 99.0) / 99.0, rel=1e-9)  # relaxed: the static law
    dx, tau = 0.05, 1e-3                 # a smooth step of 5 cm in 1 ms (rate x tau = 0.01)
    held = Pose.from_euler(dx, 0, 0, 0, 0, 0)
    dl = math.hypot(100.0 + dx, 1.0) - D0
    lam = (EAD + EAD * EAS / (EAD - EAS)) / BAS
    T_inf = T0 + EAS * dl / 99.0
    for t in (tau, 0.05, 0.1, 0.2, 0.5):
        T = s.step(t, held, Twist()).segment_tension[0]
        # the dynamic spring's stretch EAd (dl - dl_1) / l0, dl_1 relaxing from the step's
        # middle: T_inf + (EAd - EAs) dl / l0 exp(-rate (t - tau / 2))
        closed = T_inf + (EAD - EAS) * dl / 99.0 * math.exp(-lam * (t - tau / 2))
        assert T == pytest.approx(closed, rel=rel), t
    T = s.step(2.0, held, Twist()).segment_tension[0]
    assert T - T0 == pytest.approx(EAS * dl / 99.0, rel=1e-6)   # relaxed again: EAs


def test_a_new_start_of_a_stepped_line_is_relaxed_again():
    s = MooringSystem(_segment())
    rest = Pose.from_euler(0, 0, 0, 0, 0, 0)
    T0 = s.step(0.0, rest).segment_tension[0]
    s.step(0.01, Pose.from_euler(0.05, 0, 0, 0, 0, 0), Twist())
    out = s.initialize(0.02, rest)
    assert out.segment_tension[0] == pytest.approx(T0, rel=1e-12)
    assert out.nodes.shape == (2, 3) and s.node_velocities().shape == (2, 3)


def test_the_viscoelastic_line_refuses_the_quasi_static_mode_and_waves():
    with pytest.raises(ConfigError, match="quasi-static.*viscoelastic"):
        MooringSystem(_segment(mode="quasi-static"))
    with pytest.raises(ConfigError, match="waves.*viscoelastic"):
        MooringSystem(_segment(waves={"type": "regular", "height": 2.0, "period": 10.0}))
    with pytest.raises(MooringInputError, match="generalized_alpha.*viscoelastic"):
        MooringSystem(_segment(integrator="generalized_alpha"))


ALPHA, VBETA = 3e8, 100.0               # MoorDyn's alphaMBL (N) and vbeta (-)


def _loaded(length, **lt):
    """``_segment``'s segment of ``length`` with a mean-load dependent dynamic stiffness and a
    slow static branch (BAs 1e10 N s: relaxation rate about 0.05/s), no dynamic damper."""
    d = math.sqrt(4.0 * 100.0 / (math.pi * 1030.0))
    return config.from_dict({
        "name": "v", "environment": {"g": 9.81, "rho_w": 1025.0, "depth": 200.0},
        "seabed": "none",
        "line_types": {"p": dict({"mass_per_length": 100.0, "diameter": d, "density": 1030.0,
                                  "EA": EAS, "EA_d": ALPHA, "EA_d_beta": VBETA,
                                  "beta": 1e10 / EAS, "Cdn": 0.0, "Cdt": 0.0, "Cmn": 0.0},
                                 **lt)},
        "lines": [{"name": "l", "type": "p", "length": length, "segments": 1,
                   "anchor": [-100.0, 0.0, -51.0], "fairlead": [0.0, 0.0, -50.0]}]})


@pytest.mark.parametrize("integrator", ["rk4", "rkn", "abm", "central_difference"])
def test_the_dynamic_stiffness_grows_with_the_mean_load_as_alpha_plus_vbeta_t(integrator):
    """Held at a mean load (the start: relaxed, the static law EAs), a small fast stretch
    (1 cm in 1 ms, a 2e-5 part of the relaxation) meets EA_d = alphaMBL + vbeta T_mean
    (MoorDyn's ElasticMod 3): the tension jump is EA_d dl / l0, at two mean loads."""
    D0 = math.hypot(100.0, 1.0)
    dl = math.hypot(100.01, 1.0) - D0
    k, T_mean = [], []
    for length in (99.0, 98.5):
        s = MooringSystem(_loaded(length).overridden(integrator=integrator))
        T0 = s.step(0.0, Pose.from_euler(0, 0, 0, 0, 0, 0)).segment_tension[0]
        assert T0 == pytest.approx(EAS * (D0 - length) / length, rel=1e-9)
        T = s.step(1e-3, Pose.from_euler(0.01, 0, 0, 0, 0, 0), Twist()).segment_tension[0]
        assert (T - T0) * length / dl == pytest.approx(ALPHA + VBETA * T0, rel=1e-4)
        k.append((T - T0) * length / dl)
        T_mean.append(T0)
    assert (k[1] - k[0]) / (T_mean[1] - T_mean[0]) == pytest.approx(VBETA, rel=1e-3)
    with pytest.raises(ConfigError, match="EA_d_beta: 100.0 needs a viscoelastic EA_d"):
        _loaded(99.0, EA_d=0.0)


POLYESTER = """--------------------- MoorDyn Input File ------------------------------------
viscoelastic polyester line, harmonic fairlead (mooring_ros cross-check)
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam     Mass/m     EA         BA/-zeta    EI     Cd     Ca     CdAx    CaAx
(name)     (m)      (kg/m)     (N)        (N-s)       (N-m^2) (-)   (-)    (-)     (-)
poly       0.20     30.0       1.0e8|3.0e8  5.0e8|1.0e7  0.0   1.2    1.0    0.2     0.0
---------------------- POINTS --------------------------------
ID     Attachment  X        Y     Z        M     V       CdA   CA
(-)    (-)         (m)      (m)   (m)      (kg)  (m^3)   (m^2) (-)
1      Fixed       -400.0   0.0   -100.0   0     0       0     0
2      Coupled     0.0      0.0   -10.0    0     0       0     0
---------------------- LINES --------------------------------------
ID    LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(-)   (-)       (-)      (-)      (m)       (-)      (-)
1     poly      1        2        405.0      20       -
---------------------- OPTIONS -----------------------------------------
0.0005   dtM
rk4      tScheme
1025     rhoW
9.81     g
100      WtrDpth
3.0e6    kbot
3.0e5    cbot
0.0      TmaxIC
------------------------- need this line --------------------------------------
"""


@pytest.mark.slow
@pytest.mark.parametrize("ea_ba", [
    "1.0e8|3.0e8  5.0e8|1.0e7",
    # ElasticMod 3: EA_d = 2e8 + 50 T_mean, about 2.6e8 at the mean load (MoorDyn-C 2.7.2's
    # peak to peak 1.77e6 N; with a constant EA_d of 2e8 it is 1.40e6, of 2.62e8 1.68e6)
    "1.0e8|2.0e8|50  5.0e8|1.0e7",
])
def test_a_polyester_line_driven_at_its_fairlead_follows_moordyn_c(tmp_path, ea_ba):
    from support.moordyn_runner import run_moordyn_file
    path = tmp_path / "poly.dat"
    path.write_text(POLYESTER.replace("1.0e8|3.0e8  5.0e8|1.0e7", ea_ba))
    A, w = 2.0, 2.0 * math.pi / 10.0
    times = np.round(np.arange(0.0, 30.0 + 1e-9, 0.002), 9)

    def coupled(t):
        return (np.array([[A * math.sin(w * t), 0.0, -10.0]]),
                np.array([[A * w * math.cos(w * t), 0.0, 0.0]]))
    ref, _ = run_moordyn_file(path, coupled, times, 1)
    s = MooringSystem(config.load(path).overridden(dt=0.0))
    ours = [s.step(t, Pose.from_euler(0, 0, 0, 0, 0, 0), coupled=coupled(t)).fairlead_tension[0]
            for t in times[::25]]
    ours, ref = np.array(ours), ref[::25, 0]
    late = times[::25] >= 10.0
    assert ours[late].mean() == pytest.approx(ref[late].mean(), rel=0.01)
    assert np.ptp(ours[late]) == pytest.approx(np.ptp(ref[late]), rel=0.01)
    # from the start on (MoorDyn's TmaxIC 0: the whole stretch on the static branch; its
    # first row is before any force evaluation)
    assert np.max(np.abs(ours[1:] - ref[1:])) <= 0.01 * np.ptp(ref[late])
