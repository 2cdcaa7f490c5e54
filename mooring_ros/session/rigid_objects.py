"""The rods and free bodies of a tick to publish (issue 23 item 4), read from the system's
public API (``free_bodies``, ``free_body_state``, ``rods``, ``rod_nodes``, ``cylinders`` of
:class:`~mooring_ros.core.system.MooringSystem`; a system of lines alone has none, and its
publications carry none)."""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RigidObjects:
    """One tick's rods and free bodies: ``bodies`` (name, Pose, Twist) of each free body (world
    frame: its reference point and body-to-world quaternion; linear and angular velocity in
    world axes), ``rods`` (name, nodes (N + 1, 3), end A first) of each rod, ``cylinders``
    (name, centre (3), quaternion xyzw turning z onto the rod's axis, length, diameter) of each
    rod."""
    bodies: tuple
    rods: tuple
    cylinders: tuple


def has_rigid_objects(system) -> bool:
    """Whether ``system`` has rods or free bodies (whose states are published)."""
    return bool(system.free_bodies() or system.rods())


def rigid_objects(system) -> RigidObjects:
    """The rods and free bodies of ``system`` now."""
    return RigidObjects(
        tuple((b, *system.free_body_state(b)) for b in system.free_bodies()),
        tuple((r, system.rod_nodes(r)) for r in system.rods()),
        tuple(system.cylinders()))
