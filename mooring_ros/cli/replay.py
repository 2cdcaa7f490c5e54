"""``mooring_ros replay``: recorded platform motion from a bag through the solver.

    mooring_ros replay BAG [--topic T] [--config C] [--output OUT_BAG] [--csv OUT.csv]
        [--publish [--rate R]]
"""
from __future__ import annotations

import argparse

from ..io.motion import MotionError
from .options import AXES, finite, strain, tearing_options

HELP = "run recorded platform motion from a bag through the solver"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", help="rosbag2 directory (or .mcap file)")
    parser.add_argument("--topic",
                        help="motion topic (default: the first Odometry, else PoseStamped)")
    parser.add_argument("--config", help="mooring config (default: the one recorded in the bag)")
    parser.add_argument("--output", help="output bag directory with inputs and outputs")
    parser.add_argument("--csv", help="also write the CSV of simulate")
    parser.add_argument("--wrench-axes", choices=AXES, default="platform",
                        help="axes of mooring/wrench in --output and of the CSV's force and moment "
                             "columns (default platform, as mooring_node)")
    tearing_options(parser)
    parser.add_argument("--skip-bad-chunks", action="store_true",
                        help="skip MCAP chunks whose CRC does not match (counted) instead of "
                             "stopping")
    parser.add_argument("--publish", action="store_true",
                        help="publish the motion live into the ROS graph with /clock instead")
    parser.add_argument("--rate", type=finite, default=1.0,
                        help="--publish: bag time per real time")
    parser.add_argument("--quiet", action="store_true", help="no progress line")


def main(args: argparse.Namespace) -> int:
    from ..ros import replay
    if args.publish:
        return replay.replay_live(args.bag, args.topic, args.rate)
    if not (args.output or args.csv):
        raise MotionError("replay: give --output OUT_BAG and/or --csv OUT.csv "
                          "(or --publish)")
    limit = None if args.no_tearing_check else strain(args)
    return replay.replay_offline(args.bag, args.config, args.topic, args.output,
                                 args.csv, args.quiet, wrench_axes=args.wrench_axes,
                                 breaking_strain=limit,
                                 skip_bad_chunks=args.skip_bad_chunks)
