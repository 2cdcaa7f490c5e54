"""YAML that keeps its line numbers: a safe loader whose mappings and lists remember the line of
each value, that refuses a key given twice, and that turns an error about a field of the
parsed data into one that names the file's line.

:func:`load` parses (a duplicate key or a syntax error: ``FILE:LINE: ...``); :func:`line_of`
finds the line of a field path such as ``lines[0].anchor[2]`` in what it returned.
"""
from __future__ import annotations

import re
from typing import Any

import yaml

from .schema import ConfigError


class Mapping(dict):
    """A YAML mapping; ``lines[key]`` is the line (1-based) of the key's value."""
    lines: dict


class Sequence(list):
    """A YAML list; ``lines[i]`` is the line of item i."""
    lines: list


class DuplicateKey(ConfigError):
    def __init__(self, key, line: int, first: int):
        super().__init__(f"{line}: duplicate key {key!r} (first given on line {first}); "
                         "give each key once")
        self.line = line


class _Loader(yaml.SafeLoader):
    pass


def _mapping(loader: _Loader, node: yaml.MappingNode):
    data = Mapping()
    data.lines = {}
    yield data
    seen: dict = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        key = loader.construct_object(key_node, deep=True)
        try:
            first = seen.get(key)
        except TypeError:           # an unhashable key: the constructor says so
            continue
        if first is not None:
            raise DuplicateKey(key, key_node.start_mark.line + 1, first)
        seen[key] = key_node.start_mark.line + 1
    data.update(loader.construct_mapping(node, deep=True))
    for key_node, value_node in node.value:
        try:
            data.lines[loader.construct_object(key_node, deep=True)] = (
                value_node.start_mark.line + 1)
        except TypeError:
            pass


def _sequence(loader: _Loader, node: yaml.SequenceNode):
    data = Sequence()
    data.lines = [v.start_mark.line + 1 for v in node.value]
    yield data
    data.extend(loader.construct_sequence(node, deep=True))


_Loader.add_constructor("tag:yaml.org,2002:map", _mapping)
_Loader.add_constructor("tag:yaml.org,2002:seq", _sequence)


class YamlError(ConfigError):
    """The text is not valid YAML, or gives a key twice (``line``: where)."""

    def __init__(self, message: str, line: int | None):
        super().__init__(message)
        self.line = line


def load(text: str) -> Any:
    """The YAML document ``text`` (mappings :class:`Mapping`, lists :class:`Sequence`); a
    syntax error or a duplicate key raises :class:`YamlError` with the line."""
    try:
        return yaml.load(text, Loader=_Loader)
    except DuplicateKey as exc:
        raise YamlError(str(exc).split(": ", 1)[1], exc.line) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        line = None if mark is None else mark.line + 1
        parts = (getattr(exc, "context", None), getattr(exc, "problem", None))
        what = " ".join(str(x) for x in parts if x) or str(exc)
        raise YamlError(what, line) from None


_PART = re.compile(r"\[(\d+)\]|\.?([^.\[\]]+)")


def line_of(data: Any, field: str) -> int | None:
    """The line of the deepest part of ``field`` (``a.b[2].c``) found in ``data``, or None."""
    line = None
    node = data
    for index, key in _PART.findall(field):
        k: Any = int(index) if index else key
        lines = getattr(node, "lines", None)
        try:
            if isinstance(node, Sequence) and isinstance(k, int) and k < len(node):
                line, node = lines[k], node[k]
            elif isinstance(node, Mapping) and k in node:
                line, node = lines.get(k, line), node[k]
            else:
                break
        except (TypeError, KeyError, IndexError):
            break
    return line
