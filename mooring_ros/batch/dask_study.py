"""``mooring_ros batch``: load cases as independent tasks on Dask distributed.

- a ``distributed.LocalCluster`` (one single-threaded worker process per core, loopback only) by
  default, or the scheduler at ``--scheduler ADDRESS`` (a real cluster; the workers need the
  package and the study directory on a shared file system);
- each worker process builds the MooringSystem of a (config, mode, dt, integrator) once and
  restarts it from static equilibrium for every case, so the compiled kernel and the line set
  are reused; the run loop is :func:`mooring_ros.io.results.run`, the CSV that of ``simulate``;
- per case, in ``DIR/cases/``: ``<name>.csv`` (the ``simulate`` columns), ``<name>.loads.json``
  (the JSON of ``mooring_ros loads``) and ``<name>.case.json`` (status, error, spec, timing),
  each written to a temporary file and renamed into place, ``case.json`` last: a case is finished
  when its ``case.json`` says ``ok`` for the same spec. A rerun skips finished cases and runs the
  others again (failed, interrupted or changed ones). A failing case is recorded with its error;
  the others go on;
- at the end ``DIR/summary.parquet`` and ``DIR/summary.csv`` (one row per case) and
  ``DIR/summary.json`` (per config and mode: the lifetime-weighted DEL per line end and the
  extreme of extremes, each with the case that drives it).
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import time
from dataclasses import asdict
from pathlib import Path

import numpy as np

from ..core.model import TEARING_STRAIN
from ..core.schema import MooringInputError
from ..session.pose_rules import run_guard
from . import study_strength
from .cases import Case, LoadOptions, Study, StudyError, load_study
from .lifecycle import (BatchStopped, IgnoreSigint, Terminated, quiet_close, raise_stop,
                        remove_temporaries, set_dask_logging, sigint_ignored, stop_signals)

_SYSTEMS: dict = {}        # per worker process: system_key -> MooringSystem
_MAX_SYSTEMS = 16


def _system(case: Case):
    from ..core.system import MooringSystem
    key = case.system_key()
    system = _SYSTEMS.get(key)
    if system is None:
        cfg = case_config(case)
        if len(_SYSTEMS) >= _MAX_SYSTEMS:
            _SYSTEMS.pop(next(iter(_SYSTEMS)))
        system = MooringSystem(cfg)
        _SYSTEMS[key] = system
    system.reset()             # the next step starts from static equilibrium
    return system


def case_config(case: Case):
    """The case's config: its waves (coupled_case), mode, integrator and dt; one thread per
    case (a study runs its cases side by side, one per core)."""
    from .coupled_case import config_with_waves
    cfg = config_with_waves(case.config, case.waves)
    return cfg.overridden(mode=case.mode, integrator=case.integrator, dt=case.dt, threads=1)


def write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text)
    os.replace(tmp, path)


def case_paths(outdir: Path, name: str) -> dict[str, Path]:
    d = outdir / "cases"
    return {"csv": d / f"{name}.csv", "loads": d / f"{name}.loads.json",
            "case": d / f"{name}.case.json"}


def run_case(case: Case, outdir: str, loads: LoadOptions, skip: float) -> dict:
    """Run one case on this process and write its files; never raises for the case's own
    errors (they are recorded)."""
    from ..io.results import CsvSink, MemorySink, csv_header, run
    from ..loads.analysis import analyse, json_safe
    from ..loads.record import from_table
    from .sources import motion_source
    out = Path(outdir)
    paths = case_paths(out, case.name)
    t0, c0 = time.perf_counter(), time.process_time()
    status = {"name": case.name, "spec": case.spec(), "worker_pid": os.getpid(),
              "inputs": inputs_key(case, loads, skip)}   # before the run: what it is made of
    tmp_csv = paths["csv"].with_name(f".{paths['csv'].name}.tmp-{os.getpid()}")
    try:
        if case.platform:            # the platform floats (coupled_case.py)
            from .coupled_case import run_coupled
            coupled, rows, q = run_coupled(case, case_config(case), tmp_csv)
            system, times = coupled.mooring, rows[:, 0]
            status["platform"] = platform_stats(rows[:, 0], q, skip)
        else:
            system = _system(case)
            motion = motion_source(list(case.harmonics), case.motion, case.bag,
                                   system.cfg.initial_pose, case.ramp, where=f"{case.name}: ")
            times = motion.times(case.duration, case.output_dt)
            mem = MemorySink()
            run(system, motion, times,
                [CsvSink(tmp_csv, system.names, bodies=system.body_names,
                         time_step=case.output_dt), mem],
                guard=run_guard(system, TEARING_STRAIN, verb=case.name))   # simulate's rule
            rows = mem.array()
        rec = from_table(csv_header(system.names), rows, case.name)
        settings = study_strength.load_settings(loads, system.cfg, system.names)
        result = analyse([rec], settings, skip=skip)
        os.replace(tmp_csv, paths["csv"])
        write_atomic(paths["loads"], json.dumps(json_safe(result), indent=1) + "\n")
        status.update(status="ok", error=None, rows=len(times), steps=system.steps,
                      config_name=system.cfg.name, mode=system.mode,
                      duration=float(times[-1] - times[0]))
    except Exception as exc:          # recorded, never stops the study
        tmp_csv.unlink(missing_ok=True)
        status.update(status="failed", error=f"{type(exc).__name__}: {exc}")
    status["wall_time"] = time.perf_counter() - t0
    status["cpu_time"] = time.process_time() - c0
    write_atomic(paths["case"], json.dumps(json_safe(status), indent=1) + "\n")
    return status


def platform_stats(t, q, skip: float) -> dict:
    from ..loads.motion_stats import motion_stats
    return motion_stats(np.asarray(t), np.asarray(q), skip=skip)


def inputs_key(case: Case, loads: LoadOptions, skip: float) -> str:
    """The SHA-256 of everything a case's results are made from: the content of its config,
    motion and bag files (not their paths), its options and the study's load settings; a
    file that cannot be read keys as missing (the run then reports it)."""
    from ..core.config import config_path
    h = hashlib.sha256()
    h.update(json.dumps([case.spec(), asdict(loads), skip], sort_keys=True,
                        default=str).encode())
    files = [("config", case.config), ("motion", case.motion), ("bag", case.bag),
             ("platform", case.platform), ("external_force", case.external_force)]
    for what, name in files:
        if name is None:
            continue
        try:
            path = config_path(name) if what == "config" else Path(name)
            if what == "bag":
                from ..bag import mcap_file
                path = mcap_file(path)
            data = path.read_bytes()
        except (OSError, MooringInputError):
            data = b"\0missing"
        h.update(f"\0{what}\0{len(data)}\0".encode())
        h.update(data)
    return h.hexdigest()


def finished(outdir: Path, case: Case, loads: LoadOptions | None = None,
             skip: float = 0.0) -> bool:
    """Whether ``case`` has its files from an ``ok`` run of the same inputs
    (:func:`inputs_key`: the content of its files, its options, the load settings)."""
    p = case_paths(outdir, case.name)
    try:
        st = json.loads(p["case"].read_text())
    except (OSError, ValueError):
        return False
    return (st.get("status") == "ok" and st.get("spec") == case.spec()
            and st.get("inputs") == inputs_key(case, loads or LoadOptions(), skip)
            and p["loads"].exists() and p["csv"].exists())


def make_client(workers: int | None, scheduler: str | None, memory_limit="auto"):
    """A Dask client: to ``scheduler``, or to a new loopback LocalCluster of ``workers``
    single-threaded processes (default: one per core)."""
    import logging

    from distributed import Client, LocalCluster
    if scheduler:
        return Client(scheduler), None
    n = workers or os.cpu_count() or 1
    with sigint_ignored():        # the workers leave Ctrl-C to the client (lifecycle.py)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None,
                               memory_limit=memory_limit, silence_logs=logging.ERROR,
                               # its HTTP routes (health, metrics) on a free loopback port,
                               # not on 8787, which another study may hold
                               scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
        client = Client(cluster)
        client.register_plugin(IgnoreSigint())
    return client, cluster


def run_study(study: Study, outdir: str | Path, client, progress: bool = True) -> list[dict]:
    """Run the unfinished cases of ``study`` on ``client``; return every case's status."""
    from distributed import as_completed
    from tqdm import tqdm
    out = Path(outdir)
    (out / "cases").mkdir(parents=True, exist_ok=True)
    remove_temporaries(out)
    todo = [c for c in study.cases if not finished(out, c, study.loads, study.skip(c))]
    bar = tqdm(total=len(study.cases), initial=len(study.cases) - len(todo), unit="case",
               desc="batch", file=sys.stderr, disable=not progress, dynamic_ncols=True)
    failed, futures = 0, []
    try:
        with stop_signals() as got:
            futures = [client.submit(run_case, c, str(out), study.loads, study.skip(c),
                                     pure=False, key=f"case-{c.name}-{time.time_ns()}")
                       for c in todo]
            by_key = {f.key: c for f, c in zip(futures, todo)}
            pending = as_completed(futures)
            while not pending.is_empty():
                raise_stop(got)             # (a signal whose exception was caught in flight)
                if not pending.has_ready():
                    time.sleep(0.05)
                    continue
                fut = next(pending)
                case = by_key[fut.key]
                try:
                    st = fut.result()
                except Exception as exc:    # the worker died running it (KilledWorker...)
                    remove_temporaries(out, case.name)      # what it left (issue 26.16)
                    st = {"name": case.name, "spec": case.spec(), "status": "failed",
                          "error": f"{type(exc).__name__}: {exc}"}
                    write_atomic(case_paths(out, case.name)["case"],
                                 json.dumps(st, indent=1) + "\n")
                if st.get("status") != "ok":
                    failed += 1
                    bar.write(f"batch: case {case.name} failed: {st.get('error')}")
                bar.set_postfix(failed=failed)
                bar.update(1)
    except (KeyboardInterrupt, Terminated) as exc:
        bar.close()
        quiet_close()
        try:
            client.cancel(futures)
        except Exception:                   # noqa: BLE001 (the client may be gone too)
            pass
        done = sum(finished(out, c, study.loads, study.skip(c)) for c in study.cases)
        raise BatchStopped(exc, done, len(study.cases)) from None
    bar.close()
    remove_temporaries(out)         # those of workers killed on the way (retried elsewhere)
    return [_status(out, c) for c in study.cases]


def _status(out: Path, case: Case) -> dict:
    try:
        return json.loads(case_paths(out, case.name)["case"].read_text())
    except (OSError, ValueError):
        return {"name": case.name, "status": "missing", "error": "not run"}


# ---------------------------------------------------------------------- summary
def summary_rows(study: Study, outdir: Path) -> tuple[list[dict], list[str]]:
    """One row per case: name, status, error, config, mode, seed, weight, duration, wall_time,
    then per line end ``<line>.<end>.max``, ``.mean``, ``.std``, ``.del_<m>`` (and those of
    :func:`study_strength.row_values` the case has: utilisation, margin, damage)."""
    outdir = Path(outdir)
    rows, load_cols = [], []
    slopes = [f"{m:g}" for m in study.loads.m]
    for case in study.cases:
        st = _status(outdir, case)
        config, mode = st.get("config_name"), st.get("mode")
        if config is None:          # a failed case: name and mode from its config, if it loads
            config, mode = _config_and_mode(case)
        row = {"name": case.name, "status": st.get("status"), "error": st.get("error"),
               "config": config, "mode": mode, "seed": case.seed, "weight": case.weight,
               "duration": st.get("duration"), "wall_time": st.get("wall_time")}
        if st.get("status") == "ok":
            res = json.loads(case_paths(outdir, case.name)["loads"].read_text())
            for end, v in res.items():
                vals = {"max": v["max"], "mean": v["mean"], "std": v["std"]}
                vals.update({f"del_{m}": v["del"].get(m) for m in slopes})
                vals.update(study_strength.row_values(v))
                for k, x in vals.items():
                    col = f"{end}.{k}"
                    if col not in load_cols:
                        load_cols.append(col)
                    row[col] = x
        rows.append(row)
    return rows, load_cols


def _config_and_mode(case: Case) -> tuple[str, str | None]:
    from ..core import config as cfgmod
    try:
        cfg = cfgmod.load(case.config)
        return cfg.name, case.mode or cfg.solver.mode
    except cfgmod.ConfigError:
        return Path(case.config).stem, case.mode


BASE_COLUMNS = ("name", "status", "error", "config", "mode", "seed", "weight", "duration",
                "wall_time")


def write_summary(rows: list[dict], load_cols: list[str], outdir: Path) -> None:
    import csv
    outdir = Path(outdir)

    import pyarrow as pa
    import pyarrow.parquet as pq
    cols = list(BASE_COLUMNS) + load_cols
    types = {"name": pa.string(), "status": pa.string(), "error": pa.string(),
             "config": pa.string(), "mode": pa.string(), "seed": pa.int64()}
    table = pa.table({c: pa.array([r.get(c) for r in rows], type=types.get(c, pa.float64()))
                      for c in cols})
    tmp = outdir / ".summary.parquet.tmp"
    pq.write_table(table, tmp)
    os.replace(tmp, outdir / "summary.parquet")
    tmp = outdir / ".summary.csv.tmp"
    with tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow(["" if r.get(c) is None else
                        (f"{r[c]:.10g}" if isinstance(r[c], float) else r[c]) for c in cols])
    os.replace(tmp, outdir / "summary.csv")


def lifetime(rows: list[dict], load_cols: list[str], slopes, dff: float = 5.0) -> list[dict]:
    """Per (config, mode): lifetime-weighted DEL per line end and slope,
    ``(sum_k w_k DEL_k^m / sum_k w_k)^(1/m)`` over the finished cases (each DEL at 1 Hz over its
    own duration: the weights are the fractions of the lifetime spent in each case, eq. 6.1
    over the lifetime), and the extreme of extremes, each with the case that drives it (the
    largest ``w_k DEL_k^m``; the largest maximum)."""
    groups: dict[tuple, list[dict]] = {}
    for r in rows:
        groups.setdefault((r["config"], r["mode"]), []).append(r)
    out = []
    for (config, mode), rs in groups.items():
        ok = [r for r in rs if r["status"] == "ok"]
        g = {"config": config, "mode": mode, "cases": len(ok), "failed": len(rs) - len(ok),
             "lifetime_del": {}, "extreme": {}}
        ends = [c[:-4] for c in load_cols if c.endswith(".max") and any(c in r for r in ok)]
        for end in ends:
            have = [r for r in ok if r.get(f"{end}.max") is not None]
            top = max(have, key=lambda r: r[f"{end}.max"])
            g["extreme"][end] = {"value": top[f"{end}.max"], "case": top["name"]}
            w = np.array([r["weight"] for r in have], dtype=float)
            if not w.sum() > 0.0:
                continue
            g["lifetime_del"][end] = {}
            for m in slopes:
                d = np.array([r[f"{end}.del_{m}"] for r in have], dtype=float)
                contrib = w * d ** float(m)
                k = int(np.argmax(contrib))
                g["lifetime_del"][end][m] = {
                    "value": float((contrib.sum() / w.sum()) ** (1.0 / float(m))),
                    "case": have[k]["name"], "share": float(contrib[k] / contrib.sum())}
        study_strength.add_to_group(g, ok, ends, dff)    # utilisation, fatigue life
        out.append(g)
    return out


def print_lifetime(groups: list[dict], slopes, stream=sys.stdout) -> None:
    for g in groups:
        print(f"\n{g['config']} {g['mode']}: {g['cases']} cases"
              + (f", {g['failed']} failed" if g["failed"] else ""), file=stream)
        if not g["extreme"]:
            continue
        print(f"  {'line end':<20}{'extreme (N)':>14}  {'driving case':<24}"
              + "".join(f"{'lifetime DEL m=' + m:>20}  {'driving case':<24}" for m in slopes),
              file=stream)
        for end, ex in g["extreme"].items():
            ld = g["lifetime_del"].get(end, {})
            print(f"  {end:<20}{ex['value']:>14.6g}  {ex['case']:<24}"
                  + "".join(f"{ld[m]['value']:>20.6g}  {ld[m]['case']:<24}" if m in ld else
                            f"{'-':>20}  {'':<24}" for m in slopes), file=stream)


def main(args) -> int:
    study = load_study(args.cases)
    if args.workers is not None and args.workers < 1:
        raise StudyError(f"--workers: must be >= 1, got {args.workers}")
    if args.workers is not None and args.scheduler:
        raise StudyError("--workers and --scheduler: the scheduler's cluster has its workers")
    out = Path(args.output)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(f"--output: cannot create {str(out)!r}: {exc.strerror}") from None
    set_dask_logging(getattr(args, "log_level", "warning"))
    try:
        client, cluster = make_client(args.workers, args.scheduler)
        try:
            statuses = run_study(study, out, client, progress=not args.quiet)
        finally:
            quiet_close()     # the workers' close, slow under load, is not the study's news
            client.close()
            if cluster is not None:
                cluster.close()
    except (BatchStopped, KeyboardInterrupt, Terminated) as exc:   # one line, exit 130/143
        remove_temporaries(out)
        if not isinstance(exc, BatchStopped):      # before the cases went out, or closing
            exc = BatchStopped(exc, sum(finished(out, c, study.loads, study.skip(c))
                                        for c in study.cases), len(study.cases))
        print(f"mooring_ros: batch: {exc}", file=sys.stderr)
        return exc.code
    remove_temporaries(out)
    rows, load_cols = summary_rows(study, out)
    write_summary(rows, load_cols, out)
    slopes = [f"{m:g}" for m in study.loads.m]
    groups = lifetime(rows, load_cols, slopes, dff=study.loads.dff)
    write_atomic(out / "summary.json", json.dumps(
        {"cases": len(rows), "failed": sum(r["status"] != "ok" for r in rows),
         "groups": groups}, indent=1, default=_nan_none) + "\n")
    print_lifetime(groups, slopes)
    study_strength.print_strength(groups)
    nfail = sum(s.get("status") != "ok" for s in statuses)
    print(f"\nbatch: {len(statuses) - nfail} of {len(statuses)} cases done"
          + (f", {nfail} failed (see {out}/summary.csv)" if nfail else "")
          + f"; wrote {out}/summary.parquet, summary.csv, summary.json", file=sys.stderr)
    return 0 if nfail == 0 else 1


def _nan_none(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    raise TypeError(repr(o))
