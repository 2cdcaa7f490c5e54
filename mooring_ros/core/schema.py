"""The checks every user input goes through: one error base class and one set of validators.

Every error that is the user's to fix (a config, a MoorDyn file, a load-case table, a node
parameter, a command-line option, a motion file, a bag, a diverging run of that input)
subclasses :class:`MooringInputError`, so a caller reports them all with one ``except``
(the command line: exit 2 and ``mooring_ros: error: MESSAGE``). Each error class also keeps its
builtin base (``ValueError``, ``OSError``, ``RuntimeError``), so older ``except`` clauses still
catch what they caught.

The validators below are the one rule for numbers, integers, booleans, vectors, choices and
mappings of the YAML configs, the MoorDyn files, the load-case tables, the node parameters and
the command line. Each takes the value, the ``field`` that names it in the message (a config
path ``lines[0].length``, ``oc4.dat:19: line 1 NumSegs``, ``parameter rate``, ``--dt``) and the
error class to raise; the message is always ``FIELD: REASON, got VALUE`` with the value as
given (its ``repr``), and the raised error carries ``field``, ``value`` and ``reason``.
"""
from __future__ import annotations

import math
from typing import Any


class MooringInputError(Exception):
    """Base of every error in the user's input (the message names the field and the value)."""


class ConfigError(MooringInputError, ValueError):
    """A configuration field is missing, unknown or out of range."""


class UsageError(MooringInputError, ValueError):
    """A command-line option or a call's argument has a bad value (the message names it)."""


REQUIRED = object()       # a mapping key without a default (see :func:`take`)


def fail(error: type[Exception], field: str, reason: str, value: Any = ...) -> Exception:
    """``error("FIELD: REASON, got VALUE")`` (without ``, got`` if ``value`` is left out)."""
    got = "" if value is ... else f", got {value!r}"
    exc = error(f"{field}: {reason}{got}")
    exc.field, exc.value, exc.reason = field, value, f"{reason}{got}"
    return exc


def number(value: Any, field: str, *, positive: bool = False, nonneg: bool = False,
           minimum: float | None = None, maximum: float | None = None, text: bool = True,
           unit: str = "", error: type[Exception] = ConfigError) -> float:
    """``value`` as a finite float. ``text``: a string that reads as a number is accepted
    (PyYAML reads 3.4e5, without a dot, as a string; MoorDyn files and the command line are
    text); a bool never is. ``positive``: > 0; ``nonneg``: >= 0; ``minimum``, ``maximum``:
    the closed range (both given: ``must be between LO and HI UNIT``)."""
    v = value
    if isinstance(v, str) and text:
        try:
            v = float(v)
        except ValueError:
            raise fail(error, field, "expected a number", value) from None
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise fail(error, field, "expected a number", value)
    v = float(v)
    if not math.isfinite(v):
        raise fail(error, field, "must be finite", value)
    if positive and v <= 0.0:
        raise fail(error, field, "must be > 0", value)
    if nonneg and v < 0.0:
        raise fail(error, field, "must be >= 0", value)
    if minimum is not None and maximum is not None and not minimum <= v <= maximum:
        raise fail(error, field, f"must be between {minimum:g} and {maximum:g}"
                   + (f" {unit}" if unit else ""), value)
    if minimum is not None and v < minimum:
        raise fail(error, field, f"must be >= {minimum:g}" + (f" {unit}" if unit else ""), value)
    if maximum is not None and v > maximum:
        raise fail(error, field, f"must be <= {maximum:g}" + (f" {unit}" if unit else ""), value)
    return v


def integer(value: Any, field: str, *, minimum: int | None = None, maximum: int | None = None,
            text: bool = False, error: type[Exception] = ConfigError) -> int:
    """``value`` as an int (never a bool, never 2.5 or 2.0); ``text``: a string of digits is
    accepted; ``minimum``, ``maximum``: the closed range (named in the message)."""
    reason = "expected an integer" + ("" if minimum is None else f" >= {minimum}")
    v = value
    if isinstance(v, str) and text:
        try:
            v = int(v)
        except ValueError:
            raise fail(error, field, reason, value) from None
    if isinstance(v, bool) or not isinstance(v, int) or (minimum is not None and v < minimum):
        raise fail(error, field, reason, value)
    if maximum is not None and v > maximum:
        raise fail(error, field, f"expected an integer <= {maximum}", value)
    return int(v)


def row(text: str, field: str, *, n: int | None = None, reason: str = "expected numbers",
        error: type[Exception] = ConfigError) -> list[float]:
    """A whitespace-separated line of a text table as finite floats (``n`` of them if given);
    else ``FIELD: REASON, got TEXT``."""
    try:
        vals = [float(v) for v in text.split()]
    except ValueError:
        vals = []
    if not vals or not all(math.isfinite(v) for v in vals) or (n is not None and len(vals) != n):
        raise fail(error, field, reason, text)
    return vals


def boolean(value: Any, field: str, *, error: type[Exception] = ConfigError) -> bool:
    """Only true or false: a string such as "false" is refused, never read as true."""
    if not isinstance(value, bool):
        raise fail(error, field, "expected true or false", value)
    return value


def vector(value: Any, field: str, n: int = 3, *, bound: float | tuple | None = None,
           unit: str | tuple = "", error: type[Exception] = ConfigError) -> tuple[float, ...]:
    """A list of ``n`` numbers (each checked by :func:`number` as ``FIELD[i]``); ``bound``:
    each within [-bound, bound] (a tuple: one bound, and ``unit``, per element)."""
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise fail(error, field, f"expected a list of {n} numbers", value)
    bounds = bound if isinstance(bound, tuple) else (bound,) * n
    units = unit if isinstance(unit, tuple) else (unit,) * n
    return tuple(number(v, f"{field}[{i}]", error=error, unit=u,
                        minimum=None if b is None else -b, maximum=b)
                 for i, (v, b, u) in enumerate(zip(value, bounds, units)))


def choice(value: Any, field: str, choices: tuple, *,
           error: type[Exception] = ConfigError) -> Any:
    """``value`` if it is one of ``choices``."""
    if value not in choices:
        raise fail(error, field, f"must be one of {', '.join(map(str, choices))}", value)
    return value


def take(d: Any, field: str, allowed: dict[str, Any], *,
         error: type[Exception] = ConfigError) -> dict[str, Any]:
    """Check that ``d`` is a mapping with only ``allowed`` keys; return it completed with the
    defaults of ``allowed`` (:data:`REQUIRED`: the key must be given)."""
    if not isinstance(d, dict):
        raise fail(error, field, "expected a mapping", d)
    unknown = sorted(set(d) - set(allowed))
    if unknown:
        raise error(f"{field}.{unknown[0]}: unknown key (allowed: {', '.join(allowed)})")
    out = {}
    for key, default in allowed.items():
        if key in d:
            out[key] = d[key]
        elif default is REQUIRED:
            raise error(f"{field}.{key}: required field is missing")
        else:
            out[key] = default
    return out
