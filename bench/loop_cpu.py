"""CPU of the loop's processes (issue 12.7): ``mooring_ros replay --publish`` at 100 Hz into
mooring_node on bag time, and the demo graph (mooring_demo's monitor, mooring_node,
floating_platform), each process's user + system time over a steady window (start-up left out).

    source scripts/ros_env.sh && .venv/bin/python bench/loop_cpu.py [--seconds 30]
        [--rounds 2] [--root CHECKOUT] [--compare CHECKOUT] [--out bench/results]

``--root`` runs the nodes of another checkout (its ``mooring_ros`` package, with this
environment's Python); ``--compare`` runs another checkout's too, round by round (before and
after a change on the same machine, the second's rows named after its folder). Loopback
only (scripts/ros_env.sh). Writes ``loop_cpu.md`` to --out. Not part of the test suite.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _cpu_seconds(pid: int) -> float:
    """CPU time (user + system) a process has used so far, s."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _children(pid: int) -> list[tuple[int, str]]:
    """(pid, module) of the direct children of ``pid`` started with ``python -m MODULE``."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            if int((d / "stat").read_text().rsplit(")", 1)[1].split()[1]) != pid:
                continue
            argv = (d / "cmdline").read_bytes().split(b"\0")
        except (OSError, IndexError, ValueError):
            continue
        if b"-m" in argv:
            out.append((int(d.name), argv[argv.index(b"-m") + 1].decode()))
    return out


def _window(pids: dict, seconds: float) -> dict:
    """CPU seconds each process uses in the next ``seconds`` of wall time."""
    c0 = {p: _cpu_seconds(p) for p in pids}
    time.sleep(seconds)
    return {p: _cpu_seconds(p) - c0[p] for p in pids}


def make_bag(folder: Path, seconds: float) -> Path:
    """OC4 platform motion (surge 5 m at 100 s, heave 3 m at 17.5 s) as Odometry at 100 Hz."""
    from mooring_ros.core.config import config_path
    from mooring_ros.io.motion import Harmonic, HarmonicMotion
    from mooring_ros.bag import BagWriter
    from mooring_ros.ros.conversions import sec_to_stamp
    from mooring_ros.ros.motion_publisher import odometry
    motion = HarmonicMotion([Harmonic("surge", 5.0, 100.0), Harmonic("heave", 3.0, 17.5)])
    bag = folder / "oc4_100hz"
    w = BagWriter(bag)
    w.add_config(config_path("oc4_semisubmersible").read_bytes())
    for k in range(int(seconds * 100) + 1):
        t = 0.01 * k
        w.write("/platform/odom", odometry(motion, t, sec_to_stamp(t), "world", "platform"),
                round(t * 1e9))
    w.close()
    return bag


def replay_round(bag: Path, seconds: float, root: Path, env: dict) -> dict:
    """mooring_node (use_sim_time) fed by ``replay --publish`` at real time (100 Hz): CPU per
    input and share of a core of both, over the replay's seconds 4 to ``seconds`` - 2."""
    py = sys.executable
    node = subprocess.Popen([py, "-m", "mooring_ros.ros.node", "--ros-args", "-p",
                             "config:=oc4_semisubmersible", "-p", "use_sim_time:=true"],
                            cwd=root, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        time.sleep(4.0)                         # the node's start-up (warm-up) before the bag
        rep = subprocess.Popen([py, "-m", "mooring_ros.cli", "replay", str(bag), "--publish"],
                               cwd=root, env=env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True)
        time.sleep(4.0)
        span = seconds - 6.0
        used = _window({node.pid: "node", rep.pid: "replay"}, span)
        err = rep.communicate(timeout=seconds + 60)[1]
        if rep.returncode != 0:
            raise RuntimeError(f"replay failed: {err[-400:]}")
    finally:
        node.send_signal(2)
        node.wait(20)
    n = 100 * span
    return {"mooring_node": (used[node.pid] / n, used[node.pid] / span),
            "replay --publish": (used[rep.pid] / n, used[rep.pid] / span)}


def demo_round(seconds: float, root: Path, env: dict, folder: Path) -> dict:
    """mooring_demo (floating, real time, its JONSWAP sea and gust): per process, CPU per
    coupling step (0.1 s) and share of a core over wall seconds 8 to ``seconds`` - 2."""
    demo = subprocess.Popen([sys.executable, "-m", "mooring_ros.ros.demo", "--duration",
                             str(seconds), "--log", str(folder / "demo" / "run.csv")],
                            cwd=root, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        time.sleep(8.0)
        pids = {demo.pid: "mooring_demo (monitor)"}
        pids.update({p: {"node": "mooring_node"}.get(m.rsplit(".", 1)[-1], m.rsplit(".", 1)[-1])
                     for p, m in _children(demo.pid)})
        span = seconds - 10.0
        used = _window(pids, span)
        demo.wait(seconds + 60)
    finally:
        if demo.poll() is None:
            demo.send_signal(2)
            demo.wait(20)
    steps = span / 0.1
    return {name: (used[p] / steps, used[p] / span) for p, name in pids.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=30.0, help="length of each run, s")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--root", default=str(ROOT), help="checkout whose nodes run")
    ap.add_argument("--compare", default=None, help="another checkout whose nodes run too, "
                    "round by round (before/after on the same machine)")
    ap.add_argument("--out", default=str(ROOT / "bench" / "results"))
    args = ap.parse_args(argv)
    roots = [Path(args.root).resolve()]
    if args.compare:
        roots.append(Path(args.compare).resolve())
    root = roots[0]
    load0 = os.getloadavg()
    results: dict = {}
    with tempfile.TemporaryDirectory(prefix="loop_cpu_") as tmp:
        folder = Path(tmp)
        bag = make_bag(folder, args.seconds)
        for r in range(args.rounds):
            for i, checkout in enumerate(roots):
                env = dict(os.environ, PYTHONPATH=str(checkout))
                tag = "" if i == 0 else f" ({checkout.name})"
                for kind, res in (("replay", replay_round(bag, args.seconds, checkout, env)),
                                  ("demo", demo_round(args.seconds, checkout, env, folder))):
                    for name, v in res.items():
                        results.setdefault((kind, name + tag), []).append(v)
                        print(f"round {r + 1} {kind} {name}{tag}: {1e3 * v[0]:.3f} ms per "
                              f"message, {100 * v[1]:.1f} % of a core (load "
                              f"{os.getloadavg()[0]:.2f})", file=sys.stderr)
    load1 = os.getloadavg()
    rows = []
    for (kind, name), vals in sorted(results.items()):
        per, core = np.array(vals).T
        unit = "input (0.01 s)" if kind == "replay" else "coupling step (0.1 s)"
        rows.append(f"| {'replay --publish at 100 Hz' if kind == 'replay' else 'demo graph'} "
                    f"| {name} | {1e3 * np.median(per):.3f} per {unit} | "
                    f"{100 * np.median(core):.1f} ({100 * core.min():.1f}-{100 * core.max():.1f})"
                    " |")
    text = "\n".join([
        "# CPU of the loop's processes", "",
        f"`bench/loop_cpu.py --seconds {args.seconds:g} --rounds {args.rounds}"
        + (f" --compare {roots[1]}" if len(roots) > 1 else "") + "`"
        + (f" (nodes of {root})" if root != ROOT else "") + f" on {os.cpu_count()} cores, "
        f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; load average (1, 5, 15 min) "
        f"{', '.join(f'{x:.2f}' for x in load0)} at the start, "
        f"{', '.join(f'{x:.2f}' for x in load1)} at the end (the machine is shared).", "",
        "Each process's user + system time (/proc/PID/stat) over a steady window (start-up left "
        "out), the median of the rounds (range). Replay: an OC4 bag of Odometry at 100 Hz "
        "(surge 5 m at 100 s, heave 3 m at 17.5 s) published in real time with /clock into "
        "mooring_node (use_sim_time); window: replay seconds 4 to the end less 2. Demo: "
        "`mooring_demo` as shipped (floating platform, JONSWAP sea, real time, coupling step "
        "0.1 s: 10 steps a second); window: wall seconds 8 to the end less 2.", "",
        "| loop | process | CPU (ms) | CPU (% of one core) |", "|---|---|---|---|", *rows])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "loop_cpu.md").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
