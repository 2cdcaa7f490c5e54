"""Dynamic against quasi-static: the ECN chain at its fastest period (thesis 5.4.2-5.4.3)."""
import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest
import yaml

from support import CONFIG_DIR, cli_main


def compare(name, out):
    assert cli_main("compare", name, "--harmonic", "surge", "0.125", "1.58", "--duration",
                    8 * 1.58, "--skip", 3 * 1.58, "--output-dt", "0.002", "--output", out,
                    "--quiet") == 0
    return json.loads((out / "compare.json").read_text())


def test_ecn_dynamic_against_quasi_static(tmp_path):
    """At T = 1.58 s the thesis measures and computes a dynamic peak about 2x (Conf. 1) and 3x
    (Conf. 2) the quasi-static one over the same stroke, and for Conf. 2 a dynamic tension
    amplitude about ten times the quasi-static amplitude. Checked: the direction and order of
    magnitude (Conf. 2 > +100 % on the peak, its DEL several times the quasi-static one, Conf. 2
    more dynamic than Conf. 1)."""
    c1 = compare("ecn_conf1", tmp_path / "c1")
    c2 = compare("ecn_conf2", tmp_path / "c2")
    f1, f2 = c1["comparison"]["chain.fairlead"], c2["comparison"]["chain.fairlead"]
    assert f2["max"]["diff_pct"] > 100.0
    assert f1["max"]["diff_pct"] > 30.0
    assert f2["max"]["diff_pct"] > f1["max"]["diff_pct"]
    assert f2["del_3"]["diff_pct"] > 400.0
    # the % difference is the one of the two analyses
    d, q = c2["dynamic"]["chain.fairlead"]["max"], c2["quasi_static"]["chain.fairlead"]["max"]
    assert f2["max"]["diff_pct"] == pytest.approx(100 * (d - q) / q)
    assert (tmp_path / "c2" / "compare.png").stat().st_size > 1000
    assert (tmp_path / "c2" / "tensions.png").read_bytes()[:4] == b"\x89PNG"
    # loads A --against B gives the same comparison from the two CSVs
    assert cli_main("loads", tmp_path / "c2" / "dynamic.csv", "--against",
                    tmp_path / "c2" / "quasi_static.csv", "--skip", 3 * 1.58,
                    "--json", tmp_path / "a.json") == 0
    a = json.loads((tmp_path / "a.json").read_text())["comparison"]["chain.fairlead"]
    assert a["del_4"]["diff_pct"] == pytest.approx(f2["del_4"]["diff_pct"], rel=1e-6)


def _columns(path, *names):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    a = np.array([[float(v) for v in r] for r in rows[1:] if r])
    return [a[:, rows[0].index(n)] for n in names]


def _extrema(t, x):
    """Times and values of the local maxima (the release at t = 0 counts) and minima."""
    pk = np.nonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
    tr = np.nonzero((x[1:-1] < x[:-2]) & (x[1:-1] <= x[2:]))[0] + 1
    return (np.concatenate([[t[0]], t[pk]]), np.concatenate([[x[0]], x[pk]]), t[tr], x[tr])


@pytest.mark.slow
def test_coupled_surge_decay_dynamic_against_quasi_static(tmp_path):
    """compare --platform on the OC4 semisubmersible: a surge free decay from 10 m, 450 s (four
    cycles), on dynamic and on quasi-static moorings from the same static equilibrium.

    - The dynamic lines damp the platform more (thesis Ch. 6: the lines' drag). The damping
      ratio of the first cycle is computed here from the CSVs by the logarithmic decrement of
      the peak-to-trough heights, delta = ln(H_0 / H_1), zeta = delta / sqrt(4 pi^2 +
      delta^2) (independent of the mean position); measured 0.077 (dynamic) against 0.056.
    - The quasi-static run's surge period (peak to peak and trough to trough, here) equals
      2 pi sqrt((m + A11) / K11) with K11 of the statics tool's 6x6 stiffness
      (``mooring_ros statics``, 7.01e4 N/m at the equilibrium) and the mass and surge added mass
      summed from the platform file by hand; within 2 % (the surge-pitch coupling moves the
      mode by 0.1 %, the catenary's stiffening over the 10 m swing by under 1 %).
    - The JSON holds the line loads and the six DOFs of both runs, and the plots exist."""
    out = tmp_path / "cmp"
    p = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "compare", "oc4_semisubmersible",
                        "--platform", "oc4_semisubmersible", "--initial-offset", "surge", "10",
                        "--duration", "450", "--output", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    zeta, period = {}, {}
    for mode in ("dynamic", "quasi_static"):
        t, x = _columns(out / f"{mode}.csv", "time", "platform.x")
        tp, xp, tt, xt = _extrema(t, x)
        assert len(xp) >= 4 and len(xt) >= 4
        delta = math.log((xp[0] - xt[0]) / (xp[1] - xt[1]))
        zeta[mode] = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
        period[mode] = 0.5 * (np.mean(np.diff(tp)) + np.mean(np.diff(tt)))
    assert zeta["dynamic"] > 1.2 * zeta["quasi_static"] > 0.0

    st = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "statics",
                         "oc4_semisubmersible", "--pose", "0", "0", "0", "0", "0", "0",
                         "--output", str(tmp_path / "st")], capture_output=True, text=True)
    assert st.returncode == 0, st.stderr
    K = np.loadtxt(tmp_path / "st" / "stiffness.csv", delimiter=",")
    plat = yaml.safe_load((CONFIG_DIR / "platforms" / "oc4_semisubmersible.yaml").read_text())
    mass = sum(c["mass"] for c in plat["components"]) + plat["added_mass"]["surge"]
    assert period["quasi_static"] == pytest.approx(2 * math.pi * math.sqrt(mass / K[0, 0]),
                                                   rel=0.02)

    res = json.loads((out / "compare.json").read_text())
    motion = res["platform"]
    assert set(motion["comparison"]) == {"x", "y", "z", "roll", "pitch", "yaw"}
    sx = motion["comparison"]["x"]["std"]
    assert sx["dynamic"] < sx["quasi_static"]                # the damped decay
    assert sx["diff_pct"] == pytest.approx(100 * (sx["dynamic"] - sx["quasi_static"])
                                           / sx["quasi_static"])
    assert set(res["comparison"]) == {f"line{i}.{e}" for i in (1, 2, 3)
                                      for e in ("fairlead", "anchor")}
    for png in ("compare.png", "platform.png", "tensions.png"):
        assert (out / png).stat().st_size > 1000


def test_compare_coupled_errors_exit_2(tmp_path):
    """compare --platform refuses prescribed motion and a bad offset with a message."""
    base = [sys.executable, "-m", "mooring_ros.cli", "compare", "oc4_semisubmersible",
            "--duration", "1", "--output", str(tmp_path / "o"), "--quiet"]
    for extra, message in ((["--platform", "oc4_semisubmersible", "--harmonic", "surge", "1",
                             "100"], "--motion and --harmonic do not apply"),
                           (["--initial-offset", "surge", "1"], "need --platform"),
                           (["--platform", "oc4_semisubmersible", "--initial-offset", "sideways",
                             "1"], "--initial-offset DOF: must be one of")):
        p = subprocess.run(base + extra, capture_output=True, text=True)
        assert p.returncode == 2, (extra, p.stderr)
        assert message in p.stderr and "Traceback" not in p.stderr
