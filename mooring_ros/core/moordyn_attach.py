"""Line ends on MoorDyn v2 rigid objects (issue 23): the reader's side.

A line of a MoorDyn file ending on a rod end (``R<n>A``/``R<n>B``, ``Rod<n>A``, ...) or on a
point of a free or fixed body (a POINTS row ``Body<n>`` naming a Free/Fixed BODIES row) becomes
a line of the config ending on a ``fixed`` point at the object's end or point in its input pose
(so the lines' start-up solves their equilibrium with the objects held there, as MoorDyn does),
and an :class:`Attachment` saying which object carries it: :mod:`mooring_ros.core.rigid_lines`
moves the line's end node with the object and adds the line's end force (and moment) and the
end node's mass to the object, as MoorDyn's ``Rod::getNetForceAndMass`` and ``Body`` do with
the attached lines' ``getEndStuff`` (docs/moordyn_internals.md).

The points made for rod ends are named ``rod<n>A``/``rod<n>B`` and come after the file's
points (MoorDyn's ``POINT<n>`` channels keep their numbers).
"""
from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from .kinematics import quaternion_from_euler, rotation_matrix

#: a line end on a rod end, in the forms MoorDyn v2 reads (R1A, Rod1B, ...)
ROD_END = re.compile(r"(?:r|rod)(\d+)([ab])", re.IGNORECASE)


@dataclass(frozen=True)
class Attachment:
    """The object carrying a config point: ``kind`` 0 rod end A, 1 rod end B, 2 body point
    (the kernel's ``att_kind``), ``obj`` the rod's or body's name, ``local`` a body point's
    coordinates in the body frame."""

    kind: int
    obj: str
    local: tuple[float, float, float] = (0.0, 0.0, 0.0)


def _world(body, local) -> list[float]:
    R = rotation_matrix(quaternion_from_euler(*body.pose[3:]))
    return [float(x) for x in np.asarray(body.pose[:3]) + R @ np.asarray(local, dtype=float)]


def rod_end_name(text: str, rods: dict) -> str | None:
    """The config point of the rod end ``text`` (``R1A``, ...), or None when ``text`` is not a
    rod end; KeyError-free: an unknown rod is ``""``."""
    m = ROD_END.fullmatch(text.strip())
    if m is None:
        return None
    rid = int(m.group(1))
    return f"rod{rid}{m.group(2).upper()}" if rid in rods else ""


def rod_end_point(text: str, rigid, bodies_by_name: dict, points: dict,
                  attachments: dict) -> str | None:
    """The name of the fixed point at rod end ``text`` (made on first use), "" for a rod the
    file does not have, None when ``text`` is not a rod end."""
    rods = rigid[0] if rigid else {}
    name = rod_end_name(text, rods)
    if not name:
        return name
    rod = rods[int(ROD_END.fullmatch(text.strip()).group(1))]
    if name not in attachments:
        a, b = np.asarray(rod.end_a, dtype=float), np.asarray(rod.end_b, dtype=float)
        end = a if name.endswith("A") else b
        if rod.body:
            pos = _world(bodies_by_name[rod.body], end)
        else:
            pos = [float(x) for x in end]
        points[name] = {"name": name, "position": pos, "type": "fixed"}
        attachments[name] = Attachment(0 if name.endswith("A") else 1, rod.name)
    return name


def body_point(d: dict, body, attachments: dict) -> None:
    """Make the POINTS row ``d`` (its position in ``body``'s frame) a fixed point at its world
    position in the body's input pose, carried by the free or fixed ``body``."""
    local = tuple(float(x) for x in d["position"])
    d.update(type="fixed", position=_world(body, local))
    attachments[d["name"]] = Attachment(2, body.name, local)
