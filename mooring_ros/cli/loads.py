"""``mooring_ros loads RESULTS...``: statistics, extremes and fatigue of line tensions.

    mooring_ros loads RESULTS... [--skip S] [--m M ...] [--neq N] [--mpm-duration S]
        [--tn-curve NAME] [--diameter D] [--config CONFIG] [--json OUT.json] [--plot DIR]
        [--against OTHER]
"""
from __future__ import annotations

import argparse
from pathlib import Path

from ..core import config as cfgmod
from ..core.config import load_config
from ..core.schema import UsageError
from .report import print_compare, print_loads, write_json

HELP = "statistics, extremes and fatigue of line tensions"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("results", nargs="+",
                        help="simulate CSV or bag (several: seeds of one case, pooled)")
    parser.add_argument("--skip", type=float, default=0.0, help="drop the first S seconds")
    parser.add_argument("--m", type=float, nargs="+", default=[3.0, 4.0],
                        help="S-N slopes of the damage-equivalent loads (default 3 4)")
    parser.add_argument("--neq", type=float,
                        help="equivalent cycles of the DEL (default: duration x 1 Hz)")
    parser.add_argument("--mpm-duration", type=float,
                        help="duration of the most probable maximum, s (default: the record's)")
    parser.add_argument("--tn-curve", default="studless_chain",
                        help="DNV-OS-E301 T-N curve: stud_chain, studless_chain, six_strand_wire, "
                             "spiral_strand_wire (default studless_chain)")
    parser.add_argument("--diameter", type=float,
                        help="nominal diameter for the T-N damage, m (default: the config's "
                             "line-type diameter)")
    parser.add_argument("--config", help="mooring config of the run (default: the bag's, if any)")
    parser.add_argument("--json", help="write the results here")
    parser.add_argument("--plot", help="write time series, exceedance and rainflow PNGs here")
    parser.add_argument("--against", nargs="+",
                        help="quasi-static (reference) results: compare RESULTS with them")


def _settings(args, records):
    from ..loads.analysis import LoadSettings, diameters_from_config
    diameters = None
    names = {k.rsplit(".", 1)[0] for k in records[0].series}
    if args.diameter is not None:
        if not args.diameter > 0.0:
            raise UsageError(f"--diameter: must be > 0 m, got {args.diameter!r}")
        diameters = {n: args.diameter for n in names}
    else:
        cfg = None
        if args.config:
            cfg = load_config(args.config)
        elif records[0].config_text is not None:
            import yaml
            cfg = cfgmod.from_dict(yaml.safe_load(records[0].config_text), source="bag config")
        if cfg is not None:
            diameters = diameters_from_config(cfg)
    return LoadSettings(slopes=tuple(args.m), n_eq=args.neq, mpm_duration=args.mpm_duration,
                        tn_curve=args.tn_curve, diameters=diameters)


def main(args: argparse.Namespace) -> int:
    from ..loads import analysis, record
    records = [record.read(p) for p in args.results]
    settings = _settings(args, records)
    ends = analysis.analyse_ends(records, settings, skip=args.skip)
    result = {n: e.values for n, e in ends.items()}
    print_loads(analysis.json_safe(result), reasons={n: e.reasons for n, e in ends.items()
                                                     if e.reasons})
    if args.against:
        from ..loads import compare
        ref = analysis.analyse([record.read(p) for p in args.against], settings, skip=args.skip)
        cmp = compare.compare(result, ref)
        print_compare(cmp)
        result = {"dynamic": result, "quasi_static": ref, "comparison": cmp}
        if args.plot:
            Path(args.plot).mkdir(parents=True, exist_ok=True)
            compare.plot(cmp, Path(args.plot) / "compare.png")
    if args.json:
        write_json(args.json, result, "--json")
    if args.plot:
        from ..loads.plots import plot_loads
        plot_loads(records, ends, args.plot, skip=args.skip)
    return 0
