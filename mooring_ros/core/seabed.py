"""Line-seabed contact (thesis 4.4.3) and stick-slip friction (4.4.4), per node.

Contact, eqs. 4.80-4.82: a node of tributary length Lf and submerged weight w per unit length
indents a horizontal seabed at z = z_bed by delta_S0 = w / Ksc under its own weight. The spring
is set so that a node resting under its own weight sits exactly on z_bed (as the thesis says,
"the elements resting at the seabed will be located at dw"):

    F_sc = Lf [Ksc (z_bed + delta_S0 - z) - Dsc z'],   only when z < z_bed + delta_S0,

clipped at zero so that the seabed never pulls a node down. Anchors and fairleads get no seabed
force: their reactions are then the line's end forces.

Friction, eqs. 4.83-4.86: in the directions tangential and normal to the line (its horizontal
projection), a stiff spring Kf Lf ties each node in contact to an origin p0; the spring force
saturates at Cf F_sc (eqs. 4.85-4.86) and the origin then slides with the node (elastic-plastic
stick-slip, Fig. 4.8). Origins are history: they are updated once per accepted time step by
:meth:`SeabedModel.commit`, never inside integrator stages. A node that leaves the seabed has its
origin reset to where it is.
"""
from __future__ import annotations

import numpy as np

from .config import Seabed


class SeabedModel:
    def __init__(self, seabed: Seabed, z_bed: float, length_node: np.ndarray,
                 w_per_length: np.ndarray, free: np.ndarray):
        self.K = seabed.stiffness
        self.D = seabed.damping
        self.z_bed = z_bed
        self.Lf = length_node
        self.delta0 = w_per_length / self.K if self.K > 0 else np.zeros_like(length_node)
        self.z_contact = z_bed + self.delta0
        self.friction = seabed.has_friction
        self.Cft = seabed.friction_tangential
        self.Cfn = seabed.friction_normal
        self.Kf = seabed.stick_stiffness
        self.free = free
        self.p0 = np.zeros((len(length_node), 2))
        self._basis = None     # (tangent, normal) horizontal unit vectors of the last evaluation
        self._fmax = None      # (tangential, normal) saturation forces of the last evaluation

    def contact(self, r: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Vertical seabed force on every node (eq. 4.82), N."""
        if self.K <= 0.0:
            return np.zeros(len(r))
        pen = self.z_contact - r[:, 2]
        f = self.Lf * (self.K * pen - self.D * v[:, 2])
        return np.where((pen > 0.0) & self.free, np.maximum(f, 0.0), 0.0)

    def reset(self, r: np.ndarray) -> None:
        """Put every spring origin at the node (no friction preload)."""
        self.p0 = r[:, :2].copy()

    def _horizontal_basis(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        th = q[:, :2].copy()
        n = np.linalg.norm(th, axis=1)
        vertical = n < 1e-9
        th[vertical] = (1.0, 0.0)
        n[vertical] = 1.0
        th /= n[:, None]
        nh = np.stack([-th[:, 1], th[:, 0]], axis=1)
        return th, nh

    def friction_force(self, r: np.ndarray, q: np.ndarray, f_contact: np.ndarray) -> np.ndarray:
        """Horizontal friction forces (N, 2) from the stick springs, saturated (eqs. 4.83-4.86)."""
        th, nh = self._horizontal_basis(q)
        d = r[:, :2] - self.p0
        dt = np.einsum("ij,ij->i", d, th)
        dn = np.einsum("ij,ij->i", d, nh)
        k = self.Kf * self.Lf
        on = (f_contact > 0.0) & self.free
        fmax_t = self.Cft * f_contact
        fmax_n = self.Cfn * f_contact
        ft = np.where(on, np.clip(-k * dt, -fmax_t, fmax_t), 0.0)
        fn = np.where(on, np.clip(-k * dn, -fmax_n, fmax_n), 0.0)
        self._basis = (th, nh)
        self._fmax = (fmax_t, fmax_n, on)
        return ft[:, None] * th + fn[:, None] * nh

    def commit(self, r: np.ndarray) -> None:
        """After an accepted step: slide saturated springs and reset nodes off the seabed."""
        if not self.friction or self._basis is None:
            return
        th, nh = self._basis
        fmax_t, fmax_n, on = self._fmax
        k = self.Kf * self.Lf
        d = r[:, :2] - self.p0
        dt = np.clip(np.einsum("ij,ij->i", d, th), -fmax_t / k, fmax_t / k)
        dn = np.clip(np.einsum("ij,ij->i", d, nh), -fmax_n / k, fmax_n / k)
        p0 = r[:, :2] - dt[:, None] * th - dn[:, None] * nh
        self.p0 = np.where(on[:, None], p0, r[:, :2])
