"""Mooring networks in the config: bodies, points, line ends, failures, MoorDyn output channels.

A mooring system is a graph: **points** joined by **lines**. A point is one of

- ``fixed``: in the world frame (anchors); never moves;
- ``body``: in the frame of one of the ``bodies`` (fairleads); moves rigidly with that body's
  pose input;
- ``free``: in the world frame (an initial guess); integrated with the lines, with its own
  mass, volume (buoyancy), CdA and Ca (clump weights, buoys, connection points);
- ``coupled``: in the world frame; driven directly by a position input.

Each line joins its ``end_a`` to its ``end_b`` and has one line type: a multi-section line is
several lines through free points. The old single-line schema (``anchor:`` and ``fairlead:``
coordinates) is the special case of a fixed end A named ``<line>.anchor`` and a body end B named
``<line>.fairlead`` on the one body ``platform``; ``anchor_tension`` is always the end-A tension
and ``fairlead_tension`` the end-B one (MoorDyn's ANCHTEN / FAIRTEN).

This module holds the dataclasses and their validation; :mod:`mooring_ros.core.config` builds
them from the YAML mapping.
"""
from __future__ import annotations

from dataclasses import dataclass

from .kinematics import quaternion_from_euler, rotation_matrix

POINT_KINDS = ("fixed", "body", "free", "coupled")
DEFAULT_BODY = "platform"


@dataclass(frozen=True)
class Body:
    """A rigid body with its own pose input (a platform). ``initial_pose``: x y z roll pitch yaw."""

    name: str
    initial_pose: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@dataclass(frozen=True)
class Point:
    """A line end. ``position`` is in the body frame for ``body`` points, else in the world frame.

    Free points carry a lumped ``mass`` (kg), displaced ``volume`` (m^3, buoyancy rho_w g V),
    an isotropic drag area ``CdA`` (m^2: F = 1/2 rho_w CdA |u| u on the relative velocity u) and
    an added-mass coefficient ``Ca`` (added mass Ca rho_w V), as MoorDyn's points.
    """

    name: str
    kind: str
    position: tuple[float, float, float]
    body: str = ""
    mass: float = 0.0
    volume: float = 0.0
    CdA: float = 0.0
    Ca: float = 0.0


@dataclass(frozen=True)
class Failure:
    """Release ``lines`` from ``point`` at ``time`` (s) or when the tension of any of them at that
    point exceeds ``tension`` (N), whichever comes first (MoorDyn's FAILURE section). Released
    ends become free; lines released together stay joined by a new massless free point."""

    name: str
    point: str
    lines: tuple[str, ...]
    time: float | None = None
    tension: float | None = None


def world_position(point: Point, bodies: dict[str, Body]) -> tuple[float, float, float]:
    """Position of ``point`` in the world frame with every body at its initial pose."""
    if point.kind != "body":
        return point.position
    pose = bodies[point.body].initial_pose
    R = rotation_matrix(quaternion_from_euler(*pose[3:]))
    b = point.position
    return tuple(pose[i] + sum(float(R[i, k]) * b[k] for k in range(3)) for i in range(3))
