"""Strict YAML loader of a floating platform (:class:`~mooring_ros.core.platform.PlatformModel`).

Unknown keys, missing required keys and bad values raise :class:`PlatformError` naming the
field and the value. A 6x6 matrix is written either as a mapping from DOF name to its diagonal
value (``{heave: 3.836e6, pitch: -3.776e8}``) or as six rows of six numbers.
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from .config import shipped_dirs
from .model import Environment, defaults, time_step
from .schema import REQUIRED as _REQUIRED
from .schema import ConfigError
from .schema import number as _num
from .schema import take as _take
from .schema import vector as config_vec
from .kinematics import DOFS
from .platform import (Component, PlatformError, PlatformModel, WaveExcitation, dof_index)

TOP = {"name": _REQUIRED, "description": "", "environment": {}, "components": _REQUIRED,
       "hydrostatics": _REQUIRED, "added_mass": None, "linear_damping": None,
       "quadratic_damping": None, "additional_stiffness": None, "wave_excitation": None,
       "morison": None, "simulation": {}}


def _vec(value: Any, path: str, n: int) -> np.ndarray:
    return np.array(config_vec(value, path, n))


def matrix6(value: Any, path: str) -> np.ndarray:
    M = np.zeros((6, 6))
    if value is None:
        return M
    if isinstance(value, dict):
        for k, v in value.items():
            if k not in DOFS:
                raise PlatformError(f"{path}.{k}: unknown DOF (allowed: {', '.join(DOFS)})")
            i = DOFS.index(k)
            M[i, i] = _num(v, f"{path}.{k}")
        return M
    if not isinstance(value, list) or len(value) != 6:
        raise PlatformError(f"{path}: expected a mapping DOF: value or 6 rows of 6 numbers, "
                            f"got {value!r}")
    for i, row in enumerate(value):
        M[i] = _vec(row, f"{path}[{i}]", 6)
    return M


def _inertia(value: Any, path: str) -> np.ndarray:
    """[Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] (tensor products, kg m^2)."""
    if not isinstance(value, list) or len(value) not in (3, 6):
        raise PlatformError(f"{path}: expected [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, "
                            f"Iyz], got {value!r}")
    v = [_num(x, f"{path}[{i}]") for i, x in enumerate(value)] + [0.0] * (6 - len(value))
    for i in range(3):
        if v[i] < 0:
            raise PlatformError(f"{path}[{i}]: must be >= 0, got {value[i]!r}")
    Ixx, Iyy, Izz, Ixy, Ixz, Iyz = v
    return np.array([[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]])


def _excitation(d: Any, path: str) -> WaveExcitation | None:
    if d is None:
        return None
    d = _take(d, path, {"frequencies": _REQUIRED, "headings": [0.0], "dofs": _REQUIRED})
    if not isinstance(d["frequencies"], list) or len(d["frequencies"]) < 2:
        raise PlatformError(f"{path}.frequencies: expected at least 2 frequencies (rad/s), "
                            f"got {d['frequencies']!r}")
    w = _vec(d["frequencies"], f"{path}.frequencies", len(d["frequencies"]))
    if np.any(np.diff(w) <= 0) or w[0] < 0:
        raise PlatformError(f"{path}.frequencies: must be >= 0 and increasing, got "
                            f"{d['frequencies']!r}")
    if not isinstance(d["headings"], list) or not d["headings"]:
        raise PlatformError(f"{path}.headings: expected a list of headings (rad), got "
                            f"{d['headings']!r}")
    h = _vec(d["headings"], f"{path}.headings", len(d["headings"]))
    if np.any(np.diff(h) <= 0) or h[-1] - h[0] >= 2 * math.pi:
        raise PlatformError(f"{path}.headings: must be increasing within 2 pi, got "
                            f"{d['headings']!r}")
    rao = np.zeros((6, len(h), len(w)), dtype=complex)
    dofs = d["dofs"]
    if not isinstance(dofs, dict) or not dofs:
        raise PlatformError(f"{path}.dofs: expected a mapping DOF: {{amplitude, phase}}, "
                            f"got {dofs!r}")
    for name, entry in dofs.items():
        p = f"{path}.dofs.{name}"
        i = dof_index(name, p) if name in DOFS else None
        if i is None:
            raise PlatformError(f"{p}: unknown DOF (allowed: {', '.join(DOFS)})")
        e = _take(entry, p, {"amplitude": _REQUIRED, "phase": _REQUIRED})
        amp, ph = (_table(e[k], f"{p}.{k}", len(h), len(w)) for k in ("amplitude", "phase"))
        if np.any(amp < 0):
            raise PlatformError(f"{p}.amplitude: must be >= 0, got {e['amplitude']!r}")
        rao[i] = amp * np.exp(1j * ph)
    return WaveExcitation(w, h, rao)


def _morison(d: Any, path: str, rho: float):
    """``morison``: strip-theory members (:mod:`mooring_ros.core.excitation`)."""
    if d is None:
        return None
    from .excitation import Cylinder, MorisonExcitation
    d = _take(d, path, {"strip_length": 1.0, "members": _REQUIRED})
    strip = _num(d["strip_length"], f"{path}.strip_length", positive=True)
    members = d["members"]
    if not isinstance(members, list) or not members:
        raise PlatformError(f"{path}.members: expected a list of cylinders, got {members!r}")
    out = []
    for k, m in enumerate(members):
        p = f"{path}.members[{k}]"
        m = _take(m, p, {"name": _REQUIRED, "a": _REQUIRED, "b": _REQUIRED,
                         "diameter": _REQUIRED, "Ca": 0.0, "Cd": 0.0, "end_areas": [0.0, 0.0],
                         "Ca_end": 0.0, "Cd_end": 0.0})
        a, b = tuple(_vec(m["a"], f"{p}.a", 3)), tuple(_vec(m["b"], f"{p}.b", 3))
        if np.linalg.norm(np.subtract(b, a)) <= 0.0:
            raise PlatformError(f"{p}.b: must differ from a, got {m['b']!r}")
        ends = tuple(_vec(m["end_areas"], f"{p}.end_areas", 2))
        if min(ends) < 0.0:
            raise PlatformError(f"{p}.end_areas: must be >= 0, got {m['end_areas']!r}")
        dia = m["diameter"]
        if isinstance(dia, list):       # a taper: [D at a, D at b]
            if len(dia) != 2:
                raise PlatformError(f"{p}.diameter: expected a number or [D at a, D at b], "
                                    f"got {dia!r}")
            da, db = (_num(x, f"{p}.diameter[{j}]", positive=True) for j, x in enumerate(dia))
        else:
            da = _num(dia, f"{p}.diameter", positive=True)
            db = None
        out.append(Cylinder(str(m["name"]), a, b, da,
                            *(_num(m[c], f"{p}.{c}", nonneg=True) for c in ("Ca", "Cd")),
                            ends, *(_num(m[c], f"{p}.{c}", nonneg=True)
                                    for c in ("Ca_end", "Cd_end")), diameter_b=db))
    return MorisonExcitation(out, strip, rho)


def _table(value: Any, path: str, nh: int, nf: int) -> np.ndarray:
    """One row of nf numbers per heading (a single heading may be written as one flat row)."""
    if nh == 1 and isinstance(value, list) and value and not isinstance(value[0], list):
        value = [value]
    if not isinstance(value, list) or len(value) != nh:
        raise PlatformError(f"{path}: expected {nh} row(s) (one per heading) of {nf} numbers, "
                            f"got {value!r}")
    return np.array([_vec(r, f"{path}[{k}]", nf) for k, r in enumerate(value)])


def from_dict(data: Any, source: str = "<dict>") -> PlatformModel:
    """Validate ``data`` (the parsed YAML) into a :class:`PlatformModel`."""
    try:
        return _from_dict(data, source)
    except PlatformError:
        raise
    except ConfigError as exc:      # the shared field checks of the mooring config
        raise PlatformError(str(exc)) from None


def _from_dict(data: Any, source: str) -> PlatformModel:
    d = _take(data, "platform", TOP)
    name = d["name"]
    if not isinstance(name, str) or not name:
        raise PlatformError(f"name: expected a non-empty string, got {name!r}")
    env = _take(d["environment"], "environment", defaults(Environment, ("g", "rho_w")))
    g = _num(env["g"], "environment.g", positive=True)
    rho = _num(env["rho_w"], "environment.rho_w", positive=True)
    comps = d["components"]
    if not isinstance(comps, list) or not comps:
        raise PlatformError(f"components: expected a list of bodies, got {comps!r}")
    components = []
    for k, c in enumerate(comps):
        p = f"components[{k}]"
        c = _take(c, p, {"name": _REQUIRED, "mass": _REQUIRED, "cm": _REQUIRED,
                         "inertia": _REQUIRED})
        components.append(Component(str(c["name"]), _num(c["mass"], f"{p}.mass", positive=True),
                                    tuple(_vec(c["cm"], f"{p}.cm", 3)),
                                    _inertia(c["inertia"], f"{p}.inertia")))
    hs = _take(d["hydrostatics"], "hydrostatics",
               {"displaced_volume": _REQUIRED, "center_of_buoyancy": [0.0, 0.0],
                "stiffness": _REQUIRED})
    sim = _take(d["simulation"], "simulation", defaults(PlatformModel, ("dt",)))
    model = PlatformModel(
        name=name, description=str(d["description"] or ""), components=tuple(components),
        g=g, rho_w=rho,
        displaced_volume=_num(hs["displaced_volume"], "hydrostatics.displaced_volume",
                              nonneg=True),
        center_of_buoyancy=tuple(_vec(hs["center_of_buoyancy"],
                                      "hydrostatics.center_of_buoyancy", 2)),
        hydrostatic=matrix6(hs["stiffness"], "hydrostatics.stiffness"),
        added_mass=matrix6(d["added_mass"], "added_mass"),
        linear_damping=matrix6(d["linear_damping"], "linear_damping"),
        quadratic_damping=matrix6(d["quadratic_damping"], "quadratic_damping"),
        additional_stiffness=matrix6(d["additional_stiffness"], "additional_stiffness"),
        excitation=_excitation(d["wave_excitation"], "wave_excitation"),
        morison=_morison(d["morison"], "morison", rho),
        dt=time_step(sim["dt"], "simulation.dt"), source=source)
    for what in ("added_mass", "linear_damping", "quadratic_damping"):
        M = getattr(model, what)
        if np.any(np.diag(M) < 0):
            i = int(np.argmin(np.diag(M)))
            raise PlatformError(f"{what}.{DOFS[i]}: must be >= 0, got {M[i, i]!r}")
    if np.any(np.linalg.eigvalsh(0.5 * (model.total_mass_matrix()
                                        + model.total_mass_matrix().T)) <= 0):
        raise PlatformError("added_mass: the total mass matrix (rigid body + added mass) is "
                            "not positive definite")
    return model


def load(path: str | Path) -> PlatformModel:
    p = Path(path)
    try:
        text = p.read_text()
    except OSError as exc:
        raise PlatformError(f"platform: cannot read {str(p)!r}: {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark is not None else ""
        raise PlatformError(f"{p}{where}: invalid YAML: {getattr(exc, 'problem', exc)}") from None
    try:
        return from_dict(data, str(p))
    except PlatformError as exc:
        raise PlatformError(f"{p}: {exc}") from None


def _platform_dirs() -> list[Path]:
    return [d for d in shipped_dirs("platforms") if d.is_dir()]


def shipped_platforms() -> list[str]:
    return sorted({f.stem for d in _platform_dirs() for f in d.glob("*.yaml")})


def platform_path(spec: str) -> Path:
    """A platform argument (a YAML path or a shipped platform's name) as a file path."""
    p = Path(spec)
    if p.suffix in (".yaml", ".yml") or p.exists():
        return p
    for d in _platform_dirs():
        if (d / f"{spec}.yaml").is_file():
            return d / f"{spec}.yaml"
    raise PlatformError(f"--platform: {spec!r} is neither a file nor a shipped platform "
                        f"({', '.join(shipped_platforms())})")
