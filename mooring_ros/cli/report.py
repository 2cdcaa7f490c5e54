"""What the load-study verbs print and write: the loads table, the dynamic/quasi-static
comparisons, the JSON files."""
from __future__ import annotations

import json
import sys
from pathlib import Path


def print_loads(result: dict, stream=sys.stdout) -> None:
    slopes = list(next(iter(result.values()))["del"])
    head = (f"{'line end':<22}{'max':>12}{'min':>12}{'mean':>12}{'std':>11}{'tz':>8}{'mpm':>12}"
            + "".join(f"{'DEL m=' + m:>12}" for m in slopes) + f"{'damage':>11}")
    print(head + "\n" + "-" * len(head), file=stream)
    for n, v in result.items():
        dmg = "-" if v["damage"] is None else f"{v['damage']:.3g}"
        print(f"{n:<22}{v['max']:>12.5g}{v['min']:>12.5g}{v['mean']:>12.5g}{v['std']:>11.4g}"
              f"{v['tz']:>8.3g}{v['mpm']:>12.5g}"
              + "".join(f"{v['del'][m]:>12.5g}" for m in slopes) + f"{dmg:>11}", file=stream)
    print("forces in N, tz in s; DEL at the equivalent cycles of --neq (default 1 Hz)",
          file=stream)


def write_json(path, obj, what: str) -> None:
    from ..loads.analysis import json_safe
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(json.dumps(json_safe(obj), indent=2) + "\n")
    except OSError as exc:
        raise OSError(f"{what}: cannot write {str(p)!r}: {exc.strerror}") from None


def print_compare(cmp: dict, stream=sys.stdout) -> None:
    qty = list(next(iter(cmp.values())))
    w = max(22, max(len(n) for n in cmp) + 2)
    print(f"\n{'line end':<{w}}" + "".join(f"{q + ' dyn/qs %':>16}" for q in qty), file=stream)
    for n, row in cmp.items():
        print(f"{n:<{w}}" + "".join(f"{row[q]['diff_pct']:>+16.1f}" for q in qty), file=stream)


def print_motion(cmp: dict, stream=sys.stdout) -> None:
    print(f"\n{'platform DOF':<14}{'std dyn':>13}{'std qs':>13}{'dyn/qs %':>10}"
          f"{'ampl dyn':>13}{'ampl qs':>13}{'dyn/qs %':>10}", file=stream)
    for dof, row in cmp.items():
        s, a = row["std"], row["amplitude"]
        print(f"{dof:<14}{s['dynamic']:>13.5g}{s['quasi_static']:>13.5g}{s['diff_pct']:>+10.1f}"
              f"{a['dynamic']:>13.5g}{a['quasi_static']:>13.5g}{a['diff_pct']:>+10.1f}",
              file=stream)
    print("platform motion: x, y, z in m; roll, pitch, yaw in rad", file=stream)
