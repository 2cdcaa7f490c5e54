"""Node parameters: declared with their defaults, checked by type, described for ``--help``.

A parameter table is ``{name: (default, description)}``. The default fixes the kind of value:
an integer where a float is expected is accepted (``rate:=50``), anything else of the wrong type
(``rate:=abc``, ``publish_every:=1.5``) and every non-finite number (``rate:=inf``, ``dt:=nan``)
is a :class:`ParameterError` that names the parameter and the value (exit code 2 at start-up).
"""
from __future__ import annotations

import textwrap

from ..core import schema
from ..core.schema import MooringInputError


class ParameterError(MooringInputError, ValueError):
    """A node parameter has a bad value."""


def _number(name: str, value, integer: bool):
    """A number parameter (:mod:`mooring_ros.core.schema`'s rule; a string is not a number)."""
    if integer:
        return schema.integer(value, f"parameter {name}", error=ParameterError)
    return schema.number(value, f"parameter {name}", text=False, error=ParameterError)


def coerce(name: str, value, default):
    """``value`` as the kind of ``default`` (see the module doc), or :class:`ParameterError`."""
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ParameterError(f"parameter {name}: must be true or false, got {value!r}")
        return value
    if isinstance(default, (int, float)):
        return _number(name, value, isinstance(default, int))
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ParameterError(f"parameter {name}: must be a string, got {value!r}")
        return value
    if isinstance(default, (list, tuple)):
        if not isinstance(value, (list, tuple)):
            raise ParameterError(f"parameter {name}: must be a list, got {value!r}")
        item = default[0] if default else ""
        return [coerce(f"{name}[{i}]", v, item) for i, v in enumerate(value)]
    return value


def coerce_all(specs: dict, values: dict) -> dict:
    """Every parameter of ``specs`` from ``values`` (missing ones take their default)."""
    out = dict(values)
    for name, (default, _) in specs.items():
        out[name] = coerce(name, values.get(name, default), default)
    return out


def declare(node, specs: dict) -> dict:
    """Declare the parameters of ``specs`` on an rclpy node (any type accepted by rclpy, so that
    a wrong type is our error message, not rclpy's traceback) and return them checked."""
    from rcl_interfaces.msg import ParameterDescriptor
    for name, (default, desc) in specs.items():
        node.declare_parameter(name, default,
                               ParameterDescriptor(description=desc, dynamic_typing=True))
    return coerce_all(specs, {name: node.get_parameter(name).value for name in specs})


def format_value(value) -> str:
    if value is None:
        return "unset"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    return repr(value)


def help_text(prog: str, summary: str, specs: dict, topics: list[tuple[str, str, str]],
              notes: str = "") -> str:
    """``--help`` of a node: usage, every parameter with its default, the topics."""
    lines = [f"usage: {prog} [-h] [--ros-args [-p NAME:=VALUE]... [--params-file FILE]]", ""]
    lines += textwrap.wrap(summary, 96)
    lines += ["", "parameters (-p NAME:=VALUE; default in brackets):"]
    for name, (default, desc) in specs.items():
        lines.append(f"  {name} [{format_value(default)}]")
        lines += textwrap.wrap(desc, 92, initial_indent=" " * 6, subsequent_indent=" " * 6)
    lines += ["", "topics and services:"]
    width = max(len(t) for _, t, _ in topics)
    for direction, topic, typ in topics:
        lines.append(f"  {direction:<8} {topic:<{width}}  {typ}")
    if notes:
        lines += [""] + textwrap.wrap(notes, 96)
    return "\n".join(lines) + "\n"
