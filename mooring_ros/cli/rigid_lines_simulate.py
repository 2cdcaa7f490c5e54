"""``mooring_ros simulate FILE.dat`` for a MoorDyn v2 file with lines and rods or free bodies
(issue 23): :class:`mooring_ros.core.rigid_lines.RigidLineSystem` for ``--duration`` s from the
file's start (the objects at rest at their input poses, the lines from the file's start-up
around them), a row every ``--output-dt`` s (default 0.05 s): ``--output`` the lines' usual CSV
(tensions, the coupled bodies' wrench), ``--channels`` MoorDyn's channels of the file's OUTPUTS
(or ``--channel-names``): the lines', points' and coupled bodies' (:mod:`mooring_ros.io.channels`)
with the rods' ``ROD<n>...`` and the free bodies' ``BODY<n>...`` (:mod:`mooring_ros.core.rigid`).

``--motion M.dat`` (one MoorDyn driver inputs file: time, 6 columns per coupled body, 6 per
Coupled rod and 3 per CoupledPinned one, 3 per coupled point, a Vessel point one of them as
MoorDyn-C takes it, MoorDyn's order: :func:`~mooring_ros.io.driver_inputs.rigid_lines_config`,
:func:`~mooring_ros.io.driver_inputs.read_rigid_lines_inputs`) moves the coupled objects from
its first sample for ``--duration`` s or the whole file
(:class:`~mooring_ros.core.rigid_lines_driven.DrivenRigidLineSystem` stepped to each output
time on the inputs' cubic Hermite path, as ``simulate --motion`` moves the coupled points of a
file of lines alone); without it they are held at their input poses."""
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

    what = ("lines with rods or free bodies, which start at rest from their input poses "
            "(--motion moves its coupled objects)")
    if args.motion:
        check_options(args, path, [x for x in NOT_HERE if x != "channels"], what, duration=1.0)
        system, drive, duration = _driven(args, path)
        dt_out = check_options(args, path, (), what, duration=duration)
    else:
        dt_out = check_options(args, path, [x for x in NOT_HERE if x != "channels"], what)
        system = rigid_lines.load(path, environment_args(args), dt=args.dt or None)
        drive, duration = None, args.duration
    s = system.system
    bodies = s.body_names if drive is None else system.body_names     # (the coupled rods')
    sinks = [CsvSink(args.output, s.names, bodies=bodies, time_step=dt_out)]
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
    steps = int(round(duration / dt_out))
    try:
        out = system.outputs() if drive is None else drive(0)
        for k in range(steps + 1):
            if k:
                out = system.advance(dt_out) if drive is None else drive(k * dt_out)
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
              f"{sum(b.kind != 'coupled' for b in system.rs.model.bodies)} bodies with their "
              "own dynamics, "
              f"{s.lines.n_lines} lines)", file=sys.stderr)
    return 0


def _driven(args: argparse.Namespace, path: Path):
    """(the system, ``drive(tau)`` stepping it to ``tau`` s after the motion's first sample
    and returning the outputs, the duration to run) of ``--motion``: ``--duration``, else the
    motion's length (a longer one is refused: the motion is not extrapolated)."""
    import numpy as np

    from ..core import rigid_lines
    from ..core.kinematics import Pose, Twist
    from ..core.rigid_lines_driven import DrivenRigidLineSystem
    from ..io.driver_inputs import read_rigid_lines_inputs, rigid_lines_config
    from .options import environment_args

    if len(args.motion) > 1:
        raise MotionError(f"--motion: {path.name} (lines with rods or free bodies) takes one "
                          "driver inputs file moving every coupled object, got "
                          f"{len(args.motion)}: {', '.join(map(repr, args.motion))}")
    cfg, model, attachments = rigid_lines.read(path, environment_args(args),
                                               dt=args.dt or None, driven=True)
    cfg = rigid_lines_config(cfg)                   # its Vessel points: coupled, as MoorDyn-C
    bodies, rods, points = read_rigid_lines_inputs(args.motion[0], cfg, model)
    series = [*bodies.values(), *rods.values(), *points.values()]
    length, t0 = min(m.length for m in series), float(series[0].t[0])
    duration = length if args.duration is None else args.duration
    if duration > length * (1 + 1e-12) + 1e-9:
        raise MotionError(f"--duration: {float(duration)!r} s is longer than the motion of "
                          f"{Path(args.motion[0]).name}, which lasts {length!r} s; omit "
                          "--duration to run the whole file")
    system = DrivenRigidLineSystem(cfg, model, attachments, dt=cfg.solver.dt or None)
    s = system.system
    names = list(s.body_names)
    order = list(s.topology.coupled_points)
    first = Pose.from_euler(*s.cfg.bodies[0].initial_pose)   # (a body the file does not move)

    def drive(tau: float):
        t = t0 + tau
        poses = {n: m(t) for n, m in bodies.items()}
        pose, twist = poses.pop(names[0]) if names[0] in poses else (first, Twist())
        coupled = None
        if order:
            at = [points[n].coordinates(t) for n in order]
            coupled = (np.array([a[0] for a in at]), np.array([a[1] for a in at]))
        rates = {n: m.coordinates(t) for n, m in rods.items()}
        if tau == 0.0:
            return system.initialize(t, pose, twist, bodies=poses or None, coupled=coupled,
                                     rods=rates)
        return system.step(t, pose, twist, bodies=poses or None, coupled=coupled, rods=rates)
    return system, drive, duration
