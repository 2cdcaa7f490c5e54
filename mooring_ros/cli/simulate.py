"""``mooring_ros simulate``: a mooring system through prescribed motion (or, with
``--platform``, under a floating platform: :mod:`mooring_ros.cli.coupled`).

    mooring_ros simulate CONFIG --duration S [--harmonic [NAME:]DOF AMPLITUDE PERIOD]...
        [--ramp S] [--motion [NAME=]MOTION.csv... | --rao RAO.csv]
        [--mode dynamic|quasi-static] [--dt DT] [--output-dt DT] --output OUT.csv
    mooring_ros simulate CONFIG --platform PLATFORM --duration S [--initial-offset DOF VALUE]...
        [--external-force FORCE.csv] --output OUT.csv      (coupled: the platform floats)

CONFIG is a YAML path, a MoorDyn v2 input file (told by its content) or the name of a shipped
config (``ecn_conf1``, ``oc4_semisubmersible``...). ``--dt 0`` is automatic, as solver.dt 0.
"""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from . import startup
from ..core import config as cfgmod
from ..core import model
from ..core.config import load_config
from ..core.kinematics import DOFS
from ..core.system import MooringSystem
from ..io.motion import (POINT_AXES, Harmonic, HarmonicMotion, MotionError, MultiBodyMotion,
                         PointHarmonic, PointSeries, RaoMotion, TimeSeriesMotion,
                         is_named_csv)
from ..io.driver_inputs import read_driver_inputs
from ..io.failure_messages import FailureMessages
from ..io.moordyn_driver import is_driver_file
from ..io.motion_kinks import warn_velocity_kinks
from ..io.parquet import is_parquet
from ..io.results import CsvSink, Progress, close_sinks, run
from ..session.pose_rules import run_guard
from .options import (AXES, add_environment, environment_args, finite, strain,
                      tearing_options)

HELP = "run a mooring system through prescribed platform motion"
_log = logging.getLogger("mooring_ros.cli")


def warn_accuracy(system, cfg, which: str) -> None:
    """Warn (stderr) when the step control's error estimate stayed above ``solver.tolerance``
    in any of its checks (the node reports the same count on /diagnostics): at a fixed step
    nothing refines it, and a snap the step cannot follow goes on without a word otherwise
    (generalized_alpha on ECN Conf. 2 at 8 times the explicit step: tensions 200 times too
    high)."""
    exceeded = int(getattr(system, "accuracy_exceeded", 0) or 0)
    if exceeded <= 0:
        return
    checks = int(getattr(system, "accuracy_checks", 0) or 0)
    fixed = cfg.solver.dt > 0.0
    hint = ("leave the step to the accuracy control (solver.dt: auto) or give a smaller one"
            if fixed else "the control reached its finest step: more segments or a smaller "
            "solver.dt may be needed")
    print(f"mooring_ros: warning: the step control's error estimate stayed above "
          f"solver.tolerance {system.tolerance:g} in {exceeded} of {checks} checks at {which}"
          + (f" ({system.dt:.4g} s)" if fixed else "")
          + f": the results may not be converged; {hint}", file=sys.stderr)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", help="mooring YAML, a MoorDyn v2 input file (such as "
                                       "lines.dat: told by its content, see docs/moordyn.md), "
                                       "a MoorDyn driver file (md_driver.inp), or the name of a "
                                       "shipped config: " + ", ".join(cfgmod.shipped_names()))
    parser.add_argument("--duration", type=finite,
                        help="simulated time, s (required with --harmonic; with --motion the "
                             "motion's length, which it may not exceed)")
    parser.add_argument("--harmonic", nargs=3, action="append", default=[],
                        metavar=("[NAME:]DOF", "AMPLITUDE", "PERIOD"),
                        help=f"add A sin(2 pi t / T) to DOF ({', '.join(DOFS)}); m or rad, s; "
                             "of the first body, or of body NAME with NAME:DOF, or along x, y or z "
                             "of coupled point NAME with NAME:x (world axes, m); repeatable")
    parser.add_argument("--ramp", type=finite, default=0.0,
                        help="start the harmonic motion smoothly over this many seconds "
                             "(default 0)")
    parser.add_argument("--motion", action="append", default=[], metavar="[NAME=]FILE",
                        help="CSV time series time,x,y,z,roll,pitch,yaw (or a MoorDyn driver "
                             "motion file) of the first body, or of body NAME with NAME=FILE; of a "
                             "coupled point NAME, NAME=FILE with time,x,y,z (world, m); repeatable")
    parser.add_argument("--rao", help="CSV of response amplitude operators: the platform moves in "
                                      "the config's sea (environment.waves)")
    parser.add_argument("--mode", choices=cfgmod.MODES, help="override solver.mode")
    parser.add_argument("--integrator", choices=cfgmod.INTEGRATORS,
                        help="override solver.integrator")
    parser.add_argument("--dt", type=finite,
                        help="internal solver time step, s (override solver.dt)")
    parser.add_argument("--output-dt", type=finite, default=None,
                        help="output interval for harmonic motion, s (default: the config's "
                             "output_dt, a MoorDyn file's dtOut, else 0.01)")
    parser.add_argument("--wrench-axes", choices=AXES, default="world",
                        help="axes of the force and moment columns (default world; mooring_node "
                             "publishes platform axes by default)")
    tearing_options(parser)
    parser.add_argument("--output", required=True,
                        help="results CSV ('-': standard output), or Parquet with a "
                             ".parquet (.pq) name: the same columns and doubles, for large runs "
                             "(needs pyarrow)")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    parser.add_argument("--channels", metavar="CHANNELS.csv",
                        help="also write the config's MoorDyn OUTPUTS channels under MoorDyn's "
                             "names")
    parser.add_argument("--channel-names", metavar="A,B,...",
                        help="with --channels: these channels instead of the config's OUTPUTS "
                             "(+A,B,...: in addition to them)")
    parser.add_argument("--platform", help="floating platform YAML (or a shipped platform's name): "
                                           "the platform moves under the moorings instead of "
                                           "prescribed motion")
    parser.add_argument("--initial-offset", nargs=2, action="append", default=[],
                        metavar=("DOF", "VALUE"),
                        help="--platform: start displaced from the static equilibrium (m or rad); "
                             "repeatable")
    parser.add_argument("--external-force", metavar="CSV",
                        help="--platform: external wrench time,force_x..moment_z (world axes, N, "
                             "N m about the platform origin)")
    add_environment(parser)


def _harmonic(values: list[str]) -> Harmonic:
    dof, amp, per = values
    try:
        return Harmonic(dof, float(amp), float(per))
    except ValueError as exc:
        if isinstance(exc, MotionError):
            raise
        raise MotionError(f"--harmonic: AMPLITUDE and PERIOD must be numbers, got "
                          f"{amp!r} {per!r}") from None


def _body_of(flag: str, text: str, sep: str, names: list[str],
             points: list[str] = ()) -> tuple[str, str]:
    """``NAME<sep>REST`` -> (NAME, REST), NAME a body or a coupled point (``points``); without
    ``sep`` the first body's. An unknown NAME is an error naming the flag and the value (a
    --motion file whose name has '=' in it is still a file)."""
    if sep not in text:
        return names[0], text
    name, rest = text.split(sep, 1) if sep == "=" else text.rsplit(sep, 1)
    if name in names and name in points:
        raise MotionError(f"{flag}: {name!r} in {text!r} is both a body and a coupled point; "
                          "rename one of them in the config")
    if name in names or name in points:
        return name, rest
    if sep == "=" and Path(text).exists():
        return names[0], text
    known = f"the config's bodies: {', '.join(names)}"
    if points:
        known += f"; coupled points: {', '.join(points)}"
    what = "body or coupled point" if points else "body"
    raise MotionError(f"{flag}: unknown {what} {name!r} in {text!r} ({known})")


def body_motions(args: argparse.Namespace, cfg):
    """The config to run and the prescribed motion of every body and coupled point from
    ``--motion [NAME=]FILE`` and ``--harmonic [NAME:]DOF A T`` (the plain forms are the first
    body's; bodies given neither stay at their initial poses, coupled points at their
    configured positions, with a warning). A plain ``--motion`` file that is not a named CSV
    is a MoorDyn driver inputs file for all the coupled objects
    (:func:`~mooring_ros.io.driver_inputs.read_driver_inputs`: its Vessel points given one by
    one make them coupled points of the config returned)."""
    names = [b.name for b in cfg.bodies]
    points = [p.name for p in cfg.points if p.kind == "coupled"]   # lines.coupled_points
    if not (args.ramp >= 0.0):
        raise MotionError(f"--ramp: must be >= 0, got {args.ramp!r}")

    def what(name):
        return f"coupled point {name!r}" if name in points else f"body {name!r}"
    files: dict[str, str] = {}
    driver = None
    for text in args.motion:
        name, path = _body_of("--motion", text, "=", names, points)
        named = "=" in text and text.split("=", 1)[0] in names + points
        if not named and not is_named_csv(path):
            if driver is not None or name in files:
                raise MotionError(f"--motion: the driver inputs file {path!r} moves every "
                                  "coupled object; give it alone")
            driver = path
            continue
        if name in files or (driver is not None and name == names[0]):
            raise MotionError(f"--motion: {what(name)} is given twice ({files.get(name, driver)!r}"
                              f" and {path!r})")
        files[name] = path
    from_driver: dict = {}
    moved_driver: dict = {}
    if driver is not None:
        cfg, from_driver, moved_driver = read_driver_inputs(driver, cfg)
        points = [p.name for p in cfg.points if p.kind == "coupled"]
        for n in list(files) + [_body_of("--harmonic", d, ":", names, points)[0]
                                for d, _, _ in args.harmonic]:
            if n in from_driver or n in moved_driver:
                raise MotionError(f"--motion: {what(n)} is moved by the driver inputs file "
                                  f"{driver!r} and given again")
    harmonics: dict[str, list] = {}
    for dof, amp, per in args.harmonic:
        name, d = _body_of("--harmonic", dof, ":", names, points)
        if name in points and d not in POINT_AXES:
            raise MotionError(f"--harmonic: {what(name)} moves along x, y or z, got {d!r} in "
                              f"{dof!r}")
        h = _harmonic(["surge" if name in points else d, amp, per])   # checks the numbers
        harmonics.setdefault(name, []).append((d, h.amplitude, h.period))
    for name in files:
        if name in harmonics:
            raise MotionError("--motion and --harmonic: give one or the other"
                              + (f" for {what(name)}" if len(names) > 1 or points else ""))
    motions: dict = dict(from_driver)
    for name, path in files.items():
        if name not in points:
            motions[name] = TimeSeriesMotion.from_file(path)
            warn_velocity_kinks(motions[name].t, motions[name].q, f"--motion {path}")
    initial = {b.name: b.initial_pose for b in cfg.bodies}
    for name, hs in harmonics.items():
        if name not in points:
            motions[name] = HarmonicMotion([Harmonic(*h) for h in hs], initial[name],
                                           ramp=args.ramp)
    at = {n: cfg.point(n).position for n in points}
    moved = dict(moved_driver)
    moved.update({n: PointSeries.from_csv(files[n], n) for n in points if n in files})
    for n in points:
        if n in files:
            warn_velocity_kinks(moved[n].t, moved[n].q, f"--motion {n}={files[n]}", POINT_AXES)
    moved.update({n: PointHarmonic(harmonics[n], at[n], ramp=args.ramp)
                  for n in points if n in harmonics})
    for n in points:
        if n not in moved:
            _log.warning(f"coupled point {n!r} has no --motion {n}=FILE or --harmonic {n}:AXIS: "
                         "it stays at its configured position "
                         f"({', '.join(f'{c:g}' for c in at[n])}) m")
    return cfg, MultiBodyMotion(names[0], {n: motions[n] for n in names if n in motions},
                                initial, moved, at)


def _guard(system: MooringSystem, args: argparse.Namespace):
    """mooring_node's checks of a pose (session.pose_rules: tearing, water column)
    before every step, or None. On a network every line whose two ends are prescribed (fixed,
    body or coupled points) is checked on the bodies' poses and the coupled points' positions
    of that step."""
    if args.no_tearing_check:
        return None
    return run_guard(system, strain(args))


class _FirstRow:
    """Sink after the CSV's: the start-up is over once the first row is written
    (:func:`mooring_ros.cli.startup.resume`)."""

    def write(self, out) -> None:
        startup.resume()

    def write_block(self, block) -> None:
        startup.resume()

    def close(self) -> None:
        startup.resume()


def main(args: argparse.Namespace) -> int:
    """``mooring_ros simulate``; the collector rests until the first row is written."""
    startup.pause()
    try:
        return _simulate(args)
    finally:
        startup.resume()


def _simulate(args: argparse.Namespace) -> int:
    if is_driver_file(args.config):
        from .moordyn_driver import driver_run
        return run_prescribed(args, *driver_run(args))
    from .rigid_simulate import is_rigid_file, simulate_rigid
    rigid = is_rigid_file(args.config)
    if rigid is not None:               # rods and free bodies without lines (issue 23)
        return simulate_rigid(args, rigid)
    from .rigid_lines_simulate import is_rigid_lines_file, simulate_rigid_lines
    rigid = is_rigid_lines_file(args.config)
    if rigid is not None:               # lines with rods or free bodies (issue 23)
        return simulate_rigid_lines(args, rigid)
    cfg = load_config(args.config, environment_args(args))
    cfg = cfg.overridden(mode=args.mode, integrator=args.integrator, dt=args.dt)
    if args.platform or args.initial_offset or args.external_force:
        if args.duration is None:
            raise MotionError("--duration: required with --platform (the platform moves "
                              "freely for that long)")
        startup.resume()
        from .coupled import simulate_coupled
        return simulate_coupled(args, cfg)
    if args.duration is not None and not (args.duration > 0.0):
        raise MotionError(f"--duration: must be > 0, got {args.duration!r}")
    if args.output_dt is None:
        args.output_dt = cfg.output_dt or 0.01
    if not (args.output_dt > 0.0):
        raise MotionError(f"--output-dt: must be > 0, got {args.output_dt!r}")
    if args.rao:
        if args.motion or args.harmonic:
            raise MotionError("--motion, --harmonic and --rao: give only one of them")
        if cfg.environment.waves.type == "none":
            raise MotionError("--rao: the config has no environment.waves to respond to")
        if args.duration is None:
            raise MotionError("--duration: required with --rao (the sea has no end)")
        motion = RaoMotion.from_csv(args.rao, cfg.environment.sea(), cfg.initial_pose)
        for n in (p.name for p in cfg.points if p.kind == "coupled"):
            _log.warning(f"coupled point {n!r}: --rao moves the body only; the point stays at "
                         "its configured position")
    else:
        cfg, motion = body_motions(args, cfg)
    parts = list(getattr(motion, "motions", {}).values()) + list(getattr(motion, "points",
                                                                         {}).values())
    if args.duration is not None and not any(isinstance(m, TimeSeriesMotion) for m in parts):
        model.check_rows(args.duration / args.output_dt + 1, f"--duration {args.duration!r} s "
                         f"at --output-dt {args.output_dt!r} s", error=MotionError)
    times = motion.times(args.duration, args.output_dt)
    return run_prescribed(args, cfg, motion, times)


def run_prescribed(args: argparse.Namespace, cfg, motion, times, rows=None) -> int:
    """Run ``cfg`` through ``motion`` at ``times`` into ``args.output`` (and
    ``args.channels``); ``rows``, if given, wraps each file's sink (a driver run's output
    interval)."""
    if cfg.is_network and cfg.solver.mode == "quasi-static":
        if args.channels:
            raise MotionError("--channels: not with --mode quasi-static on a network (a "
                              "catenary per section: no nodes for MoorDyn's channels)")
    from ..core.choose_system import mooring_system
    system = mooring_system(cfg)
    which = ("--dt" if args.dt else "solver.dt" if cfg.solver.dt > 0.0
             else "the automatic step (0.8 of the stable limit)")
    if cfg.solver.mode == "dynamic":
        model.check_steps(float(times[-1] - times[0]), system.dt,
                          f"{which}: the run from t = {float(times[0]):.6g} s to "
                          f"{float(times[-1]):.6g} s", error=MotionError)
    guard = _guard(system, args)
    if not args.quiet:
        system.set_progress(lambda line: print(f"mooring_ros: {line}", file=sys.stderr))
    if args.channel_names and not args.channels:
        raise MotionError("--channel-names: give --channels CHANNELS.csv to write them")
    if is_parquet(args.output):
        from ..io.parquet import ParquetSink
        sinks = [ParquetSink(args.output, system.names, bodies=system.body_names,
                             time_step=args.output_dt)]
    else:
        sinks = [CsvSink(args.output, system.names, bodies=system.body_names,
                         time_step=args.output_dt)]
    if args.channels:
        from ..io.channels import ChannelSink, channel_names
        try:
            sinks.append(ChannelSink(args.channels, system,
                                     channel_names(cfg.outputs, args.channel_names)))
        except BaseException:
            close_sinks(sinks, keep=False)      # refused before the first step: no file
            raise
    if rows is not None:
        sinks = [rows(s) for s in sinks]
    sinks.append(_FirstRow())
    progress = Progress(f"simulate {cfg.name}", float(times[-1]), enabled=not args.quiet,
                        start=float(times[0]))
    sinks.append(FailureMessages(progress))    # a line failure is told as it happens
    if not args.quiet:   # also within a long output interval, at most once a second
        system.set_step_progress(lambda t: progress.update(t, "(within an output interval)"))
    run(system, motion, times, sinks, progress, axes=args.wrench_axes, guard=guard, stops=True)
    warn_accuracy(system, cfg, which)
    if not args.quiet:
        n = sinks[0].rows if rows is not None else len(times)
        where = "standard output" if args.output == "-" else args.output
        print(f"wrote {n} rows to {where} (wrench in {args.wrench_axes} axes)",
              file=sys.stderr)
    return 0
