"""Dynamic against quasi-static loads on the same motion (thesis Ch. 6, Figs. 6.7 and 6.39).

For every line end: the maximum tension and the damage-equivalent loads of both runs and the
difference of the dynamic from the quasi-static one in per cent,
``100 (dynamic - quasi_static) / quasi_static``.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..core.schema import UsageError


def pct(a: float, b: float) -> float:
    return float(100.0 * (a - b) / b) if b != 0.0 else float("nan")


def _finite(v) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def diff(a, b, what: str) -> dict:
    """``{"dynamic", "quasi_static", "diff_pct"}``, with ``"reason"`` when the percentage is
    undefined (NaN): the reference is zero or one of the two is undefined."""
    row = {"dynamic": a, "quasi_static": b, "diff_pct": float("nan")}
    if not _finite(b):
        row["reason"] = f"the reference's {what} is undefined"
    elif not _finite(a):
        row["reason"] = f"the {what} is undefined"
    elif b == 0.0:
        row["reason"] = (f"the reference's {what} is 0 (no tension cycles): no percentage"
                         if what.startswith("DEL") else f"the reference's {what} is 0")
    else:
        row["diff_pct"] = pct(a, b)
    return row


def compare(dynamic: dict, quasi_static: dict) -> dict:
    """``{"<line>.<end>": {"max": {"dynamic", "quasi_static", "diff_pct"}, "del_<m>": ...}}``
    from two ``loads`` results (:func:`mooring_ros.loads.analyse`)."""
    missing = sorted(set(dynamic) ^ set(quasi_static))
    if missing:
        raise UsageError(f"--against: the two results have different line ends ({missing[0]})")
    out = {}
    for end, a in dynamic.items():
        b = quasi_static[end]
        row = {"max": diff(a["max"], b["max"], "maximum tension")}
        for m, v in a["del"].items():
            if m in b["del"]:
                row[f"del_{m}"] = diff(v, b["del"][m], f"DEL m={m}")
        out[end] = row
    return out


def plot(result: dict, path: str | Path, title: str = "") -> Path:
    """Grouped bars: % difference of each quantity per line end."""
    from .plots import _pyplot
    plt = _pyplot()
    ends = list(result)
    qty = list(next(iter(result.values())))
    x = np.arange(len(ends))
    w = 0.8 / len(qty)
    fig, ax = plt.subplots(figsize=(max(6, 1.3 * len(ends)), 4.5))
    for k, q in enumerate(qty):
        vals = [result[e][q]["diff_pct"] for e in ends]
        label = "max tension" if q == "max" else f"DEL m = {q[4:]}"
        ax.bar(x + (k - (len(qty) - 1) / 2) * w, vals, w, label=label)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_xticks(x)
    ax.set_xticklabels(ends, rotation=30, ha="right")
    ax.set_ylabel("dynamic vs quasi-static (%)")
    ax.set_title(title or "dynamic against quasi-static line loads")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    p = Path(path)
    fig.savefig(p, dpi=110)
    plt.close(fig)
    return p


def overlay_figure(records: dict, title: str = ""):
    """The tension of every line end (a panel each: fairlead | anchor of a line in a row) of
    every run in ``records`` (``{label: Record}``: the dynamic run solid, the reference dashed
    on top), in kN against time."""
    from .plots import _pyplot
    plt = _pyplot()
    first = next(iter(records.values()))
    lines = list(dict.fromkeys(n.rsplit(".", 1)[0] for n in first.series))
    fig, axes = plt.subplots(len(lines), 2, figsize=(12, 2.4 * len(lines) + 0.9), sharex=True,
                             squeeze=False)
    styles = [{"lw": 1.6, "color": "C0"}, {"lw": 1.1, "ls": "--", "color": "C3"},
              {"lw": 1.0, "ls": ":", "color": "C2"}]
    for i, line in enumerate(lines):
        for j, end in enumerate(("fairlead", "anchor")):
            ax, name = axes[i, j], f"{line}.{end}"
            for k, (label, rec) in enumerate(records.items()):
                if name in rec.series:
                    ax.plot(rec.t, rec.series[name] / 1e3, label=label,
                            **styles[k % len(styles)])
            ax.set_title(name, fontsize=9)
            ax.set_ylabel("tension (kN)")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    fig.suptitle(title or " against ".join(records))
    fig.tight_layout()
    return fig


def plot_overlay(records: dict, path: str | Path, title: str = "") -> Path:
    from .plots import _pyplot
    plt = _pyplot()
    fig = overlay_figure(records, title)
    p = Path(path)
    fig.savefig(p, dpi=100)
    plt.close(fig)
    return p


def compare_study(groups: list[dict]) -> dict:
    """Dynamic against quasi-static per config from a ``batch`` summary's groups
    (``summary.json``): the extreme of extremes and the lifetime-weighted DELs, keyed
    ``"<config> <line>.<end>"``, in the structure of :func:`compare`."""
    by = {(g["config"], g["mode"]): g for g in groups}
    out = {}
    for (config, mode), dyn in by.items():
        qs = by.get((config, "quasi-static"))
        if mode != "dynamic" or qs is None:
            continue
        for end, ex in dyn["extreme"].items():
            if end not in qs["extreme"]:
                continue
            row = {"max": diff(ex["value"], qs["extreme"][end]["value"], "maximum tension")}
            for m, v in dyn["lifetime_del"].get(end, {}).items():
                q = qs["lifetime_del"].get(end, {}).get(m)
                if q is not None:
                    row[f"del_{m}"] = diff(v["value"], q["value"], f"DEL m={m}")
            out[f"{config} {end}"] = row
    return out
