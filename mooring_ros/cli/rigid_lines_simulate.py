"""``mooring_ros simulate FILE.dat`` for a MoorDyn v2 file with lines and rods or free bodies
(issue 23): :class:`mooring_ros.core.rigid_lines.RigidLineSystem` for ``--duration`` s from the
file's start (the objects at rest at their input poses, the lines from the file's start-up
around them), a row every ``--output-dt`` s (default 0.05 s): ``--output`` the lines' usual CSV
(tensions, the coupled bodies' wrench), ``--channels`` MoorDyn's channels of the file's OUTPUTS
(or ``--channel-names``): the lines', points' and coupled bodies' (:mod:`mooring_ros.io.channels`)
with the rods' ``ROD<n>...`` and the free bodies' ``BODY<n>...`` (:mod:`mooring_ros.core.rigid`)."""
from __future__ import annotations

import argparse
import csv
import re
import sys
from pathlib import Path

from ..io.motion import MotionError
from .rigid_simulate import NOT_HERE, check_options


def is_rigid_lines_file(spec) -> Path | None:
    """The path of ``spec`` when it is a MoorDyn file with lines and rods or free bodies."""
    from ..core.rigid_lines_driven import rigid_lines_file
    return rigid_lines_file(spec)


def _rigid_channel(name: str, system) -> bool:
    m = re.fullmatch(r"(ROD|BODY)(\d+)\D.*", name.strip().upper())
    if m is None:
        return False
    objs = system.rs.model.rods if m.group(1) == "ROD" else system.rs.model.bodies
    return f"{m.group(1).lower()}{int(m.group(2))}" in [o.name for o in objs]


_POINT = re.compile(r"(?:P|POINT|C|CON)(\d+)(FX|FY|FZ|T|TEN)")


def _object_point(name: str, system):
    """``POINT<n>F*``/``T`` of a point on a rod or body: the net force of its lines' end nodes
    (MoorDyn's Fnet of a point a body carries), or None for the other channels."""
    import numpy as np
    m = _POINT.fullmatch(name.strip().upper())
    cfg, top = system.system.cfg, system.system.topology
    i = int(m.group(1)) - 1 if m else -1
    if not 0 <= i < len(cfg.points) or cfg.points[i].name not in system.attachments:
        return None
    nodes = [int(top.end_nodes[e]) for e, p in enumerate(top.end_points)
             if p == cfg.points[i].name]
    q = m.group(2)
    if q in ("T", "TEN"):
        return lambda s: float(np.linalg.norm(s.net[nodes].sum(axis=0)))
    c = "XYZ".index(q[1])
    return lambda s: float(s.net[nodes, c].sum())


def _channels(names: list[str], system):
    """(names kept, functions of a Sample) of the MoorDyn channels ``names``."""
    from ..io.channels import ChannelError, channel
    import logging
    kept, fns = [], []
    for name in names:
        if _rigid_channel(name, system):
            try:
                system.channel(name)
            except ValueError as exc:
                raise ChannelError(f"--channels: {exc}") from None
            fns.append(lambda s, n=name: system.channel(n))
        else:
            fn = _object_point(name, system) or channel(name, system.system)
            if fn is None:
                logging.getLogger("mooring_ros.channels").warning(
                    f"--channels: channel {name!r} is not supported here: skipped")
                continue
            fns.append(fn)
        kept.append(name.strip().upper())
    return kept, fns


def simulate_rigid_lines(args: argparse.Namespace, path: Path) -> int:
    from ..core import rigid_lines
    from ..io.channels import Sample, channel_names
    from ..io.results import CsvSink, close_sinks
    from .options import environment_args

    dt_out = check_options(args, path, ["motion"] + [x for x in NOT_HERE if x != "channels"],
                           "lines with rods or free bodies, which start at rest from their "
                           "input poses (no motion input)")
    system = rigid_lines.load(path, environment_args(args), dt=args.dt or None)
    s = system.system
    sinks = [CsvSink(args.output, s.names, bodies=s.body_names, time_step=dt_out)]
    chan = None
    try:
        if args.channels:
            names = channel_names(s.cfg.outputs, args.channel_names)
            kept, fns = _channels(names, system)
            if not kept:
                raise MotionError("--channels: none of the channels "
                                  f"{', '.join(names) or '(none requested)'} is supported")
            chan = open(args.channels, "w", newline="")
            w = csv.writer(chan)
            w.writerow(["Time"] + kept)
    except BaseException:
        close_sinks(sinks, keep=False)
        raise
    steps = int(round(args.duration / dt_out))
    try:
        out = system.outputs()
        for k in range(steps + 1):
            if k:
                out = system.advance(dt_out)
            sinks[0].write(out)
            if chan is not None:
                smp = Sample(out, s)
                w.writerow([f"{system.t:.10g}"] + [f"{f(smp):.10g}" for f in fns])
            for msg in getattr(out, "events", None) or ():
                if not args.quiet:
                    print(f"mooring_ros: {msg}", file=sys.stderr)
    finally:
        close_sinks(sinks)
        if chan is not None:
            chan.close()
    if not args.quiet:
        print(f"wrote {steps + 1} rows to {args.output} ({len(system.rods())} rods, "
              f"{len(system.rs.model.bodies)} bodies with their own dynamics, "
              f"{s.lines.n_lines} lines)", file=sys.stderr)
    return 0
