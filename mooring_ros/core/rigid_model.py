"""The config model of MoorDyn v2's rigid objects: rod types, rods and bodies with their own
dynamics (free), read from MoorDyn input files (:mod:`mooring_ros.core.moordyn_rods`) and
simulated by :mod:`mooring_ros.core.rigid` (the compiled terms: :mod:`.kernel.rigid`).

Units SI, world frame z up (REP-103); angles in radians; a body's orientation is
R = Rz(yaw) Ry(pitch) Rx(roll) as every pose of the package.
"""
from __future__ import annotations

from dataclasses import dataclass

#: a rod's attachment: ``fixed`` (held at its input pose, or fixed to its ``body``), ``pinned``
#: (end A held or on its ``body``, its axis free), ``free`` (6 DOF), ``coupled`` (6 DOF driven
#: by the caller's motion input, else held at its input pose), ``coupled_pinned`` (end A
#: driven, axis free)
ROD_KINDS = ("fixed", "pinned", "free", "coupled", "coupled_pinned")
BODY_KINDS = ("free", "fixed", "coupled")


@dataclass(frozen=True)
class RodType:
    """MoorDyn's rod type: diameter d (m), mass per length (kg/m), transverse drag and added
    mass coefficients Cd, Ca (on d), end drag and added mass CdEnd, CaEnd (on the end area,
    and CaEnd on the axial added mass of the sides)."""

    name: str
    diameter: float
    mass_per_length: float
    Cd: float
    Ca: float
    CdEnd: float
    CaEnd: float


@dataclass(frozen=True)
class Rod:
    """A rigid cylinder of ``segments`` equal segments from ``end_a`` to ``end_b`` (world
    frame, or the frame of ``body`` when it is on one)."""

    name: str
    type: RodType
    kind: str
    end_a: tuple[float, float, float]
    end_b: tuple[float, float, float]
    segments: int
    body: str = ""


@dataclass(frozen=True)
class RigidBody:
    """A rigid body: reference point pose (x y z roll pitch yaw), mass (kg), centre of gravity
    in the body frame (m), moments of inertia about the CG in body axes (kg m^2), displaced
    volume (m^3, its buoyancy acts at the CG as MoorDyn's), six drag areas CdA (m^2, m^5 for
    the rotations) and added-mass coefficients Ca (six, on rho V)."""

    name: str
    kind: str
    pose: tuple[float, ...]
    mass: float = 0.0
    cg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[float, float, float] = (0.0, 0.0, 0.0)
    volume: float = 0.0
    CdA: tuple[float, ...] = (0.0,) * 6
    Ca: tuple[float, ...] = (0.0,) * 6


@dataclass(frozen=True)
class RigidModel:
    """The rods and bodies of one file, with the environment they are in: g (m/s^2), rho_w
    (kg/m^3), depth (m), the uniform current (m/s), the seabed's kb (Pa/m) and cb (Pa s/m);
    ``sea`` (a :class:`~mooring_ros.core.waves.Sea`, or None: still water and the uniform
    current) the waves and current profile at the rod nodes, evaluated every
    ``kinematics_dt`` s (cubic Hermite in time in between, as the lines' kinematics)."""

    rods: tuple[Rod, ...]
    bodies: tuple[RigidBody, ...]
    g: float = 9.81
    rho_w: float = 1025.0
    depth: float = 0.0
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)
    kb: float = 3.0e6
    cb: float = 3.0e5
    dt: float = 0.0
    sea: object = None
    kinematics_dt: float = 0.2
