"""``mooring_ros simulate FILE.dat`` for a MoorDyn v2 file of rods and free bodies without lines
(issue 23): :class:`mooring_ros.core.rigid.RigidSystem` from the file's input poses at rest for
``--duration`` s, a CSV row every ``--output-dt`` s (default 0.05 s) of the file's OUTPUTS
channels, or without any, every rod's ``ROD<n>P{X,Y,Z}``, ``RX``, ``RY``, ``SUB`` and every
body's ``BODY<n>P{X,Y,Z}``, ``R{X,Y,Z}``. ``--motion M.dat`` moves the file's coupled bodies
and rods (a MoorDyn driver inputs file: time, then 6 columns per Coupled body, 6 per Coupled
rod and 3 per CoupledPinned one, by number:
:func:`~mooring_ros.io.driver_inputs.read_rigid_inputs`), from its first sample, for
``--duration`` s or the whole file. A file with lines goes the usual way."""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from ..core.config import config_path
from ..io.motion import MotionError

#: the options of ``simulate`` that have no meaning for rods and bodies alone
NOT_HERE = ("harmonic", "rao", "platform", "initial_offset", "external_force",
            "channels", "mode", "integrator")


def is_rigid_file(spec) -> Path | None:
    """The path of ``spec`` when it is a MoorDyn file of rods or free bodies without lines."""
    try:
        p = config_path(spec)
        up = p.read_text().upper()
    except Exception:              # (the usual path names what is wrong with it)
        return None
    heads = [ln for ln in up.splitlines() if ln.strip().startswith("---")
             and any(ch.isalpha() for ch in ln)]
    lines = ("LINE TYPE", "LINE DICT", "LINES", "LINE LIST", "LINE PROP")
    if any(k in ln for ln in heads for k in lines):
        return None
    if not any(k in ln for ln in heads for k in ("ROD TYPE", "RODS", "BODIES")):
        return None
    return p


def check_options(args: argparse.Namespace, path: Path, refused, what: str,
                  duration: float | None = None) -> float:
    """Refuse the options ``refused`` (a file of ``what``) and a missing or non-positive
    duration (``duration``, else ``--duration``); the output interval (``--output-dt``,
    default 0.05 s)."""
    for name in refused:
        if getattr(args, name, None):
            raise MotionError(f"--{name.replace('_', '-')}: {path.name} has {what}")
    duration = args.duration if duration is None else duration
    if duration is None or not (duration > 0.0):
        raise MotionError(f"--duration: required and > 0 for {path.name} ({what.split(',')[0]})"
                          f", got {duration!r}")
    dt_out = args.output_dt or 0.05
    if not (dt_out > 0.0):
        raise MotionError(f"--output-dt: must be > 0, got {dt_out!r}")
    return dt_out


def simulate_rigid(args: argparse.Namespace, path: Path) -> int:
    from ..core.rigid import RigidSystem, load_model

    what = ("rods and free bodies only, which start at rest from their input poses (no lines; "
            "--motion moves its coupled bodies and rods)")
    check_options(args, path, NOT_HERE, what, duration=1.0)     # the options, before the file
    model = load_model(path)
    motion, duration = _motion(args, path, model)
    dt_out = check_options(args, path, (), what, duration=duration)
    t_zero = min((float(m.t[0]) for m in motion.values()), default=0.0)
    system = RigidSystem(model, dt=args.dt or None, motion=motion, t_zero=t_zero)
    from ..core.moordyn_file import parse
    wanted = [c for c in parse(path.read_text(), path.name, rigid=True).config["outputs"]
              if c.upper().startswith(("ROD", "BODY"))]
    if not wanted:
        for r in model.rods:
            n = r.name[3:]
            wanted += [f"ROD{n}P{c}" for c in "XYZ"] + [f"ROD{n}RX", f"ROD{n}RY", f"ROD{n}SUB"]
        for b in model.bodies:
            n = b.name[4:]
            wanted += [f"BODY{n}P{c}" for c in "XYZ"] + [f"BODY{n}R{c}" for c in "XYZ"]
    for c in wanted:
        try:
            system.channel(c)
        except ValueError as exc:
            raise MotionError(f"{path.name} OUTPUTS: {exc}") from None
    steps = int(round(duration / dt_out))
    with open(args.output, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + wanted)
        w.writerow([f"{system.t:.6f}"] + [repr(system.channel(c)) for c in wanted])
        for _ in range(steps):
            system.advance(dt_out)
            w.writerow([f"{system.t:.6f}"] + [repr(system.channel(c)) for c in wanted])
    if not args.quiet:
        print(f"wrote {steps + 1} rows to {args.output} ({len(model.rods)} rods, "
              f"{len(model.bodies)} bodies)", file=sys.stderr)
    return 0


def _motion(args, path: Path, model) -> tuple[dict, float | None]:
    """The coupled bodies' and rods' motion sources of ``--motion`` (or none) and the
    duration to run: ``--duration``, else the motion file's length (a longer one is refused:
    the motion is not extrapolated)."""
    if not getattr(args, "motion", None):
        return {}, args.duration
    from ..io.driver_inputs import read_rigid_inputs
    if len(args.motion) > 1:
        raise MotionError(f"--motion: {path.name} (rods and free bodies) takes one driver "
                          f"inputs file moving every coupled body and rod, got {len(args.motion)}: "
                          f"{', '.join(map(repr, args.motion))}")
    motion = read_rigid_inputs(args.motion[0], model)
    length = min(m.length for m in motion.values())
    if args.duration is None:
        return motion, length
    if args.duration > length * (1 + 1e-12) + 1e-9:
        raise MotionError(f"--duration: {float(args.duration)!r} s is longer than the motion "
                          f"of {Path(args.motion[0]).name}, which lasts {length!r} s; omit "
                          "--duration to run all of it")
    return motion, args.duration
