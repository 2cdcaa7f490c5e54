"""MoorDyn's OUTPUTS channels under MoorDyn's names (``mooring_ros simulate --channels``).

Lines and points are numbered as in MoorDyn (their order in the config: for an imported file,
MoorDyn's IDs; bodies likewise). Each channel means what MoorDyn-C 2.7's output file writes
(docs/moordyn_internals.md, section 0, settled by experiment). Supported (case-insensitive):

- ``FAIRTEN<n>`` = ``LINE<n>TENB`` = ``LINE<n>NBT`` = ``LINE<n>N<N>T``, and ``ANCHTEN<n>`` =
  ``LINE<n>TENA`` = ``LINE<n>NAT`` = ``LINE<n>N0T``: the magnitude of the net force on line
  n's end node (N), MoorDyn's ``|Fnet|``: the end segment's tension with damping plus the node's
  half-segment wet weight, fluid loads and seabed force, no inertia
  (:meth:`MooringSystem.net_forces`). This is not our end load (``fairlead_tension``, which
  takes off the end node's inertia), nor the end segment's tension alone
  (``fairlead_line_tension``, MoorDyn's API ``GetLineFairTen``);
- ``LINE<n>N<k>T`` (or ``TEN``) of an interior node: the magnitude of the mean of the two
  adjacent segments' tension vectors (with damping), N;
- ``LINE<n>N<k>P{X,Y,Z}``, ``LINE<n>NAP*``, ``LINE<n>NBP*``: node position (m);
- ``POINT<n>P{X,Y,Z}`` (or ``CON<n>``): position of point n (m); ``POINT<n>T``: magnitude of
  the net force on the point (N): the attached lines' end-node forces plus the point's own wet
  weight; 0 on a point fixed to the ground (MoorDyn computes no forces on fixed objects);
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


class Sample:
    """One output row's data for the channels: the :class:`Outputs` and, evaluated once when a
    channel asks for it, the net force on every node (:meth:`MooringSystem.net_forces`)."""

    def __init__(self, out: Outputs, system: MooringSystem):
        self.out, self._system, self._net = out, system, None

    @property
    def net(self) -> np.ndarray:
        if self._net is None:
            self._net = self._system.net_forces()
        return self._net


def _index(kind: str, n: int, count: int, name: str) -> int:
    if not 1 <= n <= count:
        raise ChannelError(f"--channels: {name}: there is no {kind} {n} (1..{count})")
    return n - 1


def _node_tension(node: int, first: int, last: int, s0: int):
    """MoorDyn's T of a line node: |Fnet| at an end, the mean adjacent tension inside."""
    if node in (first, last):
        return lambda s: float(np.linalg.norm(s.net[node]))

    def mean(s):
        r, T = s.out.nodes, s.out.segment_tension
        k = node - first
        a, b = r[node] - r[node - 1], r[node + 1] - r[node]
        f = T[s0 + k - 1] * a / np.linalg.norm(a) + T[s0 + k] * b / np.linalg.norm(b)
        return float(0.5 * np.linalg.norm(f))
    return mean


def _line_channel(name: str, j: int, node_spec: str, quantity: str, system: MooringSystem):
    L = system.topology
    seg = system.cfg.lines[j].segments
    first = int(L.first[j])
    if node_spec == "A":
        k = 0
    elif node_spec == "B":
        k = seg
    else:
        k = int(node_spec)
        if not 0 <= k <= seg:
            raise ChannelError(f"--channels: {name}: line {j + 1} has nodes 0..{seg}")
    node = first + k
    if quantity in ("T", "TEN"):
        return _node_tension(node, first, first + seg, int(L.first_seg[j]))
    if quantity in ("PX", "PY", "PZ"):
        c = AXES[quantity[1]]
        return lambda s: float(s.out.nodes[node, c])
    return None


def _point_channel(name: str, i: int, quantity: str, system: MooringSystem):
    L, cfg = system.topology, system.cfg
    pt = cfg.points[i]
    ends = [e for e, p in enumerate(L.end_points) if p == pt.name]
    nodes = [int(L.end_nodes[e]) for e in ends]
    if quantity in ("PX", "PY", "PZ"):
        c = AXES[quantity[1]]
        node = nodes[0]
        return lambda s: float(s.out.nodes[node, c])
    if quantity in ("T", "TEN"):
        if pt.kind == "fixed":
            return lambda s: 0.0
        env = cfg.environment
        own = np.array([0.0, 0.0, (env.rho_w * pt.volume - pt.mass) * env.g])
        return lambda s: float(np.linalg.norm(s.net[nodes].sum(axis=0) + own))
    return None


def channel(name: str, system: MooringSystem):
    """A function ``Sample -> float`` for the MoorDyn channel ``name``."""
    u = name.upper()
    cfg = system.cfg
    nl = system.topology.n_lines
    fn = None
    m = re.fullmatch(r"(FAIRTEN|ANCHTEN)(\d+)", u)
    if m:
        j = _index("line", int(m.group(2)), nl, name)
        fn = _line_channel(name, j, "B" if u[0] == "F" else "A", "T", system)
    m = m or re.fullmatch(r"L(?:INE)?(\d+)TEN([AB])", u)
    if m and fn is None:
        fn = _line_channel(name, _index("line", int(m.group(1)), nl, name), m.group(2), "T",
                           system)
    m = m or re.fullmatch(r"L(?:INE)?(\d+)N(A|B|\d+)(P[XYZ]|TEN|T)", u)
    if m and fn is None:
        fn = _line_channel(name, _index("line", int(m.group(1)), nl, name), m.group(2),
                           m.group(3), system)
    m = m or re.fullmatch(r"(?:POINT|CON)(\d+)(P[XYZ]|TEN|T)", u)
    if m and fn is None:
        fn = _point_channel(name, _index("point", int(m.group(1)), len(cfg.points), name),
                            m.group(2), system)
    m = m or re.fullmatch(r"BODY(\d+)([FM])([XYZ])", u)
    if m and fn is None:
        b = _index("body", int(m.group(1)), len(cfg.bodies), name)
        c = AXES[m.group(3)]
        if m.group(2) == "F":
            fn = lambda s: float(s.out.body_force[b, c])        # noqa: E731
        else:
            fn = lambda s: float(s.out.body_moment[b, c])       # noqa: E731
    if fn is None:
        raise ChannelError(f"--channels: unsupported channel {name!r} (FAIRTEN<n>, ANCHTEN<n>, "
                           "LINE<n>TENA/B, LINE<n>N<m>P{X,Y,Z}/TEN, POINT<n>P{X,Y,Z}/T, "
                           "BODY<n>F{X,Y,Z}/M{X,Y,Z})")
    return fn


class ChannelSink:
    """CSV of ``Time`` and the requested channels, named as MoorDyn names them."""

    def __init__(self, path: str | Path, system: MooringSystem, names: list[str]):
        if not names:
            raise ChannelError(f"--channels: config {system.cfg.name!r} requests no OUTPUTS "
                               "channels")
        self.system = system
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
        """One row for ``out``, the system's current state (written right after its step)."""
        s = Sample(out, self.system)
        self._w.writerow([f"{out.t:.10g}"] + [f"{f(s):.10g}" for f in self.fns])

    def close(self) -> None:
        self._f.close()
