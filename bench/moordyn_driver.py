"""A MoorDyn driver process: MoorDyn's Python module (PyPI ``moordyn``) through harmonic motion.

    python bench/moordyn_driver.py INPUT.txt --fairleads "X,Y,Z[;X,Y,Z...]" --duration S
        [--harmonic DOF AMPLITUDE PERIOD]... [--output-dt 0.01] --output OUT.csv

What a MoorDyn user's own driver does, the counterpart of ``mooring_ros simulate CONFIG
--harmonic ...`` for bench/startup.py's whole-process comparison: only numpy and moordyn are
imported. The platform translates (surge, sway, heave harmonics, no rotation, as the OC4 case
of bench/run.py); the coupled points of INPUT (``--fairleads``, their world positions at t = 0,
in the file's order) move with it. ``moordyn.Init`` (with MoorDyn's own initial-condition
solve) gives the first row; every ``--output-dt`` step writes time, each line's fairlead and
anchor tension and the total force on the coupled points, as simulate writes its rows.
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import os
import sys

import numpy as np

import moordyn

AXIS = {"surge": 0, "sway": 1, "heave": 2}


@contextlib.contextmanager
def quiet():
    """MoorDyn's console chatter (from C, on fd 1) to /dev/null."""
    sys.stdout.flush()
    keep = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    try:
        yield
    finally:
        os.dup2(keep, 1)
        os.close(null)
        os.close(keep)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("input")
    ap.add_argument("--fairleads", required=True, help="X,Y,Z;X,Y,Z;... (m)")
    ap.add_argument("--duration", type=float, required=True)
    ap.add_argument("--harmonic", nargs=3, action="append", default=[])
    ap.add_argument("--output-dt", type=float, default=0.01)
    ap.add_argument("--output", required=True)
    a = ap.parse_args()
    fl0 = np.array([[float(v) for v in p.split(",")] for p in a.fairleads.split(";")])
    amp = np.zeros((len(a.harmonic), 3))
    omega = np.zeros(len(a.harmonic))
    for k, (dof, A, T) in enumerate(a.harmonic):
        amp[k, AXIS[dof]] = float(A)
        omega[k] = 2.0 * np.pi / float(T)

    def motion(t):
        x = (amp * np.sin(omega * t)[:, None]).sum(axis=0)
        v = (amp * (omega * np.cos(omega * t))[:, None]).sum(axis=0)
        return (fl0 + x).ravel().tolist(), np.broadcast_to(v, fl0.shape).ravel().tolist()

    n = int(round(a.duration / a.output_dt))
    times = np.arange(n + 1) * a.output_dt
    with open(a.output, "w", newline="") as f, quiet():
        w = csv.writer(f)
        system = moordyn.Create(a.input)
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        x, _ = motion(0.0)
        moordyn.Init(system, x, [0.0] * len(x))
        lines = [moordyn.GetLine(system, j + 1) for j in range(moordyn.GetNumberLines(system))]
        w.writerow(["time"] + [f"line{j + 1}.{e}_tension" for j in range(len(lines))
                               for e in ("fairlead", "anchor")] + ["force_x", "force_y",
                                                                   "force_z"])
        F = np.zeros(3)
        for k, t in enumerate(times):
            if k:
                x, v = motion(float(t))
                F = np.asarray(moordyn.Step(system, x, v, float(times[k - 1]),
                                            float(t - times[k - 1]))).reshape(-1, 3).sum(axis=0)
            row = [repr(float(t))]
            for ln in lines:
                row += [repr(moordyn.GetLineFairTen(ln)),
                        repr(float(np.linalg.norm(moordyn.GetLineNodeTen(ln, 0))))]
            w.writerow(row + [repr(float(c)) for c in F])
            if k == 0:
                f.flush()
        moordyn.Close(system)
    return 0


if __name__ == "__main__":
    sys.exit(main())
