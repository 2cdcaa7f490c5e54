"""Options and checks shared by the verbs: finite numbers, the MoorDyn environment flags,
the tearing check's options."""
from __future__ import annotations

import argparse

from ..core import schema
from ..core.config import TEARING_STRAIN as BREAKING_STRAIN
from ..core.schema import MooringInputError, UsageError
from ..io.motion import MotionError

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


class TearingError(MooringInputError, ValueError):
    """simulate: the prescribed motion would tear a line (the node's tearing check)."""


def max_fairlead_height() -> float:
    """mooring_node's default max_fairlead_height (m above the still water level)."""
    from ..session.settings import PARAMS
    return float(PARAMS["max_fairlead_height"][0])


def pose_refusal(cfg, pose, limit: float, bodies: dict | None = None,
                 coupled: dict | None = None) -> str:
    """Why mooring_node would refuse the first body at ``pose`` (a Pose; ``bodies``: the other
    bodies' poses by name, ``coupled``: the coupled points' positions) with breaking strain
    ``limit``: a line torn (tearing_pose), a fairlead below the seabed or too far above the
    water (below_seabed, above_water); '' if it would take it. The one set of rules of the
    node (core.plausibility), for statics and simulate."""
    import numpy as np

    from ..core import plausibility
    from ..core.kinematics import Twist, fairlead_kinematics
    if cfg.is_network:
        poses = {cfg.bodies[0].name: pose, **(bodies or {})}
        reason = plausibility.tearing(cfg, None, limit,
                                      plausibility.line_ends(cfg, poses, coupled or {}))
        return f"tears a line: {reason}" if reason else ""
    fl, _, _ = fairlead_kinematics(pose, Twist(), np.array([ln.fairlead for ln in cfg.lines],
                                                           dtype=float))
    reason = plausibility.tearing(cfg, fl, limit)
    if reason:
        return f"tears a line: {reason}"
    kind, reason = plausibility.water_column(cfg, fl, max_fairlead_height())
    return f"puts a fairlead out of the water column: {reason}" if kind else ""


def strain(args: argparse.Namespace) -> float:
    if not args.breaking_strain > 0.0:
        raise MotionError(f"--breaking-strain: must be > 0, got {args.breaking_strain!r}")
    return args.breaking_strain
