"""What the load-study verbs print and write: the loads table, the dynamic/quasi-static
comparisons, the JSON files."""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path


def cell(v, width: int, spec: str) -> str:
    """``v`` right-aligned in ``width`` by ``spec``; ``-`` when it is undefined (None, NaN)."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return f"{'-':>{width}}"
    sign, spec = ("+", spec[1:]) if spec.startswith("+") else ("", spec)
    return f"{v:>{sign}{width}{spec}}"


def print_reasons(reasons: dict, stream=None) -> None:
    """Each reason once, with the statistics and line ends it leaves undefined (``-``):
    ``reasons`` is ``{end: {statistic: reason}}`` (statistic ``"all"``: every one)."""
    stream = sys.stdout if stream is None else stream
    by: dict[str, dict[str, list[str]]] = {}
    for end, rs in reasons.items():
        for stat, why in rs.items():
            by.setdefault(why, {}).setdefault(end, []).append(stat)
    for why, ends in by.items():
        groups: dict[tuple, list[str]] = {}          # the same statistics: one list of ends
        for end, stats in ends.items():
            groups.setdefault(tuple(stats), []).append(end)
        what = "; ".join(("every statistic" if s == ("all",) else ", ".join(s)) + " of "
                         + ", ".join(e) for s, e in groups.items())
        print(f"-: {what}: {why}", file=stream)


def print_loads(result: dict, stream=None, reasons: dict | None = None) -> None:
    stream = sys.stdout if stream is None else stream
    slopes = list(next(iter(result.values()))["del"])
    head = (f"{'line end':<22}{'max':>12}{'min':>12}{'mean':>12}{'std':>11}{'tz':>8}{'mpm':>12}"
            + "".join(f"{'DEL m=' + m:>12}" for m in slopes) + f"{'damage':>11}")
    print(head + "\n" + "-" * len(head), file=stream)
    for n, v in result.items():
        print(f"{n:<22}" + cell(v["max"], 12, ".5g") + cell(v["min"], 12, ".5g")
              + cell(v["mean"], 12, ".5g") + cell(v["std"], 11, ".4g") + cell(v["tz"], 8, ".3g")
              + cell(v["mpm"], 12, ".5g") + "".join(cell(v["del"][m], 12, ".5g") for m in slopes)
              + cell(v["damage"], 11, ".3g"), file=stream)
    print("forces in N, tz in s; DEL at the equivalent cycles of --neq (default 1 Hz)",
          file=stream)
    print_reasons(reasons or {}, stream)


def print_strength(result: dict, sources: dict | None = None, stream=None) -> None:
    """Utilisation (DNV-OS-E301) and fatigue life per line end, when the lines have an MBS or
    a T-N damage (``result``: the JSON-safe loads)."""
    stream = sys.stdout if stream is None else stream
    rows = {n: v for n, v in result.items() if v.get("utilisation") or v.get("fatigue")}
    if not rows:
        return
    first = next(iter(rows.values()))
    cc = (first.get("utilisation") or {}).get("consequence_class")
    dff = (first.get("fatigue") or {}).get("dff")
    head = (f"\n{'line end':<22}{'MBS':>12}{'T_d':>12}{'S_c':>12}{'utilisation':>12}"
            f"{'margin':>12}{'damage/yr':>11}{'life (yr)':>11}")
    print(head + "\n" + "-" * (len(head) - 1), file=stream)
    for n, v in rows.items():
        u, f = v.get("utilisation") or {}, v.get("fatigue") or {}
        print(f"{n:<22}" + cell(u.get("mbs"), 12, ".5g") + cell(u.get("design_tension"), 12, ".5g")
              + cell(u.get("capacity"), 12, ".5g") + cell(u.get("utilisation"), 12, ".3f")
              + cell(u.get("margin"), 12, ".4g") + cell(f.get("annual_damage"), 11, ".3g")
              + cell(f.get("life_years"), 11, ".4g"), file=stream)
    notes = []
    if cc is not None:
        notes.append(f"DNV-OS-E301 dynamic analysis, consequence class {cc}: T_d = g_mean T_mean "
                     "+ g_dyn (MPM - T_mean), S_c = 0.95 MBS, utilisation T_d / S_c, margin "
                     "S_c - T_d (N); the MPM over --mpm-duration (DNV: 3 h, 10800 s)")
    if dff is not None:
        notes.append(f"fatigue: the record's damage as a year of its sea state, life = 1 / "
                     f"(DFF {dff:g} x damage/yr); - where there is no damage (no cycles)")
    if cc is None:
        notes.append("utilisation: - without an MBS (--mbs, or a line type's mbl, or its chain "
                     "grade and nominal_diameter)")
    srcs = sorted(set((sources or {}).values()))
    if srcs:
        notes.append("MBS from " + "; ".join(srcs))
    for t in notes:
        print(t, file=stream)


def write_json(path, obj, what: str) -> None:
    from ..loads.analysis import json_safe
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(json_safe(obj), indent=2) + "\n")
    except OSError as exc:
        raise OSError(f"{what}: cannot write {str(p)!r}: {exc.strerror}") from None


def print_compare(cmp: dict, stream=None) -> None:
    """The percentages; ``-`` where one is undefined, and why (a quantity of the reference that
    is zero or undefined)."""
    stream = sys.stdout if stream is None else stream
    qty = list(next(iter(cmp.values())))
    w = max(22, max(len(n) for n in cmp) + 2)
    print(f"\n{'line end':<{w}}" + "".join(f"{q + ' dyn/qs %':>16}" for q in qty), file=stream)
    reasons: dict = {}
    for n, row in cmp.items():
        print(f"{n:<{w}}" + "".join(cell(row[q]["diff_pct"], 16, "+.1f") for q in qty),
              file=stream)
        for q in qty:
            if row[q].get("reason"):
                reasons.setdefault(n, {})[f"{q} dyn/qs %"] = row[q]["reason"]
    print_reasons(reasons, stream)


def print_motion(cmp: dict, stream=None) -> None:
    stream = sys.stdout if stream is None else stream
    print(f"\n{'platform DOF':<14}{'std dyn':>13}{'std qs':>13}{'dyn/qs %':>10}"
          f"{'ampl dyn':>13}{'ampl qs':>13}{'dyn/qs %':>10}", file=stream)
    for dof, row in cmp.items():
        s, a = row["std"], row["amplitude"]
        print(f"{dof:<14}" + cell(s["dynamic"], 13, ".5g") + cell(s["quasi_static"], 13, ".5g")
              + cell(s["diff_pct"], 10, "+.1f") + cell(a["dynamic"], 13, ".5g")
              + cell(a["quasi_static"], 13, ".5g") + cell(a["diff_pct"], 10, "+.1f"),
              file=stream)
    print("platform motion: x, y, z in m; roll, pitch, yaw in rad", file=stream)
    zero = [dof for dof, row in cmp.items()
            if any(not math.isfinite(row[k]["diff_pct"]) for k in ("std", "amplitude"))]
    if zero:
        print(f"-: dyn/qs % of {', '.join(zero)}: the quasi-static value is 0", file=stream)
