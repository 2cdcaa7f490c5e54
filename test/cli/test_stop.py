"""A run that stops keeps what it computed (issue 26 item 15): ``simulate`` sent SIGTERM or
SIGINT mid-run keeps every row it computed, flushed, says on stderr where and why it stopped
and exits 143 / 130; an error in the middle keeps the rows too (exit 2); a run refused before
its first step writes no file."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time

import pytest

from support import ROOT, cli_main, default_signals

RUN = ["simulate", "ecn_conf1", "--harmonic", "surge", "0.3", "10", "--output-dt", "0.01"]


def _start(out, duration="20000"):
    # (20,000 s of ECN Conf. 1, 2e6 rows: far longer than the 1.5 s before the signal on any
    # machine; 1,000 s ran out before it on the block path, and the run exited 0)
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.Popen([sys.executable, "-m", "mooring_ros.cli", *RUN, "--duration",
                             duration, "--quiet", "--output", str(out)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=default_signals)


def _lines(path):
    return path.read_text().splitlines() if path.exists() else []


@pytest.mark.parametrize("sig, code, why", [(signal.SIGTERM, 143, "terminated (SIGTERM)"),
                                            (signal.SIGINT, 130, "interrupted (SIGINT)")])
def test_a_run_stopped_by_a_signal_keeps_its_rows_flushed(tmp_path, sig, code, why):
    out = tmp_path / "o.csv"
    proc = _start(out)
    deadline = time.monotonic() + 120
    while len(_lines(out)) < 2 and time.monotonic() < deadline:   # the first row is out
        time.sleep(0.05)
    assert len(_lines(out)) == 2, proc.communicate(timeout=60)
    time.sleep(1.5)                     # rows computed beyond the first, not yet flushed
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == code, err
    assert "Traceback" not in err
    m = re.search(rf"mooring_ros: simulate: {re.escape(why)} after the row at t = (\S+) s; "
                  rf"kept {re.escape(str(out))} \((\d+) rows\)", err)
    assert m, err
    rows = _lines(out)[1:]
    assert len(rows) == int(m.group(2)) > 1
    assert float(rows[-1].split(",")[0]) == pytest.approx(float(m.group(1)), abs=5e-7)
    # the rows kept are those of the same run given the duration it reached (every row whole)
    ref = tmp_path / "ref.csv"
    argv = [*RUN, "--duration", rows[-1].split(",")[0], "--quiet", "--output", str(ref)]
    assert cli_main(*argv) == 0
    assert out.read_bytes() == ref.read_bytes()


def test_an_error_mid_run_keeps_the_rows_and_says_where(tmp_path, capsys):
    out = tmp_path / "tear.csv"
    argv = ["simulate", "ecn_conf1", "--harmonic", "surge", "2", "10", "--harmonic", "heave",
            "1", "8", "--duration", "3", "--quiet", "--output", str(out)]
    assert cli_main(*argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("mooring_ros: error: simulate: at t = 1.9 s the motion tears a line")
    assert err.rstrip().endswith(f"(stopped after the row at t = 1.89 s; kept {out} "
                                 "(190 rows))")
    rows = _lines(out)[1:]
    assert len(rows) == 190 and rows[-1].startswith("1.89,")   # the time at 0.01 s precision


def test_a_run_refused_before_its_first_step_writes_no_file(tmp_path, capsys):
    # oc4_semisubmersible requests no OUTPUTS channels: refused after the CSV was opened
    out, ch = tmp_path / "o.csv", tmp_path / "ch.csv"
    argv = ["simulate", "oc4_semisubmersible", "--duration", "1", "--harmonic", "surge", "1",
            "10", "--channels", str(ch), "--output", str(out)]
    assert cli_main(*argv) == 2
    assert "requests no OUTPUTS channels" in capsys.readouterr().err
    assert not out.exists() and not ch.exists()
    # a tearing motion at the first step (a surge offset of 100 m from the start)
    motion = tmp_path / "m.csv"
    motion.write_text("time,x,y,z,roll,pitch,yaw\n0,100,0,0,0,0,0\n1,100,0,0,0,0,0\n")
    assert cli_main("simulate", "ecn_conf1", "--motion", motion, "--output", out) == 2
    err = capsys.readouterr().err
    assert "at t = 0 s the motion tears a line" in err and "stopped" not in err
    assert not out.exists()
