"""MoorDyn's viscoelastic axial model (MoorDyn-C ``ElasticMod`` 2: ``EA`` given as
``EAs|EAd``, ``BA`` as ``BAs|BAd``), compiled: the standard linear solid of Hall et al.'s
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

The state dl_1 of segment k is the velocity column 0 of the state row ``vis[k, 0]`` (rows
after the nodes', advanced by each scheme as the nodes' velocities are, with dl_1' as its
acceleration); ``vis[k]`` = (row or -1, EA_d, EA_1, BAd, BAs, dl_1' written). An evaluation on
node arrays alone (no state rows: the statics, the start) takes the static law EAs with the
damping BAs, which the caller keeps in the segment's EA and cEA.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True)
def visco_force(vis, k, row, v, ln, l0, ldot):
    """Axial force of viscoelastic segment k (stretched length ``ln``, stretch rate ``ldot``)
    from its state dl_1 = v[row, 0]; writes dl_1' into vis[k, 5]."""
    EAd, EA1, BAd, BAs = vis[k, 1], vis[k, 2], vis[k, 3], vis[k, 4]
    dl = ln - l0
    dl1 = v[row, 0]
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
