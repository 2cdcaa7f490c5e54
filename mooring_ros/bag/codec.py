"""CDR encoding and decoding of ROS 2 messages without rclpy (``mcap-ros2-support``).

A message is encoded and decoded by its ``ros2msg`` schema text: the bag's own schema record
when reading (any type a bag carries), and for writing the definitions in ``schemas.json``
(the types mooring_ros writes: its inputs, outputs, /diagnostics and /clock). Those texts are
what rclpy's introspection gives (``mooring_ros.ros.bag.msgdef``; test_bags checks they still
are), so a bag written here carries the same schemas as one written through rclpy.

Decoded messages have the attribute access of rclpy's (``m.header.stamp.sec``,
``m.wrench.force.x``, ``m.layout.dim[0].label``); their arrays are lists, a ``uint8[]`` is
``bytes``. Encoding takes any object with those attributes (or dicts), an rclpy message
included.
"""
from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
import numpy as np

from mcap_ros2._dynamic import generate_dynamic, serialize_dynamic

from .errors import BagError

_SCHEMAS = Path(__file__).with_name("schemas.json")


@lru_cache(maxsize=None)
def schemas() -> dict[str, str]:
    """{'pkg/msg/Type': ros2msg schema text} of the types shipped here."""
    return json.loads(_SCHEMAS.read_text())


def schema(typ: str) -> str:
    """The ros2msg schema text of ``typ`` ('pkg/msg/Type'); BagError for a type not shipped."""
    try:
        return schemas()[full_name(typ)]
    except KeyError:
        raise BagError(f"unknown message type {typ!r} (the types this bag layer writes "
                       f"without rclpy: {', '.join(sorted(schemas()))})") from None


def full_name(typ: str) -> str:
    """'pkg/msg/Type' of 'pkg/msg/Type' or 'pkg/Type'."""
    parts = typ.split("/")
    return f"{parts[0]}/msg/{parts[-1]}"


def type_name(msg) -> str:
    """'geometry_msgs/msg/WrenchStamped' of a message (rclpy's, or one decoded here) or class."""
    cls = msg if isinstance(msg, type) else type(msg)
    t = getattr(cls, "_type", None)          # decoded here: 'pkg/Type'
    if isinstance(t, str) and "/" in t:
        return full_name(t)
    return f"{cls.__module__.split('.')[0]}/msg/{cls.__name__}"


@lru_cache(maxsize=64)
def _decoder(typ: str, text: str):
    return generate_dynamic(typ, text)[typ]


@lru_cache(maxsize=64)
def _encoder(typ: str, text: str):
    return serialize_dynamic(typ, text)[typ]


def decode(typ: str, text: str, data: bytes):
    """The message of type ``typ`` (schema ``text``) in CDR ``data``."""
    return _decoder(typ, text)(data)


def encode(typ: str, msg, text: str | None = None) -> bytes:
    """CDR bytes of ``msg`` as type ``typ`` (schema ``text``, default the shipped one)."""
    return _encoder(typ, text if text is not None else schema(typ))(_plain(msg))


def _plain(v):
    """An rclpy message as the encoder takes it: its numpy arrays as lists."""
    if hasattr(v, "get_fields_and_field_types"):
        return {k: _plain(getattr(v, k)) for k in v.get_fields_and_field_types()}
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, list) and v and hasattr(v[0], "get_fields_and_field_types"):
        return [_plain(x) for x in v]
    return v


def message(typ: str, **fields):
    """A message of ``typ`` with every field at zero / empty (as decoded from the encoding of
    an empty one: a decoded message's class), then ``fields`` set; for writing bags and for
    tests without rclpy. (The shipped schemas carry no default values: a Quaternion's w is 0.)"""
    text = schema(typ)
    msg = decode(full_name(typ), text, encode(typ, {}, text))
    for k, v in fields.items():
        setattr(msg, k, v)
    return msg
