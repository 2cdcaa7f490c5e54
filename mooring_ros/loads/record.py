"""Line-end tension records read from a ``simulate`` CSV or a bag (``/mooring/tensions``).

A record holds the time and, per line end ``<line>.<end>`` (end: ``fairlead`` or ``anchor``),
the tension series in N.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..core.schema import MooringInputError

ENDS = ("fairlead", "anchor")
TENSIONS_TOPIC = "/mooring/tensions"


class RecordError(MooringInputError, ValueError):
    """A results file cannot be read as tension records."""


@dataclass
class Record:
    t: np.ndarray
    series: dict[str, np.ndarray]          # "<line>.<end>" -> tension (N)
    source: str = ""
    config_text: bytes | None = field(default=None, repr=False)

    @property
    def duration(self) -> float:
        return float(self.t[-1] - self.t[0]) if len(self.t) > 1 else 0.0

    def skipped(self, skip: float) -> "Record":
        """The record without its first ``skip`` seconds (a start transient)."""
        if not (skip >= 0.0 and math.isfinite(skip)):
            raise RecordError(f"--skip: must be >= 0 s, got {skip!r}")
        keep = self.t >= self.t[0] + skip - 1e-9
        if np.count_nonzero(keep) < 2:
            raise RecordError(f"--skip: {skip:g} s leaves fewer than two samples of "
                              f"{self.source or 'the record'} ({self.duration:g} s long)")
        return Record(self.t[keep], {k: v[keep] for k, v in self.series.items()}, self.source,
                      self.config_text)


def from_table(header: list[str], data: np.ndarray, source: str = "") -> Record:
    """A record from the columns of ``simulate`` (``time``, ``<line>.<end>_tension``...)."""
    if not header or header[0] != "time":
        raise RecordError(f"{source or 'results'}: the first column must be 'time', got "
                          f"{header[0] if header else 'nothing'!r}")
    data = np.atleast_2d(np.asarray(data, dtype=float))
    series = {}
    for i, name in enumerate(header):
        for end in ENDS:
            suffix = f".{end}_tension"
            if name.endswith(suffix):
                series[name[:-len(suffix)] + "." + end] = data[:, i]
    if not series:
        raise RecordError(f"{source or 'results'}: no '<line>.fairlead_tension' or "
                          "'<line>.anchor_tension' column")
    if len(data) < 2:
        raise RecordError(f"{source or 'results'}: needs at least two rows, got {len(data)}")
    t = data[:, 0]
    if np.any(np.diff(t) <= 0.0):
        k = int(np.argmax(np.diff(t) <= 0.0))
        raise RecordError(f"{source or 'results'}: time must increase; row {k + 3} has "
                          f"time {t[k + 1]!r} after {t[k]!r}")
    return Record(t, series, source)


def read_table(path: str | Path, what: str = "RESULTS") -> tuple[list[str], np.ndarray]:
    """(header, data) of a CSV of numbers; ``what`` names the argument in the errors."""
    p = Path(path)
    try:
        with p.open(newline="") as f:
            rows = [r for r in csv.reader(f) if r]
    except OSError as exc:
        raise RecordError(f"{what}: cannot read {str(p)!r}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise RecordError(f"{what}: {str(p)!r} is not a text CSV") from None
    if not rows:
        raise RecordError(f"{what}: {str(p)!r} is empty")
    header = [h.strip() for h in rows[0]]
    data = []
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise RecordError(f"{what}: {p.name} line {n}: expected {len(header)} values, got "
                              f"{len(row)}")
        try:
            data.append([float(v) for v in row])
        except ValueError:
            raise RecordError(f"{what}: {p.name} line {n}: not a number in "
                              f"{','.join(row)}") from None
    if header[0] != "time":
        raise RecordError(f"{what}: {p.name}: the first column must be 'time', got "
                          f"{header[0]!r}")
    return header, np.array(data).reshape(-1, len(header))


def read_csv(path: str | Path) -> Record:
    header, data = read_table(path)
    return from_table(header, data, Path(path).name)


def read_bag(path: str | Path, topic: str = TENSIONS_TOPIC) -> Record:
    """Tensions from a bag's ``mooring/tensions`` (std_msgs/Float64MultiArray, layout
    ``line:<names>`` x ``end:fairlead,anchor``) at their log times."""
    from ..bag import read_attachment, read_messages, topics_of
    topics = topics_of(path)
    if topic not in topics:
        raise RecordError(f"RESULTS: bag {str(path)!r} has no {topic} topic (topics: "
                          f"{', '.join(sorted(topics))}); replay it with --output first")
    names, t, rows = None, [], []
    for _tp, _ty, t_ns, msg in read_messages(path, [topic]):
        label = msg.layout.dim[0].label if msg.layout.dim else ""
        if not label.startswith("line:"):
            raise RecordError(f"RESULTS: {topic} in {str(path)!r}: unexpected layout {label!r}")
        names = label[5:].split(",")
        if len(msg.data) != 2 * len(names):
            continue
        t.append(t_ns * 1e-9)
        rows.append(list(msg.data))
    if names is None or len(t) < 2:
        raise RecordError(f"RESULTS: bag {str(path)!r} has fewer than two {topic} messages")
    a = np.array(rows)
    series = {}
    for j, n in enumerate(names):
        series[f"{n}.fairlead"] = a[:, 2 * j]
        series[f"{n}.anchor"] = a[:, 2 * j + 1]
    t = np.array(t)
    keep = np.concatenate([[True], np.diff(t) > 0.0])     # repeated stamps: keep the first
    rec = Record(t[keep], {k: v[keep] for k, v in series.items()}, Path(path).name,
                 read_attachment(path, "mooring_config.yaml"))
    return rec


def read(path: str | Path) -> Record:
    """A ``simulate`` CSV, or a bag directory / .mcap file."""
    p = Path(path)
    if p.is_dir() or p.suffix == ".mcap":
        if not p.exists():
            raise RecordError(f"RESULTS: {str(p)!r} does not exist")
        return read_bag(p)
    return read_csv(p)
