"""Write a MoorDyn v2 input file that models the same lines as a mooring_ros config.

Used by the cross-code tests and the benchmark (MoorDyn itself is a test-only dependency). The
mapping keeps the physics equal where the two models can be made equal:

- MoorDyn computes buoyancy from its diameter, so its diameter d is the volume-equivalent one,
  pi d^2 / 4 = gamma / rho_c, and the drag and added-mass coefficients are re-referred to it
  (normal drag Cd D / d, axial drag Cdt D / (pi d) since MoorDyn uses the perimeter, added mass
  Cmn D^2 / d^2);
- the internal damping is given explicitly as BA = beta EA (N s), the same as eq. 4.6 here;
- the seabed stiffness and damping per unit length become MoorDyn's per-area kBot = Ksc / d and
  cBot = Dsc / d. MoorDyn has no self-weight preload, so its resting nodes sink by w / Ksc.

For ``mooring_ros convert CONFIG.yaml --output FILE.dat`` the points keep their kinds
(:func:`moordyn_text`); for the cross-code tests the fairleads become coupled points that the
caller drives in world coordinates (:func:`moordyn_input`; the MoorDyn runner that drives
them is the tests' and benchmarks' reference helper, test/moordyn_runner.py).
"""
from __future__ import annotations

import math

from ..core.config import MooringConfig
from ..core.schema import MooringInputError
from ..core.start_up import StartUp


class ExportError(MooringInputError, ValueError):
    """The config has something a MoorDyn input file cannot express."""


def _diameter(lt) -> float:
    """MoorDyn's volume-equivalent diameter: pi d^2 / 4 = gamma / rho_c."""
    return math.sqrt(4.0 * lt.mass_per_length / (math.pi * lt.rho_c))


def moordyn_text(cfg: MooringConfig, *, coupled_world=None, dt: float | None = None,
                 scheme: str | None = "RK4", friction: float | None = None,
                 tmax_ic: float | None = None, warnings: list | None = None,
                 wave_kin: int = 0, thresh_ic: float | None = None) -> str:
    """A MoorDyn v2 input file of ``cfg``.

    Points keep their kinds: fixed -> Fixed, free -> Free (Mass, Volume, CdA, Ca), coupled ->
    Coupled; body points -> Vessel (one body named ``platform``, in its frame, as MoorDyn's driver
    and OpenFAST use them) or Body<n> of coupled BODIES. With ``coupled_world`` (world positions,
    one per body point, in the order of ``cfg.points``) body points become Coupled points at
    those positions instead: the form the cross-code tests drive through MoorDyn's Python API.
    Notes that do not stop the export (inexact mappings) are appended to ``warnings``.
    """
    env = cfg.environment
    notes = warnings if warnings is not None else []
    if any(c != 0.0 for c in env.current) or env.current_profile:
        raise ExportError(f"environment.current: {list(env.current)}: a MoorDyn input file has "
                          "no uniform current")
    if env.waves.type != "none" and not wave_kin:
        notes.append(f"environment.waves: the {env.waves.type} sea is not exported (MoorDyn "
                     "reads its wave kinematics from its own files)")
    out = ["--------------------- MoorDyn Input File ------------------------------------",
           f"{cfg.name}: exported by mooring_ros",
           "----------------------- LINE TYPES ------------------------------------------",
           "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
           "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)"]
    used = []
    for ln in cfg.lines:
        if ln.type.name not in used:
            used.append(ln.type.name)
    dia = {}
    for name in used:
        lt = cfg.line_types[name]
        d = _diameter(lt)
        dia[name] = d
        if lt.compression:
            notes.append(f"line_types.{name}.compression: MoorDyn lines carry no compression")
        if lt.beta is None:
            BA = -2.0 * (lt.damping_ratio or 0.0)     # MoorDyn's zeta is twice ours
        else:
            BA = lt.beta * lt.EA
        for key in ("EA_table", "BA_table"):
            if getattr(lt, key) is not None:
                notes.append(f"line_types.{name}.{key}: MoorDyn reads a table from a file; "
                             f"written as {'its EA' if key == 'EA_table' else 'BA 0'}")
        if lt.BA_table is not None:
            BA = 0.0
        EA, BA = f"{lt.EA:.10g}", f"{BA:.10g}"
        if lt.EA_d:                 # viscoelastic (ElasticMod 2): EAs|EAd, BAs|BAd
            EA, BA = f"{EA}|{lt.EA_d:.10g}", f"{BA}|{lt.BA_d:.10g}"
            if lt.EA_d_beta:        # (ElasticMod 3): EAs|alphaMBL|vbeta
                EA = f"{EA}|{lt.EA_d_beta:.10g}"
        out.append(f"{name} {d:.10g} {lt.mass_per_length:.10g} {EA} {BA} "
                   f"{lt.EI:.10g} "
                   f"{lt.Cdn * lt.diameter / d:.10g} {lt.Cmn * lt.diameter ** 2 / d ** 2:.10g} "
                   f"{lt.Cdt * lt.diameter / (math.pi * d):.10g} 0")
    bodies = [b.name for b in cfg.bodies] or ["platform"]
    vessel = coupled_world is None and len(bodies) == 1 and bodies[0] == "platform"
    if coupled_world is None and not vessel:
        out += ["---------------------- BODIES ---------------------------------------",
                "ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG* I* Volume CdA* Ca*",
                "(#) (word) (m) (m) (m) (deg) (deg) (deg) (kg) (m) (kg-m^2) (m^3) (m^2) (-)"]
        for i, b in enumerate(cfg.bodies):
            x, y, z, r, p, yw = b.initial_pose
            out.append(f"{i + 1} Coupled {x:.10g} {y:.10g} {z:.10g} {math.degrees(r):.10g} "
                       f"{math.degrees(p):.10g} {math.degrees(yw):.10g} 0 0 0 0 0 0")
    out += ["---------------------- POINTS --------------------------------",
            "ID Attachment X Y Z Mass Volume CdA Ca",
            "(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)"]
    ids = {}
    k = 0
    for i, pt in enumerate(cfg.points):
        ids[pt.name] = i + 1
        x, y, z = pt.position
        att = {"fixed": "Fixed", "free": "Free", "coupled": "Coupled"}.get(pt.kind)
        if pt.kind == "body":
            if coupled_world is not None:
                att = "Coupled"
                x, y, z = coupled_world[k]
                k += 1
            else:
                att = "Vessel" if vessel else f"Body{bodies.index(pt.body) + 1}"
        out.append(f"{i + 1} {att} {x:.10g} {y:.10g} {z:.10g} {pt.mass:.10g} "
                   f"{pt.volume:.10g} {pt.CdA:.10g} {pt.Ca:.10g}")
    out += ["---------------------- LINES --------------------------------------",
            "ID LineType AttachA AttachB UnstrLen NumSegs Outputs",
            "(#) (name) (#) (#) (m) (-) (-)"]
    line_ids = {}
    for j, ln in enumerate(cfg.lines):
        line_ids[ln.name] = j + 1
        out.append(f"{j + 1} {ln.type.name} {ids[ln.end_a]} {ids[ln.end_b]} {ln.length:.10g} "
                   f"{ln.segments} -")
    if cfg.failures:
        out += ["---------------------- FAILURE ----------------------",
                "FailureID Point Line(s) FailTime FailTen",
                "() () (,) (s_or_0) (N_or_0)"]
        for i, f in enumerate(cfg.failures):
            lids = ",".join(str(line_ids[x]) for x in f.lines)
            out.append(f"{i + 1} {ids[f.point]} {lids} {f.time or 0:.10g} {f.tension or 0:.10g}")
    sb = cfg.seabed
    if sb.bathymetry is not None and sb.has_contact:
        notes.append("seabed.bathymetry: not exported (MoorDyn reads it from a SeafloorFile); "
                     "written as the flat WtrDpth")
    if sb.stiffness_per_area > 0.0 or sb.damping_per_area > 0.0 or not sb.has_contact:
        kbot, cbot = sb.stiffness_per_area, sb.damping_per_area
        if sb.damping > 0.0 or sb.stiffness > 0.0:
            raise ExportError("seabed: give stiffness and damping both per length or both per "
                              "area to export")
    else:
        d0 = dia[cfg.lines[0].type.name]
        kbot, cbot = sb.stiffness / d0, sb.damping / d0
        if len({round(x, 12) for x in dia.values()}) > 1:
            notes.append("seabed.stiffness: per unit length here, per area in MoorDyn; kBot and "
                         f"cBot use the diameter of line type {cfg.lines[0].type.name!r}, so "
                         "the contact of the other types differs (use stiffness_per_area)")
    if sb.has_contact and sb.contact != "surface":
        notes.append(f"seabed.contact: {sb.contact!r} (resting nodes on the bed) has no MoorDyn "
                     "counterpart; MoorDyn's spring starts at the bed surface (seabed.contact "
                     "surface), so its resting nodes sink w / Ksc into the bed")
    out += ["---------------------- OPTIONS -----------------------------------------"]
    if dt is None:
        dt = cfg.solver.dt
    if dt:
        out.append(f"{dt:.10g} dtM")
    if scheme is None:
        scheme = {"rk4": "RK4"}.get(cfg.solver.integrator)
        if scheme is None:
            notes.append(f"solver.integrator: {cfg.solver.integrator!r} has no MoorDyn "
                         "counterpart; MoorDyn uses its own default")
    if scheme:
        out.append(f"{scheme} tScheme")
    out += [f"{env.g:.10g} g",
            f"{env.rho_w:.10g} rho",
            f"{env.depth:.10g} WtrDpth",
            f"{kbot:.10g} kBot",
            f"{cbot:.10g} cBot"]
    if tmax_ic is not None:
        out.append(f"{tmax_ic:.10g} TmaxIC")
    if thresh_ic is not None:
        out.append(f"{thresh_ic:.10g} threshIC")
    if tmax_ic is None and thresh_ic is None:
        out += _start_up_options(cfg.start_up)
    out.append("0 writeLog")
    if friction is None and sb.has_friction and sb.friction_model == "moordyn":
        out += [f"{sb.friction_normal:.10g} FrictionCoefficient",
                f"{sb.friction_damping:.10g} FricDamp"]       # MoorDyn's own friction model
    elif friction is None and sb.has_friction:
        if sb.friction_tangential == sb.friction_normal:
            out.append(f"{sb.friction_normal:.10g} FrictionCoefficient")
        else:
            out += [f"{sb.friction_normal:.10g} MU_KT", f"{sb.friction_tangential:.10g} MU_KA"]
        notes.append("seabed friction: MoorDyn's Coulomb model has no stick springs "
                     "(friction_stiffness); the friction forces differ in detail")
    elif friction:
        out.append(f"{friction:.10g} FrictionCoefficient")
        if sb.friction_model == "moordyn" and sb.friction_damping != 200.0:
            out.append(f"{sb.friction_damping:.10g} FricDamp")
    if wave_kin:
        out.append(f"{wave_kin} WaveKin")
    out += ["------------------------- OUTPUTS -----------------------------------------"]
    out += list(cfg.outputs)
    out += ["END",
            "------------------------- need this line ----------------------------------"]
    return "\n".join(out) + "\n"


def _start_up_options(su) -> list[str]:
    """The config's start_up (core/start_up.py) as MoorDyn's initial-condition options, none
    for the defaults (a config that says nothing about its start)."""
    if su == StartUp():
        return []
    return [f"{0.0 if su.method == 'unrelaxed' else su.tmax:.10g} TmaxIC",
            f"{su.threshold:.10g} threshIC", f"{su.dt:.10g} dtIC",
            f"{su.cd_scale:.10g} CdScaleIC",
            f"{1 if su.relaxation == 'dynamic' else 0} ICgenDynamic"]


def moordyn_input(cfg: MooringConfig, fairleads_world, dt: float, scheme: str = "RK4",
                  friction: float = 0.0, tmax_ic: float = 20.0, wave_kin: int = 0,
                  thresh_ic: float | None = None) -> str:
    """The cross-check form of :func:`moordyn_text`: body points as Coupled points placed at
    ``fairleads_world`` (one per body point, in the order of ``cfg.points``); ``wave_kin`` 1:
    the wave kinematics are set from outside (test/moordyn_runner.py); ``thresh_ic``: MoorDyn's
    threshIC, the convergence threshold of its initial-condition solve."""
    return moordyn_text(cfg, coupled_world=fairleads_world, dt=dt, scheme=scheme,
                        friction=friction, tmax_ic=tmax_ic, wave_kin=wave_kin,
                        thresh_ic=thresh_ic)
