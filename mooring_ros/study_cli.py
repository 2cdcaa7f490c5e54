"""Subcommands of ``mooring_ros`` for load studies: ``loads``, ``statics``, ``compare``, ``batch``.

    mooring_ros loads RESULTS... [--skip S] [--m M ...] [--neq N] [--mpm-duration S]
        [--tn-curve NAME] [--diameter D] [--config CONFIG] [--json OUT.json] [--plot DIR]
        [--against OTHER]
    mooring_ros statics CONFIG [--pose X Y Z ROLL PITCH YAW] [--offsets V ...]
        [--dofs DOF ...] [--output DIR]
    mooring_ros compare CONFIG [MOTION] [--harmonic DOF A T]... [--ramp S] --duration S
        [--output-dt DT] [--skip S] --output DIR
    mooring_ros compare CONFIG --platform PLATFORM [--initial-offset DOF VALUE]...
        [--external-force FORCE.csv] --duration S [--skip S] --output DIR
    mooring_ros batch CASES.yaml --output DIR [--workers N] [--scheduler ADDRESS]

:mod:`mooring_ros.cli` registers them (:func:`add_parsers`) and hands them to :func:`run`.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from .core import config as cfgmod
from .core.catenary import CatenaryError
from .core.kinematics import DOFS
from .core.system import SolverDiverged, StabilityError
from .io.motion import MotionError

COMMANDS = ("loads", "statics", "compare", "batch")


def add_parsers(sub) -> None:
    lo = sub.add_parser("loads", help="statistics, extremes and fatigue of line tensions")
    lo.add_argument("results", nargs="+",
                    help="simulate CSV or bag (several: seeds of one case, pooled)")
    lo.add_argument("--skip", type=float, default=0.0, help="drop the first S seconds")
    lo.add_argument("--m", type=float, nargs="+", default=[3.0, 4.0],
                    help="S-N slopes of the damage-equivalent loads (default 3 4)")
    lo.add_argument("--neq", type=float,
                    help="equivalent cycles of the DEL (default: duration x 1 Hz)")
    lo.add_argument("--mpm-duration", type=float,
                    help="duration of the most probable maximum, s (default: the record's)")
    lo.add_argument("--tn-curve", default="studless_chain",
                    help="DNV-OS-E301 T-N curve: stud_chain, studless_chain, six_strand_wire, "
                         "spiral_strand_wire (default studless_chain)")
    lo.add_argument("--diameter", type=float,
                    help="nominal diameter for the T-N damage, m (default: the config's "
                         "line-type diameter)")
    lo.add_argument("--config", help="mooring config of the run (default: the bag's, if any)")
    lo.add_argument("--json", help="write the results here")
    lo.add_argument("--plot", help="write time series, exceedance and rainflow PNGs here")
    lo.add_argument("--against", nargs="+",
                    help="quasi-static (reference) results: compare RESULTS with them")

    st = sub.add_parser("statics", help="static tensions, angles, stiffness matrix, offsets")
    st.add_argument("config", help="mooring YAML, or the name of a shipped config")
    st.add_argument("--pose", type=float, nargs=6, metavar=("X", "Y", "Z", "ROLL", "PITCH", "YAW"),
                    help="platform pose (m, rad; default: the config's initial_pose)")
    st.add_argument("--offsets", type=float, nargs="+",
                    help="offsets about the pose for offset-tension curves (m; rad for angles)")
    st.add_argument("--dofs", nargs="+", default=["surge", "sway", "heave"], choices=DOFS,
                    help="degrees of freedom swept by --offsets (default surge sway heave)")
    st.add_argument("--output", help="directory for statics.json, stiffness.csv, offsets.csv/png")

    co = sub.add_parser("compare", help="dynamic against quasi-static loads on the same motion")
    co.add_argument("config", help="mooring YAML, or the name of a shipped config")
    co.add_argument("motion", nargs="?", help="motion CSV or bag (default: --harmonic)")
    co.add_argument("--harmonic", nargs=3, action="append", default=[],
                    metavar=("DOF", "AMPLITUDE", "PERIOD"), help="as in simulate")
    co.add_argument("--ramp", type=float, default=0.0, help="as in simulate")
    co.add_argument("--duration", type=float, required=True, help="simulated time, s")
    co.add_argument("--output-dt", type=float, default=0.01, help="as in simulate")
    co.add_argument("--skip", type=float, default=0.0, help="start transient to drop, s")
    co.add_argument("--m", type=float, nargs="+", default=[3.0, 4.0], help="DEL slopes")
    co.add_argument("--output", required=True, help="directory for both runs and the comparison")
    co.add_argument("--quiet", action="store_true", help="no progress line")
    co.add_argument("--platform", help="floating platform YAML or shipped name: compare on a "
                                       "coupled run (the platform moves under each mooring "
                                       "model), as in simulate --platform")
    co.add_argument("--initial-offset", nargs=2, action="append", default=[],
                    metavar=("DOF", "VALUE"), help="--platform: as in simulate")
    co.add_argument("--external-force", metavar="CSV", help="--platform: as in simulate")

    ba = sub.add_parser("batch", help="run a table of load cases on Dask distributed")
    ba.add_argument("cases", help="CASES.yaml")
    ba.add_argument("--output", required=True, help="study directory (resumable)")
    ba.add_argument("--workers", type=int,
                    help="local worker processes (default: one per core)")
    ba.add_argument("--scheduler", help="address of a running Dask scheduler instead")
    ba.add_argument("--quiet", action="store_true", help="no progress bar")


# ---------------------------------------------------------------------- loads
def _settings(args, records):
    from .loads.analysis import LoadSettings, diameters_from_config
    diameters = None
    names = {k.rsplit(".", 1)[0] for k in records[0].series}
    if args.diameter is not None:
        if not args.diameter > 0.0:
            raise ValueError(f"--diameter: must be > 0 m, got {args.diameter!r}")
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


def print_loads(result: dict, stream=sys.stdout) -> None:
    slopes = list(next(iter(result.values()))["del"])
    head = (f"{'line end':<22}{'max':>12}{'min':>12}{'mean':>12}{'std':>11}{'tz':>8}{'mpm':>12}"
            + "".join(f"{'DEL m=' + m:>12}" for m in slopes) + f"{'damage':>11}")
    print(head + "\n" + "-" * len(head), file=stream)
    for n, v in result.items():
        dmg = "-" if v["damage"] is None else f"{v['damage']:.3g}"
        print(f"{n:<22}{v['max']:>12.5g}{v['min']:>12.5g}{v['mean']:>12.5g}{v['std']:>11.4g}"
              f"{v['tz']:>8.3g}{v['mpm']:>12.5g}"
              + "".join(f"{v['del'][m]:>12.5g}" for m in slopes) + f"{dmg:>11}", file=stream)
    print("forces in N, tz in s; DEL at the equivalent cycles of --neq (default 1 Hz)",
          file=stream)


def loads_cmd(args) -> int:
    from .loads import analysis, record
    records = [record.read(p) for p in args.results]
    settings = _settings(args, records)
    ends = analysis.analyse_ends(records, settings, skip=args.skip)
    result = {n: e.values for n, e in ends.items()}
    print_loads(analysis.json_safe(result))
    if args.against:
        from .loads import compare
        ref = analysis.analyse([record.read(p) for p in args.against], settings, skip=args.skip)
        cmp = compare.compare(result, ref)
        print_compare(cmp)
        result = {"dynamic": result, "quasi_static": ref, "comparison": cmp}
        if args.plot:
            Path(args.plot).mkdir(parents=True, exist_ok=True)
            compare.plot(cmp, Path(args.plot) / "compare.png")
    if args.json:
        _write_json(args.json, result, "--json")
    if args.plot:
        from .loads.plots import plot_loads
        plot_loads(records, ends, args.plot, skip=args.skip)
    return 0


def _write_json(path, obj, what: str) -> None:
    from .loads.analysis import json_safe
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(json_safe(obj), indent=2) + "\n")
    except OSError as exc:
        raise OSError(f"{what}: cannot write {str(p)!r}: {exc.strerror}") from None


def print_compare(cmp: dict, stream=sys.stdout) -> None:
    qty = list(next(iter(cmp.values())))
    w = max(22, max(len(n) for n in cmp) + 2)
    print(f"\n{'line end':<{w}}" + "".join(f"{q + ' dyn/qs %':>16}" for q in qty), file=stream)
    for n, row in cmp.items():
        print(f"{n:<{w}}" + "".join(f"{row[q]['diff_pct']:>+16.1f}" for q in qty), file=stream)


# ---------------------------------------------------------------------- statics
def statics_cmd(args) -> int:
    from .core.stiffness import Statics
    cfg = load_config(args.config)
    s = Statics(cfg)
    q = np.array(args.pose if args.pose is not None else cfg.initial_pose, dtype=float)
    lines = s.lines(q)
    K = s.stiffness(q)
    w = s.wrench(q)
    print(f"{cfg.name} at pose {' '.join(f'{v:g}' for v in q)} (m, rad)")
    print(f"{'line':<12}{'fairlead T':>13}{'anchor T':>13}{'HF':>13}{'VF':>13}"
          f"{'fl angle':>10}{'an angle':>10}{'laid':>9}")
    for ln in lines:
        print(f"{ln.name:<12}{ln.fairlead_tension:>13.6g}{ln.anchor_tension:>13.6g}"
              f"{ln.horizontal_tension:>13.6g}{ln.vertical_tension:>13.6g}"
              f"{ln.fairlead_angle:>10.3f}{ln.anchor_angle:>10.3f}{ln.laid_length:>9.2f}")
    print("tensions N; angles deg from the horizontal; laid length m (unstretched)")
    print("mooring force / moment on the platform (world axes, N, N m): "
          + " ".join(f"{v:.6g}" for v in w))
    print("stiffness K = -dF/dq (rows Fx Fy Fz Mx My Mz; columns x y z roll pitch yaw; "
          "N/m, N/rad, N m/m, N m/rad):")
    for row in K:
        print("  " + " ".join(f"{v:>13.5g}" for v in row))
    sweeps = {}
    if args.offsets:
        offs = np.array(sorted(args.offsets), dtype=float)
        for dof in args.dofs:
            sweeps[dof] = s.sweep(q, dof, offs)
    if args.output:
        out = Path(args.output)
        out.mkdir(parents=True, exist_ok=True)
        _write_json(out / "statics.json", {
            "config": cfg.name, "pose": q.tolist(),
            "lines": {ln.name: {k: v for k, v in vars(ln).items() if k != "name"}
                      for ln in lines},
            "force": w[:3].tolist(), "moment": w[3:].tolist(), "stiffness": K.tolist()},
            "--output")
        np.savetxt(out / "stiffness.csv", K, delimiter=",", fmt="%.10g",
                   header="rows Fx,Fy,Fz,Mx,My,Mz; columns x,y,z,roll,pitch,yaw", comments="# ")
        if sweeps:
            _write_sweeps(out, s.names, offs, sweeps)
        print(f"wrote {out}/statics.json, stiffness.csv"
              + (", offsets.csv, offsets.png" if sweeps else ""), file=sys.stderr)
    elif sweeps:
        print("--offsets: give --output DIR for the CSV and PNG", file=sys.stderr)
    return 0


def _write_sweeps(out: Path, names, offs, sweeps) -> None:
    with (out / "offsets.csv").open("w") as f:
        f.write("dof,offset," + ",".join(f"{n}.fairlead_tension" for n in names)
                + ",restoring_force\n")
        for dof, a in sweeps.items():
            for off, row in zip(offs, a):
                f.write(f"{dof},{off:.10g}," + ",".join(f"{v:.10g}" for v in row) + "\n")
    from .loads.plots import _pyplot
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(sweeps), figsize=(4.5 * len(sweeps), 4), squeeze=False)
    for ax, (dof, a) in zip(axes[0], sweeps.items()):
        for j, n in enumerate(names):
            ax.plot(offs, a[:, j] / 1e3, marker=".", label=n)
        unit = "rad" if DOFS.index(dof) >= 3 else "m"
        ax.set_xlabel(f"{dof} offset ({unit})")
        ax.set_ylabel("fairlead tension (kN)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "offsets.png", dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------- compare
def compare_cmd(args) -> int:
    from .batch.sources import motion_source
    from .core.system import MooringSystem
    from .io.results import CsvSink, MemorySink, Progress, csv_header, run
    from .loads import analysis, compare, record
    cfg = load_config(args.config)
    if args.platform or args.initial_offset or args.external_force:
        return compare_coupled(args, cfg)
    if not (args.duration > 0.0):
        raise MotionError(f"--duration: must be > 0, got {args.duration!r}")
    if args.motion and args.harmonic:
        raise MotionError("MOTION and --harmonic: give one or the other")
    m = args.motion
    is_bag = bool(m) and (Path(m).is_dir() or m.endswith(".mcap"))
    motion = motion_source([" ".join(h) for h in args.harmonic], None if is_bag else m,
                           m if is_bag else None, cfg.initial_pose, args.ramp)
    times = motion.times(args.duration, args.output_dt)
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    settings = analysis.LoadSettings(slopes=tuple(args.m))
    res = {}
    for mode in ("dynamic", "quasi-static"):
        system = MooringSystem(cfg.with_solver(mode=mode))
        mem = MemorySink()
        csv = out / f"{mode.replace('-', '_')}.csv"
        run(system, motion, times, [CsvSink(csv, system.names), mem],
            Progress(f"compare {mode}", float(times[-1]), enabled=not args.quiet))
        rec = record.from_table(csv_header(system.names), mem.array(), csv.name)
        res[mode] = analysis.analyse([rec], settings, skip=args.skip)
    cmp = compare.compare(res["dynamic"], res["quasi-static"])
    print_compare(cmp)
    _write_json(out / "compare.json", {"dynamic": res["dynamic"],
                                       "quasi_static": res["quasi-static"],
                                       "comparison": cmp}, "--output")
    compare.plot(cmp, out / "compare.png", f"{cfg.name}: dynamic against quasi-static")
    print(f"wrote {out}/dynamic.csv, quasi_static.csv, compare.json, compare.png",
          file=sys.stderr)
    return 0


def compare_coupled(args, cfg) -> int:
    """``compare --platform``: the platform floats on each mooring model in turn (the same
    start, offset and external wrench); the line loads and the six DOFs are compared."""
    from .coupled_cli import coupled_inputs, run_to_csv
    from .core.coupling import CoupledRun, prepare
    from .io.results import read_csv
    from .loads import analysis, compare, platform_motion, record
    model, external, offset = coupled_inputs(args)
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    settings = analysis.LoadSettings(slopes=tuple(args.m))
    start = prepare(model, cfg)          # the static equilibrium: the same for both models
    res, motion, series = {}, {}, {}
    for mode in ("dynamic", "quasi-static"):
        run = CoupledRun(model, cfg.with_solver(mode=mode), offset=offset, external=external,
                         start=start)
        csv = out / f"{mode.replace('-', '_')}.csv"
        run_to_csv(run, args.duration, csv, f"compare {mode} + {model.name}", args.quiet,
                   announce=mode == "dynamic")
        header, data = read_csv(csv)
        res[mode] = analysis.analyse([record.from_table(header, data, csv.name)], settings,
                                     skip=args.skip)
        series[mode] = platform_motion.read_motion(header, data, csv.name)
        motion[mode] = platform_motion.motion_stats(*series[mode], skip=args.skip)
    cmp = compare.compare(res["dynamic"], res["quasi-static"])
    pcmp = platform_motion.compare_motion(motion["dynamic"], motion["quasi-static"])
    print_compare(cmp)
    print_motion(pcmp)
    _write_json(out / "compare.json", {
        "dynamic": res["dynamic"], "quasi_static": res["quasi-static"], "comparison": cmp,
        "platform": {"dynamic": motion["dynamic"], "quasi_static": motion["quasi-static"],
                     "comparison": pcmp}}, "--output")
    title = f"{cfg.name} + {model.name}: dynamic against quasi-static"
    compare.plot(cmp, out / "compare.png", title)
    platform_motion.plot_motion(series, out / "platform.png", title)
    print(f"wrote {out}/dynamic.csv, quasi_static.csv, compare.json, compare.png, platform.png",
          file=sys.stderr)
    return 0


def print_motion(cmp: dict, stream=sys.stdout) -> None:
    print(f"\n{'platform DOF':<14}{'std dyn':>13}{'std qs':>13}{'dyn/qs %':>10}"
          f"{'ampl dyn':>13}{'ampl qs':>13}{'dyn/qs %':>10}", file=stream)
    for dof, row in cmp.items():
        s, a = row["std"], row["amplitude"]
        print(f"{dof:<14}{s['dynamic']:>13.5g}{s['quasi_static']:>13.5g}{s['diff_pct']:>+10.1f}"
              f"{a['dynamic']:>13.5g}{a['quasi_static']:>13.5g}{a['diff_pct']:>+10.1f}",
              file=stream)
    print("platform motion: x, y, z in m; roll, pitch, yaw in rad", file=stream)


# ---------------------------------------------------------------------- batch
def batch_cmd(args) -> int:
    from .batch import runner
    return runner.main(args)


def load_config(spec: str) -> cfgmod.MooringConfig:
    return cfgmod.load_config(spec)


def run(args: argparse.Namespace) -> int:
    """Run one of :data:`COMMANDS`; errors exit 2 with a message."""
    from .loads.record import RecordError
    handlers = {"loads": loads_cmd, "statics": statics_cmd, "compare": compare_cmd,
                "batch": batch_cmd}
    try:
        return handlers[args.command](args)
    except (cfgmod.ConfigError, MotionError, StabilityError, CatenaryError, SolverDiverged,
            RecordError, ValueError, OSError) as exc:
        print(f"mooring_ros: error: {exc}", file=sys.stderr)
        return 2
