"""Benchmark of the implicit scheme (issue 30: ``solver.integrator: generalized_alpha``) against
central difference and MoorDyn RK4, side by side in one run.

    .venv/bin/python bench/implicit.py [--quick] [--out bench/results]

Writes ``implicit.md`` in --out. Not part of the test suite.

Cases: run.py's OC4 semi (3 x 80, its prescribed motion, 200 s; ``oc4r``: the same motion
ramped in over 20 s) and ECN Conf. 2 (1.58 s stroke, 20 periods), and the UMaine TLP (3 taut
tendons x 40, EA 7.7 GN; surge 5 m at 100 s + 0.5 m at 8 s, heave 0.05 m at 17.5 s, 200 s: the
tendons stay taut). Every code at the 0.01 s coupling step, through the same motion. Accuracy
as run.py's: the peak and mean fairlead tension after the start transient against a converged
reference of the same code (central difference at 1/16 of its stable step; MoorDyn RK4 at a
small step). Speed: real-time factor of the stepping alone, best of ``--repeats`` interleaved
rounds (the machine is shared and its speed drifts: compare the ratios within one run), tick by
tick (``MooringSystem.step`` a row) and in ``simulate``'s blocks (``step_block``: the implicit
scheme's steps across rows where its step is longer than two rows). Then whole processes on OC4
(:func:`whole`, ``--whole-runs``), and the cost per node-step of both schemes from 6 to 100,000
nodes (run.py's OC4 lines with more elements, a fixed step, 10 steps per output).
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run as base  # noqa: E402
from run import ROOT, config, Harmonic, HarmonicMotion, MooringSystem, run_moordyn  # noqa: E402

GA, CD = "generalized_alpha", "central_difference"
MD_STEPS = {"oc4": [6e-3, 3e-3], "oc4r": [6e-3, 3e-3], "tlp": [1e-3, 8e-4, 5e-4],
            "ecn": [2e-4, 1e-4, 5e-5]}
# MoorDyn's converged references (its 6 ms steady peak equals its 2 ms one within 0.01 %, and
# every TLP row is within 0.001 %: results.md)
MD_REF = {"oc4": 1e-3, "oc4r": 1e-3, "tlp": 2.5e-4, "tlpr": 2.5e-4, "ecn": 2.5e-5}
#: GA's fixed steps as multiples of central difference's stable step, tick by tick and in
#: blocks (steps across rows where longer than two rows)
GA_FACTORS = {"oc4": (1, 2, 8), "oc4r": (1, 8, 16), "tlp": (8, 16, 32), "ecn": (1, 2)}


def case(name: str, quick: bool):
    if name == "oc4r":                     # run.py's OC4 motion ramped in over 20 s
        cfg, motion, times, settle = base.case("oc4", quick)
        return cfg, HarmonicMotion(motion.harmonics, ramp=20.0), times, settle
    if name == "tlpr":                     # the TLP's motion ramped in over 20 s
        cfg, motion, times, settle = case("tlp", quick)
        return cfg, HarmonicMotion(motion.harmonics, ramp=20.0), times, settle
    if name != "tlp":
        return base.case(name, quick)
    cfg = config.load(ROOT / "config" / "umaine_tlp.yaml")
    motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("surge", 0.5, 8),
                             Harmonic("heave", 0.05, 17.5)])
    duration = 40.0 if quick else 200.0
    times = np.arange(0, int(round(duration / base.COUPLING)) + 1) * base.COUPLING
    return cfg, motion, times, 20.0


def rows_of(name: str, quick: bool):
    """(label, integrator or MoorDyn scheme, dt (0: the step control's), code) of a case."""
    cfg, _, _, _ = case(name, quick)
    lim = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    rows = [("mooring_ros default central_difference", CD, 0.0, "ours"),
            ("mooring_ros central_difference 0.9 x stable", CD, 0.9 * lim, "ours"),
            ("mooring_ros default central_difference, blocks", CD, 0.0, "blocks"),
            ("mooring_ros default generalized_alpha", GA, 0.0, "ours"),
            ("mooring_ros default generalized_alpha, blocks", GA, 0.0, "blocks")]
    for f in GA_FACTORS[name]:
        rows.append((f"mooring_ros generalized_alpha {f} x CD stable", GA, f * lim, "ours"))
        rows.append((f"mooring_ros generalized_alpha {f} x CD stable, blocks", GA, f * lim,
                     "blocks"))
    for dt in MD_STEPS[name][:2] if quick else MD_STEPS[name]:
        rows.append((f"MoorDyn RK4 {dt:g}", "RK4", dt, "md"))
    return rows, lim


def run_row(row, cfg, motion, times):
    label, scheme, dt, code = row
    if code == "md":
        T, _, wall = run_moordyn(cfg, motion, times, dt, scheme)
        return T, wall
    tol = 1e-3 if dt == 0.0 else 0.0
    warm = MooringSystem(cfg.with_solver(integrator=scheme, dt=dt, tolerance=tol))
    warm.step(0.0, *motion(0.0))
    warm.step(0.01, *motion(0.01))                   # (compiled code loaded before the clock)
    if code == "blocks":
        blocks(cfg, motion, times[:3], scheme, dt, tol)
        return blocks(cfg, motion, times, scheme, dt, tol)
    return base.ours(cfg, motion, times, scheme, dt, tol)


def blocks(cfg, motion, times, integrator, dt, tolerance):
    """base.ours through ``simulate``'s block path (``MooringSystem.step_block`` over blocks
    of run_blocks' size, the motion sampled before the clock): the one-call tick a row without
    Python per row, and the implicit scheme's steps across rows."""
    from mooring_ros.io import motion_block, run_blocks
    system = MooringSystem(cfg.with_solver(integrator=integrator, dt=dt, tolerance=tolerance))
    arrays = motion_block.sample(motion, times)
    T = np.zeros((len(times), len(cfg.lines)))
    T[0] = system.step(times[0], *motion(times[0])).fairlead_tension
    rows = int(max(1, min(run_blocks.MAX_ROWS, run_blocks.STEPS * system.dt / base.COUPLING)))
    start = time.perf_counter()
    i = 1
    while i < len(times):
        j = min(len(times), i + rows)
        b = system.step_block(times[i:j], *(a[i:j] for a in arrays))
        if b is None or b.done == 0:          # (a row the block declines: on its own)
            T[i] = system.step(times[i], *motion(times[i])).fairlead_tension
            i += 1
            continue
        T[i:i + b.done] = b.fairlead_tension
        i += b.done
    return T, time.perf_counter() - start


def bench_case(name: str, quick: bool, repeats: int):
    cfg, motion, times, settle = case(name, quick)
    rows, lim = rows_of(name, quick)
    print(f"{name}: references", file=sys.stderr)
    ref = {"ours": base.metrics(base.ours(cfg, motion, times, CD, lim / 16)[0], times, settle),
           "md": base.metrics(run_moordyn(cfg, motion, times, MD_REF[name], "RK4")[0], times,
                              settle)}
    res = []
    best = [0.0] * len(rows)
    for rnd in range(repeats):
        for j, row in enumerate(rows):
            try:
                T, wall = run_row(row, cfg, motion, times)
            except Exception as exc:           # unstable or refused: reported, not hidden
                if rnd == 0:
                    res.append((row[0], row[2], math.nan, math.nan, type(exc).__name__))
                continue
            best[j] = max(best[j], (times[-1] - times[0]) / wall)
            if rnd == 0:
                if not np.all(np.isfinite(T)):
                    res.append((row[0], row[2], math.nan, math.nan, "non-finite"))
                    continue
                pk, mn = base.metrics(T, times, settle)
                r = ref["ours" if row[3] == "blocks" else row[3]]
                res.append((row[0], row[2], 100 * (pk / r[0] - 1), 100 * (mn / r[1] - 1), ""))
            print(f"  {row[0]:48s} RTF {best[j]:8.2f}  peak {res[j][2]:+7.3f} %  mean "
                  f"{res[j][3]:+7.3f} %", file=sys.stderr)
    return [(r[0], r[1], b, r[2], r[3], r[4]) for r, b in zip(res, best)], lim


def scaling(quick: bool):
    """Cost per node-step and memory per node of both schemes (run.py's _cost: a fixed step,
    0.8 of the scheme's limit, generalized_alpha's its starting step), one thread."""
    cfg0 = config.load(ROOT / "config" / "oc4_semisubmersible.yaml")
    motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("heave", 3, 17.5)])
    segs = [1, 10, 100, 1000] if quick else [1, 10, 100, 1000, 10000, 33333]
    out = []
    for s in segs:
        cfg = cfg0.with_segments(s)
        row = [f"OC4, {s} per line"]
        for integ in (CD, GA):
            system, dt, per_step, memory = base._cost(cfg, motion, 1.0 if quick else 2.0,
                                                      integ, ticks_of=10, parallel=False)
            n = system.topology.n_nodes
            row += [n, dt, per_step * 1e6 / n, memory / n]
        out.append(row)
        print(f"  {row[0]}: {row[1]} nodes, CD {row[3]:.3f} us/node-step, GA {row[7]:.3f}",
              file=sys.stderr)
    return out


def moordyn_driver(cfg, args, tmp: Path, dt: float = 0.006):
    """(command, its output file) of bench/moordyn_driver.py on ``cfg`` exported to MoorDyn
    (RK4 at ``dt``: 6 ms, its largest stable step on run.py's OC4 case) through simulate's
    motion ``args``, its files in ``tmp``."""
    from mooring_ros.io.moordyn_export import moordyn_input
    fl = [list(ln.fairlead) for ln in cfg.lines]
    md_in = tmp / "oc4_moordyn.txt"
    md_in.write_text(moordyn_input(cfg, fl, dt, "RK4"))
    out = tmp / "moordyn.csv"
    return ([sys.executable, str(ROOT / "bench" / "moordyn_driver.py"), str(md_in),
             "--fairleads", ";".join(",".join(repr(float(c)) for c in p) for p in fl), *args,
             "--output", str(out)], out)


def whole(runs: int, quick: bool):
    """CPU seconds (user + system, from exec to exit) of whole processes on run.py's OC4 case
    at 0.01 s output: ``mooring_ros simulate`` (central difference's default, generalized_alpha's
    default and at 1 and 8 times the explicit stable step: its blocks, steps across rows) and
    bench/moordyn_driver.py (MoorDyn RK4 at 6 ms, its largest stable step), best of ``runs``,
    interleaved; and the same simulate at --duration 0.01 (start-up, statics, the first row:
    what a process pays before its stepping and output), and each run's peak fairlead tension
    after 20 s."""
    import tempfile
    import startup
    cfg = config.load(ROOT / "config" / "oc4_semisubmersible.yaml")
    lim = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
    args = list(startup.OC4)
    if quick:
        args[1] = "40"
    tmp = Path(tempfile.mkdtemp(prefix="implicit_whole_"))
    sim = [str(startup.BIN / "mooring_ros"), "simulate", "oc4_semisubmersible"]
    variants = {"central_difference default": ["--integrator", CD],
                "auto (the config's default)": [],
                "generalized_alpha default": ["--integrator", GA],
                "generalized_alpha 1 x CD stable": ["--integrator", GA, "--dt", repr(lim)],
                "generalized_alpha 8 x CD stable": ["--integrator", GA, "--dt", repr(8 * lim)]}
    cmds = {}
    for k, (label, extra) in enumerate(variants.items()):
        out = tmp / f"ours{k}.csv"
        cmds[f"simulate, {label}"] = ([*sim, *args, *extra, "--quiet", "--output", str(out)],
                                      out)
    cmds["simulate --duration 0.01 (start-up, statics, first row)"] = (
        [*sim, *startup.ARGS, "--output", str(tmp / "first.csv")], None)
    cmds["MoorDyn driver (RK4, dtM 0.006 s)"] = moordyn_driver(cfg, args, tmp)
    cpu = {n: [] for n in cmds}
    for _ in range(runs):
        for name, (cmd, _) in cmds.items():
            cpu[name].append(process_cpu(cmd))
            print(f"  {name}: {cpu[name][-1]:.2f} CPU s", file=sys.stderr)
    peaks = {name: peak_after(out) for name, (_, out) in cmds.items() if out is not None}
    return {n: min(v) for n, v in cpu.items()}, peaks


def process_cpu(cmd) -> float:
    """CPU seconds (user + system, exec to exit) of the process ``cmd`` run in the tree as a
    user's shell runs it (startup.tree_env); it must exit 0."""
    import os
    import subprocess
    import startup
    p = subprocess.Popen(cmd, cwd=ROOT, env=startup.tree_env(ROOT), stdout=subprocess.DEVNULL)
    _, status, usage = os.wait4(p.pid, 0)
    assert status == 0, cmd
    return usage.ru_utime + usage.ru_stime


def peak_after(path: Path, skip: int = 2000) -> float:
    """The largest fairlead tension of a results CSV after its first ``skip`` rows (20 s at
    0.01 s output)."""
    with path.open() as fh:
        head = fh.readline().strip().split(",")
        cols = [i for i, h in enumerate(head) if h.endswith("fairlead_tension")]
        rows = [line.split(",") for line in fh if line.strip()]
    return max(float(r[i]) for r in rows[skip:] for i in cols)


VALIDATION = ("oc4_semisubmersible", "oc3_hywind", "umaine_spar", "umaine_tlp", "ecn_conf1",
              "ecn_conf2", "shared_line")


def validation(quick: bool):
    """docs/validation.md section 8: every shipped config the implicit scheme takes (lines
    between fixed and moving ends) through a prescribed motion, generalized_alpha at the explicit
    stable step and at its default (the step control) against central difference converged (1/16
    of its stable step), central difference's default beside it. Platforms: surge 4 m at 30 s +
    0.5 m at 8 s, heave 0.2 m at 12 s (the TLP 0.02 m), 60 s, after 20 s; ECN: run.py's stroke
    at 1.58 s, 10 periods, the loop peak after 3 (the snap case: chaotic, about +-1.3 %)."""
    out = []
    for name in VALIDATION:
        cfg = config.load(ROOT / "config" / f"{name}.yaml")
        if name.startswith("ecn"):
            motion = HarmonicMotion([Harmonic("surge", 0.125, base.ECN_PERIOD)])
            duration, settle = (6 if quick else 10) * base.ECN_PERIOD, 3 * base.ECN_PERIOD
        else:
            heave = 0.02 if name == "umaine_tlp" else 0.2
            motion = HarmonicMotion([Harmonic("surge", 4, 30), Harmonic("surge", 0.5, 8),
                                     Harmonic("heave", heave, 12)])
            duration, settle = (30.0 if quick else 60.0), 20.0
        times = np.arange(0, int(round(duration / base.COUPLING)) + 1) * base.COUPLING
        lim = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
        ref = base.metrics(base.ours(cfg, motion, times, CD, lim / 16)[0], times, settle)
        row = [name, lim, ref[0], ref[1]]
        for integ, dt in ((CD, 0.0), (GA, lim), (GA, 0.0)):
            T, _ = base.ours(cfg, motion, times, integ, dt, 1e-3 if dt == 0.0 else 0.0)
            pk, mn = base.metrics(T, times, settle)
            row += [100 * (pk / ref[0] - 1), 100 * (mn / ref[1] - 1)]
        out.append(row)
        print("  " + " ".join(f"{x:.4g}" if isinstance(x, float) else str(x) for x in row),
              file=sys.stderr)
    return out


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="shorter runs, fewer steps")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--cases", default="oc4,oc4r,tlp,ecn", help="comma-separated; '' none")
    ap.add_argument("--no-scaling", action="store_true")
    ap.add_argument("--whole-runs", type=int, default=2, help="0: no whole processes")
    ap.add_argument("--validation", action="store_true",
                    help="only the shipped configs' table (docs/validation.md section 8)")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    args = ap.parse_args()
    lines = ["# The implicit scheme against central difference and MoorDyn RK4 (issue 30)", "",
             f"bench/implicit.py{' --quick' if args.quick else ''}, {time.strftime('%Y-%m-%d')}"
             ": real-time factors of the stepping alone, best of "
             f"{args.repeats} interleaved rounds on a shared machine (compare ratios within a "
             "table); errors of the peak and mean fairlead tension after the start transient "
             "against the same code's converged reference.", ""]
    if args.validation:
        lines = ["| config | CD stable dt (ms) | reference peak (N) | reference mean (N) | CD "
                 "default peak / mean (%) | GA at the CD stable dt peak / mean (%) | GA default "
                 "peak / mean (%) |", "|---|---|---|---|---|---|---|"]
        for r in validation(args.quick):
            lines.append(f"| {r[0]} | {r[1] * 1e3:.3f} | {r[2]:.6g} | {r[3]:.6g} | "
                         f"{r[4]:+.3f} / {r[5]:+.3f} | {r[6]:+.3f} / {r[7]:+.3f} | "
                         f"{r[8]:+.3f} / {r[9]:+.3f} |")
        print("\n".join(lines))
        return 0
    for name in filter(None, args.cases.split(",")):
        rows, lim = bench_case(name, args.quick, args.repeats)
        lines += [f"## {name} (central difference's stable step {lim * 1e3:.3f} ms)", "",
                  "| run | dt (s) | real-time factor | peak error (%) | mean error (%) | note |",
                  "|---|---|---|---|---|---|"]
        for r in rows:
            lines.append(f"| {r[0]} | {r[1]:.3g} | {r[2]:.1f} | {r[3]:+.3f} | {r[4]:+.3f} | "
                         f"{r[5]} |")
        lines.append("")
    if args.whole_runs:
        cpu, peaks = whole(args.whole_runs, args.quick)
        ref = peaks["MoorDyn driver (RK4, dtM 0.006 s)"]
        lines += ["## Whole processes, OC4 (run.py's motion, 0.01 s output)", "",
                  f"CPU seconds from exec to exit, best of {args.whole_runs}, interleaved; "
                  "the peak fairlead tension after 20 s against MoorDyn's.", "",
                  "| process | CPU s | peak against MoorDyn's (%) |", "|---|---|---|"]
        for name, c in cpu.items():
            pk = f"{100 * (peaks[name] / ref - 1):+.3f}" if name in peaks else ""
            lines.append(f"| {name} | {c:.2f} | {pk} |")
        lines.append("")
    if not args.no_scaling:
        lines += ["## Cost per node-step", "",
                  "| system | nodes | CD dt (s) | CD us/node-step | CD B/node | GA dt (s) | "
                  "GA us/node-step | GA B/node |", "|---|---|---|---|---|---|---|---|"]
        for r in scaling(args.quick):
            lines.append(f"| {r[0]} | {r[1]} | {r[2]:.3g} | {r[3]:.3f} | {r[4]:.0f} | "
                         f"{r[6]:.3g} | {r[7]:.3f} | {r[8]:.0f} |")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "implicit.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
