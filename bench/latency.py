"""mooring_node's own latency (issue 12.6): the node against the echo baseline on the same probe,
in one run, and what each measure against the stack's bursts changes.

    .venv/bin/python bench/latency.py [--seconds 10] [--rounds 2] [--out bench/results]
        [--compare CHECKOUT]

The probe (:func:`run_probe`) publishes Odometry at 100 Hz and times each answering
wrench (matched by its stamp). Variants, run in interleaved rounds so that the machine's load
falls on all of them alike: the echo node (bench/echo_node.py: rclpy and the transport alone),
mooring_node as shipped, and mooring_node with one measure each: ``gc:=between_ticks``,
``qos_reliability:=best_effort``, ``cpu_affinity`` (node on the last CPU, probe on the first),
and all three; with ``--compare`` also another checkout's node as shipped (before/after in the
same rounds). Per variant: median and p99 of the pooled answers, the node's own share (its
figure less the echo's) and its CPU: per input in the steady state (from the probe's second
second on, start-up left out) and over the whole run.
Writes ``latency.md`` to --out. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def _cpu_seconds(pid: int) -> float:
    """CPU time (user + system) a process has used so far, s."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_probe(seconds: float = 10.0, echo: bool = False, params: tuple = (),
              probe_cpu: int | None = None, root: Path | None = None):
    """mooring_node (or the echo baseline) in its own process, Odometry at 100 Hz: the time to
    each answering wrench (ms, the first second left out), how many went unanswered, and the
    node's CPU share. ``params`` are more node parameters (``name:=value``); with ``probe_cpu``
    the probe process is pinned to that CPU."""
    code = f"""
import time, sys, numpy as np, rclpy
sys.path.insert(0, {str(ROOT)!r})
from geometry_msgs.msg import WrenchStamped
from nav_msgs.msg import Odometry
from mooring_ros.io.motion import Harmonic, HarmonicMotion
from mooring_ros.ros.conversions import sec_to_stamp
from mooring_ros.ros.motion_publisher import odometry
import os
if {probe_cpu!r} is not None: os.sched_setaffinity(0, {{{probe_cpu!r}}})
rclpy.init(); n = rclpy.create_node('bench_probe')
sent, lat = {{}}, []
def on_w(m):
    k = (m.header.stamp.sec, m.header.stamp.nanosec)
    if k in sent: lat.append(time.perf_counter() - sent.pop(k))
from rclpy.qos import QoSProfile, ReliabilityPolicy
best = {any("best_effort" in q for q in params)!r}
n.create_subscription(WrenchStamped, 'mooring/wrench', on_w, QoSProfile(depth=100,
    reliability=ReliabilityPolicy.BEST_EFFORT if best else ReliabilityPolicy.RELIABLE))
pub = n.create_publisher(Odometry, 'platform/odom', 100)
end = time.monotonic() + 30
while pub.get_subscription_count() == 0 and time.monotonic() < end: rclpy.spin_once(n, timeout_sec=0.1)
time.sleep(1.0)
motion = HarmonicMotion([Harmonic('surge', 5, 100), Harmonic('heave', 3, 17.5)])
t0 = time.perf_counter()
for k in range(int({seconds} * 100)):
    target = t0 + 0.01 * k
    while time.perf_counter() < target: rclpy.spin_once(n, timeout_sec=max(0.0, target - time.perf_counter()))
    if k == 100: print('GO', flush=True)       # the node's CPU from here (after its first second)
    st = sec_to_stamp(1.0 + 0.01 * k); m = odometry(motion, 0.01 * k, st, 'world', 'platform')
    sent[(st.sec, st.nanosec)] = time.perf_counter(); pub.publish(m)
while time.perf_counter() < target + 0.01: rclpy.spin_once(n, timeout_sec=0.001)
print('END', flush=True)                      # ... to here: {int(seconds * 100) - 100} inputs
end = time.perf_counter() + 2
while time.perf_counter() < end: rclpy.spin_once(n, timeout_sec=0.01)
lat = np.array(lat[100:]) * 1e3
print(' '.join(repr(x) for x in lat.tolist()), '|', {int(seconds * 100) - 100} - len(lat))
"""
    env = dict(os.environ)
    cmd = ([sys.executable, str(ROOT / "bench" / "echo_node.py")] if echo else
           [sys.executable, "-m", "mooring_ros.ros.node", "--ros-args", "-p",
            "config:=oc4_semisubmersible"] + [x for q in params for x in ("-p", q)])
    if root is not None:              # another checkout's node (python -m imports from cwd)
        env["PYTHONPATH"] = str(root)
    node = subprocess.Popen(cmd, env=env, cwd=root, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        cpu0, wall0 = _cpu_seconds(node.pid), time.perf_counter()
        probe = subprocess.Popen([sys.executable, "-c", code], env=env, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
        marks = {}
        for line in probe.stdout:             # GO and END: the steady window's CPU and wall
            if line.strip() in ("GO", "END"):
                marks[line.strip()] = (_cpu_seconds(node.pid), time.perf_counter())
            else:
                result = line
                break
        out, err = probe.communicate(timeout=seconds + 90)
        cpu = (_cpu_seconds(node.pid) - cpu0) / (time.perf_counter() - wall0)
    finally:
        node.send_signal(2)
        node.wait(20)
    if probe.returncode != 0 or "|" not in result or len(marks) != 2:
        return None, err[-500:]
    values, missing = result.split("|")
    (c0, w0), (c1, w1) = marks["GO"], marks["END"]
    steady = ((c1 - c0) / (int(seconds * 100) - 100), (c1 - c0) / (w1 - w0))
    return ([float(x) for x in values.split()], int(missing), cpu, steady), ""


CPUS = sorted(os.sched_getaffinity(0))
PIN = (f"cpu_affinity:={CPUS[-1]}",)


def variants(compare: Path | None = None):
    """(name, echo, node parameters, probe CPU, checkout or None); with ``compare`` also the
    node of that checkout as shipped (a before/after in the same interleaved rounds)."""
    both = ("gc:=between_ticks", "qos_reliability:=best_effort") + PIN
    out = [("echo node (rclpy + transport)", True, (), None, None),
           ("mooring_node as shipped", False, (), None, None)]
    if compare is not None:
        out.append((f"mooring_node of {compare.name} as shipped", False, (), None, compare))
    return out + [
        ("gc:=between_ticks", False, ("gc:=between_ticks",), None, None),
        ("qos_reliability:=best_effort", False, ("qos_reliability:=best_effort",), None, None),
        (f"cpu_affinity:={CPUS[-1]} (probe on CPU {CPUS[0]})", False, PIN, CPUS[0], None),
        ("all three", False, both, CPUS[0], None)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="probe time per run, s")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    ap.add_argument("--compare", default=None,
                    help="another checkout whose node runs as one more variant (before/after)")
    args = ap.parse_args(argv)
    compare = Path(args.compare).resolve() if args.compare else None
    load0 = os.getloadavg()[0]
    pooled = {v[0]: [] for v in variants(compare)}
    lost = {v[0]: 0 for v in variants(compare)}
    cpu = {v[0]: [] for v in variants(compare)}
    steady = {v[0]: [] for v in variants(compare)}
    p99s = {v[0]: [] for v in variants(compare)}
    for r in range(args.rounds):
        for name, echo, params, probe_cpu, root in variants(compare):
            res, err = run_probe(args.seconds, echo=echo, params=params, probe_cpu=probe_cpu,
                                 root=root)
            if res is None:
                print(f"{name}: failed: {err}", file=sys.stderr)
                return 1
            pooled[name] += res[0]
            lost[name] += res[1]
            cpu[name].append(res[2])
            steady[name].append(res[3])
            p99s[name].append(np.percentile(res[0], 99))
            print(f"round {r + 1} {name}: median {np.median(res[0]):.2f} ms, p99 "
                  f"{np.percentile(res[0], 99):.2f} ms, CPU {1e3 * res[3][0]:.3f} ms per input "
                  f"({100 * res[3][1]:.1f} % of a core; load {os.getloadavg()[0]:.2f})",
                  file=sys.stderr)
    echo_name = variants(compare)[0][0]
    e_med, e_p99 = np.median(pooled[echo_name]), np.percentile(pooled[echo_name], 99)
    e_cpu = np.median([c for c, _ in steady[echo_name]])
    e_p99r = np.median(p99s[echo_name])
    rows = []
    for name, *_ in variants(compare):
        lat = np.array(pooled[name])
        med, p99 = np.median(lat), np.percentile(lat, 99)
        own = "" if name == echo_name else f"{med - e_med:+.2f} | {p99 - e_p99:+.2f}"
        p99r = np.median(p99s[name])
        own_r = "-" if name == echo_name else f"{p99r - e_p99r:+.2f}"
        per_input = [c for c, _ in steady[name]]
        c_in, c_core = np.median(per_input), np.median([c for _, c in steady[name]])
        c_own = "-" if name == echo_name else f"{1e3 * (c_in - e_cpu):+.3f}"
        rows.append(f"| {name} | {len(lat)} | {lost[name]} | {med:.2f} | {p99:.2f} | "
                    f"{lat.max():.2f} | {own or '- | -'} | {p99r:.2f} | {own_r} | "
                    f"{1e3 * c_in:.3f} "
                    f"({1e3 * min(per_input):.3f}-{1e3 * max(per_input):.3f}) | {c_own} | "
                    f"{100 * c_core:.1f} | {100 * np.mean(cpu[name]):.0f} |")
    text = "\n".join([
        "# mooring_node latency against the echo baseline", "",
        f"`bench/latency.py --seconds {args.seconds:g} --rounds {args.rounds}"
        + (f" --compare {compare}" if compare else "") + "` on "
        f"{os.cpu_count()} cores (load average {load0:.2f} at the start, "
        f"{os.getloadavg()[0]:.2f} at the end), "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}. "
        "OC4 semisubmersible (3 x 80 elements), Odometry at 100 Hz, input to answering wrench; "
        "the first second of each run left out; variants interleaved round by round.", "",
        "| variant | answers | unanswered | median (ms) | p99 (ms) | max (ms) | node's own "
        "share, median (ms) | node's own share, p99 (ms) | p99, median of the rounds' (ms) | "
        "node's own share of it (ms) | CPU per input, steady (ms; median "
        "of the rounds, range) | node's own CPU per input (ms) | steady CPU (% of one core) | "
        "CPU with start-up (% of one core) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|", *rows, "",
        "Median and p99 of all rounds' answers pooled; a burst of the machine's other jobs in "
        "one round sets the pooled p99, so the median of the rounds' own p99s is given too. "
        "CPU per input, steady: the node process's user + system time (/proc/PID/stat) from "
        "the probe's 101st input to 10 ms after its last, over the inputs sent in that window "
        "(the node's start-up and first second left out), the median of the rounds; the "
        "node's own CPU per input is that less the echo node's. Steady CPU: the same time over "
        "the window's wall time. CPU with start-up: over the whole probe run (the figure of "
        "earlier runs, with the node's start-up of about a second without inputs)."])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "latency.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
