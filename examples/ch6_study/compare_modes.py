"""Dynamic against quasi-static per platform from a finished ``mooring_ros batch`` of study.yaml:
the extreme of extremes and the lifetime-weighted DELs of every line end, as a table, as
``DIR/modes.json`` and as a bar chart ``DIR/modes.png`` (as the thesis' Figs. 6.7 and 6.39).

    python examples/ch6_study/compare_modes.py out/ch6_study [--ends fairlead]
"""
import argparse
import json
import sys
from pathlib import Path

from mooring_ros.loads.compare import compare_study, plot
from mooring_ros.cli.report import print_compare


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", help="the --output directory of the batch run")
    ap.add_argument("--ends", nargs="+", default=["fairlead"], help="line ends to show")
    a = ap.parse_args()
    out = Path(a.study)
    groups = json.loads((out / "summary.json").read_text())["groups"]
    cmp = {k: v for k, v in compare_study(groups).items()
           if k.rsplit(".", 1)[1] in a.ends}
    if not cmp:
        print(f"{out}/summary.json: no config with both dynamic and quasi-static cases",
              file=sys.stderr)
        return 2
    print_compare(cmp)
    (out / "modes.json").write_text(json.dumps(cmp, indent=1) + "\n")
    plot(cmp, out / "modes.png", "dynamic against quasi-static: extreme and lifetime DEL")
    print(f"wrote {out}/modes.json, {out}/modes.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
