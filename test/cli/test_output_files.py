"""The results files of ``simulate`` (issue 29): the CSV gathered in blocks has the bytes of
one ``csv.writer`` row of ``repr`` values per output; ``--output RUN.parquet`` holds the same
columns and the same doubles."""
from __future__ import annotations

import csv
import io
from types import SimpleNamespace

import numpy as np
import pytest

from support import cli_main
from mooring_ros.io.results import CsvSink, read_csv, stamp_text


def _outputs(rng, k):
    return SimpleNamespace(t=0.01 * k, fairlead_tension=rng.normal(size=2) * 1e6,
                           anchor_tension=np.array([-0.0, 1e-300]), force=rng.normal(size=3),
                           moment=rng.normal(size=3) * 1e17, wave_elevation=float(k) * 1e-5)


@pytest.mark.parametrize("stamps", [False, True])
def test_csv_blocks_write_one_repr_row_per_output(tmp_path, stamps):
    rng = np.random.default_rng(3)
    outs = [_outputs(rng, k) for k in range(11)]
    extra = [(float(k), 1.0 / (k + 1)) for k in range(11)]
    ns = [1_797_191_732_940_000_000 + 10_000_001 * k for k in range(11)]
    path = tmp_path / "o.csv"
    sink = CsvSink(path, ["a", "b"], ("e1", "e2"), block=4)      # blocks of 4, and a rest
    for k, out in enumerate(outs):
        sink.write(out, extra[k], ns[k] if stamps else None)
    sink.close()
    ref = io.StringIO(newline="")
    w = csv.writer(ref)
    w.writerow(["time", "a.fairlead_tension", "a.anchor_tension", "b.fairlead_tension",
                "b.anchor_tension", "force_x", "force_y", "force_z", "moment_x", "moment_y",
                "moment_z", "wave_elevation", "time_from_start", "e1", "e2"])
    for k, o in enumerate(outs):
        since = (ns[k] - ns[0]) * 1e-9 if stamps else o.t - outs[0].t
        w.writerow([stamp_text(ns[k]) if stamps else repr(o.t)]
                   + [repr(float(v)) for pair in zip(o.fairlead_tension, o.anchor_tension)
                      for v in pair]
                   + [repr(float(v)) for v in (*o.force, *o.moment, o.wave_elevation, since,
                                               *extra[k])])
    assert path.read_bytes() == ref.getvalue().encode()
    assert sink.written == 11


def test_parquet_output_holds_the_csv_columns_and_doubles(tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    run = ["simulate", "oc4_semisubmersible", "--duration", "3", "--harmonic", "surge", "5",
           "10", "--harmonic", "heave", "3", "17.5", "--quiet", "--output"]
    assert cli_main(*run, tmp_path / "o.csv") == 0
    assert cli_main(*run, tmp_path / "o.parquet") == 0
    header, data = read_csv(tmp_path / "o.csv")
    table = pq.read_table(tmp_path / "o.parquet")
    assert table.column_names == header
    got = np.column_stack([table[c].to_numpy() for c in header])
    assert got.dtype == np.float64 and got.shape == data.shape == (301, len(header))
    assert np.array_equal(got.view(np.int64), data.view(np.int64))      # bit for bit
