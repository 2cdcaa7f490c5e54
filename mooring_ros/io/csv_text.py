"""The text of a block of CSV rows of floats, each float as Python's ``repr`` (the shortest
digits that read back to the same double), ``,`` between fields and ``\\r\\n`` after each row:
csv.writer's bytes for such rows, at a fraction of the cost on long runs (issue 30: a one-hour
case at 0.01 s output is 360,000 rows; formatting them a float at a time in Python took 3.4 s
of a 16 s process).

Arrow's cast of a double to a string gives the same shortest digits as ``repr`` but another
layout where the decimal exponent is below -4 or from 10 to 15, and no ``.0`` on an integral
value; those cells (few in a run's columns) take ``repr`` itself, the others Arrow's, and Arrow
joins the fields and rows (:func:`rows_text`). Short blocks are formatted in Python
(:func:`python_text`): the same bytes, without Arrow's start-up (imported on the first long
block)."""
from __future__ import annotations

import numpy as np

#: blocks of fewer rows are formatted in Python
ARROW_ROWS = 256


def python_text(rows: list[list]) -> str:
    """csv.writer's text of ``rows`` (repr of each float, ``,``, ``\\r\\n``; no field here
    needs quotes) without its cost per field."""
    return "".join([",".join(map(str, r)) + "\r\n" for r in rows])


def rows_text(block: np.ndarray) -> str:
    """The text of the float rows ``block`` (n, m): :func:`python_text`'s bytes."""
    if block.shape[0] < ARROW_ROWS or block.shape[1] == 0:
        return python_text(block.tolist())
    import pyarrow as pa
    import pyarrow.compute as pc
    cols = []
    for j in range(block.shape[1]):
        x = np.ascontiguousarray(block[:, j], dtype=float)
        a = np.abs(x)
        with np.errstate(invalid="ignore"):
            # where Arrow's layout is not repr's: integral values (repr adds ".0"), exponents
            # below -4 (repr: 1e-05) and from 10 to 15 (repr: positional); NaN and infinities
            # are written alike
            odd = (x == np.floor(x)) | (a < 1e-4) | ((a >= 1e10) & (a < 1e16))
        col = pc.cast(pa.array(x), pa.string())
        at = np.flatnonzero(odd)
        if at.size:
            col = pc.replace_with_mask(col, pa.array(odd),
                                       pa.array([repr(v) for v in x[at].tolist()], pa.string()))
        cols.append(col)
    line = pc.binary_join_element_wise(*cols, ",")
    line = pc.binary_join_element_wise(line, "", "\r\n")       # each row and its end
    offsets = np.frombuffer(line.buffers()[1], dtype=np.int32)[line.offset:
                                                               line.offset + len(line) + 1]
    return line.buffers()[2].to_pybytes()[offsets[0]:offsets[-1]].decode("ascii")
