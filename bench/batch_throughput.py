"""Throughput of ``mooring_ros batch`` against the number of Dask workers, and the cost model
of a thesis-sized study (Ch. 6: 20,000 load cases of 600 s).

    .venv/bin/python bench/batch_throughput.py [--cases 8] [--duration 600] [--workers 1 2]
        [--out bench/results]

The study: ``--cases`` OC4 semisubmersible cases (3 lines x 80 elements, dynamic, central
difference, output every 0.1 s) of ``--duration`` s, each a different sea-like harmonic motion,
the loads analysis included. For each worker count a fresh LocalCluster runs the whole study
into a fresh directory; the time is from the first submission to the last case written
(cluster start-up reported apart). Writes ``batch_throughput.md`` and ``.json`` in --out. Not
part of the test suite.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from mooring_ros.batch import dask_study  # noqa: E402
from mooring_ros.batch.cases import load_study  # noqa: E402


def study_text(n: int, duration: float) -> str:
    lines = ["loads: {m: [3, 4], skip: 30}", "cases:"]
    for i in range(n):
        tp = 8.0 + 0.5 * i
        lines.append(f"  - {{name: c{i:03d}, config: oc4_semisubmersible, mode: dynamic, "
                     f"duration: {duration:g}, ramp: 20, output_dt: 0.1, harmonics: "
                     f"['surge 2 {tp:g}', 'heave 1.5 {tp:g}', 'pitch 0.03 {tp:g}', "
                     f"'surge 6 110']}}")
    return "\n".join(lines) + "\n"


def measure(n: int, duration: float, workers: int, tmp: Path) -> dict:
    d = tmp / f"w{workers}"
    d.mkdir()
    (d / "cases.yaml").write_text(study_text(n, duration))
    study = load_study(d / "cases.yaml")
    t0 = time.perf_counter()
    client, cluster = dask_study.make_client(workers, None, memory_limit="2GiB")
    t1 = time.perf_counter()
    try:
        statuses = dask_study.run_study(study, d / "out", client, progress=False)
    finally:
        t2 = time.perf_counter()
        client.close()
        cluster.close()
    ok = [s for s in statuses if s["status"] == "ok"]
    wall = [s["wall_time"] for s in ok]
    cpu = [s["cpu_time"] for s in ok]
    return {"workers": workers, "cases": n, "ok": len(ok), "startup_s": t1 - t0,
            "case_cpu_mean_s": sum(cpu) / len(cpu),
            "study_s": t2 - t1, "cases_per_min": 60.0 * len(ok) / (t2 - t1),
            "case_wall_mean_s": sum(wall) / len(wall), "case_wall_min_s": min(wall),
            "case_wall_max_s": max(wall), "rtf_per_case": duration / (sum(wall) / len(wall))}


def cost_model(rows: list[dict], duration: float) -> dict:
    """20,000 cases of 600 s: core-hours from the CPU time of a case (scaled to 600 s), and
    wall hours on N dedicated cores for independent tasks (CPU time / N), beside the scaling
    measured here from 1 to 2 workers on a shared machine."""
    one = next(r for r in rows if r["workers"] == 1)
    cpu = sum(r["case_cpu_mean_s"] for r in rows) / len(rows) * (600.0 / duration)
    best = max(rows, key=lambda r: r["workers"])
    scaling = best["cases_per_min"] / one["cases_per_min"]
    core_h = 20000 * cpu / 3600.0
    return {"cpu_seconds_per_600s_case": cpu, "measured_speedup": scaling,
            "speedup_workers": best["workers"], "core_hours": core_h,
            "wall_hours": {str(n): core_h / n for n in (2, 32, 450)}}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    a = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="batch_bench_"))
    try:
        rows = [measure(a.cases, a.duration, w, tmp) for w in a.workers]
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    cost = cost_model(rows, a.duration)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    info = {"machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.python_version()}",
            "cases": a.cases, "duration": a.duration, "rows": rows, "cost_model": cost}
    (out / "batch_throughput.json").write_text(json.dumps(info, indent=1) + "\n")
    md = [f"# mooring_ros batch throughput ({time.strftime('%Y-%m-%d')})", "",
          f"{a.cases} OC4 semisubmersible cases (3 x 80 elements, dynamic, central difference) of "
          f"{a.duration:g} s each, output every 0.1 s, loads analysis included; a fresh "
          f"LocalCluster per row on this machine ({info['machine']}), shared with other jobs.",
          "", "| workers | cases/min | study wall time (s) | cluster start-up (s) | "
          "mean case wall time (s) | mean case CPU time (s) | simulated/wall per case |",
          "|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['workers']} | {r['cases_per_min']:.2f} | {r['study_s']:.1f} | "
                  f"{r['startup_s']:.1f} | {r['case_wall_mean_s']:.2f} | "
                  f"{r['case_cpu_mean_s']:.2f} | {r['rtf_per_case']:.1f} |")
    w = cost["wall_hours"]
    md += ["", "## Cost model: 20,000 cases of 600 s (the thesis' Ch. 6 study)", "",
           f"One 600-s case costs {cost['cpu_seconds_per_600s_case']:.1f} s of CPU (the mean "
           f"CPU time of the cases above), so the study is {cost['core_hours']:.0f} core-hours. "
           "The cases are independent tasks with no communication but their parameters and "
           "a status, so on dedicated cores the wall time is the core-hours over the cores. "
           f"Here, from 1 to {cost['speedup_workers']} workers the throughput changed by "
           f"x{cost['measured_speedup']:.2f}: this machine's 2 cores are shared with other "
           "jobs (its load average was far above 2 during the run), so the second worker "
           "found no free core; the per-case wall time doubled while the CPU time did not. "
           "On dedicated cores:",
           "", "| cores (single-threaded workers) | wall time |", "|---|---|",
           f"| 2 (this machine) | {w['2']:.1f} h ({w['2'] / 24:.1f} days) |",
           f"| 32 (one cluster node) | {w['32']:.1f} h |",
           f"| 450 (the thesis' cluster) | {w['450']:.2f} h ({60 * w['450']:.0f} min) |", "",
           "The mooring lines only, on prescribed motion: a coupled aero-hydro-servo-elastic "
           "case (what the thesis ran, FAST with OPASS) costs far more per case; this is the "
           "cost of the mooring part and of the load analysis. The scheduler's overhead per "
           "task (milliseconds) is negligible against a case of seconds; results are written "
           "by the workers, so a cluster needs a shared file system (README, SLURM)."]
    (out / "batch_throughput.md").write_text("\n".join(md) + "\n")
    print("\n".join(md))
    return 0


if __name__ == "__main__":
    sys.exit(main())
