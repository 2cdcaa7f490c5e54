"""The YAML schema: shipped configs carry the thesis' numbers; bad input names field and value."""
import copy
import math

import pytest
import yaml

from mooring_ros.core import config
from support import CONFIG_DIR, SHIPPED, load


@pytest.mark.parametrize("name", SHIPPED)
def test_shipped_configs_load(name):
    cfg = load(name)
    assert cfg.name == name
    assert cfg.lines


def test_ecn_values_from_tables_5_1_5_3_5_4():
    for name, d in (("ecn_conf1", 19.364), ("ecn_conf2", 19.872)):
        cfg = load(name)
        (ln,) = cfg.lines
        lt = ln.type
        assert ln.length == 21.0 and ln.segments == 30
        assert ln.anchor == (-d, 0.0, -5.0) and ln.fairlead == (0.0, 0.0, 0.0)
        assert (lt.mass_per_length, lt.rho_c, lt.EA, lt.diameter) == (0.069, 7850.0, 3.4e5, 0.0034)
        assert (lt.Cdn, lt.Cdt, lt.Cmn, lt.damping_ratio) == (1.4, 0.67, 1.0, 0.001)
        sb = cfg.seabed
        assert (sb.stiffness, sb.damping, sb.friction_tangential, sb.friction_normal) == \
            (20.0, 0.1, 0.5, 0.5)
        assert cfg.environment.depth == 5.0


@pytest.mark.parametrize("name,fair_depth,r_anchor,r_fair,length,segments", [
    ("oc4_semisubmersible", 14.0, 837.6, 40.868, 835.5, 80),
    ("umaine_spar", 70.0, 445.0, 5.2, 468.0, 45),
    ("umaine_tlp", 28.5, 30.0, 30.0, 171.399, 40)])
def test_platform_geometry_from_table_6_4(name, fair_depth, r_anchor, r_fair, length, segments):
    cfg = load(name)
    assert len(cfg.lines) == 3
    for ln in cfg.lines:
        assert math.isclose(math.hypot(*ln.anchor[:2]), r_anchor, rel_tol=1e-6)
        assert math.isclose(math.hypot(*ln.fairlead[:2]), r_fair, rel_tol=1e-6)
        assert ln.anchor[2] == -200.0 and ln.fairlead[2] == -fair_depth
        assert ln.length == length and ln.segments == segments
    angles = sorted(round(math.degrees(math.atan2(ln.anchor[1], ln.anchor[0])) % 360)
                    for ln in cfg.lines)
    assert angles == ([0, 120, 240] if name == "umaine_spar" else [60, 180, 300])


def _raw(name="ecn_conf1"):
    return yaml.safe_load((CONFIG_DIR / f"{name}.yaml").read_text())


@pytest.mark.parametrize("mutate,message", [
    (lambda d: d["line_types"]["din5685a_chain"].__setitem__("EA", -1.0),
     "line_types.din5685a_chain.EA: must be > 0, got -1.0"),
    (lambda d: d["line_types"]["din5685a_chain"].__setitem__("EA", "stiff"),
     "line_types.din5685a_chain.EA: expected a number, got 'stiff'"),
    (lambda d: d["lines"][0].__setitem__("segments", 0),
     "lines[0].segments: expected an integer >= 1, got 0"),
    (lambda d: d["lines"][0].__setitem__("type", "wire"),
     "lines[0].type: unknown line type 'wire'"),
    (lambda d: d["lines"][0].__setitem__("anchor", [0, 0]),
     "lines[0].anchor: expected a list of 3 numbers"),
    (lambda d: d["lines"][0].__setitem__("anchor", [0, 0, -9.0]),
     "lines[0].anchor: z = -9.0 is below the seabed"),
    (lambda d: d["seabed"].__setitem__("stifness", 3.0),
     "seabed.stifness: unknown key"),
    (lambda d: d.__setitem__("seabed", {"damping": 0.1}),
     "seabed: gives no stiffness (keys damping): give stiffness"),
    (lambda d: d.__setitem__("seabed", None),
     "seabed: expected a mapping or 'none' (no seabed), got None"),
    (lambda d: d.__setitem__("seabed", "soft"),
     "seabed: expected a mapping or 'none' (no seabed), got 'soft'"),
    (lambda d: d["solver"].__setitem__("integrator", "euler"),
     "solver.integrator: must be one of auto, central_difference, rkn, abm, rk4, generalized_alpha, got 'euler'"),
    (lambda d: d["environment"].__setitem__("depth", float("nan")),
     "environment.depth: must be finite"),
    (lambda d: d["lines"][0].update(end_a="nowhere") or d["lines"][0].pop("anchor"),
     "lines[0].end_a: unknown point 'nowhere'"),
    (lambda d: d["lines"][0].update(end_a="x"),
     "lines[0]: give anchor (coordinates) or end_a (a point name), exactly one"),
    (lambda d: d.pop("lines"), "lines: required field is missing"),
])
def test_bad_values_name_field_and_value(mutate, message):
    d = copy.deepcopy(_raw())
    mutate(d)
    with pytest.raises(config.ConfigError) as err:
        config.from_dict(d)
    assert message in str(err.value)


def test_seabed_section_absent_none_or_zero():
    """No section: MoorDyn's default seabed (kBot 3e6 Pa/m, cBot 3e5 Pa s/m per area, as the
    MoorDyn reader maps them), no friction; `seabed: none` and a stiffness of 0: no seabed."""
    d = _raw()
    d.pop("seabed")
    sb = config.from_dict(copy.deepcopy(d)).seabed
    assert (sb.stiffness, sb.damping, sb.stiffness_per_area, sb.damping_per_area) == \
        (0.0, 0.0, 3.0e6, 3.0e5)
    assert sb.has_contact and not sb.has_friction
    assert sb.stiffness_for(0.0766) == pytest.approx(2.2980e5)       # N/m^2 on OC4's chain
    for none in ("none", "None", {"stiffness": 0.0}, {"stiffness_per_area": 0}):
        sb = config.from_dict(dict(copy.deepcopy(d), seabed=none)).seabed
        assert not sb.has_contact and sb.stiffness_for(0.0766) == 0.0, none


def test_unreadable_and_invalid_files(tmp_path):
    with pytest.raises(config.ConfigError, match="cannot read"):
        config.load(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: [unclosed\n")
    with pytest.raises(config.ConfigError, match="not valid YAML"):
        config.load(bad)


def test_rayleigh_beta_from_damping_ratio():
    lt = load("ecn_conf1").lines[0].type
    l0 = 0.7
    omega = math.sqrt(lt.EA / lt.mass_per_length) / l0
    # beta = 2 zeta / omega (eq. 4.6 with the segment's axial mode)
    assert math.isclose(lt.rayleigh_beta(l0), 2 * 0.001 / omega, rel_tol=1e-12)


def test_a_line_shorter_than_its_span_is_refused_at_load_time(tmp_path, capsys):
    """OC4 line 1 at 500 m: the anchor is 818.2 m from the fairlead (Table 6.4 geometry)."""
    d = _raw("oc4_semisubmersible")
    d["lines"][0]["length"] = 500.0
    ln = d["lines"][0]
    span = math.dist(ln["anchor"], ln["fairlead"])           # initial_pose is zero
    assert span == pytest.approx(818.2, abs=0.1)
    with pytest.raises(config.ConfigError) as err:
        config.from_dict(d)
    msg = str(err.value)
    assert msg.startswith("lines[0].length: line 'line1' is 500 m long, shorter than the "
                          f"{span:.6g} m from its anchor to its fairlead")
    f = tmp_path / "short.yaml"
    f.write_text(yaml.safe_dump(d))
    from mooring_ros import cli
    assert cli.main(["simulate", str(f), "--duration", "1", "--harmonic", "surge", "1", "10",
                     "--output", str(tmp_path / "o.csv")]) == 2
    assert "lines[0].length: line 'line1' is 500 m long" in capsys.readouterr().err
    # a taut tendon slightly shorter than its span (TLP, Table 6.4) still loads
    tlp = load("umaine_tlp").lines[0]
    assert tlp.length < math.dist(tlp.anchor, tlp.fairlead) < tlp.length * 1.01


@pytest.mark.parametrize("where,key", [("solver", "static_friction"),
                                       ("line_types.din5685a_chain", "compression")])
@pytest.mark.parametrize("value", ["false", "true", 0, 1, "no"])
def test_booleans_are_strict(where, key, value):
    d = copy.deepcopy(_raw())
    node = d
    for part in where.split("."):
        node = node.setdefault(part, {})
    node[key] = value
    with pytest.raises(config.ConfigError) as err:
        config.from_dict(d)
    assert f"{where}.{key}: expected true or false, got {value!r}" in str(err.value)


def test_non_utf8_config_names_the_byte(tmp_path):
    f = tmp_path / "bin.yaml"
    f.write_bytes(b"\x00\x01\xffname")
    with pytest.raises(config.ConfigError, match="not a UTF-8 text file .byte 0xff at offset 2"):
        config.load(f)


def test_config_lookup_lives_in_the_core_and_nothing_imports_the_cli(tmp_path):
    """config_path/load_config (a path or a shipped name) are core.config's; no module of the
    package imports mooring_ros.cli (the old pipeline/node -> cli -> pipeline circle)."""
    import ast
    assert config.config_path("oc4_semisubmersible") == CONFIG_DIR / "oc4_semisubmersible.yaml"
    assert config.load_config("umaine_spar").name == "umaine_spar"
    own = tmp_path / "own.yaml"
    own.write_text((CONFIG_DIR / "ecn_conf2.yaml").read_text())
    assert config.config_path(str(own)) == own and config.load_config(own).name == "ecn_conf2"
    pkg = CONFIG_DIR.parent / "mooring_ros"
    for f in pkg.rglob("*.py"):
        if pkg / "cli" in f.parents:
            continue
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom):
                mod = node.module or ""
                assert not (mod == "cli" or mod.endswith(".cli") or mod == "mooring_ros.cli"
                            or (node.level and mod == "" and
                                any(a.name == "cli" for a in node.names))), f


def _readme_defaults():
    text = (CONFIG_DIR.parent / "docs" / "configuration.md").read_text()
    part = text[text.index("| key | default | unit | meaning of the default |"):]
    rows = {}
    for line in part.splitlines()[2:]:
        if not line.startswith("| `"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0].strip("`")] = cells[1]
    return rows


def test_every_config_default_is_in_the_readme_reference():
    """The configuration reference table (docs/configuration.md) against the loader: a config with only the required keys loads with
    the documented defaults, every documented 'required' key is required, and every field of
    the config's dataclasses has a row."""
    from dataclasses import fields
    rows = _readme_defaults()
    minimal = {"name": "m", "environment": {"depth": 100.0},
               "line_types": {"t": {"mass_per_length": 100.0, "EA": 1e9, "diameter": 0.1}},
               "lines": [{"type": "t", "length": 150.0, "anchor": [-120, 0, -100],
                          "fairlead": [0, 0, 0]}]}
    cfg = config.from_dict(copy.deepcopy(minimal))
    objects = {"environment": cfg.environment, "seabed": cfg.seabed, "solver": cfg.solver,
               "start_up": cfg.start_up, "line_types.<name>": cfg.line_types["t"], "lines[i]": cfg.lines[0], "": cfg}
    documented = set()
    for key, default in rows.items():
        prefix, _, leaf = key.rpartition(".")
        obj = objects[prefix]
        documented.add((prefix, leaf))
        if default.startswith("required"):
            d = copy.deepcopy(minimal)
            holder = {"": d, "environment": d["environment"], "lines[i]": d["lines"][0],
                      "line_types.<name>": d["line_types"]["t"]}[prefix]
            holder.pop(leaf)
            alternative = "or " in default      # anchor (or end_a): one of the two is required
            with pytest.raises(config.ConfigError,
                               match="exactly one" if alternative else "required field is missing"):
                config.from_dict(d)
            continue
        if not default.startswith("`") and default != "none":
            continue                            # described in words (bodies, points, ...)
        value = getattr(obj, leaf)
        if default == "`line<i+1>`":
            assert value == "line1"
        elif default == "none":
            assert value is None
        else:
            expect = yaml.safe_load(default.strip("`"))
            if isinstance(expect, list):
                assert list(value) == expect, key
            else:
                assert value == expect and type(value) is type(expect), key
    for prefix, obj in objects.items():
        for f in fields(obj):
            if (prefix, f.name) in {("line_types.<name>", "name"), ("", "environment"),
                                    ("", "seabed"), ("", "line_types"), ("", "lines"),
                                    ("", "solver"), ("", "start_up")}:
                continue
            assert (prefix, f.name) in documented, (prefix, f.name)
