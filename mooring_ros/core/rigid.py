"""Rods and free bodies of a MoorDyn v2 file simulated by the package's compiled schemes.

:class:`RigidSystem` lays the objects' states out as rows of the schemes' position and velocity
arrays (:mod:`.kernel.rigid`: a rod's end A and axis, a body's reference point and two axes)
and advances them with :func:`.kernel.advance_rk4` (or any scheme of :mod:`.kernel.schemes`)
through the same force evaluation as the lines (:func:`.kernel.forces._accel`, here with no
line nodes). Free objects start at rest at their input pose (MoorDyn with ``TmaxIC 0``); fixed
ones are held there, and coupled rods follow their motion input (``motion``: MoorDyn's 6
coordinates of a Coupled rod, end A's x y z and roll pitch yaw turning the input axis, or the 3
of end A of a CoupledPinned one, whose axis is free), on the cubic Hermite path of the
positions and velocities at each step's ends (:mod:`.rigid_drive`); without a motion input
they are held at their input pose.

Waves and a current profile (``model.sea``) act at the rod nodes as on the line nodes: the sea
is evaluated at the nodes' predicted positions every ``model.kinematics_dt`` s
(:class:`~.rod_fluid.RodKinematics`) and interpolated in time at every stage
(:func:`.kernel.forces.fluid_at`) into the kernel's ``node_Uf``, ``node_Af``, ``node_eta``.

Channels as MoorDyn's (docs/moordyn_internals.md section 4): ``ROD<n>P{X,Y,Z}`` (end A),
``ROD<n>R{X,Y}`` (degrees: roll -phi sin(beta), pitch phi cos(beta), phi the axis's inclination
from vertical, beta its heading), ``ROD<n>V{X,Y,Z}``, ``ROD<n>F{X,Y,Z}``/``M{X,Y,Z}`` (net force
and moment about end A, no inertia; of a coupled rod, less its inertial reaction: the load on
its driver, :meth:`RigidSystem.rod_force`), ``ROD<n>SUB`` (mean submerged fraction of its nodes),
``ROD<n>N<k>P{X,Y,Z}``; ``BODY<n>P{X,Y,Z}``, ``R{X,Y,Z}`` (degrees), ``V{X,Y,Z}``,
``RV{X,Y,Z}`` (deg/s), ``F{X,Y,Z}``, ``M{X,Y,Z}``.
"""
from __future__ import annotations

import logging
import math
import re
from pathlib import Path

import numpy as np

from . import kernel
from .kinematics import (Pose, Twist, euler_from_quaternion, quaternion_from_euler,
                         rotation_matrix)
from .moordyn_text import MoorDynFileError
from .rigid_drive import RodDrive, hermite, pin_acceleration, pinned_to_coupled
from .rigid_model import RigidModel
from .rod_fluid import RodKinematics

_KIND = {"fixed": 0, "coupled": 0, "free": 1, "pinned": 2, "coupled_pinned": 2}


def load_model(path: str | Path) -> RigidModel:
    """The rods and free bodies of the MoorDyn file ``path`` (:mod:`.moordyn_rods`)."""
    from .moordyn_file import parse

    path = Path(path)
    parsed = parse(path.read_text(), path.name, folder=path.parent, rigid=True)
    for w in parsed.warnings:
        logging.getLogger("mooring_ros.config").warning(w)
    if parsed.rigid is None:
        raise MoorDynFileError(f"{path.name}: no rods and no free bodies")
    rods, bodies = parsed.rigid
    scheme = (parsed.config.get("solver") or {}).get("integrator", "rk4")
    if scheme != "rk4":
        logging.getLogger("mooring_ros.config").warning(
            f"{path.name}: tScheme -> {scheme}: rods and free bodies are stepped with RK4 here")
    env = parsed.config["environment"]
    bed = parsed.config.get("seabed") or {}
    cur = env.get("current", (0.0, 0.0, 0.0))
    sea, kdt = None, 0.2
    if isinstance(cur, dict) or env.get("waves"):
        from .config import _current, waves_from_dict
        from .model import Environment
        extra = _current(cur, env["depth"]) if isinstance(cur, dict) else {"current": cur}
        waves = waves_from_dict(env.get("waves"), env["depth"], path.parent)
        e = Environment(depth=env["depth"], g=env["g"], rho_w=env["rho_w"], waves=waves,
                        **extra)
        sea, kdt = e.sea(), waves.kinematics_dt
        cur = e.current
    return RigidModel(tuple(rods.values()), tuple(bodies.values()), g=env["g"],
                      rho_w=env["rho_w"], depth=env["depth"], current=tuple(cur),
                      kb=bed.get("stiffness_per_area", 3.0e6),
                      cb=bed.get("damping_per_area", 3.0e5),
                      dt=float((parsed.config.get("solver") or {}).get("dt", 0.0)),
                      sea=sea, kinematics_dt=kdt)


def _empty_lines(rigid, Uf, Af, eta_f) -> kernel.LineArrays:
    """Lines' arrays without lines, whose fluid arrays are the rod nodes' (``fluid_at`` of
    the schemes fills them)."""
    f0, i0, b0 = np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.bool_)
    v0, p0 = np.zeros((0, 3)), np.zeros((0, 2))
    return kernel.new_line_arrays(i0, f0, f0, f0, f0, f0, f0, b0, f0, Uf, f0, f0, f0, f0, b0,
                                  False, f0, 0.0, 0.0, p0, v0, f0, v0.copy(), f0, f0, p0, f0, f0,
                                  b0, f0, f0, f0, i0, f0, f0, i0, np.zeros(1, dtype=np.int64),
                                  i0, np.zeros((0, 5)), f0, v0, Af, eta_f, f0,
                                  np.zeros((1, 1)), np.zeros((1, 2)),       # flat bed, no
                                  np.array([0, 1], dtype=np.int64),         # EA/BA tables
                                  np.zeros((0, 2), dtype=np.int64), f0,     # nor EI
                                  rigid, np.zeros((0, 6)))                  # nor viscoelastic


class RigidSystem:
    """The rods and bodies of a :class:`~.rigid_model.RigidModel`, stepped in time; ``motion``
    (rod name -> a source of ``coordinates(t)``, sampled from ``t_zero``: :mod:`.rigid_drive`)
    moves its coupled rods."""

    def __init__(self, model: RigidModel, dt: float | None = None, motion: dict | None = None,
                 t_zero: float = 0.0):
        self.model = model
        self.dt = float(dt or model.dt or 0.002)
        bodies = {b.name: i for i, b in enumerate(model.bodies)}
        rows = 3 * len(model.bodies) + 2 * len(model.rods)
        r = np.zeros((rows, 3))
        self.body_row = np.arange(len(model.bodies), dtype=np.int64) * 3
        self.rod_row = 3 * len(model.bodies) + 2 * np.arange(len(model.rods), dtype=np.int64)
        M0 = np.zeros((len(model.bodies), 6, 6))
        bp = np.zeros((len(model.bodies), 14))
        for i, b in enumerate(model.bodies):
            k = self.body_row[i]
            R = rotation_matrix(quaternion_from_euler(*b.pose[3:]))
            r[k] = b.pose[:3]
            r[k + 1], r[k + 2] = R[:, 0], R[:, 2]
            M0[i] = _body_mass(b, model.rho_w)
            bp[i, 0], bp[i, 1], bp[i, 2:5], bp[i, 5:11] = b.mass, b.volume, b.cg, b.CdA
            bp[i, 11:14] = b.inertia
        rp = np.zeros((len(model.rods), 8))
        local = np.zeros((len(model.rods), 6))
        ptr = np.zeros(len(model.rods) + 1, dtype=np.int64)
        rod_body = np.full(len(model.rods), -1, dtype=np.int64)
        for i, rod in enumerate(model.rods):
            a, b = np.array(rod.end_a, dtype=float), np.array(rod.end_b, dtype=float)
            L = float(np.linalg.norm(b - a))
            q = (b - a) / L
            t = rod.type
            rp[i] = (t.diameter, t.mass_per_length, t.Cd, t.Ca, t.CdEnd, t.CaEnd, L,
                     rod.segments)
            ptr[i + 1] = ptr[i] + rod.segments + 1
            k = self.rod_row[i]
            if rod.body:
                j = bodies[rod.body]
                rod_body[i] = j
                local[i, :3], local[i, 3:] = a, q
                bk = self.body_row[j]
                R = np.column_stack([r[bk + 1], np.cross(r[bk + 2], r[bk + 1]), r[bk + 2]])
                r[k], r[k + 1] = r[bk] + R @ a, R @ q
            else:
                r[k], r[k + 1] = a, q
        nodes = int(ptr[-1])
        nr, nb = len(model.rods), len(model.bodies)
        kinds = np.array([_KIND[x.kind] for x in model.rods], dtype=np.int64)
        bkind = np.array([1 if b.kind == "free" else 0 for b in model.bodies], dtype=np.int64)
        env = np.array([model.g, model.rho_w, model.depth, model.kb, model.cb, *model.current],
                       dtype=float)
        i0 = np.zeros(0, dtype=np.int64)
        # the arrays by name, shared with the kernel's structure (not copies): what it
        # writes, these show
        self.arrays = A = dict(
            rod_row=self.rod_row, rod_kind=kinds, rod_body=rod_body, rod_local=local, rod_p=rp,
            rod_ptr=ptr, node_r=np.zeros((nodes, 3)), node_v=np.zeros((nodes, 3)),
            node_F=np.zeros((nodes, 3)), node_vof=np.zeros(nodes), rod_F6=np.zeros((nr, 6)),
            rod_M6=np.zeros((nr, 6, 6)), rod_sub=np.zeros(nr), rod_w=np.zeros((nr, 3)),
            rod_C6=np.zeros((nr, 6)),
            body_row=self.body_row, body_kind=bkind, body_M0=M0, body_p=bp,
            body_F6=np.zeros((nb, 6)), body_M6=np.zeros((nb, 6, 6)), body_w=np.zeros((nb, 3)),
            env=env, att_node=i0, att_kind=i0, att_obj=i0, att_local=np.zeros((0, 3)),
            att_F=np.zeros((0, 3)), node_Uf=np.tile(env[5:8], (nodes, 1)),
            node_Af=np.zeros((nodes, 3)), node_eta=np.zeros(nodes), rod_aA=np.zeros((nr, 3)))
        self.rigid = kernel.new_rigid_arrays(*(A[f] for f in kernel.rigid.RIGID_FIELDS))
        self.data = _empty_lines(self.rigid, A["node_Uf"], A["node_Af"], A["node_eta"])
        self.r, self.v = r, np.zeros_like(r)
        self.t = 0.0
        self._none = (np.zeros((0, 3)),) * 4
        q0 = np.array([r[k + 1] for k in self.rod_row]).reshape(-1, 3)
        self.drive = RodDrive(model, motion or {}, q0, self.rod_row, t_zero, self.body_row)
        self.rod_a6 = np.zeros((nr, 6))       # driven rods' accelerations (end A, angular)
        self.body_a6 = np.zeros((nb, 6))      # driven bodies' (reference point, angular)
        self.pinned = pinned_to_coupled(model)  # (rod, body): rods pinned to coupled bodies
        if self.drive:
            self.drive.place(self.r, self.v, 0.0)
        self.kin = None
        self.evaluate()
        if model.sea is not None:
            self.kin = RodKinematics(model.sea, nodes, model.kinematics_dt, 0.0)
            self.kin.start(0.0, A["node_r"])
            self._fluid(0.0)
            self.evaluate()

    def _fluid(self, t: float) -> None:
        """The rod nodes' fluid at time t from the kinematics window."""
        k = self.kin
        kernel.forces.fluid_at(t, k.coef, k.t0, max(k.t1 - k.t0, 1e-300), self.arrays["node_Uf"],
                               self.arrays["node_Af"], self.arrays["node_eta"])

    def evaluate(self) -> np.ndarray:
        """The accelerations of the state (and every object's loads, kept for the outputs)."""
        acc = np.zeros_like(self.r)
        kernel.forces._accel(self.r, self.v, self.data, acc)
        self.acc = acc
        return acc

    def advance(self, duration: float) -> None:
        """Advance by ``duration`` s in steps of at most dt (classic RK4, as MoorDyn's); with
        waves, in pieces that end at the kinematics windows' edges."""
        if self.kin is None and not self.drive:
            n = max(1, int(math.ceil(duration / self.dt - 1e-9)))
            c = self._none
            i0 = np.zeros(0, dtype=np.int64)
            kernel.advance_rk4(n, duration / n, self.t, self.r, self.v, c[0], c[1], c[2], c[3],
                               self.t, 1.0, i0, i0, np.zeros((0, 3)), self.data, False,
                               np.zeros((4, 0, 7)), 0.0, 1.0)
            self.t += duration
            self.evaluate()
            return
        end = self.t + duration
        while self.t < end - 1e-12:
            stop = end
            if self.kin is not None:
                if self.t >= self.kin.t1 - 1e-12:
                    self.kin.advance(self.arrays["node_r"], self.arrays["node_v"])
                stop = min(stop, self.kin.t1)
            n = max(1, int(math.ceil((stop - self.t) / self.dt - 1e-9)))
            self._steps(n, (stop - self.t) / n)
            self.t = stop
            self.evaluate()
        if self.kin is not None:
            self.kin.forget()

    def _steps(self, n: int, h: float) -> None:
        """n RK4 steps of h from self.t, the driven rows on their path, the fluid in time."""
        fluid = self.kin is not None
        coef = self.kin.coef if fluid else np.zeros((4, 0, 7))
        kt0 = self.kin.t0 if fluid else 0.0
        kH = (self.kin.t1 - self.kin.t0) if fluid else 1.0
        i0 = np.zeros(0, dtype=np.int64)
        if not self.drive:
            c = self._none
            kernel.advance_rk4(n, h, self.t, self.r, self.v, c[0], c[1], c[2], c[3], self.t,
                               1.0, i0, i0, np.zeros((0, 3)), self.data, fluid, coef, kt0, kH)
            return
        t = self.t
        x0, v0 = self.drive.state(t)
        for _ in range(n):
            x1, v1 = self.drive.state(t + h)
            c = hermite(x0, v0, x1, v1, h)
            for kind, i, a6 in self.drive.accelerations(t, t + h):
                if kind == "body":
                    self.body_a6[i] = a6
                    self._pins(i)
                    continue
                self.rod_a6[i] = a6
                self.arrays["rod_aA"][i] = a6[:3]
            kernel.advance_rk4(1, h, t, self.r, self.v, c[0], c[1], c[2], c[3], t, h,
                               self.drive.rows, i0, np.zeros((0, 3)), self.data, fluid, coef,
                               kt0, kH)
            t += h
            x0, v0 = x1, v1

    def _pins(self, b: int) -> None:
        """The pins' accelerations (``rod_aA``) of the rods pinned to coupled body ``b`` by
        its motion's (``body_a6``), at its pose of now."""
        k = self.body_row[b]
        for i, j in self.pinned:
            if j == b:
                self.arrays["rod_aA"][i] = pin_acceleration(
                    self.body_a6[b], self.r[k + 1], self.r[k + 2], self.arrays["rod_local"][i])

    # ------------------------------------------------------------------ outputs
    def free_bodies(self) -> tuple[str, ...]:
        """The free bodies' MoorDyn names ("Body1", ...)."""
        return tuple(b.name.capitalize() for b in self.model.bodies if b.kind == "free")

    def free_body_state(self, name: str) -> tuple[Pose, Twist]:
        """:meth:`body_state` of the body named ``name`` ("Body1" or "body1")."""
        return self.body_state(_named(self.model.bodies, name, "body"))

    def rods(self) -> tuple[str, ...]:
        """The rods' MoorDyn names ("Rod1", ...)."""
        return tuple(r.name.capitalize() for r in self.model.rods)

    def rod_nodes(self, i) -> np.ndarray:
        """World positions of rod ``i``'s nodes (N + 1, 3), end A first (``i``: its index or
        name, "Rod1" or "rod1")."""
        if isinstance(i, str):
            i = _named(self.model.rods, i, "rod")
        A = self.arrays
        return A['node_r'][A['rod_ptr'][i]:A['rod_ptr'][i + 1]].copy()

    def body_pose(self, i: int) -> np.ndarray:
        """x y z roll pitch yaw (m, rad) of body ``i``."""
        k = self.body_row[i]
        e1, e3 = self.r[k + 1], self.r[k + 2]
        R = np.column_stack([e1, np.cross(e3, e1), e3])
        return np.concatenate([self.r[k], _euler(R)])

    def body_state(self, i: int) -> tuple[Pose, Twist]:
        """Body ``i``'s pose (its reference point, body-to-world quaternion) and twist (the
        reference point's velocity and the angular velocity, world axes, as the package's
        motion inputs): what a node publishes as its odometry."""
        k = self.body_row[i]
        pose = self.body_pose(i)
        return (Pose(np.array(pose[:3]), quaternion_from_euler(*pose[3:])),
                Twist(self.v[k].copy(), self.arrays["body_w"][i].copy()))

    def rod_force(self, i: int) -> np.ndarray:
        """Rod ``i``'s net force and moment about end A (6,): every load but its inertia; of
        a coupled rod, less its inertial reaction M6 a6 (a6: end A's acceleration and the
        angular one, the driven rod's by its motion, a CoupledPinned rod's own), the load it
        puts on what drives it, as MoorDyn-C 2.7.2's ``Step`` returns it for a coupled rod
        (without the centripetal forces of its rotation, as there: a 37.5 t, 25 m column
        pitching 5 degrees at 12 s would get some 500 N of them)."""
        A = self.arrays
        F6 = A["rod_F6"][i].copy()
        if self.model.rods[i].kind in ("coupled", "coupled_pinned"):
            a6 = self.rod_a6[i].copy()
            if self.model.rods[i].kind == "coupled_pinned":
                k = self.rod_row[i]
                a6[3:] = np.cross(self.r[k + 1], self.acc[k + 1])
            F6 -= A["rod_M6"][i] @ a6
        return F6

    def body_force(self, i: int) -> np.ndarray:
        """Body ``i``'s net force and moment about its reference point (6,), every load but
        its inertia (its rods' included); of a coupled body, the load of what it carries on
        its driver, as MoorDyn-C 2.7.2's ``Step`` returns it: its rods' loads less their
        inertial reaction (M6 a6, a6 by its motion), without the body's own weight, buoyancy,
        drag and mass (the driver's to model)."""
        A = self.arrays
        F6 = A["body_F6"][i].copy()
        b = self.model.bodies[i]
        if b.kind == "coupled":
            k = self.body_row[i]
            R = np.column_stack([self.r[k + 1], np.cross(self.r[k + 2], self.r[k + 1]),
                                 self.r[k + 2]])
            RR = np.zeros((6, 6))
            RR[:3, :3] = RR[3:, 3:] = R
            own = RR @ A["body_M0"][i] @ RR.T
            F6 -= _own_loads(b, R, self.v[k], A["body_w"][i], self.model)
            F6 -= (A["body_M6"][i] - own) @ self.body_a6[i]
        return F6

    def cylinders(self) -> list[tuple[str, np.ndarray, np.ndarray, float, float]]:
        """Each rod as a cylinder to draw (RViz CYLINDER markers, Rerun): (name, centre (3),
        quaternion (x, y, z, w) turning the z axis onto the rod's axis, length, diameter)."""
        out = []
        for i, rod in enumerate(self.model.rods):
            k = self.rod_row[i]
            q = self.r[k + 1] / np.linalg.norm(self.r[k + 1])
            L = float(self.arrays["rod_p"][i, 6])
            out.append((rod.name, self.r[k] + 0.5 * L * q, _z_onto(q), L, rod.type.diameter))
        return out

    def channel(self, name: str) -> float:
        """The value of MoorDyn channel ``name`` (see the module docstring)."""
        u = name.upper()
        m = re.fullmatch(r"(ROD|BODY)(\d+)(?:N(\d+))?([A-Z]+)", u)
        if m is None:
            raise ValueError(f"channel {name!r}: not a ROD<n>... or BODY<n>... channel")
        kind, num, node, q = m.group(1), int(m.group(2)), m.group(3), m.group(4)
        objs = self.model.rods if kind == "ROD" else self.model.bodies
        names = [o.name for o in objs]
        if f"{kind.lower()}{num}" not in names:
            raise ValueError(f"channel {name!r}: no {kind.lower()} {num}")
        i = names.index(f"{kind.lower()}{num}")
        R = _Named(self.arrays)
        xyz = {"X": 0, "Y": 1, "Z": 2}
        if node is not None and kind == "ROD":
            n = R.rod_ptr[i] + int(node)
            if n >= R.rod_ptr[i + 1]:
                raise ValueError(f"channel {name!r}: rod {num} has no node {node}")
            src = {"P": R.node_r, "V": R.node_v, "F": R.node_F}
            if len(q) == 2 and q[0] in src and q[1] in xyz:
                return float(src[q[0]][n, xyz[q[1]]])
            raise ValueError(f"channel {name!r}: unknown quantity {q!r}")
        if kind == "ROD":
            k = self.rod_row[i]
            if q == "SUB":
                return float(R.rod_sub[i])
            F6 = self.rod_force(i)
            table = {"P": self.r[k], "V": self.v[k], "F": F6[:3], "M": F6[3:], "A": self.acc[k],
                     "RV": np.degrees(R.rod_w[i])}
            if q in ("RX", "RY"):
                qv = self.r[k + 1]
                phi = math.acos(max(-1.0, min(1.0, qv[2])))
                beta = math.atan2(qv[1], qv[0])
                return math.degrees(-phi * math.sin(beta) if q == "RX"
                                    else phi * math.cos(beta))
        else:
            k = self.body_row[i]
            pose = self.body_pose(i)
            F6 = self.body_force(i)
            table = {"P": pose[:3], "R": np.degrees(pose[3:]), "V": self.v[k],
                     "RV": np.degrees(R.body_w[i]), "F": F6[:3], "M": F6[3:], "A": self.acc[k]}
        if q[-1] in xyz and q[:-1] in table:
            return float(table[q[:-1]][xyz[q[-1]]])
        raise ValueError(f"channel {name!r}: unknown quantity {q!r}")

    def run(self, duration: float, dt_out: float, channels) -> tuple[np.ndarray, np.ndarray]:
        """(times (n,), channel values (n, len(channels))) from now over ``duration`` s."""
        n = int(round(duration / dt_out))
        times = self.t + dt_out * np.arange(n + 1)
        out = np.empty((n + 1, len(channels)))
        out[0] = [self.channel(c) for c in channels]
        for k in range(1, n + 1):
            self.advance(dt_out)
            out[k] = [self.channel(c) for c in channels]
        return times, out


def _named(objs, name: str, what: str) -> int:
    """The index of the object named ``name`` (case-insensitive) among ``objs``."""
    names = [o.name for o in objs]
    if name.lower() not in names:
        raise ValueError(f"{what}: unknown {what} {name!r} (defined: "
                         f"{', '.join(n.capitalize() for n in names) or 'none'})")
    return names.index(name.lower())


def _z_onto(q: np.ndarray) -> np.ndarray:
    """The shortest rotation (x, y, z, w) taking the z axis onto the unit vector q."""
    w = 1.0 + q[2]
    if w < 1e-12:                       # q = -z: half a turn about x
        return np.array([1.0, 0.0, 0.0, 0.0])
    v = np.array([-q[1], q[0], 0.0, w])          # (z x q, 1 + z.q), normalised
    return v / np.linalg.norm(v)


def _euler(R: np.ndarray) -> np.ndarray:
    """roll, pitch, yaw of the rotation R (R = Rz Ry Rx, as kinematics)."""
    w = math.sqrt(max(0.0, 1.0 + R[0, 0] + R[1, 1] + R[2, 2])) / 2.0
    if w > 1e-6:
        q = np.array([(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                      (R[1, 0] - R[0, 1]) / (4 * w), w])
    else:
        q = np.array([math.sqrt(max(0.0, 1 + R[0, 0] - R[1, 1] - R[2, 2])) / 2, 0, 0, 0])
        q[1] = (R[0, 1] + R[1, 0]) / (4 * q[0])
        q[2] = (R[0, 2] + R[2, 0]) / (4 * q[0])
        q[3] = (R[2, 1] - R[1, 2]) / (4 * q[0])
    return np.array(euler_from_quaternion(q / np.linalg.norm(q)))


def _own_loads(b, R: np.ndarray, v: np.ndarray, w: np.ndarray, model) -> np.ndarray:
    """A body's own loads about its reference point (6,) as :func:`.kernel.rigid.rigid_accel`
    sums them: weight and buoyancy at its CG, its drag, less the inertial forces of its own
    rotation."""
    F = np.zeros(6)
    fz = model.rho_w * model.g * b.volume - b.mass * model.g
    cg = R @ np.array(b.cg, dtype=float)
    F[2] = fz
    F[3], F[4] = cg[1] * fz, -cg[0] * fz
    u = np.concatenate([np.array(model.current) - v, -w])
    F += 0.5 * model.rho_w * np.array(b.CdA) * np.abs(u) * u
    fc = b.mass * np.cross(w, np.cross(w, cg))
    Icg = R @ np.diag(b.inertia) @ R.T
    F[:3] -= fc
    F[3:] -= np.cross(cg, fc) + np.cross(w, Icg @ w)
    return F


def _body_mass(b, rho: float) -> np.ndarray:
    """A body's 6x6 mass about its reference point in body axes: its mass at the CG (parallel
    axes), its inertia about the CG, plus the added mass rho V Ca on the diagonal."""
    M = np.zeros((6, 6))
    c = np.array(b.cg, dtype=float)
    C = np.array([[0, -c[2], c[1]], [c[2], 0, -c[0]], [-c[1], c[0], 0]])
    m = b.mass
    M[:3, :3] = m * np.eye(3)
    M[:3, 3:] = -m * C
    M[3:, :3] = m * C
    M[3:, 3:] = np.diag(b.inertia) - m * C @ C
    M += np.diag(rho * b.volume * np.array(b.Ca, dtype=float))
    return M


class _Named:
    """The arrays of a dict by attribute (the kernel's field names)."""

    def __init__(self, arrays: dict):
        self.__dict__.update(arrays)
