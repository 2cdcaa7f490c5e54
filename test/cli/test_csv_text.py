"""The CSV rows' text (mooring_ros/io/csv_text.py, what ``simulate``'s results are written with):
the bytes of Python's csv.writer (repr of each float, ``,``, ``\\r\\n``), the independent
reference, on blocks long enough to take Arrow's formatting and short ones, over doubles of
every magnitude and the values where Arrow's layout is not repr's (integral values, exponents
below -4 and from 10 to 15 and their neighbours, zeros of both signs, NaN, infinities,
subnormals)."""
import csv
import io

import numpy as np
import pytest

from mooring_ros.io import csv_text


def _writer(block):
    out = io.StringIO()
    csv.writer(out).writerows(block.tolist())
    return out.getvalue()


def _hostile(n, rng):
    edges = []
    for e in (1e-4, 1e10, 1e15, 1e16, 1e-5, 1e9, 1.0, 1e-308, 5e-324):
        for x in (e, np.nextafter(e, 0.0), np.nextafter(e, np.inf)):
            edges += [x, -x]
    edges += [0.0, -0.0, np.nan, np.inf, -np.inf, 3600.0, 0.01, 1e300, 123456789.0, 2.0 ** 53]
    mags = 10.0 ** rng.uniform(-320, 308, size=max(n, len(edges)))
    mags[: len(edges)] = edges
    return (mags * rng.choice([-1.0, 1.0], size=len(mags)))[:n]


@pytest.mark.parametrize("rows", [3, csv_text.ARROW_ROWS - 1, csv_text.ARROW_ROWS, 2000])
def test_the_rows_text_is_csv_writers(rows):
    rng = np.random.default_rng(rows)
    block = np.column_stack([
        np.round(np.arange(rows) * 0.01, 2),                      # time on its grid
        1.1e6 + rng.normal(size=rows) * 1e5,                      # tensions
        rng.normal(size=rows) * 1e8,                              # moments
        np.zeros(rows),                                           # still water's elevation
        _hostile(rows, rng),                                      # every magnitude
        np.round(rng.normal(size=rows) * 1e4),                    # integral values
    ])
    assert csv_text.rows_text(block) == _writer(block)
    edges = _hostile(64, rng)                                     # all the edge values
    assert csv_text.rows_text(np.tile(edges, (300, 1))) == _writer(np.tile(edges, (300, 1)))


def test_a_long_run_s_columns_are_csv_writers():
    rng = np.random.default_rng(7)
    block = (10.0 ** rng.uniform(-12, 18, size=(5000, 4))) * rng.normal(size=(5000, 4))
    assert csv_text.rows_text(block) == _writer(block)
