"""MoorDyn driver inputs files: the coupled objects' motion, read as MoorDyn's drivers read it.

A driver inputs file (MoorDyn's ``InputsFile``, InputsMode 1) has rows of numbers separated by
whitespace (or commas): the time (s), then every coupled object's coordinates in MoorDyn's
order (docs/moordyn_internals.md section 5): the coupled bodies by number, 6 columns each
(x, y, z in m, roll, pitch, yaw in rad), then the coupled points by number, 3 each (x, y, z in
m). Lines starting with ``#`` (and anything after a ``#``) are comments. A header row of
names, or a comment line starting with ``Time`` just before the data, is checked against the
model: names of the forms ``P<k>x``/``Point<k>x``/``Con<k>x`` (point k's x), ``Body<k>x`` ..
``Body<k>yaw`` (also ``Body<k>roll``, ``Body<k>surge``...) and ``PtfmSurge`` .. ``PtfmYaw``
(the first body), units in brackets ignored; a comment header with names that are not such
names is free text and not checked.

The model's coupled objects are its bodies (6 columns) and its coupled points (3); a file of
rods and free bodies without lines (:func:`read_rigid_inputs`) has its Coupled rods (6
columns: end A's x, y, z, then roll, pitch, yaw in rad turning the rod's input axis) and
CoupledPinned rods (3: end A), by number, with header names ``Rod<k>x`` .. ``Rod<k>yaw``, after
its Coupled bodies (6 each). The
Vessel
points of a MoorDyn file are read here as points of a body ``platform`` (``vessel<n>``) moved
rigidly, as MoorDyn-F's driver and OpenFAST move them (6 columns for the platform), but
MoorDyn-C and MoorDyn v2's driver take each Vessel point as a coupled point of its own (3
columns each, in point order with the Coupled ones): a file with that column count drives the
points one by one (:func:`read_driver_inputs` returns the config with those points coupled).
A column count that fits neither layout is refused with both expected layouts named; one that
fits both is refused unless a header names the columns.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..core.network import world_position
from .motion import MotionError, PointSeries, TimeSeriesMotion, read_rows

VESSEL_BODY = re.compile(r"platform|vessel\d*")
BODY_AXES = ("x", "y", "z", "roll", "pitch", "yaw")
_BODY_ALIASES = {"x": 0, "surge": 0, "px": 0, "y": 1, "sway": 1, "py": 1, "z": 2, "heave": 2,
                 "pz": 2, "roll": 3, "rx": 3, "pitch": 4, "ry": 4, "yaw": 5, "rz": 5}


@dataclass(frozen=True)
class Layout:
    """Coupled objects in column order: (kind 'body'|'rod'|'point', name, number of
    columns)."""

    objects: tuple

    @property
    def columns(self) -> int:
        return 1 + sum(n for _, _, n in self.objects)

    def labels(self) -> list[str]:
        out = ["Time"]
        for kind, name, n in self.objects:
            axes = BODY_AXES if kind in ("body", "rod") else ("x", "y", "z")
            out += [f"{name}.{a}" for a in axes[:n]]
        return out

    def describe(self) -> str:
        parts = [f"{name} ({n})" for _, name, n in self.objects]
        return f"{self.columns} columns: time, " + ", ".join(parts)


def layouts(cfg) -> tuple[Layout, Layout | None, tuple[str, ...]]:
    """The model's coupled layout (bodies 6, coupled points 3) and, when it has bodies made of
    a MoorDyn file's Vessel points, MoorDyn-C's layout (those points 3 each, in point order with
    the coupled ones) with the names of those bodies."""
    bodies = [b.name for b in cfg.bodies]
    coupled = [p.name for p in cfg.points if p.kind == "coupled"]
    a = Layout(tuple(("body", b, 6) for b in bodies) + tuple(("point", p, 3) for p in coupled))
    vessels = tuple(b for b in bodies if VESSEL_BODY.fullmatch(b)
                    and any(p.kind == "body" and p.body == b for p in cfg.points))
    if not vessels:
        return a, None, ()
    pts = [p.name for p in cfg.points
           if p.kind == "coupled" or (p.kind == "body" and p.body in vessels)]
    b = Layout(tuple(("body", n, 6) for n in bodies if n not in vessels)
               + tuple(("point", p, 3) for p in pts))
    return a, b, vessels


def with_coupled_points(cfg, vessels: tuple[str, ...]):
    """``cfg`` with the points of the bodies ``vessels`` made coupled points at their world
    positions (the bodies stay, carrying nothing)."""
    bodies = {b.name: b for b in cfg.bodies}
    points = tuple(replace(p, kind="coupled", body="", position=tuple(
        float(c) for c in world_position(p, bodies))) if p.kind == "body" and p.body in vessels
        else p for p in cfg.points)
    return replace(cfg, points=points)


def _token(text: str, cfg) -> tuple[str, str, int] | None:
    """(kind, object name, component) a header name stands for, 'time', or None."""
    t = re.sub(r"\(.*?\)|\[.*?\]", "", text).strip().lower().replace("_", "")
    if t in ("time", "t"):
        return ("time", "", 0)
    m = re.fullmatch(r"(?:p|point|con|c)(\d+)p?([xyz])", t)
    if m:
        return ("point", f"point{int(m.group(1))}", "xyz".index(m.group(2)))
    m = re.fullmatch(r"(?:b|body)(\d+)([a-z]+)", t)
    if m and m.group(2) in _BODY_ALIASES:
        return ("body", f"body{int(m.group(1))}", _BODY_ALIASES[m.group(2)])
    m = re.fullmatch(r"(?:r|rod)(\d+)([a-z]+)", t)
    if m and m.group(2) in _BODY_ALIASES:
        return ("rod", f"rod{int(m.group(1))}", _BODY_ALIASES[m.group(2)])
    m = re.fullmatch(r"ptfm([a-z]+)", t)
    if m and m.group(1) in _BODY_ALIASES and getattr(cfg, "bodies", ()):
        return ("body", cfg.bodies[0].name, _BODY_ALIASES[m.group(1)])
    return None


def _expected(layout: Layout) -> list[tuple[str, str, int]]:
    out = [("time", "", 0)]
    for kind, name, n in layout.objects:
        out += [(kind, name, i) for i in range(n)]
    return out


def _check_header(p: Path, n: int, names: list[str], layout: Layout, cfg, strict: bool,
                  flag: str) -> bool:
    """Whether the header names match ``layout``; a mismatch is refused when ``strict`` (a
    header row) or when every name is a coupled-object name (a comment header)."""
    toks = [_token(x, cfg) for x in names]
    if not strict and any(t is None for t in toks):
        return False                                    # free text
    exp = _expected(layout)
    labels = layout.labels()
    if len(names) != len(exp):
        raise MotionError(f"{flag}: {p.name} line {n}: the header names {len(names)} columns, "
                          f"the model's coupled objects take {layout.describe()}")
    for i, (name, tok, e) in enumerate(zip(names, toks, exp)):
        if tok != e:
            raise MotionError(f"{flag}: {p.name} line {n}: column {i + 1} {name!r}: expected "
                              f"{labels[i]} ({layout.describe()})")
    return True


def read_driver_inputs(path: str | Path, cfg, flag: str = "--motion"):
    """Read a driver inputs file for the model ``cfg``: ``(cfg', bodies, points)``, ``cfg'``
    the config to run (its Vessel points made coupled when the file gives them one by one),
    ``bodies`` a :class:`TimeSeriesMotion` per body the file moves, ``points`` a
    :class:`PointSeries` per coupled point it moves. Errors name the file and the line."""
    p = Path(path)
    header, head_line, comment, rows, lines = read_rows(p, flag)
    if len(rows) < 2:
        raise MotionError(f"{flag}: {p.name} needs at least two rows of samples, got "
                          f"{len(rows)}")
    a, b, vessels = layouts(cfg)
    chosen = None
    named = header if header is not None else (comment[1] if comment else None)
    at = head_line if header is not None else (comment[0] if comment else 0)
    fits = [x for x in (a, b) if x is not None and x.columns == len(rows[0])]
    if named is not None and fits:
        for x in fits:
            try:
                if _check_header(p, at, named, x, cfg, header is not None, flag):
                    chosen = x
                    break
            except MotionError:
                if x is fits[-1]:
                    raise
    if chosen is None:
        if not fits:
            want = a.describe() + (f"; or, with the Vessel points one by one as MoorDyn-C "
                                   f"takes them, {b.describe()}" if b else "")
            raise MotionError(f"{flag}: {p.name} line {lines[0]}: {len(rows[0])} values, "
                              f"expected {want}")
        if len(fits) > 1:
            raise MotionError(f"{flag}: {p.name}: {len(rows[0])} columns fit both "
                              f"{a.describe()} and {b.describe()}; give a header row naming "
                              "them (e.g. Time P1x P1y P1z ... or Time PtfmSurge ... PtfmYaw)")
        chosen = fits[0]
    data = _samples(p, rows, lines, chosen, flag)
    if chosen is b:
        cfg = with_coupled_points(cfg, vessels)
    t, col = data[:, 0], 1
    bodies, points = {}, {}
    for kind, name, n in chosen.objects:
        q = data[:, col:col + n]
        col += n
        if kind == "body":
            bodies[name] = TimeSeriesMotion(t, q)
        else:
            points[name] = PointSeries(t, q)
    return cfg, bodies, points


def _samples(p: Path, rows, lines, chosen: Layout, flag: str) -> np.ndarray:
    """The rows as an array, each with ``chosen``'s column count and a later time."""
    for vals, n in zip(rows, lines):
        if len(vals) != chosen.columns:
            raise MotionError(f"{flag}: {p.name} line {n}: {len(vals)} values, expected "
                              f"{chosen.describe()}")
    data = np.array(rows)
    for k in range(1, len(data)):
        if not data[k, 0] > data[k - 1, 0]:
            raise MotionError(f"{flag}: {p.name} line {lines[k]}: time {float(data[k, 0])!r} "
                              f"does not increase (after {float(data[k - 1, 0])!r} on line "
                              f"{lines[k - 1]})")
    return data


def rigid_layout(model) -> Layout:
    """The coupled objects of a :class:`~mooring_ros.core.rigid_model.RigidModel` in MoorDyn's
    order: its Coupled bodies (6 columns), then its Coupled rods (6) and CoupledPinned rods
    (3), by number."""
    from ..core.rigid_drive import coupled_bodies, coupled_rods
    return Layout(tuple(("body", name, n) for _, name, n in coupled_bodies(model))
                  + tuple(("rod", name, n) for _, name, n in coupled_rods(model)))


def read_rigid_inputs(path: str | Path, model, flag: str = "--motion") -> dict:
    """Read a driver inputs file for the coupled bodies and rods of ``model`` (a file of rods
    and bodies without lines): a :class:`TimeSeriesMotion` (6 columns) or :class:`PointSeries`
    (3) per coupled object by name, in :func:`rigid_layout`'s order; the column count and a
    header's names checked against it, a mismatch refused naming what was expected."""
    p = Path(path)
    layout = rigid_layout(model)
    if not layout.objects:
        raise MotionError(f"{flag}: {p.name} is a motion input, but the model has no coupled "
                          "bodies or rods (Coupled or CoupledPinned) to move")
    series = _read_layout(p, layout, None, flag)
    return {**series["body"], **series["rod"]}


def _read_layout(p: Path, layout: Layout, cfg, flag: str) -> dict:
    """The series of the driver inputs file ``p`` by kind ('body', 'rod', 'point') and name,
    its column count and a header's names checked against ``layout``: a
    :class:`TimeSeriesMotion` per object of 6 columns, a :class:`PointSeries` per one of 3."""
    header, head_line, comment, rows, lines = read_rows(p, flag)
    if len(rows) < 2:
        raise MotionError(f"{flag}: {p.name} needs at least two rows of samples, got "
                          f"{len(rows)}")
    if len(rows[0]) != layout.columns:
        raise MotionError(f"{flag}: {p.name} line {lines[0]}: {len(rows[0])} values, expected "
                          f"{layout.describe()}")
    if header is not None:
        _check_header(p, head_line, header, layout, cfg, True, flag)
    elif comment:
        _check_header(p, comment[0], comment[1], layout, cfg, False, flag)
    data = _samples(p, rows, lines, layout, flag)
    t, col = data[:, 0], 1
    out: dict = {"body": {}, "rod": {}, "point": {}}
    for kind, name, n in layout.objects:
        q = data[:, col:col + n]
        col += n
        out[kind][name] = TimeSeriesMotion(t, q) if n == 6 else PointSeries(t, q)
    return out


def rigid_lines_config(cfg):
    """``cfg`` (the lines of a MoorDyn file with rods) with its Vessel points made coupled
    points at their world positions, as MoorDyn-C's driver takes them (each one a coupled
    point, 3 columns, in point order with the Coupled ones: MoorDyn v2's Vessel is Coupled for
    points); the config to build the driven system of :func:`read_rigid_lines_inputs` from.
    Without Vessel points, ``cfg`` itself."""
    vessels = layouts(cfg)[2]
    return with_coupled_points(cfg, vessels) if vessels else cfg


def rigid_lines_layout(cfg, model) -> Layout:
    """The coupled objects of a MoorDyn file with lines and rods in MoorDyn's order: its
    coupled bodies by number (6 columns; those carrying rods too), its Coupled (6) and
    CoupledPinned (3) rods by number, its coupled points (3)."""
    from ..core.config import DEFAULT_BODY
    from ..core.rigid_drive import coupled_rods
    a = layouts(cfg)[0]
    carried = {p.body for p in cfg.points if p.kind == "body"} | {
        b.name for b in model.bodies if b.kind == "coupled"}
    # (a file without BODIES has the config's default body, carrying nothing: not MoorDyn's)
    bodies = tuple(sorted((o for o in a.objects if o[0] == "body" and (o[1] in carried or (
                           o[1] != DEFAULT_BODY and not VESSEL_BODY.fullmatch(o[1])))),
                          key=lambda o: (0, int(o[1][4:])) if o[1][4:].isdigit()
                          else (1, 0)))                          # by number, as MoorDyn
    points = tuple(o for o in a.objects if o[0] == "point")
    return Layout(bodies + tuple(("rod", name, n) for _, name, n in coupled_rods(model))
                  + points)


def read_rigid_lines_inputs(path: str | Path, cfg, model, flag: str = "--motion"):
    """Read a driver inputs file for a MoorDyn file with lines and rods (``cfg`` its lines,
    ``model`` its rods and bodies): ``(bodies, rods, points)``, a :class:`TimeSeriesMotion` per
    coupled body, a :class:`TimeSeriesMotion` (6 columns) or :class:`PointSeries` (3) per
    coupled rod and a :class:`PointSeries` per coupled point, by name, in
    :func:`rigid_lines_layout`'s order (column count and header checked as
    :func:`read_rigid_inputs`). Vessel points are coupled points there, one by one as MoorDyn-C
    takes them: ``cfg`` is :func:`rigid_lines_config`'s (a config still with Vessel bodies
    is refused, naming them)."""
    p = Path(path)
    vessels = layouts(cfg)[2]
    if vessels:
        raise ValueError(f"{flag}: {p.name}: the Vessel points of {', '.join(vessels)} are "
                         "still a body's: build the config with rigid_lines_config")
    layout = rigid_lines_layout(cfg, model)
    if not layout.objects:
        raise MotionError(f"{flag}: {p.name} is a motion input, but the model has no coupled "
                          "bodies, rods or points to move")
    out = _read_layout(p, layout, cfg, flag)
    return out["body"], out["rod"], out["point"]
