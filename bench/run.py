"""Benchmark mooring_ros against MoorDyn v2 on the same machine, in one run.

    .venv/bin/python bench/run.py [--quick] [--out bench/results]

Writes ``results.md`` (tables) and ``results.png`` (plots) in --out. Not part of the test suite.

Cases (issue 5): (1) OC4 semisubmersible, 3 lines x 80 elements, surge 5 m at 100 s + 0.5 m at
8 s, heave 3 m at 17.5 s, 200 s; (2) ECN Conf. 2, 30 elements of real chain (no compression
stiffness), stroke 0.25 m at 1.58 s, 8 periods. mooring_ros runs at fixed steps and at its
default (the step chosen by solver.tolerance = 1e-3). Both codes are driven at the same coupling step (0.01 s) through the same motion;
each runs its schemes at several internal steps. Accuracy: error of the peak and mean fairlead
tension (after the first 20 s / 3 periods) against a converged reference of the same code (a
very small step). Speed: real-time factor of the stepping alone (simulated / wall time).
Also: the cost of each integrator, the cost and memory against the number of nodes (to
100,000, and a farm of 50 platforms), and peak memory; mooring_node's latency is
bench/latency.py's. All ROS traffic stays on loopback (scripts/ros_env.sh).
"""
from __future__ import annotations

import argparse
import math
import os
import resource
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "test"))   # the MoorDyn runner, the tests' reference helper

from mooring_ros.core import config  # noqa: E402
from mooring_ros.core import system as system_mod  # noqa: E402
from mooring_ros.core.system import MooringSystem  # noqa: E402
from mooring_ros.io.motion import Harmonic, HarmonicMotion  # noqa: E402
from support.moordyn_runner import run_moordyn  # noqa: E402

COUPLING = 0.01
ECN_PERIOD = 1.58
# The ECN snap case is chaotic: its slack-snap cycles differ from period to period and any change
# of the step reorders them, so its loop peak scatters by about +-1.3 % between converged runs
# even over 40 periods (test_accuracy, test_ecn_dynamics). It is compared over 17 settled periods
# with the peak within 2 % (the mean within 1 %), a tolerance above that scatter; OC4 within 1 %.
ECN_PERIODS = 20
PEAK_TOL = {"oc4": 1.0, "ecn": 2.0}


def case(name: str, quick: bool):
    if name == "oc4":
        cfg = config.load(ROOT / "config" / "oc4_semisubmersible.yaml")
        motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("surge", 0.5, 8),
                                 Harmonic("heave", 3, 17.5)])
        duration, settle = (40.0 if quick else 200.0), 20.0
    else:
        cfg = config.load(ROOT / "config" / "ecn_conf2.yaml")
        motion = HarmonicMotion([Harmonic("surge", 0.125, 1.58)])
        duration, settle = (8 if quick else ECN_PERIODS) * ECN_PERIOD, 3 * ECN_PERIOD
    times = np.arange(0, int(round(duration / COUPLING)) + 1) * COUPLING
    return cfg, motion, times, settle


def ours(cfg, motion, times, integrator, dt, tolerance=0.0):
    """A run at a fixed step ``dt`` (no step control), or with ``dt`` 0 the default: the step
    chosen by ``solver.tolerance``."""
    system = MooringSystem(cfg.with_solver(integrator=integrator, dt=dt, tolerance=tolerance))
    T = np.zeros((len(times), len(cfg.lines)))
    # the motion is the harness's, computed before the clock starts as run_moordyn does for
    # MoorDyn: only the step is timed (with its rigid-body fairlead kinematics and outputs)
    inputs = [motion(t) for t in times]
    T[0] = system.step(times[0], *inputs[0]).fairlead_tension
    start = time.perf_counter()
    for k in range(1, len(times)):
        T[k] = system.step(times[k], *inputs[k]).fairlead_tension
    return T, time.perf_counter() - start


def metrics(T, times, settle):
    """Peak and mean fairlead tension after ``settle``. The ECN snap case (settle a multiple of
    its period) takes the peak of its bin-averaged loop, as the thesis treats its tank signals:
    on real chain its single snaps are chaotic from period to period (docs/validation.md)."""
    m = times >= settle
    if settle == 3 * ECN_PERIOD:
        from mooring_ros.loads import tension_loops
        run = tension_loops.HarmonicRun(times, 0.125 * np.sin(2 * np.pi * times / ECN_PERIOD), T, T,
                                        np.zeros((len(times), 6)), ECN_PERIOD, 0.125)
        return tension_loops.loop_peak(run), float(np.mean(T[m]))
    return float(np.max(T[m])), float(np.mean(T[m]))


def sweep(label, runner, steps, ref, times, settle):
    rows = []
    for dt in steps:
        try:
            T, wall = runner(dt)
        except Exception as exc:           # unstable or refused: reported, not hidden
            rows.append((label, dt, math.nan, math.nan, math.nan, f"{type(exc).__name__}"))
            continue
        if not np.all(np.isfinite(T)):
            rows.append((label, dt, math.nan, math.nan, math.nan, "non-finite"))
            continue
        pk, mn = metrics(T, times, settle)
        rows.append((label, dt, (times[-1] - times[0]) / wall, 100 * (pk / ref[0] - 1),
                     100 * (mn / ref[1] - 1), ""))
        print(f"  {label:32s} dt {dt:.2e}: RTF {rows[-1][2]:8.2f}  peak {rows[-1][3]:+7.2f} %"
              f"  mean {rows[-1][4]:+7.2f} %", file=sys.stderr)
    return rows


def retime(name: str, quick: bool, rows, repeats: int = 5) -> list[float]:
    """Best-of-``repeats`` real-time factor of each row, the rows run in turn in every round:
    this machine's speed drifts by up to about 1.8 times from minute to minute (other virtual
    machines on its host), and interleaving gives each code the same fast and slow spells."""
    cfg, motion, times, _ = case(name, quick)
    best = [0.0] * len(rows)
    for _ in range(repeats):
        for j, (label, dt) in enumerate(r[:2] for r in rows):
            if label.startswith("mooring_ros"):
                _, wall = ours(cfg, motion, times, label.split()[-1], dt,
                               1e-3 if "default" in label else 0.0)
            else:
                _, _, wall = run_moordyn(cfg, motion, times, dt, label.split()[-1])
            best[j] = max(best[j], (times[-1] - times[0]) / wall)
    return best


def bench_case(name: str, quick: bool):
    cfg, motion, times, settle = case(name, quick)
    limit = {i: MooringSystem(cfg.with_solver(integrator=i)).dt_limit
             for i in config.INTEGRATORS}
    print(f"{name}: reference runs", file=sys.stderr)
    ref_ours = metrics(ours(cfg, motion, times, "central_difference",
                            limit["central_difference"] / 16)[0], times, settle)
    md_ref_dt = 2.5e-5 if name == "ecn" else 2.5e-4
    T, _, _ = run_moordyn(cfg, motion, times, md_ref_dt, "RK4")
    ref_md = metrics(T, times, settle)
    rows = sweep("mooring_ros default central_difference",
                 lambda dt: ours(cfg, motion, times, "central_difference", dt, 1e-3), [0.0],
                 ref_ours, times, settle)
    for integ in config.INTEGRATORS:
        fr = (0.9, 0.45) if not quick and integ in ("central_difference", "rk4") else (0.9,)
        rows += sweep(f"mooring_ros {integ}", lambda dt, i=integ: ours(cfg, motion, times, i, dt),
                      [f * limit[integ] for f in fr], ref_ours, times, settle)
    # MoorDyn from its largest stable step down (OC4: 7 ms fails in RK4 and RK2)
    md_steps = ([2e-4, 1e-4, 5e-5] if name == "ecn" else [6e-3, 5e-3, 4e-3, 2e-3, 1e-3, 5e-4])
    for scheme in ("RK2", "RK4"):
        rows += sweep(f"MoorDyn {scheme}",
                      lambda dt, s=scheme: (lambda r: (r[0], r[2]))(
                          run_moordyn(cfg, motion, times, dt, s)),
                      md_steps if not quick else md_steps[:2], ref_md, times, settle)
    return rows, ref_ours, ref_md


def best_at_accuracy(rows, prefix, peak_tol=1.0, mean_tol=1.0):
    ok = [r for r in rows if r[0].startswith(prefix) and np.isfinite(r[2])
          and abs(r[3]) <= peak_tol and abs(r[4]) <= mean_tol]
    return max(ok, key=lambda r: r[2]) if ok else None


def scaling(quick: bool):
    """Cost per node-step and memory per node from 6 to 100,000 nodes: the OC4 mooring with
    more elements per line, and a farm of 50 OC4 moorings (50 bodies x 3 lines x 100 elements)
    in one system (central difference, fixed step 0.8 of the stable limit, 10 steps per output
    so that the per-output Python does not hide the kernel's cost)."""
    cfg0 = config.load(ROOT / "config" / "oc4_semisubmersible.yaml")
    motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("heave", 3, 17.5)])
    out = []
    segs = [1, 10, 100, 1000] if quick else [1, 3, 10, 33, 100, 333, 1000, 3333, 10000, 33333]
    cases = [(f"OC4, {s} per line", cfg0.with_segments(s)) for s in segs]
    cases.append(("farm: 50 x OC4, 100 per line", farm()))
    for label, cfg in cases:
        system, dt, per_step, memory = _cost(cfg, motion, 1.0 if quick else 3.0, ticks_of=10,
                                             parallel=False)
        n = system.topology.n_nodes
        _, _, par_step, _ = _cost(cfg, motion, 1.0 if quick else 3.0, ticks_of=10,
                                  parallel=True)
        out.append((label, n, dt, per_step * 1e6, per_step * 1e6 / n, memory / n,
                    par_step * 1e6, MooringSystem(cfg.with_solver(tolerance=0.0)).parallel))
        print(f"  {label}: {n} nodes, {per_step * 1e6 / n:.3f} us per node-step, "
              f"{memory / n:.0f} B per node; lines in parallel x{per_step / par_step:.2f}",
              file=sys.stderr)
    return out


def _cost(cfg, motion, seconds: float, integrator: str | None = None, ticks_of: int = 0,
          parallel: bool | None = None):
    """Wall time per integrator step and traced memory (tracemalloc: numpy's arrays) of a
    system at a fixed step, 0.8 of the scheme's stable limit, without the step control; with
    ``ticks_of`` the output step is that many integrator steps (the per-tick Python spread over
    them), else the 0.01 s coupling step. ``parallel`` forces MooringSystem.parallel (the lines'
    forces in parallel threads) by solver.threads; None keeps the config's."""
    import tracemalloc
    if integrator:
        cfg = cfg.with_solver(integrator=integrator)
    probe = MooringSystem(cfg.with_solver(dt=0.0, tolerance=0.0))
    dt = 0.8 * probe.dt_limit
    tracemalloc.start()
    # (forced on: on all of numba's threads, whatever the size)
    threads = {None: cfg.solver.threads, True: numba.config.NUMBA_NUM_THREADS, False: 1}
    system = MooringSystem(cfg.with_solver(dt=dt, tolerance=0.0, threads=threads[parallel]))
    tick = ticks_of * dt if ticks_of else COUPLING
    system.step(0.0, *motion(0.0))
    system.step(tick, *motion(tick))            # (compiles the scheme's kernel if need be)
    steps0, t = system.steps, tick
    memory = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    wall = 0.0                   # of the steps alone (the harness's motion is not timed)
    while wall < seconds:
        t += tick
        pose, twist = motion(t)
        start = time.perf_counter()
        system.step(t, pose, twist)
        wall += time.perf_counter() - start
    per_step = wall / max(system.steps - steps0, 1)
    return system, dt, per_step, memory


def schemes(quick: bool):
    """Cost of each integrator per step and per node on OC4 (issue 12.2), all compiled."""
    cfg = config.load(ROOT / "config" / "oc4_semisubmersible.yaml")
    motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("heave", 3, 17.5)])
    rows = []
    for name in ("central_difference", "rkn", "abm", "rk4"):
        system, dt, per_step, _ = _cost(cfg, motion, 1.0 if quick else 3.0, name)
        n = system.topology.n_nodes
        evals = system.integrator.evaluations
        rows.append((name, dt, evals, per_step * 1e6, per_step * 1e6 / n,
                     per_step * 1e6 / n / evals, dt / per_step))
        print(f"  {name}: {per_step * 1e6 / n:.3f} us per node-step", file=sys.stderr)
    return rows


def farm(platforms: int = 50, segments: int = 100):
    """A wind farm in one system: ``platforms`` OC4 moorings (3 lines of ``segments`` elements)
    2 km apart on a row, one body each (issue 12.5)."""
    import yaml
    base = yaml.safe_load((ROOT / "config" / "oc4_semisubmersible.yaml").read_text())
    bodies, points, lines = [], [], []
    for k in range(platforms):
        x0 = 2000.0 * k
        bodies.append({"name": f"p{k}", "initial_pose": [x0, 0.0, 0.0, 0.0, 0.0, 0.0]})
        for j, ln in enumerate(base["lines"]):
            a, f = ln["anchor"], ln["fairlead"]
            points += [{"name": f"a{k}_{j}", "type": "fixed",
                        "position": [a[0] + x0, a[1], a[2]]},
                       {"name": f"f{k}_{j}", "type": "body", "body": f"p{k}", "position": f}]
            lines.append({"name": f"p{k}_line{j + 1}", "type": "chain", "length": ln["length"],
                          "segments": segments, "end_a": f"a{k}_{j}", "end_b": f"f{k}_{j}"})
    data = {k: base[k] for k in ("environment", "seabed", "line_types")}
    data.update(name="farm", bodies=bodies, points=points, lines=lines,
                solver={"integrator": "central_difference"})
    return config.from_dict(data, "farm")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="shorter runs, fewer steps")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    started = time.monotonic()
    results = {n: bench_case(n, args.quick) for n in ("oc4", "ecn")}
    print("schemes", file=sys.stderr)
    costs = schemes(args.quick)
    print("scaling", file=sys.stderr)
    scale = scaling(args.quick)
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

    md = ["# Benchmark: mooring_ros against MoorDyn", "",
          f"`bench/run.py{' --quick' if args.quick else ''}`, one run on this machine "
          f"({os.cpu_count()} cores; {time.strftime('%Y-%m-%d')}; "
          f"run time {time.monotonic() - started:.0f} s). Real-time factor (RTF) = simulated "
          "time / wall time of the stepping; errors of the peak and mean fairlead tension "
          "against each code's own converged reference (mooring_ros: central difference at 1/16 of its stable step; MoorDyn: RK4 at dtM = 0.025 ms (ECN) or 0.25 ms (OC4)).", ""]
    titles = {"oc4": "Case 1: OC4 semisubmersible, 3 x 80 elements, 200 s",
              "ecn": f"Case 2: ECN Conf. 2, 30 elements, 1.58 s, "
                     f"{8 if args.quick else ECN_PERIODS} periods (snap loads)"}
    summary = []
    for name, (rows, ref_o, ref_m) in results.items():
        md += [f"## {titles[name]}", "",
               f"References: mooring_ros peak {ref_o[0]:.6g} N, mean {ref_o[1]:.6g} N; "
               f"MoorDyn peak {ref_m[0]:.6g} N, mean {ref_m[1]:.6g} N.", "",
               "| code and scheme | dt (s) | RTF | peak error | mean error | note |",
               "|---|---|---|---|---|---|"]
        for label, dt, rtf, pe, me, note in rows:
            md.append(f"| {label} | {dt:.3g} | {rtf:.2f} | {pe:+.2f} % | {me:+.2f} % | {note} |")
        a = best_at_accuracy(rows, "mooring_ros", PEAK_TOL[name])
        b = best_at_accuracy(rows, "MoorDyn", PEAK_TOL[name])
        if a and b:      # the two compared rows timed again, in turn, best of five each
            ra, rb = retime(name, args.quick, [a, b])
            a, b = a[:2] + (ra,) + a[3:], b[:2] + (rb,) + b[3:]
        ratio = a[2] / b[2] if a and b else math.nan
        summary.append((titles[name], a, b, ratio))
        md.append("")
    md += ["## At equal accuracy", "",
           "The fastest row of each code within 1 % in peak and mean (OC4), within 2 % in peak "
           "and 1 % in mean (ECN's snap case: chaotic, its loop peak scatters by about +-1.3 % "
           "between converged runs), timed again: the two rows in turn, best of five runs "
           "each.", "",
           "| case | fastest mooring_ros | RTF | fastest MoorDyn | RTF | ratio (issue 12: 5) |",
           "|---|---|---|---|---|---|"]
    for title, a, b, ratio in summary:
        md.append(f"| {title} | {a[0] + f' dt {a[1]:.3g}' if a else 'none'} | "
                  f"{a[2] if a else math.nan:.2f} | {b[0] + f' dt {b[1]:.3g}' if b else 'none'} "
                  f"| {b[2] if b else math.nan:.2f} | {ratio:.2f} |")
    md += ["", "## Cost of each integrator (OC4, 3 x 80 elements, all compiled)", "",
           "Fixed step at 0.8 of each scheme's stable limit, no step control, 0.01 s output "
           "steps (the per-output Python included).", "",
           "| scheme | dt (s) | evaluations per step | us per step | us per step per node | "
           "us per evaluation per node | RTF |", "|---|---|---|---|---|---|---|"]
    for name, dt, ev, us, usn, use, rtf in costs:
        md.append(f"| {name} | {dt:.3g} | {ev} | {us:.1f} | {usn:.3f} | {use:.3f} | "
                  f"{rtf:.1f} |")
    md += ["", "## Cost against the number of nodes (central difference)", "",
           "Fixed step at 0.8 of the stable limit, 10 steps per output step (so that the "
           "per-output Python does not hide the kernel). Memory: the peak of what the system "
           "allocates (tracemalloc: numpy's arrays), set-up and first step included, per node. "
           f"One thread, and the lines' forces in {numba.get_num_threads()} threads (numba prange "
           "over lines, MooringSystem.parallel; on by default from "
           f"{system_mod.PARALLEL_NODES} nodes on more than one line: the last column).", "",
           "| system | nodes | dt (s) | us per step | us per step per node | bytes per node "
           "| us per step, lines in parallel | speed-up | parallel by default |",
           "|---|---|---|---|---|---|---|---|---|"]
    for label, n, dt, us, usn, mem, par, default in scale:
        md.append(f"| {label} | {n} | {dt:.3g} | {us:.1f} | {usn:.4f} | {mem:.0f} | {par:.1f} "
                  f"| {us / par:.2f} | {'yes' if default else 'no'} |")
    md += ["", "## mooring_node latency", "",
           "Measured by `bench/latency.py` (the node against the echo baseline in the same run, "
           "and what each latency option changes): see `latency.md`."]
    md += ["", f"Peak memory of the benchmark process: {peak_mb:.0f} MB.", ""]
    (out / "results.md").write_text("\n".join(md) + "\n")
    _plot(results, scale, out / "results.png")
    print("\n".join(md))
    return 0


def _plot(results, scale, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.5))
    for ax, (name, (rows, _, _)) in zip(axs[:2], results.items()):
        for label in sorted({r[0] for r in rows}):
            pts = [(r[2], abs(r[3])) for r in rows if r[0] == label and np.isfinite(r[2])]
            if pts:
                x, y = zip(*pts)
                ax.loglog(x, np.maximum(y, 1e-4), "o-", label=label)
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_xlabel("real-time factor")
        ax.set_ylabel("|peak error| (%)")
        ax.set_title(name)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3, which="both")
    n = [s[1] for s in scale]
    axs[2].loglog(n, [s[3] for s in scale], "o", label="us per step")
    axs[2].loglog(n, [scale[-2][3] * x / n[-2] for x in n], "k--", lw=0.8, label="linear")
    axs[2].set_xlabel("nodes")
    axs[2].set_ylabel("us per integrator step")
    axs[2].legend()
    axs[2].grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(path, dpi=80)


if __name__ == "__main__":
    sys.exit(main())
