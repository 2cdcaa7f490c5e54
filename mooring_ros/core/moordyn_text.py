"""The text layer of the MoorDyn input-file reader: sections, comments, numbers with the
file's line numbers, and the one error class (:class:`MoorDynFileError`, naming the line)."""
from __future__ import annotations

import re

from . import schema
from .schema import ConfigError

COMMENT = re.compile(r"[!#%]")
SECTIONS = (  # (key phrases, section id); the first match wins, so LINE TYPES precedes LINES
    (("LINE TYPE", "LINE DICTIONARY", "LINE PROP TYPE"), "line_types"),
    (("ROD TYPE", "ROD DICTIONARY"), "rod_types"),
    (("BODIES", "BODY LIST", "BODY PROPERTIES"), "bodies"),
    (("RODS", "ROD LIST", "ROD PROPERTIES"), "rods"),
    (("POINTS", "POINT LIST", "POINT PROPERTIES", "CONNECTION", "NODE PROPERTIES", "NODES"),
     "points"),
    (("LINES", "LINE LIST", "LINE PROPERTIES"), "lines"),
    (("FAILURE",), "failure"),
    (("OPTIONS",), "options"),
    (("OUTPUT",), "outputs"),
    (("CONTROL",), "control"),
    (("EXTERNAL LOAD",), "external"),
)


class MoorDynFileError(ConfigError):
    """A MoorDyn input file has a malformed or unsupported entry (the message names the line)."""


def _section_of(line: str) -> str | None:
    u = line.upper()
    for keys, sid in SECTIONS:
        if any(k in u for k in keys):
            return sid
    return "unknown"


class _Reader:
    def __init__(self, text: str, source: str):
        self.source = source
        self.lines = text.splitlines()
        self.warnings: list[str] = []

    def err(self, n: int, msg: str) -> MoorDynFileError:
        return MoorDynFileError(f"{self.source}:{n}: {msg}")

    def warn(self, n: int, msg: str) -> None:
        self.warnings.append(f"{self.source}:{n}: {msg}")

    def sections(self):
        """Yield (section id, header line number, header text, [(line number, text)])."""
        current = None
        for i, raw in enumerate(self.lines, start=1):
            if "---" in raw and re.search(r"[A-Za-z]", raw):
                if current:
                    yield current
                current = (_section_of(raw), i, raw.strip(), [])
                continue
            if current is not None:
                current[3].append((i, raw))
        if current:
            yield current


def _num(r: _Reader, n: int, text: str, what: str, *, positive=False, nonneg=False) -> float:
    """A number of line ``n`` (:func:`mooring_ros.core.schema.number`, named by the line)."""
    if "|" in text:
        try:
            float(text)
        except ValueError:
            raise r.err(n, f"{what} {text!r}: bar-separated (nonlinear or viscoelastic) values "
                           "are not supported") from None
    return schema.number(text, f"{r.source}:{n}: {what}", positive=positive, nonneg=nonneg,
                         error=MoorDynFileError)


def _int(r: _Reader, n: int, text: str, what: str) -> int:
    return schema.integer(text, f"{r.source}:{n}: {what}", text=True, error=MoorDynFileError)


def _rows(r: _Reader, body, header_lines: int):
    """Data rows of a table section: skip the column-name and units lines, strip comments."""
    out = []
    names = []
    skipped = 0
    for n, raw in body:
        if skipped < header_lines:
            if raw.strip():
                if skipped == 0:
                    names = raw.split()
                skipped += 1
            continue
        text = COMMENT.split(raw, 1)[0].strip()
        if text:
            out.append((n, text.split()))
    return names, out
