"""PNG plots of ``mooring_ros loads``: tension time series, exceedance curve, rainflow ranges."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .analysis import EndLoads
from .record import Record


def _pyplot():
    try:
        import matplotlib
    except ImportError:
        raise OSError("--plot: needs matplotlib (pip install matplotlib)") from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def colours(names) -> dict[str, str]:
    """One colour per line end, the same in every figure of ``loads --plot``."""
    return {n: f"C{i % 10}" for i, n in enumerate(names)}


def timeseries_figure(records: list[Record], ends: dict[str, EndLoads], skip: float = 0.0):
    plt = _pyplot()
    col = colours(ends)
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, end in zip(axes, ("fairlead", "anchor")):
        for n in ends:
            if n.endswith("." + end):
                for k, r in enumerate(records):
                    ax.plot(r.t, r.series[n] / 1e3, lw=0.8, color=col[n],
                            label=n if k == 0 else None)
        if skip > 0.0:
            ax.axvspan(records[0].t[0], records[0].t[0] + skip, color="0.9",
                       label="skipped")
        ax.set_ylabel(f"{end} tension (kN)")
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return fig


def exceedance_figure(records: list[Record], ends: dict[str, EndLoads], skip: float = 0.0):
    plt = _pyplot()
    col = colours(ends)
    fig, ax = plt.subplots(figsize=(8, 5))
    for n in ends:
        x = np.sort(np.concatenate([r.skipped(skip).series[n] for r in records]))[::-1]
        p = (np.arange(len(x)) + 1) / (len(x) + 1)
        ax.semilogy(x / 1e3, p, lw=1, color=col[n], label=n)
    ax.set_xlabel("tension (kN)")
    ax.set_ylabel("probability of exceedance")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def rainflow_figure(ends: dict[str, EndLoads]):
    """One panel per line end (fairleads left, anchors right; the same bins and axes), so that
    the histograms do not lie on top of each other."""
    plt = _pyplot()
    col = colours(ends)
    names = list(ends)
    ncols = 2 if len(names) <= 12 else 4
    nrows = max(1, -(-len(names) // ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(5 * ncols, 2.2 * nrows + 0.8), sharex=True,
                             sharey=True, squeeze=False)
    top = max((float(np.max(e.ranges)) for e in ends.values() if len(e.ranges)), default=1.0)
    bins = np.linspace(0.0, top / 1e3, 31)
    order = ([n for n in names if n.endswith(".fairlead")]
             + [n for n in names if not n.endswith(".fairlead")])
    if ncols == 2 and len(order) == 2 * nrows:       # fairlead | anchor of each line in a row
        order = [x for pair in zip(order[:nrows], order[nrows:]) for x in pair]
    for ax, n in zip(axes.ravel(), order):
        e = ends[n]
        if len(e.ranges):
            ax.hist(e.ranges / 1e3, bins=bins, weights=e.counts, color=col[n], alpha=0.8)
        ax.set_yscale("log")
        ax.set_title(n, fontsize=9)
        ax.grid(alpha=0.3)
    for ax in axes.ravel()[len(order):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("rainflow tension range (kN)")
    for ax in axes[:, 0]:
        ax.set_ylabel("cycles")
    fig.suptitle("rainflow-counted tension ranges per line end")
    fig.tight_layout()
    return fig


def plot_loads(records: list[Record], ends: dict[str, EndLoads], outdir: str | Path,
               skip: float = 0.0) -> list[Path]:
    """Write timeseries.png, exceedance.png and rainflow.png to ``outdir``; return the paths."""
    plt = _pyplot()
    out = Path(outdir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(f"--plot: cannot create {str(out)!r}: {exc.strerror}") from None
    paths = []
    for name, fig in (("timeseries.png", timeseries_figure(records, ends, skip)),
                      ("exceedance.png", exceedance_figure(records, ends, skip)),
                      ("rainflow.png", rainflow_figure(ends))):
        paths.append(out / name)
        fig.savefig(paths[-1], dpi=110)
        plt.close(fig)
    return paths
