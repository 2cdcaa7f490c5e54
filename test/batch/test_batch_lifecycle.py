"""mooring_ros batch as a process: Dask's logs held at WARNING, Ctrl-C (one line, exit 130,
no temporary files, how to resume), the temporaries a killed worker left (issue 28 item 2,
issue 26 item 16)."""
import io
import json
import logging
import os
import signal
import subprocess
import sys
import time

import pytest

from mooring_ros.batch import lifecycle
from support import default_signals
from mooring_ros.cli import command

CLI = [sys.executable, "-m", "mooring_ros.cli"]


@pytest.fixture
def cli_logging():
    """The command line's log handler on the root logger, writing to a StringIO, with the
    ``distributed`` logger as the command line has it (distributed imported after the handler
    is set: no handler of its own, records propagate); all restored after the test."""
    root, dist = logging.getLogger(), logging.getLogger("distributed")
    saved = (root.handlers[:], root.level, dist.handlers[:], dist.propagate,
             {n: logging.getLogger(n).level for n in lifecycle.DASK_LOGGERS})
    root.handlers[:], dist.handlers[:], dist.propagate = [], [], True
    command._log_handler()
    stream = io.StringIO()
    root.handlers[0].setStream(stream)
    yield stream
    root.handlers[:], root.level, dist.handlers[:], dist.propagate = saved[:4]
    for n, level in saved[4].items():
        logging.getLogger(n).setLevel(level)


def test_dask_info_is_not_printed_and_records_keep_their_level(cli_logging):
    # distributed sets its loggers to INFO when it is imported: a nanny's start used to reach
    # the command line's handler labelled "mooring_ros: warning:"
    logging.getLogger("distributed").setLevel(logging.INFO)
    lifecycle.set_dask_logging("warning")
    logging.getLogger("distributed.nanny").info("Start Nanny at: 'tcp://127.0.0.1:1'")
    logging.getLogger("distributed.scheduler").warning("Lost all workers")
    logging.getLogger("some.library").info("chatter")
    err = cli_logging.getvalue()
    assert "Nanny" not in err and "chatter" not in err
    assert err == "mooring_ros: warning: Lost all workers\n"
    lifecycle.set_dask_logging("info")          # asked for: --log-level info
    logging.getLogger("distributed.nanny").info("Start Nanny")
    assert cli_logging.getvalue()[len(err):] == "mooring_ros: info: Start Nanny\n"


def test_temporaries_of_one_case_or_of_all(tmp_path):
    d = tmp_path / "cases"
    d.mkdir()
    names = [".c1.csv.tmp-11", ".c1.loads.json.tmp-11", ".c1.case.json.tmp-11",
             ".c1.x.csv.tmp-12", ".c2.csv.tmp-13"]
    for n in names + ["c1.csv", "c1.case.json"]:
        (d / n).write_text("x")
    gone = {f.name for f in lifecycle.remove_temporaries(tmp_path, "c1")}
    assert gone == set(names[:3])                 # not case "c1.x"'s
    assert {f.name for f in lifecycle.remove_temporaries(tmp_path)} == set(names[3:])
    assert sorted(f.name for f in d.iterdir()) == ["c1.case.json", "c1.csv"]


def test_stopped_message_and_codes():
    e = lifecycle.BatchStopped(KeyboardInterrupt(), 3, 8)
    assert (str(e), e.code) == ("interrupted; 3 of 8 cases done; run the same command to "
                                "resume", 130)
    assert lifecycle.BatchStopped(lifecycle.Terminated(), 0, 1).code == 143


def _wait_for(pred, timeout=180):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return True
        time.sleep(0.1)
    return False


@pytest.mark.slow
def test_ctrl_c_one_line_exit_130_no_temporaries_then_resume(tmp_path):
    """SIGINT to the whole process group (what a terminal's Ctrl-C does) while a case is being
    written: one line on stderr, no traceback (client or workers), exit 130, no
    ``.*.tmp-*`` left (a case the worker completes while the cluster closes is kept whole, not
    half); the same command then finishes the study."""
    cases = tmp_path / "c.yaml"
    # c2 runs for many seconds of wall time on any machine (400 s of ECN Conf. 1, about 30x
    # real time on one core): at 40 s it could finish between its temporary file appearing and
    # the signal (1.3 s), and the test then saw 3 of 3 cases done
    cases.write_text("defaults: {duration: 400, output_dt: 0.01}\ncases:\n"
                     "  - {name: c1, config: ecn_conf1, duration: 1, harmonics: ['surge 0.1 10']}\n"
                     "  - {name: c2, config: ecn_conf1, harmonics: ['surge 0.2 10']}\n"
                     "  - {name: c3, config: ecn_conf1, duration: 1, harmonics: ['surge 0.3 10']}\n")
    out = tmp_path / "study"
    cmd = CLI + ["batch", str(cases), "--output", str(out), "--workers", "1", "--quiet"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True, preexec_fn=default_signals)
    try:
        assert _wait_for(lambda: list(out.glob("cases/.c2.csv.tmp-*")))
        time.sleep(0.5)
        os.killpg(p.pid, signal.SIGINT)
        _, err = p.communicate(timeout=90)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    err = err.decode()
    assert p.returncode == 130, err
    assert err == ("mooring_ros: batch: interrupted; 1 of 3 cases done; run the same command "
                   "to resume\n")
    assert not list(out.glob("cases/.*tmp*"))
    c2 = out / "cases" / "c2.case.json"
    if c2.exists():          # the worker finished it while the cluster closed: a whole case
        assert json.loads(c2.read_text())["status"] == "ok"
        assert (out / "cases" / "c2.csv").exists()
    q = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert q.returncode == 0, q.stderr
    assert json.loads((out / "cases" / "c2.case.json").read_text())["status"] == "ok"
    assert "mooring_ros: warning" not in q.stderr and "Nanny" not in q.stderr


@pytest.mark.slow
def test_killed_worker_leaves_no_temporary(tmp_path):
    """A worker killed (SIGKILL) while writing a case: Dask runs the case again on the
    restarted worker; the killed one's ``.c1.csv.tmp-PID`` is gone when the batch ends."""
    cases = tmp_path / "c.yaml"
    cases.write_text("cases:\n  - {name: c1, config: ecn_conf1, duration: 20, output_dt: 0.01,"
                     " harmonics: ['surge 0.1 10']}\n")
    out = tmp_path / "study"
    p = subprocess.Popen(CLI + ["batch", str(cases), "--output", str(out), "--workers", "1",
                                "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         start_new_session=True, preexec_fn=default_signals)
    try:
        assert _wait_for(lambda: list(out.glob("cases/.c1.csv.tmp-*")))
        tmp = next(out.glob("cases/.c1.csv.tmp-*"))
        os.kill(int(tmp.name.rsplit("-", 1)[1]), signal.SIGKILL)
        _, err = p.communicate(timeout=300)
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    assert p.returncode in (0, 1), err.decode()
    assert not tmp.exists()
    assert not list(out.glob("cases/.*tmp*"))


@pytest.mark.parametrize("sig, raised", [(signal.SIGINT, KeyboardInterrupt),
                                         (signal.SIGTERM, "Terminated")])
def test_a_signal_whose_exception_a_library_caught_still_stops_the_study(sig, raised):
    """The study's loop checks the signals it got (lifecycle.stop_signals): a Ctrl-C whose
    KeyboardInterrupt Dask's client code caught in flight still stops the study."""
    from mooring_ros.batch.lifecycle import Terminated, raise_stop, stop_signals
    raised = Terminated if raised == "Terminated" else raised
    before = signal.getsignal(sig)
    with stop_signals() as got:
        try:
            os.kill(os.getpid(), sig)
            time.sleep(1.0)                  # (the handler runs here)
        except BaseException:                # a library that swallows it
            pass
        with pytest.raises(raised):
            raise_stop(got)
    assert signal.getsignal(sig) == before            # the handlers put back
