"""``mooring_ros plot RUN``: a run's tensions, wrench and platform motion in one figure.

    mooring_ros plot RUN.csv|BAG [--platform PLATFORM.csv] [--output FIG.png]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

HELP = "plot a run's tensions, mooring wrench and platform motion"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("run", help="simulate CSV, or a bag (directory or .mcap)")
    parser.add_argument("--platform", metavar="CSV",
                        help="platform coordinates of the run (floating_platform's log_csv, "
                             "mooring_demo's --platform-log): plot its six DOFs too")
    parser.add_argument("--output", metavar="FIG.png",
                        help="the figure (default: RUN with the suffix .png)")


def default_output(run: str) -> Path:
    p = Path(run.rstrip("/"))
    return p.with_suffix(".png") if p.suffix in (".csv", ".mcap") else p.with_name(p.name + ".png")


def main(args: argparse.Namespace) -> int:
    from ..core.schema import UsageError
    from ..loads.run_plot import plot_run
    from ..loads.run_series import read_run
    out = Path(args.output) if args.output else default_output(args.run)
    if out.suffix.lower() != ".png":
        raise UsageError(f"--output: the figure is a PNG (FIG.png), got {str(out)!r}")
    path = plot_run(read_run(args.run, args.platform), out)
    print(f"plot: {path}", file=sys.stderr)
    return 0
