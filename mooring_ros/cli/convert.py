"""``mooring_ros convert INPUT --output OUTPUT [--gravity G] [--water-density RHO]
[--water-depth D]``: a MoorDyn file into the equivalent YAML config, or a YAML config into a
MoorDyn file (the direction follows the input's content)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..core import config as cfgmod
from ..core.config import config_path
from .options import add_environment, environment_args

HELP = "MoorDyn input file to YAML config, or YAML to MoorDyn"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("input", help="a MoorDyn v2 input file or a mooring YAML config")
    parser.add_argument("--output", required=True, help="the YAML config or MoorDyn file to write")
    add_environment(parser)


def main(args: argparse.Namespace) -> int:
    """``mooring_ros convert``: the direction follows the input's content."""
    from ..core import moordyn_file
    from ..io import moordyn_export

    src = config_path(args.input)
    try:
        text = src.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise cfgmod.ConfigError(f"convert: cannot read {str(src)!r}: {exc}") from None
    env = environment_args(args)
    notes: list[str] = []
    if moordyn_file.looks_like_moordyn(text):
        parsed = moordyn_file.parse(text, src.name, environment=env, folder=src.parent)
        cfgmod.from_dict(parsed.config, source=src.name)     # the result must load
        notes = parsed.warnings
        head = "".join(f"# warning: {w}\n" for w in notes)
        out = (f"# converted by mooring_ros from the MoorDyn input file {src.name}\n" + head
               + moordyn_file.to_yaml(parsed.config))
    else:
        cfg = cfgmod.load(src, environment=env)
        try:
            out = moordyn_export.moordyn_text(cfg, scheme=None, warnings=notes)
        except moordyn_export.ExportError as exc:
            raise cfgmod.ConfigError(f"convert: {exc}") from None
    try:
        Path(args.output).write_text(out)
    except OSError as exc:
        raise OSError(f"--output: cannot write {args.output!r}: {exc.strerror}") from None
    for w in notes:
        print(f"mooring_ros: warning: {w}", file=sys.stderr)
    return 0
