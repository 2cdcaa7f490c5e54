"""``mooring_recorder``: record topics of the graph to a rosbag2 MCAP bag.

Parameters: ``path`` (bag directory, required), ``topics`` (list; empty = every topic but
/rosout and /parameter_events), ``config`` (a mooring config to attach so the bag replays
without --config; optional). Types are discovered from the graph once a second, and messages
are stored as they arrive, serialised, without decoding. SIGINT and SIGTERM finalise the file;
an unwritable path or a full disk is logged as an error and recording stops.
"""
from __future__ import annotations

import sys

import rclpy  # noqa: F401
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from rclpy.node import Node

from ..bag import BagError
from .bag import RosBagWriter, msg_class
from .conversions import status
from .params import ParameterError, declare, help_text
from .process import run_node

SKIP = ("/rosout", "/parameter_events")

PARAMS = {
    "path": ("", "bag directory to create (required; must not exist or be empty)"),
    "topics": ([""], "topics to record (empty: every topic but /rosout and /parameter_events)"),
    "config": ("", "mooring config (YAML path or shipped name) to attach, so that the bag "
                   "replays without --config (optional)"),
}


class Recorder(Node):
    def __init__(self, **kwargs):
        super().__init__("mooring_recorder", **kwargs)
        p = declare(self, PARAMS)
        path = p["path"]
        if not path:
            raise BagError("parameter path: required (the bag directory)")
        self.wanted = [t if t.startswith("/") else "/" + t for t in p["topics"] if t]
        self.writer = RosBagWriter(path)
        cfg = p["config"]
        if cfg:
            from ..core.config import config_path, load_config
            self.writer.add_config(config_path(cfg).read_bytes())
            c = load_config(cfg)
            self.writer.add_sea(c.environment.sea(), c)
        self.subs = {}
        self.path, self.error = path, ""
        self.pub_diag = self.create_publisher(DiagnosticArray, "/diagnostics", 10)
        self.create_timer(1.0, self._discover)
        self._discover()
        self.get_logger().info(f"recording {', '.join(self.wanted) or 'all topics'} to {path}")

    def _discover(self) -> None:
        if self.writer is not None:
            try:
                self.writer.flush()
            except BagError as exc:
                self._fail(exc)
        self._diagnose()
        if self.writer is None:
            return
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subs or topic in SKIP or (self.wanted and topic not in self.wanted):
                continue
            typ = types[0]
            try:
                cls = msg_class(typ)
            except BagError:
                self.get_logger().warn(f"{topic}: type {typ} unknown here; not recorded")
                self.subs[topic] = None
                continue
            self.subs[topic] = self.create_subscription(
                cls, topic, lambda data, t=topic, ty=typ: self._store(t, ty, data), 100, raw=True)

    def _store(self, topic: str, typ: str, data: bytes) -> None:
        if self.writer is None:
            return
        try:
            self.writer.write_raw(topic, typ, data, self.get_clock().now().nanoseconds)
        except BagError as exc:
            self._fail(exc)

    def _diagnose(self) -> None:
        """1 Hz status on /diagnostics: OK with the message count, ERROR once writing failed."""
        if self.error:
            st = status("mooring_recorder", DiagnosticStatus.ERROR, self.error,
                        {"path": self.path})
        else:
            st = status("mooring_recorder", DiagnosticStatus.OK, f"recording to {self.path}",
                        {"path": self.path, "messages": sum(self.writer.counts.values())})
        msg = DiagnosticArray(status=[st])
        msg.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(msg)

    def _fail(self, exc) -> None:
        self.error = f"{exc}; recording stopped"
        self.get_logger().error(self.error)
        try:
            self.writer.close()
        except OSError:
            pass
        self.writer = None

    def destroy_node(self):
        if self.writer is not None:
            self.writer.close()
            self.writer = None
        return super().destroy_node()


HELP = help_text(
    "mooring_recorder", "Records topics of the graph to a rosbag2 MCAP bag (messages stored "
    "serialised, as they arrive). Example: mooring_recorder --ros-args -p path:=out/run -p "
    "\"topics:=['/platform/odom', '/mooring/wrench']\".", PARAMS,
    [("in", "<topics>", "any type known here (discovered once a second)"),
     ("out", "/diagnostics", "diagnostic_msgs/DiagnosticArray (1 Hz; ERROR once writing "
                             "failed)")],
    "SIGINT and SIGTERM finalise the file; an unwritable path or a full disk is logged as an "
    "error and recording stops.")


def main(args=None) -> int:
    from ..core.config import ConfigError
    return run_node("mooring_recorder", Recorder, (BagError, ParameterError, ConfigError), args,
                    HELP)


if __name__ == "__main__":
    sys.exit(main())
