"""Mooring configuration: dataclasses and a strict YAML loader.

Every value is SI (m, kg, s, N). Frames follow REP-103: world x forward, z up, the still water
level at z = 0 and the seabed at z = -depth. Fairleads are given in the platform body frame,
anchors in the world frame. Unknown keys and bad values raise :class:`ConfigError` naming the
field and the value, so a typo never silently falls back to a default.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .network import DEFAULT_BODY, POINT_KINDS, Body, Failure, Point

INTEGRATORS = ("central_difference", "rkn", "abm", "rk4")
MODES = ("dynamic", "quasi-static")
# MoorDyn's own seabed when its input file sets none (MoorDyn input file documentation, Options:
# kBot (3.0e6) Pa/m and cBot (3.0e5) Pa s/m, a pressure on the line's d l): the seabed of a config
# without a `seabed` section, per area as the MoorDyn-file reader maps kBot and cBot
MOORDYN_SEABED = {"stiffness_per_area": 3.0e6, "damping_per_area": 3.0e5}
TEARING_STRAIN = 0.05   # mooring_node's default breaking_strain (its tearing check), and simulate's
_log = logging.getLogger("mooring_ros.config")


class ConfigError(ValueError):
    """A configuration field is missing, unknown or out of range."""


WAVE_TYPES = ("none", "regular", "jonswap", "pierson_moskowitz", "record", "components")


@dataclass(frozen=True)
class Waves:
    """Sea state (``environment.waves``); see :mod:`mooring_ros.core.waves`. Angles in
    degrees (direction of travel from +x), frequencies in Hz."""

    type: str = "none"
    height: float = 0.0             # regular: H, m
    period: float = 0.0             # regular: T, s
    direction: float = 0.0          # deg, toward which the waves travel
    phase: float = 0.0              # regular: deg
    hs: float = 0.0                 # spectra: significant wave height, m
    tp: float = 0.0                 # spectra: peak period, s
    gamma: float = 3.3              # JONSWAP peak enhancement
    seed: int = 0
    components: int = 200
    frequency_range: tuple[float, float] | None = None   # Hz; None: [0.5, 4] / tp
    discretisation: str = "equal_frequency"
    spreading: float = 0.0          # cos^n exponent; 0: long-crested
    file: str = ""                  # record: CSV time,elevation as written in the config
    record: tuple = ()              # record: (times, elevations), read at load
    position: tuple[float, float] = (0.0, 0.0)   # record: where it was measured, m
    max_frequency: float = 0.0      # record: drop components above (Hz); 0: keep all
    table: tuple = ()               # components: rows (f Hz, amplitude m, dir deg, phase deg)
    stretching: str = "wheeler"
    kinematics_dt: float = 0.2      # s between kinematics evaluations (Hermite in between)
    ramp: float = 0.0               # s of smooth start of the sea


@dataclass(frozen=True)
class Environment:
    g: float = 9.81
    rho_w: float = 1025.0
    depth: float = 200.0
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)   # uniform, or the power law's surface
    current_profile: tuple[tuple[float, float, float, float], ...] = ()   # rows z, vx, vy, vz
    current_exponent: float = 0.0   # power law u_s ((z + h) / h)^p; 0: uniform
    waves: Waves = field(default_factory=Waves)

    def sea(self):
        """The :class:`~mooring_ros.core.waves.Sea` of this environment."""
        from . import waves as wv
        w = self.waves
        if w.type == "regular":
            comps = wv.regular(w.height, w.period, w.direction, w.phase)
        elif w.type in wv.SPECTRA:
            comps = wv.irregular(w.type, w.hs, w.tp, w.gamma, w.direction, w.seed,
                                 w.components, w.frequency_range, w.discretisation,
                                 w.spreading)
        elif w.type == "record":
            comps = wv.from_record(np.asarray(w.record[0]), np.asarray(w.record[1]),
                                   self.depth, self.g, w.direction, w.position,
                                   w.max_frequency or None)
        elif w.type == "components":
            comps = wv.from_table(w.table)
        else:
            comps = wv.Components.none()
        if self.current_profile:
            prof = np.array(self.current_profile)
            current = wv.CurrentProfile(prof[:, 0], prof[:, 1:])
        elif self.current_exponent > 0.0:
            current = wv.CurrentProfile.power_law(self.current, self.current_exponent,
                                                  self.depth)
        else:
            current = wv.CurrentProfile.uniform(self.current)
        return wv.Sea(comps, self.depth, self.g, w.stretching, current, w.ramp)


@dataclass(frozen=True)
class Seabed:
    """Seabed contact (thesis 4.80-4.82) and friction (4.83-4.86), per unit line length."""

    stiffness: float = 0.0          # Ksc, N/m^2
    damping: float = 0.0            # Dsc, N s/m^2
    friction_tangential: float = 0.0  # Cft
    friction_normal: float = 0.0       # Cfn
    friction_stiffness: float = 0.0    # Kf of the stick springs, N/m^2 (0: 100 * Ksc)
    stiffness_per_area: float = 0.0    # MoorDyn's kBot, Pa/m: Ksc = kBot D of each line type
    damping_per_area: float = 0.0      # MoorDyn's cBot, Pa s/m: Dsc = cBot D

    def stiffness_for(self, diameter: float) -> float:
        """Ksc (N/m^2) of a line of hydrodynamic diameter ``diameter``."""
        return self.stiffness + self.stiffness_per_area * diameter

    def damping_for(self, diameter: float) -> float:
        """Dsc (N s/m^2) of a line of hydrodynamic diameter ``diameter``."""
        return self.damping + self.damping_per_area * diameter

    @property
    def has_contact(self) -> bool:
        return self.stiffness > 0.0 or self.stiffness_per_area > 0.0

    @property
    def has_friction(self) -> bool:
        return self.friction_tangential > 0.0 or self.friction_normal > 0.0

    @property
    def stick_stiffness(self) -> float:
        return self.friction_stiffness if self.friction_stiffness > 0.0 else 100.0 * self.stiffness


@dataclass(frozen=True)
class LineType:
    """Cross-section properties of a line (thesis 4.5-4.11)."""

    name: str
    mass_per_length: float          # gamma, kg/m in air
    EA: float                       # N
    diameter: float                 # hydrodynamic diameter D, m
    density: float = 0.0            # rho_c, kg/m^3; 0: gamma / (pi D^2 / 4)
    Cdn: float = 1.2
    Cdt: float = 0.0
    Cmn: float = 1.0
    damping_ratio: float | None = 0.0   # structural damping, fraction of critical (segment mode)
    beta: float | None = None           # or the Rayleigh coefficient of eq. 4.6, s
    compression: bool = False        # chain carries no compression: EA acts only when stretched

    @property
    def rho_c(self) -> float:
        if self.density > 0.0:
            return self.density
        return self.mass_per_length / (math.pi * self.diameter ** 2 / 4.0)

    def submerged_mass_per_length(self, rho_w: float) -> float:
        """gamma_r of eq. 4.8."""
        return (self.rho_c - rho_w) / self.rho_c * self.mass_per_length

    def rayleigh_beta(self, segment_length: float) -> float:
        """beta of eq. 4.6; from a damping ratio, zeta of the segment's axial mode.

        A segment of stiffness EA/l on a node of mass gamma*l has omega = sqrt(EA/gamma)/l, and
        beta = 2 zeta / omega.
        """
        if self.beta is not None:
            return self.beta
        omega = math.sqrt(self.EA / self.mass_per_length) / segment_length
        return 2.0 * (self.damping_ratio or 0.0) / omega


@dataclass(frozen=True)
class Line:
    """A line from point ``end_a`` to point ``end_b`` (see :mod:`mooring_ros.core.network`).

    ``anchor`` and ``fairlead`` are the coordinates of a classic line (end A fixed, in the world
    frame; end B on a body, in its frame); None for other lines of a network.
    """

    name: str
    type: LineType
    length: float                   # unstretched, m
    segments: int
    anchor: tuple[float, float, float] | None = None     # world frame, m
    fairlead: tuple[float, float, float] | None = None   # platform body frame, m
    end_a: str = ""
    end_b: str = ""


@dataclass(frozen=True)
class Solver:
    mode: str = "dynamic"
    integrator: str = "rk4"
    dt: float = 0.0                 # internal time step, s; 0: chosen by tolerance
    tolerance: float = 1e-3         # relative accuracy of the fairlead tensions (0: off)
    static_friction: bool = True    # statics: seabed friction on the laid part (FAST catenary CB)
    threads: int = 0                # lines' forces: 0 auto, 1 one thread, N lines in parallel


@dataclass(frozen=True)
class MooringConfig:
    name: str
    environment: Environment
    seabed: Seabed
    line_types: dict[str, LineType]
    lines: tuple[Line, ...]
    solver: Solver = field(default_factory=Solver)
    initial_pose: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # x y z roll pitch yaw
    description: str = ""
    bodies: tuple[Body, ...] = ()
    points: tuple[Point, ...] = ()
    failures: tuple[Failure, ...] = ()
    outputs: tuple[str, ...] = ()    # MoorDyn OUTPUTS channels (simulate --channels)

    @cached_property
    def is_network(self) -> bool:
        """True unless every line is a classic one (fixed end A, end B on the one body)."""
        return (len(self.bodies) > 1 or bool(self.failures)
                or any(ln.anchor is None or ln.fairlead is None for ln in self.lines))

    def point(self, name: str) -> Point:
        for p in self.points:
            if p.name == name:
                return p
        raise KeyError(name)

    def with_solver(self, **changes: Any) -> "MooringConfig":
        solver = replace(self.solver, **changes)
        _check_solver(solver, "solver")
        return replace(self, solver=solver)

    def with_segments(self, segments: int) -> "MooringConfig":
        return replace(self, lines=tuple(replace(ln, segments=segments) for ln in self.lines))

    def with_environment(self, **changes: Any) -> "MooringConfig":
        return replace(self, environment=replace(self.environment, **changes))

    def with_seabed(self, **changes: Any) -> "MooringConfig":
        return replace(self, seabed=replace(self.seabed, **changes))

    def with_line_type(self, name: str, **changes: Any) -> "MooringConfig":
        lt = replace(self.line_types[name], **changes)
        types = dict(self.line_types, **{name: lt})
        lines = tuple(replace(ln, type=lt) if ln.type.name == name else ln for ln in self.lines)
        return replace(self, line_types=types, lines=lines)


# --------------------------------------------------------------------------- loading

def _seabed(value: Any) -> Seabed:
    """The ``seabed`` section: absent, MoorDyn's default seabed; ``none``, no seabed; else a
    mapping that gives its stiffness (``stiffness`` or ``stiffness_per_area``; 0: no seabed)."""
    if value is _ABSENT:
        return Seabed(**MOORDYN_SEABED)
    if isinstance(value, str) and value.strip().lower() == "none":
        return Seabed()
    if not isinstance(value, dict):
        raise ConfigError(f"seabed: expected a mapping or 'none' (no seabed), got {value!r}")
    s = _take(value, "seabed", {"stiffness": 0.0, "damping": 0.0,
                                "friction_tangential": 0.0, "friction_normal": 0.0,
                                "friction_stiffness": 0.0, "stiffness_per_area": 0.0,
                                "damping_per_area": 0.0})
    if "stiffness" not in value and "stiffness_per_area" not in value:
        raise ConfigError(f"seabed: gives no stiffness (keys {', '.join(value) or 'none'}): "
                          "give stiffness (Ksc per length, N/m^2) or stiffness_per_area "
                          "(MoorDyn's kBot, N/m^3), 0 or `seabed: none` for no seabed, or leave "
                          "the section out for MoorDyn's default seabed (kBot 3e6, cBot 3e5)")
    seabed = Seabed(**{k: _num(v, f"seabed.{k}", nonneg=True) for k, v in s.items()})
    if seabed.stiffness > 0.0 and seabed.stiffness_per_area > 0.0:
        raise ConfigError("seabed: give stiffness (per length) or stiffness_per_area, not both")
    if seabed.has_friction and not seabed.has_contact:
        raise ConfigError("seabed.stiffness: friction needs a contact stiffness > 0, got "
                          f"{seabed.stiffness!r}")
    return seabed


def _take(d: dict, path: str, allowed: dict[str, Any]) -> dict[str, Any]:
    """Check that ``d`` is a mapping with only ``allowed`` keys; return it with defaults."""
    if not isinstance(d, dict):
        raise ConfigError(f"{path}: expected a mapping, got {d!r}")
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        raise ConfigError(f"{path}.{unknown[0]}: unknown key (allowed: {', '.join(allowed)})")
    out = {}
    for key, default in allowed.items():
        if key in d:
            out[key] = d[key]
        elif default is _REQUIRED:
            raise ConfigError(f"{path}.{key}: required field is missing")
        else:
            out[key] = default
    return out


_REQUIRED = object()
_ABSENT = object()        # a section not given at all (not even empty)


def _num(value: Any, path: str, *, positive: bool = False, nonneg: bool = False) -> float:
    if isinstance(value, str):   # PyYAML reads 3.4e5 (no dot) as a string; accept it
        try:
            value = float(value)
        except ValueError:
            raise ConfigError(f"{path}: expected a number, got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{path}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ConfigError(f"{path}: must be finite, got {value!r}")
    if positive and v <= 0.0:
        raise ConfigError(f"{path}: must be > 0, got {value!r}")
    if nonneg and v < 0.0:
        raise ConfigError(f"{path}: must be >= 0, got {value!r}")
    return v


def _bool(value: Any, path: str) -> bool:
    """Only YAML true/false: a string such as "false" is refused, never read as true."""
    if not isinstance(value, bool):
        raise ConfigError(f"{path}: expected true or false, got {value!r}")
    return value


def _vec(value: Any, path: str, n: int = 3) -> tuple[float, ...]:
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise ConfigError(f"{path}: expected a list of {n} numbers, got {value!r}")
    return tuple(_num(v, f"{path}[{i}]") for i, v in enumerate(value))


def _check_solver(s: Solver, path: str) -> None:
    if s.mode not in MODES:
        raise ConfigError(f"{path}.mode: must be one of {', '.join(MODES)}, got {s.mode!r}")
    if s.integrator not in INTEGRATORS:
        raise ConfigError(
            f"{path}.integrator: must be one of {', '.join(INTEGRATORS)}, got {s.integrator!r}")
    _num(s.dt, f"{path}.dt", nonneg=True)
    tol = _num(s.tolerance, f"{path}.tolerance", nonneg=True)
    _int(s.threads, f"{path}.threads", 0)
    if tol >= 0.5:
        raise ConfigError(f"{path}.tolerance: a relative accuracy below 0.5 (e.g. 1e-3), got "
                          f"{tol!r}")


def _line_type(name: str, d: dict, path: str) -> LineType:
    f = _take(d, path, {"mass_per_length": _REQUIRED, "EA": _REQUIRED, "diameter": _REQUIRED,
                        "density": 0.0, "Cdn": 1.2, "Cdt": 0.0, "Cmn": 1.0,
                        "damping_ratio": None, "beta": None, "compression": False})
    if f["damping_ratio"] is not None and f["beta"] is not None:
        raise ConfigError(f"{path}: give damping_ratio or beta, not both")
    lt = LineType(
        name=name,
        mass_per_length=_num(f["mass_per_length"], f"{path}.mass_per_length", positive=True),
        EA=_num(f["EA"], f"{path}.EA", positive=True),
        diameter=_num(f["diameter"], f"{path}.diameter", positive=True),
        density=_num(f["density"], f"{path}.density", nonneg=True),
        Cdn=_num(f["Cdn"], f"{path}.Cdn", nonneg=True),
        Cdt=_num(f["Cdt"], f"{path}.Cdt", nonneg=True),
        Cmn=_num(f["Cmn"], f"{path}.Cmn", nonneg=True),
        damping_ratio=(None if f["damping_ratio"] is None
                       else _num(f["damping_ratio"], f"{path}.damping_ratio", nonneg=True)),
        beta=None if f["beta"] is None else _num(f["beta"], f"{path}.beta", nonneg=True),
        compression=_bool(f["compression"], f"{path}.compression"),
    )
    if lt.damping_ratio is None and lt.beta is None:
        lt = replace(lt, damping_ratio=0.0)
    return lt


def _int(value: Any, path: str, lo: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < lo:
        raise ConfigError(f"{path}: expected an integer >= {lo}, got {value!r}")
    return int(value)


def _choice(value: Any, path: str, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise ConfigError(f"{path}: must be one of {', '.join(choices)}, got {value!r}")
    return value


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


def _waves(d: Any, depth: float, base_dir: Path | None) -> Waves:
    """Parse ``environment.waves`` (each type takes only its own keys)."""
    from . import waves as wv
    p = "environment.waves"
    if d is None:
        return Waves()
    if not isinstance(d, dict):
        raise ConfigError(f"{p}: expected a mapping, got {d!r}")
    kind = _choice(d.get("type", "none"), f"{p}.type", WAVE_TYPES)
    common = {"type": "none", "stretching": "wheeler", "kinematics_dt": 0.2, "ramp": 0.0}
    f = _take(d, p, dict(common, **{k: None for k in _WAVE_KEYS[kind]}))
    w: dict[str, Any] = {"type": kind,
                         "stretching": _choice(f["stretching"], f"{p}.stretching",
                                               wv.STRETCHING),
                         "kinematics_dt": _num(f["kinematics_dt"], f"{p}.kinematics_dt",
                                               positive=True),
                         "ramp": _num(f["ramp"], f"{p}.ramp", nonneg=True)}
    if f.get("direction") is not None:
        w["direction"] = _num(f["direction"], f"{p}.direction")
    if kind == "regular":
        w["height"] = _num(_need(f, "height", p), f"{p}.height", nonneg=True)
        if (f["period"] is None) == (f["frequency"] is None):
            raise ConfigError(f"{p}: give period or frequency (one of them), got "
                              f"period={f['period']!r}, frequency={f['frequency']!r}")
        w["period"] = (_num(f["period"], f"{p}.period", positive=True) if f["period"] is not None
                       else 1.0 / _num(f["frequency"], f"{p}.frequency", positive=True))
        if f["phase"] is not None:
            w["phase"] = _num(f["phase"], f"{p}.phase")
    elif kind in wv.SPECTRA:
        w["hs"] = _num(_need(f, "hs", p), f"{p}.hs", positive=True)
        w["tp"] = _num(_need(f, "tp", p), f"{p}.tp", positive=True)
        if f.get("gamma") is not None:
            w["gamma"] = _num(f["gamma"], f"{p}.gamma")
            if w["gamma"] < 1.0:
                raise ConfigError(f"{p}.gamma: must be >= 1, got {f['gamma']!r}")
        for key, lo in (("seed", 0), ("components", 1)):
            if f[key] is not None:
                w[key] = _int(f[key], f"{p}.{key}", lo)
        if f["frequency_range"] is not None:
            lo_, hi_ = _vec(f["frequency_range"], f"{p}.frequency_range", 2)
            if not 0.0 < lo_ < hi_:
                raise ConfigError(f"{p}.frequency_range: need 0 < low < high (Hz), got "
                                  f"{f['frequency_range']!r}")
            w["frequency_range"] = (lo_, hi_)
        if f["discretisation"] is not None:
            w["discretisation"] = _choice(f["discretisation"], f"{p}.discretisation",
                                          wv.DISCRETISATIONS)
        if f["spreading"] is not None:
            w["spreading"] = _num(f["spreading"], f"{p}.spreading", nonneg=True)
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
            w["position"] = _vec(f["position"], f"{p}.position", 2)
        if f["max_frequency"] is not None:
            w["max_frequency"] = _num(f["max_frequency"], f"{p}.max_frequency", positive=True)
    elif kind == "components":
        rows = _need(f, "table", p)
        if not isinstance(rows, (list, tuple)) or not rows:
            raise ConfigError(f"{p}.table: expected a list of [frequency, amplitude, direction, "
                              f"phase], got {rows!r}")
        table = tuple(_vec(row, f"{p}.table[{i}]", 4) for i, row in enumerate(rows))
        for i, row in enumerate(table):
            if not (row[0] > 0.0 and row[1] >= 0.0):
                raise ConfigError(f"{p}.table[{i}]: frequency (Hz) must be > 0 and amplitude "
                                  f"(m) >= 0, got {list(row)!r}")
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
    if isinstance(value, (list, tuple)):
        return {"current": _vec(value, p)}
    if not isinstance(value, dict):
        raise ConfigError(f"{p}: expected [vx, vy, vz] or a mapping, got {value!r}")
    if "profile" in value:
        _take(value, p, {"profile": _REQUIRED})
        rows = value["profile"]
        if not isinstance(rows, list) or not rows:
            raise ConfigError(f"{p}.profile: expected a list of [z, vx, vy, vz], got {rows!r}")
        table = tuple(_vec(r, f"{p}.profile[{i}]", 4) for i, r in enumerate(rows))
        for i, r in enumerate(table):
            if not -depth - 1e-9 <= r[0] <= 0.0:
                raise ConfigError(f"{p}.profile[{i}][0]: z = {r[0]} is outside the water "
                                  f"column [{-depth}, 0]")
        zs = [r[0] for r in table]
        if len(set(zs)) != len(zs):
            raise ConfigError(f"{p}.profile: repeated z in {zs!r}")
        return {"current_profile": table}
    f = _take(value, p, {"surface": _REQUIRED, "exponent": 1.0 / 7.0})
    return {"current": _vec(f["surface"], f"{p}.surface"),
            "current_exponent": _num(f["exponent"], f"{p}.exponent", positive=True)}


def from_dict(data: dict, source: str = "<dict>", base_dir: Path | None = None
              ) -> MooringConfig:
    """Build and validate a :class:`MooringConfig` from a parsed YAML mapping.

    Relative paths in it (a wave record) are relative to ``base_dir`` (the config file's
    folder when loaded from a file; else the working directory)."""
    top = _take(data, source, {"name": _REQUIRED, "description": "", "environment": {},
                               "seabed": _ABSENT, "line_types": _REQUIRED, "lines": _REQUIRED,
                               "solver": {}, "initial_pose": None, "bodies": None,
                               "points": [], "failures": [], "outputs": []})
    e = _take(top["environment"], "environment",
              {"g": 9.81, "rho_w": 1025.0, "depth": _REQUIRED, "current": [0, 0, 0],
               "waves": None})
    depth = _num(e["depth"], "environment.depth", positive=True)
    env = Environment(g=_num(e["g"], "environment.g", positive=True),
                      rho_w=_num(e["rho_w"], "environment.rho_w", nonneg=True),
                      depth=depth, waves=_waves(e["waves"], depth, base_dir),
                      **_current(e["current"], depth))
    seabed = _seabed(top["seabed"])

    if not isinstance(top["line_types"], dict) or not top["line_types"]:
        raise ConfigError(f"line_types: expected a non-empty mapping, got {top['line_types']!r}")
    types = {str(k): _line_type(str(k), v, f"line_types.{k}") for k, v in top["line_types"].items()}

    bodies = _bodies(top)
    body_names = {b.name for b in bodies}
    points = {}
    if not isinstance(top["points"], list):
        raise ConfigError(f"points: expected a list, got {top['points']!r}")
    for i, d in enumerate(top["points"]):
        pt = _point(d, f"points[{i}]", body_names, env)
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
        f = _take(d, p, {"name": f"line{i + 1}", "type": _REQUIRED, "length": _REQUIRED,
                         "segments": 20, "anchor": None, "fairlead": None, "end_a": None,
                         "end_b": None})
        name = str(f["name"])
        if name in names:
            raise ConfigError(f"{p}.name: duplicate line name {name!r}")
        names.add(name)
        if f["type"] not in types:
            raise ConfigError(f"{p}.type: unknown line type {f['type']!r} "
                              f"(defined: {', '.join(types)})")
        seg = f["segments"]
        if isinstance(seg, bool) or not isinstance(seg, int) or seg < 1:
            raise ConfigError(f"{p}.segments: expected an integer >= 1, got {seg!r}")
        ends = []
        for coord, ref, kind in (("anchor", "end_a", "fixed"), ("fairlead", "end_b", "body")):
            if (f[coord] is None) == (f[ref] is None):
                raise ConfigError(f"{p}: give {coord} (coordinates) or {ref} (a point name), "
                                  "exactly one")
            if f[coord] is not None:
                pname = f"{name}.{coord}"
                pt = Point(pname, kind, _vec(f[coord], f"{p}.{coord}"),
                           body=first_body if kind == "body" else "")
                if kind == "fixed":
                    _check_above_seabed(pt.position, f"{p}.anchor", env)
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
                          length=_num(f["length"], f"{p}.length", positive=True),
                          segments=seg, anchor=a.position if classic else None,
                          fairlead=b.position if classic else None, end_a=a.name,
                          end_b=b.name))
    used = {ln.end_a for ln in lines} | {ln.end_b for ln in lines}
    for pname in points:
        if pname not in used:
            raise ConfigError(f"points: point {pname!r} is not attached to any line")
    failures = _failures(top["failures"], points, lines)
    outputs = top["outputs"]
    if not isinstance(outputs, list) or not all(isinstance(o, str) for o in outputs):
        raise ConfigError(f"outputs: expected a list of MoorDyn channel names, got {outputs!r}")

    sv = _take(top["solver"], "solver", {"mode": "dynamic", "integrator": "rk4", "dt": 0.0,
                                         "tolerance": 1e-3, "static_friction": True,
                                         "threads": 0})
    solver = Solver(mode=sv["mode"], integrator=sv["integrator"],
                    dt=_num(sv["dt"], "solver.dt", nonneg=True),
                    tolerance=_num(sv["tolerance"], "solver.tolerance", nonneg=True),
                    static_friction=_bool(sv["static_friction"], "solver.static_friction"),
                    threads=_int(sv["threads"], "solver.threads", 0))
    _check_solver(solver, "solver")
    _check_spans(lines, points, bodies)
    return MooringConfig(name=str(top["name"]), description=str(top["description"]),
                         environment=env, seabed=seabed, line_types=types, lines=tuple(lines),
                         solver=solver, initial_pose=bodies[0].initial_pose,
                         bodies=bodies, points=tuple(points.values()), failures=failures,
                         outputs=tuple(o.upper() for o in outputs))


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


def _check_above_seabed(pos, path: str, env: Environment) -> None:
    if pos[2] < -env.depth - 1e-9:
        raise ConfigError(f"{path}: z = {pos[2]} is below the seabed (z = {-env.depth})")


def _bodies(top: dict) -> tuple[Body, ...]:
    if top["bodies"] is None:
        pose = top["initial_pose"] if top["initial_pose"] is not None else [0, 0, 0, 0, 0, 0]
        return (Body(DEFAULT_BODY, _vec(pose, "initial_pose", 6)),)
    if top["initial_pose"] is not None:
        raise ConfigError("initial_pose: with bodies, give each body's initial_pose instead")
    if not isinstance(top["bodies"], list) or not top["bodies"]:
        raise ConfigError(f"bodies: expected a non-empty list, got {top['bodies']!r}")
    out = []
    for i, d in enumerate(top["bodies"]):
        f = _take(d, f"bodies[{i}]", {"name": _REQUIRED, "initial_pose": [0, 0, 0, 0, 0, 0]})
        name = str(f["name"])
        if name in {b.name for b in out}:
            raise ConfigError(f"bodies[{i}].name: duplicate body name {name!r}")
        out.append(Body(name, _vec(f["initial_pose"], f"bodies[{i}].initial_pose", 6)))
    return tuple(out)


def _point(d: dict, p: str, body_names: set, env: Environment) -> Point:
    f = _take(d, p, {"name": _REQUIRED, "type": _REQUIRED, "position": _REQUIRED, "body": None,
                     "mass": 0.0, "volume": 0.0, "CdA": 0.0, "Ca": 0.0})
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
    props = {k: _num(f[k], f"{p}.{k}", nonneg=True) for k in ("mass", "volume", "CdA", "Ca")}
    if kind != "free":
        for k, v in props.items():
            if v != 0.0:
                raise ConfigError(f"{p}.{k}: only free points have {k}, got {v!r} on a "
                                  f"{kind} point")
    pos = _vec(f["position"], f"{p}.position")
    if kind == "fixed":
        _check_above_seabed(pos, f"{p}.position", env)
    return Point(str(f["name"]), kind, pos, body, **props)


def _failures(raw, points: dict, lines: list) -> tuple[Failure, ...]:
    if not isinstance(raw, list):
        raise ConfigError(f"failures: expected a list, got {raw!r}")
    out = []
    by_name = {ln.name: ln for ln in lines}
    for i, d in enumerate(raw):
        p = f"failures[{i}]"
        f = _take(d, p, {"name": f"failure{i + 1}", "point": _REQUIRED, "lines": _REQUIRED,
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
        t = None if f["time"] is None else _num(f["time"], f"{p}.time", nonneg=True)
        ten = None if f["tension"] is None else _num(f["tension"], f"{p}.tension", positive=True)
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
    from . import moordyn_file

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
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ConfigError(f"config: {str(p)!r} is not valid YAML: {exc}") from exc
    if isinstance(data, dict) and "moordyn_file" in data:
        return from_dict(moordyn_file.overlay(data, p, environment), source=p.name,
                         base_dir=p.parent)
    if environment:
        data = dict(data)
        data["environment"] = dict(data.get("environment") or {}, **environment)
    return from_dict(data, source=p.name, base_dir=p.parent)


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


def shipped_config(name: str) -> Path:
    """Path of a config shipped with the package (``config/<name>.yaml``)."""
    here = Path(__file__).resolve().parent.parent
    candidates = [here / "config", here.parent / "config"]
    prefix = here  # installed (pip or colcon): <prefix>/share/mooring_ros/config
    for _ in range(6):
        candidates.append(prefix / "share" / "mooring_ros" / "config")
        prefix = prefix.parent
    for c in candidates:
        f = c / f"{name}.yaml"
        if f.is_file():
            return f
    raise ConfigError(f"config: no shipped config named {name!r}")
