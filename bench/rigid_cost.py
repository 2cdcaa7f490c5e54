"""Cost of the rod and body terms per step (issue 23), beside MoorDyn-C 2.7.2 on the same files.

    nice python bench/rigid_cost.py [--repeats N]

Steps the reference files of test/moordyn_cases (rod_sinking.dat: two free 10-segment rods;
rod_surface_piercing.dat: two held rods of 15 and 20 segments; body_pitch_decay.dat: a free
body carrying two 25-segment rods) with :class:`mooring_ros.core.rigid.RigidSystem` (compiled
RK4, the file's dtM) and the files with lines on rods and bodies (buoy_rod_line.dat: a free and
a fixed rod with a 20-segment line each; body_three_lines.dat: the body on three 30-segment
chains) with :class:`mooring_ros.core.rigid_lines.RigidLineSystem` over 20 s, and MoorDyn-C
(PyPI ``moordyn``) over the same 20 s in coupling steps of 0.05 s; writes
bench/results/rigid.md: CPU time of this process per RK4 step and per node (rod and line
nodes) and step (``time.process_time``), best of ``--repeats`` runs (default 3), with the load
average.
"""
from __future__ import annotations

import argparse
import datetime
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "test"))

from mooring_ros.core import rigid_lines  # noqa: E402
from mooring_ros.core.rigid import RigidSystem, load_model  # noqa: E402

CASES = ROOT / "test" / "moordyn_cases"
FILES = ("rod_sinking.dat", "rod_surface_piercing.dat", "body_pitch_decay.dat",
         "buoy_rod_line.dat", "body_three_lines.dat")
WITH_LINES = ("buoy_rod_line.dat", "body_three_lines.dat")
DURATION = 20.0


def ours(name: str) -> tuple[float, int, int]:
    lines = name in WITH_LINES
    s = rigid_lines.load(CASES / name) if lines else RigidSystem(load_model(CASES / name))
    s.advance(s.dt)                                     # compiled (or loaded) before timing
    t0 = time.process_time()
    if lines:                       # (its outputs every 0.05 s, as simulate's default rows)
        for _ in range(int(round(DURATION / 0.05))):
            s.advance(0.05)
    else:
        s.advance(DURATION)
    steps = int(round(DURATION / s.dt))
    model = s.rs.model if lines else s.model
    nodes = sum(r.segments + 1 for r in model.rods) + (s.n if lines else 0)
    return time.process_time() - t0, steps, nodes


def moordyn_cpu(name: str) -> float:
    import moordyn
    from support.moordyn_runner import quiet_stdout

    import shutil
    import tempfile

    path = Path(tempfile.mkdtemp(prefix="rigid_cost_")) / name   # (MoorDyn writes .out files
    shutil.copy(CASES / name, path)                               # next to its input)
    with quiet_stdout():
        system = moordyn.Create(str(path))
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        n = moordyn.NCoupledDOF(system)
        moordyn.Init(system, [0.0] * n, [0.0] * n)
        t, t0 = 0.0, time.process_time()
        for _ in range(int(round(DURATION / 0.05))):
            moordyn.Step(system, [0.0] * n, [0.0] * n, t, 0.05)
            t += 0.05
        cpu = time.process_time() - t0
        moordyn.Close(system)
    return cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    load0 = os.getloadavg()[0]
    rows = []
    for name in FILES:
        best = min((ours(name) for _ in range(args.repeats)), key=lambda x: x[0])
        md = min(moordyn_cpu(name) for _ in range(args.repeats))
        cpu, steps, nodes = best
        rows.append(f"| `{name}` | {nodes} | {steps} | {cpu:.3f} | {1e6 * cpu / steps:.1f} | "
                    f"{1e9 * cpu / steps / nodes:.0f} | {md:.3f} |")
    text = "\n".join([
        "# Rods and free bodies: cost per step (bench/rigid_cost.py)", "",
        f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M} UTC, load average "
        f"{load0:.1f} -> {os.getloadavg()[0]:.1f}; {DURATION:g} s simulated, RK4 at the files' "
        "dtM (0.002 s; with lines 0.0005 and 0.001 s), best of " f"{args.repeats}; CPU of "
        "this process.", "",
        "| file | rod and line nodes | RK4 steps | CPU (s) | per step (us) | "
        "per node and step (ns) | MoorDyn-C 2.7.2 CPU (s) |",
        "|---|---|---|---|---|---|---|", *rows, ""])
    out = ROOT / "bench" / "results" / "rigid.md"
    out.write_text(text)
    print(text)


if __name__ == "__main__":
    main()
