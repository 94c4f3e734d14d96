"""Reading an [input] csv (SCENARIO.md): a recorded test's time, right and left columns.

The file is read as a regular UTF-8 file (``files``); other columns are ignored, blank lines
skipped, and every value is held to BOUNDS["input.time"] or INPUT_BOUNDS[unit], each problem
named by the file's line and column.
"""

from __future__ import annotations

import csv
import difflib
import io
import math

import numpy as np

from trackforce.scenario.bounds import BOUNDS, INPUT_BOUNDS, violation, within
from trackforce.scenario.files import decode_utf8, open_regular, os_reason
from trackforce.scenario.keys import INPUT_COLUMNS
from trackforce.scenario.messages import shorten, show
from trackforce.scenario.reader import Reader

__all__ = ["read_input_csv"]


def read_input_csv(r: Reader, value: str, unit: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """[input] csv: the time, right and left columns of a CSV file (other columns ignored), each
    value held to BOUNDS["input.time"] or INPUT_BOUNDS[unit]."""
    key = "input.csv"
    if not value.strip():
        raise r.error(key, "must name a CSV file, got ''")
    target = r.resolve(value)
    shown = r.shown(value)
    rows: dict[str, list[float]] = {k: [] for k in INPUT_COLUMNS}
    bounds = {"time": BOUNDS["input.time"], "right": INPUT_BOUNDS[unit], "left": INPUT_BOUNDS[unit]}
    try:
        with open_regular(target) as fh:
            text = decode_utf8(fh.read())
    except OSError as err:
        raise r.error(key, f"cannot read {shown}: {os_reason(err)}") from None
    except ValueError as err:
        raise r.error(key, f"{shown}: {err}") from None
    try:
        reader = csv.reader(io.StringIO(text, newline=""))
        header = next(reader, None)
        while header is not None and not any(c.strip() for c in header):
            header = next(reader, None)
        if header is None:
            raise r.error(key, f"{shown} is empty (expected the header time,right,left)")
        names = [c.strip() for c in header]
        index = {}
        for k in INPUT_COLUMNS:
            if k not in names:
                close = difflib.get_close_matches(k, names, n=1)
                hint = f"; did you mean '{close[0]}'?" if close else \
                    f" (header: {shorten(','.join(names))})"
                raise r.error(key, f"{shown} has no column '{k}'{hint}")
            if names.count(k) > 1:
                raise r.error(key, f"{shown} has more than one column '{k}'")
            index[k] = names.index(k)
        width = max(index.values()) + 1
        prev_t = prev_line = None
        for row in reader:
            if not any(c.strip() for c in row):
                continue
            line = reader.line_num
            if len(row) < width:
                raise r.error(key, f"{shown} line {line}: {len(row)} fields, the header has "
                                   f"{len(names)}")
            for k, j in index.items():
                field = row[j].strip()
                try:
                    v = float(field)
                except ValueError:
                    raise r.error(key, f"{shown} line {line}, column {k}: not a number: "
                                       f"'{shorten(field)}'") from None
                if not math.isfinite(v):
                    raise r.error(key, f"{shown} line {line}, column {k}: must be finite, "
                                       f"got '{field}'")
                if not within(bounds[k], v):
                    raise r.error(key, f"{shown} line {line}, column {k}: "
                                       + violation(bounds[k], v, v))
                rows[k].append(v)
            t = rows["time"][-1]
            if prev_t is not None and t < prev_t:
                raise r.error(key, f"{shown} line {line}: time must be non-decreasing, got "
                                   f"{show(t)} after {show(prev_t)} (line {prev_line})")
            prev_t, prev_line = t, line
    except csv.Error as err:
        raise r.error(key, f"{shown}: not valid CSV: {err}") from None
    if not rows["time"]:
        raise r.error(key, f"{shown} has a header but no data rows")
    arrays = tuple(np.array(rows[k], dtype=np.float64) for k in INPUT_COLUMNS)
    return arrays[0], arrays[1], arrays[2], shown
