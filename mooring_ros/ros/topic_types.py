"""Publishers of another type on a topic a node subscribes to (issue 26, "Also").

DDS matches a subscription only with publishers of its own type: a simulator publishing, say,
a PoseStamped on ``platform/odom`` reaches nothing, and the node would only wait. A
:class:`TypeWatch` looks at the publishers of each subscribed topic (rclpy's
``get_publishers_info_by_topic``) when asked (the node: with each /diagnostics report) and
warns once per topic and type. A publisher whose node the graph does not know yet (rclpy's
``_NODE_NAME_UNKNOWN_``: DDS discovers an endpoint before its participant's ROS node names) is
warned about once it is named, or after :data:`UNNAMED_CHECKS` checks without a name.
"""
from __future__ import annotations

from typing import Callable

from .bag import type_name


UNKNOWN = "_NODE_NAME_UNKNOWN_"
#: checks (the node: seconds) a foreign publisher may stay unnamed before it is warned about
UNNAMED_CHECKS = 3


def foreign(infos, expected: str) -> list[tuple[str, str]]:
    """(type, node) of the publishers in ``infos`` (rclpy TopicEndpointInfo) whose type is not
    ``expected`` ('pkg/msg/Type')."""
    out = []
    for info in infos:
        if info.topic_type != expected:
            ns = info.node_namespace.rstrip("/")
            out.append((info.topic_type, f"{ns}/{info.node_name}"))
    return out


class TypeWatch:
    """The subscribed ``topics`` ({topic: message class}) of ``node``; :meth:`check` warns
    (``warn``) once per topic and foreign type."""

    def __init__(self, node, topics: dict, warn: Callable[[str], None]):
        self.node, self.warn = node, warn
        self.topics = {t: type_name(cls) for t, cls in topics.items()}
        self.seen: set[tuple[str, str]] = set()
        self.unnamed: dict[tuple[str, str], int] = {}    # checks seen without a node name

    def check(self) -> None:
        for topic, expected in self.topics.items():
            for typ, who in foreign(self.node.get_publishers_info_by_topic(topic), expected):
                if (topic, typ) in self.seen:
                    continue
                if who.endswith(UNKNOWN):
                    n = self.unnamed[(topic, typ)] = self.unnamed.get((topic, typ), 0) + 1
                    if n < UNNAMED_CHECKS:
                        continue            # named at a later check, most likely
                    who = "(a node whose name the ROS graph does not give)"
                self.seen.add((topic, typ))
                self.warn(f"topic {topic}: publisher {who} sends {typ}, but this node takes "
                          f"{expected} there; DDS does not match them, so none of its messages "
                          "arrives (logged once)")
