"""``mooring_demo``: the closed loop (floating_platform + mooring_node) on loopback, with a
live summary and a log.

    mooring_demo [--config oc4_semisubmersible] [--platform oc4_semisubmersible]
                 [--duration 200] [--hs 3] [--tp 10] [--seed 1] [--gust-time T/2]
                 [--gust-thrust 8e5] [--real-time-factor 1] [--log out/demo_run.csv]
                 [--platform-log out/demo_platform.csv] [--record BAG]
                 [--motion floating|prescribed] [--rate 20]

By default (``--motion floating``) the platform floats: ``floating_platform`` integrates the
OC4 semisubmersible (rigid body, hydrostatics, damping, Morison waves) under the mooring
wrench of ``mooring_node``, in an irregular sea (JONSWAP Hs 3 m, Tp 10 s, 20 s ramp, on the
lines and the platform alike) with a thrust step (a gust: the force at hub height, 90 m above
the still water level, rising over 1 s), in deterministic lockstep on the platform's sim time
(/clock). The sea is written into a copy of the mooring config next to the log
(``demo_config.yaml``), the gust into ``demo_gust.csv``. ``--motion prescribed`` is the former
demo: ``platform_motion`` drives the moorings with a sea-like motion (surge 5 m at 100 s +
0.5 m at 8 s, heave 3 m at 17.5 s, started over 20 s) at ``--rate``. Prints one status line
(sim time, real-time factor, platform surge and pitch, fairlead tensions) and writes every
wrench and tension to the log CSV (and the platform's coordinates to ``--platform-log``).
Stops after --duration of sim time or on Ctrl-C.
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import io
import math
import os
import subprocess
import sys
import time
from pathlib import Path

from ..io.results import csv_header

HERE = Path(__file__).resolve().parent.parent.parent


#: the environment variables that keep ROS on loopback (:func:`loopback_env`)
LOOPBACK_KEYS = ("ROS_AUTOMATIC_DISCOVERY_RANGE", "RMW_IMPLEMENTATION",
                 "FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")


def loopback_env() -> dict:
    """This environment with ROS on loopback only (enforced, whatever the caller had set); the
    caller's ROS_DOMAIN_ID is kept, else one is chosen from the process id."""
    env = dict(os.environ)
    profile = str(_profile())
    env.update(ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST", RMW_IMPLEMENTATION="rmw_fastrtps_cpp",
               FASTRTPS_DEFAULT_PROFILES_FILE=profile, FASTDDS_DEFAULT_PROFILES_FILE=profile)
    env.setdefault("ROS_DOMAIN_ID", str(os.getpid() % 100 + 1))
    return env


def _profile() -> Path:
    from ..core.config import shipped_config
    return shipped_config("ecn_conf1").parent / "fastdds_localhost.xml"


def _ros_args(params: dict) -> list[str]:
    out = ["--ros-args"]
    for k, v in params.items():
        if isinstance(v, bool):
            v = "true" if v else "false"
        elif isinstance(v, list):
            v = "[" + ", ".join(f"'{x}'" if isinstance(x, str) else str(x) for x in v) + "]"
        out += ["-p", f"{k}:={v}"]
    return out


#: s the demo waits for mooring_node's topics before it gives up (a hung node, not a slow one)
NODE_START_TIMEOUT = 300.0
#: the executables of the graph (console scripts, setup.py) and the modules they run
MODULES = {"mooring_node": "mooring_ros.ros.node",
           "floating_platform": "mooring_ros.ros.floating_platform",
           "platform_motion": "mooring_ros.ros.motion_publisher"}


def parser() -> argparse.ArgumentParser:
    """The options of ``mooring_demo`` (and the launch arguments of demo.launch.py)."""
    ap = argparse.ArgumentParser(
        prog="mooring_demo", description=__doc__.split("\n\n")[0].replace("\n", " "),
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
        epilog="Starts mooring_node (config, use_sim_time, wrench_axes world) and "
               "floating_platform (platform, the same config, /clock, the gust as "
               "external_force_csv) on loopback; with --motion prescribed, platform_motion "
               "instead. Topics: platform/odom, /clock, mooring/wrench, mooring/tensions, "
               "mooring/fairlead_force/<line>, mooring/markers, mooring/nodes, /diagnostics.")
    ap.add_argument("--config", default="oc4_semisubmersible",
                    help="mooring YAML, or the name of a shipped config")
    ap.add_argument("--platform", default="oc4_semisubmersible",
                    help="platform YAML, or the name of a shipped platform (floating)")
    ap.add_argument("--motion", choices=("floating", "prescribed"), default="floating",
                    help="floating: the closed loop; prescribed: platform_motion")
    ap.add_argument("--duration", type=float, default=200.0, help="sim time, s")
    ap.add_argument("--hs", type=float, default=3.0,
                    help="JONSWAP significant wave height, m (floating; 0: the config's sea)")
    ap.add_argument("--tp", type=float, default=10.0, help="JONSWAP peak period, s")
    ap.add_argument("--seed", type=int, default=1, help="random phases of the sea")
    ap.add_argument("--gust-time", type=float, default=None,
                    help="start of the thrust step, s (default: half the duration)")
    ap.add_argument("--gust-thrust", type=float, default=8e5,
                    help="thrust after the step, N (along +x, at --hub-height)")
    ap.add_argument("--hub-height", type=float, default=90.0,
                    help="height of the thrust above the platform origin, m")
    ap.add_argument("--rate", type=float, default=20.0,
                    help="platform motion rate, Hz (prescribed)")
    ap.add_argument("--real-time-factor", type=float, default=1.0,
                    help="sim time per wall-clock time (0: as fast as possible, floating)")
    ap.add_argument("--log", default="out/demo_run.csv", help="CSV log of the run")
    ap.add_argument("--platform-log", default="",
                    help="CSV of the platform coordinates at every step (floating; default: "
                         "demo_platform.csv next to --log)")
    ap.add_argument("--record", default="", help="also record the run to this bag directory")
    return ap


def parse(argv: list[str] | None = None) -> argparse.Namespace:
    """The demo's options, checked (argparse's exit 2 with a message on bad ones)."""
    ap = parser()
    args = ap.parse_args(argv)
    for name in ("duration", "hs", "tp", "gust_thrust", "real_time_factor"):
        v = getattr(args, name)
        if not (math.isfinite(v) and v >= 0.0) or (name in ("duration", "tp") and v <= 0.0):
            ap.error(f"--{name.replace('_', '-')}: must be a finite number "
                     f"{'> 0' if name in ('duration', 'tp') else '>= 0'}, got {v!r}")
    if args.gust_time is None:
        args.gust_time = 0.5 * args.duration
    return args


def graph(args: argparse.Namespace) -> list[tuple[str, dict]]:
    """The nodes of the demo's graph, ``(executable, parameters)`` in start order: mooring_node,
    then floating_platform (``--motion floating``, after writing the sea and the gust next to
    the log, :func:`floating_inputs`) or platform_motion (``--motion prescribed``). The one
    source of both ``mooring_demo`` and ``ros2 launch mooring_ros demo.launch.py``. Raises
    OSError or ValueError on a config or an output directory it cannot use."""
    if args.motion == "floating":
        config, gust = floating_inputs(args)
    else:
        config, gust = args.config, None
    node_params = {"config": config, "use_sim_time": True, "wrench_axes": "world"}
    if args.record:
        node_params["record_path"] = args.record
    if gust is None:
        second = ("platform_motion",
                  {"publish_clock": True, "rate": args.rate,
                   "real_time_factor": args.real_time_factor, "ramp": 20.0,
                   "duration": args.duration,
                   "harmonics": ["surge 5 100", "surge 0.5 8", "heave 3 17.5"]})
        if args.record:
            # the node's recorder subscribes to /clock beside its time source: the motion
            # waits for both, so the bag loses no first /clock message
            second[1]["clock_subscribers"] = 2
    else:
        second = ("floating_platform",
                  {"platform": args.platform, "config": config, "publish_clock": True,
                   "real_time_factor": args.real_time_factor, "duration": args.duration,
                   "external_force_csv": str(gust), "log_csv": args.platform_log})
    return [("mooring_node", node_params), second]


def launch_arguments() -> list[tuple[str, str, str]]:
    """``(name, default, description)`` of every option, for demo.launch.py's
    DeclareLaunchArgument (names are the option's dest: ``gust_time``; an unset default is
    ``''``)."""
    out = []
    for act in parser()._actions:
        if not act.option_strings or act.dest == "help":
            continue
        default = "" if act.default is None else str(act.default)
        out.append((act.dest, default, act.help or ""))
    return out


def launch_graph(values: dict[str, str]) -> list[tuple[str, dict]]:
    """:func:`graph` from launch-argument strings (``{dest: text}``, '' = the default), parsed
    and checked as ``mooring_demo``'s options are. Raises ValueError naming the bad value."""
    argv = []
    for act in parser()._actions:
        text = str(values.get(act.dest, ""))
        if act.option_strings and act.dest != "help" and text != "":
            argv += [act.option_strings[-1], text]
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err):
            args = parse(argv)
    except SystemExit:
        message = err.getvalue().strip().splitlines()[-1:] or ["bad launch argument"]
        raise ValueError(f"demo.launch.py: {message[0]}") from None
    return graph(args)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    try:
        nodes = graph(args)
    except (OSError, ValueError) as exc:
        print(f"mooring_demo: error: {exc}", file=sys.stderr)
        return 2
    node_params, second = nodes[0][1], (MODULES[nodes[1][0]], nodes[1][1])
    env = loopback_env()
    for k in LOOPBACK_KEYS + ("ROS_DOMAIN_ID",):
        os.environ[k] = env[k]
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    from geometry_msgs.msg import WrenchStamped
    from std_msgs.msg import Float64MultiArray

    from . import conversions as cv
    from .process import teardown

    py = sys.executable
    procs = [subprocess.Popen([py, "-m", MODULES[nodes[0][0]]] + _ros_args(node_params),
                              env=env)]
    rclpy.init()
    node = rclpy.create_node("mooring_demo_monitor")
    Path(args.log).parent.mkdir(parents=True, exist_ok=True)
    log = open(args.log, "w", newline="")
    writer = csv.writer(log)
    state = {"wrench": None, "tensions": None, "rtf": "", "names": None, "rows": 0,
             "platform": None}
    # one wrench and one tensions message per tick, in order on reliable topics: pair them so
    queue_w: list = []
    queue_t: list = []

    def drain():
        while queue_w and queue_t:
            w, ten = queue_w.pop(0), queue_t.pop(0)
            f, q = w.wrench.force, w.wrench.torque
            writer.writerow([f"{cv.stamp_to_sec(w.header.stamp):.6f}"]
                            + [f"{v:.8g}" for v in ten.data]
                            + [f"{v:.8g}" for v in (f.x, f.y, f.z, q.x, q.y, q.z)])
            state["rows"] += 1

    def on_tensions(m):
        state["tensions"] = m
        if state["names"] is None:
            state["names"] = m.layout.dim[0].label.split(":", 1)[1].split(",")
            writer.writerow(csv_header(state["names"]))
        queue_t.append(m)
        drain()

    def on_wrench(m):
        state["wrench"] = m
        state["answered_at"] = time.monotonic()
        queue_w.append(m)
        drain()

    def on_diag(m):
        take_diagnostics(state, m.status, args.duration)

    subs = [node.create_subscription(Float64MultiArray, "mooring/tensions", on_tensions, 100),
            node.create_subscription(WrenchStamped, "mooring/wrench", on_wrench, 100)]
    node.create_subscription(DiagnosticArray, "/diagnostics", on_diag, 10)

    code = 0
    executor = None
    try:
        # the motion starts once mooring_node listens, so that nothing is lost (the monitor
        # does not subscribe to platform/odom: the platform side waits for mooring_node's)
        from nav_msgs.msg import Odometry
        probe = node.create_publisher(Odometry, "platform/odom", 10)
        # bounded for a hung node, not a slow one: its start-up (the kernels' warm-up) takes a
        # few seconds, ten times that on a starved machine, more with numba's cache cold
        began = time.monotonic()
        said = began
        while probe.get_subscription_count() == 0 or \
                any(sub.get_publisher_count() == 0 for sub in subs):
            now, exited = time.monotonic(), procs[0].poll() is not None
            if exited or now - began > NODE_START_TIMEOUT:
                why = "exited" if exited else f"not ready within {NODE_START_TIMEOUT:g} s"
                print(f"mooring_demo: error: mooring_node did not start ({why})",
                      file=sys.stderr)
                return 2
            if now - said > 15.0:
                said = now
                print(f"mooring_demo: waiting for mooring_node ({now - began:.0f} s)",
                      file=sys.stderr)
            rclpy.spin_once(node, timeout_sec=0.1)
        node.destroy_publisher(probe)
        procs.append(subprocess.Popen([py, "-m", second[0]] + _ros_args(second[1]), env=env))
        last = 0.0
        done_at = None
        # one executor for the run (rclpy.spin_once adds and removes the node every call)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        state["answered_at"] = time.monotonic()
        while True:
            executor.spin_once(timeout_sec=0.05)
            w = state["wrench"]
            now = time.monotonic()
            if w is not None and now - last > 0.5:
                last = now
                t = cv.stamp_to_sec(w.header.stamp)
                sys.stderr.write(f"\rmooring_demo: {status_text(state, args.duration, t)}   ")
                sys.stderr.flush()
                if t >= args.duration - 1e-6 and done_at is None:
                    done_at = now
            # the motion's publisher has exited: wait for mooring_node's answers to what it
            # sent (a loaded machine may leave the node seconds behind), until they stop
            if procs[1].poll() is not None and done_at is None and \
                    now - state["answered_at"] > STALL:
                done_at = now
            if done_at is not None and now - done_at > 1.0:
                break
            if procs[0].poll() is not None:
                print("\nmooring_demo: error: mooring_node exited", file=sys.stderr)
                code = 2
                break
    except KeyboardInterrupt:
        pass
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.send_signal(2)
        for p in procs:
            try:
                p.wait(15)
            except subprocess.TimeoutExpired:
                p.kill()
        log.close()
        teardown(executor, node)
    if state["wrench"] is not None:
        # the closing line: the last answer, and the platform's last logged state (the live
        # line's motion waits on floating_platform's 1 Hz report, which a short run may end
        # before; its log has every step once the process has exited)
        last_q = last_platform_state(getattr(args, "platform_log", None)
                                     if args.motion == "floating" else None)
        if last_q is not None:
            state["platform"] = last_q
        t = cv.stamp_to_sec(state["wrench"].header.stamp)
        sys.stderr.write(f"\rmooring_demo: done, {status_text(state, args.duration, t)}")
    sys.stderr.write(f"\nmooring_demo: {state['rows']} outputs logged to {args.log}\n")
    return code if state["rows"] > 0 else 2


def take_diagnostics(state: dict, statuses, end: float | None = None) -> None:
    """The live line's values from a /diagnostics array: the solver's real-time factor (only a
    status that has one: mooring_node's recorder status comes in its own array, without it)
    and floating_platform's values. The node's factor is that of its last report interval
    (1 s of wall time): a report whose sim time has reached the run's ``end`` had the run
    stop inside its interval (its last 0.1 s of sim time in 1 s: 0.100; then 0.000), so the
    factor of the last whole interval is kept (the closing line showed 0.100 after 1.000)."""
    for s in statuses:
        vals = {kv.key: kv.value for kv in s.values}
        if s.name.startswith("mooring_ros") and "real_time_factor" in vals:
            if not (state["rtf"] and _at_end(vals.get("sim_time"), end)):
                state["rtf"] = vals["real_time_factor"]
        elif s.name == "floating_platform":
            state["platform"] = vals


def _at_end(sim_time, end) -> bool:
    try:
        return end is not None and float(sim_time) >= end - 1e-6
    except (TypeError, ValueError):
        return False


def status_text(state: dict, duration: float, t: float) -> str:
    """The status line: sim time ``t`` of the last wrench, real-time factor, platform surge
    and pitch (when known) and the fairlead tensions of the last tensions message."""
    ten = state["tensions"]
    names = state["names"] or []
    tens = ", ".join(f"{n} {ten.data[2 * i] / 1e3:.1f} kN"
                     for i, n in enumerate(names)) if ten else ""
    return (f"t = {t:7.2f} / {duration:.0f} s, RTF {state['rtf'] or '-'}, "
            f"{motion_text(state['platform'])}fairlead {tens}")


def last_platform_state(path) -> dict | None:
    """The last row of floating_platform's log as ``{"q.surge": .., "q.pitch": ..}`` (the
    keys of its /diagnostics), or None without a readable log with a data row."""
    if not path:
        return None
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError:
        return None
    if len(rows) < 2:
        return None
    head, last = rows[0], rows[-1]
    values = dict(zip(head, last))
    if "platform.x" not in values or "platform.pitch" not in values:
        return None
    return {"q.surge": values["platform.x"], "q.pitch": values["platform.pitch"]}


STALL = 10.0        # s without a new answer after the motion's publisher exited: the end


def floating_inputs(args) -> tuple[str, Path]:
    """The demo's mooring config with its sea (``demo_config.yaml``) and its gust
    (``demo_gust.csv``), written next to the log; the platform log's default path."""
    import yaml

    from ..core.config import config_path, load_config
    out = Path(args.log).parent
    out.mkdir(parents=True, exist_ok=True)
    src = config_path(args.config)
    config = src
    if args.hs > 0.0:
        data = yaml.safe_load(src.read_text())
        env = data.setdefault("environment", {}) or {}
        data["environment"] = env
        env["waves"] = {"type": "jonswap", "hs": args.hs, "tp": args.tp, "seed": args.seed,
                        "ramp": 20.0}
        config = out / "demo_config.yaml"
        config.write_text(f"# mooring_demo: {src.name} with a JONSWAP sea (Hs {args.hs:g} m, "
                          f"Tp {args.tp:g} s, seed {args.seed})\n"
                          + yaml.safe_dump(data, sort_keys=False))
        load_config(str(config))          # the nodes would refuse it otherwise
    gust = out / "demo_gust.csv"
    t0, f, h = args.gust_time, args.gust_thrust, args.hub_height
    rows = ["time,force_x,force_y,force_z,moment_x,moment_y,moment_z", "0,0,0,0,0,0,0"]
    if t0 > 0.0:
        rows.append(f"{t0!r},0,0,0,0,0,0")
    rows.append(f"{t0 + 1.0!r},{f!r},0,0,0,{f * h!r},0")   # M_y = z F_x at hub height
    gust.write_text("\n".join(rows) + "\n")
    if not args.platform_log:
        args.platform_log = str(out / "demo_platform.csv")
    return str(config), gust


def motion_text(diag) -> str:
    """Surge (m) and pitch (deg) of floating_platform's last /diagnostics (1 Hz), for the
    status line."""
    try:
        x, pitch = float(diag["q.surge"]), float(diag["q.pitch"])
    except (TypeError, KeyError, ValueError):
        return ""
    return f"surge {x:6.2f} m, pitch {math.degrees(pitch):5.2f} deg, "


if __name__ == "__main__":
    sys.exit(main())
