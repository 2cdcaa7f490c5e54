"""Elastic catenary between an anchor and a fairlead, with seabed contact and static friction.

This is the quasi-static line of thesis section 4.4.2: the analytical formulation of FAST's
quasi-static mooring model (Jonkman 2007), solved by Newton-Raphson for the fairlead forces.
It gives the initial reference shape R0 of eq. 4.2 and the quasi-static mode.

Coordinates are in the vertical plane of the line: ``x`` horizontal from the anchor towards the
fairlead, ``z`` up from the anchor. Inputs: horizontal span ``XF`` and vertical span ``ZF`` (m),
unstretched length ``L`` (m), axial stiffness ``EA`` (N), submerged weight per unit length ``W``
(N/m, eq. 4.7-4.8), static seabed friction coefficient ``CB``. Unknowns: horizontal ``HF`` and
vertical ``VF`` fairlead tension components (N).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


class CatenaryError(ValueError):
    """No static catenary exists for the given geometry, or Newton-Raphson failed."""


@dataclass(frozen=True)
class CatenaryResult:
    HF: float          # horizontal fairlead force, N
    VF: float          # vertical fairlead force, N
    HA: float          # horizontal anchor force, N
    VA: float          # vertical anchor force, N
    LB: float          # unstretched length lying on the seabed, m
    XF: float
    ZF: float
    L: float
    EA: float
    W: float
    CB: float
    iterations: int

    @property
    def fairlead_tension(self) -> float:
        return math.hypot(self.HF, self.VF)

    @property
    def anchor_tension(self) -> float:
        return math.hypot(self.HA, self.VA)

    @property
    def profile_type(self) -> str:
        if self.XF == 0.0:
            return "vertical" if self.LB == 0.0 else "vertical-slack"
        return "touchdown" if self.LB > 0.0 else "suspended"

    def profile(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Stretched shape at unstretched arc lengths ``s`` from the anchor: x, z, tension."""
        s = np.asarray(s, dtype=float)
        HF, VF, W, EA, L, LB, CB = self.HF, self.VF, self.W, self.EA, self.L, self.LB, self.CB
        V = VF - W * (L - s)                         # vertical force at s (hanging part)
        x = np.zeros_like(s)
        z = np.zeros_like(s)
        on_bed = s < LB
        hang = ~on_bed
        if LB > 0.0:
            # laid part: tension HF - CB W (LB - s), clipped at zero (Jonkman 2007, eq. B-3)
            s0 = max(LB - HF / (CB * W), 0.0) if CB > 0.0 else 0.0
            sb = np.where(on_bed, s, LB)
            sl = np.maximum(sb - s0, 0.0)
            integral = HF * sl - CB * W * ((LB - s0) ** 2 - (LB - np.maximum(sb, s0)) ** 2) / 2
            x_bed = sb + integral / EA
            x = np.where(on_bed, x_bed, x)
            xB = float(LB + (HF * (LB - s0) - CB * W * (LB - s0) ** 2 / 2) / EA)
            VB = 0.0
        else:
            xB, VB = 0.0, VF - W * L
        sig = np.where(hang, s - LB, 0.0)
        Vh = np.where(hang, V, VB)
        if HF > 0.0:
            xh = xB + HF / W * (np.arcsinh(Vh / HF) - math.asinh(VB / HF)) + HF * sig / EA
            zh = (HF / W * (np.sqrt(1 + (Vh / HF) ** 2) - math.sqrt(1 + (VB / HF) ** 2))
                  + (VB * sig + W * sig ** 2 / 2) / EA)
        else:   # vertical line
            xh = np.full_like(s, xB)
            zh = sig + (VB * sig + W * sig ** 2 / 2) / EA
        x = np.where(hang, xh, x)
        z = np.where(hang, zh, z)
        T_bed = np.maximum(HF - CB * W * (LB - s), 0.0) if CB > 0.0 else np.full_like(s, HF)
        T = np.where(hang, np.hypot(HF, Vh), T_bed)
        return x, z, T


def _residual(HF: float, VF: float, XF: float, ZF: float, L: float, EA: float, W: float,
              CB: float, seabed: bool) -> tuple[float, float]:
    """Span errors of the elastic catenary equations (Jonkman 2007, eqs. 2-3 and B-1/B-2)."""
    if seabed and VF < W * L:
        LB = L - VF / W
        X = LB + HF / W * math.asinh(VF / HF) + HF * L / EA
        if CB > 0.0:
            lam = LB - HF / (CB * W)
            X += CB * W / (2 * EA) * (-LB * LB + lam * max(lam, 0.0))
        Z = HF / W * (math.sqrt(1 + (VF / HF) ** 2) - 1) + VF * VF / (2 * EA * W)
    else:
        Va = VF - W * L
        X = HF / W * (math.asinh(VF / HF) - math.asinh(Va / HF)) + HF * L / EA
        Z = (HF / W * (math.sqrt(1 + (VF / HF) ** 2) - math.sqrt(1 + (Va / HF) ** 2))
             + (VF * L - W * L * L / 2) / EA)
    return X - XF, Z - ZF


def _vertical(ZF: float, L: float, EA: float, W: float, seabed: bool) -> CatenaryResult:
    """Zero horizontal span: a taut vertical tendon (TLP) or a line hanging straight down."""
    VF = EA * (ZF - L) / L + W * L / 2       # ZF = L + (VF L - W L^2 / 2) / EA
    if VF - W * L >= 0.0:
        return CatenaryResult(0.0, VF, 0.0, VF - W * L, 0.0, 0.0, ZF, L, EA, W, 0.0, 0)
    if not seabed:
        raise CatenaryError(
            f"vertical line: fairlead {ZF:.4g} m above the anchor is too close for a tendon of "
            f"{L:.4g} m (it would be in compression) and the anchor is not on the seabed")
    Ls = (math.sqrt(1 + 2 * W * ZF / EA) - 1) * EA / W    # ZF = Ls + W Ls^2 / (2 EA)
    return CatenaryResult(0.0, W * Ls, 0.0, 0.0, L - Ls, 0.0, ZF, L, EA, W, 0.0, 0)


def solve(XF: float, ZF: float, L: float, EA: float, W: float, CB: float = 0.0,
          seabed: bool = True, guess: tuple[float, float] | None = None,
          tol: float = 1e-10, max_iter: int = 100) -> CatenaryResult:
    """Solve the static elastic catenary for the fairlead forces.

    ``seabed`` says the anchor lies on a horizontal seabed, so that the line may rest on it;
    ``guess`` warm-starts Newton-Raphson with a previous (HF, VF).
    """
    for name, v in (("L", L), ("EA", EA), ("W", W)):
        if not (v > 0.0 and math.isfinite(v)):
            raise CatenaryError(f"catenary: {name} must be a positive number, got {v!r}")
    if not (math.isfinite(XF) and math.isfinite(ZF)):
        raise CatenaryError(f"catenary: spans must be finite, got XF={XF!r}, ZF={ZF!r}")
    if XF < 0.0:
        raise CatenaryError(f"catenary: horizontal span XF must be >= 0, got {XF!r}")
    if ZF <= 0.0:
        raise CatenaryError(
            f"catenary: the fairlead must be above the anchor, got vertical span ZF={ZF:.6g} m")
    if XF <= 1e-9 * L:
        return _vertical(ZF, L, EA, W, seabed)
    if seabed and XF + 1e-9 * L < L - ZF:
        raise CatenaryError(
            f"catenary: no static shape: the line ({L:.6g} m) is longer than the horizontal "
            f"span plus the height ({XF:.6g} + {ZF:.6g} m) by more than the height; it would "
            "have to double back on the seabed")
    CB = CB if seabed else 0.0

    if guess is not None and guess[0] > 0.0:
        HF, VF = guess
    else:
        if math.hypot(XF, ZF) >= L:
            lam = 0.2
        else:
            lam = math.sqrt(3 * ((L * L - ZF * ZF) / (XF * XF) - 1))
        HF = max(abs(W * XF / (2 * lam)), 1e-6 * W * L)
        VF = W / 2 * (ZF / math.tanh(lam) + L)

    scale = max(W * L, 1e-12)
    for it in range(1, max_iter + 1):
        rx, rz = _residual(HF, VF, XF, ZF, L, EA, W, CB, seabed)
        if abs(rx) < tol * L and abs(rz) < tol * L:
            break
        # Jacobian by central differences (the equations switch branch at touchdown)
        hH = 1e-7 * max(HF, scale * 1e-3)
        hV = 1e-7 * max(abs(VF), scale * 1e-3)
        a = _residual(HF + hH, VF, XF, ZF, L, EA, W, CB, seabed)
        b = _residual(max(HF - hH, HF * 0.5), VF, XF, ZF, L, EA, W, CB, seabed)
        dH = HF + hH - max(HF - hH, HF * 0.5)
        c = _residual(HF, VF + hV, XF, ZF, L, EA, W, CB, seabed)
        d = _residual(HF, VF - hV, XF, ZF, L, EA, W, CB, seabed)
        J = np.array([[(a[0] - b[0]) / dH, (c[0] - d[0]) / (2 * hV)],
                      [(a[1] - b[1]) / dH, (c[1] - d[1]) / (2 * hV)]])
        try:
            step = np.linalg.solve(J, [-rx, -rz])
        except np.linalg.LinAlgError as exc:
            raise CatenaryError(f"catenary: singular Jacobian at HF={HF:.6g}, VF={VF:.6g}") from exc
        # keep HF positive and limit the step (Jonkman's safeguards)
        f = 1.0
        while HF + f * step[0] <= 0.0:
            f *= 0.5
        HF, VF = HF + f * step[0], VF + f * step[1]
        if not (math.isfinite(HF) and math.isfinite(VF)):
            break
    else:
        it = max_iter + 1
    if it > max_iter or not (math.isfinite(HF) and math.isfinite(VF)):
        raise CatenaryError(
            f"catenary: Newton-Raphson did not converge in {max_iter} iterations "
            f"(XF={XF:.6g} m, ZF={ZF:.6g} m, L={L:.6g} m, EA={EA:.6g} N, W={W:.6g} N/m)")

    if seabed and VF < W * L:
        LB = L - VF / W
        HA = max(HF - CB * W * LB, 0.0)
        VA = 0.0
    else:
        LB, HA, VA = 0.0, HF, VF - W * L
    return CatenaryResult(HF, VF, HA, VA, LB, XF, ZF, L, EA, W, CB, it)
