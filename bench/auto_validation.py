"""docs/validation.md section 5b: ``integrator: auto`` on every shipped config the implicit
scheme takes (bench/implicit.py's VALIDATION), against central difference converged (1/16 of
its stable step), central difference's default beside it: bench/implicit.py's validation
motion (abrupt: full velocity at t = 0; platforms 60 s after 20 s, ECN 10 periods of the 1.58 s
stroke after 3) and the same ramped in over 20 s (platforms 120 s after 40 s; ECN over 3
periods, 20 periods after 6).

    .venv/bin/python bench/auto_validation.py [--quick]

Prints the table (markdown) on stdout. Not part of the test suite.
"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import implicit as imp  # noqa: E402
import run as base  # noqa: E402
from run import ROOT, config, Harmonic, HarmonicMotion, MooringSystem  # noqa: E402

CD = "central_difference"


def ticks(cfg, motion, times, integrator, dt=0.0, tolerance=1e-3):
    system = MooringSystem(cfg.with_solver(integrator=integrator, dt=dt, tolerance=tolerance))
    T = np.array([system.step(t, *motion(t)).fairlead_tension for t in times])
    return T, system


def main() -> int:
    quick = "--quick" in sys.argv
    print("| config | start | reference peak / mean (N) | CD default peak / mean (%) | "
          "auto peak / mean (%) | auto: the scheme at the end, explicit holds, switches |")
    print("|---|---|---|---|---|---|")
    for name in imp.VALIDATION:
        cfg = config.load(ROOT / "config" / f"{name}.yaml")
        lim = MooringSystem(cfg.with_solver(integrator=CD)).dt_limit
        for ramped in (False, True):
            if name.startswith("ecn"):
                P = base.ECN_PERIOD
                ramp = 3 * P if ramped else 0.0
                motion = HarmonicMotion([Harmonic("surge", 0.125, P)], ramp=ramp)
                duration = ((12 if quick else 20) if ramped else (6 if quick else 10)) * P
                settle = (6 if ramped else 3) * P
            else:
                heave = 0.02 if name == "umaine_tlp" else 0.2
                ramp = 20.0 if ramped else 0.0
                motion = HarmonicMotion([Harmonic("surge", 4, 30), Harmonic("surge", 0.5, 8),
                                         Harmonic("heave", heave, 12)], ramp=ramp)
                duration = (60.0 if quick else 120.0) if ramped else (30.0 if quick else 60.0)
                settle = 40.0 if ramped else 20.0
            times = np.arange(0, int(round(duration / base.COUPLING)) + 1) * base.COUPLING
            ref = base.metrics(ticks(cfg, motion, times, CD, lim / 16, 0.0)[0], times, settle)
            cells = []
            for integ in (CD, "auto"):
                T, system = ticks(cfg, motion, times, integ)
                pk, mn = base.metrics(T, times, settle)
                cells.append(f"{100 * (pk / ref[0] - 1):+.3f} / {100 * (mn / ref[1] - 1):+.3f}")
            c = system.stepper.choice
            what = (f"{system.scheme}, {c.holds}, {c.switches}" if c is not None
                    else f"{system.scheme} ({system.stepper.auto_note})")
            print(f"| {name} | {'ramped ' + format(ramp, 'g') + ' s' if ramped else 'abrupt'} "
                  f"| {ref[0]:.6g} / {ref[1]:.6g} | {cells[0]} | {cells[1]} | {what} |",
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
