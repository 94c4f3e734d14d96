"""[expect]: what a finished run must show (SCENARIO.md). A failed expectation is exit status 1.

``evaluate`` checks the run's columns and returns one message per failure, keyed like the file
(``expect.final.yaw: 0.12 not in [0.2, 0.3]``); the command line prefixes the scenario's file.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from trackforce.scenario.spec import Expectations

__all__ = ["ColumnStats", "evaluate", "undefined_notes"]


def _undefined() -> str:
    from trackforce.physics.outputs import V_DIRECTION
    return f"the CoG was slower than {V_DIRECTION:g} m/s: no direction of travel (MODEL.md section 2)"


def _direction_columns() -> frozenset:
    from trackforce.physics.outputs import DIRECTION_COLUMNS
    return frozenset(DIRECTION_COLUMNS)


@dataclass
class ColumnStats:
    """What [expect] needs of a run, gathered chunk by chunk so a long run need not be kept:
    per column the last value, and the maximum and minimum with the time of each. A NaN counts
    as both the worst maximum and the worst minimum, but in the columns that are undefined at
    times (``skip``: beta and kappa, NaN below ``physics.outputs.V_DIRECTION``), whose NaN steps
    are counted in ``undefined`` and left out (a column undefined at every step has no max)."""

    last: dict = field(default_factory=dict)
    max: dict = field(default_factory=dict)      # name -> (value, t)
    min: dict = field(default_factory=dict)      # name -> (value, t)
    rows: int = 0
    undefined: dict = field(default_factory=dict)    # name -> steps it was NaN (skip columns)
    skip: frozenset = field(default_factory=_direction_columns)

    def update(self, names, chunk: np.ndarray) -> None:
        """Fold in a chunk of rows (2-D array, columns in ``names`` order, ``t`` among them)."""
        if len(chunk) == 0:
            return
        t = chunk[:, names.index("t")] if "t" in names else None
        nan = np.isnan(chunk)
        skipped = np.array([n in self.skip for n in names], dtype=bool)
        has_nan = nan.any(axis=0) & ~skipped
        first_nan = np.argmax(nan, axis=0)            # a column's first NaN is its worst of both
        picks = {"max": np.where(has_nan, first_nan, np.argmax(np.where(nan, -np.inf, chunk), axis=0)),
                 "min": np.where(has_nan, first_nan, np.argmin(np.where(nan, np.inf, chunk), axis=0))}
        defined = ~(nan.all(axis=0) & skipped)        # a skipped column with no value in the chunk
        last = chunk[-1]
        for kind, better in (("max", np.greater), ("min", np.less)):
            rows = picks[kind]
            values = chunk[rows, np.arange(chunk.shape[1])]
            seen = getattr(self, kind)
            for j, name in enumerate(names):
                if not defined[j]:
                    continue
                v = float(values[j])
                old = seen.get(name)
                if old is None or (not np.isnan(old[0]) and (np.isnan(v) or better(v, old[0]))):
                    seen[name] = (v, None if t is None else float(t[rows[j]]))
        for j, name in enumerate(names):
            self.last[name] = float(last[j])
            if skipped[j]:
                self.undefined[name] = self.undefined.get(name, 0) + int(nan[:, j].sum())
        self.rows += len(chunk)

    @classmethod
    def of(cls, columns: Mapping[str, np.ndarray]) -> "ColumnStats":
        names = list(columns)
        stats = cls()
        if names:
            stats.update(names, np.column_stack([np.asarray(columns[n], dtype=np.float64) for n in names]))
        for n in names:  # columns the run has, even with no rows
            stats.last.setdefault(n, None)
        return stats


def evaluate(expectations: Expectations, columns) -> list[str]:
    """Messages for every expectation that does not hold (an empty list: all hold).

    ``columns``: the run's columns (name -> array) or their ``ColumnStats``.
    final: the last row's value must lie in [low, high]; max: the run's maximum must not exceed
    the bound; min: the run's minimum must not fall below it. A NaN never satisfies a bound; in
    beta and kappa (undefined below ``physics.outputs.V_DIRECTION``) max and min are over the
    steps where they are defined, and a bound on one undefined at every step (or, for final, at
    the last) fails, saying so.
    A column the run does not have is reported as a failure (``check_expect_columns`` catches
    those before a run).
    """
    stats = columns if isinstance(columns, ColumnStats) else ColumnStats.of(columns)
    failures = []

    def missing(key, col):
        if col not in stats.last:
            failures.append(f"{key}: the run has no column '{col}'")
            return True
        if stats.rows == 0:
            failures.append(f"{key}: the run has no rows")
            return True
        return False

    for col, (low, high) in expectations.final.items():
        key = f"expect.final.{col}"
        if missing(key, col):
            continue
        v = stats.last[col]
        if col in stats.skip and v is not None and np.isnan(v):
            failures.append(f"{key}: {col} is undefined (NaN) at the last step: {_undefined()}")
            continue
        if not low <= v <= high:
            shown = _shown(v, lambda x: low <= x <= high)
            failures.append(f"{key}: {shown} not in [{low:.10g}, {high:.10g}]")
    for kind, bound_ok in (("max", lambda x, b: x <= b), ("min", lambda x, b: x >= b)):
        for col, bound in getattr(expectations, kind).items():
            key = f"expect.{kind}.{col}"
            if missing(key, col):
                continue
            if col not in getattr(stats, kind):
                failures.append(f"{key}: {col} is undefined (NaN) at every step: {_undefined()}")
                continue
            v, when_t = getattr(stats, kind)[col]
            if bound_ok(v, bound):
                continue
            shown = _shown(v, lambda x, b=bound, ok=bound_ok: ok(x, b))
            when = f" at t = {when_t:.6g} s" if when_t is not None else ""
            relation = "exceeds" if kind == "max" else "is below"
            failures.append(f"{key}: {kind} {shown}{when} {relation} {bound:.10g}")
    return failures


def undefined_notes(expectations: Expectations, stats: ColumnStats) -> list[str]:
    """One note per [expect] bound on beta or kappa that was checked over fewer steps than the
    run has (the others were undefined): so that skipping them is never silent."""
    notes = []
    for kind in ("final", "max", "min"):
        for col in getattr(expectations, kind):
            n = stats.undefined.get(col, 0)
            if kind != "final" and 0 < n < stats.rows:
                notes.append(f"expect.{kind}.{col}: checked over the {stats.rows - n} of {stats.rows} steps "
                             f"where {col} is defined (in the other {n}, {_undefined()})")
    return notes


def _shown(value: float, holds: Callable[[float], bool]) -> str:
    """``value`` in few digits, but enough that the shown number also fails the check."""
    for digits in range(6, 18):
        text = f"{value:.{digits}g}"
        if not holds(float(text)):
            return text
    return repr(value)
