"""Cost per node and step of a mooring network beside single lines (issue 8's check).

    nice python bench/network_cost.py [--quick] [--repeats N]

Times the compiled central-difference loop (MooringSystem.step over 2 s of simulated time, the
step at the same dt for all cases) on single-line systems and on networks with free points of
about the same number of nodes, and writes bench/results/network.md: the CPU time of this
process per node and integrator step (``time.process_time``, so that the time the process
waits for a core on a loaded machine is not counted), best of ``--repeats``
runs (default 5) of each case, the cases interleaved so that a burst of load elsewhere on the
machine does not hit one case only, with the load average before and after (on a shared machine
the best run is the one least disturbed by other jobs).
"""
from __future__ import annotations

import argparse
import datetime
import os
import platform
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from mooring_ros.core import config  # noqa: E402
from mooring_ros.core.kinematics import Pose, Twist  # noqa: E402
from mooring_ros.core.system import MooringSystem  # noqa: E402


def scaled(cfg, factor):
    return replace(cfg, lines=tuple(replace(ln, segments=max(1, int(round(ln.segments * factor))))
                                    for ln in cfg.lines))


def cost(cfg, dt, duration, repeats=1):
    """Microseconds per node and integrator step (best of ``repeats``), nodes, free points."""
    cfg = cfg.with_solver(integrator="central_difference", dt=dt)
    best = np.inf
    for _ in range(repeats):
        system = MooringSystem(cfg)
        poses = {b.name: (Pose.from_euler(*b.initial_pose), Twist()) for b in cfg.bodies}
        first = cfg.bodies[0].name
        others = {k: v for k, v in poses.items() if k != first}
        system.step(0.0, *poses[first], bodies=others)
        system.step(dt, *poses[first], bodies=others)     # compiled and warm
        steps0 = system.steps
        t0 = time.process_time()        # CPU time of this process: a loaded machine
        # preempts it (wall time grows), the CPU it spends on the steps stays
        for t in np.arange(1, int(duration / 0.1) + 1) * 0.1 + dt:
            system.step(float(t), *poses[first], bodies=others)
        cpu = time.process_time() - t0
        best = min(best, cpu / ((system.steps - steps0) * system.topology.n_nodes))
    return 1e6 * best, system.topology.n_nodes, len(system.topology.free_points)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=5, help="runs per case, the best is kept")
    args = ap.parse_args(argv)
    duration, repeats = (0.5, 1) if args.quick else (2.0, max(1, args.repeats))
    dt = 2e-4
    oc4 = config.load(ROOT / "config" / "oc4_semisubmersible.yaml")
    cases = [("single lines: OC4 semisubmersible, 3 x 80 segments", oc4),
             ("network: OC3-Hywind delta, 3 x (40 + 2 x 6) segments, 3 free points",
              config.load(ROOT / "config" / "oc3_hywind_delta.yaml")),
             ("network: OC3-Hywind delta x 1.5, 3 free points",
              scaled(config.load(ROOT / "config" / "oc3_hywind_delta.yaml"), 1.5)),
             ("network: shared line, 2 bodies, 4 x 30 + 40 segments",
              config.load(ROOT / "config" / "shared_line.yaml")),
             ("network: chain-polyester-chain with clump, x 3, 2 free points",
              scaled(config.load(ROOT / "config" / "chain_polyester_clump.yaml"), 3.0))]
    load0 = os.getloadavg()
    runs = {label: [] for label, _ in cases}
    for k in range(repeats):                 # interleaved: run k of every case, then k + 1
        for label, cfg in cases:
            us, nodes, points = cost(cfg, dt, duration)
            runs[label].append((us, nodes, points))
            print(f"run {k + 1}/{repeats} {label}: {nodes} nodes, {us:.4f} us per node per "
                  "step", flush=True)
    load1 = os.getloadavg()
    rows = [(label, r[0][1], r[0][2], min(x[0] for x in r), max(x[0] for x in r))
            for label, r in runs.items()]
    ref = rows[0][3]
    out = ["# Cost per node of networks (bench/network_cost.py)", "",
           f"Compiled central-difference loop, dt = {dt:g} s, {duration:g} s simulated per "
           f"run; CPU time of the process (`time.process_time`, not wall time: on a loaded "
           f"machine the process waits for a core), best of {repeats} interleaved runs per "
           "case, all in one process (`nice`). "
           f"Measured {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC on "
           f"{os.cpu_count()} cores ({platform.processor() or platform.machine()}) shared with "
           f"other jobs: load average {load0[0]:.2f} before and {load1[0]:.2f} after (1-min). "
           "Even in CPU time single runs on this loaded machine vary by tens of per cent (caches "
           "and the shared core); the best run is the one least disturbed.", "",
           "| case | nodes | free points | us per node per step (best) | / single lines | "
           "slowest run |",
           "|---|---|---|---|---|---|"]
    for label, nodes, points, us, worst in rows:
        out.append(f"| {label} | {nodes} | {points} | {us:.4f} | {us / ref:.2f} | "
                   f"{worst:.4f} |")
    (ROOT / "bench" / "results" / "network.md").write_text("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
