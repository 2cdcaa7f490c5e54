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
from numba import njit

from .schema import MooringInputError


class CatenaryError(MooringInputError, ValueError):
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
    # an anchor raised ``ha`` above the seabed, the line touching it: the arc from the anchor
    # down to the touchdown vertex (arc length sA, horizontal extent dA), then ``rest``
    ha: float = 0.0
    sA: float = 0.0
    dA: float = 0.0
    rest: "CatenaryResult | None" = None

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
        if self.rest is not None:
            return self._raised_profile(s)
        if self.XF == 0.0 and LB > 0.0:
            # vertical-slack: the hanging part straight above the anchor, the slack laid on
            # the seabed out and back (a hairpin along +x), so that it ends at the anchor
            on_bed = s < LB
            sig = np.maximum(s - LB, 0.0)
            x = np.where(on_bed, np.where(s <= LB / 2, s, LB - s), 0.0)
            z = np.where(on_bed, 0.0, sig + W * sig ** 2 / (2 * EA))
            return x, z, np.where(on_bed, 0.0, W * sig)
        if HF > 0.0:
            x, z, T = np.empty_like(s), np.empty_like(s), np.empty_like(s)
            _profile(s, HF, VF, W, EA, L, LB, CB, x, z, T)
            return x, z, T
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

    def _raised_profile(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        H, W, sA, dA, ha = self.HA, self.W, self.sA, self.dA, self.ha
        xr, zr, Tr = self.rest.profile(np.maximum(s - sA, 0.0))
        sig = np.maximum(sA - s, 0.0)            # arc length from the vertex up to the anchor
        EA = self.EA
        if H > 0.0:
            xa = dA - H / W * np.arcsinh(W * sig / H) - H * sig / EA
            za = -ha + H / W * (np.sqrt(1 + (W * sig / H) ** 2) - 1) + W * sig ** 2 / (2 * EA)
        else:
            xa, za = np.zeros_like(s), -ha + sig + W * sig ** 2 / (2 * EA)
        arc = s < sA
        return (np.where(arc, xa, dA + xr), np.where(arc, za, zr - ha),
                np.where(arc, np.hypot(H, W * sig), Tr))


@njit(cache=True)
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


@njit(cache=True)
def _profile(s, HF, VF, W, EA, L, LB, CB, x, z, T):
    """CatenaryResult.profile for HF > 0 (touchdown or suspended), compiled; the same
    equations as its array form (Jonkman 2007, eqs. 2-3 and B-3)."""
    if LB > 0.0:
        s0 = max(LB - HF / (CB * W), 0.0) if CB > 0.0 else 0.0
        xB = LB + (HF * (LB - s0) - CB * W * (LB - s0) ** 2 / 2) / EA
        VB = 0.0
    else:
        s0, xB, VB = 0.0, 0.0, VF - W * L
    aB, cB = math.asinh(VB / HF), math.sqrt(1 + (VB / HF) ** 2)
    for i in range(s.shape[0]):
        si = s[i]
        if si < LB:
            sl = max(si - s0, 0.0)
            integral = HF * sl - CB * W * ((LB - s0) ** 2 - (LB - max(si, s0)) ** 2) / 2
            x[i] = si + integral / EA
            z[i] = 0.0
            T[i] = max(HF - CB * W * (LB - si), 0.0) if CB > 0.0 else HF
        else:
            sig = si - LB
            V = VF - W * (L - si)
            x[i] = xB + HF / W * (math.asinh(V / HF) - aB) + HF * sig / EA
            z[i] = HF / W * (math.sqrt(1 + (V / HF) ** 2) - cB) + (VB * sig + W * sig ** 2 / 2) / EA
            T[i] = math.hypot(HF, V)


@njit(cache=True)
def _newton(HF, VF, XF, ZF, L, EA, W, CB, seabed, tol, max_iter):
    """Newton-Raphson on (HF, VF) with a central-difference Jacobian (the equations switch
    branch at touchdown) and Jonkman's safeguard keeping HF positive.

    Returns (HF, VF, iterations, status): status 0 converged, 1 not converged, 2 singular.
    """
    scale = max(W * L, 1e-12)
    for it in range(1, max_iter + 1):
        rx, rz = _residual(HF, VF, XF, ZF, L, EA, W, CB, seabed)
        if abs(rx) < tol * L and abs(rz) < tol * L:
            return HF, VF, it, 0
        hH = 1e-7 * max(HF, scale * 1e-3)
        hV = 1e-7 * max(abs(VF), scale * 1e-3)
        lo = max(HF - hH, HF * 0.5)
        a0, a1 = _residual(HF + hH, VF, XF, ZF, L, EA, W, CB, seabed)
        b0, b1 = _residual(lo, VF, XF, ZF, L, EA, W, CB, seabed)
        c0, c1 = _residual(HF, VF + hV, XF, ZF, L, EA, W, CB, seabed)
        d0, d1 = _residual(HF, VF - hV, XF, ZF, L, EA, W, CB, seabed)
        dH = HF + hH - lo
        j00, j01 = (a0 - b0) / dH, (c0 - d0) / (2 * hV)
        j10, j11 = (a1 - b1) / dH, (c1 - d1) / (2 * hV)
        det = j00 * j11 - j01 * j10
        if det == 0.0 or not math.isfinite(det):
            return HF, VF, it, 2
        s0 = (-rx * j11 + rz * j01) / det
        s1 = (-rz * j00 + rx * j10) / det
        f = 1.0
        while HF + f * s0 <= 0.0:
            f *= 0.5
        HF, VF = HF + f * s0, VF + f * s1
        if not (math.isfinite(HF) and math.isfinite(VF)):
            return HF, VF, it, 1
    return HF, VF, max_iter + 1, 1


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
          tol: float = 1e-10, max_iter: int = 100, anchor_height: float = 0.0) -> CatenaryResult:
    """Solve the static elastic catenary for the fairlead forces.

    ``seabed`` says there is a horizontal seabed, ``anchor_height`` (m) below the anchor, on
    which the line may rest; ``guess`` warm-starts Newton-Raphson with a previous (HF, VF).
    """
    if seabed and anchor_height > 0.0:
        return _raised(XF, ZF, L, EA, W, CB, anchor_height, guess, tol, max_iter)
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

    HF, VF, it, status = _newton(HF, VF, XF, ZF, L, EA, W, CB, seabed, tol, max_iter)
    if status == 2:
        raise CatenaryError(f"catenary: singular Jacobian at HF={HF:.6g}, VF={VF:.6g}")
    if status == 1:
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


def _raised(XF: float, ZF: float, L: float, EA: float, W: float, CB: float, ha: float,
            guess, tol: float, max_iter: int) -> CatenaryResult:
    """An anchor ``ha`` above the seabed: free-hanging unless that shape dips below the seabed.

    Otherwise the line runs from the anchor down to a touchdown vertex on the seabed (a
    catenary arc of horizontal tension H that rises ha over the horizontal extent dA, of
    unstretched length sA), then on as an anchored-on-seabed catenary from that
    vertex (span XF - dA, height ZF + ha, length L - sA). H is the anchor-end horizontal force of
    that second part (less than HF by the static friction on its laid length): a fixed point,
    iterated (the arc elastic, as the rest: :func:`_arc`).
    """
    free = solve(XF, ZF, L, EA, W, 0.0, seabed=False, guess=guess, tol=tol, max_iter=max_iter)
    if free.VA >= 0.0 or free.HF <= 0.0:
        return free                                  # rises from the anchor: clear of the bed
    s_vertex = L - free.VF / W
    if float(free.profile(np.array([s_vertex]))[1][0]) >= -ha:
        return free                                  # its lowest point is above the seabed
    H = free.HF
    rest_guess = None
    for it in range(1, max_iter + 1):
        sA, dA = _arc(H, W, EA, ha)
        if sA >= L or dA >= XF:
            raise CatenaryError(
                f"catenary: no static shape for an anchor {ha:.4g} m above the seabed "
                f"(XF={XF:.6g} m, ZF={ZF:.6g} m, L={L:.6g} m)")
        rest = solve(XF - dA, ZF + ha, L - sA, EA, W, CB, seabed=True, guess=rest_guess,
                     tol=tol, max_iter=max_iter)
        rest_guess = (rest.HF, rest.VF)
        converged = abs(rest.HA - H) <= tol * max(rest.HF, W * L)
        H = rest.HA
        if converged:
            break
    else:
        raise CatenaryError(f"catenary: the touchdown of a raised anchor ({ha:.4g} m above the "
                            f"seabed) did not converge in {max_iter} iterations")
    sA, dA = _arc(H, W, EA, ha)
    return CatenaryResult(rest.HF, rest.VF, H, -W * sA, rest.LB, XF, ZF, L, EA, W, CB, it,
                          ha=ha, sA=sA, dA=dA, rest=rest)


def _arc(H: float, W: float, EA: float, ha: float) -> tuple[float, float]:
    """Unstretched length and horizontal extent of the elastic catenary arc that rises ``ha``
    from its vertex with horizontal tension ``H`` (Jonkman 2007's equations from the vertex)."""
    s = math.sqrt(ha * ha + 2.0 * ha * H / W)            # inextensible estimate
    for _ in range(50):
        u = W * s / H if H > 0.0 else math.inf
        if H > 0.0:
            f = H / W * (math.sqrt(1.0 + u * u) - 1.0) + W * s * s / (2 * EA) - ha
            df = u / math.sqrt(1.0 + u * u) + W * s / EA
        else:
            f, df = s + W * s * s / (2 * EA) - ha, 1.0 + W * s / EA
        s -= f / df
        if abs(f) <= 1e-13 * max(ha, 1.0):
            break
    x = H / W * math.asinh(W * s / H) + H * s / EA if H > 0.0 else 0.0
    return s, x
