"""Start-up of ``mooring_ros simulate``: time from exec to the first output row, and its phases.

    .venv/bin/python bench/startup.py [--runs 7] [--configs NAME ...] [--phases-runs 7]
        [--phases-config oc4_semisubmersible] [--whole-runs 3] [--against DIR ...]
        [--out bench/results/startup.json]

Fresh processes with numba's on-disk cache and Python's bytecode cache warm (one untimed run of
each config and tree fills them first; ``PYTHONDONTWRITEBYTECODE`` is dropped from the measured
processes' environment, as a user's shell would not set it). ``--against DIR`` also measures
another checkout of mooring_ros (e.g. main's) in the same rounds, interleaved, so that both see
the same load: its processes run with ``PYTHONPATH=DIR`` and the same interpreter, so they
import DIR's package instead of this one.

1. **The real process**, for every shipped config (``config/*.yaml``): the console script
   ``.venv/bin/mooring_ros simulate CONFIG --duration 0.01 --harmonic surge 1 10 --quiet`` with
   ``--output`` a named pipe. The time runs from just before the process is started to the
   moment the first data row (the static equilibrium at t = 0) arrives through the pipe
   (``CsvSink`` flushes its first row), and on to the process' exit (wall and CPU time, user +
   system, from ``wait4``). Best and median of ``--runs`` rounds.
2. **Its phases** (``--phases-config``): a probe process (``python -c PROBE``, the same
   interpreter and site) stamps interpreter start-up (exec to the probe's first statement,
   including site, the ``.pth`` files and the ROS wheels' bootstrap re-exec), ``import numpy``,
   ``import numba``, the rest of ``import mooring_ros.cli``, numba's target initialisation
   (its typing and target contexts' ``refresh()``, which the first call of any compiled function
   would do), then runs ``cli.main`` as the console script would and splits its time up to the
   first row into numba's cache loads (every ``Cache.load_overload``, per function) and the
   rest (config, system, static equilibrium, output), and the rest of the process to its exit.
   The probe imports ``mooring_ros.startup`` first where it exists, as ``cli`` does, and keeps
   the collector paused over the target initialisation, as ``simulate`` does. Medians of
   ``--phases-runs`` processes.
3. **Whole processes, the OC4 case of bench/run.py** (``--whole-runs``, 0 to skip): 200 s,
   surge 5 m at 100 s + 0.5 m at 8 s, heave 3 m at 17.5 s, 0.01 s output steps, through
   ``mooring_ros simulate oc4_semisubmersible --harmonic ...`` (its default solver: the step
   chosen by ``solver.tolerance``; and its fastest run within 1 %, central difference at dt
   0.00275 s) and through bench/moordyn_driver.py (MoorDyn RK4 at dtM 0.006 s, its largest
   stable step, and 0.004 s; its input written by ``moordyn_export.moordyn_input``
   beforehand), each its own process from exec to exit, best of ``--whole-runs``,
   interleaved.

Prints Markdown tables and writes the raw numbers as JSON. Not part of the test suite; the
numbers depend on the machine and its load (the load average is printed with them).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
ARGS = ["--duration", "0.01", "--harmonic", "surge", "1", "10", "--quiet"]
OC4 = ["--duration", "200", "--harmonic", "surge", "5", "100", "--harmonic", "surge", "0.5", "8",
       "--harmonic", "heave", "3", "17.5"]
# MoorDyn RK4's largest stable step on this case (7 ms fails) and the old 4 ms; both within
# 0.01 % of its converged peak (bench/run.py)
MOORDYN_DTS = (0.006, 0.004)
# mooring_ros' fastest row within 1 % (bench/run.py): central difference at 0.9 of its limit
FIXED_DT = ["--integrator", "central_difference", "--dt", "0.00275"]

PROBE = r"""
import time
T = [time.time()]
c = time.perf_counter
t = [c()]
try:
    from mooring_ros.cli import startup
except ImportError:
    startup = None
import numpy                                               # noqa: E401
t.append(c())
import numba                                               # noqa: F401
t.append(c())
from mooring_ros import cli
t.append(c())
from numba.core.registry import cpu_target
if startup:
    startup.pause()
cpu_target.typing_context.refresh()
cpu_target.target_context.refresh()
if startup:
    startup.resume()
t.append(c())
import json, sys
from numba.core import caching
from mooring_ros.io import results
loads = []
_load = caching.Cache.load_overload
def load_overload(self, sig, ctx):
    a = c()
    r = _load(self, sig, ctx)
    f = self._py_func
    loads.append((f.__module__.rsplit(".", 1)[-1] + "." + f.__qualname__, c() - a))
    return r
caching.Cache.load_overload = load_overload
_write = results.CsvSink.write
first = []
def write(self, *a, **k):
    if not first:
        first.append(c())
    return _write(self, *a, **k)
results.CsvSink.write = write
cli.main(sys.argv[1:])
t.append(first[0])
sys.stdout.write(json.dumps({"exec": T[0], "t": [b - a for a, b in zip(t, t[1:])],
                             "loads": loads}) + "\n")
sys.stdout.flush()
"""

PHASES = ("interpreter start-up (exec to the first statement: site, .pth, ROS bootstrap "
          "re-exec)", "import numpy", "import numba",
          "the rest of import mooring_ros.cli", "numba target initialisation (typing and "
          "target contexts)", "numba cache loads ({n} functions)",
          "config, system, static equilibrium, first row (without the cache loads)",
          "exec to the first row", "after the first row: second step, exit",
          "whole process")


def shipped_configs() -> list[str]:
    return sorted(p.stem for p in (ROOT / "config").glob("*.yaml")
                  if not p.name.endswith(".params.yaml"))


def load_average() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def tree_env(tree: Path) -> dict:
    """The environment of a measured process: as a user's shell, Python's bytecode cache on
    (PYTHONDONTWRITEBYTECODE, if set here, is dropped: the warm-up run writes the .pyc files)."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    if tree != ROOT:
        env["PYTHONPATH"] = str(tree)
    return env


def first_row(tree: Path, config: str, fifo: Path) -> tuple[float, float, float]:
    """(exec -> first data row, exec -> exit, CPU seconds) of one ``simulate`` process."""
    cmd = [str(BIN / "mooring_ros"), "simulate", config, *ARGS, "--output", str(fifo)]
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, cwd=tree, env=tree_env(tree), stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE)
    with fifo.open() as f:                   # blocks until the process opens its output
        f.readline()                         # the header
        row = f.readline()
        t1 = time.perf_counter()
        f.read()
    err = p.stderr.read()
    _, status, usage = os.wait4(p.pid, 0)
    t2 = time.perf_counter()
    if status != 0 or not row.strip():
        raise RuntimeError(f"{' '.join(cmd)} failed ({status}): {err.decode()}")
    return t1 - t0, t2 - t0, usage.ru_utime + usage.ru_stime


def phases(tree: Path, config: str, out: Path) -> dict:
    cmd = [sys.executable, "-c", PROBE, "simulate", config, *ARGS, "--output", str(out)]
    t0 = time.time()
    w0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=tree,
                       env=tree_env(tree))
    r = json.loads(p.stdout.strip().splitlines()[-1])
    r["start"] = r["exec"] - t0
    r["wall"] = time.perf_counter() - w0
    return r


def phase_rows(runs: list[dict]) -> tuple[list[tuple[str, float]], list[tuple[str, float]]]:
    rows = []
    for r in runs:
        t = r["t"]
        load = sum(d for _, d in r["loads"])
        vals = [r["start"], t[0], t[1], t[2], t[3], load, t[4] - load]
        vals.append(sum(vals))
        vals += [r["wall"] - vals[-1], r["wall"]]
        rows.append(vals)
    med = [statistics.median(v[i] for v in rows) for i in range(len(rows[0]))]
    names = [p.format(n=len(runs[0]["loads"])) for p in PHASES]
    per: dict[str, list[float]] = {}
    for r in runs:
        for name, d in r["loads"]:
            per.setdefault(name, []).append(d)
    loads = sorted(((k, statistics.median(v)) for k, v in per.items()), key=lambda x: -x[1])
    return list(zip(names, med)), loads


def whole_processes(runs: int, trees: list[Path], tmp: Path) -> dict:
    """Wall and CPU seconds of ``runs`` whole processes of ``mooring_ros simulate`` (of each
    tree) and of the MoorDyn driver on the OC4 case, interleaved, and the peak fairlead
    tension each found after 20 s (the same motion)."""
    sys.path.insert(0, str(ROOT))
    from mooring_ros.core.config import load_config
    from mooring_ros.io.moordyn_export import moordyn_input

    cfg = load_config("oc4_semisubmersible")
    assert cfg.initial_pose == (0.0,) * 6
    fl = [list(ln.fairlead) for ln in cfg.lines]      # the body points at the initial pose
    cmds = {}
    for k, tree in enumerate(trees):
        variants = [("default", [])] + ([("central_difference dt 0.00275", FIXED_DT)]
                                        if k == 0 else [])
        for v, (label, extra) in enumerate(variants):
            name = f"mooring_ros simulate, {label}" + (f" ({tree})" if k else "")
            out = tmp / f"ours{k}_{v}.csv"
            cmds[name] = (tree, [str(BIN / "mooring_ros"), "simulate", "oc4_semisubmersible",
                                 *OC4, *extra, "--quiet", "--output", str(out)], out)
    for dt in MOORDYN_DTS:
        md_in = tmp / f"oc4_moordyn_{dt}.txt"
        md_in.write_text(moordyn_input(cfg, fl, dt, "RK4"))
        cmds[f"MoorDyn driver (RK4, dtM {dt:g} s)"] = (
            ROOT, [sys.executable, str(ROOT / "bench" / "moordyn_driver.py"), str(md_in),
                   "--fairleads", ";".join(",".join(repr(float(c)) for c in p) for p in fl),
                   *OC4, "--output", str(tmp / f"moordyn_{dt}.csv")], tmp / f"moordyn_{dt}.csv")
    times: dict[str, list] = {n: [] for n in cmds}
    for _ in range(runs):
        for name, (tree, cmd, _) in cmds.items():
            t0 = time.perf_counter()
            p = subprocess.Popen(cmd, cwd=tree, env=tree_env(tree), stdout=subprocess.DEVNULL)
            _, status, usage = os.wait4(p.pid, 0)
            assert status == 0, cmd
            times[name].append((time.perf_counter() - t0, usage.ru_utime + usage.ru_stime))
    peaks = {}
    for name, (_, _, out) in cmds.items():
        with out.open() as fh:
            head = fh.readline().strip().split(",")
            cols = [i for i, h in enumerate(head) if h.endswith("fairlead_tension")]
            rows = [line.split(",") for line in fh if line.strip()]
        peaks[name] = max(float(r[i]) for r in rows[2000:] for i in cols)
    return {"times": times, "peak_fairlead_tension_after_20s": peaks}


def best_med(xs) -> str:
    return f"{min(xs):.3f} / {statistics.median(xs):.3f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7, help="rounds of processes per config")
    ap.add_argument("--configs", nargs="*", help="default: every shipped config")
    ap.add_argument("--phases-runs", type=int, default=7, help="0: no phase probe")
    ap.add_argument("--phases-config", default="oc4_semisubmersible")
    ap.add_argument("--whole-runs", type=int, default=3, help="0: no whole-process comparison")
    ap.add_argument("--against", nargs="*", default=[], type=Path,
                    help="other checkouts of mooring_ros, measured in the same rounds")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results" / "startup.json"))
    a = ap.parse_args()
    configs = a.configs or shipped_configs()
    trees = [ROOT] + [t.resolve() for t in a.against]
    report = {"date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
              "machine": f"{platform.machine()}, {os.cpu_count()} cores, "
                         f"Python {platform.python_version()}",
              "trees": [str(t) for t in trees], "load_before": load_average()}
    with tempfile.TemporaryDirectory() as tmp:
        fifo = Path(tmp) / "out.csv"
        os.mkfifo(fifo)
        for tree in trees:
            for c in configs:                        # fill numba's cache, untimed
                first_row(tree, c, fifo)
        times = {str(t): {c: [] for c in configs} for t in trees}
        runs = {str(t): [] for t in trees}
        for _ in range(a.runs):
            for c in configs:
                for tree in trees:
                    times[str(tree)][c].append(first_row(tree, c, fifo))
        for _ in range(a.phases_runs):
            for tree in trees:
                runs[str(tree)].append(phases(tree, a.phases_config, Path(tmp) / "probe.csv"))
        whole = whole_processes(a.whole_runs, trees, Path(tmp)) if a.whole_runs else None
    report.update(load_after=load_average(), first_row=times, phases=runs, whole=whole)
    Path(a.out).write_text(json.dumps(report, indent=1) + "\n")

    print(f"{report['date']}, {report['machine']}, load average {report['load_before']} "
          f"(1, 5, 15 min) before, {report['load_after']} after")
    for tree in trees:
        tt = times[str(tree)]
        print(f"\n{tree}:\n\n| config | exec to first row (s) | whole process (s) "
              f"| whole process, CPU (s) |\n|---|---|---|---|")
        for c in configs:
            f, w, cpu = zip(*tt[c])
            print(f"| {c} | {best_med(f)} | {best_med(w)} | {best_med(cpu)} |")
        print(f"\n(best / median of {a.runs})")
        if runs[str(tree)]:
            rows, loads = phase_rows(runs[str(tree)])
            print(f"\n| phase ({a.phases_config}, median of {a.phases_runs} probe processes) "
                  "| s |\n|---|---|")
            for n, v in rows:
                print(f"| {n} | {v:.3f} |")
            print("\n| numba cache load (median) | ms |\n|---|---|")
            for n, v in loads:
                print(f"| {n} | {1e3 * v:.1f} |")
    if whole:
        w = whole["times"]
        print(f"\n| OC4, 200 s, whole process (best of {a.whole_runs}) | wall (s) | CPU (s) "
              "| peak fairlead tension after 20 s (N) |\n|---|---|---|---|")
        for n, v in w.items():
            print(f"| {n} | {min(x[0] for x in v):.2f} | {min(x[1] for x in v):.2f} "
                  f"| {whole['peak_fairlead_tension_after_20s'][n]:.6g} |")
        md = [n for n in w if n.startswith("MoorDyn")]
        print()
        for n in (n for n in w if not n.startswith("MoorDyn")):
            for m in md:
                print(f"- {m} / {n}: wall "
                      f"{min(x[0] for x in w[m]) / min(x[0] for x in w[n]):.2f}, CPU "
                      f"{min(x[1] for x in w[m]) / min(x[1] for x in w[n]):.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
