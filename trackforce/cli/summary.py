"""The line ``trackforce run`` prints for each finished run, and its note on the row rate."""

from __future__ import annotations

import math
import sys

__all__ = ["rate_note", "summary"]


def summary(scn, result, stats) -> str:
    """``<name>: final x=.. m y=.. m yaw=..° | <sim> s simulated in <wall> s (<rtf>x real time)``,
    from a scenario, its run's result (``wall_time`` [s], ``row_rate`` [Hz]) and the run's
    column statistics (``expect.ColumnStats``)."""

    def last(name: str) -> float:
        v = stats.last.get(name)
        return math.nan if v is None else float(v)

    sim = last("t")
    if math.isnan(sim):
        sim = float(scn.duration)
    wall = float(result.wall_time)
    rtf = sim / wall if wall > 0 else math.inf
    text = (f"{scn.name}: final x={last('x'):.3f} m y={last('y'):.3f} m "
            f"yaw={math.degrees(last('yaw')):.2f}{_degree_sign()} | {sim:g} s simulated in "
            f"{wall:.2f} s ({_ratio(rtf)}x real time)")
    row_rate = getattr(result, "row_rate", math.nan)
    return text + (f", output rows at {row_rate:.6g} Hz" if math.isfinite(row_rate) else "")


def rate_note(scn, result) -> str | None:
    """A note when ``[output] rate`` is not a whole number of steps (``spec.rate_note``)."""
    from trackforce.scenario.spec import rate_note as step_note

    if scn.output.rate is None:
        return None
    note = step_note(scn.output.rate, result.timestep)
    return None if note is None else f"{scn.path}: [output] {note}"


def _ratio(r: float) -> str:
    if not math.isfinite(r):
        return "inf"
    return f"{r:.0f}" if r >= 100 else f"{r:.1f}" if r >= 10 else f"{r:.2f}"


def _degree_sign() -> str:
    try:
        "°".encode(sys.stdout.encoding or "ascii")
    except (UnicodeEncodeError, LookupError):
        return " deg"
    return "°"
