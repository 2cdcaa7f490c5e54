"""``mooring_ros replay``: platform motion from a bag through the solver, offline or live.

Offline (default): every recorded input goes through the same
:class:`~mooring_ros.ros.pipeline.Pipeline` as in ``mooring_node`` (same checks, conversions and
lockstep stepping), as fast as it can; inputs and outputs go to an output bag and, if asked, to
the CSV of ``simulate``. Live (``--publish``): the recorded motion is published into the graph
with ``/clock`` at ``--rate`` times real time, so ``mooring_node`` and any other node run on bag
time.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from ..core import config as cfgmod
from ..core.config import config_path
from ..core.choose_system import node_config
from ..io.results import CsvSink, Progress, wrench_in_axes
from ..bag import RECORD_ATTACHMENT, BagError, ReadReport, read_attachment, topics_of
from ..bag.topics import MOTION_TYPES, pick_topics  # noqa: F401  (replay's own names)
from ..io.message_fields import stamp_to_sec
from . import bag as rosbag
from .pipeline import PARAMS, Pipeline


def replay_offline(bag, config: str | None, topic: str | None, output: str | None,
                   csv: str | None, quiet: bool = False, wrench_axes: str = "platform",
                   breaking_strain: float | None = None, skip_bad_chunks: bool = False) -> int:
    """Replay ``bag`` offline. Nothing is written but ``output`` and ``csv`` (their parent
    directories are created); the config recorded in the bag goes through a private temporary
    directory, so replay runs from any working directory, a read-only one included.
    ``breaking_strain`` None turns the tearing check off."""
    with tempfile.TemporaryDirectory(prefix="mooring_replay_") as tmp:
        if config is not None:
            return _replay(bag, str(config_path(config)), topic, output, csv, quiet,
                           wrench_axes, breaking_strain, skip_bad_chunks)
        text = read_attachment(bag, "mooring_config.yaml")
        if text is None:
            raise BagError(f"bag: {str(bag)!r} carries no mooring config; give --config")
        spec = Path(tmp) / "mooring_config.yaml"
        record = read_attachment(bag, RECORD_ATTACHMENT)
        if record is not None:   # a sea from an elevation record: the recorded record
            import yaml
            data = yaml.safe_load(text)
            rec = Path(tmp) / "wave_record.csv"
            rec.write_bytes(record)
            data["environment"]["waves"]["file"] = str(rec)
            text = yaml.safe_dump(data, sort_keys=False).encode()
        spec.write_bytes(text)
        try:
            return _replay(bag, str(spec), topic, output, csv, quiet, wrench_axes,
                           breaking_strain, skip_bad_chunks)
        except cfgmod.ConfigError as exc:
            raise cfgmod.ConfigError(
                f"bag: the mooring config attached to {str(bag)!r} is invalid: "
                f"{str(exc).replace(repr(str(spec)), 'mooring_config.yaml')}; give --config"
            ) from None


def _replay(bag, spec: str, topic: str | None, output: str | None, csv: str | None,
            quiet: bool, wrench_axes: str, breaking_strain: float | None,
            skip_bad_chunks: bool) -> int:
    cfg = node_config(spec)
    inputs = [b.name for b in cfg.bodies[1:]] + [p.name for p in cfg.points
                                                 if p.kind == "coupled"]
    others = [f"/{n}/{t}" for n in inputs for t in ("odom", "pose", "twist")]
    motion_topic, typ, twist_topic = pick_topics(bag, topic, others)
    params = {k: v for k, (v, _) in PARAMS.items()}
    params.update(config=spec, input="odometry" if typ.endswith("Odometry") else "pose_twist",
                  tick="input", wrench_axes=wrench_axes)
    if breaking_strain is not None:
        params["breaking_strain"] = float(breaking_strain)
    else:            # off: no finite pose stretches a line this far
        params["breaking_strain"] = sys.float_info.max
    warnings = []
    writer = None

    def emit(t, msg):
        if writer is not None:
            stamp = getattr(getattr(msg, "header", None), "stamp", None) or emit.stamp
            emit.stamp = stamp
            writer.write("/" + t, msg, stamp.sec * 1_000_000_000 + stamp.nanosec)
    emit.stamp = None

    pipe = Pipeline(params, warnings.append, emit)
    # the other bodies' and the coupled points' inputs (<name>/odom, or <name>/pose +
    # <name>/twist), where recorded
    bag_topics = topics_of(bag)
    body_handlers = {"/" + t: h for t, _, h in pipe.inputs()
                     if h.keywords.get("body") is not None and "/" + t in bag_topics}
    report = ReadReport()
    msgs = list(rosbag.read_messages(bag, [motion_topic] + ([twist_topic] if twist_topic else [])
                                     + list(body_handlers),
                                     skip_bad_chunks=skip_bad_chunks, report=report))
    motion = [m for tp, _, _, m in msgs if tp == motion_topic]
    if not motion:
        raise BagError(f"bag: no messages on {motion_topic}")
    writer = rosbag.RosBagWriter(output, label="--output") if output else None
    if writer is not None:
        writer.add_config(Path(spec).read_bytes())
        writer.add_sea(pipe.system.sea, pipe.cfg)
    bodies = pipe.system.body_names          # several: each one's wrench in the CSV too
    sink = CsvSink(csv, pipe.names, bodies=bodies) if csv else None
    progress = Progress("replay", stamp_to_sec(motion[-1].header.stamp), enabled=not quiet,
                        start=stamp_to_sec(motion[0].header.stamp))
    answered = []
    handler = pipe.on_odom if typ.endswith("Odometry") else pipe.on_pose

    def on_answer(out, pose, stamp):        # every answered input (stamp: exact, integer ns)
        answered.append(out)
        if sink:
            poses = ([pipe.system.body_state(b)[0] for b in bodies]
                     if wrench_axes != "world" and len(bodies) > 1 else None)
            sink.write(wrench_in_axes(out, pose, wrench_axes, poses),
                       stamp_ns=stamp.sec * 1_000_000_000 + stamp.nanosec)
        progress.update(out.t)
    pipe.on_answer = on_answer
    # the clock a far-ahead stamp is measured against (issue 26.8): the bag's log time, the
    # receive time of a recorder's bag (a node's own bag logs each input at its stamp)
    clock = [0.0]
    pipe.now = lambda: clock[0]
    try:
        for tp, ty, t_ns, msg in msgs:
            clock[0] = t_ns * 1e-9
            if writer is not None:
                writer.write(tp, msg, t_ns)
            if tp == twist_topic:
                pipe.on_twist(msg)
            elif tp in body_handlers:
                body_handlers[tp](msg)
            else:
                handler(msg)
        if answered:
            progress.finish(answered[-1].t)
    finally:
        if sink:
            sink.close()
        if writer is not None:
            writer.close()
    for w in warnings + report.warnings():
        print(f"replay: {w}", file=sys.stderr)
    rejected = sum(pipe.counters.counts.values())
    if not quiet:
        print(f"replay: {pipe.ticks} steps from {len(msgs)} messages on {motion_topic}"
              + "".join(f", {t}" for t in body_handlers)
              + f"{', ' + str(rejected) + ' inputs rejected' if rejected else ''}"
              + (f"; wrote {output}" if output else "") + (f" and {csv}" if csv else "")
              + f" (wrench in {wrench_axes} axes)", file=sys.stderr)
    return 0


def replay_live(bag, topic: str | None, rate: float) -> int:
    """Publish the recorded motion with /clock at ``rate`` times real time."""
    import rclpy
    from rclpy.duration import Duration
    from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
    from rosgraph_msgs.msg import Clock

    from .bag import msg_class
    from .conversions import sec_to_stamp
    from .process import teardown

    if not rate > 0:
        raise BagError(f"--rate: must be > 0, got {rate!r}")
    motion_topic, typ, twist_topic = pick_topics(bag, topic)
    # without --topic also the other motion topics (the inputs of further bodies, <body>/odom)
    extra = {} if topic else {t: ty for t, ty in topics_of(bag).items()
                              if t not in (motion_topic, twist_topic)
                              and not t.startswith("/mooring/")      # (outputs)
                              and ty in MOTION_TYPES + ("geometry_msgs/msg/TwistStamped",)}
    rclpy.init()
    node = rclpy.create_node("mooring_replay")
    pubs = {motion_topic: node.create_publisher(msg_class(typ), motion_topic, 100)}
    if twist_topic:
        pubs[twist_topic] = node.create_publisher(msg_class("geometry_msgs/msg/TwistStamped"),
                                                  twist_topic, 100)
    for t, ty in extra.items():
        pubs[t] = node.create_publisher(msg_class(ty), t, 100)
    clock = node.create_publisher(Clock, "/clock", 10)
    sent = 0
    executor = SingleThreadedExecutor()
    try:
        deadline = time.monotonic() + 30.0
        while pubs[motion_topic].get_subscription_count() == 0 and time.monotonic() < deadline:
            rclpy.spin_once(node, timeout_sec=0.1)
        deadline = time.monotonic() + 5.0        # the other bodies' inputs: a little longer
        while (any(pubs[t].get_subscription_count() == 0 for t in extra)
               and time.monotonic() < deadline):
            rclpy.spin_once(node, timeout_sec=0.1)
        start_wall, start_bag = None, None
        executor.add_node(node)
        spun = time.monotonic()
        for tp, _, t_ns, msg in rosbag.read_messages(bag, list(pubs)):
            t = t_ns * 1e-9
            if start_wall is None:
                start_wall, start_bag = time.monotonic(), t
            wait = start_wall + (t - start_bag) / rate - time.monotonic()
            if wait > 0:
                time.sleep(wait)
            if not rclpy.ok():           # shut down by a signal while sleeping
                raise ExternalShutdownException()
            clock.publish(Clock(clock=sec_to_stamp(t)))
            pubs[tp].publish(msg)
            sent += 1
            # the node's own services (parameters) now and then: a spin per message would
            # cost more than the publishing (a wait set of every entity each time)
            if time.monotonic() - spun > 0.2:
                executor.spin_once(timeout_sec=0.0)
                spun = time.monotonic()
        # every reliable subscriber has the samples before the writers go (a loaded machine may
        # not have sent the last ones yet); bounded, for a subscriber that went away
        for pub in pubs.values():
            pub.wait_for_all_acked(Duration(seconds=10.0))
        time.sleep(0.5)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        teardown(executor, node)
    print(f"replay: published {sent} messages from {motion_topic}"
          + "".join(f", {t}" for t in extra) + " with /clock", file=sys.stderr)
    return 0
