"""The one reader of the small numeric CSV tables the package takes (motions, RAOs, wave
records, external forces): a header line of column names, then rows of finite numbers whose
first column (time, frequency) strictly increases.

Every error names what the table is for (``what``: the flag or config key), the file, the line,
and, where it is about one value, the column and the value. Each caller raises its own error
class (``error``) and adds its own checks on the array it gets.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .schema import MooringInputError


class TableError(MooringInputError, ValueError):
    """A table that does not read (the default ``error`` of :func:`read_table`)."""


def read_table(path: str | Path, columns: tuple[str, ...] | list[str], what: str, *,
               error: type[Exception] = TableError, min_rows: int = 1, about: str = "",
               with_lines: bool = False):
    """The data rows of the UTF-8 CSV ``path`` with header ``columns`` as a float array
    (rows x columns); with ``with_lines`` also the file line number of each row, for the
    caller's own checks. Blank lines are skipped. ``about`` (optional) says in the messages
    what the file is for beyond ``what`` (a body, a coupled point)."""
    columns = tuple(columns)
    p = Path(path)
    name = f"{str(p)!r}" + (f" ({about})" if about else "")
    expect = ",".join(columns)

    def fail(message: str) -> Exception:
        return error(f"{what}: {name}: {message}")
    try:
        with p.open(newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            rows = [(reader.line_num, row) for row in reader]
    except OSError as exc:
        raise error(f"{what}: cannot read {name}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise fail(f"is not a UTF-8 text file (byte 0x{exc.object[exc.start]:02x} at offset "
                   f"{exc.start}); expected a CSV with header {expect}") from None
    except csv.Error as exc:
        raise fail(f"is not a readable CSV: {exc}") from None
    rows = [(n, row) for n, row in rows if row and (len(row) > 1 or row[0].strip())]
    if not rows:
        raise fail(f"the file is empty; expected a CSV with header {expect}")
    n0, head = rows[0]
    header = tuple(h.strip() for h in head)
    if header != columns:
        missing = [c for c in columns if c not in header]
        extra = [c for c in header if c not in columns]
        why = (f"column {missing[0]!r} is missing" if missing else
               f"column {extra[0]!r} is not one of them" if extra else "the order differs")
        raise fail(f"line {n0}: header must be {expect}, got {','.join(header)} ({why})")
    data: list[list[float]] = []
    lines: list[int] = []
    prev = None
    for n, row in rows[1:]:
        if len(row) != len(columns):
            raise fail(f"line {n}: expected {len(columns)} values ({expect}), got {len(row)}")
        vals = []
        for col, v in zip(columns, row):
            try:
                x = float(v)
            except ValueError:
                raise fail(f"line {n}: column {col}: not a number: {v.strip()!r}") from None
            if not math.isfinite(x):
                raise fail(f"line {n}: column {col}: must be finite, got {v.strip()!r}")
            vals.append(x)
        if prev is not None and not vals[0] > prev[1]:
            raise fail(f"line {n}: column {columns[0]}: {vals[0]!r} does not increase (after "
                       f"{prev[1]!r} on line {prev[0]})")
        prev = (n, vals[0])
        data.append(vals)
        lines.append(n)
    if len(data) < min_rows:
        raise fail(f"needs at least {min_rows} data row{'s' if min_rows > 1 else ''}, got "
                   f"{len(data)}")
    a = np.array(data, dtype=float).reshape(len(data), len(columns))
    return (a, np.array(lines, dtype=int)) if with_lines else a
