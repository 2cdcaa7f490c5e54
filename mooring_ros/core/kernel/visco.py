"""MoorDyn's viscoelastic axial model (MoorDyn-C ``ElasticMod`` 2: ``EA`` given as
``EAs|EAd``, ``BA`` as ``BAs|BAd``; ``ElasticMod`` 3: ``EAs|alphaMBL|vbeta``, the dynamic
stiffness dependent on the mean load), compiled: the standard linear solid of Hall et al.'s
polyester model (IOWTC2023-87578) on each segment.

A segment's stretch dl = l - l0 is the sum of two springs in series: the static branch's
stretch dl_1 (stiffness EA_1, in parallel with a dashpot BAs) and the dynamic spring EA_d (in
parallel with a dashpot BAd). EA_1 = EA_d EAs / (EA_d - EAs) makes the series stiffness of the
two springs EAs, so a segment held still relaxes to the static tension EAs dl / l0; a fast
stretch first meets the dynamic stiffness EA_d. The force balance of the two branches gives
the rate of the state (per segment):

    dl_1' = (EA_d dl - (EA_d + EA_1) dl_1 + BAd dl') / (BAd + BAs)

and the segment's axial force is EA_1 dl_1 / l0 (none when the whole segment is slack,
dl < 0) plus the static branch's damping BAs dl_1' / l0.

With a mean-load dependent dynamic stiffness (vbeta > 0) EA_d = alphaMBL + vbeta T_mean, the
mean load T_mean the static branch's spring force EA_1 dl_1 / l0 (the stretch dl_1 follows the
segment's stretch through the relaxation, (BAd + BAs) / (EA_d + EA_1) its time constant, so
its force is the load filtered of the fast part): with EA_1 itself a function of EA_d, EA_d is
the larger root of EA_d^2 - (alphaMBL + EAs + vbeta s) EA_d + alphaMBL EAs = 0, s = EAs dl_1 /
l0 (:func:`mean_load_stiffness`); with the static branch compressed (dl_1 < 0) the mean load
is zero, EA_d = alphaMBL, as MoorDyn-C 2.7.2 takes them.

The state dl_1 of segment k is the velocity column 0 of the state row ``vis[k, 0]`` (rows
after the nodes', advanced by each scheme as the nodes' velocities are, with dl_1' as its
acceleration); ``vis[k]`` = (row or -1, EA_d (alphaMBL), EA_1 (of that EA_d), BAd, BAs, dl_1'
written, vbeta (0: a constant EA_d), EAs, the largest EA_d of the stable step). An evaluation
on node arrays alone (no state rows: the statics, the start) takes the static law EAs with the
damping BAs, which the caller keeps in the segment's EA and cEA.
"""
from __future__ import annotations

import math

from numba import njit


@njit(cache=True)
def mean_load_stiffness(alpha, vbeta, EAs, s):
    """(EA_d, EA_1) of a mean-load dependent segment whose static branch carries s = EAs
    dl_1 / l0 >= 0 (N): EA_d = alpha + vbeta EA_1 dl_1 / l0 solved with EA_1 = EA_d EAs /
    (EA_d - EAs), the larger root (EA_d > EAs as alpha > EAs), its excess over EAs written
    without cancellation."""
    b = vbeta * s
    h = 0.5 * (alpha - EAs + b + math.sqrt((alpha - EAs) ** 2 + b * (2.0 * (alpha + EAs) + b)))
    return EAs + h, (EAs + h) * EAs / h


@njit(cache=True)
def visco_force(vis, k, row, v, ln, l0, ldot):
    """Axial force of viscoelastic segment k (stretched length ``ln``, stretch rate ``ldot``)
    from its state dl_1 = v[row, 0]; writes dl_1' into vis[k, 5]."""
    EAd, EA1, BAd, BAs = vis[k, 1], vis[k, 2], vis[k, 3], vis[k, 4]
    dl = ln - l0
    dl1 = v[row, 0]
    if vis[k, 6] > 0.0 and dl1 >= 0.0:        # EA_d of the mean load (ElasticMod 3)
        EAd, EA1 = mean_load_stiffness(EAd, vis[k, 6], vis[k, 7], vis[k, 7] * dl1 / l0)
    rate = (EAd * dl - (EAd + EA1) * dl1 + BAd * ldot) / (BAd + BAs)
    vis[k, 5] = rate
    T = EA1 * dl1 / l0 if dl >= 0.0 else 0.0
    return T + BAs * rate / l0


@njit(cache=True)
def visco_rates(vis, acc):
    """The state rows' accelerations: dl_1' of each viscoelastic segment (column 0)."""
    for k in range(vis.shape[0]):
        row = int(vis[k, 0])
        if 0 <= row < acc.shape[0]:
            acc[row, 0] = vis[k, 5]
            acc[row, 1] = 0.0
            acc[row, 2] = 0.0
