"""``summary.png``: chosen metrics against the first swept key, one line per value of the
second (matplotlib, the optional extra ``trackforce[plot]``).

With three or more swept keys in a grid, each combination of the others gets its own file
``summary-<n>.png`` (titled with those values); in zip mode the keys vary together, so there is
one plot, one line per value of the key that repeats least often (or ``plot_by``), along a key
whose values differ within each line (or ``plot_x``), each line sorted along x, in distinct
colours. The default metrics: steady turning radius, yaw rate and side-slip
when some case turns steadily, the distance when every case comes to rest (a stop), else the
final position and the peak side-slip.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

from trackforce.extras import missing
from trackforce.scenario.spec import ScenarioError

from .cases import Sweep
from .metrics import METRICS

__all__ = ["check_axes", "default_metrics", "write_plots"]

AT_REST = 0.05
"""m/s: a steady speed below this is a vehicle at rest (the sweep is of stops)."""


def check_axes(sweep: Sweep, plot_x: str | None, plot_by: str | None) -> None:
    """Raise ScenarioError (exit 2) before any case runs if matplotlib is missing or an axis
    is not a swept key."""
    why = missing("plot")
    if why is not None:
        raise ScenarioError(f"plot: {why}")
    for option, key in (("--plot-x", plot_x), ("--plot-by", plot_by)):
        if key is not None and key not in sweep.axes:
            raise ScenarioError(f"{option} {key}: not a swept key (swept: "
                                f"{', '.join(sweep.keys) or 'none'})")
    if plot_x is not None and plot_x == plot_by:
        raise ScenarioError("--plot-x and --plot-by must name different keys")


def default_metrics(columns: dict) -> list[str]:
    """The metrics worth plotting for this summary (see the module docstring)."""
    radius = columns["turning_radius"]
    if np.isfinite(radius).any():
        return ["turning_radius", "yaw_rate", "side_slip"]
    speed = columns["speed"]
    if len(speed) and np.isfinite(speed).all() and (np.abs(speed) < AT_REST).all():
        return ["distance"]
    return ["final_x", "final_y", "peak_beta"]


def axes_of(sweep: Sweep, plot_x: str | None, plot_by: str | None) -> tuple[str | None, str | None, list[str]]:
    """(x key, line key, the other keys) of the plots. In zip mode the keys vary together, so
    there is one plot: one line per value of the key with the fewest distinct values that repeat
    (or ``plot_by``), along the first other key whose values differ within each line (or
    ``plot_x``), so that no line runs back and forth between cases of different series."""
    keys = sweep.keys
    if sweep.mode == "zip":
        values = {k: [_key(v) for v in sweep.axes[k]] for k in keys}
        groups = [k for k in keys if 1 < len(set(values[k])) < len(values[k]) and k != plot_x]
        by = plot_by if plot_by is not None else min(groups, key=lambda k: len(set(values[k])), default=None)

        def distinct_in_lines(k):
            lines = values[by] if by is not None else [None] * len(values[k])
            return len(set(zip(lines, values[k]))) == len(values[k])

        x = plot_x or next((k for k in keys if k != by and distinct_in_lines(k)), keys[0] if keys else None)
        return x, (by if by != x else None), []
    x = plot_x or (keys[0] if keys else None)
    rest = [k for k in keys if k != x]
    by = plot_by if plot_by is not None else (rest[0] if rest else None)
    return x, by, [k for k in rest if k != by]


def write_plots(columns: dict, sweep: Sweep, cases, folder: Path, plot_x=None, plot_by=None,
                metrics: list[str] | None = None) -> list[Path]:
    """Write the summary plots into ``folder``; returns the files written."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    metrics = metrics or default_metrics(columns)
    x, by, others = axes_of(sweep, plot_x, plot_by)
    if x is None:
        return []
    values = {k: [c.values[k] for c in sorted(cases, key=lambda c: c.index)] for k in sweep.keys}
    groups = list(itertools.product(*(list(dict.fromkeys(map(_key, values[k]))) for k in others)))
    written = []
    for n, group in enumerate(groups):
        pick = np.ones(len(columns["case"]), dtype=bool)
        for k, v in zip(others, group):
            pick &= np.array([_key(u) == v for u in values[k]])
        fig, axs = plt.subplots(len(metrics), 1, figsize=(6.4, 2.6 * len(metrics)), squeeze=False)
        for ax, metric in zip(axs[:, 0], metrics):
            _panel(ax, columns, values, x, by, metric, pick)
        if others:
            fig.suptitle(", ".join(f"{k} = {v}" for k, v in zip(others, group)), fontsize=9)
        fig.tight_layout()
        name = "summary.png" if len(groups) == 1 else f"summary-{n}.png"
        fig.savefig(folder / name, dpi=110)
        plt.close(fig)
        written.append(folder / name)
    return written


def _panel(ax, columns, values, x, by, metric, pick) -> None:
    import matplotlib

    colors = matplotlib.colormaps["tab10"].colors   # distinct colours, in the lines' order
    xs = np.array([_number(v) for v in values[x]])
    lines = [None] if by is None else sorted(dict.fromkeys(map(_key, values[by])), key=_order)
    for line in lines:
        sel = pick.copy()
        if by is not None:
            sel &= np.array([_key(u) == line for u in values[by]])
        order = np.argsort(xs[sel], kind="stable")
        label = None if by is None else f"{by} = {line}{_unit(by, ' ')}"
        shown = xs[sel][order]
        joined = len(np.unique(shown)) == len(shown)   # one value per x: a line; else points only
        ax.plot(shown, columns[metric][sel][order], marker="o", ms=3, label=label,
                linestyle="-" if joined else "none", color=colors[len(ax.lines) % len(colors)])
    unit, meaning = METRICS[metric]
    ax.set_xlabel(f"{x}{_unit(x, ' [', ']')}")
    ax.set_ylabel(f"{metric} [{unit}]" if unit else metric)
    ax.set_title(meaning, fontsize=9)
    ax.grid(alpha=0.3)
    if by is not None:
        ax.legend(fontsize=7)


def _unit(key: str, before: str, after: str = "") -> str:
    """The swept key's unit (the loader's table), wrapped; "" when it has none."""
    from trackforce.scenario.bounds import BOUNDS

    bound = BOUNDS.get(key)
    return f"{before}{bound.unit}{after}" if bound is not None and bound.unit else ""


def _order(v):
    """Lines in the order of their values (numbers by value, the rest as text after them)."""
    return (0, float(v), "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0.0, str(v))


def _key(v):
    return v if isinstance(v, (int, float, str)) else str(v)


def _number(v) -> float:
    """A swept value on the x axis: a number as is, else its position (NaN for a list)."""
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan
