"""Hostile inputs on the command line (issue 26, items 1-3, 6 and 13): each is refused with
exit 2 and one line ``mooring_ros: error: ...`` that names the field and the value, never a
traceback, and before anything big is allocated."""
import copy

import pytest
import yaml

from mooring_ros import cli
from support import CONFIG_DIR

ECN = yaml.safe_load((CONFIG_DIR / "ecn_conf1.yaml").read_text())
SHARED = yaml.safe_load((CONFIG_DIR / "shared_line.yaml").read_text())


def _set(d, path, value):
    keys = path.split(".")
    for k in keys[:-1]:
        d = d[int(k)] if isinstance(d, list) else d.setdefault(k, {})
    d[keys[-1]] = value


def _config(tmp_path, base, changes, name="c.yaml"):
    d = copy.deepcopy(base)
    for path, value in changes.items():
        _set(d, path, value)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(d))
    return p


def _refused(capsys, argv, *expect):
    """Run ``mooring_ros ARGV``: exit 2, one error line containing each of ``expect``."""
    try:
        rc = cli.main([str(a) for a in argv])
    except SystemExit as e:          # argparse's own refusal
        rc = e.code
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "Traceback" not in err
    lines = [ln for ln in err.splitlines() if "error:" in ln]
    assert len(lines) == 1, err
    for e in expect:
        assert e in lines[0], lines[0]
    return lines[0]


SIM = ["--duration", "0.1", "--quiet"]
JONSWAP = {"type": "jonswap", "hs": 1.0, "tp": 2.0}
REGULAR = {"type": "regular", "height": 0.1, "period": 2.0}


@pytest.mark.parametrize("changes,expect", [
    ({"line_types.din5685a_chain.diameter": 1e200}, ["diameter", "1e+200"]),
    ({"line_types.din5685a_chain.EA": 1e300}, ["EA", "1e+300"]),
    ({"line_types.din5685a_chain.mass_per_length": 1e300}, ["mass_per_length", "1e+300"]),
    ({"line_types.din5685a_chain.density": 1e300}, ["density", "1e+300"]),
    ({"line_types.din5685a_chain.Cdn": 1e300}, ["Cdn", "1e+300"]),
    ({"line_types.din5685a_chain.damping_ratio": 1e300}, ["damping_ratio", "1e+300"]),
    ({"lines.0.segments": 10**20}, ["lines[0].segments", "100000000000000000000"]),
    ({"lines.0.segments": 1e20}, ["lines[0].segments", "1e+20"]),
    ({"lines.0.length": 1e200}, ["lines[0].length", "1e+200"]),
    ({"lines.0.anchor": [-1e300, 0, -5]}, ["lines[0].anchor[0]", "-1e+300"]),
    ({"seabed.friction_stiffness": 1e300}, ["seabed.friction_stiffness", "1e+300"]),
    ({"seabed.stiffness": 1e300}, ["seabed.stiffness", "1e+300"]),
    ({"seabed.damping": 1e300}, ["seabed.damping", "1e+300"]),
    ({"seabed.friction_normal": 1e300}, ["seabed.friction_normal", "1e+300"]),
    ({"environment.depth": 1e300}, ["environment.depth", "1e+300"]),
    ({"environment.g": 1e300}, ["environment.g", "1e+300"]),
    ({"environment.rho_w": 1e300}, ["environment.rho_w", "1e+300"]),
    ({"environment.current": [1e300, 0, 0]}, ["environment.current[0]", "1e+300"]),
    ({"environment.waves": dict(JONSWAP, hs=1e300)}, ["environment.waves.hs", "1e+300"]),
    ({"environment.waves": dict(JONSWAP, tp=1e300)}, ["environment.waves.tp", "1e+300"]),
    ({"environment.waves": dict(JONSWAP, components=10**12)},
     ["environment.waves.components", "1000000000000"]),
    ({"environment.waves": dict(REGULAR, period=1e300)}, ["environment.waves.period", "1e+300"]),
    ({"environment.waves": dict(REGULAR, height=1e300)}, ["environment.waves.height", "1e+300"]),
    ({"environment.waves": dict(REGULAR, kinematics_dt=1e-300)},
     ["environment.waves.kinematics_dt", "1e-300"]),
    ({"initial_pose": [1e300, 0, 0, 0, 0, 0]}, ["initial_pose[0]", "1e+300"]),
    ({"solver.dt": 1e300}, ["solver.dt", "1e+300"]),
    ({"solver.threads": 10**12}, ["solver.threads", "1000000000000"]),
])
def test_config_values_outside_their_range(tmp_path, capsys, changes, expect):
    p = _config(tmp_path, ECN, changes)
    _refused(capsys, ["simulate", p, "--harmonic", "surge", "0.01", "2", *SIM, "--output",
                      tmp_path / "o.csv"], *expect)


@pytest.mark.parametrize("length", [1e200, -1e300])
def test_network_line_length(tmp_path, capsys, length):
    p = _config(tmp_path, SHARED, {"lines.4.length": length})
    _refused(capsys, ["statics", p], "lines[4].length", repr(length))


def test_point_mass_and_volume(tmp_path, capsys):
    d = yaml.safe_load((CONFIG_DIR / "chain_polyester_clump.yaml").read_text())
    i = next(k for k, pt in enumerate(d["points"]) if pt["type"] == "free")
    for key in ("mass", "volume", "CdA"):
        p = _config(tmp_path, d, {f"points.{i}.{key}": 1e300})
        _refused(capsys, ["statics", p], f"points[{i}].{key}", "1e+300")


def test_shipped_configs_are_inside_the_ranges():
    from mooring_ros.core import config
    for f in sorted(CONFIG_DIR.glob("*.yaml")):
        if f.name != "mooring_node.params.yaml":
            config.load(f)
    for f in sorted((CONFIG_DIR / "moordyn").glob("*.dat")):
        config.load(f)


@pytest.mark.parametrize("flag", ["--gravity", "--water-density", "--water-depth"])
@pytest.mark.parametrize("text", ["- a\n- b\n", "42\n", "just text\n"])
def test_config_not_a_mapping_with_environment_flags(tmp_path, capsys, flag, text):
    p = tmp_path / "c.yaml"
    p.write_text(text)
    _refused(capsys, ["simulate", p, flag, "9.8", *SIM, "--output", tmp_path / "o.csv"],
             "c.yaml", "mapping")


def test_duplicate_yaml_key_names_the_key_and_line(tmp_path, capsys):
    text = (CONFIG_DIR / "ecn_conf1.yaml").read_text().replace(
        "  depth: 5.0\n", "  depth: 5.0\n  depth: 50.0\n")
    p = tmp_path / "c.yaml"
    p.write_text(text)
    line = text.splitlines().index("  depth: 50.0") + 1
    _refused(capsys, ["statics", p], f"c.yaml:{line}", "duplicate key 'depth'")


def test_yaml_syntax_error_names_the_line(tmp_path, capsys):
    text = (CONFIG_DIR / "ecn_conf1.yaml").read_text().replace(
        "    EA: 3.4e5", "    EA: [3.4e5")
    p = tmp_path / "c.yaml"
    p.write_text(text)
    _refused(capsys, ["statics", p], "c.yaml:", "not valid YAML")


def test_range_error_of_a_yaml_file_names_the_line(tmp_path, capsys):
    text = (CONFIG_DIR / "ecn_conf1.yaml").read_text().replace(
        "diameter: 0.0034", "diameter: 1.0e200")
    p = tmp_path / "c.yaml"
    p.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "1.0e200" in s)
    _refused(capsys, ["statics", p], f"c.yaml:{line}", "diameter", "1.0e200")


@pytest.mark.parametrize("args,expect", [
    (["--duration", "1e300"], ["--duration", "1e+300"]),
    (["--duration", "10", "--output-dt", "1e-300"], ["rows", "memory"]),
    (["--duration", "1e9", "--output-dt", "1e-3"], ["rows", "memory"]),
    (["--duration", "1", "--dt", "1e-300"], ["--dt", "steps"]),
    (["--duration", "1e6", "--output-dt", "10", "--dt", "1e-9"], ["--dt", "steps"]),
])
def test_impossible_run_sizes(tmp_path, capsys, args, expect):
    _refused(capsys, ["simulate", "ecn_conf1", "--harmonic", "surge", "0.01", "2", "--quiet",
                      *args, "--output", tmp_path / "o.csv"], *expect)
    assert not (tmp_path / "o.csv").exists()


def test_solver_dt_tiny_is_refused_with_the_step_count(tmp_path, capsys):
    p = _config(tmp_path, ECN, {"solver.dt": 1e-300})
    _refused(capsys, ["simulate", p, "--harmonic", "surge", "0.01", "2", *SIM, "--output",
                      tmp_path / "o.csv"], "solver.dt", "steps")


def test_motion_file_spanning_1e300_s(tmp_path, capsys):
    m = tmp_path / "m.csv"
    m.write_text("time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1e300,0,0,0,0,0,0\n")
    _refused(capsys, ["simulate", "ecn_conf1", "--motion", m, "--quiet", "--output",
                      tmp_path / "o.csv"], "steps")


def test_two_billion_segments_refused_with_the_memory(tmp_path, capsys):
    p = _config(tmp_path, ECN, {"lines.0.segments": 2 * 10**9})
    msg = _refused(capsys, ["statics", p], "lines[0].segments", "2000000000")
    assert "GB" in msg or "<=" in msg


def test_total_size_refused_with_the_memory(tmp_path, capsys):
    d = copy.deepcopy(SHARED)
    for ln in d["lines"]:
        ln["segments"] = 3_000_000
    p = tmp_path / "c.yaml"
    p.write_text(yaml.safe_dump(d))
    _refused(capsys, ["statics", p], "nodes", "GB")


def test_a_large_system_is_accepted():
    from mooring_ros.core import config
    big = dict(ECN, lines=[dict(ECN["lines"][0], segments=100_000)])
    cfg = config.from_dict(copy.deepcopy(big))
    assert cfg.lines[0].segments == 100_000


@pytest.mark.parametrize("args,expect", [
    (["--pose", "1e300", "0", "0", "0", "0", "0"], ["--pose", "1e+300"]),
    (["--pose", "nan", "0", "0", "0", "0", "0"], ["--pose", "nan"]),
    (["--offsets", "nan"], ["--offsets", "nan"]),
    (["--offsets", "1e300"], ["--offsets", "1e+300"]),
    (["--offsets", "0", "inf"], ["--offsets", "inf"]),
])
def test_statics_pose_and_offsets(tmp_path, capsys, args, expect):
    _refused(capsys, ["statics", "ecn_conf1", *args, "--output", tmp_path / "s"], *expect)


def test_statics_refuses_the_poses_the_node_refuses(tmp_path, capsys):
    """Issue 26 item 10: 200 m of surge on OC4 stretched a chain 21 % (161 MN) with exit 0."""
    _refused(capsys, ["statics", "oc4_semisubmersible", "--pose", "200", "0", "0", "0", "0",
                      "0"], "--pose", "tears a line", "mooring_node")
    _refused(capsys, ["statics", "oc4_semisubmersible", "--pose", "0", "0", "50", "0", "0",
                      "0"], "--pose", "above the water")
    assert cli.main(["statics", "oc4_semisubmersible", "--pose", "200", "0", "0", "0", "0",
                     "0", "--no-tearing-check"]) == 0


def test_simulate_refuses_fairleads_lifted_out_of_the_water(tmp_path, capsys):
    """Issue 26 item 10: --harmonic pitch 1.5 20 (radians typed for degrees) lifted OC4's
    fairleads 40 m above the water with exit 0."""
    _refused(capsys, ["simulate", "oc4_semisubmersible", "--mode", "quasi-static",
                      "--harmonic", "pitch", "1.5", "20", "--duration", "5", "--quiet",
                      "--output", tmp_path / "o.csv"], "simulate: at t =")
