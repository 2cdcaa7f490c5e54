"""The one CSV table reader (core.table) and its four callers' messages."""
import numpy as np
import pytest

from mooring_ros.core import waves as wv
from mooring_ros.core.table import TableError, read_table
from mooring_ros.io.coupled import EXTERNAL_COLUMNS, ExternalForce, ExternalForceError
from mooring_ros.io.motion import (CSV_COLUMNS, RAO_COLUMNS, MotionError, RaoMotion,
                                   TimeSeriesMotion)

COLS = ("time", "a", "b")


def _read(tmp_path, text, **kw):
    f = tmp_path / "t.csv"
    f.write_text(text) if isinstance(text, str) else f.write_bytes(text)
    return f, read_table(f, COLS, "--flag", **kw)


def test_reads_rows_skipping_blank_lines_with_their_line_numbers(tmp_path):
    f, (a, lines) = _read(tmp_path, "time, a ,b\n0,1,2\n\n0.5, -1e3 ,3\n", with_lines=True)
    assert a.tolist() == [[0.0, 1.0, 2.0], [0.5, -1000.0, 3.0]]
    assert lines.tolist() == [2, 4]


@pytest.mark.parametrize("text,message", [
    ("time,a,b\n0,1,2\n1,x,2\n", "line 3: column a: not a number: 'x'"),
    ("time,a,b\n0,1,2\n\n1,2,nan\n", "line 4: column b: must be finite, got 'nan'"),
    ("time,a,b\n0,1,2\n1,inf,2\n", "line 3: column a: must be finite, got 'inf'"),
    ("time,a\n0,1\n", "line 1: header must be time,a,b, got time,a (column 'b' is missing)"),
    ("time,a,c\n0,1,2\n", "line 1: header must be time,a,b, got time,a,c (column 'b' is missing)"),
    ("time,b,a\n0,1,2\n", "line 1: header must be time,a,b, got time,b,a (the order differs)"),
    ("time,a,b,c\n0,1,2,3\n", "(column 'c' is not one of them)"),
    ("time,a,b\n0,1,2\n1,2\n", "line 3: expected 3 values (time,a,b), got 2"),
    ("time,a,b\n0,1,2\n2,1,2\n2,1,2\n", "line 4: column time: 2.0 does not increase (after 2.0 "
                                        "on line 3)"),
    ("time,a,b\n0,1,2\n-1,1,2\n", "line 3: column time: -1.0 does not increase (after 0.0 on "
                                  "line 2)"),
    ("", "the file is empty; expected a CSV with header time,a,b"),
    ("\n  \n", "the file is empty"),
    ("time,a,b\n", "needs at least 1 data row, got 0"),
    (b"\xff\xfe\x00t", "is not a UTF-8 text file (byte 0xff at offset 0)"),
])
def test_errors_name_the_file_line_column_and_value(tmp_path, text, message):
    with pytest.raises(TableError) as exc:
        _read(tmp_path, text)
    assert str(exc.value).startswith(f"--flag: {str(tmp_path / 't.csv')!r}: ")
    assert message in str(exc.value)


def test_missing_file_and_minimum_rows_and_the_callers_error_class(tmp_path):
    with pytest.raises(TableError, match=r"--flag: cannot read '.*nope.csv': No such file"):
        read_table(tmp_path / "nope.csv", COLS, "--flag")
    with pytest.raises(MotionError, match="needs at least 2 data rows, got 1"):
        _read(tmp_path, "time,a,b\n0,1,2\n", error=MotionError, min_rows=2)
    with pytest.raises(MotionError, match=r"\(body 'b2'\): line 2: column a"):
        _read(tmp_path, "time,a,b\n0,?,2\n", error=MotionError, about="body 'b2'")


def test_the_four_callers_take_it_with_their_own_checks(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text(",".join(CSV_COLUMNS) + "\n0,0,0,0,0,0,0\n0.1,1,0,0,0,0,x\n")
    with pytest.raises(MotionError, match=r"^--motion: '.*m.csv': line 3: column yaw: not a "
                                          r"number: 'x'$"):
        TimeSeriesMotion.from_file(f)
    f.write_text(",".join(EXTERNAL_COLUMNS) + "\n0,1,0,0,0,0,0\n0,1,0,0,0,0,0\n")
    with pytest.raises(ExternalForceError, match=r"^external_force_csv: '.*m.csv': line 3: "
                                                 r"column time: 0.0 does not increase"):
        ExternalForce.from_csv(f, "external_force_csv")
    sea = wv.Sea(wv.regular(1.0, 8.0), 50.0)
    f.write_text(",".join(RAO_COLUMNS) + "\n" + ",".join(["-0.1"] + ["1"] * 12) + "\n"
                 + ",".join(["0.2"] + ["1"] * 12) + "\n")
    with pytest.raises(MotionError, match=r"--rao: '.*m.csv': line 2: column frequency: must "
                                          r"be >= 0 \(Hz\), got -0.1"):
        RaoMotion.from_csv(f, sea)
    f.write_text("time,elevation\n0,0\n0.1,0\n0.2,0\n0.4,0\n")
    with pytest.raises(wv.WaveError, match=r"waves.file: '.*m.csv': line 5: time 0.4 after 0.2; "
                                           r"the record must be uniformly sampled"):
        wv.read_record(f)
    f.write_text("time,elevation\n0,0\n0.1,0\n0.2,0\n")
    with pytest.raises(wv.WaveError, match="needs at least 4 data rows, got 3"):
        wv.read_record(f)
    f.write_text("time,elevation\n0,0\n0.1,0.5\n0.2,0\n0.3,-0.5\n")
    t, eta = wv.read_record(f)
    assert np.array_equal(t, [0, 0.1, 0.2, 0.3]) and np.array_equal(eta, [0, 0.5, 0, -0.5])
