"""``mooring_ros`` command line: ``simulate``, ``replay`` and ``view``.

    mooring_ros simulate CONFIG --duration S [--harmonic [NAME:]DOF AMPLITUDE PERIOD]...
        [--ramp S] [--motion [NAME=]MOTION.csv... | --rao RAO.csv]
        [--mode dynamic|quasi-static] [--dt DT] [--output-dt DT] --output OUT.csv
    mooring_ros simulate CONFIG --platform PLATFORM --duration S [--initial-offset DOF VALUE]...
        [--external-force FORCE.csv] --output OUT.csv      (coupled: the platform floats)
    mooring_ros replay BAG [--topic T] [--config C] [--output OUT_BAG] [--csv OUT.csv]
        [--publish [--rate R]]
    mooring_ros view BAG (--save OUT.rrd | --spawn)
    mooring_ros convert INPUT --output OUTPUT [--gravity G] [--water-density RHO]
        [--water-depth D]

CONFIG is a YAML path, a MoorDyn v2 input file (told by its content) or the name of a shipped
config (``ecn_conf1``, ``oc4_semisubmersible``...). ``convert`` turns a MoorDyn file into the
equivalent YAML config, or a YAML config into a MoorDyn file.
"""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path

from . import startup  # first: the collector rests while the rest imports (startup.py)
from . import study_cli
from .core import config as cfgmod
from .core import plausibility, schema
from .core.catenary import CatenaryError
from .core.config import TEARING_STRAIN as BREAKING_STRAIN
from .core.config import config_path, load_config
from .core.kinematics import DOFS, Twist, fairlead_kinematics
from .core.schema import MooringInputError, UsageError
from .core.statics import StaticsError
from .core.system import MooringSystem, SolverDiverged, StabilityError
from .io.motion import (POINT_AXES, Harmonic, HarmonicMotion, MotionError, MultiBodyMotion,
                        PointHarmonic, PointSeries, RaoMotion, TimeSeriesMotion)
from .io.results import CsvSink, Progress, run

startup.resume()
AXES = ("platform", "world")
_log = logging.getLogger("mooring_ros.cli")


def environment_args(args: argparse.Namespace) -> dict:
    """The --gravity/--water-density/--water-depth values given (for MoorDyn files)."""
    env = {k: getattr(args, a, None) for k, a in (("g", "gravity"), ("rho_w", "water_density"),
                                                  ("depth", "water_depth"))}
    for k, v in env.items():
        if v is not None and not (v > 0.0):
            flag = {"g": "--gravity", "rho_w": "--water-density", "depth": "--water-depth"}[k]
            raise MotionError(f"{flag}: must be > 0, got {v!r}")
    return {k: v for k, v in env.items() if v is not None}


def _add_environment(p: argparse.ArgumentParser) -> None:
    p.add_argument("--gravity", type=_finite, help="g, m/s^2 (for MoorDyn files without it)")
    p.add_argument("--water-density", type=_finite,
                   help="water density, kg/m^3 (for MoorDyn files without it)")
    p.add_argument("--water-depth", type=_finite,
                   help="water depth, m (for MoorDyn files without it)")


def _harmonic(values: list[str]) -> Harmonic:
    dof, amp, per = values
    try:
        return Harmonic(dof, float(amp), float(per))
    except ValueError as exc:
        if isinstance(exc, MotionError):
            raise
        raise MotionError(f"--harmonic: AMPLITUDE and PERIOD must be numbers, got "
                          f"{amp!r} {per!r}") from None


def _finite(text: str) -> float:
    """argparse type: a finite number (inf and nan are refused with the value)."""
    try:
        return schema.number(text, "argument", error=UsageError)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(exc.reason) from None


def _tearing_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--breaking-strain", type=_finite, default=BREAKING_STRAIN,
                        help="tearing check of mooring_node: a pose that would stretch a line "
                             f"taut beyond this strain is refused (default {BREAKING_STRAIN:g})")
    parser.add_argument("--no-tearing-check", action="store_true",
                        help="run such poses anyway (the loads then mean nothing)")


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="mooring_ros",
                                description="Lumped-mass mooring line simulator (mooring_ros).")
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("simulate", help="run a mooring system through prescribed platform motion")
    s.add_argument("config", help="mooring YAML, or the name of a shipped config")
    s.add_argument("--duration", type=_finite,
                   help="simulated time, s (required with --harmonic; with --motion the "
                        "motion's length, which it may not exceed)")
    s.add_argument("--harmonic", nargs=3, action="append", default=[],
                   metavar=("[NAME:]DOF", "AMPLITUDE", "PERIOD"),
                   help=f"add A sin(2 pi t / T) to DOF ({', '.join(DOFS)}); m or rad, s; "
                        "of the first body, or of body NAME with NAME:DOF, or along x, y or z "
                        "of coupled point NAME with NAME:x (world axes, m); repeatable")
    s.add_argument("--ramp", type=_finite, default=0.0,
                   help="start the harmonic motion smoothly over this many seconds (default 0)")
    s.add_argument("--motion", action="append", default=[], metavar="[NAME=]FILE",
                   help="CSV time series time,x,y,z,roll,pitch,yaw (or a MoorDyn driver "
                        "motion file) of the first body, or of body NAME with NAME=FILE; of a "
                        "coupled point NAME, NAME=FILE with time,x,y,z (world, m); repeatable")
    s.add_argument("--rao", help="CSV of response amplitude operators: the platform moves in "
                                 "the config's sea (environment.waves)")
    s.add_argument("--mode", choices=cfgmod.MODES, help="override solver.mode")
    s.add_argument("--integrator", choices=cfgmod.INTEGRATORS, help="override solver.integrator")
    s.add_argument("--dt", type=_finite, help="internal solver time step, s (override solver.dt)")
    s.add_argument("--output-dt", type=_finite, default=0.01,
                   help="output interval for harmonic motion, s (default 0.01)")
    s.add_argument("--wrench-axes", choices=AXES, default="world",
                   help="axes of the force and moment columns (default world; mooring_node "
                        "publishes platform axes by default)")
    _tearing_options(s)
    s.add_argument("--output", required=True, help="results CSV")
    s.add_argument("--quiet", action="store_true", help="no progress line")
    s.add_argument("--channels", metavar="CHANNELS.csv",
                   help="also write the config's MoorDyn OUTPUTS channels under MoorDyn's names")
    s.add_argument("--platform", help="floating platform YAML (or a shipped platform's name): "
                                      "the platform moves under the moorings instead of "
                                      "prescribed motion")
    s.add_argument("--initial-offset", nargs=2, action="append", default=[],
                   metavar=("DOF", "VALUE"),
                   help="--platform: start displaced from the static equilibrium (m or rad); "
                        "repeatable")
    s.add_argument("--external-force", metavar="CSV",
                   help="--platform: external wrench time,force_x..moment_z (world axes, N, "
                        "N m about the platform origin)")
    _add_environment(s)

    r = sub.add_parser("replay", help="run recorded platform motion from a bag through the solver")
    r.add_argument("bag", help="rosbag2 directory (or .mcap file)")
    r.add_argument("--topic", help="motion topic (default: the first Odometry, else PoseStamped)")
    r.add_argument("--config", help="mooring config (default: the one recorded in the bag)")
    r.add_argument("--output", help="output bag directory with inputs and outputs")
    r.add_argument("--csv", help="also write the CSV of simulate")
    r.add_argument("--wrench-axes", choices=AXES, default="platform",
                   help="axes of mooring/wrench in --output and of the CSV's force and moment "
                        "columns (default platform, as mooring_node)")
    _tearing_options(r)
    r.add_argument("--skip-bad-chunks", action="store_true",
                   help="skip MCAP chunks whose CRC does not match (counted) instead of stopping")
    r.add_argument("--publish", action="store_true",
                   help="publish the motion live into the ROS graph with /clock instead")
    r.add_argument("--rate", type=_finite, default=1.0, help="--publish: bag time per real time")
    r.add_argument("--quiet", action="store_true", help="no progress line")

    v = sub.add_parser("view", help="turn a bag into a Rerun recording")
    v.add_argument("bag", help="rosbag2 directory (or .mcap file)")
    g = v.add_mutually_exclusive_group(required=True)
    g.add_argument("--save", help="write the recording to this .rrd file")
    g.add_argument("--spawn", action="store_true", help="open a Rerun viewer")
    v.add_argument("--skip-bad-chunks", action="store_true",
                   help="skip MCAP chunks whose CRC does not match (counted) instead of stopping")

    c = sub.add_parser("convert", help="MoorDyn input file to YAML config, or YAML to MoorDyn")
    c.add_argument("input", help="a MoorDyn v2 input file or a mooring YAML config")
    c.add_argument("--output", required=True, help="the YAML config or MoorDyn file to write")
    _add_environment(c)
    study_cli.add_parsers(sub)
    return p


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


def body_motions(args: argparse.Namespace, cfg) -> MultiBodyMotion:
    """The prescribed motion of every body and coupled point from ``--motion [NAME=]FILE`` and
    ``--harmonic [NAME:]DOF A T`` (the plain forms are the first body's; bodies given neither
    stay at their initial poses, coupled points at their configured positions, with a
    warning)."""
    names = [b.name for b in cfg.bodies]
    points = [p.name for p in cfg.points if p.kind == "coupled"]   # lines.coupled_points
    if not (args.ramp >= 0.0):
        raise MotionError(f"--ramp: must be >= 0, got {args.ramp!r}")

    def what(name):
        return f"coupled point {name!r}" if name in points else f"body {name!r}"
    files: dict[str, str] = {}
    for text in args.motion:
        name, path = _body_of("--motion", text, "=", names, points)
        if name in files:
            raise MotionError(f"--motion: {what(name)} is given twice ({files[name]!r} and "
                              f"{path!r})")
        files[name] = path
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
    motions: dict = {}
    rest = [n for n in names if n == names[0] or n not in files]
    for name, path in files.items():
        if name in points:
            continue
        # a driver file of the first body also carries the bodies given no file of their own
        motions[name] = TimeSeriesMotion.from_file(path, rest if name == names[0] else None)
    initial = {b.name: b.initial_pose for b in cfg.bodies}
    for name, hs in harmonics.items():
        if name not in points:
            motions[name] = HarmonicMotion([Harmonic(*h) for h in hs], initial[name],
                                           ramp=args.ramp)
    at = {n: cfg.point(n).position for n in points}
    moved = {n: PointSeries.from_csv(files[n], n) for n in points if n in files}
    moved.update({n: PointHarmonic(harmonics[n], at[n], ramp=args.ramp)
                  for n in points if n in harmonics})
    for n in points:
        if n not in moved:
            _log.warning(f"coupled point {n!r} has no --motion {n}=FILE or --harmonic {n}:AXIS: "
                         "it stays at its configured position "
                         f"({', '.join(f'{c:g}' for c in at[n])}) m")
    return MultiBodyMotion(names[0], {n: motions[n] for n in names if n in motions}, initial,
                           moved, at)


class TearingError(MooringInputError, ValueError):
    """simulate: the prescribed motion would tear a line (the node's tearing check)."""


def _strain(args: argparse.Namespace) -> float:
    if not args.breaking_strain > 0.0:
        raise MotionError(f"--breaking-strain: must be > 0, got {args.breaking_strain!r}")
    return args.breaking_strain


def _guard(system: MooringSystem, args: argparse.Namespace):
    """The tearing check of mooring_node (core.plausibility.tearing, the Pipeline's rule)
    before every step, or None. On a network every line whose two ends are prescribed (fixed,
    body or coupled points) is checked on the bodies' poses and the coupled points' positions
    of that step."""
    if args.no_tearing_check:
        return None
    strain = _strain(args)
    cfg = system.cfg
    first = system.body_names[0]

    def guard(t: float, pose, bodies=None, coupled=None) -> None:
        if cfg.is_network:
            poses = {first: pose, **{n: p for n, (p, _) in (bodies or {}).items()}}
            at = {} if coupled is None else dict(zip(system.lines.coupled_points, coupled[0]))
            reason = plausibility.tearing(cfg, None, strain,
                                          plausibility.line_ends(cfg, poses, at))
        else:
            fl, _, _ = fairlead_kinematics(pose, Twist(), system.body_fairleads)
            reason = plausibility.tearing(cfg, fl, strain)
        if reason:
            raise TearingError(f"simulate: at t = {t:.6g} s the motion tears a line: {reason} "
                               "(the tearing check of mooring_node; --breaking-strain S to "
                               "change it, --no-tearing-check to run anyway)")
    return guard


def convert(args: argparse.Namespace) -> int:
    """``mooring_ros convert``: the direction follows the input's content."""
    from .core import moordyn_file
    from .io import moordyn_export

    src = config_path(args.input)
    try:
        text = src.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise cfgmod.ConfigError(f"convert: cannot read {str(src)!r}: {exc}") from None
    env = environment_args(args)
    notes: list[str] = []
    if moordyn_file.looks_like_moordyn(text):
        parsed = moordyn_file.parse(text, src.name, environment=env, folder=src.parent)
        cfgmod.from_dict(parsed.config, source=src.name)     # the result must load
        notes = parsed.warnings
        head = "".join(f"# warning: {w}\n" for w in notes)
        out = (f"# converted by mooring_ros from the MoorDyn input file {src.name}\n" + head
               + moordyn_file.to_yaml(parsed.config))
    else:
        cfg = cfgmod.load(src, environment=env)
        try:
            out = moordyn_export.moordyn_text(cfg, scheme=None, warnings=notes)
        except moordyn_export.ExportError as exc:
            raise cfgmod.ConfigError(f"convert: {exc}") from None
    try:
        Path(args.output).write_text(out)
    except OSError as exc:
        raise OSError(f"--output: cannot write {args.output!r}: {exc.strerror}") from None
    for w in notes:
        print(f"mooring_ros: warning: {w}", file=sys.stderr)
    return 0


class _FirstRow:
    """Sink after the CSV's: the start-up is over once the first row is written
    (:func:`mooring_ros.startup.resume`)."""

    def write(self, out) -> None:
        startup.resume()

    def close(self) -> None:
        startup.resume()


def simulate(args: argparse.Namespace) -> int:
    """``mooring_ros simulate``; the collector rests until the first row is written."""
    startup.pause()
    try:
        return _simulate(args)
    finally:
        startup.resume()


def _simulate(args: argparse.Namespace) -> int:
    cfg = load_config(args.config, environment_args(args))
    cfg = cfg.overridden(mode=args.mode, integrator=args.integrator, dt=args.dt)
    if args.platform or args.initial_offset or args.external_force:
        if args.duration is None:
            raise MotionError("--duration: required with --platform (the platform moves "
                              "freely for that long)")
        startup.resume()
        from .coupled_cli import simulate_coupled
        return simulate_coupled(args, cfg)
    if args.duration is not None and not (args.duration > 0.0):
        raise MotionError(f"--duration: must be > 0, got {args.duration!r}")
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
        motion = body_motions(args, cfg)
    times = motion.times(args.duration, args.output_dt)
    system = MooringSystem(cfg)
    guard = _guard(system, args)
    if not args.quiet:
        system.lines.progress = lambda line: print(f"mooring_ros: {line}", file=sys.stderr)
    sinks = [CsvSink(args.output, system.names)]
    if args.channels:
        from .io.channels import ChannelSink
        sinks.append(ChannelSink(args.channels, system, list(cfg.outputs)))
    sinks.append(_FirstRow())
    progress = Progress(f"simulate {cfg.name}", float(times[-1]), enabled=not args.quiet,
                        start=float(times[0]))
    run(system, motion, times, sinks, progress, axes=args.wrench_axes, guard=guard)
    if not args.quiet:
        print(f"wrote {len(times)} rows to {args.output} (wrench in {args.wrench_axes} axes)",
              file=sys.stderr)
    return 0


def _user_errors() -> tuple[type[Exception], ...]:
    """The errors main reports in one line with exit status 2. Those of the optional paths'
    modules are imported here, when an error is being handled, not on every start-up."""
    from .core.platform import PlatformError
    from .io.channels import ChannelError
    from .io.coupled import ExternalForceError
    return (cfgmod.ConfigError, MotionError, StabilityError, CatenaryError, SolverDiverged,
            StaticsError, ChannelError, TearingError, OSError, PlatformError, ExternalForceError)


def main(argv: list[str] | None = None) -> int:
    logging.basicConfig(format="mooring_ros: warning: %(message)s", level=logging.WARNING)
    startup.freeze_at_exit()
    args = build_parser().parse_args(argv)
    if args.command in study_cli.COMMANDS:
        return study_cli.run(args)
    try:
        if args.command == "simulate":
            return simulate(args)
        if args.command == "replay":
            from .ros import replay
            if args.publish:
                return replay.replay_live(args.bag, args.topic, args.rate)
            if not (args.output or args.csv):
                raise MotionError("replay: give --output OUT_BAG and/or --csv OUT.csv "
                                  "(or --publish)")
            strain = None if args.no_tearing_check else _strain(args)
            return replay.replay_offline(args.bag, args.config, args.topic, args.output,
                                         args.csv, args.quiet, wrench_axes=args.wrench_axes,
                                         breaking_strain=strain,
                                         skip_bad_chunks=args.skip_bad_chunks)
        if args.command == "convert":
            return convert(args)
        if args.command == "view":
            from .viz import rerun_view
            return rerun_view.view(args.bag, save=args.save, spawn=args.spawn,
                                   skip_bad_chunks=args.skip_bad_chunks)
    except Exception as exc:
        if not isinstance(exc, _user_errors()):
            raise
        print(f"mooring_ros: error: {exc}", file=sys.stderr)
        return 2
    return 1


if __name__ == "__main__":
    sys.exit(main())
