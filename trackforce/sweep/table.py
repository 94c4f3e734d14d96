"""The summary table of a sweep: one row per case, ``summary.csv`` and ``summary.parquet``.

Columns, in order: ``case`` (the index), ``scenario_hash`` (what ``--resume`` matches), the swept
keys (their values), ``status`` (0, 1, 3; 2 for a case that could not be built), ``message``
(the [expect] failures or why the run stopped), the metrics of ``metrics.METRICS``, one
``expect.<kind>.<column>`` per [expect] check (1 held, 0 failed), and ``wall_time`` [s].
An empty cell is a metric that does not exist for the case (NaN in the columns).

The CSV writes floats in their shortest round-trip form, so it reads back exactly.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

import numpy as np

from trackforce.outfile import OutputFile

from .cases import Case
from .metrics import METRICS
from .run import expect_keys

__all__ = ["TIMING_COLUMNS", "column_names", "columns_of", "full_row", "read_done", "to_arrow",
           "write_csv", "write_parquet"]

TIMING_COLUMNS = ("wall_time",)
"""Columns that vary from run to run; every other column is the same whatever the backend."""
_INTEGER = ("case", "status")
_TEXT = ("scenario_hash", "message")


def column_names(cases: list[Case]) -> list[str]:
    """The summary's columns for these cases (every case's swept keys and [expect] checks)."""
    swept = list(dict.fromkeys(k for c in cases for k in c.values))
    expects = list(dict.fromkeys(k for c in cases for k in expect_keys(c)))
    return ["case", "scenario_hash", *swept, "status", "message", *METRICS, *expects,
            *TIMING_COLUMNS]


def full_row(case: Case, row: dict) -> dict:
    """A case's summary row: its index, hash and swept values with its run's ``row``."""
    return {"case": case.index, "scenario_hash": case.hash, **case.values, **row}


def columns_of(names: list[str], rows: list[dict]) -> dict[str, np.ndarray]:
    """The rows (in case order) as numpy columns: int64 for case and status, float64 for the
    metrics and numeric swept keys (NaN: empty), else object arrays of text (a list value as
    its JSON text)."""
    rows = sorted(rows, key=lambda r: r["case"])
    out = {}
    for name in names:
        values = [r.get(name) for r in rows]
        if name in _INTEGER:
            out[name] = np.array(values, dtype=np.int64)
        elif name not in _TEXT and all(_is_number(v) or v is None for v in values):
            out[name] = np.array([math.nan if v is None else float(v) for v in values])
        else:
            out[name] = np.array([_text(v) for v in values], dtype=object)
    return out


def write_csv(columns: dict[str, np.ndarray], path: str | os.PathLike) -> None:
    """``summary.csv``: a header and one line per case, written atomically."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(list(columns))
    n = len(next(iter(columns.values()), []))
    cells = [[_cell(v) for v in col.tolist()] for col in columns.values()]
    writer.writerows(zip(*cells) if n else [])
    with OutputFile(path) as out, out.open("w") as fh:
        fh.write(buf.getvalue())


def read_done(path: str | os.PathLike) -> dict[str, dict]:
    """The rows of an earlier ``summary.csv`` by scenario hash (``--resume``), each with its
    status, message, metrics, [expect] results and wall time as written; {} if none."""
    path = Path(path)
    if not path.is_file():
        return {}
    with open(path, encoding="utf-8", newline="") as fh:
        reader = csv.DictReader(fh)
        if reader.fieldnames is None or "scenario_hash" not in reader.fieldnames:
            raise ValueError(f"{path}: not a sweep summary (no scenario_hash column)")
        done = {}
        for line in reader:
            row = {"status": int(line["status"]), "message": line["message"]}
            for name, text in line.items():
                if name in METRICS or name.startswith("expect.") or name in TIMING_COLUMNS:
                    row[name] = math.nan if text == "" else float(text)
            done[line["scenario_hash"]] = row
    return done


def to_arrow(columns: dict[str, np.ndarray]):
    """The columns as a pyarrow Table (NaN as null)."""
    import pyarrow as pa

    return pa.table({name: pa.array(col.tolist() if col.dtype == object else col,
                                    from_pandas=True) for name, col in columns.items()})


def write_parquet(columns: dict[str, np.ndarray], path: str | os.PathLike) -> bool:
    """``summary.parquet`` when pyarrow is installed (written atomically); False without it."""
    try:
        import pyarrow.parquet as pq
    except ImportError:
        return False
    with OutputFile(path) as out:
        pq.write_table(to_arrow(columns), out.stage())
    return True


def _is_number(v) -> bool:
    return isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)


def _text(v) -> str:
    if v is None:
        return ""
    if isinstance(v, str):
        return v
    return json.dumps(v)


def _cell(v) -> str:
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return str(v)
