"""Read MoorDyn v2 input files (and v1-style tables) into the mooring_ros config mapping.

The format is MoorDyn's documented one (moordyn.readthedocs.io, "Input Files"): free-form front
matter, then sections whose header lines hold dashes and a key phrase; table sections have a
column-name line and a units line before their rows; ``!``, ``#`` and ``%`` start comments in
data lines; OPTIONS lines are ``value key``; OUTPUTS lists channel names until ``END`` or the
next header. What is read and how it maps (MoorDyn's units and conventions):

- LINE TYPES: ``Diam`` (volume-equivalent: buoyancy comes from it) -> ``diameter``;
  ``Mass/m`` -> ``mass_per_length``; ``EA`` -> ``EA`` (no compression, as MoorDyn);
  ``BA/-zeta`` >= 0 is BA in N s -> ``beta = BA / EA`` (eq. 4.6); a negative value is MoorDyn's
  damping ratio zeta with BA = zeta l sqrt(EA w) per segment -> ``damping_ratio = zeta / 2``
  (here BA = 2 zeta l sqrt(EA w)); ``Cd`` (on Diam) -> ``Cdn``; ``Ca`` -> ``Cmn``; ``CdAx`` (on
  the surface pi Diam l) -> ``Cdt = pi CdAx`` (here on Diam l); ``EI`` -> ``EI`` (bending,
  :mod:`.kernel.bending`); a file name for EA or BA/-zeta -> ``EA_table`` / ``BA_table``
  (:mod:`.line_tables`); ``CaAx``, ``Cl`` are not modelled and warned about when non-zero.
  v1 tables (LINE DICTIONARY: Can Cat Cdn Cdt) too.
- POINTS (also the legacy CONNECTION(S) / NODE PROPERTIES headers and v1's 12 columns):
  Fixed/Fix/Anchor -> ``fixed``; Vessel/Vess/Vessel<n>/Turbine<n> -> ``body`` point of body
  ``platform`` (``vessel<n>``), in its frame about its reference point, as MoorDyn's driver and
  OpenFAST use them; Body<n> -> ``body`` point of the coupled body <n> of BODIES;
  Coupled/Cpld -> ``coupled``; Free/Connect/Con/Point -> ``free`` with Mass, Volume, CdA, Ca.
- LINES: AttachA/AttachB -> ``end_a``/``end_b`` (v1: NodeAnch/NodeFair); a negative UnstrLen
  scales the distance between the ends, as MoorDyn.
- BODIES with attachment Coupled -> ``bodies`` (X0 Y0 Z0, and r0 p0 y0 in degrees); Free and
  Fixed ones -> :mod:`.moordyn_rods`.
- FAILURE -> ``failures``; OUTPUTS -> ``outputs`` (``simulate --channels``).
- OPTIONS: dtM -> ``solver.dt``; tScheme RK4 -> ``rk4`` (others warned); g, rho/rhoW, WtrDpth
  -> ``environment``; kBot/kb, cBot/cb (Pa/m, Pa s/m on Diam l) -> ``seabed.stiffness_per_area``
  and ``damping_per_area`` (left out: MoorDyn's defaults 3.0e6 and 3.0e5, as MoorDyn, which
  always has a seabed; kBot 0: none) with MoorDyn's contact (``seabed.contact: surface``: the
  spring starts at the bed surface); FrictionCoefficient -> both friction coefficients with
  MoorDyn's friction model (``seabed.friction_model: moordyn``; FricDamp ->
  ``friction_damping``, StatDynFricScale 1 only), MU_KT -> ``friction_normal``, MU_KA ->
  ``friction_tangential`` (the stick springs); SeafloorFile (MoorDyn-C's grid) and
  a file name in WtrDpth (MoorDyn-F's) -> ``seabed.bathymetry`` (:mod:`.bathymetry`, inline);
  dtOut -> ``output_dt``; the
  initial-condition options (TmaxIC, threshIC, dtIC, CdScaleIC, ICgenDynamic, MoorDyn-C's
  defaults where left out: the stationary solver) -> ``start_up`` (:mod:`.start_up`: the
  Newton equilibrium where it converges, else that relaxation; TmaxIC 0: MoorDyn's unrelaxed
  start); the output and logging options (writeLog...) and any other are warned about by name
  (:mod:`.moordyn_options`).
  Water kinematics: ``Currents 1`` (MoorDyn-C's steady profile, ``current_profile.txt`` in the
  file's folder) -> ``environment.current``'s profile; ``WaveKin 1`` (kinematics set by the
  caller) is accepted with a warning: here the caller's sea is ``environment.waves``, given in
  a YAML overlay; ``WaveKin`` 2 and 7 (``wave_frequencies.txt``) and 3 (``wave_elevation.txt``,
  ``dtWave``) become a ``components`` sea (:mod:`mooring_ros.core.moordyn_waves`).

Points are named ``point<ID>``, lines ``line<ID>`` with MoorDyn's IDs, so ``anchor_tension`` is
the AttachA end and ``fairlead_tension`` the AttachB end (ANCHTEN / FAIRTEN). ROD TYPES, RODS
and the Free/Fixed BODIES are read by :mod:`.moordyn_rods` (``parse(..., rigid=True)``, for
:mod:`.rigid`, a file without lines, and :mod:`.rigid_lines` with lines: line ends on rod ends
and on points of those bodies become fixed points that the objects carry, ``Parsed.attachments``,
:mod:`.moordyn_attach`); without ``rigid`` they stop with an error naming the section.
Sections this model has no counterpart for (EXTERNAL LOADS, CONTROL, WaveKin 4 to 6, dynamic
and 4D currents) stop
with an error that names the section (or option) and the line number. A file written for
OpenFAST has no g, water density or depth (the glue code supplies them): g and the density take
MoorDyn's defaults (9.80665, 1025) with a note; the depth must come from the command line, the
driver or an overlay (MoorDyn-C's default 0 is no sea).
"""
from __future__ import annotations

import logging
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from . import line_tables, moordyn_attach, viscoelastic
from .model import MOORDYN_SEABED
from .schema import ConfigError
from .moordyn_options import ENV_FLAGS, MOORDYN_DEFAULTS, options as _options
from .moordyn_text import COMMENT, MoorDynFileError, _int, _num, _Reader, _rows

__all__ = ["MoorDynFileError", "Parsed", "parse", "looks_like_moordyn", "overlay", "to_yaml"]

UNSUPPORTED = {"control": "active tension control is not supported",
               "external": "external loads are not supported"}


@dataclass
class Parsed:
    config: dict                  # the mooring_ros config mapping (config.from_dict reads it)
    warnings: list[str] = field(default_factory=list)
    rigid: object = None          # rigid_model.RigidModel: the rods and free bodies (or None)
    #: points carried by rods and free bodies (moordyn_attach.Attachment by point name)
    attachments: dict = field(default_factory=dict)


def looks_like_moordyn(text: str) -> bool:
    """True for a MoorDyn input file: a dashed header line naming line types (any version)."""
    for line in text.splitlines()[:400]:
        u = line.upper()
        if "---" in u and ("LINE TYPE" in u or "LINE DICTIONARY" in u):
            return True
    return False


def parse(text: str, source: str = "<moordyn>", environment: dict | None = None,
          folder: Path | None = None, rigid: bool = False) -> Parsed:
    """Parse a MoorDyn input file. ``environment`` (g, rho_w, depth) supplies or overrides;
    ``folder`` is the file's folder, where MoorDyn reads its water-kinematics files.

    Rods and bodies with their own dynamics (:mod:`.moordyn_rods`) are read into
    ``Parsed.rigid`` with ``rigid`` (for :mod:`mooring_ros.core.rigid`, which simulates them
    without lines, a file of them need not have lines, and :mod:`.rigid_lines` with lines, the
    line ends on them in ``Parsed.attachments``); without it they are an error naming them."""
    r = _Reader(text, source)
    got = {}
    front = []
    for sid, n, header, body in r.sections():
        if sid == "unknown":
            u = header.upper()
            if "MOORDYN" in u and not got and not front:
                front = [raw.strip() for _, raw in body if raw.strip()]
            if "MOORDYN" in u or "NEED THIS LINE" in u or not body:
                continue
            if any(COMMENT.split(raw, 1)[0].strip() for _, raw in body):
                r.warn(n, f"section {header.strip('- ')!r} is not a MoorDyn section; ignored")
            continue
        if sid in got:
            raise r.err(n, f"section {header.strip('- ')!r} appears twice (first at line "
                           f"{got[sid][0]})")
        got[sid] = (n, header, body)
    if not rigid:
        _no_rigid(r, got)
    rigid_parts = _rigid(r, got)
    if rigid_parts[0] and "lines" not in got:
        env, bed, solver = {}, {}, {}
        if "options" in got:
            _options(r, got["options"], env, bed, solver, folder)
        env.update({k: float(v) for k, v in (environment or {}).items() if v is not None})
        _environment(r, env, source)
        return Parsed({"environment": env, "seabed": dict(MOORDYN_SEABED, **bed),
                       "solver": solver, "outputs": _outputs(got["outputs"])
                       if "outputs" in got else []}, r.warnings, rigid_parts[1])
    if "line_types" not in got:
        raise MoorDynFileError(f"{source}: no LINE TYPES section")
    if "lines" not in got:
        raise MoorDynFileError(f"{source}: no LINES section")
    for sid, why in UNSUPPORTED.items():
        if sid in got:
            n, header, body = got[sid]
            _, rows = _rows(r, body, 2)
            if rows:
                raise r.err(rows[0][0], f"section {header.strip('- ')!r} (line {n}): {why}")

    cfg: dict = {"name": Path(source).stem or "moordyn", "description":
                 " ".join(front) or f"imported from the MoorDyn input file {source}"}
    env: dict = {}
    seabed: dict = {}
    solver: dict = {"integrator": "rk4"}
    if "options" in got:
        cfg.update(_options(r, got["options"], env, seabed, solver, folder))
    cfg.setdefault("start_up", {"relaxation": "stationary"})    # MoorDyn-C's ICgenDynamic 0
    for k, v in (environment or {}).items():
        if v is not None:
            env[k] = float(v)
    _environment(r, env, source)
    cfg["environment"] = env
    types = _line_types(r, got["line_types"], folder)
    cfg["line_types"] = types
    bodies = _bodies(r, got["bodies"]) if "bodies" in got else {}
    att: dict = {}
    points, body_list = _points(r, got.get("points"), bodies, rigid_parts[1], att)
    cfg["bodies"] = body_list
    cfg["points"] = []                          # (in this place: the rod ends' come with lines)
    cfg["lines"] = _lines(r, got["lines"], types, points, body_list, rigid_parts[1], att)
    cfg["points"] = list(points.values())
    if "failure" in got:
        cfg["failures"] = _failure(r, got["failure"], points, cfg["lines"], rigid_parts[1])
    if "outputs" in got:
        cfg["outputs"] = _outputs(got["outputs"])
    # MoorDyn's defaults for the options the file leaves out, and its contact convention
    cfg["seabed"] = dict(MOORDYN_SEABED, **seabed, contact="surface")
    cfg["solver"] = solver
    return Parsed(cfg, r.warnings, rigid_parts[1], att)


def _no_rigid(r: _Reader, got: dict) -> None:
    """Refuse rods and bodies with their own dynamics, naming the section and the line: only
    ``simulate`` carries them (:mod:`mooring_ros.core.rigid` alone, :mod:`.rigid_lines` with
    lines)."""
    why = ("{what} are simulated by `mooring_ros simulate FILE.dat` only (mooring_ros.core."
           "rigid, with lines mooring_ros.core.rigid_lines); not supported here yet")
    for sid, what in (("rod_types", "rod types"), ("rods", "rods")):
        if sid in got:
            n, header, body = got[sid]
            rows = _rows(r, body, 2)[1]
            if rows:
                raise r.err(rows[0][0], f"section {header.strip('- ')!r} (line {n}): "
                                        + why.format(what=what))
    if "bodies" in got:
        n, header, body = got["bodies"]
        for m, row in _rows(r, body, 2)[1]:
            if len(row) > 1 and row[1].lower() in ("free", "fixed", "fix"):
                raise r.err(m, f"section BODIES (line {n}): body {row[0]} has attachment "
                               f"{row[1]!r}: " + why.format(what="bodies with their own "
                                                                 "dynamics"))


def _rigid(r: _Reader, got: dict):
    """(line number of the first rod or free body, or 0; the rods and free bodies by ID) from
    the ROD TYPES, RODS and BODIES sections (:mod:`.moordyn_rods`); the coupled bodies stay in
    ``got["bodies"]`` for the lines."""
    from . import moordyn_rods

    bodies, first = {}, 0
    if "bodies" in got:
        carrying = _carrying(r, got) if "lines" in got and "rods" in got else frozenset()
        bodies, got["bodies"] = moordyn_rods.free_bodies(r, got["bodies"],
                                                         coupled="lines" not in got,
                                                         carrying=carrying)
        if bodies:
            first = got["bodies"][0]
        if not _rows(r, got["bodies"][2], 2)[1]:
            del got["bodies"]
    types = moordyn_rods.rod_types(r, got["rod_types"]) if "rod_types" in got else {}
    rods = {}
    if "rods" in got:
        coupled = {}
        if "bodies" in got:
            coupled = {_int(r, n, row[0], "BODIES ID"): row for n, row in
                       _rows(r, got["bodies"][2], 2)[1]}
        rods = moordyn_rods.rods(r, got["rods"], types, bodies,
                                 {k: v for k, v in coupled.items() if k not in bodies})
        if rods:
            first = first or got["rods"][0]
    return first, (rods, bodies) if first else None


def _carrying(r: _Reader, got: dict) -> frozenset:
    """The IDs of the Coupled BODIES rows that RODS rows attach to (``Body<n>``): in a file
    with lines, those bodies are rigid objects too (their rods and points move with their
    motion input, :mod:`.rigid_lines`)."""
    coupled = {int(row[0]) for _, row in _rows(r, got["bodies"][2], 2)[1]
               if len(row) > 1 and row[0].isdigit()
               and row[1].lower() in ("coupled", "vessel", "cpld")}
    out = set()
    for _, row in _rows(r, got["rods"][2], 2)[1]:
        m = re.fullmatch(r"body(\d+)(?:pinned)?", row[2].lower()) if len(row) > 2 else None
        if m and int(m.group(1)) in coupled:
            out.add(int(m.group(1)))
    return frozenset(out)


LINE_TYPE_V2 = ("Diam", "Mass/m", "EA", "BA/-zeta", "EI", "Cd", "Ca", "CdAx", "CaAx")
LINE_TYPE_V1 = ("Diam", "MassDen", "EA", "BA/-zeta", "Can", "Cat", "Cdn", "Cdt")


def _environment(r: _Reader, env: dict, source: str) -> None:
    """MoorDyn's defaults for g and the water density where neither the file nor the caller
    gives them (with a note naming each); the depth has none here (MoorDyn-C's is 0, no sea):
    the values still missing are named in one message."""
    for k, v in MOORDYN_DEFAULTS.items():
        if k not in env:
            env[k] = v
            what = {"g": "gravity (g)", "rho_w": "water density (rho)"}[k]
            r.warnings.append(f"{source}: no {what} in OPTIONS: MoorDyn's default {v:g} "
                              f"(give it with {ENV_FLAGS[k]} or environment.{k})")
    missing = [k for k in ("g", "rho_w", "depth") if k not in env]
    if missing:
        what = {"g": "gravity (g)", "rho_w": "water density (rho)",
                "depth": "water depth (WtrDpth)"}
        raise MoorDynFileError(
            f"{source}: no {' and '.join(what[k] for k in missing)} in OPTIONS (files written "
            "for OpenFAST leave it to the glue code; MoorDyn-C's default depth 0 is no sea): "
            f"give {' and '.join(ENV_FLAGS[k] for k in missing)}, the MoorDyn driver file's "
            f"values, or {' and '.join('environment.' + k for k in missing)} in a YAML overlay "
            "(moordyn_file: ...)")


def _table(r: _Reader, n: int, text: str, what: str, folder: Path | None,
           damping: bool = False):
    """The lookup table of a line type entry that names a file (MoorDyn's rule: it holds a
    letter other than e/E), read from the input file's folder; None for a number."""
    if not re.search(r"[a-df-zA-DF-Z]", text) or "|" in text:
        return None
    if folder is None:
        raise r.err(n, f"{what} {text!r}: a table file is read from the input file's folder, "
                       "which is not known here")
    try:
        rows = line_tables.read_table_file(Path(folder) / text, what, MoorDynFileError)
        return [list(x) for x in line_tables.check(rows, f"{text} ({what})", MoorDynFileError,
                                                   damping)]
    except MoorDynFileError as exc:
        raise r.err(n, str(exc)) from None


def _line_types(r: _Reader, sec, folder: Path | None = None) -> dict:
    n0, header, body = sec
    names, rows = _rows(r, body, 2)
    v1 = any(c.lower() == "can" for c in names) and not any(c.lower() == "ei" for c in names)
    cols = LINE_TYPE_V1 if v1 else LINE_TYPE_V2
    out = {}
    for n, row in rows:
        if len(row) < len(cols) + 1:
            raise r.err(n, f"LINE TYPES: expected {len(cols) + 1} columns (TypeName "
                           f"{' '.join(cols)}), got {len(row)}")
        name = row[0]
        if name in out:
            raise r.err(n, f"LINE TYPES: duplicate type name {name!r}")
        vals = dict(zip(cols, row[1:]))
        p = f"line type {name!r}"
        d = _num(r, n, vals["Diam"], f"{p} Diam", positive=True)
        w = _num(r, n, vals[cols[1]], f"{p} {cols[1]}", positive=True)
        visco = viscoelastic.parse(r, n, vals["EA"], vals["BA/-zeta"], p, _num)
        if visco:
            vals = dict(vals, EA=visco["EA"], **{"BA/-zeta": visco["BA"]})
        ea_table = _table(r, n, vals["EA"], f"{p} EA", folder)
        ba_table = _table(r, n, vals["BA/-zeta"], f"{p} BA/-zeta", folder, damping=True)
        EA = (line_tables.last_secant(ea_table) if ea_table else
              _num(r, n, vals["EA"], f"{p} EA", positive=True))
        BA = 0.0 if ba_table else _num(r, n, vals["BA/-zeta"], f"{p} BA/-zeta")
        if v1:
            Ca, CaAx = _num(r, n, vals["Can"], f"{p} Can"), _num(r, n, vals["Cat"], f"{p} Cat")
            Cd, CdAx = _num(r, n, vals["Cdn"], f"{p} Cdn"), _num(r, n, vals["Cdt"], f"{p} Cdt")
            EI = 0.0
        else:
            if re.search(r"[a-df-zA-DF-Z]", vals["EI"]):
                raise r.err(n, f"{p} EI {vals['EI']!r}: a bending stiffness table (nonlinear "
                               "EI) is not supported; give EI as a number")
            EI = _num(r, n, vals["EI"], f"{p} EI", nonneg=True)
            Cd, Ca = _num(r, n, vals["Cd"], f"{p} Cd"), _num(r, n, vals["Ca"], f"{p} Ca")
            CdAx = _num(r, n, vals["CdAx"], f"{p} CdAx")
            CaAx = _num(r, n, vals["CaAx"], f"{p} CaAx")
            if len(row) > len(cols) + 1 and _num(r, n, row[len(cols) + 1], f"{p} Cl") != 0.0:
                r.warn(n, f"{p}: Cl = {row[len(cols) + 1]} ignored (no VIV model)")
        for what, v in (("Cd", Cd), ("Ca", Ca), ("CdAx", CdAx), ("CaAx", CaAx)):
            if v < 0.0:
                raise r.err(n, f"{p} {what}: must be >= 0, got {v!r}")
        if CaAx != 0.0:
            r.warn(n, f"{p}: CaAx = {CaAx:g} ignored (no tangential added mass here)")
        lt = {"mass_per_length": w, "EA": EA, "diameter": d, "Cdn": Cd, "Cdt": math.pi * CdAx,
              "Cmn": Ca}
        if BA < 0.0:
            lt["damping_ratio"] = -BA / 2.0
        else:
            lt["beta"] = BA / EA
        if ea_table:
            lt["EA_table"] = ea_table
        if ba_table:
            lt["BA_table"] = ba_table
        if EI != 0.0:
            lt["EI"] = EI
        if visco:
            lt.update((k, visco[k]) for k in ("EA_d", "BA_d", "EA_d_beta") if k in visco)
        out[name] = lt
    if not out:
        raise r.err(n0, "LINE TYPES: no line types")
    return out


def _bodies(r: _Reader, sec) -> dict:
    n0, header, body = sec
    _, rows = _rows(r, body, 2)
    out = {}
    for n, row in rows:
        if len(row) < 8:
            raise r.err(n, f"BODIES: expected at least 8 columns (ID Attachment X0 Y0 Z0 r0 p0 "
                           f"y0 ...), got {len(row)}")
        bid = _int(r, n, row[0], "BODIES ID")
        att = row[1].lower()
        if att not in ("coupled", "cpld", "vessel"):
            raise r.err(n, f"section BODIES (line {n0}): body {bid} has attachment {row[1]!r}; "
                           "only coupled bodies (driven by a pose input) are supported, not "
                           "bodies with their own dynamics")
        x, y, z = (_num(r, n, v, f"body {bid} {c}") for v, c in zip(row[2:5], "XYZ"))
        rr, pp, yy = (math.radians(_num(r, n, v, f"body {bid} {c}"))
                      for v, c in zip(row[5:8], ("r0", "p0", "y0")))
        extra = [v for v in row[8:] if v.replace("|", "").strip("0.") != ""]
        if extra:
            r.warn(n, f"body {bid}: mass, inertia, volume and drag of a coupled body are "
                      "not modelled (only the line loads on it are computed)")
        out[bid] = {"name": f"body{bid}", "initial_pose": [x, y, z, rr, pp, yy]}
    return out


def _points(r: _Reader, sec, bodies: dict, rigid=None, attached=None):
    points = {}
    used_bodies = dict()
    if sec is None:
        return points, []
    n0, header, body = sec
    _, rows = _rows(r, body, 2)
    for n, row in rows:
        v1 = len(row) >= 12
        if len(row) < 9:
            raise r.err(n, f"POINTS: expected 9 columns (ID Attachment X Y Z Mass Volume CdA "
                           f"Ca), got {len(row)}")
        pid = _int(r, n, row[0], "POINTS ID")
        if pid in points:
            raise r.err(n, f"POINTS: duplicate ID {pid}")
        att = row[1]
        a = att.lower()
        pos = [_num(r, n, v, f"point {pid} {c}") for v, c in zip(row[2:5], "XYZ")]
        mass = _num(r, n, row[5], f"point {pid} Mass", nonneg=True)
        vol = _num(r, n, row[6], f"point {pid} Volume", nonneg=True)
        if v1:
            force = [_num(r, n, v, f"point {pid} F{c}") for v, c in zip(row[7:10], "XYZ")]
            if any(force):
                raise r.err(n, f"point {pid}: external forces FX FY FZ are not supported")
            cda, ca = row[10], row[11]
        else:
            cda, ca = row[7], row[8]
        cda = _num(r, n, cda, f"point {pid} CdA", nonneg=True)
        ca = _num(r, n, ca, f"point {pid} Ca", nonneg=True)
        d = {"name": f"point{pid}", "position": pos}
        m = re.fullmatch(r"(body|vessel|vess|turbine)(\d*)", a)
        if a in ("fixed", "fix", "anchor"):
            d["type"] = "fixed"
        elif a in ("free", "connect", "con", "point"):
            d.update(type="free", mass=mass, volume=vol, CdA=cda, Ca=ca)
        elif a in ("coupled", "cpld"):
            d["type"] = "coupled"
        elif m and (m.group(1) != "body" or m.group(2)):
            if m.group(1) == "body":
                bid = int(m.group(2))
                if rigid and bid in rigid[1]:      # a free or fixed body (moordyn_attach)
                    if mass or vol or cda or ca:
                        raise r.err(n, f"point {pid}: Mass, Volume, CdA and Ca of a point on "
                                       f"body {bid} (MoorDyn adds them to the body) are not "
                                       "supported: give them to the body")
                    moordyn_attach.body_point(d, rigid[1][bid], attached)
                    points[pid] = d
                    continue
                if bid not in bodies:
                    raise r.err(n, f"point {pid}: attachment {att!r} names body {bid}, which "
                                   "is not in a BODIES section")
                b = bodies[bid]
            else:
                num = m.group(2)
                b = {"name": f"vessel{num}" if num else "platform",
                     "initial_pose": [0.0] * 6}
            used_bodies.setdefault(b["name"], b)
            d.update(type="body", body=b["name"])
        else:
            raise r.err(n, f"point {pid}: unknown attachment {att!r} (Fixed, Vessel, Body<n>, "
                           "Coupled, Free)")
        if d["type"] != "free" and (mass or vol or cda or ca):
            r.warn(n, f"point {pid}: Mass, Volume, CdA and Ca of a {att} point have no effect")
        points[pid] = d
    for b in bodies.values():
        if b["name"] not in used_bodies:
            used_bodies[b["name"]] = b
    return points, list(used_bodies.values()) or None


def _end(r: _Reader, n: int, text: str, points: dict, lid: int, col: str, rigid=None,
         att=None) -> str:
    if rigid and moordyn_attach.ROD_END.fullmatch(text):
        by_name = {b.name: b for b in rigid[1].values()}
        name = moordyn_attach.rod_end_point(text, rigid, by_name, points, att)
        if not name:
            raise r.err(n, f"line {lid} {col} {text!r}: no rod with that ID in RODS")
        return name
    if re.fullmatch(r"[Rr]\d+[AaBb]", text):
        raise r.err(n, f"line {lid} {col} {text!r}: no rod with that ID (the file has no "
                       "RODS)")
    pid = _int(r, n, text, f"line {lid} {col}")
    if pid not in points:
        raise r.err(n, f"line {lid} {col}: no point with ID {pid}")
    return points[pid]["name"]


def _world(point: dict, bodies) -> list[float]:
    from .network import Body, Point, world_position

    if point["type"] != "body":
        return point["position"]
    b = {x["name"]: Body(x["name"], tuple(x["initial_pose"])) for x in bodies or []}
    return list(world_position(Point(point["name"], "body", tuple(point["position"]),
                                     point["body"]), b))


def _lines(r: _Reader, sec, types: dict, points: dict, bodies, rigid=None, att=None) -> list:
    n0, header, body = sec
    names, rows = _rows(r, body, 2)
    v1 = len(names) >= 3 and names[2].lower().startswith("unstr")
    out = []
    for n, row in rows:
        if len(row) < 6:
            raise r.err(n, "LINES: expected 7 columns (ID LineType AttachA AttachB UnstrLen "
                           f"NumSegs Outputs), got {len(row)}")
        lid = _int(r, n, row[0], "LINES ID")
        if v1:
            tname, length, nseg, a, b = row[1], row[2], row[3], row[4], row[5]
        else:
            tname, a, b, length, nseg = row[1], row[2], row[3], row[4], row[5]
        if tname not in types:
            raise r.err(n, f"line {lid} LineType: unknown line type {tname!r} (defined: "
                           f"{', '.join(types)})")
        ea = _end(r, n, a, points, lid, "AttachA", rigid, att)
        eb = _end(r, n, b, points, lid, "AttachB", rigid, att)
        if ea == eb:
            raise r.err(n, f"line {lid}: both ends on point {a}")
        L = _num(r, n, length, f"line {lid} UnstrLen")
        if L == 0.0:
            raise r.err(n, f"line {lid} UnstrLen: must not be 0")
        if L < 0.0:
            by_name = {p["name"]: p for p in points.values()}
            pa, pb = _world(by_name[ea], bodies), _world(by_name[eb], bodies)
            L = -L * math.dist(pa, pb)
        segs = _int(r, n, nseg, f"line {lid} NumSegs")
        if segs < 1:
            raise r.err(n, f"line {lid} NumSegs: must be >= 1, got {segs}")
        if any(ln["name"] == f"line{lid}" for ln in out):
            raise r.err(n, f"LINES: duplicate ID {lid}")
        out.append({"name": f"line{lid}", "type": tname, "length": L, "segments": segs,
                    "end_a": ea, "end_b": eb})
    if not out:
        raise r.err(n0, "LINES: no lines")
    return out


def _failure(r: _Reader, sec, points: dict, lines: list, rigid=None) -> list:
    n0, header, body = sec
    _, rows = _rows(r, body, 2)
    out = []
    for n, row in rows:
        if len(row) < 5:
            raise r.err(n, "FAILURE: expected 5 columns (FailureID Point Line(s) FailTime "
                           f"FailTen), got {len(row)}")
        fid = row[0]
        rod = moordyn_attach.rod_end_name(row[1], rigid[0] if rigid else {})
        if rod is not None:                    # a rod end (moordyn_attach)
            if rod not in points:
                raise r.err(n, f"failure {fid} Point {row[1]!r}: no line ends on that rod "
                               "end" if rod else f"failure {fid} Point {row[1]!r}: no rod "
                               "with that ID in RODS")
            pname = rod
        else:
            pid = _int(r, n, row[1], f"failure {fid} Point")
            if pid not in points:
                raise r.err(n, f"failure {fid}: no point with ID {pid}")
            pname = points[pid]["name"]
        lids = [_int(r, n, x, f"failure {fid} Line(s)") for x in row[2].split(",") if x]
        for lid in lids:
            ln = next((x for x in lines if x["name"] == f"line{lid}"), None)
            if ln is None:
                raise r.err(n, f"failure {fid}: no line with ID {lid}")
            if pname not in (ln["end_a"], ln["end_b"]):
                raise r.err(n, f"failure {fid}: line {lid} is not attached to point "
                               f"{row[1]}")
        t = _num(r, n, row[3], f"failure {fid} FailTime", nonneg=True)
        ten = _num(r, n, row[4], f"failure {fid} FailTen", nonneg=True)
        if t == 0.0 and ten == 0.0:
            raise r.err(n, f"failure {fid}: FailTime and FailTen are both 0 (it never fails)")
        f = {"name": f"failure{fid}", "point": pname, "lines": [f"line{x}" for x in lids]}
        if t > 0.0:
            f["time"] = t
        if ten > 0.0:
            f["tension"] = ten
        out.append(f)
    return out


def _outputs(sec) -> list:
    _, _, body = sec
    out = []
    for _, raw in body:
        text = COMMENT.split(raw, 1)[0].strip()
        if not text:
            continue
        if text.upper() == "END":
            break
        out += text.replace(",", " ").split()
    return out


def overlay(data: dict, path: Path, environment: dict | None = None) -> dict:
    """A YAML overlay (``moordyn_file`` plus ``name``, ``description``, ``environment``,
    ``seabed``, ``solver``, ``start_up``) as the config mapping of the MoorDyn file it names,
    completed."""
    allowed = {"moordyn_file", "name", "description", "environment", "seabed", "solver",
               "start_up"}
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ConfigError(f"{path.name}.{unknown[0]}: unknown key in a MoorDyn overlay "
                          f"(allowed: {', '.join(sorted(allowed))})")
    target = Path(str(data["moordyn_file"]))
    if not target.is_absolute():
        target = path.parent / target
    try:
        text = target.read_text()
    except OSError as exc:
        raise ConfigError(f"{path.name}.moordyn_file: cannot read {str(target)!r}: "
                          f"{exc.strerror}") from None
    env = dict(data.get("environment") or {})
    if not isinstance(env, dict):
        raise ConfigError(f"{path.name}.environment: expected a mapping, got {env!r}")
    extra = {k: v for k, v in env.items() if k not in ("g", "rho_w", "depth")}
    env = {k: v for k, v in env.items() if k in ("g", "rho_w", "depth")}
    env.update({k: v for k, v in (environment or {}).items() if v is not None})
    for k, v in env.items():
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ConfigError(f"{path.name}.environment.{k}: expected a number, got {v!r}")
    parsed = parse(text, target.name, environment=env, folder=target.parent)
    for w in parsed.warnings:
        logging.getLogger("mooring_ros.config").warning(w)
    cfg = parsed.config
    cfg["environment"].update(extra)
    if isinstance(data.get("seabed"), str) and data["seabed"].strip().lower() == "none":
        cfg["seabed"] = "none"                  # no seabed, whatever the MoorDyn file says
        data = {k: v for k, v in data.items() if k != "seabed"}
    for key in ("seabed", "solver", "start_up"):
        if key in data:
            if not isinstance(data[key], dict):
                raise ConfigError(f"{path.name}.{key}: expected a mapping, got {data[key]!r}")
            cfg[key] = dict(cfg.get(key) or {}, **data[key])
    for key in ("name", "description"):
        if key in data:
            cfg[key] = str(data[key])
    return cfg


def to_yaml(cfg: dict) -> str:
    """The config mapping as YAML, in a stable readable order."""
    return yaml.safe_dump(cfg, sort_keys=False, default_flow_style=None, width=100)
