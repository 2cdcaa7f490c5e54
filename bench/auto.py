"""Benchmark of ``solver.integrator: auto`` (issue 30: the step control chooses the scheme)
beside central difference, generalized_alpha and MoorDyn RK4, side by side in one run.

    .venv/bin/python bench/auto.py [--quick] [--repeats 2] [--hour] [--out bench/results]

Writes ``auto.md`` in --out. Not part of the test suite.

Cases (bench/implicit.py's): run.py's OC4 semi (3 x 80, its prescribed motion, 200 s; abrupt
start), the same ramped in over 20 s (oc4r), the UMaine TLP (taut tendons; tlpr: ramped in
over 20 s), ECN Conf. 2 at 1.58 s (the chaotic snap case, 20 periods). Every code at the
0.01 s coupling step; the rows in ``simulate``'s blocks (``MooringSystem.step_block``) and, for
auto, also a row a tick (``MooringSystem.step``, the node's path). Accuracy: peak and mean
fairlead tension after the start transient against central difference at 1/16 of its stable
step (MoorDyn's rows against MoorDyn at a small step), as run.py. Speed: the stepping's
real-time factor, best of ``--repeats`` interleaved rounds. ``--hour``: whole processes (CPU s,
exec to exit) on one-hour cases (0.01 s output; OC4 on run.py's motion, the TLP on the bench's
TLP motion, abrupt starts): ``simulate`` at its default (auto) and with central difference,
against bench/moordyn_driver.py (MoorDyn RK4 at its largest stable step: 6 ms on OC4, 1 ms on
the TLP), the least CPU of ``--hour-runs`` interleaved rounds. Their peaks are not the same
quantity (``fairlead_tension``, the end load, against MoorDyn's ``GetLineFairTen``, its last
segment's tension): a sanity check, not the accuracy measure.
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import implicit as imp  # noqa: E402
import run as base  # noqa: E402
from run import ROOT, config, MooringSystem, run_moordyn  # noqa: E402

CD, GA, AUTO = "central_difference", "generalized_alpha", "auto"
#: MoorDyn RK4 at its largest stable step per case (bench/results/implicit.md, results.md)
MD_DT = {"oc4": 6e-3, "oc4r": 6e-3, "tlp": 1e-3, "tlpr": 1e-3, "ecn": 5e-5}
#: the whole-process cases of --hour: config, simulate's motion, MoorDyn RK4's step
HOUR = {"OC4": ("oc4_semisubmersible", None, 6e-3),
        "UMaine TLP": ("umaine_tlp", ["--harmonic", "surge", "5", "100", "--harmonic", "surge",
                                      "0.5", "8", "--harmonic", "heave", "0.05", "17.5"], 1e-3)}


def ticks(cfg, motion, times, integrator):
    """A row a tick (MooringSystem.step), the node's path; (T, wall s, system)."""
    system = MooringSystem(cfg.with_solver(integrator=integrator, dt=0.0, tolerance=1e-3))
    T = np.zeros((len(times), len(cfg.lines)))
    args = [motion(t) for t in times]
    start = time.perf_counter()
    for i, t in enumerate(times):
        T[i] = system.step(t, *args[i]).fairlead_tension
    return T, time.perf_counter() - start, system


def bench_case(name, quick, repeats):
    cfg, motion, times, settle = imp.case(name, quick)
    lim = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    print(f"{name}: references", file=sys.stderr)
    ref = base.metrics(base.ours(cfg, motion, times, CD, lim / 16)[0], times, settle)
    md_ref = base.metrics(run_moordyn(cfg, motion, times, imp.MD_REF[name], "RK4")[0], times,
                          settle)
    rows = [("central_difference, default, blocks", CD, "blocks"),
            ("generalized_alpha, default, blocks", GA, "blocks"),
            ("auto, blocks", AUTO, "blocks"),
            ("auto, a row a tick", AUTO, "ticks"),
            (f"MoorDyn RK4 at {MD_DT[name]:g} s", "RK4", "md")]
    best = [0.0] * len(rows)
    acc = [None] * len(rows)
    note = ""
    for rnd in range(repeats):
        for j, (label, integ, code) in enumerate(rows):
            if code == "md":
                T, _, wall = run_moordyn(cfg, motion, times, MD_DT[name], "RK4")
                r = md_ref
            elif code == "blocks":
                imp.blocks(cfg, motion, times[:3], integ, 0.0, 1e-3)      # (compiled first)
                T, wall = imp.blocks(cfg, motion, times, integ, 0.0, 1e-3)
                r = ref
            else:
                T, wall, system = ticks(cfg, motion, times, integ)
                r = ref
                c = system.stepper.choice
                note = c.report() if c is not None else system.stepper.auto_note
            best[j] = max(best[j], (times[-1] - times[0]) / wall)
            pk, mn = base.metrics(T, times, settle)
            acc[j] = (100 * (pk / r[0] - 1), 100 * (mn / r[1] - 1))
            print(f"  {label:40s} RTF {best[j]:8.2f}  peak {acc[j][0]:+7.3f} %  mean "
                  f"{acc[j][1]:+7.3f} %", file=sys.stderr)
    return [(label, b, a) for (label, _, _), b, a in zip(rows, best, acc)], note


def hour(quick, case, runs=1):
    """CPU s of whole processes on a one-hour case of HOUR (see the module's doc), the least
    of ``runs`` interleaved rounds (the machine's speed drifts by tens of percent within
    minutes), and each one's peak fairlead tension after 20 s."""
    import startup
    name, motion, md_dt = HOUR[case]
    cfg = config.load(ROOT / "config" / f"{name}.yaml")
    args = list(startup.OC4) if motion is None else ["--duration", "200", *motion]
    args[1] = "600" if quick else "3600"
    tmp = Path(tempfile.mkdtemp(prefix="auto_hour_"))
    sim = [str(startup.BIN / "mooring_ros"), "simulate", name, *args, "--quiet"]
    md = f"MoorDyn driver (RK4, dtM {md_dt:g} s)"
    cmds = {"simulate (default: auto)": ([*sim, "--output", str(tmp / "a.csv")], tmp / "a.csv"),
            "simulate --integrator central_difference":
                ([*sim, "--integrator", CD, "--output", str(tmp / "c.csv")], tmp / "c.csv"),
            md: imp.moordyn_driver(cfg, args, tmp, md_dt)}
    out = {}
    for _ in range(runs):
        for label, (cmd, path) in cmds.items():
            cpu, peak = imp.process_cpu(cmd), imp.peak_after(path)
            out[label] = (min(cpu, out.get(label, (cpu,))[0]), peak)
            print(f"  {case} {label}: {cpu:.1f} CPU s, peak {peak:.6g} N", file=sys.stderr)
    return out, md, float(args[1])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--cases", default="oc4,oc4r,tlp,tlpr,ecn")
    ap.add_argument("--hour", action="store_true")
    ap.add_argument("--hour-runs", type=int, default=2)
    ap.add_argument("--hour-cases", default=",".join(HOUR), help="of " + ", ".join(HOUR))
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    args = ap.parse_args()
    lines = ["# integrator: auto (bench/auto.py)", "",
             f"{time.strftime('%Y-%m-%d')}, {os.cpu_count()} cores, load "
             f"{os.getloadavg()[0]:.1f} at the start; {'quick' if args.quick else 'full'} run, "
             f"best of {args.repeats}. RTF: the stepping's real-time factor; errors against the "
             "same code's converged reference (central difference at 1/16 of its stable step; "
             "MoorDyn RK4 at a small step), after the start transient.", ""]
    for name in [c for c in args.cases.split(",") if c]:
        rows, note = bench_case(name, args.quick, args.repeats)
        md = rows[-1][1]
        lines += [f"## {name}", "", f"auto's choice (a row a tick): {note}", "",
                  "| run | RTF | x MoorDyn | peak / mean error (%) |", "|---|---|---|---|"]
        for label, rtf, (pk, mn) in rows:
            lines.append(f"| {label} | {rtf:.1f} | {rtf / md:.2f} | {pk:+.3f} / {mn:+.3f} |")
        lines.append("")
    for case in (args.hour_cases.split(",") if args.hour else ()):
        res, md_label, dur = hour(args.quick, case, args.hour_runs)
        md = res[md_label]
        lines += [f"## Whole processes, {case}, {dur:.0f} s at 0.01 s output (least CPU of "
                  f"{args.hour_runs} interleaved rounds)", "",
                  "| process | CPU s | x MoorDyn | peak after 20 s (N) | vs MoorDyn's peak |",
                  "|---|---|---|---|---|"]
        for name, (cpu, pk) in res.items():
            lines.append(f"| {name} | {cpu:.1f} | {md[0] / cpu:.2f} | {pk:.6g} | "
                         f"{100 * (pk / md[1] - 1):+.3f} % |")
        lines.append("")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "auto.md").write_text("\n".join(lines))
    print(f"wrote {out / 'auto.md'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
