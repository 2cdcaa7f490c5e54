"""mooring_ros batch: case tables, Dask LocalCluster runs, resume after a kill, equality with
simulate and replay, the summary and lifetime numbers."""
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mooring_ros.batch import dask_study
from mooring_ros.batch.cases import StudyError, load_study
from support import cli_main

CLI = [sys.executable, "-m", "mooring_ros.cli"]


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def client():
    """Two single-threaded worker processes, 1 GiB each, loopback; closed after the module."""
    c, cluster = dask_study.make_client(2, None, memory_limit="1GiB")
    yield c
    c.close()
    cluster.close()


# ---------------------------------------------------------------------- case tables
def test_matrix_expansion_and_defaults(tmp_path):
    write(tmp_path / "m.csv", "time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n1,0.1,0,0,0,0,0\n")
    s = load_study(write(tmp_path / "c.yaml", """
defaults: {duration: 30, ramp: 5}
loads: {m: [3, 4, 5], skip: 7}
cases:
  - {name: single, config: oc4_semisubmersible, motion: m.csv, weight: 0.2}
matrix:
  name: "{config}-{mode}-{harmonics}"
  config: [ecn_conf1, umaine_spar]
  mode: [dynamic, quasi-static]
  harmonics: [["surge 5 100", "heave 3 17.5"], "surge 8 100"]
  seed: 4
"""))
    assert len(s.cases) == 1 + 2 * 2 * 2
    c = s.cases[0]
    assert c.motion == str((tmp_path / "m.csv").resolve()) and c.duration == 30.0
    assert c.ramp == 5.0 and s.skip(c) == 7.0 and s.loads.m == (3.0, 4.0, 5.0)
    names = [c.name for c in s.cases[1:]]
    assert names[0] == "ecn_conf1-dynamic-surge_5_100+heave_3_17.5"
    assert names[-1] == "umaine_spar-quasi-static-surge_8_100"
    assert s.cases[1].harmonics == ("surge 5 100", "heave 3 17.5")
    assert s.cases[2].harmonics == ("surge 8 100",)
    assert all(c.seed == 4 for c in s.cases[1:])
    assert len(set(names)) == len(names)


@pytest.mark.parametrize("text, message", [
    ("cases:\n  - {name: a, config: ecn_conf1, duration: 10, speed: 3}\n",
     "c.yaml line 2: cases[0].speed: unknown key"),
    ("cases:\n  - {name: a, config: ecn_conf1, duration: 10}\n"
     "  - {name: b, config: ecn_conf1, duration: 10, mode: fast}\n",
     "c.yaml line 3: cases[1].mode: must be one of dynamic, quasi-static, got 'fast'"),
    ("cases:\n  - {name: a, config: ecn_conf1, duration: -1}\n",
     "cases[0].duration: must be > 0, got -1"),
    ("cases:\n  - {name: a, config: nowhere_platform, duration: 1}\n",
     "'nowhere_platform' is neither a config file nor the name of a shipped config"),
    ("cases:\n  - {name: a, config: ecn_conf1, duration: 1, motion: gone.csv}\n",
     "cases[0].motion: no such motion CSV"),
    ("cases:\n  - {name: a, config: ecn_conf1, duration: 1, harmonics: ['surge 1']}\n",
     "cases[0].harmonics: expected 'DOF AMPLITUDE PERIOD'"),
    ("cases:\n  - {name: a, config: ecn_conf1, duration: 1}\n"
     "  - {name: a, config: ecn_conf2, duration: 1}\n",
     "cases[1].name: 'a' is also the name of cases[0]"),
    ("matrix:\n  config: [ecn_conf1]\n  duration: [1, 2]\n  name: 'x'\n",
     "matrix[1].name: 'x' is also the name of matrix[0]"),
    ("cases:\n  - {name: 'a/b', config: ecn_conf1, duration: 1}\n",
     "cases[0].name: must be a file-name-safe word"),
    ("loads: {m: [3, 0]}\ncases:\n  - {name: a, config: ecn_conf1, duration: 1}\n",
     "loads.m: must be > 0"),
    ("cases: []\n", "no case"),
])
def test_case_table_errors_name_the_line_and_field(tmp_path, text, message):
    with pytest.raises(StudyError, match=None) as e:
        load_study(write(tmp_path / "c.yaml", text))
    assert message in str(e.value)


def test_batch_cli_errors_exit_2(tmp_path):
    p = subprocess.run(CLI + ["batch", str(tmp_path / "none.yaml"), "--output",
                              str(tmp_path / "o")], capture_output=True, text=True)
    assert p.returncode == 2 and "CASES: cannot read" in p.stderr
    write(tmp_path / "c.yaml", "cases:\n  - {name: a, config: ecn_conf1, duration: 1}\n")
    p = subprocess.run(CLI + ["batch", str(tmp_path / "c.yaml"), "--output", str(tmp_path / "o"),
                              "--workers", "0"], capture_output=True, text=True)
    assert p.returncode == 2 and "--workers: must be >= 1, got 0" in p.stderr


# ---------------------------------------------------------------------- running
def simulate_csv(tmp_path, name, *args):
    out = tmp_path / f"ref_{name}.csv"
    assert cli_main("simulate", *args, "--output", out, "--quiet") == 0
    return out


def test_study_on_local_cluster_equals_simulate_and_replay(tmp_path, client, root):
    """Every case's CSV is byte for byte the CSV of ``simulate`` with the same arguments
    (several cases of one config share a worker's system, restarted per case); the bag case
    equals ``replay --csv`` of the same bag; a failing case is recorded and the rest run."""
    motion = tmp_path / "motion.csv"
    t = np.arange(0, 3.001, 0.01)
    rows = ["time,x,y,z,roll,pitch,yaw"] + [f"{v:.4f},{0.1 * np.sin(4 * v):.8f},0,0,0,0,0"
                                            for v in t]
    motion.write_text("\n".join(rows) + "\n")
    bag = root / "bags" / "ecn_conf1_T1.58_motion"
    study = load_study(write(tmp_path / "c.yaml", f"""
loads: {{skip: 0.5}}
cases:
  - {{name: h1, config: ecn_conf2, duration: 3, harmonics: ["surge 0.125 1.58"], ramp: 0.5}}
  - {{name: h2, config: ecn_conf2, duration: 2, harmonics: ["surge 0.1 3.16"]}}
  - {{name: h3, config: ecn_conf2, duration: 3, harmonics: ["surge 0.125 1.58"], ramp: 0.5,
      weight: 3}}
  - {{name: qs, config: ecn_conf2, duration: 3, harmonics: ["surge 0.125 1.58"], ramp: 0.5,
      mode: quasi-static, output_dt: 0.02}}
  - {{name: csv, config: ecn_conf1, duration: 3, motion: {motion}}}
  - {{name: broken, config: ecn_conf1, duration: 3, dt: 1.0}}
  - {{name: bag, config: ecn_conf1, duration: 2, bag: {bag}}}
"""))
    out = tmp_path / "study"
    statuses = dask_study.run_study(study, out, client, progress=False)
    by = {s["name"]: s for s in statuses}
    assert by["broken"]["status"] == "failed" and "StabilityError" in by["broken"]["error"]
    assert all(by[n]["status"] == "ok" for n in by if n != "broken")
    refs = {
        "h1": simulate_csv(tmp_path, "h1", "ecn_conf2", "--duration", "3", "--harmonic", "surge",
                           "0.125", "1.58", "--ramp", "0.5"),
        "h2": simulate_csv(tmp_path, "h2", "ecn_conf2", "--duration", "2", "--harmonic", "surge",
                           "0.1", "3.16"),
        "qs": simulate_csv(tmp_path, "qs", "ecn_conf2", "--duration", "3", "--harmonic", "surge",
                           "0.125", "1.58", "--ramp", "0.5", "--mode", "quasi-static",
                           "--output-dt", "0.02"),
        "csv": simulate_csv(tmp_path, "csv", "ecn_conf1", "--duration", "3", "--motion",
                            str(motion)),
    }
    for name, ref in refs.items():
        assert (out / "cases" / f"{name}.csv").read_bytes() == ref.read_bytes(), name
    assert (out / "cases" / "h3.csv").read_bytes() == refs["h1"].read_bytes()
    # the bag case against replay of the same bag (the node's data path), first 2 s
    rep = tmp_path / "replay.csv"
    assert cli_main("replay", bag, "--csv", rep, "--quiet") == 0
    a = np.loadtxt(out / "cases" / "bag.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(rep, delimiter=",", skiprows=1)[:len(a)]
    assert np.allclose(a, b, rtol=1e-9, atol=1e-9)
    # the loads JSON is the one of `mooring_ros loads` on that CSV
    assert cli_main("loads", out / "cases" / "h1.csv", "--skip", "0.5", "--json",
                    tmp_path / "h1.json", "--config", "ecn_conf2") == 0
    mine = json.loads((out / "cases" / "h1.loads.json").read_text())
    theirs = json.loads((tmp_path / "h1.json").read_text())
    for end, v in theirs.items():     # the CLI reads the CSV (10 digits): equal to 1e-8
        for k in ("max", "min", "mean", "std", "tz", "mpm", "damage"):
            assert mine[end][k] == pytest.approx(v[k], rel=1e-8), (end, k)
        assert mine[end]["del"] == pytest.approx(v["del"], rel=1e-8)

    rows, cols = dask_study.summary_rows(study, out)
    dask_study.write_summary(rows, cols, out)
    import pyarrow.parquet as pq
    table = pq.read_table(out / "summary.parquet").to_pylist()
    assert [r["name"] for r in table] == [c.name for c in study.cases]
    r = table[0]
    assert r["status"] == "ok" and r["config"] == "ecn_conf2" and r["mode"] == "dynamic"
    for k in ("max", "mean", "std", "del_3", "del_4"):
        assert f"chain.fairlead.{k}" in r and f"chain.anchor.{k}" in r
    res = json.loads((out / "cases" / "h1.loads.json").read_text())
    assert r["chain.fairlead.del_4"] == pytest.approx(res["chain.fairlead"]["del"]["4"])
    assert table[5]["status"] == "failed" and table[5]["chain.fairlead.max"] is None
    csv_rows = (out / "summary.csv").read_text().splitlines()
    assert csv_rows[0].startswith("name,status,error,config,mode,seed,weight,duration")
    assert len(csv_rows) == 1 + len(study.cases)

    groups = {(g["config"], g["mode"]): g for g in dask_study.lifetime(rows, cols, ["3", "4"])}
    g = groups[("ecn_conf2", "dynamic")]
    assert g["cases"] == 3
    # eq. 6.1 over the lifetime: weights 1, 1, 3 on the per-case 1 Hz DELs
    d = {n: json.loads((out / "cases" / f"{n}.loads.json").read_text())["chain.fairlead"]
         for n in ("h1", "h2", "h3")}
    for m in ("3", "4"):
        ref = ((d["h1"]["del"][m] ** float(m) + d["h2"]["del"][m] ** float(m)
                + 3 * d["h3"]["del"][m] ** float(m)) / 5.0) ** (1 / float(m))
        assert g["lifetime_del"]["chain.fairlead"][m]["value"] == pytest.approx(ref, rel=1e-12)
        assert g["lifetime_del"]["chain.fairlead"][m]["case"] == "h3"
    top = max(("h1", "h2", "h3"), key=lambda n: d[n]["max"])
    assert g["extreme"]["chain.fairlead"] == {"value": d[top]["max"], "case": top}


def _study_text(n, duration=4):
    return "cases:\n" + "".join(
        f"  - {{name: c{i}, config: ecn_conf1, duration: {duration}, "
        f"harmonics: ['surge 0.125 {1.58 + 0.1 * i:.2f}'], output_dt: 0.01}}\n"
        for i in range(n))


@pytest.mark.slow
def test_killed_batch_resumes_without_redoing_finished_cases(tmp_path):
    """The whole batch process group (client, scheduler, workers) is killed with SIGKILL once
    some cases are written; the rerun runs only the others and leaves the finished files as
    they were."""
    cases = write(tmp_path / "c.yaml", _study_text(8, duration=6))
    out = tmp_path / "study"
    p = subprocess.Popen(CLI + ["batch", str(cases), "--output", str(out), "--workers", "1",
                                "--quiet"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         start_new_session=True)
    deadline = time.monotonic() + 240
    done = []
    try:
        while time.monotonic() < deadline and p.poll() is None:
            done = [f for f in (out / "cases").glob("*.case.json")
                    if json.loads(f.read_text())["status"] == "ok"] if (out / "cases").exists() \
                else []
            if len(done) >= 2:
                break
            time.sleep(0.1)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
        p.wait(timeout=60)
    assert 2 <= len(done) < 8, p.stderr.read().decode()[-2000:]
    before = {f.name: (f.stat().st_mtime_ns, f.read_bytes()) for f in (out / "cases").iterdir()
              if not f.name.startswith(".")}
    finished = {f.name.split(".")[0] for f in done}
    q = subprocess.run(CLI + ["batch", str(cases), "--output", str(out), "--workers", "1",
                              "--quiet"], capture_output=True, text=True, timeout=600)
    assert q.returncode == 0, q.stderr
    statuses = {n: json.loads((out / "cases" / f"{n}.case.json").read_text())
                for n in (f"c{i}" for i in range(8))}
    assert all(s["status"] == "ok" for s in statuses.values())
    for name in finished:
        for suffix in (".csv", ".loads.json", ".case.json"):
            f = name + suffix
            assert (out / "cases" / f).stat().st_mtime_ns == before[f][0], f
            assert (out / "cases" / f).read_bytes() == before[f][1], f
    rerun = {n for n, s in statuses.items()
             if s["worker_pid"] != json.loads(before.get(f"{n}.case.json", (0, b"{}"))[1]
                                              or b"{}").get("worker_pid")}
    assert rerun == {f"c{i}" for i in range(8)} - finished
    assert not list((out / "cases").glob(".*tmp*"))
    assert len((out / "summary.csv").read_text().splitlines()) == 9


@pytest.mark.slow
def test_two_hundred_short_cases(tmp_path, client):
    # 0.2 s a case (was 1 s): what is checked is the study's bookkeeping over 200 cases on two
    # workers, and a positive fairlead peak, which the static first row already has; a case
    # costs 0.33 CPU s then (1.1 s at 1 s, most of the test's 260 s on a loaded machine)
    study = load_study(write(tmp_path / "c.yaml", _study_text(200, duration=0.2)))
    statuses = dask_study.run_study(study, tmp_path / "study", client, progress=False)
    assert len(statuses) == 200 and all(s["status"] == "ok" for s in statuses)
    pids = {s["worker_pid"] for s in statuses}
    assert len(pids) == 2
    rows, cols = dask_study.summary_rows(study, tmp_path / "study")
    assert all(r["chain.fairlead.max"] > 0 for r in rows)


def test_shipped_example_study_parses(root):
    study = load_study(root / "examples" / "ch6_study" / "study.yaml")
    assert len(study.cases) == 18
    assert {Path(c.config).stem for c in study.cases} == {"oc4_semisubmersible", "umaine_spar",
                                                          "umaine_tlp"}
    assert {c.mode for c in study.cases} == {"dynamic", "quasi-static"}
    assert sum(c.weight for c in study.cases if c.mode == "dynamic") == pytest.approx(3.0)


def test_compare_study_pairs_dynamic_with_quasi_static():
    from mooring_ros.loads.compare import compare_study
    g = [{"config": "p", "mode": "dynamic", "extreme": {"l.fairlead": {"value": 150.0}},
          "lifetime_del": {"l.fairlead": {"4": {"value": 30.0}}}},
         {"config": "p", "mode": "quasi-static", "extreme": {"l.fairlead": {"value": 100.0}},
          "lifetime_del": {"l.fairlead": {"4": {"value": 40.0}}}},
         {"config": "q", "mode": "dynamic", "extreme": {}, "lifetime_del": {}}]
    c = compare_study(g)
    assert list(c) == ["p l.fairlead"]
    assert c["p l.fairlead"]["max"]["diff_pct"] == pytest.approx(50.0)
    assert c["p l.fairlead"]["del_4"]["diff_pct"] == pytest.approx(-25.0)


def test_resume_is_keyed_by_the_content_of_the_inputs(tmp_path):
    """Issue 26 item 11: a case is finished only for the very config, motion file and options
    it was made from; an edit of the config (same path) runs it again."""
    from mooring_ros.batch.cases import Case, LoadOptions
    from mooring_ros.batch.dask_study import finished, run_case
    from support import CONFIG_DIR
    cfg = tmp_path / "c.yaml"
    text = (CONFIG_DIR / "ecn_conf1.yaml").read_text()
    cfg.write_text(text)
    motion = tmp_path / "m.csv"
    motion.write_text("time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0\n0.1,0.001,0,0,0,0,0\n"
                      "0.2,0.002,0,0,0,0,0\n")
    out = tmp_path / "out"
    (out / "cases").mkdir(parents=True)
    loads = LoadOptions()
    for case in (Case(name="h", config=str(cfg), duration=0.2, harmonics=("surge 0.01 2",)),
                 Case(name="m", config=str(cfg), duration=0.2, motion=str(motion))):
        assert run_case(case, str(out), loads, 0.0)["status"] == "ok"
        assert finished(out, case, loads, 0.0)
        cfg.write_text(text.replace("length: 21.0", "length: 21.5"))
        assert not finished(out, case, loads, 0.0)
        cfg.write_text(text)
        assert finished(out, case, loads, 0.0)
        assert not finished(out, case, LoadOptions(m=(3.0,)), 0.0)
        assert not finished(out, case, loads, 1.0)
    saved = motion.read_text()
    motion.write_text(saved.replace("0.002", "0.003"))
    assert not finished(out, case, loads, 0.0)


def test_a_case_that_tears_a_line_fails_as_in_simulate(tmp_path):
    """Issue 26 item 10: a batch case stretching a chain far beyond the tearing check was ok
    and became the study's extreme; it fails, named, with simulate's message."""
    from mooring_ros.batch.cases import Case, LoadOptions
    from mooring_ros.batch.dask_study import run_case
    from support import CONFIG_DIR
    out = tmp_path / "out"
    (out / "cases").mkdir(parents=True)
    st = run_case(Case(name="torn", config=str(CONFIG_DIR / "ecn_conf1.yaml"), duration=1.0,
                       harmonics=("surge 3 2",)), str(out), LoadOptions(), 0.0)
    assert st["status"] == "failed"
    assert "the motion tears a line: line 'chain'" in st["error"]
    assert not (out / "cases" / "torn.csv").exists()
