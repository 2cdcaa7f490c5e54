"""MoorDyn v2 input files: the ROD TYPES and RODS sections and the bodies with their own
dynamics (BODIES rows Free or Fixed; Coupled ones in a file without lines), read into
:mod:`mooring_ros.core.rigid_model` objects.

Called by :func:`mooring_ros.core.moordyn_file.parse`. Columns as MoorDyn v2's documentation
("Input Files"):

- ROD TYPES: ``TypeName Diam Mass/m Cd Ca CdEnd CaEnd``;
- RODS: ``ID RodType Attachment Xa Ya Za Xb Yb Zb NumSegs RodOutputs``, attachments Fixed,
  Pinned, Free, Coupled/Vessel, CoupledPinned/VesselPinned, Body<n> (fixed to body n, the
  coordinates in its frame) and Body<n>Pinned;
- BODIES: ``ID Attachment X0 Y0 Z0 r0 p0 y0 Mass CG I Volume CdA Ca`` (angles in degrees; CG one
  value (z) or x|y|z; I one value or Ixx|Iyy|Izz; CdA 1, 3 or 6 values; Ca 1, 3 or 6).

A rod pinned to a coupled body (``Body<n>Pinned``, body n Coupled) has its end A on the body's
driven path (the acceleration of its pin the body's motion's) and its tilt free, as MoorDyn's.
What is not modelled stops with an error naming it: zero-length rods (NumSegs 0), per-rod
output files (RodOutputs other than ``-``: a warning, they are not written).
"""
from __future__ import annotations

import math
import re

from .moordyn_text import _int, _num, _Reader, _rows
from .rigid_model import RigidBody, Rod, RodType

ROD_TYPE_COLUMNS = ("Diam", "Mass/m", "Cd", "Ca", "CdEnd", "CaEnd")


def rod_types(r: _Reader, sec) -> dict:
    n0, _, body = sec
    _, rows = _rows(r, body, 2)
    out = {}
    for n, row in rows:
        if len(row) < 7:
            raise r.err(n, f"ROD TYPES: expected 7 columns (TypeName {' '.join(ROD_TYPE_COLUMNS)})"
                           f", got {len(row)}")
        name = row[0]
        if name in out:
            raise r.err(n, f"ROD TYPES: duplicate type name {name!r}")
        p = f"rod type {name!r}"
        d = _num(r, n, row[1], f"{p} Diam", positive=True)
        vals = [_num(r, n, v, f"{p} {c}", nonneg=True)
                for v, c in zip(row[2:7], ROD_TYPE_COLUMNS[1:])]
        out[name] = RodType(name, d, *vals)
    return out


def _split(r: _Reader, n: int, text: str, what: str, sizes: tuple[int, ...]) -> list[float]:
    vals = [_num(r, n, v, what) for v in text.split("|")] if "|" in text else \
        [_num(r, n, text, what)]
    if len(vals) not in sizes:
        raise r.err(n, f"{what} {text!r}: expected {' or '.join(map(str, sizes))} values "
                       "separated by |")
    return vals


def free_bodies(r: _Reader, sec, coupled: bool = False, carrying: frozenset = frozenset()):
    """The Free and Fixed rows of BODIES (and with ``coupled``, in a file without lines, the
    Coupled/Vessel ones, moved by a motion input) as :class:`RigidBody` by ID, and the section
    with only its other rows (the coupled bodies, for the line reader). The Coupled rows whose
    IDs are in ``carrying`` (in a file with lines: the coupled bodies that carry rods) are
    read as well and stay in the section (the lines' bodies: their motion input)."""
    n0, header, body = sec
    _, rows = _rows(r, body, 2)
    out = {}
    taken = set()
    kinds = ("free", "fixed", "fix") + (("coupled", "vessel", "cpld") if coupled else ())
    for n, row in rows:
        if len(row) < 2:
            continue
        if row[1].lower() not in kinds:
            if not (carrying and row[1].lower() in ("coupled", "vessel", "cpld")
                    and _int(r, n, row[0], "BODIES ID") in carrying):
                continue
        else:
            taken.add(n)
        bid = _int(r, n, row[0], "BODIES ID")
        if len(row) < 14:
            raise r.err(n, f"BODIES: body {bid}: expected 14 columns (ID Attachment X0 Y0 Z0 r0 "
                           f"p0 y0 Mass CG I Volume CdA Ca), got {len(row)}")
        p = f"body {bid}"
        x, y, z = (_num(r, n, v, f"{p} {c}") for v, c in zip(row[2:5], "XYZ"))
        ang = [math.radians(_num(r, n, v, f"{p} {c}"))
               for v, c in zip(row[5:8], ("r0", "p0", "y0"))]
        mass = _num(r, n, row[8], f"{p} Mass", nonneg=True)
        cg = _split(r, n, row[9], f"{p} CG", (1, 3))
        cg = [0.0, 0.0, cg[0]] if len(cg) == 1 else cg
        inertia = _split(r, n, row[10], f"{p} I", (1, 3))
        inertia = inertia * 3 if len(inertia) == 1 else inertia
        vol = _num(r, n, row[11], f"{p} Volume", nonneg=True)
        cda = _split(r, n, row[12], f"{p} CdA", (1, 3, 6))
        cda = (cda * 3 + [0.0] * 3) if len(cda) == 1 else (
            cda + [0.0] * 3 if len(cda) == 3 else cda)
        ca = _split(r, n, row[13], f"{p} Ca", (1, 3, 6))
        ca = (ca * 3 + [0.0] * 3) if len(ca) == 1 else (ca + [0.0] * 3 if len(ca) == 3 else ca)
        for what, col, vals in (("I", 10, inertia), ("CdA", 12, cda), ("Ca", 13, ca)):
            if any(v < 0.0 for v in vals):
                raise r.err(n, f"{p} {what}: must be >= 0, got {row[col]!r}")
        kind = {"free": "free", "coupled": "coupled", "vessel": "coupled",
                "cpld": "coupled"}.get(row[1].lower(), "fixed")
        if kind == "free" and mass == 0.0 and vol == 0.0:
            r.warn(n, f"{p}: no mass and no volume of its own (its rods and points must give "
                      "it inertia)")
        out[bid] = RigidBody(f"body{bid}", kind, (x, y, z, *ang), mass, tuple(cg),
                             tuple(inertia), vol, tuple(cda), tuple(ca))
    rest = (n0, header, [(n, raw) for n, raw in body if n not in taken])
    return out, rest


def rods(r: _Reader, sec, types: dict, bodies: dict, coupled_bodies: dict) -> dict:
    """The RODS rows as :class:`Rod` by ID (``bodies``: the free and fixed bodies by ID,
    ``coupled_bodies`` the coupled ones: a rod on those is refused)."""
    n0, _, body = sec
    _, rows = _rows(r, body, 2)
    out = {}
    for n, row in rows:
        if len(row) < 10:
            raise r.err(n, "RODS: expected 11 columns (ID RodType Attachment Xa Ya Za Xb Yb Zb "
                           f"NumSegs RodOutputs), got {len(row)}")
        rid = _int(r, n, row[0], "RODS ID")
        if rid in out:
            raise r.err(n, f"RODS: duplicate ID {rid}")
        p = f"rod {rid}"
        if row[1] not in types:
            raise r.err(n, f"{p} RodType: unknown rod type {row[1]!r} (defined: "
                           f"{', '.join(types) or 'none'})")
        a = [_num(r, n, v, f"{p} {c}") for v, c in zip(row[3:6], ("Xa", "Ya", "Za"))]
        b = [_num(r, n, v, f"{p} {c}") for v, c in zip(row[6:9], ("Xb", "Yb", "Zb"))]
        segs = _int(r, n, row[9], f"{p} NumSegs")
        if segs < 1:
            raise r.err(n, f"{p} NumSegs: zero-length rods (NumSegs {segs}) are not supported")
        if math.dist(a, b) <= 0.0:
            raise r.err(n, f"{p}: end A and end B coincide")
        if len(row) > 10 and row[10] not in ("-", "0"):
            r.warn(n, f"{p} RodOutputs {row[10]!r}: per-rod output files are not written "
                      "(use the ROD<n> channels)")
        att = row[2].lower()
        m = re.fullmatch(r"body(\d+)(pinned)?", att)
        owner = ""
        if att in ("fixed", "fix"):
            kind = "fixed"
        elif att in ("pinned", "pin"):
            kind = "pinned"
        elif att in ("free",):
            kind = "free"
        elif att in ("coupled", "vessel", "cpld"):
            kind = "coupled"
        elif att in ("coupledpinned", "vesselpinned", "cpldpin"):
            kind = "coupled_pinned"
        elif m:
            bid = int(m.group(1))
            if bid in coupled_bodies:
                raise r.err(n, f"{p}: attachment {row[2]!r}: rods on coupled bodies are not "
                               "supported (the body's motion input carries points only)")
            if bid not in bodies:
                raise r.err(n, f"{p}: attachment {row[2]!r} names body {bid}, which is not in "
                               "a BODIES section")
            kind, owner = ("pinned" if m.group(2) else "fixed"), bodies[bid].name
        else:
            raise r.err(n, f"{p}: unknown attachment {row[2]!r} (Fixed, Pinned, Free, Coupled, "
                           "CoupledPinned, Body<n>, Body<n>Pinned)")
        out[rid] = Rod(f"rod{rid}", types[row[1]], kind, tuple(a), tuple(b), segs, owner)
    return out
