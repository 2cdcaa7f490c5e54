"""MoorDyn's seabed friction (``seabed.friction_model: moordyn``, core/seabed.py; Line.cpp as
docs/moordyn_internals.md section 3 gives it): a damper mu c_f on a resting node's horizontal
velocity, saturated at the Coulomb level mu F_sc, against that velocity. Closed forms on the
kernel's forces of a chain lying on the bed, the MoorDyn reader (FrictionCoefficient, FricDamp,
StatDynFricScale), the YAML checks and the export."""
import numpy as np
import pytest

from mooring_ros.core import config, moordyn_file
from mooring_ros.core.system import MooringSystem
from mooring_ros.io.moordyn_export import moordyn_text
from support import ROOT

DOUBLED = ROOT / "test" / "moordyn_cases" / "doubled_line.dat"
MU, C_F = 0.5, 100.0


def _lying_chain():
    """doubled_line.dat's chain with MoorDyn's friction (mu 0.5, FricDamp 100 N s/m), laid
    straight on the bed between its anchor and a fairlead on the bed 120 m away."""
    text = (DOUBLED.read_text().replace("20.0    0.0  -5.0", "120.0   0.0  -50.0")
            .replace("1e-5      threshIC", f"1e-5      threshIC\n{MU} FrictionCoefficient\n"
                     f"{C_F} FricDamp"))
    parsed = moordyn_file.parse(text, "lying.dat")
    return config.from_dict(parsed.config)


def test_moordyn_friction_is_saturated_damping_of_the_horizontal_velocity():
    cfg = _lying_chain()
    assert cfg.seabed.friction_model == "moordyn" and cfg.seabed.friction_damping == C_F
    lines = MooringSystem(cfg).lines
    r = np.zeros((41, 3))
    r[:, 0] = np.linspace(0.0, 120.0, 41)
    r[:, 2] = -50.0 - 0.002                     # 2 mm into the bed (MoorDyn's spring)
    inner = slice(1, 40)
    F_bed = 3e6 * 0.1 * 0.002 * 3.0             # kBot d (penetration) dL per inner node, N
    for speed in (1e-3, 0.5):                   # below and above the saturation (0.09 m/s)
        v = np.zeros_like(r)
        v[:, 0], v[:, 1] = 0.6 * speed, 0.8 * speed
        with_f = lines.forces(r, v)[0]
        without = lines.forces(r, v, friction=False)[0]
        f = (with_f - without)[inner]
        expect = min(MU * C_F * speed, MU * F_bed)
        np.testing.assert_allclose(f[:, 0], -0.6 * expect, rtol=1e-9)
        np.testing.assert_allclose(f[:, 1], -0.8 * expect, rtol=1e-9)
        np.testing.assert_allclose(f[:, 2], 0.0, atol=1e-12)
    zero = np.zeros_like(r)
    still = lines.forces(r, zero)[0] - lines.forces(r, zero, friction=False)[0]
    assert np.all(still == 0.0)                 # no springs, no force at rest


def test_reader_yaml_and_export_of_moordyn_friction(tmp_path):
    text = DOUBLED.read_text()
    with pytest.raises(moordyn_file.MoorDynFileError,
                       match=r"StatDynFricScale = 2: only MoorDyn's default 1"):
        moordyn_file.parse(text.replace("1.0       dtIC", "1.0 dtIC\n2 StatDynFricScale"),
                           "s.dat")
    plain = config.from_dict(moordyn_file.parse(
        text.replace("1.0       dtIC", "1.0 dtIC\n0.3 FrictionCoefficient"), "p.dat").config)
    assert plain.seabed.friction_model == "moordyn" and plain.seabed.friction_damping == 200.0
    exported = moordyn_text(_lying_chain())                  # (convert's MoorDyn file)
    assert "0.5 FrictionCoefficient\n100 FricDamp\n" in exported
    assert "friction forces differ" not in exported
    d = {"name": "f", "environment": {"depth": 50.0},
         "seabed": {"stiffness": 1e3, "friction_model": "moordyn", "friction_normal": 0.5,
                    "friction_tangential": 0.3},
         "line_types": {"c": {"mass_per_length": 10.0, "EA": 1e7, "diameter": 0.1}},
         "lines": [{"name": "l", "type": "c", "length": 60.0, "segments": 10,
                    "anchor": [-50.0, 0.0, -50.0], "fairlead": [0.0, 0.0, 0.0]}]}
    with pytest.raises(config.ConfigError, match=r"seabed.friction_model: 'moordyn' has one "
                                                 r"friction coefficient"):
        config.from_dict(d)
    d["seabed"]["friction_model"] = "coulomb"
    with pytest.raises(config.ConfigError, match=r"seabed.friction_model"):
        config.from_dict(d)


def _dragged_text():
    """doubled_line.dat as a 60 m chain lying on the bed, its end A a free point, pulled along
    its axis by its Vessel point; MoorDyn's friction mu 0.5 (FricDamp 200), no start-up, no
    axial added mass."""
    return (DOUBLED.read_text().replace("1    Fixed     0.0", "1    Free      0.0")
            .replace("20.0    0.0  -5.0", "60.0    0.0  -50.0")
            .replace("120.0     40", "60.0      20").replace("300       TmaxIC", "0 TmaxIC")
            .replace("LINE1N40T", "LINE1N20T").replace("1         ICgenDynamic\n", "")
            .replace("5         CdScaleIC\n1.0       dtIC\n", "")
            .replace("1e-5      threshIC", "0.5 FrictionCoefficient")
            .replace("0.4    0.5", "0.4    0.0"))          # (no axial added mass here)


@pytest.mark.slow
def test_dragged_chain_matches_moordyn(tmp_path):
    """MoorDyn-C 2.7.2 on the same file: a chain dragged along a flat bed at s = 2 cm/s, far
    below the saturation (mu F_sc / (mu c_f) = 13.5 m/s for this heavy chain): the pull is the
    damping mu c_f s of each of the 20 nodes that rest on the bed (19 inner ones, the free point
    and the dragged end half a segment each: 20 x 0.5 x 200 x 0.02 = 40 N, and the drag). The
    horizontal force on the dragged end node, averaged over 4-10 s (its axial waves ring
    about it), within 2 % of MoorDyn's: measured -42.319361 N both (7e-8)."""
    from mooring_ros.core.kinematics import Pose, Twist
    from support.moordyn_runner import quiet_stdout
    moordyn = pytest.importorskip("moordyn")
    path = tmp_path / "dragged.dat"
    path.write_text(_dragged_text())
    speed, times = 0.02, np.arange(0.0, 10.0 + 1e-9, 0.01)
    theirs = []
    with quiet_stdout():
        md = moordyn.Create(str(path))
        moordyn.SetVerbosity(md, moordyn.LEVEL_NONE)
        moordyn.Init(md, [60.0, 0.0, -50.0], [0.0, 0.0, 0.0])
        line = moordyn.GetLine(md, 1)
        for t0 in times[:-1]:
            moordyn.Step(md, [60.0 + speed * t0, 0.0, -50.0], [speed, 0.0, 0.0], float(t0), 0.01)
            theirs.append(moordyn.GetLineNodeForce(line, 20)[0])
        moordyn.Close(md)
    system = MooringSystem(config.load(path))
    ours = []
    for t in times:
        system.step(float(t), Pose.from_euler(speed * t, 0, 0, 0, 0, 0),
                    Twist(linear=np.array([speed, 0.0, 0.0])))
        ours.append(system.net_forces()[system.line_nodes(0).stop - 1][0])
    window = (times[1:] >= 4.0)
    mean_theirs = float(np.mean(np.array(theirs)[window]))
    mean_ours = float(np.mean(np.array(ours[1:])[window]))
    assert mean_theirs == pytest.approx(-40.0, rel=0.1)
    assert mean_ours == pytest.approx(mean_theirs, rel=0.02)
