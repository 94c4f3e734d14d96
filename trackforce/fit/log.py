"""The measured log of a recorded run: a CSV with a ``t`` column and measured output columns.

The header names ``t`` [s] and any output columns of SCENARIO.md (``sensor_x``, ``sensor_y``,
``yaw``, ``vx``, ``omega`` ...), in SI units. Sensors logged at different rates share one file:
an empty cell means "not measured at this time". Every other cell must be a finite number, the
times strictly increasing and within the run (0 <= t <= [run] duration). Any problem raises
:class:`FitError` naming the file, the line and the column.
"""

from __future__ import annotations

import csv
import difflib
import io
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import FitError

TIME_COLUMN = "t"
TIME_SLACK = 1e-9
"""Relative rounding allowed on the run's ends when checking log times."""


@dataclass(frozen=True)
class MeasuredLog:
    """A measured log: ``t`` strictly increasing [s]; ``values[c]`` holds column c at every
    time, NaN where its cell was empty (not measured then)."""

    path: str
    t: np.ndarray
    values: dict[str, np.ndarray]

    @property
    def columns(self) -> list[str]:
        return list(self.values)

    def mask(self, column: str) -> np.ndarray:
        """Where ``column`` was measured (bool, one per row)."""
        return ~np.isnan(self.values[column])


def read_log(path, known: list[str], duration: float) -> MeasuredLog:
    """Read and check a measured log against the run's output columns ``known`` and its
    ``duration`` [s]. Raises FitError naming the file, line and column."""
    shown = str(path)
    try:
        text = Path(path).read_bytes().decode("utf-8-sig")
    except OSError as err:
        raise FitError(f"{shown}: cannot read the measured log: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise FitError(f"{shown}: not UTF-8 text (byte {err.start + 1}); save the log as UTF-8") from None
    reader = csv.reader(io.StringIO(text, newline=""))
    try:
        header = next(reader, None)
        while header is not None and not any(c.strip() for c in header):
            header = next(reader, None)
        if header is None:
            raise FitError(f"{shown}: the measured log is empty (expected a header: t and the "
                           f"measured columns)")
        names = [c.strip() for c in header]
        _check_header(shown, names, known, reader.line_num)
        lines, rows = [], []
        for row in reader:
            if any(c.strip() for c in row):
                rows.append(_parse_row(shown, names, row, reader.line_num))
                lines.append(reader.line_num)
    except csv.Error as err:
        raise FitError(f"{shown}: not valid CSV: {err}") from None
    if not rows:
        raise FitError(f"{shown}: the measured log has a header but no data rows")
    table = np.array(rows, dtype=np.float64)
    columns = dict(zip(names, table.T))
    t = columns.pop(TIME_COLUMN)
    _check_times(shown, t, lines, duration)
    for name, v in columns.items():
        if np.isnan(v).all():
            raise FitError(f"{shown}: column {name}: no measured value (every cell is empty)")
    return MeasuredLog(path=shown, t=t.copy(), values={k: v.copy() for k, v in columns.items()})


def _check_header(shown: str, names: list[str], known: list[str], line: int) -> None:
    """``t`` present; every other name a known output column, none twice, at least one."""
    if TIME_COLUMN not in names:
        raise FitError(f"{shown}: line {line}: no column '{TIME_COLUMN}' (the measurement times, "
                       f"s); the header is {','.join(names)[:60]!r}")
    seen = set()
    for name in names:
        if name in seen:
            raise FitError(f"{shown}: line {line}, column {name!r}: appears more than once")
        seen.add(name)
        if name != TIME_COLUMN and name not in known:
            close = difflib.get_close_matches(name, known, n=1)
            hint = f"; did you mean '{close[0]}'?" if close else " (SCENARIO.md lists the output columns)"
            raise FitError(f"{shown}: line {line}, column {name!r}: not an output column of "
                           f"this run{hint}")
    if len(names) < 2:
        raise FitError(f"{shown}: line {line}: no measured column besides '{TIME_COLUMN}' "
                       f"(e.g. sensor_x, sensor_y, yaw)")


def _parse_row(shown: str, names: list[str], row: list[str], line: int) -> list[float]:
    """One data row in header order: finite numbers, NaN for an empty measured cell."""
    if len(row) != len(names):
        raise FitError(f"{shown}: line {line}: {len(row)} fields, the header has {len(names)}")
    out = []
    for name, cell in zip(names, row):
        cell = cell.strip()
        if not cell and name != TIME_COLUMN:
            out.append(math.nan)
            continue
        try:
            v = float(cell)
        except ValueError:
            raise FitError(f"{shown}: line {line}, column {name}: not a number: {cell[:40]!r}") from None
        if not math.isfinite(v):
            raise FitError(f"{shown}: line {line}, column {name}: must be finite, got {cell!r} "
                           f"(leave the cell empty where nothing was measured)")
        out.append(v)
    return out


def _check_times(shown: str, t: np.ndarray, lines: list[int], duration: float) -> None:
    """Times strictly increasing and within the run, 0 <= t <= duration (to rounding: a log
    written with fewer digits may end a hair after the run's last row)."""
    slack = TIME_SLACK * max(duration, 1.0)
    for k in range(len(t)):
        if not -slack <= t[k] <= duration + slack:
            raise FitError(f"{shown}: line {lines[k]}, column {TIME_COLUMN}: {t[k]:g} s is outside "
                           f"the run (0 to {duration:g} s, the scenario's [run] duration)")
        if k and t[k] <= t[k - 1]:
            raise FitError(f"{shown}: line {lines[k]}, column {TIME_COLUMN}: times must increase, "
                           f"got {t[k]:g} s after {t[k - 1]:g} s (line {lines[k - 1]})")
