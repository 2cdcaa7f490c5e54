"""MoorDyn's OUTPUTS channels under MoorDyn's names (``mooring_ros simulate --channels``).

Lines, points and bodies are numbered as in MoorDyn (their order in the config: for an
imported file, MoorDyn's IDs). A name is read as MoorDyn-C 2.7 reads it (upper-cased, split
into letters, number, letters, number, letters; docs/moordyn_internals.md section 4) and each
channel means what its output file writes (section 0, settled by experiment):

- ``FAIRTEN<n>`` / ``ANCHTEN<n>``: ``LINE<n>`` end B / end A tension;
- lines, ``L<n>`` or ``LINE<n>``, then a node ``N<k>`` (0 .. NumSegs), ``NA`` or ``NB`` (end
  A / B; none: node 0), then a quantity: ``PX PY PZ`` node position (m), ``VX VY VZ`` node
  velocity (m/s), ``FX FY FZ`` the net force on the node (N; MoorDyn's ``Fnet``: the adjacent
  segments' tensions with damping, wet weight, fluid loads, seabed force, no inertia),
  ``T``/``TEN`` the tension at the node (N: at an end node ``|Fnet|``, inside the magnitude of
  the mean of the two adjacent segments' tension vectors), ``TA``/``TENA`` and ``TB``/``TENB``
  the end A / B tension of the line (``|Fnet|`` of node 0 / N, whatever the node); so
  ``FAIRTEN<n>`` = ``LINE<n>TENB`` = ``LINE<n>NBT`` = ``LINE<n>N<N>T``. This is not our end
  load (``fairlead_tension`` takes off the end node's inertia too) nor the end segment's
  tension alone (``fairlead_line_tension``, MoorDyn's API ``GetLineFairTen``);
- points, ``P<n>``, ``POINT<n>``, ``C<n>`` or ``CON<n>`` (MoorDyn-F's and v1's name), then
  ``PX PY PZ``, ``VX VY VZ``, ``FX FY FZ`` the net force on the point (the attached lines'
  end-node forces plus the point's own wet weight; 0 on a point fixed to the ground, on which
  MoorDyn computes no forces), ``T``/``TEN`` its magnitude;
- bodies, ``B<n>`` or ``BODY<n>``: ``PX PY PZ`` reference point (m), ``RX RY RZ`` roll, pitch,
  yaw (deg), ``VX VY VZ`` (m/s), ``RVX RVY RVZ`` (deg/s), ``FX FY FZ`` and ``MX MY MZ`` the
  lines' net end-node forces on the body and their moment about its reference point (N, N m;
  world axes), ``T``/``TEN`` the force's magnitude.

A name of another form or quantity (accelerations ``A*``, ``RA*``, ``SUB``, rods; MoorDyn-C
2.7.2 writes no rod channel) is warned about by name and skipped, as MoorDyn does; an object
number beyond the model is refused with its range.
"""
from __future__ import annotations

import csv
import logging
import math
import re
from pathlib import Path

import numpy as np

from ..core.system import MooringSystem, Outputs
from ..core.schema import MooringInputError

_log = logging.getLogger("mooring_ros.channels")
AXES = {"X": 0, "Y": 1, "Z": 2}
_NAME = re.compile(r"([A-Z]+)(\d*)([A-Z]*)(\d*)([A-Z]*)")


class ChannelError(MooringInputError, ValueError):
    """A requested output channel names an object the model does not have."""


class Sample:
    """One output row's data for the channels: the :class:`Outputs` and, evaluated once when a
    channel asks for them, the net force on every node (:meth:`MooringSystem.net_forces`) and
    the node velocities."""

    def __init__(self, out: Outputs, system: MooringSystem):
        self.out, self.system, self._net, self._vel = out, system, None, None

    @property
    def net(self) -> np.ndarray:
        if self._net is None:
            self._net = self.system.net_forces()
        return self._net

    @property
    def vel(self) -> np.ndarray:
        if self._vel is None:
            self._vel = self.system.node_velocities()
        return self._vel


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


def _line(name: str, j: int, k: int | None, q: str, system: MooringSystem):
    top = system.topology
    seg = system.cfg.lines[j].segments
    first = int(top.first[j])
    if k is not None and not 0 <= k <= seg:
        raise ChannelError(f"--channels: {name}: line {j + 1} has nodes 0..{seg}")
    node = first + (k or 0)
    if q in ("TA", "TENA", "TB", "TENB"):
        node, q = (first if "A" in q else first + seg), "T"
    if q in ("T", "TEN"):
        return _node_tension(node, first, first + seg, int(top.first_seg[j]))
    if len(q) == 2 and q[1] in AXES:
        c = AXES[q[1]]
        if q[0] == "P":
            return lambda s: float(s.out.nodes[node, c])
        if q[0] == "V":
            return lambda s: float(s.vel[node, c])
        if q[0] == "F":
            return lambda s: float(s.net[node, c])
    return None


def _point(name: str, i: int, q: str, system: MooringSystem):
    top, cfg = system.topology, system.cfg
    pt = cfg.points[i]
    nodes = [int(top.end_nodes[e]) for e, p in enumerate(top.end_points) if p == pt.name]
    env = cfg.environment
    own = np.array([0.0, 0.0, (env.rho_w * pt.volume - pt.mass) * env.g])

    def force(s):
        if pt.kind == "fixed":
            return np.zeros(3)
        return s.net[nodes].sum(axis=0) + own
    if q in ("T", "TEN"):
        return lambda s: float(np.linalg.norm(force(s)))
    if len(q) == 2 and q[1] in AXES:
        c = AXES[q[1]]
        if q[0] == "P":
            return lambda s: float(s.out.nodes[nodes[0], c])
        if q[0] == "V":
            return lambda s: float(s.vel[nodes[0], c])
        if q[0] == "F":
            return lambda s: float(force(s)[c])
    return None


def _body(name: str, b: int, q: str, system: MooringSystem):
    top, cfg = system.topology, system.cfg
    body = cfg.bodies[b].name
    points = {p.name for p in cfg.points if p.kind == "body" and p.body == body}
    nodes = [int(top.end_nodes[e]) for e, p in enumerate(top.end_points) if p in points]

    def wrench(s):
        pose, _ = system.body_state(body)
        f = s.net[nodes]
        arm = s.out.nodes[nodes] - pose.position
        return f.sum(axis=0), np.cross(arm, f).sum(axis=0)
    if q in ("T", "TEN"):
        return lambda s: float(np.linalg.norm(wrench(s)[0]))
    m = re.fullmatch(r"(P|R|V|RV|F|M)([XYZ])", q)
    if not m:
        return None
    c = AXES[m.group(2)]
    kind = m.group(1)
    if kind in ("F", "M"):
        return lambda s: float(wrench(s)[0 if kind == "F" else 1][c])
    if kind == "P":
        return lambda s: float(system.body_state(body)[0].position[c])
    if kind == "R":
        return lambda s: math.degrees(_euler(system.body_state(body)[0].rotation())[c])
    if kind == "V":
        return lambda s: float(system.body_state(body)[1].linear[c])
    return lambda s: math.degrees(float(system.body_state(body)[1].angular[c]))


def _euler(R: np.ndarray) -> tuple[float, float, float]:
    """Roll, pitch, yaw (rad) of R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return (math.atan2(R[2, 1], R[2, 2]), -math.asin(max(-1.0, min(1.0, R[2, 0]))),
            math.atan2(R[1, 0], R[0, 0]))


def channel(name: str, system: MooringSystem):
    """A function ``Sample -> float`` for the MoorDyn channel ``name``, or None when MoorDyn's
    parser would not take it or it is a quantity not supported here (the caller warns)."""
    u = name.strip().upper()
    m = _NAME.fullmatch(u)
    if not m or not m.group(2):
        return None
    let1, num1, let2, num2, let3 = m.groups()
    n = int(num1)
    cfg = system.cfg
    if let1 in ("FAIRTEN", "ANCHTEN") and not (let2 or num2 or let3):
        j = _index("line", n, system.topology.n_lines, name)
        return _line(name, j, None, "TB" if let1[0] == "F" else "TA", system)
    if let1 in ("L", "LINE"):
        j = _index("line", n, system.topology.n_lines, name)
        if let3:                          # L<n>N<k><Q>
            if let2 != "N":
                return None
            return _line(name, j, int(num2), let3, system)
        if num2:                          # L<n>TEN<k>: MoorDyn warns "Node ID missing"
            return None
        if let2.startswith("NA"):
            return _line(name, j, 0, let2[2:], system)
        if let2.startswith("NB"):
            return _line(name, j, cfg.lines[j].segments, let2[2:], system)
        return _line(name, j, 0, let2, system)
    if num2 or let3:
        return None
    if let1 in ("P", "POINT", "C", "CON"):
        return _point(name, _index("point", n, len(cfg.points), name), let2, system)
    if let1 in ("B", "BODY"):
        return _body(name, _index("body", n, len(cfg.bodies), name), let2, system)
    return None


def resolve(names: list[str], system: MooringSystem) -> tuple[list[str], list]:
    """The channels that are supported (their names upper-cased, and functions), each other
    name warned about by name and skipped."""
    kept, fns = [], []
    for name in names:
        fn = channel(name, system)
        if fn is None:
            _log.warning(f"--channels: channel {name!r} is not supported here (see "
                         "mooring_ros.io.channels for the names and quantities): skipped")
            continue
        kept.append(name.strip().upper())
        fns.append(fn)
    return kept, fns


def channel_names(cfg_outputs, option: str | None) -> list[str]:
    """The channels to write: the config's OUTPUTS, replaced by ``option`` (comma-separated
    names), or added to when ``option`` starts with ``+``."""
    names = list(cfg_outputs)
    if option:
        extra = [x.strip() for x in option.lstrip("+").split(",") if x.strip()]
        names = names + extra if option.startswith("+") else extra
    return names


class ChannelSink:
    """CSV of ``Time`` and the requested channels, named as MoorDyn names them."""

    def __init__(self, path: str | Path, system: MooringSystem, names: list[str]):
        if not names:
            raise ChannelError(f"--channels: config {system.cfg.name!r} requests no OUTPUTS "
                               "channels (give --channel-names A,B,...)")
        self.system = system
        kept, self.fns = resolve(names, system)
        if not kept:
            raise ChannelError(f"--channels: none of the channels {', '.join(names)} is "
                               "supported")
        self.path = Path(path)
        try:
            self._f = self.path.open("w", newline="")
        except OSError as exc:
            raise OSError(f"--channels: cannot write {str(self.path)!r}: {exc.strerror}") \
                from None
        self._w = csv.writer(self._f)
        self._w.writerow(["Time"] + kept)

    def write(self, out: Outputs) -> None:
        """One row for ``out``, the system's current state (written right after its step)."""
        s = Sample(out, self.system)
        self._w.writerow([f"{out.t:.10g}"] + [f"{f(s):.10g}" for f in self.fns])

    def close(self) -> None:
        self._f.close()
