"""The mooring configuration model: frozen dataclasses, their defaults and their checks.

Every value is SI (m, kg, s, N). Frames follow REP-103: world x forward, z up, the still water
level at z = 0 and the seabed at z = -depth. Fairleads are given in the platform body frame,
anchors in the world frame. This module knows no file format: :mod:`mooring_ros.core.config`
builds the model from a YAML mapping (or a MoorDyn file, :mod:`mooring_ros.core.moordyn_file`)
and takes each default from the dataclasses here, so every default is written once.
"""
from __future__ import annotations

import math
from dataclasses import MISSING, dataclass, field, fields, replace
from functools import cached_property
from typing import Any

import numpy as np

from . import schema
from .network import Body, Failure, Point
from .schema import ConfigError
from .start_up import StartUp

INTEGRATORS = ("auto", "central_difference", "rkn", "abm", "rk4", "generalized_alpha")
MODES = ("dynamic", "quasi-static")
# MoorDyn's own seabed when its input file sets none (MoorDyn input file documentation, Options:
# kBot (3.0e6) Pa/m and cBot (3.0e5) Pa s/m, a pressure on the line's d l): the seabed of a config
# without a `seabed` section, per area as the MoorDyn-file reader maps kBot and cBot
MOORDYN_SEABED = {"stiffness_per_area": 3.0e6, "damping_per_area": 3.0e5}
#: seabed.contact: "preloaded" (thesis eqs. 4.80-4.82, OPASS: a node resting under its own
#: weight sits on the bed) or "surface" (MoorDyn: the spring starts at the bed surface, a resting
#: node sinks w / Ksc into it); see core/seabed.py
SEABED_CONTACT = ("preloaded", "surface")
#: seabed friction: the thesis' stick springs (4.83-4.86) or MoorDyn's saturated damping
FRICTION_MODELS = ("stick_slip", "moordyn")
TEARING_STRAIN = 0.05   # mooring_node's default breaking_strain (its tearing check), and simulate's
POWER_LAW_EXPONENT = 1.0 / 7.0   # environment.current {surface: ...} without an exponent

WAVE_TYPES = ("none", "regular", "jonswap", "pierson_moskowitz", "record", "components")


#: The range [low, high] (and unit) of each physical quantity of a config: what a real mooring
#: can have, from the ECN tank (5 m of water, a 3.4 mm chain of 0.069 kg/m on Ksc 20 N/m^2) to
#: the deepest ocean and systems of 10^7 nodes. A value outside is refused with the field and
#: the value (docs/configuration.md's "allowed" column), so that the arithmetic on what is left
#: stays finite. Keys are the config's own (``lines[i].length`` is ``length``).
RANGES: dict[str, tuple[float, float, str]] = {
    "g": (0.01, 100.0, "m/s^2"),
    "rho_w": (0.0, 1.0e4, "kg/m^3"),
    "depth": (0.01, 1.2e4, "m"),
    "current": (-20.0, 20.0, "m/s"),              # each component
    "seabed.stiffness": (0.0, 1.0e10, "N/m^2"),
    "seabed.damping": (0.0, 1.0e10, "N s/m^2"),
    "seabed.friction": (0.0, 10.0, ""),           # friction_tangential, friction_normal
    "seabed.friction_stiffness": (0.0, 1.0e12, "N/m^2"),
    "seabed.friction_damping": (0.0, 1.0e12, "N s/m"),   # MoorDyn's FricDamp, per node
    "seabed.stiffness_per_area": (0.0, 1.0e11, "N/m^3"),
    "seabed.damping_per_area": (0.0, 1.0e11, "N s/m^3"),
    "mass_per_length": (1.0e-6, 1.0e5, "kg/m"),
    "EA": (1.0, 1.0e13, "N"),
    "EI": (0.0, 1.0e13, "N m^2"),
    "diameter": (1.0e-4, 10.0, "m"),
    "density": (0.0, 1.0e5, "kg/m^3"),
    "coefficient": (0.0, 100.0, ""),              # Cdn, Cdt, Cmn, a point's Ca
    "damping_ratio": (0.0, 100.0, ""),
    "beta": (0.0, 1.0e3, "s"),
    "length": (1.0e-3, 1.0e5, "m"),
    "position": (-1.0e6, 1.0e6, "m"),             # each coordinate of a point or a pose
    "angle": (-2.0 * math.pi, 2.0 * math.pi, "rad"),   # roll, pitch, yaw of a pose
    "mass": (0.0, 1.0e8, "kg"),
    "volume": (0.0, 1.0e6, "m^3"),
    "CdA": (0.0, 1.0e6, "m^2"),
    "time": (0.0, 1.0e9, "s"),                    # a failure's time
    "tension": (1.0e-6, 1.0e12, "N"),             # a failure's tension
    "wave_height": (0.0, 100.0, "m"),             # height, hs, a component's amplitude
    "wave_period": (0.01, 1.0e3, "s"),            # period, tp
    "wave_frequency": (1.0e-3, 100.0, "Hz"),
    "wave_angle": (-360.0, 360.0, "deg"),         # direction, phase
    "gamma": (1.0, 100.0, ""),
    "spreading": (0.0, 1.0e3, ""),
    "kinematics_dt": (1.0e-4, 100.0, "s"),
    "ramp": (0.0, 1.0e6, "s"),
    "dt": (0.0, 10.0, "s"),                       # solver.dt (0: automatic)
}
#: integer ranges: a spectrum's components and seed, solver.threads
INTEGER_RANGES = {"components": (1, 100_000),
                  "seed": (0, 2 ** 32 - 1), "threads": (0, 1024)}
#: the most nodes a system may have, and the memory each takes (the state, the integrator's
#: history, the kernel's arrays and the statics' Jacobian, about): the size check's numbers
MAX_NODES = 10_000_000
BYTES_PER_NODE = 2_000


def quantity(value: Any, field_: str, kind: str, *, positive: bool = False,
             error: type[Exception] = ConfigError) -> float:
    """``value`` as a number within ``RANGES[kind]`` (``positive``: also > 0)."""
    lo, hi, unit = RANGES[kind]
    return schema.number(value, field_, positive=positive or lo > 0.0, nonneg=lo == 0.0,
                         minimum=lo, maximum=hi, unit=unit, error=error)


def count(value: Any, field_: str, kind: str, *, text: bool = False,
          error: type[Exception] = ConfigError) -> int:
    """``value`` as an integer within ``INTEGER_RANGES[kind]``."""
    lo, hi = INTEGER_RANGES[kind]
    return schema.integer(value, field_, minimum=lo, maximum=hi, text=text, error=error)


def point_vector(value: Any, field_: str, error: type[Exception] = ConfigError) -> tuple:
    """A position [x, y, z] within ``RANGES["position"]``."""
    return schema.vector(value, field_, 3, bound=RANGES["position"][1], unit="m", error=error)


def pose_vector(value: Any, field_: str, error: type[Exception] = ConfigError) -> tuple:
    """A pose [x, y, z, roll, pitch, yaw]: positions and angles within their ``RANGES``."""
    p, a = RANGES["position"][1], RANGES["angle"][1]
    return schema.vector(value, field_, 6, bound=(p, p, p, a, a, a),
                         unit=("m",) * 3 + ("rad",) * 3, error=error)


#: a run is refused beyond these: output rows (their times alone take 8 bytes each, the CSV
#: about 20 bytes a column) and internal steps (about 1e6 a second on a 30-node line)
MAX_ROWS = 100_000_000
MAX_STEPS = 10_000_000_000


def check_rows(rows: float, field_: str, error: type[Exception] = ConfigError) -> None:
    """Refuse a run of more than :data:`MAX_ROWS` output rows before they are allocated."""
    if not rows <= MAX_ROWS:
        raise error(f"{field_} make {rows:.4g} output rows, whose times alone would need "
                    f"{8 * rows / 1e9:.3g} GB of memory; at most {MAX_ROWS:.0e} rows are "
                    "written (a longer interval or a shorter run)")


def check_steps(span: float, dt: float, field_: str,
                error: type[Exception] = ConfigError) -> None:
    """Refuse a run of more than :data:`MAX_STEPS` internal steps of ``dt`` over ``span`` s
    (it would not end), before its first step."""
    steps = span / dt if dt > 0.0 else math.inf
    if not steps <= MAX_STEPS:
        raise error(f"{field_}: {span:.6g} s in steps of {dt:.6g} s is {steps:.4g} steps; at "
                    f"most {MAX_STEPS:.0e} are run (at about 1e6 steps a second that is "
                    f"{steps / 1e6 / 86400 / 365.25:.3g} years): a longer step or a shorter run")


def check_size(segments: list[int], field_: str = "lines[{i}].segments",
               error: type[Exception] = ConfigError) -> None:
    """Refuse a system of more than :data:`MAX_NODES` nodes (``segments``: each line's) before
    anything is allocated, with its size and the memory it would need; the message names the
    line with the most segments (``field_`` formatted with its index ``i``)."""
    nodes = sum(n + 1 for n in segments)
    if nodes > MAX_NODES:
        i = max(range(len(segments)), key=segments.__getitem__)
        raise error(f"{field_.format(i=i)}: {segments[i]} segments; the system's "
                    f"{len(segments)} line(s) would have {nodes:,} nodes, which need about "
                    f"{nodes * BYTES_PER_NODE / 1e9:.3g} GB of memory; at most {MAX_NODES:,} "
                    f"nodes ({MAX_NODES * BYTES_PER_NODE / 1e9:.3g} GB) are run")


@dataclass(frozen=True)
class Waves:
    """Sea state (``environment.waves``); see :mod:`mooring_ros.core.waves`. Angles in
    degrees (direction of travel from +x), frequencies in Hz."""

    type: str = "none"
    height: float = 0.0             # regular: H, m
    period: float = 0.0             # regular: T, s
    direction: float = 0.0          # deg, toward which the waves travel
    phase: float = 0.0              # regular: deg
    hs: float = 0.0                 # spectra: significant wave height, m
    tp: float = 0.0                 # spectra: peak period, s
    gamma: float = 3.3              # JONSWAP peak enhancement
    seed: int = 0
    components: int = 200
    frequency_range: tuple[float, float] | None = None   # Hz; None: [0.5, 4] / tp
    discretisation: str = "equal_frequency"
    spreading: float = 0.0          # cos^n exponent; 0: long-crested
    file: str = ""                  # record: CSV time,elevation as written in the config
    record: tuple = ()              # record: (times, elevations), read at load
    position: tuple[float, float] = (0.0, 0.0)   # record: where it was measured, m
    max_frequency: float = 0.0      # record: drop components above (Hz); 0: keep all
    table: tuple = ()               # components: rows (f Hz, amplitude m, dir deg, phase deg)
    stretching: str = "wheeler"
    kinematics_dt: float = 0.2      # s between kinematics evaluations (Hermite in between)
    ramp: float = 0.0               # s of smooth start of the sea


@dataclass(frozen=True)
class Environment:
    depth: float                    # m, the seabed at z = -depth (required: no default depth)
    g: float = 9.81
    rho_w: float = 1025.0
    current: tuple[float, float, float] = (0.0, 0.0, 0.0)   # uniform, or the power law's surface
    current_profile: tuple[tuple[float, float, float, float], ...] = ()   # rows z, vx, vy, vz
    current_exponent: float = 0.0   # power law u_s ((z + h) / h)^p; 0: uniform
    waves: Waves = field(default_factory=Waves)

    def sea(self):
        """The :class:`~mooring_ros.core.waves.Sea` of this environment."""
        from . import waves as wv
        w = self.waves
        if w.type == "regular":
            comps = wv.regular(w.height, w.period, w.direction, w.phase)
        elif w.type in wv.SPECTRA:
            comps = wv.irregular(w.type, w.hs, w.tp, w.gamma, w.direction, w.seed,
                                 w.components, w.frequency_range, w.discretisation,
                                 w.spreading)
        elif w.type == "record":
            comps = wv.from_record(np.asarray(w.record[0]), np.asarray(w.record[1]),
                                   self.depth, self.g, w.direction, w.position,
                                   w.max_frequency or None)
        elif w.type == "components":
            comps = wv.from_table(w.table)
        else:
            comps = wv.Components.none()
        if self.current_profile:
            prof = np.array(self.current_profile)
            current = wv.CurrentProfile(prof[:, 0], prof[:, 1:])
        elif self.current_exponent > 0.0:
            current = wv.CurrentProfile.power_law(self.current, self.current_exponent,
                                                  self.depth)
        else:
            current = wv.CurrentProfile.uniform(self.current)
        return wv.Sea(comps, self.depth, self.g, w.stretching, current, w.ramp)


@dataclass(frozen=True)
class Seabed:
    """Seabed contact (thesis 4.80-4.82) and friction (4.83-4.86), per unit line length."""

    stiffness: float = 0.0          # Ksc, N/m^2
    damping: float = 0.0            # Dsc, N s/m^2
    friction_tangential: float = 0.0  # Cft
    friction_normal: float = 0.0       # Cfn
    friction_stiffness: float = 0.0    # Kf of the stick springs, N/m^2 (0: 100 * Ksc)
    stiffness_per_area: float = 0.0    # MoorDyn's kBot, Pa/m: Ksc = kBot D of each line type
    damping_per_area: float = 0.0      # MoorDyn's cBot, Pa s/m: Dsc = cBot D
    bathymetry: Any = None             # a core.bathymetry.Bathymetry (None: flat at -depth)
    contact: str = "preloaded"         # SEABED_CONTACT: where the spring starts (seabed.py)
    friction_model: str = "stick_slip"  # FRICTION_MODELS: the thesis' springs or MoorDyn's
    friction_damping: float = 200.0    # MoorDyn's FricDamp, N s/m per node (friction "moordyn")

    def stiffness_for(self, diameter: float) -> float:
        """Ksc (N/m^2) of a line of hydrodynamic diameter ``diameter``."""
        return self.stiffness + self.stiffness_per_area * diameter

    def damping_for(self, diameter: float) -> float:
        """Dsc (N s/m^2) of a line of hydrodynamic diameter ``diameter``."""
        return self.damping + self.damping_per_area * diameter

    @property
    def has_contact(self) -> bool:
        return self.stiffness > 0.0 or self.stiffness_per_area > 0.0

    @property
    def has_friction(self) -> bool:
        return self.friction_tangential > 0.0 or self.friction_normal > 0.0

    @property
    def stick_stiffness(self) -> float:
        return self.friction_stiffness if self.friction_stiffness > 0.0 else 100.0 * self.stiffness


@dataclass(frozen=True)
class LineType:
    """Cross-section properties of a line (thesis 4.5-4.11)."""

    name: str
    mass_per_length: float          # gamma, kg/m in air
    EA: float                       # N
    diameter: float                 # hydrodynamic diameter D, m
    density: float = 0.0            # rho_c, kg/m^3; 0: gamma / (pi D^2 / 4)
    Cdn: float = 1.2
    Cdt: float = 0.0
    Cmn: float = 1.0
    damping_ratio: float | None = 0.0   # structural damping, fraction of critical (segment mode)
    beta: float | None = None           # or the Rayleigh coefficient of eq. 4.6, s
    compression: bool = False        # chain carries no compression: EA acts only when stretched
    mbl: float | None = None         # minimum breaking strength, N (for utilisation; loads)
    grade: str | None = None         # chain grade R3, R3S, R4, R4S, R5: MBS by DNV-OS-E302
    nominal_diameter: float | None = None   # chain bar / rope diameter d, m (None: diameter)
    EA_table: tuple | None = None    # nonlinear stiffness: rows (strain, tension N) (line_tables)
    BA_table: tuple | None = None    # nonlinear damping: rows (strain rate 1/s, stress Pa)
    EI: float = 0.0                  # bending stiffness, N m^2 (MoorDyn's, Hall et al. 2021)
    EA_d: float = 0.0                # viscoelastic dynamic stiffness, N (0: none)
    BA_d: float = 0.0                # viscoelastic: the dynamic branch's damping, N s
    EA_d_beta: float = 0.0           # viscoelastic: EA_d's growth per N of mean load (-)

    @property
    def rho_c(self) -> float:
        if self.density > 0.0:
            return self.density
        return self.mass_per_length / (math.pi * self.diameter ** 2 / 4.0)

    def submerged_mass_per_length(self, rho_w: float) -> float:
        """gamma_r of eq. 4.8."""
        return (self.rho_c - rho_w) / self.rho_c * self.mass_per_length

    def rayleigh_beta(self, segment_length: float) -> float:
        """beta of eq. 4.6; from a damping ratio, zeta of the segment's axial mode.

        A segment of stiffness EA/l on a node of mass gamma*l has omega = sqrt(EA/gamma)/l, and
        beta = 2 zeta / omega.
        """
        if self.beta is not None:
            return self.beta
        omega = math.sqrt(self.EA / self.mass_per_length) / segment_length
        return 2.0 * (self.damping_ratio or 0.0) / omega


@dataclass(frozen=True)
class Line:
    """A line from point ``end_a`` to point ``end_b`` (see :mod:`mooring_ros.core.network`).

    ``anchor`` and ``fairlead`` are the coordinates of a classic line (end A fixed, in the world
    frame; end B on a body, in its frame); None for other lines of a network.
    """

    name: str
    type: LineType
    length: float                   # unstretched, m
    segments: int = 20
    anchor: tuple[float, float, float] | None = None     # world frame, m
    fairlead: tuple[float, float, float] | None = None   # platform body frame, m
    end_a: str = ""
    end_b: str = ""


@dataclass(frozen=True)
class Solver:
    mode: str = "dynamic"
    integrator: str = "auto"
    dt: float = 0.0                 # internal time step, s; 0: automatic (chosen by tolerance)
    tolerance: float = 1e-3         # relative accuracy of the fairlead tensions (0: off)
    static_friction: bool = True    # statics: seabed friction on the laid part (FAST catenary CB)
    threads: int = 0                # lines' forces: 0 auto, 1 one thread, N lines in parallel


@dataclass(frozen=True)
class MooringConfig:
    name: str
    environment: Environment
    seabed: Seabed
    line_types: dict[str, LineType]
    lines: tuple[Line, ...]
    solver: Solver = field(default_factory=Solver)
    initial_pose: tuple[float, ...] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # x y z roll pitch yaw
    description: str = ""
    bodies: tuple[Body, ...] = ()
    points: tuple[Point, ...] = ()
    failures: tuple[Failure, ...] = ()
    outputs: tuple[str, ...] = ()    # MoorDyn OUTPUTS channels (simulate --channels)
    output_dt: float = 0.0   # s, MoorDyn's dtOut: simulate's output interval (0: its default)
    start_up: StartUp = field(default_factory=StartUp)   # how a dynamic run starts (start_up.py)

    @cached_property
    def is_network(self) -> bool:
        """True unless every line is a classic one (fixed end A, end B on the one body)."""
        return (len(self.bodies) > 1 or bool(self.failures)
                or any(ln.anchor is None or ln.fairlead is None for ln in self.lines))

    def bed_z(self, x, y):
        """The seabed's elevation at (x, y) (scalars or arrays), m: the bathymetry's
        (:mod:`.bathymetry`) on a seabed with one, else the flat bed's -depth."""
        from .bathymetry import bed_z
        b = self.seabed.bathymetry if self.seabed.has_contact else None
        return bed_z(b, self.environment.depth, x, y)

    def point(self, name: str) -> Point:
        for p in self.points:
            if p.name == name:
                return p
        raise KeyError(name)

    def with_solver(self, **changes: Any) -> "MooringConfig":
        solver = replace(self.solver, **changes)
        check_solver(solver, "solver")
        return replace(self, solver=solver)

    def overridden(self, *, mode: str | None = None, integrator: str | None = None,
                   dt: float | None = None, **more: Any) -> "MooringConfig":
        """This config with the solver settings a caller overrides: the one override of
        ``simulate --mode/--integrator/--dt``, a batch case's ``mode``/``integrator``/``dt``
        and mooring_node's parameters of those names. None keeps the config's value; ``dt``
        0 means automatic (the step control picks the step from 0.8 of the stable limit), a
        ``dt`` > 0 is that fixed step; ``more`` (``threads``...) as :meth:`with_solver`."""
        changes = {k: v for k, v in (("mode", mode), ("integrator", integrator), ("dt", dt))
                   if v is not None}
        changes.update(more)
        return self.with_solver(**changes) if changes else self

    def with_start_up(self, **changes: Any) -> "MooringConfig":
        return replace(self, start_up=replace(self.start_up, **changes))

    def with_segments(self, segments: int) -> "MooringConfig":
        return replace(self, lines=tuple(replace(ln, segments=segments) for ln in self.lines))

    def with_environment(self, **changes: Any) -> "MooringConfig":
        return replace(self, environment=replace(self.environment, **changes))

    def with_seabed(self, **changes: Any) -> "MooringConfig":
        return replace(self, seabed=replace(self.seabed, **changes))

    def with_line_type(self, name: str, **changes: Any) -> "MooringConfig":
        lt = replace(self.line_types[name], **changes)
        types = dict(self.line_types, **{name: lt})
        lines = tuple(replace(ln, type=lt) if ln.type.name == name else ln for ln in self.lines)
        return replace(self, line_types=types, lines=lines)


def check_solver(s: Solver, path: str) -> None:
    """The ``solver`` settings' ranges (``path`` names them in the message)."""
    schema.choice(s.mode, f"{path}.mode", MODES)
    schema.choice(s.integrator, f"{path}.integrator", INTEGRATORS)
    time_step(s.dt, f"{path}.dt")
    tol = schema.number(s.tolerance, f"{path}.tolerance", nonneg=True)
    count(s.threads, f"{path}.threads", "threads")
    if tol >= 0.5:
        raise ConfigError(f"{path}.tolerance: a relative accuracy below 0.5 (e.g. 1e-3), got "
                          f"{tol!r}")


def time_step(value: Any, field_: str, *, text: bool = True,
              error: type[Exception] = ConfigError) -> float:
    """A time step (s) a user may give: finite and >= 0, where 0 means automatic (the solver
    picks its step). The one rule of solver.dt, ``--dt``, a batch case's ``dt``, mooring_node's
    ``dt`` and a platform's ``simulation.dt``."""
    lo, hi, unit = RANGES["dt"]
    return schema.number(value, field_, nonneg=True, maximum=hi, unit=unit, text=text,
                         error=error)


def defaults(cls: type, keys: tuple[str, ...] | None = None, **given: Any) -> dict[str, Any]:
    """The defaults of dataclass ``cls``'s fields (:data:`schema.REQUIRED` for a field without
    one), updated with ``given``: the loaders' key tables, so a default is written only in the
    dataclass. ``keys``: only these fields, in this order."""
    out = {}
    for f in fields(cls):
        if keys is not None and f.name not in keys:
            continue
        if f.default is not MISSING:
            out[f.name] = f.default
        elif f.default_factory is not MISSING:
            out[f.name] = f.default_factory()
        else:
            out[f.name] = schema.REQUIRED
    out.update(given)
    return out if keys is None else {k: out[k] for k in keys}
