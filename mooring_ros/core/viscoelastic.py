"""MoorDyn-C's viscoelastic line model (``ElasticMod`` 2 and 3, issue 24 item 4): the line
types' ``EA_d`` / ``BA_d`` / ``EA_d_beta`` into the kernel's per-segment array, the state rows
and their start.

A line type with a dynamic stiffness ``EA_d`` (MoorDyn ``EA`` as ``EAs|EAd``; ``BA`` as
``BAs|BAd`` gives the dynamic branch's damping ``BA_d``, zero if not given) has on each of
its segments the standard linear solid of :mod:`.kernel.visco`: a static stiffness ``EA``
(EAs) reached after relaxation, the stiffness ``EA_d`` against fast stretching. MoorDyn's
``EAs|alphaMBL|vbeta`` (ElasticMod 3) makes the dynamic stiffness grow with the mean load:
``EA_d`` = alphaMBL (N, the dynamic stiffness at no load), ``EA_d_beta`` = vbeta (-), EA_d =
alphaMBL + vbeta T_mean with T_mean the static branch's force (:mod:`.kernel.visco`). Its
state, the static branch's stretch dl_1 per segment, is one state row per segment after the
line nodes' (velocity column 0), advanced with the nodes by the dynamic schemes. The statics,
the start and the quasi-static mode see the static law EAs (the tension of a held line); the
dynamic start is the relaxed state of the start's node positions (dl_1 with zero rate, as
MoorDyn-C's initial relaxation leaves it), or with MoorDyn's unrelaxed start (TmaxIC 0) the
whole stretch on the static branch, as MoorDyn-C 2.7.2 starts it then.
"""
from __future__ import annotations

import numpy as np

#: columns of the kernel's ``vis``: state row (-1: none), EA_d, EA_1, BA_d, BA_s, rate,
#: vbeta, EA_s, the stable step's EA_d
_COLS = 9

#: the mean load (a fraction of EAs: a 10 % static strain) at which a mean-load dependent
#: type without an ``mbl`` has the largest dynamic stiffness the automatic step allows for
STRAIN_CAP = 0.1


def pack(types, n_nodes: int, beta_EA) -> np.ndarray:
    """``vis`` (n_seg, 9) for the segments' line types ``types`` (in segment order), or no
    rows when no type is viscoelastic; ``beta_EA`` the segments' static damping BA_s (cEA)."""
    if not any(t.EA_d for t in types):
        return np.zeros((0, _COLS))
    vis = np.zeros((len(types), _COLS))
    vis[:, 0] = -1.0
    row = n_nodes
    for k, t in enumerate(types):
        if not t.EA_d:
            continue
        EAs, EAd = t.EA, t.EA_d
        vis[k, :6] = (row, EAd, EAd * EAs / (EAd - EAs), t.BA_d, beta_EA[k], 0.0)
        vis[k, 6:] = (t.EA_d_beta, EAs, stiffest(t))
        row += 1
    return vis


def stiffest(t) -> float:
    """The largest dynamic stiffness of line type ``t`` the stable step is set for: EA_d, or
    with a mean-load dependence EA_d + EA_d_beta T at a mean load T of the type's ``mbl`` (or
    of :data:`STRAIN_CAP` EAs when it has none)."""
    if not t.EA_d_beta:
        return t.EA_d
    return t.EA_d + t.EA_d_beta * (t.mbl if t.mbl else STRAIN_CAP * t.EA)


def check(cfg, n_vis: int, fluid_varies: bool) -> None:
    """Refuse by name what the viscoelastic lines do not run with: the quasi-static mode (the
    static law would silently replace the model; the statics take EAs) and waves or a
    depth-varying current (their kinematics windows hold the nodes' rows alone)."""
    if not n_vis:
        return
    from .schema import ConfigError
    names = sorted({ln.type.name for ln in cfg.lines if ln.type.EA_d})
    if cfg.solver.mode != "dynamic":
        raise ConfigError(f"solver.mode: {cfg.solver.mode!r} with the viscoelastic line "
                          f"type(s) {', '.join(names)} (EA_d) is not supported; use dynamic")
    if fluid_varies:
        raise ConfigError(f"environment: waves or a depth-varying current with the "
                          f"viscoelastic line type(s) {', '.join(names)} (EA_d) are not "
                          "supported yet")


def n_rows(vis: np.ndarray) -> int:
    """The number of state rows (viscoelastic segments)."""
    return int(np.count_nonzero(vis[:, 0] >= 0)) if len(vis) else 0


def relaxation_rate(vis: np.ndarray, n_seg: int) -> np.ndarray:
    """Per segment the rate (EA_d + EA_1) / (BA_d + BA_s) of the static branch's relaxation,
    1/s (zero: not viscoelastic): the explicit schemes' step must stay below about 2 / rate;
    with a mean-load dependent EA_d the larger of its rates at no load and at the stable
    step's EA_d (EA_d + EA_1 = EA_d^2 / (EA_d - EAs) is convex in EA_d)."""
    if not len(vis):
        return np.zeros(n_seg)
    on = vis[:, 0] >= 0
    k = vis[:, 1] + vis[:, 2]
    if np.any(vis[:, 6] > 0.0):     # EA_d of the mean load: EA_d^2 / (EA_d - EAs) at its ends
        top = vis[:, 8] ** 2 / np.maximum(vis[:, 8] - vis[:, 7], 1e-300)
        k = np.where(vis[:, 6] > 0.0, np.maximum(k, top), k)
    return np.where(on, k / np.maximum(vis[:, 3] + vis[:, 4], 1e-300), 0.0)


def fast_beta(vis: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """The Rayleigh coefficient (s) of the segments against fast stretching, for the stable
    step: a viscoelastic segment meets EA_d with its two dashpots in series, BAs BAd /
    (BAs + BAd) (the direct dependence of its force on the stretch rate; EA_d the stable
    step's, as the mode's frequency); others keep ``beta``."""
    on = vis[:, 0] >= 0
    c = vis[:, 3] * vis[:, 4] / np.maximum(vis[:, 3] + vis[:, 4], 1e-300)
    return np.where(on, c / np.maximum(vis[:, 8], 1e-300), beta)


def extend(vis: np.ndarray, a: np.ndarray, l0: np.ndarray, r: np.ndarray, v: np.ndarray,
           relaxed: bool = True):
    """The state (r, v) of the nodes with the viscoelastic rows after them, at the relaxed
    state of the nodes' positions: dl_1 = EA_d dl / (EA_d + EA_1), dl the segment's stretch
    (the static branch carries the static tension EAs dl / l0), as MoorDyn-C's initial
    relaxation leaves it; not ``relaxed`` (MoorDyn's unrelaxed start, TmaxIC 0): dl_1 = dl,
    the whole stretch on the static branch, the dynamic spring unstretched (MoorDyn-C 2.7.2's
    start, measured: its first tensions EA_1 dl / l0 BAd / (BAd + BAs) to 0.2 %). A mean-load
    dependent segment held at dl > 0 has the mean load EAs dl / l0, so EA_d = alphaMBL +
    vbeta EAs dl / l0 there."""
    m = n_rows(vis)
    n = r.shape[0]
    R, V = np.zeros((n + m, 3)), np.zeros((n + m, 3))
    R[:n], V[:n] = r, v
    for k in np.nonzero(vis[:, 0] >= 0)[0]:
        dl = float(np.linalg.norm(r[a[k] + 1] - r[a[k]])) - l0[k]
        EAd, EA1 = vis[k, 1], vis[k, 2]
        if vis[k, 6] > 0.0 and dl > 0.0 and relaxed:    # held: the mean load EAs dl / l0
            EAd = EAd + vis[k, 6] * vis[k, 7] * dl / l0[k]
            EA1 = EAd * vis[k, 7] / (EAd - vis[k, 7])
        V[int(vis[k, 0]), 0] = EAd * dl / (EAd + EA1) if relaxed else dl
    return R, V


def parse(r, n: int, ea: str, ba: str, p: str, num) -> dict | None:
    """MoorDyn's viscoelastic ``EA`` ``EAs|EAd`` (ElasticMod 2) or ``EAs|alphaMBL|vbeta``
    (ElasticMod 3, the mean-load dependent dynamic stiffness: ``EA_d`` alphaMBL, N, and
    ``EA_d_beta`` vbeta, dimensionless; a vbeta of 0 is ElasticMod 2, as in MoorDyn-C) with
    ``BA`` ``BAs|BAd`` (or one BAs): the static and dynamic stiffness and damping (this
    module), or None for a plain ``EA``; a ``BA`` pair needs a viscoelastic ``EA``. ``r``: the
    file's reader (its ``err``), ``n`` the line, ``p`` the line type's name, ``num`` its number
    reader (:mod:`.moordyn_file`)."""
    if "|" not in ea:
        if "|" in ba:
            raise r.err(n, f"{p} BA/-zeta {ba!r}: a viscoelastic damping pair BAs|BAd needs "
                           "EA as EAs|EAd or EAs|alphaMBL|vbeta")
        return None
    parts = ea.split("|")
    if len(parts) not in (2, 3):
        raise r.err(n, f"{p} EA {ea!r}: a viscoelastic EA is EAs|EAd or EAs|alphaMBL|vbeta")
    EAs = num(r, n, parts[0], f"{p} EA (static, EAs)", positive=True)
    if len(parts) == 3:             # ElasticMod 3: EA_d = alphaMBL + vbeta T_mean
        EAd = num(r, n, parts[1], f"{p} EA (dynamic at no load, alphaMBL)", positive=True)
        vbeta = num(r, n, parts[2], f"{p} EA (dynamic per mean load, vbeta)", nonneg=True)
        if EAd <= EAs:
            raise r.err(n, f"{p} EA {ea!r}: the dynamic stiffness at no load alphaMBL must "
                           f"exceed the static EAs ({EAd!r} <= {EAs!r})")
    else:
        EAd = num(r, n, parts[1], f"{p} EA (dynamic, EAd)", positive=True)
        vbeta = 0.0
    if EAd <= EAs:
        raise r.err(n, f"{p} EA {ea!r}: the dynamic stiffness EAd must exceed the static "
                       f"EAs ({EAd!r} <= {EAs!r})")
    bs = ba.split("|")
    if len(bs) > 2:
        raise r.err(n, f"{p} BA/-zeta {ba!r}: a viscoelastic BA is BAs|BAd")
    BAs = num(r, n, bs[0], f"{p} BA/-zeta (static, BAs)")
    BAd = num(r, n, bs[1], f"{p} BA/-zeta (dynamic, BAd)", nonneg=True) if len(bs) == 2 \
        else 0.0
    if BAs == 0.0 and BAd == 0.0:
        raise r.err(n, f"{p} BA/-zeta {ba!r}: the viscoelastic model needs damping "
                       "(BAs + BAd > 0)")
    if BAd == 0.0:          # (MoorDyn-C says so too, and goes on)
        r.warn(n, f"{p} BA/-zeta {ba!r}: the viscoelastic model with no damping on the "
                  "dynamic stiffness (BAd = 0)")
    return {"EA": parts[0], "BA": bs[0], "EA_d": EAd, "BA_d": BAd,
            **({"EA_d_beta": vbeta} if vbeta else {})}
