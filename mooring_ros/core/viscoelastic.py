"""MoorDyn-C's viscoelastic line model (``ElasticMod`` 2, issue 24 item 4): the line types'
``EA_d`` / ``BA_d`` into the kernel's per-segment array, the state rows and their start.

A line type with a dynamic stiffness ``EA_d`` (MoorDyn ``EA`` as ``EAs|EAd``; ``BA`` as
``BAs|BAd`` gives the dynamic branch's damping ``BA_d``, zero if not given) has on each of
its segments the standard linear solid of :mod:`.kernel.visco`: a static stiffness ``EA``
(EAs) reached after relaxation, the stiffness ``EA_d`` against fast stretching. Its state,
the static branch's stretch dl_1 per segment, is one state row per segment after the line
nodes' (velocity column 0), advanced with the nodes by the dynamic schemes. The statics, the
start and the quasi-static mode see the static law EAs (the tension of a held line); the
dynamic start is the relaxed state of the start's node positions (dl_1 with zero rate, as
MoorDyn-C's initial relaxation leaves it), or with MoorDyn's unrelaxed start (TmaxIC 0) the
whole stretch on the static branch, as MoorDyn-C 2.7.2 starts it then.
"""
from __future__ import annotations

import numpy as np

#: columns of the kernel's ``vis``: state row (-1: none), EA_d, EA_1, BA_d, BA_s, rate
_COLS = 6


def pack(types, n_nodes: int, beta_EA) -> np.ndarray:
    """``vis`` (n_seg, 6) for the segments' line types ``types`` (in segment order), or no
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
        vis[k] = (row, EAd, EAd * EAs / (EAd - EAs), t.BA_d, beta_EA[k], 0.0)
        row += 1
    return vis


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
    1/s (zero: not viscoelastic): the explicit schemes' step must stay below about 2 / rate."""
    if not len(vis):
        return np.zeros(n_seg)
    on = vis[:, 0] >= 0
    return np.where(on, (vis[:, 1] + vis[:, 2]) / np.maximum(vis[:, 3] + vis[:, 4], 1e-300),
                    0.0)


def fast_beta(vis: np.ndarray, beta: np.ndarray) -> np.ndarray:
    """The Rayleigh coefficient (s) of the segments against fast stretching, for the stable
    step: a viscoelastic segment meets EA_d with its two dashpots in series, BAs BAd /
    (BAs + BAd) (the direct dependence of its force on the stretch rate); others keep
    ``beta``."""
    on = vis[:, 0] >= 0
    c = vis[:, 3] * vis[:, 4] / np.maximum(vis[:, 3] + vis[:, 4], 1e-300)
    return np.where(on, c / np.maximum(vis[:, 1], 1e-300), beta)


def extend(vis: np.ndarray, a: np.ndarray, l0: np.ndarray, r: np.ndarray, v: np.ndarray,
           relaxed: bool = True):
    """The state (r, v) of the nodes with the viscoelastic rows after them, at the relaxed
    state of the nodes' positions: dl_1 = EA_d dl / (EA_d + EA_1), dl the segment's stretch
    (the static branch carries the static tension EAs dl / l0), as MoorDyn-C's initial
    relaxation leaves it; not ``relaxed`` (MoorDyn's unrelaxed start, TmaxIC 0): dl_1 = dl,
    the whole stretch on the static branch, the dynamic spring unstretched (MoorDyn-C 2.7.2's
    start, measured: its first tensions EA_1 dl / l0 BAd / (BAd + BAs) to 0.2 %)."""
    m = n_rows(vis)
    n = r.shape[0]
    R, V = np.zeros((n + m, 3)), np.zeros((n + m, 3))
    R[:n], V[:n] = r, v
    for k in np.nonzero(vis[:, 0] >= 0)[0]:
        dl = float(np.linalg.norm(r[a[k] + 1] - r[a[k]])) - l0[k]
        V[int(vis[k, 0]), 0] = vis[k, 1] * dl / (vis[k, 1] + vis[k, 2]) if relaxed else dl
    return R, V


def parse(r, n: int, ea: str, ba: str, p: str, num) -> dict | None:
    """MoorDyn's viscoelastic ``EA`` ``EAs|EAd`` (ElasticMod 2) with ``BA`` ``BAs|BAd`` (or one
    BAs): the static and dynamic stiffness and damping (this module), or None for a
    plain ``EA``. ``EAs|alphaMBL|vbeta`` (ElasticMod 3, the mean-load dependent dynamic
    stiffness) is refused by name; a ``BA`` pair needs the ``EA`` pair. ``r``: the file's
    reader (its ``err``), ``n`` the line, ``p`` the line type's name, ``num`` its number
    reader (:mod:`.moordyn_file`)."""
    if "|" not in ea:
        if "|" in ba:
            raise r.err(n, f"{p} BA/-zeta {ba!r}: a viscoelastic damping pair BAs|BAd needs "
                           "EA as EAs|EAd")
        return None
    parts = ea.split("|")
    if len(parts) == 3:
        raise r.err(n, f"{p} EA {ea!r}: MoorDyn's mean-load dependent viscoelastic stiffness "
                       "(EAs|alphaMBL|vbeta, ElasticMod 3) is not supported; give EAs|EAd")
    if len(parts) != 2:
        raise r.err(n, f"{p} EA {ea!r}: a viscoelastic EA is EAs|EAd")
    EAs = num(r, n, parts[0], f"{p} EA (static, EAs)", positive=True)
    EAd = num(r, n, parts[1], f"{p} EA (dynamic, EAd)", positive=True)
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
    return {"EA": parts[0], "BA": bs[0], "EA_d": EAd, "BA_d": BAd}
