"""Line-seabed contact (thesis 4.4.3) and stick-slip friction (4.4.4), per node.

Contact, eqs. 4.80-4.82, two conventions (``seabed.contact``, :func:`contact_level`):

- ``preloaded`` (the YAML default: what OPASS did). Thesis section 4.4.3: "Indentation of the
  line into the seabed due to self-weight is: delta_S0 = gamma_r g / Ksc (4.80)"; the seabed acts
  on node i only when "Z_i < (d_w - delta_S0) (4.81)", with the force of eq. 4.82, "Thus, the
  elements resting at the seabed will be located at d_w. If the elastic forces compensate only
  part of the weight of the element, the node will be located between d_w and d_w - delta_S0."
  The spring starts delta_S0 = w / Ksc below the bed, so a node resting under its own weight
  sits exactly on z_bed:

      F_sc = Lf [Ksc (z_bed + delta_S0 - z) - Dsc z'],   only when z < z_bed + delta_S0;

- ``surface`` (MoorDyn's, Line.cpp; the default of MoorDyn files): the spring starts at the bed
  surface, F_sc = Lf [Ksc (z_bed - z) - Dsc z'] when z < z_bed, so a resting node sinks
  w / Ksc into the bed (MoorDyn's kb d = Ksc: 3 mm for doubled_line.dat's chain, 3 cm for the
  ECN chain on its soft bed).

Either force is clipped at zero so that the seabed never pulls a node down. Anchors and
fairleads get no seabed force: their reactions are then the line's end forces.

Friction, eqs. 4.83-4.86: in the directions tangential and normal to the line (its horizontal
projection), a stiff spring Kf Lf ties each node in contact to an origin p0; the spring force
saturates at Cf F_sc (eqs. 4.85-4.86) and the origin then slides with the node (elastic-plastic
stick-slip, Fig. 4.8). Origins are history: they are updated once per accepted time step by
:meth:`SeabedModel.commit`, never inside integrator stages. A node that leaves the seabed has its
origin reset to where it is.

MoorDyn's friction instead (``seabed.friction_model: moordyn``, Line.cpp; docs/
moordyn_internals.md section 3): a damper on the node's horizontal velocity s, saturated at the
Coulomb level, F_f = min(s mu c_f, mu F_sc) against the horizontal velocity (mu the one friction
coefficient, c_f FricDamp per node, StatDynFricScale 1), no springs and no history.

On a seabed with bathymetry (:mod:`mooring_ros.core.bathymetry`) z_bed is the bed's elevation
under the node, z_bed(x, y), queried where the node is (:func:`~.kernel.bed.bed_height`); the
contact force stays vertical, as MoorDyn's.

This class holds the parameters and the spring origins; the forces are computed in
:func:`mooring_ros.core.kernel.nodal_forces` and the origins updated by
:func:`mooring_ros.core.kernel.commit_friction`.
"""
from __future__ import annotations

import numpy as np

from . import kernel
from .config import Seabed


class SeabedModel:
    """Per-node seabed parameters (K, D, Kf per unit length: a line type's own Ksc = kBot D when
    given per area) and the stick-spring origins."""

    def __init__(self, seabed: Seabed, z_bed: float, length_node: np.ndarray,
                 w_per_length: np.ndarray, free: np.ndarray, diameter_node: np.ndarray):
        d = np.asarray(diameter_node, dtype=float)
        self.K = seabed.stiffness + seabed.stiffness_per_area * d
        self.D = seabed.damping + seabed.damping_per_area * d
        self.z_bed = z_bed
        self.Lf = length_node
        self.z_contact = contact_level(seabed.contact, z_bed, self.K, w_per_length)
        # MoorDyn's spring: a resting node sits w / Ksc below the bed (preloaded: on it)
        self.sink = (contact_level("preloaded", 0.0, self.K, w_per_length)
                     if seabed.contact == "surface" else None)
        # the kernel's bathymetry table: heights above z_bed ((1, 1): a flat bed, no query)
        self.bed = (seabed.bathymetry.table(z_bed) if seabed.bathymetry is not None
                    and np.any(self.K > 0.0) else np.zeros((1, 1)))
        self.friction = seabed.has_friction
        self.Cft = seabed.friction_tangential
        self.Cfn = seabed.friction_normal
        self.Kf = (np.full_like(self.K, seabed.friction_stiffness)
                   if seabed.friction_stiffness > 0.0 else 100.0 * self.K)
        if seabed.friction_model == "moordyn":   # the kernel's mark: Kf < 0 is -FricDamp
            self.Kf = np.full_like(self.K, -seabed.friction_damping)
        self.free = free
        self.p0 = np.zeros((len(length_node), 2))

    def settle(self, r: np.ndarray) -> None:
        """With MoorDyn's spring, lower the nodes of a static guess ``r`` that lie on the bed
        (or below it) to where they rest, w / Ksc into it, in place: a Newton start at the
        spring's kink (contact begins exactly at the bed) sees no bed stiffness there. The
        preloaded spring's guess is left as it is (its resting nodes sit on the bed)."""
        if self.sink is not None:
            level = self.contact_at(r)           # (with bathymetry: the bed under each node)
            on = self.free & (r[:, 2] <= level + 1e-9 * (1.0 + abs(self.z_bed)))
            r[on, 2] = level[on] - self.sink[on]

    def reset(self, r: np.ndarray) -> None:
        """Put every spring origin at the node (no friction preload)."""
        self.p0 = r[:, :2].copy()

    def contact_at(self, r: np.ndarray) -> np.ndarray:
        """The contact levels of the nodes at ``r`` (z_contact on a flat bed)."""
        if self.bed.shape[0] < 2:
            return self.z_contact
        h = kernel.bed_heights(self.bed, np.ascontiguousarray(r), np.empty(len(r)))
        return self.z_contact + h


def contact_level(convention: str, z_bed: float, K: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The height below which the seabed spring of each node acts (eqs. 4.80-4.81): the bed
    plus the self-weight indentation w / Ksc for ``preloaded`` (a buoyant node, w < 0, never
    rests on the seabed: no preload), the bed itself for ``surface`` (MoorDyn)."""
    if convention == "surface":
        return np.full(np.shape(K), float(z_bed))
    delta0 = np.where(K > 0.0, np.maximum(w, 0.0) / np.where(K > 0.0, K, 1.0), 0.0)
    return z_bed + delta0
