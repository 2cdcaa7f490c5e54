"""``mooring_ros simulate FILE.dat`` for a MoorDyn v2 file of rods and free bodies without lines
(issue 23): :class:`mooring_ros.core.rigid.RigidSystem` from the file's input poses at rest for
``--duration`` s, a CSV row every ``--output-dt`` s (default 0.05 s) of the file's OUTPUTS
channels, or without any, every rod's ``ROD<n>P{X,Y,Z}``, ``RX``, ``RY``, ``SUB`` and every
body's ``BODY<n>P{X,Y,Z}``, ``R{X,Y,Z}``. A file with lines goes the usual way."""
from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

from ..core.config import config_path
from ..io.motion import MotionError

#: the options of ``simulate`` that have no meaning for rods and bodies alone
NOT_HERE = ("motion", "harmonic", "rao", "platform", "initial_offset", "external_force",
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


def check_options(args: argparse.Namespace, path: Path, refused, what: str) -> float:
    """Refuse the options ``refused`` (a file of ``what``) and a missing ``--duration``; the
    output interval (``--output-dt``, default 0.05 s)."""
    for name in refused:
        if getattr(args, name, None):
            raise MotionError(f"--{name.replace('_', '-')}: {path.name} has {what}")
    if args.duration is None or not (args.duration > 0.0):
        raise MotionError(f"--duration: required and > 0 for {path.name} ({what.split(',')[0]})"
                          f", got {args.duration!r}")
    dt_out = args.output_dt or 0.05
    if not (dt_out > 0.0):
        raise MotionError(f"--output-dt: must be > 0, got {dt_out!r}")
    return dt_out


def simulate_rigid(args: argparse.Namespace, path: Path) -> int:
    from ..core.rigid import RigidSystem, load_model

    dt_out = check_options(args, path, NOT_HERE, "rods and free bodies only, which start at "
                           "rest from their input poses (no motion input, no lines)")
    model = load_model(path)
    system = RigidSystem(model, dt=args.dt or None)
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
    steps = int(round(args.duration / dt_out))
    with open(args.output, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time"] + wanted)
        w.writerow([f"{system.t:.6f}"] + [repr(system.channel(c)) for c in wanted])
        for _ in range(steps):
            system.advance(dt_out)
            w.writerow([f"{system.t:.6f}"] + [repr(system.channel(c)) for c in wanted])
    if not args.quiet:
        print(f"wrote {steps + 1} rows to {args.output} ({len(model.rods)} rods, "
              f"{len(model.bodies)} free bodies)", file=sys.stderr)
    return 0
