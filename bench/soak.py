"""Soak test of mooring_node: Odometry at 100 Hz for 10 minutes, every input answered, memory
flat (issue 14, "How it is checked").

    .venv/bin/python bench/soak.py [--minutes 10] [--rate 100] [--config oc4_semisubmersible]
                                   [--out bench/results]

Starts mooring_node in its own process (tick: input) on the loopback-only ROS settings of the
demo (``mooring_ros.ros.demo.loopback_env``), publishes sea-like platform motion from this
process at ``--rate`` Hz of wall time, matches every answering wrench to its input by the exact
stamp (outputs carry the input's stamp unchanged), samples the node's resident memory
(/proc/PID/status) and its /diagnostics every 10 s (at least 20 times), and writes ``soak.md``
to --out. Bounded: the run stops after --minutes plus at most two minutes for start-up and
draining, whatever happens. Not part of the test suite (it takes the whole duration).

Verdict: every input answered (no unanswered, no dropped, no rejected), and memory flat: the
resident set grows by less than 1 MB per minute (least-squares slope) after the first minute
(after the first fifth of a run shorter than five minutes).
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from mooring_ros.ros.demo import loopback_env  # noqa: E402


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0, help="soak duration, min")
    ap.add_argument("--rate", type=float, default=100.0, help="input rate, Hz")
    ap.add_argument("--config", default="oc4_semisubmersible")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    args = ap.parse_args(argv)
    if not (0 < args.minutes <= 120 and 0 < args.rate <= 1000):
        print("soak: --minutes must be in (0, 120] and --rate in (0, 1000]", file=sys.stderr)
        return 2
    env = loopback_env()
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    for k in ("ROS_AUTOMATIC_DISCOVERY_RANGE", "RMW_IMPLEMENTATION", "ROS_DOMAIN_ID",
              "FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE"):
        os.environ[k] = env[k]
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from geometry_msgs.msg import WrenchStamped
    from nav_msgs.msg import Odometry

    from mooring_ros.io.motion import Harmonic, HarmonicMotion
    from mooring_ros.ros.conversions import sec_to_stamp
    from mooring_ros.ros.motion_publisher import odometry

    log = Path(tempfile.gettempdir()) / f"mooring_soak_node_{os.getpid()}.log"
    Path(args.out).mkdir(parents=True, exist_ok=True)
    node_proc = subprocess.Popen(
        [sys.executable, "-m", "mooring_ros.ros.node", "--ros-args", "-p",
         f"config:={args.config}"], env=env, stdout=log.open("w"), stderr=subprocess.STDOUT)
    rclpy.init()
    n = rclpy.create_node("mooring_soak_probe")
    sent, latency, diag = {}, [], {}
    answered = 0

    def on_wrench(m):
        nonlocal answered
        k = (m.header.stamp.sec, m.header.stamp.nanosec)
        if k in sent:
            latency.append(time.perf_counter() - sent.pop(k))
            answered += 1

    def on_diag(m):
        for s in m.status:
            if s.name == "mooring_ros: solver":
                diag.update({kv.key: kv.value for kv in s.values}, level=s.level[0])

    n.create_subscription(WrenchStamped, "mooring/wrench", on_wrench, 1000)
    n.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)
    pub = n.create_publisher(Odometry, "platform/odom", 1000)
    samples = []
    load0 = os.getloadavg()[0]
    started = time.monotonic()
    hard_stop = started + args.minutes * 60.0 + 120.0
    total = int(round(args.minutes * 60.0 * args.rate))
    code = 0
    try:
        while pub.get_subscription_count() == 0 and time.monotonic() < started + 60.0:
            rclpy.spin_once(n, timeout_sec=0.1)
        if pub.get_subscription_count() == 0:
            print("soak: mooring_node did not come up\n" + log.read_text(), file=sys.stderr)
            return 2
        time.sleep(1.0)
        motion = HarmonicMotion([Harmonic("surge", 5, 100), Harmonic("surge", 0.5, 8),
                                 Harmonic("heave", 3, 17.5)], ramp=20.0)
        period = 1.0 / args.rate
        t0 = time.perf_counter()
        next_sample = 0.0
        every = min(10.0, args.minutes * 60.0 / 20.0)       # at least 20 memory samples
        for k in range(total):
            target = t0 + k * period
            while True:
                left = target - time.perf_counter()
                if left <= 0:
                    break
                rclpy.spin_once(n, timeout_sec=left)
            if time.monotonic() > hard_stop or node_proc.poll() is not None:
                code = 2
                break
            st = sec_to_stamp(1.0 + k * period)
            m = odometry(motion, k * period, st, "world", "platform")
            sent[(st.sec, st.nanosec)] = time.perf_counter()
            pub.publish(m)
            elapsed = time.perf_counter() - t0
            if elapsed >= next_sample:
                samples.append((elapsed, rss_mb(node_proc.pid), k + 1, answered,
                                dict(diag)))
                next_sample += every
        end = time.monotonic() + 5.0
        while sent and time.monotonic() < min(end, hard_stop):
            rclpy.spin_once(n, timeout_sec=0.05)
        end = time.monotonic() + 2.0                  # one more diagnostics report
        while time.monotonic() < end:
            rclpy.spin_once(n, timeout_sec=0.05)
        samples.append((time.perf_counter() - t0, rss_mb(node_proc.pid), k + 1, answered,
                        dict(diag)))
        wall = time.perf_counter() - t0
    finally:
        if node_proc.poll() is None:
            node_proc.send_signal(signal.SIGINT)
            try:
                node_proc.wait(20)
            except subprocess.TimeoutExpired:
                node_proc.kill()
        n.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    n_sent = samples[-1][2]
    lat = np.array(latency) * 1e3
    t = np.array([s[0] for s in samples]) / 60.0
    rss = np.array([s[1] for s in samples])
    warm = min(1.0, 0.2 * args.minutes)      # memory after the start-up, min
    late = t >= warm
    slope = float(np.polyfit(t[late], rss[late], 1)[0]) if late.sum() >= 3 else float("nan")
    d = samples[-1][4]
    rejected = sum(int(v) for k, v in d.items() if k.startswith("rejected."))
    dropped = int(d.get("dropped_inputs", 0))
    unanswered = n_sent - answered
    ok = unanswered == 0 and dropped == 0 and rejected == 0 and slope < 1.0 and code == 0
    lines = [
        "# mooring_node soak", "",
        f"`bench/soak.py --minutes {args.minutes:g} --rate {args.rate:g} --config "
        f"{args.config}` on {os.cpu_count()} cores shared with other jobs (load average "
        f"{load0:.1f} at the start, {os.getloadavg()[0]:.1f} at the end), "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}.",
        "",
        f"- duration: {wall / 60.0:.2f} min of wall time, {n_sent} inputs at {args.rate:g} Hz "
        f"(Odometry, sea-like motion: surge 5 m at 100 s + 0.5 m at 8 s, heave 3 m at 17.5 s)",
        f"- answered: {answered} of {n_sent} (matched by exact stamp), unanswered "
        f"{unanswered}; node diagnostics: ticks {d.get('ticks', '?')}, dropped_inputs "
        f"{dropped}, rejected {rejected}; its level after the inputs stopped "
        f"{['OK', 'WARN', 'ERROR', 'STALE'][d['level']] if 'level' in d else '?'}",
        f"- latency input -> wrench: median {np.median(lat):.2f} ms, p99 "
        f"{np.percentile(lat, 99):.2f} ms, max {lat.max():.1f} ms" if len(lat) else
        "- latency: no answers",
        f"- resident memory of mooring_node: {rss[0]:.1f} MB at start, {rss[late][0]:.1f} MB "
        f"after {warm:g} min, {rss[-1]:.1f} MB at the end; least-squares slope from then on "
        f"{slope:+.3f} MB/min",
        f"- verdict: {'PASS' if ok else 'FAIL'} (all answered, none dropped or rejected, "
        f"memory slope < 1 MB/min)", "",
        "| wall time (min) | RSS (MB) | sent | answered |", "|---|---|---|---|"]
    lines += [f"| {s[0] / 60.0:.2f} | {s[1]:.1f} | {s[2]} | {s[3]} |" for s in samples]
    out = Path(args.out) / "soak.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines[4:10]))
    print(f"soak: wrote {out}", file=sys.stderr)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
