"""Options and checks shared by the verbs: finite numbers, the MoorDyn environment flags,
the tearing check's options."""
from __future__ import annotations

import argparse

from ..core import schema
from ..core.config import TEARING_STRAIN as BREAKING_STRAIN
from ..core.schema import UsageError
from ..io.motion import MotionError
from ..session.pose_rules import TearingError, pose_refusal  # noqa: F401 (the verbs' names)

AXES = ("platform", "world")


def environment_args(args: argparse.Namespace) -> dict:
    """The --gravity/--water-density/--water-depth values given (for MoorDyn files)."""
    env = {k: getattr(args, a, None) for k, a in (("g", "gravity"), ("rho_w", "water_density"),
                                                  ("depth", "water_depth"))}
    for k, v in env.items():
        if v is not None and not (v > 0.0):
            flag = {"g": "--gravity", "rho_w": "--water-density", "depth": "--water-depth"}[k]
            raise MotionError(f"{flag}: must be > 0, got {v!r}")
    return {k: v for k, v in env.items() if v is not None}


def add_environment(p: argparse.ArgumentParser) -> None:
    p.add_argument("--gravity", type=finite, help="g, m/s^2 (for MoorDyn files without it)")
    p.add_argument("--water-density", type=finite,
                   help="water density, kg/m^3 (for MoorDyn files without it)")
    p.add_argument("--water-depth", type=finite,
                   help="water depth, m (for MoorDyn files without it)")


def finite(text: str) -> float:
    """argparse type: a finite number (inf and nan are refused with the value)."""
    try:
        return schema.number(text, "argument", error=UsageError)
    except UsageError as exc:
        raise argparse.ArgumentTypeError(exc.reason) from None


def tearing_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--breaking-strain", type=finite, default=BREAKING_STRAIN,
                        help="tearing check of mooring_node: a pose that would stretch a line "
                             f"taut beyond this strain is refused (default {BREAKING_STRAIN:g})")
    parser.add_argument("--no-tearing-check", action="store_true",
                        help="run such poses anyway (the loads then mean nothing)")


def strain(args: argparse.Namespace) -> float:
    if not args.breaking_strain > 0.0:
        raise MotionError(f"--breaking-strain: must be > 0, got {args.breaking_strain!r}")
    return args.breaking_strain
