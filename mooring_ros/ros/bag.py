"""rclpy's side of the bag layer (:mod:`mooring_ros.bag`): its message classes, their
serialization and their schemas.

The ROS layer writes rclpy messages serialised by rclpy (faster than the rclpy-free codec, and
the same bytes as on the wire) with schemas generated from the message classes' introspection
(the PyPI ROS wheels ship no .msg files), which also cover types the bag layer does not ship
(``mooring_recorder`` records any topic); it reads a bag into rclpy messages where they are
published again or re-serialised (replay).
"""
from __future__ import annotations

import importlib

from rclpy.serialization import deserialize_message, serialize_message

from ..bag import BagError, BagWriter
from ..bag import read_messages as _read

_PRIMITIVES = {"boolean": "bool", "octet": "byte", "double": "float64", "float": "float32",
               "char": "uint8", "wchar": "uint16"}


def type_name(cls) -> str:
    """'geometry_msgs/msg/WrenchStamped' of a message class or instance."""
    cls = cls if isinstance(cls, type) else type(cls)
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


def msg_class(name: str):
    """The rclpy message class of 'pkg/msg/Type' (or 'pkg/Type')."""
    parts = name.split("/")
    pkg, typ = parts[0], parts[-1]
    try:
        return getattr(importlib.import_module(f"{pkg}.msg"), typ)
    except (ImportError, AttributeError) as exc:
        raise BagError(f"unknown message type {name!r}") from exc


def _field_type(t: str) -> tuple[str, str | None]:
    """IDL-ish field type -> (ros2msg type text, nested 'pkg/Type' or None)."""
    suffix = ""
    if t.startswith("sequence<"):
        inner = t[len("sequence<"):-1]
        if "," in inner:
            inner, bound = [s.strip() for s in inner.split(",")]
            suffix = f"[<={bound}]"
        else:
            suffix = "[]"
        t = inner
    elif t.endswith("]") and "[" in t:
        t, n = t[:-1].split("[")
        suffix = f"[{n}]"
    if t.startswith("string<"):
        return f"string<={t[7:-1]}{suffix}", None
    if "/" in t:
        return t + suffix, t
    return _PRIMITIVES.get(t, t) + suffix, None


def msgdef(cls) -> str:
    """ros2msg schema text: the type's fields, then every nested type under 'MSG: pkg/Type'."""
    def fields(c):
        lines, deps = [], []
        for name, t in c.get_fields_and_field_types().items():
            text, nested = _field_type(t)
            lines.append(f"{text} {name}")
            if nested:
                deps.append(nested)
        return "\n".join(lines), deps

    main, todo = fields(cls)
    seen, parts = set(), [main]
    while todo:
        dep = todo.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text, more = fields(msg_class(dep))
        parts.append("=" * 80 + f"\nMSG: {dep}\n{text}")
        todo.extend(more)
    return "\n".join(parts) + "\n"


def schema_of(typ: str) -> str:
    """The ros2msg schema text of 'pkg/msg/Type' from its rclpy class."""
    return msgdef(msg_class(typ))


class RosBagWriter(BagWriter):
    """A :class:`~mooring_ros.bag.BagWriter` of rclpy messages (serialised by rclpy)."""

    def __init__(self, path, **kwargs):
        kwargs.setdefault("schema_of", schema_of)
        super().__init__(path, **kwargs)

    def write(self, topic: str, msg, t_ns: int, typ: str | None = None) -> None:
        self.write_raw(topic, typ or type_name(msg), serialize_message(msg), t_ns)


_classes: dict = {}


def decode(typ: str, text: str, data: bytes):
    """The rclpy message of type ``typ`` in CDR ``data`` (a ``decode`` of
    :func:`mooring_ros.bag.read_messages`; the schema ``text`` is the class's own)."""
    cls = _classes.get(typ)
    if cls is None:
        cls = _classes[typ] = msg_class(typ)
    return deserialize_message(data, cls)


def read_messages(bag, topics=None, **kwargs):
    """:func:`mooring_ros.bag.read_messages` into rclpy messages (to publish or re-serialise)."""
    return _read(bag, topics, decode=decode, **kwargs)
