"""Helpers for tests on a real ROS graph: loopback-only environment, node processes, a probe."""
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def loopback_env() -> dict:
    """The environment every ROS process of a test session uses (DEVELOPERS.md: loopback only):
    the demo's loopback settings, a fresh domain unless one is set, this checkout importable."""
    from mooring_ros.ros.demo import loopback_env as demo_env
    env = demo_env()
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    return env


#: bound of every wait for a process to start, match, answer or stop: it ends a hung process,
#: never a slow one (a node's start-up and discovery took 3.6 s here, 32 s with the machine
#: starved by 4 busy loops and the test at nice 10)
HUNG = 300.0


def start(module: str, params: dict, env: dict, log: Path,
          namespace: str | None = None, preexec_fn=None) -> subprocess.Popen:
    args = [sys.executable, "-m", module, "--ros-args"]
    if namespace:
        args += ["-r", f"__ns:={namespace}"]
    for k, v in params.items():
        if isinstance(v, bool):
            v = "true" if v else "false"
        args += ["-p", f"{k}:={v}"]
    return subprocess.Popen(args, env=env, stdout=log.open("w"), stderr=subprocess.STDOUT,
                            preexec_fn=preexec_fn)


def spin_until(node, predicate, timeout: float) -> bool:
    import rclpy
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        rclpy.spin_once(node, timeout_sec=0.02)
    return predicate()


def report(diags, name: str, predicate=lambda values: True, level: bytes | None = None):
    """The latest status called ``name`` among the collected /diagnostics arrays ``diags`` whose
    values (a dict key -> string) satisfy ``predicate`` (and whose level is ``level``, if
    given): (status, values), or None."""
    for d in reversed(diags):
        for st in d.status:
            if st.name == name and (level is None or st.level == level):
                values = {kv.key: kv.value for kv in st.values}
                if predicate(values):
                    return st, values
    return None


def wait_report(node, diags, name: str, predicate=lambda values: True, level=None,
                timeout: float = HUNG):
    """Spin until a status ``name`` satisfying ``predicate`` (and ``level``) has come (see
    :func:`report`) and return it; fails the test if none comes within ``timeout`` s. The
    timeout only bounds a hung graph: the wait ends as soon as the report is there, whatever
    the machine's speed, so tests wait for the report that covers what they check (its
    ``sim_time`` at their last input, say) instead of for the next one or two."""
    assert spin_until(node, lambda: report(diags, name, predicate, level) is not None,
                      timeout), f"no /diagnostics status {name!r} satisfying the condition " \
        f"within {timeout} s; the last {name!r}: {report(diags, name)}"
    return report(diags, name, predicate, level)


def wait_outputs_matched(probe, topics, log: Path | None = None, timeout: float = HUNG):
    """Spin until mooring_node's report lists each of ``topics`` (its relative names, e.g.
    ``mooring/wrench``) in ``outputs_subscribed``: the node's own publishers have matched the
    probe's subscriptions. DDS matches the two ends apart, so the probe seeing the node's
    publisher (``get_publisher_count``) does not mean the node sees the probe: what the node
    publishes before then never reaches it (a volatile topic), and a test that waits for the
    answer to its first input waits for ever. Bounded by ``timeout``: a hung node."""
    from diagnostic_msgs.msg import DiagnosticArray
    diags = []
    sub = probe.create_subscription(DiagnosticArray, "/diagnostics", diags.append, 100)
    want = set(topics)
    try:
        ok = spin_until(probe, lambda: report(
            diags, "mooring_ros: solver",
            lambda v: want <= set(v.get("outputs_subscribed", "").split(", "))) is not None,
            timeout)
    finally:
        probe.destroy_subscription(sub)
    assert ok, (f"mooring_node did not match subscriptions to {sorted(want)} within {timeout} s; "
                f"its last report: {report(diags, 'mooring_ros: solver')}\n"
                + (log.read_text() if log is not None and log.exists() else ""))


def stop(proc: subprocess.Popen, timeout: float = 60.0) -> int:
    if proc.poll() is None:
        proc.terminate()
        try:
            return proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            return proc.wait()
    return proc.returncode


def live_replay(probe, env: dict, folder: Path, bag, node_params: dict, topic: str, n: int):
    """``mooring_ros replay BAG --publish`` into a mooring_node (``node_params``, on sim time)
    started here: (the replay's CompletedProcess, the node's exit code, the messages of type
    WrenchStamped it published on ``topic``, waited for until ``n`` (or HUNG s: a hung node))."""
    from geometry_msgs.msg import WrenchStamped
    got = []
    sub = probe.create_subscription(WrenchStamped, topic, got.append, 100)
    node = start("mooring_ros.ros.node", dict(node_params, use_sim_time=True), env,
                 folder / "n.log")
    try:
        assert spin_until(probe, lambda: sub.get_publisher_count() > 0, HUNG), \
            (folder / "n.log").read_text()
        wait_outputs_matched(probe, [topic.lstrip("/")], folder / "n.log")
        rep = subprocess.run([sys.executable, "-m", "mooring_ros.cli", "replay", str(bag),
                              "--publish"], env=env, capture_output=True, text=True,
                             timeout=HUNG)
        spin_until(probe, lambda: len(got) >= n, HUNG)
    finally:
        probe.destroy_subscription(sub)
        code = stop(node)
    return rep, code, got
