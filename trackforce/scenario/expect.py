"""[expect]: what a finished run must show (SCENARIO.md). A failed expectation is exit status 1.

``evaluate`` checks the run's columns and returns one message per failure, keyed like the file
(``expect.final.yaw: 0.12 not in [0.2, 0.3]``); the command line prefixes the scenario's file.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np

from trackforce.scenario.spec import Expectations

__all__ = ["evaluate"]


def evaluate(expectations: Expectations, columns: Mapping[str, np.ndarray]) -> list[str]:
    """Messages for every expectation that does not hold (an empty list: all hold).

    final: the last row's value must lie in [low, high]; max: the run's maximum must not exceed
    the bound; min: the run's minimum must not fall below it. A NaN never satisfies a bound.
    A column the run does not have is reported as a failure (``check_expect_columns`` catches
    those before a run).
    """
    failures = []
    t = columns.get("t")
    for col, (low, high) in expectations.final.items():
        key = f"expect.final.{col}"
        values = _column(columns, col)
        if values is None or len(values) == 0:
            failures.append(f"{key}: the run has no column '{col}'" if values is None
                            else f"{key}: the run has no rows")
            continue
        v = float(values[-1])
        if not low <= v <= high:
            shown = _shown(v, lambda x: low <= x <= high)
            failures.append(f"{key}: {shown} not in [{low:.10g}, {high:.10g}]")
    for kind, bound_ok, worst in (("max", lambda x, b: x <= b, np.argmax),
                                  ("min", lambda x, b: x >= b, np.argmin)):
        for col, bound in getattr(expectations, kind).items():
            key = f"expect.{kind}.{col}"
            values = _column(columns, col)
            if values is None or len(values) == 0:
                failures.append(f"{key}: the run has no column '{col}'" if values is None
                                else f"{key}: the run has no rows")
                continue
            values = np.asarray(values, dtype=np.float64)
            nan = np.isnan(values)
            i = int(np.argmax(nan)) if nan.any() else int(worst(values))
            v = float(values[i])
            if bound_ok(v, bound):
                continue
            shown = _shown(v, lambda x, b=bound, ok=bound_ok: ok(x, b))
            when = f" at t = {float(t[i]):.6g} s" if t is not None and len(t) == len(values) else ""
            relation = "exceeds" if kind == "max" else "is below"
            failures.append(f"{key}: {kind} {shown}{when} {relation} {bound:.10g}")
    return failures


def _column(columns: Mapping[str, np.ndarray], name: str):
    return columns[name] if name in columns else None


def _shown(value: float, holds: Callable[[float], bool]) -> str:
    """``value`` in few digits, but enough that the shown number also fails the check."""
    for digits in range(6, 18):
        text = f"{value:.{digits}g}"
        if not holds(float(text)):
            return text
    return repr(value)
