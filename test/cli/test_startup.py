"""Start-up of the ``mooring_ros`` command: what it imports, the collector, the first row.

No timing here (bench/startup.py measures it): these check the behaviour the start-up relies
on, each in a fresh interpreter where it concerns imports.
"""
import json
import subprocess
import sys
from types import SimpleNamespace

import pytest

from support import ROOT
from mooring_ros import cli
from mooring_ros.io.channels import ChannelError
from mooring_ros.io.results import CsvSink

# stacks no simulate run needs (plots, ROS, load studies, Rerun, the sparse network solver)
HEAVY = ("matplotlib", "rclpy", "dask", "distributed", "pyarrow", "rerun", "tqdm",
         "rainflow", "scipy.sparse", "mooring_ros.ros", "mooring_ros.loads",
         "mooring_ros.batch", "mooring_ros.viz", "mooring_ros.cli.coupled",
         "mooring_ros.core.platform", "mooring_ros.io.coupled", "mooring_ros.io.channels")


def _fresh(code: str) -> dict:
    """Run ``code`` in a new interpreter; it sets ``out`` (a dict), printed as JSON."""
    probe = ("import gc, json, sys\n" + code + "\nout['gc'] = gc.isenabled()\n"
             "out['loaded'] = sorted(m for m in sys.modules if m.split('.')[0] in "
             f"{sorted({h.split('.')[0] for h in HEAVY})!r})\n"
             "print(json.dumps(out))")
    p = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                       text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


def _heavy_in(loaded: list[str]) -> list[str]:
    return [h for h in HEAVY if any(m == h or m.startswith(h + ".") for m in loaded)]


def test_importing_the_cli_loads_no_optional_stack():
    out = _fresh("import mooring_ros.cli\nout = {}")
    assert _heavy_in(out["loaded"]) == []
    assert out["gc"] is True          # the collector is back on once the imports are done


def test_simulate_on_single_lines_needs_no_sparse_solver_and_networks_get_it(tmp_path):
    """OC4 (three single lines) runs without scipy.sparse; the shared line (a network, whose
    statics is the sparse Newton solver) imports it when it needs it and runs as before."""
    code = (f"from mooring_ros import cli\nout = {{}}\n"
            f"out['rc'] = cli.main(['simulate', CONFIG, '--duration', '0.02', '--harmonic', "
            f"'surge', '1', '10', '--quiet', '--output', {str(tmp_path / 'o.csv')!r}])")
    single = _fresh("CONFIG = 'oc4_semisubmersible'\n" + code)
    assert single["rc"] == 0 and _heavy_in(single["loaded"]) == []
    assert single["gc"] is True       # simulate's pause ends with its first row
    network = _fresh("CONFIG = 'shared_line'\n" + code)
    assert network["rc"] == 0 and _heavy_in(network["loaded"]) == ["scipy.sparse"]
    assert network["gc"] is True


def test_errors_of_lazily_imported_modules_are_still_reported(monkeypatch, capsys):
    """main's one-line error report covers the optional paths' errors (imported only when one
    is handled), and an unexpected error still propagates with its traceback."""
    def fail(exc):
        def simulate(args):
            raise exc
        return simulate
    argv = ["simulate", "ecn_conf1", "--duration", "0.1", "--output", "o.csv"]
    monkeypatch.setattr(cli.simulate, "main", fail(ChannelError("channels: unknown channel 'X'")))
    assert cli.main(argv) == 2
    assert capsys.readouterr().err == "mooring_ros: error: channels: unknown channel 'X'\n"
    monkeypatch.setattr(cli.simulate, "main", fail(ZeroDivisionError("a bug")))
    with pytest.raises(ZeroDivisionError, match="a bug"):
        cli.main(argv)


def test_csv_sink_flushes_its_first_row(tmp_path):
    """The header and the first row (the static equilibrium) reach the file when written, not
    when the buffer fills: a reader of the output sees the first result at once."""
    row = SimpleNamespace(t=0.0, fairlead_tension=[1.5], anchor_tension=[0.25],
                          force=[1.0, 2.0, 3.0], moment=[4.0, 5.0, 6.0], wave_elevation=0.0)
    path = tmp_path / "o.csv"
    sink = CsvSink(path, ["L1"])
    assert path.read_text() == ""
    sink.write(row)
    lines = path.read_text().splitlines()
    assert lines[0].startswith("time,L1.fairlead_tension,L1.anchor_tension,force_x")
    assert lines[1].split(",")[:3] == ["0.0", "1.5", "0.25"]
    sink.close()
