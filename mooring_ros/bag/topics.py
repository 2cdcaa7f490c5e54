"""Which topics of a bag hold the platform motion (``replay``, load cases from a bag)."""
from __future__ import annotations

from .errors import BagError
from .reader import topics_of

MOTION_TYPES = ("nav_msgs/msg/Odometry", "geometry_msgs/msg/PoseStamped")


def pick_topics(bag, topic: str | None, exclude=()) -> tuple[str, str, str | None]:
    """(motion topic, its type, twist topic or None); ``exclude``: topics not to pick by
    default (the inputs of the bodies after the first)."""
    topics = {t: ty for t, ty in topics_of(bag).items() if topic or t not in exclude}
    if topic:
        if topic not in topics:
            raise BagError(f"--topic: {topic!r} is not in the bag (topics: "
                           f"{', '.join(sorted(topics))})")
        typ = topics[topic]
        if typ not in MOTION_TYPES:
            raise BagError(f"--topic: {topic!r} is {typ}, not Odometry or PoseStamped")
    else:
        # (not the node's outputs: the free bodies' /mooring/bodies/<body>/odom)
        cands = [(t, ty) for t, ty in sorted(topics.items())
                 if ty in MOTION_TYPES and not t.startswith("/mooring/")]
        if not cands:
            raise BagError(f"bag: no Odometry or PoseStamped topic in {str(bag)!r}")
        # the node's own first-body input (/platform/...) first, then by type
        cands.sort(key=lambda c: (MOTION_TYPES.index(c[1]), not c[0].startswith("/platform/")))
        topic, typ = cands[0]
    twist = None
    if typ == "geometry_msgs/msg/PoseStamped":
        base = topic.rsplit("/", 1)[0]
        for t, ty in topics.items():
            if ty == "geometry_msgs/msg/TwistStamped" and t.rsplit("/", 1)[0] == base:
                twist = t
    return topic, typ, twist
