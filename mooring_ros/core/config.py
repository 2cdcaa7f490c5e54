"""The mooring config pipeline: a YAML mapping or file (or a MoorDyn file) to the model.

:func:`from_dict` validates a parsed YAML mapping into a :class:`~mooring_ros.core.model.
MooringConfig` (unknown keys and bad values raise :class:`ConfigError` naming the field and the
value, so a typo never silently falls back to a default; the defaults are the dataclasses');
:func:`load` reads a file (YAML, a MoorDyn input file told by its content, or a YAML overlay of
one); :func:`config_path` / :func:`load_config` / :func:`shipped_config` find the configs
shipped with the package. The model's names are re-exported here, so ``config.MooringConfig``,
``config.ConfigError`` and ``config.MODES`` read as before.
"""
from __future__ import annotations

import logging
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

from . import bathymetry, line_tables, moordyn_file, start_up, yaml_lines
from .model import (INTEGRATORS, MODES, MOORDYN_SEABED, POWER_LAW_EXPONENT,  # noqa: F401
                    RANGES, TEARING_STRAIN, WAVE_TYPES, Environment, Line, LineType, MooringConfig,
                    SEABED_CONTACT, Seabed, Solver, Waves, check_size, check_solver, count,
                    defaults, point_vector, pose_vector, quantity, time_step)
from .model import FRICTION_MODELS
from .network import DEFAULT_BODY, POINT_KINDS, Body, Failure, Point
from .schema import (REQUIRED, ConfigError, MooringInputError, boolean, choice,  # noqa: F401
                     integer, number, take, vector)

_log = logging.getLogger("mooring_ros.config")


def _seabed(value: Any, depth: float = 0.0, base_dir: Path | None = None) -> Seabed:
    """The ``seabed`` section: absent, MoorDyn's default seabed; ``none``, no seabed; else a
    mapping that gives its stiffness (``stiffness`` or ``stiffness_per_area``; 0: no seabed)
    and optionally its ``bathymetry`` (:mod:`.bathymetry`)."""
    if value is _ABSENT:
        return Seabed(**MOORDYN_SEABED)
    if isinstance(value, str) and value.strip().lower() == "none":
        return Seabed()
    if not isinstance(value, dict):
        raise ConfigError(f"seabed: expected a mapping or 'none' (no seabed), got {value!r}")
    s = take(value, "seabed", defaults(Seabed))
    bed = s.pop("bathymetry")
    if bed is not None:
        bed = bathymetry.from_config(bed, depth, base_dir)
    contact = choice(s.pop("contact"), "seabed.contact", SEABED_CONTACT)
    friction_model = choice(s.pop("friction_model"), "seabed.friction_model", FRICTION_MODELS)
    if "stiffness" not in value and "stiffness_per_area" not in value:
        raise ConfigError(f"seabed: gives no stiffness (keys {', '.join(value) or 'none'}): "
                          "give stiffness (Ksc per length, N/m^2) or stiffness_per_area "
                          "(MoorDyn's kBot, N/m^3), 0 or `seabed: none` for no seabed, or leave "
                          "the section out for MoorDyn's default seabed (kBot 3e6, cBot 3e5)")
    seabed = Seabed(**{k: quantity(v, f"seabed.{k}", "seabed.friction" if k in (
        "friction_tangential", "friction_normal") else f"seabed.{k}") for k, v in s.items()},
                    bathymetry=bed, contact=contact, friction_model=friction_model)
    if seabed.stiffness > 0.0 and seabed.stiffness_per_area > 0.0:
        raise ConfigError("seabed: give stiffness (per length) or stiffness_per_area, not both")
    if seabed.has_friction and not seabed.has_contact:
        raise ConfigError("seabed.stiffness: friction needs a contact stiffness > 0, got "
                          f"{seabed.stiffness!r}")
    if (friction_model == "moordyn" and seabed.has_friction
            and seabed.friction_tangential != seabed.friction_normal):
        raise ConfigError("seabed.friction_model: 'moordyn' has one friction coefficient (its "
                          "FrictionCoefficient); friction_tangential "
                          f"{seabed.friction_tangential!r} and friction_normal "
                          f"{seabed.friction_normal!r} differ")
    return seabed


_ABSENT = object()        # a section not given at all (not even empty)


def _line_type(name: str, d: dict, path: str, base_dir: Path | None = None) -> LineType:
    # damping_ratio and beta: None, not given (one of them at most)
    ea_table = None
    if isinstance(d, dict) and d.get("EA_table") is not None:
        ea_table = line_tables.from_config(d["EA_table"], f"{path}.EA_table", base_dir)
        if "EA" not in d:           # MoorDyn's: the table's last secant
            d = dict(d, EA=line_tables.last_secant(ea_table))
    f = take(d, path, defaults(LineType, LINE_TYPE_KEYS, damping_ratio=None, beta=None))
    if f["damping_ratio"] is not None and f["beta"] is not None:
        raise ConfigError(f"{path}: give damping_ratio or beta, not both")
    lt = LineType(
        name=name,
        mass_per_length=quantity(f["mass_per_length"], f"{path}.mass_per_length",
                                 "mass_per_length"),
        EA=quantity(f["EA"], f"{path}.EA", "EA"),
        diameter=quantity(f["diameter"], f"{path}.diameter", "diameter"),
        density=quantity(f["density"], f"{path}.density", "density"),
        Cdn=quantity(f["Cdn"], f"{path}.Cdn", "coefficient"),
        Cdt=quantity(f["Cdt"], f"{path}.Cdt", "coefficient"),
        Cmn=quantity(f["Cmn"], f"{path}.Cmn", "coefficient"),
        damping_ratio=(None if f["damping_ratio"] is None
                       else quantity(f["damping_ratio"], f"{path}.damping_ratio",
                                     "damping_ratio")),
        beta=None if f["beta"] is None else quantity(f["beta"], f"{path}.beta", "beta"),
        compression=boolean(f["compression"], f"{path}.compression"),
        mbl=None if f["mbl"] is None else number(f["mbl"], f"{path}.mbl", positive=True),
        grade=None if f["grade"] is None else choice(f["grade"], f"{path}.grade", CHAIN_GRADES),
        nominal_diameter=(None if f["nominal_diameter"] is None else
                          number(f["nominal_diameter"], f"{path}.nominal_diameter",
                                 positive=True)),
        EA_table=ea_table,
        BA_table=(None if f["BA_table"] is None else line_tables.from_config(
            f["BA_table"], f"{path}.BA_table", base_dir, damping=True)),
        EI=quantity(f["EI"], f"{path}.EI", "EI"),
        EA_d=number(f["EA_d"], f"{path}.EA_d", nonneg=True),
        BA_d=number(f["BA_d"], f"{path}.BA_d", nonneg=True),
        EA_d_beta=number(f["EA_d_beta"], f"{path}.EA_d_beta", nonneg=True),
    )
    if lt.EA_d and (lt.EA_d <= lt.EA or lt.EA_table is not None or lt.BA_table is not None):
        raise ConfigError(f"{path}.EA_d: the viscoelastic dynamic stiffness must exceed EA "
                          f"({lt.EA!r}) and takes no EA_table or BA_table, got {lt.EA_d!r}")
    if lt.BA_d and not lt.EA_d:
        raise ConfigError(f"{path}.BA_d: {lt.BA_d!r} needs a viscoelastic EA_d")
    if lt.EA_d_beta and not lt.EA_d:
        raise ConfigError(f"{path}.EA_d_beta: {lt.EA_d_beta!r} needs a viscoelastic EA_d")
    if lt.damping_ratio is None and lt.beta is None:
        lt = replace(lt, damping_ratio=0.0)
    return lt


LINE_TYPE_KEYS = ("mass_per_length", "EA", "diameter", "density", "Cdn", "Cdt", "Cmn",
                  "damping_ratio", "beta", "compression", "mbl", "grade", "nominal_diameter",
                  "EA_table", "BA_table", "EI", "EA_d", "BA_d", "EA_d_beta")
CHAIN_GRADES = ("R3", "R3S", "R4", "R4S", "R5")     # DNV-OS-E302 offshore mooring chain
_WAVE_KEYS = {
    "none": (),
    "regular": ("height", "period", "frequency", "direction", "phase"),
    "jonswap": ("hs", "tp", "gamma", "direction", "seed", "components", "frequency_range",
                "discretisation", "spreading"),
    "pierson_moskowitz": ("hs", "tp", "direction", "seed", "components", "frequency_range",
                          "discretisation", "spreading"),
    "record": ("file", "direction", "position", "max_frequency"),
    "components": ("table",),
}


def waves_from_dict(d: Any, depth: float, base_dir: Path | None) -> Waves:
    """Parse ``environment.waves`` (each type takes only its own keys)."""
    from . import waves as wv
    p = "environment.waves"
    if d is None:
        return Waves()
    if not isinstance(d, dict):
        raise ConfigError(f"{p}: expected a mapping, got {d!r}")
    kind = choice(d.get("type", "none"), f"{p}.type", WAVE_TYPES)
    common = defaults(Waves, ("type", "stretching", "kinematics_dt", "ramp"))
    f = take(d, p, dict(common, **{k: None for k in _WAVE_KEYS[kind]}))
    w: dict[str, Any] = {"type": kind,
                         "stretching": choice(f["stretching"], f"{p}.stretching",
                                              wv.STRETCHING),
                         "kinematics_dt": quantity(f["kinematics_dt"], f"{p}.kinematics_dt",
                                                   "kinematics_dt"),
                         "ramp": quantity(f["ramp"], f"{p}.ramp", "ramp")}
    if f.get("direction") is not None:
        w["direction"] = quantity(f["direction"], f"{p}.direction", "wave_angle")
    if kind == "regular":
        w["height"] = quantity(_need(f, "height", p), f"{p}.height", "wave_height")
        if (f["period"] is None) == (f["frequency"] is None):
            raise ConfigError(f"{p}: give period or frequency (one of them), got "
                              f"period={f['period']!r}, frequency={f['frequency']!r}")
        w["period"] = (quantity(f["period"], f"{p}.period", "wave_period", positive=True)
                       if f["period"] is not None else
                       1.0 / quantity(f["frequency"], f"{p}.frequency", "wave_frequency"))
        if f["phase"] is not None:
            w["phase"] = quantity(f["phase"], f"{p}.phase", "wave_angle")
    elif kind in wv.SPECTRA:
        w["hs"] = quantity(_need(f, "hs", p), f"{p}.hs", "wave_height", positive=True)
        w["tp"] = quantity(_need(f, "tp", p), f"{p}.tp", "wave_period")
        if f.get("gamma") is not None:
            w["gamma"] = quantity(f["gamma"], f"{p}.gamma", "gamma")
        for key in ("seed", "components"):
            if f[key] is not None:
                w[key] = count(f[key], f"{p}.{key}", key)
        if f["frequency_range"] is not None:
            lo_, hi_ = vector(f["frequency_range"], f"{p}.frequency_range", 2,
                              bound=RANGES["wave_frequency"][1], unit="Hz")
            if not 0.0 < lo_ < hi_:
                raise ConfigError(f"{p}.frequency_range: need 0 < low < high (Hz), got "
                                  f"{f['frequency_range']!r}")
            w["frequency_range"] = (lo_, hi_)
        if f["discretisation"] is not None:
            w["discretisation"] = choice(f["discretisation"], f"{p}.discretisation",
                                         wv.DISCRETISATIONS)
        if f["spreading"] is not None:
            w["spreading"] = quantity(f["spreading"], f"{p}.spreading", "spreading")
    elif kind == "record":
        name = _need(f, "file", p)
        if not isinstance(name, str) or not name:
            raise ConfigError(f"{p}.file: expected a CSV path, got {name!r}")
        path = Path(name)
        if not path.is_absolute() and base_dir is not None:
            path = base_dir / path
        try:
            t, eta = wv.read_record(path)
        except wv.WaveError as exc:
            raise ConfigError(f"{p}.{str(exc).removeprefix('waves.')}") from None
        w["file"], w["record"] = name, (tuple(map(float, t)), tuple(map(float, eta)))
        if f["position"] is not None:
            w["position"] = vector(f["position"], f"{p}.position", 2,
                                   bound=RANGES["position"][1], unit="m")
        if f["max_frequency"] is not None:
            w["max_frequency"] = quantity(f["max_frequency"], f"{p}.max_frequency",
                                          "wave_frequency")
    elif kind == "components":
        rows = _need(f, "table", p)
        if not isinstance(rows, (list, tuple)) or not rows:
            raise ConfigError(f"{p}.table: expected a list of [frequency, amplitude, direction, "
                              f"phase], got {rows!r}")
        table = tuple(vector(row, f"{p}.table[{i}]", 4) for i, row in enumerate(rows))
        for i, row in enumerate(table):
            if not (row[0] > 0.0 and row[1] >= 0.0):
                raise ConfigError(f"{p}.table[{i}]: frequency (Hz) must be > 0 and amplitude "
                                  f"(m) >= 0, got {list(row)!r}")
            for j, kind_ in enumerate(("wave_frequency", "wave_height", "wave_angle",
                                       "wave_angle")):
                quantity(row[j], f"{p}.table[{i}][{j}]", kind_)
        w["table"] = table
    return Waves(**w)


def _need(f: dict, key: str, path: str) -> Any:
    if f.get(key) is None:
        raise ConfigError(f"{path}.{key}: required field is missing")
    return f[key]


def _current(value: Any, depth: float) -> dict[str, Any]:
    """``environment.current``: [vx, vy, vz], {profile: [[z, vx, vy, vz], ...]} or
    {surface: [vx, vy, vz], exponent: p}."""
    p = "environment.current"
    bound = RANGES["current"][1]
    if isinstance(value, (list, tuple)):
        return {"current": vector(value, p, bound=bound, unit="m/s")}
    if not isinstance(value, dict):
        raise ConfigError(f"{p}: expected [vx, vy, vz] or a mapping, got {value!r}")
    if "profile" in value:
        take(value, p, {"profile": REQUIRED})
        rows = value["profile"]
        if not isinstance(rows, list) or not rows:
            raise ConfigError(f"{p}.profile: expected a list of [z, vx, vy, vz], got {rows!r}")
        table = tuple(vector(r, f"{p}.profile[{i}]", 4, bound=(None, bound, bound, bound),
                             unit=("m", "m/s", "m/s", "m/s")) for i, r in enumerate(rows))
        for i, r in enumerate(table):
            if not -depth - 1e-9 <= r[0] <= 0.0:
                raise ConfigError(f"{p}.profile[{i}][0]: z = {r[0]} is outside the water "
                                  f"column [{-depth}, 0]")
        zs = [r[0] for r in table]
        if len(set(zs)) != len(zs):
            raise ConfigError(f"{p}.profile: repeated z in {zs!r}")
        return {"current_profile": table}
    f = take(value, p, {"surface": REQUIRED, "exponent": POWER_LAW_EXPONENT})
    return {"current": vector(f["surface"], f"{p}.surface", bound=bound, unit="m/s"),
            "current_exponent": number(f["exponent"], f"{p}.exponent", positive=True)}


def from_dict(data: dict, source: str = "<dict>", base_dir: Path | None = None
              ) -> MooringConfig:
    """Build and validate a :class:`MooringConfig` from a parsed YAML mapping.

    Relative paths in it (a wave record) are relative to ``base_dir`` (the config file's
    folder when loaded from a file; else the working directory)."""
    top = take(data, source, {"name": REQUIRED,
                              "description": defaults(MooringConfig)["description"],
                              "environment": {}, "seabed": _ABSENT, "line_types": REQUIRED,
                              "lines": REQUIRED, "solver": {}, "initial_pose": None,
                              "bodies": None, "points": [], "failures": [], "outputs": [],
                              "output_dt": 0.0, "start_up": None})
    e = take(top["environment"], "environment",
             defaults(Environment, ("g", "rho_w", "depth", "current", "waves"), waves=None))
    depth = quantity(e["depth"], "environment.depth", "depth")
    env = Environment(g=quantity(e["g"], "environment.g", "g"),
                      rho_w=quantity(e["rho_w"], "environment.rho_w", "rho_w"),
                      depth=depth, waves=waves_from_dict(e["waves"], depth, base_dir),
                      **_current(e["current"], depth))
    seabed = _seabed(top["seabed"], depth, base_dir)
    bed = seabed.bathymetry if seabed.has_contact else None

    if not isinstance(top["line_types"], dict) or not top["line_types"]:
        raise ConfigError(f"line_types: expected a non-empty mapping, got {top['line_types']!r}")
    types = {str(k): _line_type(str(k), v, f"line_types.{k}", base_dir)
             for k, v in top["line_types"].items()}

    bodies = _bodies(top)
    body_names = {b.name for b in bodies}
    points = {}
    if not isinstance(top["points"], list):
        raise ConfigError(f"points: expected a list, got {top['points']!r}")
    for i, d in enumerate(top["points"]):
        pt = _point(d, f"points[{i}]", body_names, env, bed)
        if pt.name in points:
            raise ConfigError(f"points[{i}].name: duplicate point name {pt.name!r}")
        points[pt.name] = pt

    if not isinstance(top["lines"], list) or not top["lines"]:
        raise ConfigError(f"lines: expected a non-empty list, got {top['lines']!r}")
    lines = []
    names = set()
    first_body = bodies[0].name
    for i, d in enumerate(top["lines"]):
        p = f"lines[{i}]"
        f = take(d, p, defaults(Line, name=f"line{i + 1}", type=REQUIRED, end_a=None,
                                end_b=None))
        name = str(f["name"])
        if name in names:
            raise ConfigError(f"{p}.name: duplicate line name {name!r}")
        names.add(name)
        if f["type"] not in types:
            raise ConfigError(f"{p}.type: unknown line type {f['type']!r} "
                              f"(defined: {', '.join(types)})")
        seg = integer(f["segments"], f"{p}.segments", minimum=1)
        ends = []
        for coord, ref, kind in (("anchor", "end_a", "fixed"), ("fairlead", "end_b", "body")):
            if (f[coord] is None) == (f[ref] is None):
                raise ConfigError(f"{p}: give {coord} (coordinates) or {ref} (a point name), "
                                  "exactly one")
            if f[coord] is not None:
                pname = f"{name}.{coord}"
                pt = Point(pname, kind, point_vector(f[coord], f"{p}.{coord}"),
                           body=first_body if kind == "body" else "")
                if kind == "fixed":
                    _check_above_seabed(pt.position, f"{p}.anchor", env, bed)
                if pname in points:
                    raise ConfigError(f"{p}.{coord}: point name {pname!r} already defined")
                points[pname] = pt
            else:
                pname = str(f[ref])
                if pname not in points:
                    raise ConfigError(f"{p}.{ref}: unknown point {pname!r} "
                                      f"(defined: {', '.join(points) or 'none'})")
            ends.append(points[pname])
        a, b = ends
        if a.name == b.name:
            raise ConfigError(f"{p}: end_a and end_b are the same point {a.name!r}")
        classic = a.kind == "fixed" and b.kind == "body" and b.body == first_body
        lines.append(Line(name=name, type=types[f["type"]],
                          length=quantity(f["length"], f"{p}.length", "length"),
                          segments=seg, anchor=a.position if classic else None,
                          fairlead=b.position if classic else None, end_a=a.name,
                          end_b=b.name))
    check_size([ln.segments for ln in lines])
    used = {ln.end_a for ln in lines} | {ln.end_b for ln in lines}
    for pname in points:
        if pname not in used:
            raise ConfigError(f"points: point {pname!r} is not attached to any line")
    failures = _failures(top["failures"], points, lines)
    outputs = top["outputs"]
    if not isinstance(outputs, list) or not all(isinstance(o, str) for o in outputs):
        raise ConfigError(f"outputs: expected a list of MoorDyn channel names, got {outputs!r}")

    sv = take(top["solver"], "solver", defaults(Solver))
    solver = Solver(mode=sv["mode"], integrator=sv["integrator"],
                    dt=time_step(sv["dt"], "solver.dt"),
                    tolerance=number(sv["tolerance"], "solver.tolerance", nonneg=True),
                    static_friction=boolean(sv["static_friction"], "solver.static_friction"),
                    threads=count(sv["threads"], "solver.threads", "threads"))
    check_solver(solver, "solver")
    _check_spans(lines, points, bodies)
    return MooringConfig(name=str(top["name"]), description=str(top["description"]),
                         environment=env, seabed=seabed, line_types=types, lines=tuple(lines),
                         solver=solver, initial_pose=bodies[0].initial_pose,
                         bodies=bodies, points=tuple(points.values()), failures=failures,
                         outputs=tuple(o.upper() for o in outputs),
                         output_dt=number(top["output_dt"], "output_dt", nonneg=True),
                         start_up=start_up.parse(top["start_up"]))


def _check_spans(lines: list[Line], points: dict, bodies: tuple) -> None:
    """Refuse a line that cannot reach from one end to the other at the initial poses without
    stretching beyond the tearing check's strain (a taut tendon, slightly shorter than its
    span, is accepted). Lines with a free end are not checked: the statics place free points."""
    import numpy as np

    from .kinematics import Pose
    rot = {b.name: Pose.from_euler(*b.initial_pose) for b in bodies}

    def world(pt):
        if pt.kind == "body":
            pose = rot[pt.body]
            return np.asarray(pose.position) + pose.rotation() @ np.asarray(pt.position)
        return pt.position if pt.kind in ("fixed", "coupled") else None

    for i, ln in enumerate(lines):
        a, b = world(points[ln.end_a]), world(points[ln.end_b])
        if a is None or b is None:
            continue
        span = math.dist(a, b)
        if span > ln.length * (1.0 + TEARING_STRAIN):
            ends = ("its anchor to its fairlead at initial_pose" if ln.anchor is not None
                    else f"point {ln.end_a!r} to point {ln.end_b!r} at the initial poses")
            raise ConfigError(
                f"lines[{i}].length: line {ln.name!r} is {ln.length:g} m long, shorter than the "
                f"{span:.6g} m from {ends} (it would have to stretch "
                f"{100 * (span / ln.length - 1):.3g} %; at most {100 * TEARING_STRAIN:g} % is "
                "accepted)")


def _check_above_seabed(pos, path: str, env: Environment, bed=None) -> None:
    if bed is None:
        if pos[2] < -env.depth - 1e-9:
            raise ConfigError(f"{path}: z = {pos[2]} is below the seabed (z = {-env.depth})")
        return
    z = bed.z_at(pos[0], pos[1])
    if pos[2] < z - 1e-9 * max(1.0, abs(z)):
        raise ConfigError(f"{path}: z = {pos[2]} is below the seabed (z = {z:.6g} there, "
                          f"{bed.where})")


def _bodies(top: dict) -> tuple[Body, ...]:
    if top["bodies"] is None:
        pose = (top["initial_pose"] if top["initial_pose"] is not None
                else defaults(Body)["initial_pose"])
        return (Body(DEFAULT_BODY, pose_vector(pose, "initial_pose")),)
    if top["initial_pose"] is not None:
        raise ConfigError("initial_pose: with bodies, give each body's initial_pose instead")
    if not isinstance(top["bodies"], list) or not top["bodies"]:
        raise ConfigError(f"bodies: expected a non-empty list, got {top['bodies']!r}")
    out = []
    for i, d in enumerate(top["bodies"]):
        f = take(d, f"bodies[{i}]", defaults(Body))
        name = str(f["name"])
        if name in {b.name for b in out}:
            raise ConfigError(f"bodies[{i}].name: duplicate body name {name!r}")
        out.append(Body(name, pose_vector(f["initial_pose"], f"bodies[{i}].initial_pose")))
    return tuple(out)


def _point(d: dict, p: str, body_names: set, env: Environment, bed=None) -> Point:
    # the YAML's `type` is the model's `kind`; `body`: None, not given
    f = take(d, p, {("type" if k == "kind" else k): v
                    for k, v in defaults(Point, body=None).items()})
    kind = f["type"]
    if kind not in POINT_KINDS:
        raise ConfigError(f"{p}.type: must be one of {', '.join(POINT_KINDS)}, got {kind!r}")
    body = ""
    if kind == "body":
        if f["body"] not in body_names:
            raise ConfigError(f"{p}.body: unknown body {f['body']!r} "
                              f"(defined: {', '.join(sorted(body_names))})")
        body = str(f["body"])
    elif f["body"] is not None:
        raise ConfigError(f"{p}.body: only body points have a body, got {f['body']!r}")
    props = {k: quantity(f[k], f"{p}.{k}", "coefficient" if k == "Ca" else k)
             for k in ("mass", "volume", "CdA", "Ca")}
    if kind != "free":
        for k, v in props.items():
            if v != 0.0:
                raise ConfigError(f"{p}.{k}: only free points have {k}, got {v!r} on a "
                                  f"{kind} point")
    pos = point_vector(f["position"], f"{p}.position")
    if kind == "fixed":
        _check_above_seabed(pos, f"{p}.position", env, bed)
    return Point(str(f["name"]), kind, pos, body, **props)


def _failures(raw, points: dict, lines: list) -> tuple[Failure, ...]:
    if not isinstance(raw, list):
        raise ConfigError(f"failures: expected a list, got {raw!r}")
    out = []
    by_name = {ln.name: ln for ln in lines}
    for i, d in enumerate(raw):
        p = f"failures[{i}]"
        f = take(d, p, {"name": f"failure{i + 1}", "point": REQUIRED, "lines": REQUIRED,
                        "time": None, "tension": None})
        if f["point"] not in points:
            raise ConfigError(f"{p}.point: unknown point {f['point']!r}")
        if not isinstance(f["lines"], list) or not f["lines"]:
            raise ConfigError(f"{p}.lines: expected a non-empty list of line names, got "
                              f"{f['lines']!r}")
        for ln in f["lines"]:
            if ln not in by_name:
                raise ConfigError(f"{p}.lines: unknown line {ln!r}")
            if f["point"] not in (by_name[ln].end_a, by_name[ln].end_b):
                raise ConfigError(f"{p}.lines: line {ln!r} is not attached to point "
                                  f"{f['point']!r}")
        t = None if f["time"] is None else quantity(f["time"], f"{p}.time", "time")
        ten = None if f["tension"] is None else quantity(f["tension"], f"{p}.tension", "tension")
        if t is None and ten is None:
            raise ConfigError(f"{p}: give time and/or tension (it would never fail)")
        out.append(Failure(str(f["name"]), str(f["point"]), tuple(f["lines"]), t, ten))
    return tuple(out)


def load(path: str | Path, environment: dict | None = None) -> MooringConfig:
    """Load and validate a mooring YAML file or a MoorDyn v2 input file (told by content).

    ``environment`` (keys ``g``, ``rho_w``, ``depth``) supplies or overrides the values a
    MoorDyn file written for OpenFAST leaves to the glue code. A YAML file may also be an
    overlay: ``moordyn_file: PATH`` (relative to the YAML) with ``environment`` and ``solver``
    keys that complete or override the MoorDyn file's.
    """
    p = Path(path)
    try:
        text = p.read_bytes().decode("utf-8")
    except OSError as exc:
        raise ConfigError(f"config: cannot read {str(p)!r}: {exc.strerror}") from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(f"config: {str(p)!r} is not a UTF-8 text file (byte "
                          f"0x{exc.object[exc.start]:02x} at offset {exc.start}); a mooring "
                          "config is YAML (or MoorDyn) text") from None
    if moordyn_file.looks_like_moordyn(text):
        parsed = moordyn_file.parse(text, p.name, environment=environment, folder=p.parent)
        for w in parsed.warnings:
            _log.warning(w)
        return from_dict(parsed.config, source=p.name)
    try:
        data = yaml_lines.load(text)
    except yaml_lines.YamlError as exc:
        where = p.name if exc.line is None else f"{p.name}:{exc.line}"
        if str(exc).startswith("duplicate key"):
            raise ConfigError(f"{where}: {exc}") from None
        raise ConfigError(f"{where}: {str(p)!r} is not valid YAML: {exc}") from None
    try:
        if isinstance(data, dict) and "moordyn_file" in data:
            return from_dict(moordyn_file.overlay(data, p, environment), source=p.name,
                             base_dir=p.parent)
        if environment and isinstance(data, dict):
            lines, data = getattr(data, "lines", {}), yaml_lines.Mapping(data)
            data.lines = lines
            env = data.get("environment")
            env = take({} if env is None else env, "environment", {k: None for k in (
                env if isinstance(env, dict) else ())})
            data["environment"] = dict(env, **environment)
        return from_dict(data, source=p.name, base_dir=p.parent)
    except ConfigError as exc:
        raise _at_line(exc, data, p.name) from None


def _at_line(exc: ConfigError, data: Any, name: str) -> ConfigError:
    """``exc`` with ``NAME:LINE: `` before its message when its field is found in ``data``."""
    text = str(exc)
    field_ = getattr(exc, "field", None) or text.split(": ", 1)[0]
    line = yaml_lines.line_of(data, field_)
    if line is None:
        return exc
    out = type(exc)(f"{name}:{line}: {text}")
    for k in ("field", "value", "reason"):
        if hasattr(exc, k):
            setattr(out, k, getattr(exc, k))
    return out


def config_path(spec: str | Path) -> Path:
    """A config argument as a file path: a YAML path (``.yaml``/``.yml`` or an existing file),
    else the name of a shipped config (``oc4_semisubmersible``...)."""
    p = Path(spec)
    if p.suffix in (".yaml", ".yml") or p.exists():
        return p
    return shipped_config(str(spec))


def load_config(spec: str | Path, environment: dict | None = None) -> MooringConfig:
    """Load a config given as a path (YAML or MoorDyn) or as the name of a shipped config;
    ``environment`` as for :func:`load`."""
    return load(config_path(spec), environment=environment)


def shipped_dirs(sub: str = "") -> list[Path]:
    """The folders where the package's shipped ``config/<sub>`` files may be, in the order
    looked in: the source tree's, then an install's (pip or colcon:
    ``<prefix>/share/mooring_ros/config``)."""
    here = Path(__file__).resolve().parent.parent
    candidates = [here / "config", here.parent / "config"]
    prefix = here
    for _ in range(6):
        candidates.append(prefix / "share" / "mooring_ros" / "config")
        prefix = prefix.parent
    return [c / sub if sub else c for c in candidates]


def shipped_config(name: str) -> Path:
    """Path of a config shipped with the package (``config/<name>.yaml``)."""
    for c in shipped_dirs():
        f = c / f"{name}.yaml"
        if f.is_file():
            return f
    raise ConfigError(f"config: no shipped config named {name!r} (the shipped configs: "
                      f"{', '.join(shipped_names())}; or give a YAML or MoorDyn file's path)")


def shipped_names() -> list[str]:
    """The names of the shipped configs (``config/*.yaml`` but the node's parameter file),
    the networks among them, sorted."""
    names = {f.stem for c in shipped_dirs() if c.is_dir() for f in c.glob("*.yaml")}
    return sorted(names - {"mooring_node.params"})
