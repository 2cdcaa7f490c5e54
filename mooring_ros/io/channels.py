"""MoorDyn's OUTPUTS channels under MoorDyn's names (``mooring_ros simulate --channels``).

Lines and points are numbered as in MoorDyn (their order in the config: for an imported file,
MoorDyn's IDs; bodies likewise). Supported channels (case-insensitive):

- ``FAIRTEN<n>``, ``ANCHTEN<n>``, ``LINE<n>TENB``, ``LINE<n>TENA``: axial tension of line n's
  end-B / end-A segment (N), MoorDyn's definition;
- ``LINE<n>N<m>P{X,Y,Z}``: position of node m of line n (m);
- ``LINE<n>N<m>TEN`` (or ``T``): mean tension of the segments either side of node m (N), the
  end segment's at an end;
- ``POINT<n>P{X,Y,Z}`` (or ``CON<n>...``): position of point n (m);
- ``BODY<n>F{X,Y,Z}``, ``BODY<n>M{X,Y,Z}``: force (N) and moment about its reference point (N m)
  of the lines on body n, world axes.

Anything else is refused at start with the channel's name.
"""
from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np

from ..core.system import MooringSystem, Outputs
from ..core.schema import MooringInputError

AXES = {"X": 0, "Y": 1, "Z": 2}


class ChannelError(MooringInputError, ValueError):
    """A requested output channel is unknown or out of range."""


def _index(kind: str, n: int, count: int, name: str) -> int:
    if not 1 <= n <= count:
        raise ChannelError(f"--channels: {name}: there is no {kind} {n} (1..{count})")
    return n - 1


def channel(name: str, system: MooringSystem):
    """A function ``Outputs -> float`` for the MoorDyn channel ``name``."""
    u = name.upper()
    L = system.topology
    cfg = system.cfg
    nl = L.n_lines
    m = re.fullmatch(r"(FAIRTEN|ANCHTEN)(\d+)", u) or re.fullmatch(r"LINE(\d+)TEN([AB])", u)
    if m:
        if m.group(1) in ("FAIRTEN", "ANCHTEN"):
            j, end = _index("line", int(m.group(2)), nl, name), "B" if m.group(1)[0] == "F" \
                else "A"
        else:
            j, end = _index("line", int(m.group(1)), nl, name), m.group(2)
        if end == "B":
            return lambda out: float(out.fairlead_line_tension[j])
        return lambda out: float(out.anchor_line_tension[j])
    m = re.fullmatch(r"L(?:INE)?(\d+)N(\d+)(P[XYZ]|TEN|T)", u)
    if m:
        j = _index("line", int(m.group(1)), nl, name)
        seg = cfg.lines[j].segments
        k = int(m.group(2))
        if not 0 <= k <= seg:
            raise ChannelError(f"--channels: {name}: line {j + 1} has nodes 0..{seg}")
        node = int(L.first[j]) + k
        if m.group(3).startswith("P"):
            c = AXES[m.group(3)[1]]
            return lambda out: float(out.nodes[node, c])
        s0 = int(L.first_seg[j])
        segs = [s0 + max(k - 1, 0), s0 + min(k, seg - 1)]
        return lambda out: float(np.mean(np.abs(out.segment_tension[segs])))
    m = re.fullmatch(r"(?:POINT|CON)(\d+)P([XYZ])", u)
    if m:
        i = _index("point", int(m.group(1)), len(cfg.points), name)
        c = AXES[m.group(2)]
        pt = cfg.points[i]
        ends = [e for e, p in enumerate(L.end_points) if p == pt.name]
        node = int(L.end_nodes[ends[0]])
        return lambda out: float(out.nodes[node, c])
    m = re.fullmatch(r"BODY(\d+)([FM])([XYZ])", u)
    if m:
        b = _index("body", int(m.group(1)), len(cfg.bodies), name)
        c = AXES[m.group(3)]
        if m.group(2) == "F":
            return lambda out: float(out.body_force[b, c])
        return lambda out: float(out.body_moment[b, c])
    raise ChannelError(f"--channels: unsupported channel {name!r} (FAIRTEN<n>, ANCHTEN<n>, "
                       "LINE<n>TENA/B, LINE<n>N<m>P{X,Y,Z}/TEN, POINT<n>P{X,Y,Z}, "
                       "BODY<n>F{X,Y,Z}/M{X,Y,Z})")


class ChannelSink:
    """CSV of ``Time`` and the requested channels, named as MoorDyn names them."""

    def __init__(self, path: str | Path, system: MooringSystem, names: list[str]):
        if not names:
            raise ChannelError(f"--channels: config {system.cfg.name!r} requests no OUTPUTS "
                               "channels")
        self.fns = [channel(n, system) for n in names]
        self.path = Path(path)
        try:
            self._f = self.path.open("w", newline="")
        except OSError as exc:
            raise OSError(f"--channels: cannot write {str(self.path)!r}: {exc.strerror}") \
                from None
        self._w = csv.writer(self._f)
        self._w.writerow(["Time"] + [n.upper() for n in names])

    def write(self, out: Outputs) -> None:
        self._w.writerow([f"{out.t:.10g}"] + [f"{f(out):.10g}" for f in self.fns])

    def close(self) -> None:
        self._f.close()
