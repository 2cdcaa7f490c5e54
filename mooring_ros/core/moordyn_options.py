"""The OPTIONS section of a MoorDyn input file (:func:`options`): every option is used,
warned about by name, or refused by name and line (docs/moordyn.md)."""
from __future__ import annotations

from pathlib import Path

from . import bathymetry, moordyn_waves
from . import schema
from .moordyn_text import COMMENT, MoorDynFileError, _num, _Reader

SCHEMES = {"RK4": "rk4"}
# MoorDyn's initial-condition options -> the config's start_up (core/start_up.py): read and
# checked (a number, its range); TmaxIC 0 is MoorDyn's unrelaxed start, ICgenDynamic picks the
# relaxation (MoorDyn-C's default 0: the stationary solver). (name: (kind, start_up key))
START_UP = {"TMAXIC": ("nonneg", "tmax"), "ICTMAX": ("nonneg", "tmax"),
            "THRESHIC": ("positive", "threshold"), "ICTHRESH": ("positive", "threshold"),
            "DTIC": ("positive", "dt"), "CDSCALEIC": ("positive", "cd_scale"),
            "ICDFAC": ("positive", "cd_scale"), "ICGENDYNAMIC": ("switch", "relaxation")}
# output and logging options: no effect on the physics, warned about by name
OUTPUT_OPTIONS = {"WRITELOG": "MoorDyn's log file", "WRITEUNITS": "the units line of its "
                  "output file", "DISABLEOUTPUT": "its output files", "DISABLEOUTTIME":
                  "its console time display", "ECHO": "its input echo", "OUTSWITCH": "its "
                  "output switch", "UNIFYCURRENTGRID": "its current grid (no current grid here)"}
# options that change MoorDyn's physics and have no counterpart here: refused unless they hold
# the value that turns them off (docs/moordyn.md, the compatibility table)
PHYSICS_OFF = {"WAVEKIN_RAMPT": ("0", "a ramp of the wave kinematics is not supported"),
               "INERTIALF": ("0", "the inertial part of the loads returned to a coupled body "
                                  "is not supported (the loads here are the lines' forces)")}
MOORDYN_DEFAULTS = {"g": 9.80665, "rho_w": 1025.0}   # MoorDyn's, where a file gives none
WATER_KINEMATICS = {"WAVEKIN", "CURRENTS", "WATERKIN"}
ENV_FLAGS = {"g": "--gravity", "rho_w": "--water-density", "depth": "--water-depth"}


def options(r: _Reader, sec, env: dict, seabed: dict, solver: dict,
            folder: Path | None = None) -> dict:
    """Read the OPTIONS section into ``env``, ``seabed`` and ``solver``; return the top-level
    config entries it sets (``output_dt`` from dtOut)."""
    _, _, body = sec
    top: dict = {"start_up": {"relaxation": "stationary"}}    # MoorDyn-C's ICgenDynamic 0
    wave_kin, dt_wave = None, None
    for n, raw in body:
        text = COMMENT.split(raw, 1)[0].strip()
        if not text:
            continue
        parts = text.split()
        if len(parts) < 2:
            raise r.err(n, f"OPTIONS: expected 'value key', got {text!r}")
        value, key = parts[0], parts[1]
        k = key.upper()
        if k == "DTM":
            solver["dt"] = _num(r, n, value, "dtM", positive=True)
        elif k == "TSCHEME":
            scheme = SCHEMES.get(value.upper())
            if scheme is None:
                r.warn(n, f"tScheme {value!r} has no equivalent here; using rk4 (others: "
                          "solver.integrator central_difference, rkn, abm)")
            else:
                solver["integrator"] = scheme
        elif k in ("G", "GRAVITY"):
            env["g"] = _num(r, n, value, key, positive=True)
        elif k in ("RHO", "RHOW", "RHO_W"):
            env["rho_w"] = _num(r, n, value, key, positive=True)
        elif k in ("WTRDPTH", "WTRDPT", "DEPTH"):
            try:
                float(value)
            except ValueError:          # MoorDyn-F: a bathymetry file's name
                seabed["bathymetry"] = _bathymetry(r, n, key, value, folder, "moordyn_f")
                continue
            env["depth"] = _num(r, n, value, key, positive=True)
        elif k == "SEAFLOORFILE":       # MoorDyn-C's seafloor file
            if value.upper() not in ("0", "NONE", "NULL", '""', "''"):
                seabed["bathymetry"] = _bathymetry(r, n, key, value, folder, "moordyn")
        elif k in ("KBOT", "KB"):
            seabed["stiffness_per_area"] = _num(r, n, value, key, nonneg=True)
        elif k in ("CBOT", "CB"):
            seabed["damping_per_area"] = _num(r, n, value, key, nonneg=True)
        elif k == "FRICTIONCOEFFICIENT":      # MoorDyn-C's friction: its saturated damping
            mu = _num(r, n, value, key, nonneg=True)
            seabed.setdefault("friction_normal", mu)
            seabed.setdefault("friction_tangential", mu)
            seabed.setdefault("friction_model", "moordyn")
        elif k == "FRICDAMP":
            seabed["friction_damping"] = _num(r, n, value, key, nonneg=True)
        elif k == "STATDYNFRICSCALE":
            if _num(r, n, value, key, positive=True) != 1.0:
                raise r.err(n, f"option {key} = {value}: only MoorDyn's default 1 (friction "
                               "saturated at the Coulomb level) is supported")
        elif k == "MU_KT":           # MoorDyn-F's coefficients: the stick-slip model here
            seabed["friction_normal"] = _num(r, n, value, key, nonneg=True)
            seabed["friction_model"] = "stick_slip"
        elif k == "MU_KA":
            seabed["friction_tangential"] = _num(r, n, value, key, nonneg=True)
            seabed["friction_model"] = "stick_slip"
        elif k == "DTWAVE":
            dt_wave = _num(r, n, value, key, positive=True)
        elif k in WATER_KINEMATICS:
            if value in ("0", "", '""', "''") or value.upper() in ("NONE", "NULL"):
                continue
            if k == "WAVEKIN" and value == "1":
                # MoorDyn-C's externally driven waves: the kinematics come from the caller,
                # here from the config's own sea (environment.waves)
                r.warn(n, "option WaveKin = 1 (wave kinematics set by the caller): mooring_ros "
                          "computes them from environment.waves, which a MoorDyn file cannot "
                          "give; add it in a YAML overlay (moordyn_file: ...), else the water "
                          "is still")
            elif k == "WAVEKIN" and value in ("2", "3", "7"):
                wave_kin = (int(value), n)
            elif k == "CURRENTS" and value == "1":
                env["current"] = {"profile": _current_profile(r, n, folder)}
            elif k == "WAVEKIN":
                why = ("is not implemented in MoorDyn either" if value in ("4", "5", "6") else
                       "is not a MoorDyn wave option (0 to 7)")
                raise r.err(n, f"option WaveKin = {value}: {why}; supported: 0, 1 (the sea "
                               "given as environment.waves in a YAML overlay), 2 and 7 "
                               "(wave_frequencies.txt), 3 (wave_elevation.txt)")
            elif k == "CURRENTS":
                raise r.err(n, f"option Currents = {value}: only 0 and 1 (the steady profile "
                               "of current_profile.txt) are supported; a dynamic current is "
                               "not")
            else:
                raise r.err(n, f"option {key} = {value}: water kinematics and seafloor files "
                               "are not supported (give environment.waves/current in a YAML "
                               "overlay)")
        elif k in START_UP:
            kind, name = START_UP[k]
            start = top["start_up"]
            if kind == "switch":
                v = schema.integer(value, f"{r.source}:{n}: {key}", text=True,
                                   error=MoorDynFileError)
                if v not in (0, 1):
                    raise r.err(n, f"{key} {value!r}: must be 0 or 1")
                start[name] = ("stationary", "dynamic")[v]
            else:
                x = _num(r, n, value, key, nonneg=kind == "nonneg", positive=kind == "positive")
                if name == "tmax" and x == 0.0:
                    start["method"] = "unrelaxed"       # MoorDyn's start without relaxation
                else:
                    start[name] = x
        elif k == "DTOUT":
            dt_out = _num(r, n, value, key, nonneg=True)
            if dt_out > 0.0:
                top["output_dt"] = dt_out       # simulate's output interval
        elif k in PHYSICS_OFF:
            off, why = PHYSICS_OFF[k]
            if _num(r, n, value, key) != float(off):
                raise r.err(n, f"option {key} = {value}: {why}; give {off} or leave it out")
        elif k in OUTPUT_OPTIONS:
            if value not in ("0", "0.0"):        # 0: off, as here
                r.warn(n, f"option {key} = {value} has no effect here ({OUTPUT_OPTIONS[k]})")
        else:
            r.warn(n, f"option {key} = {value} is not used by mooring_ros; ignored")
    if "bathymetry" in seabed and "depth" not in env:
        b = seabed["bathymetry"]
        env["depth"] = max(-float(sum(map(sum, b["z"]))) / (len(b["x"]) * len(b["y"])), 0.01)
        r.warnings.append(f"{r.source}: the water depth (waves, the flat reference) is the "
                          f"bathymetry's mean depth {env['depth']:g} m (MoorDyn's average depth)")
    if wave_kin is not None:
        kind, n = wave_kin
        if folder is None:
            raise r.err(n, f"option WaveKin = {kind}: its files are read from the input file's "
                           "folder, which is not known here")
        try:
            env["waves"] = moordyn_waves.waves_of(kind, folder, dt_wave,
                                                  lambda msg: r.warn(n, msg))
        except moordyn_waves.WaveFileError as exc:
            raise r.err(n, f"option WaveKin = {kind}: {exc}") from None
        if "current" in env:
            r.warn(n, f"option WaveKin = {kind} with Currents 1: MoorDyn evaluates the current "
                      "at the node's z, mooring_ros at its Wheeler-stretched z (they differ "
                      "most near the surface)")
    return top


def _bathymetry(r: _Reader, n: int, key: str, value: str, folder: Path | None,
                fmt: str) -> dict:
    """The bathymetry file ``value`` of option ``key`` (relative to the input file's folder)
    read as MoorDyn-C's seafloor file (``fmt`` moordyn) or MoorDyn-F's bathymetry file
    (moordyn_f), as the config's inline ``seabed.bathymetry``."""
    path = Path(value.strip("\"'"))
    if not path.is_absolute():
        if folder is None:
            raise r.err(n, f"option {key} = {value}: the file is read from the input file's "
                           "folder, which is not known here")
        path = Path(folder) / path
    try:
        b = bathymetry.FORMATS[fmt](path)
    except bathymetry.BathymetryError as exc:
        raise r.err(n, f"option {key} = {value}: {exc}") from None
    return bathymetry.to_config(b)


CURRENT_PROFILE = "current_profile.txt"


def _current_profile(r: _Reader, n: int, folder: Path | None) -> list[list[float]]:
    """MoorDyn-C's ``Currents 1``: the steady profile of ``current_profile.txt`` in the input
    file's folder (three header lines, then rows ``z ux uy uz``; linear in z, held beyond the
    end rows, as environment.current's profile)."""
    if folder is None:
        raise r.err(n, f"option Currents = 1: {CURRENT_PROFILE} is read from the input file's "
                       "folder, which is not known here")
    path = Path(folder) / CURRENT_PROFILE
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise r.err(n, f"option Currents = 1: cannot read {str(path)!r}: "
                       f"{getattr(exc, 'strerror', None) or exc}") from None
    rows = []
    for i, raw in enumerate(lines[3:], start=4):
        text = COMMENT.split(raw, 1)[0].strip()
        if not text:
            continue
        rows.append(schema.row(text, f"{CURRENT_PROFILE}:{i}", n=4, error=MoorDynFileError,
                               reason="expected four numbers z ux uy uz"))
    if not rows:
        raise MoorDynFileError(f"{CURRENT_PROFILE}: no rows z ux uy uz after its three header "
                               "lines")
    return rows
