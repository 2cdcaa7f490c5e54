"""``mooring_ros`` command line: one module per verb (``simulate``, ``replay``, ``view``,
``convert``, ``loads``, ``statics``, ``compare``, ``batch``), dispatched by
:mod:`mooring_ros.cli.command`; ``python -m mooring_ros.cli`` runs it too.

    mooring_ros simulate CONFIG --duration S [--harmonic [NAME:]DOF AMPLITUDE PERIOD]...
        [--ramp S] [--motion [NAME=]MOTION.csv... | --rao RAO.csv]
        [--mode dynamic|quasi-static] [--dt DT] [--output-dt DT] --output OUT.csv
    mooring_ros simulate CONFIG --platform PLATFORM --duration S [--initial-offset DOF VALUE]...
        [--external-force FORCE.csv] --output OUT.csv      (coupled: the platform floats)
    mooring_ros replay BAG [--topic T] [--config C] [--output OUT_BAG] [--csv OUT.csv]
        [--publish [--rate R]]
    mooring_ros view BAG (--save OUT.rrd | --spawn)
    mooring_ros convert INPUT --output OUTPUT [--gravity G] [--water-density RHO]
        [--water-depth D]
    mooring_ros loads RESULTS... [--skip S] [--m M ...] [--json OUT.json] [--plot DIR] ...
    mooring_ros statics CONFIG [--pose X Y Z ROLL PITCH YAW] [--offsets V ...] [--output DIR]
    mooring_ros compare CONFIG [MOTION] [--harmonic DOF A T]... --duration S --output DIR
    mooring_ros batch CASES.yaml --output DIR [--workers N] [--scheduler ADDRESS]

:mod:`mooring_ros.cli.startup` is imported first: the collector rests while the rest imports.
"""
from . import startup  # noqa: F401  (first: see startup.py)
from .command import build_parser, main  # noqa: F401, E402

startup.resume()
