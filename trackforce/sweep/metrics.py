"""The summary metrics of one case (issue 16, item 2), gathered from every step of its run.

``Metrics`` takes the run's rows chunk by chunk (every step, as ``runner.run_scenario`` hands
them to its sink when the output rate is the step rate) and keeps only running sums, so a long
case needs no memory; ``summary(stats)`` adds what the run's ``ColumnStats`` already holds.

Steady state (MODEL.md section 10's steady turn): the means of the yaw rate omega [rad/s], the
speed [m/s] and the side-slip beta [rad] over the last ``STEADY_WINDOW`` of the run. The state
was steady when, for each, the means over the window's two halves differ by at most
``STEADY_TOLERANCE`` of the window's mean, or of the floor ``STEADY_FLOOR`` when the mean is
smaller (a straight run's omega is steady at zero). The turning radius is speed / |omega|, empty
below ``STRAIGHT_YAW_RATE``. A metric that does not exist for a case is NaN (an empty cell).
The side-slip is undefined (NaN) below ``physics.outputs.V_DIRECTION``: ``peak_beta`` and the
steady ``side_slip`` are over the steps where it is defined (empty when it never is).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["METRICS", "Metrics", "STEADY_FLOOR", "STEADY_TOLERANCE", "STEADY_WINDOW",
           "STRAIGHT_YAW_RATE"]

STEADY_WINDOW = 0.2
"""The steady-state metrics are means over this last fraction of the run's duration."""
STEADY_TOLERANCE = 0.02
"""Steady: the two halves of the window differ by at most this fraction of the mean."""
STEADY_FLOOR = {"omega": 0.01, "speed": 0.01, "beta": 0.005}
"""Absolute floors [rad/s, m/s, rad] of the relative change, so that a quantity steady near
zero counts as steady."""
STRAIGHT_YAW_RATE = 1e-3
"""rad/s: below this steady |omega| the run is straight and has no turning radius."""

METRICS: dict[str, tuple[str, str]] = {
    "final_x": ("m", "final x of the CoG"),
    "final_y": ("m", "final y of the CoG"),
    "final_yaw": ("rad", "final yaw (continuous)"),
    "distance": ("m", "path length of the CoG"),
    "peak_beta": ("rad", "peak |side-slip angle|"),
    "steady": ("", "1 if steady over the last 20 %, else 0"),
    "steady_change": ("", "largest relative change over the last 20 %"),
    "yaw_rate": ("rad/s", "steady yaw rate"),
    "speed": ("m/s", "steady speed"),
    "turning_radius": ("m", "steady turning radius speed/|yaw rate|"),
    "side_slip": ("rad", "steady side-slip angle"),
    "min_shoe_load": ("N", "smallest road-wheel load"),
    "max_shoe_load": ("N", "largest road-wheel load"),
    "lifted_steps": ("", "steps with a lifted wheel"),
    "peak_track_force": ("N", "peak |track force|"),
}
"""Each summary metric's column name -> (unit, meaning), in the summary's column order."""

_STEADY = ("omega", "speed", "beta")


class Metrics:
    """Running sums over a run's every-step rows for the metrics ``ColumnStats`` lacks.

    ``duration`` [s] places the steady window; rows with ``t`` at or after
    ``(1 - STEADY_WINDOW) * duration`` count, split into halves at the window's middle.
    """

    def __init__(self, duration: float, steps: int):
        self.steps = steps
        self.window_start = (1.0 - STEADY_WINDOW) * duration
        self.window_middle = (1.0 - STEADY_WINDOW / 2.0) * duration
        self.distance = 0.0
        self.lifted_steps = 0
        self.rows = 0
        self._last_xy: tuple[float, float] | None = None
        self._sums = {half: dict.fromkeys(_STEADY, 0.0) for half in (0, 1)}
        self._counts = {half: dict.fromkeys(_STEADY, 0) for half in (0, 1)}   # the defined rows

    def add(self, names: list[str], rows: np.ndarray) -> None:
        """Fold in a chunk of consecutive rows (columns in ``names`` order)."""
        if len(rows) == 0:
            return
        col = {n: rows[:, j] for j, n in enumerate(names)}
        self._add_distance(col["x"], col["y"])
        self._add_lifted(col)
        t = col["t"]
        for half, pick in enumerate(((t >= self.window_start) & (t < self.window_middle),
                                     t >= self.window_middle)):
            for name in _STEADY:
                values = col[name][pick]
                defined = ~np.isnan(values)       # beta: NaN below V_DIRECTION, left out
                self._counts[half][name] += int(defined.sum())
                self._sums[half][name] += float(values[defined].sum())
        self.rows += len(rows)

    def _add_distance(self, x: np.ndarray, y: np.ndarray) -> None:
        if self._last_xy is not None:
            x = np.concatenate(([self._last_xy[0]], x))
            y = np.concatenate(([self._last_xy[1]], y))
        self.distance += float(np.hypot(np.diff(x), np.diff(y)).sum())
        self._last_xy = (float(x[-1]), float(y[-1]))

    def _add_lifted(self, col: dict) -> None:
        """Steps (rows 0 .. steps-1: the last row's forces are never applied) with a wheel
        clamped at zero load on either track."""
        lifted = (col["liftoff_right"] > 0) | (col["liftoff_left"] > 0)
        step = self.rows + np.arange(len(lifted))
        self.lifted_steps += int((lifted & (step < self.steps)).sum())

    def steady(self) -> dict[str, float]:
        """steady (1/0), steady_change and the steady means (NaN when not steady). The side-slip
        counts only where it is defined; undefined over a half of the window (the vehicle at rest,
        a pivot), it is not judged and ``side_slip`` is NaN."""
        counts = {name: (self._counts[0][name], self._counts[1][name]) for name in _STEADY}
        if 0 in counts["omega"] or 0 in counts["speed"]:
            return {"steady": math.nan, "steady_change": math.nan, "yaw_rate": math.nan,
                    "speed": math.nan, "turning_radius": math.nan, "side_slip": math.nan}
        means, change = dict.fromkeys(_STEADY, math.nan), 0.0
        for name in _STEADY:
            n0, n1 = counts[name]
            if n0 == 0 or n1 == 0:
                continue
            a, b = self._sums[0][name] / n0, self._sums[1][name] / n1
            mean = (self._sums[0][name] + self._sums[1][name]) / (n0 + n1)
            change = max(change, abs(b - a) / max(abs(mean), STEADY_FLOOR[name]))
            means[name] = mean
        steady = change <= STEADY_TOLERANCE
        out = {"steady": float(steady), "steady_change": change}
        om, v, beta = (means[k] if steady else math.nan for k in _STEADY)
        radius = v / abs(om) if steady and abs(om) >= STRAIGHT_YAW_RATE else math.nan
        out.update(yaw_rate=om, speed=v, turning_radius=radius, side_slip=beta)
        return out

    def summary(self, stats) -> dict[str, float]:
        """Every metric of METRICS, from these sums and the run's ``ColumnStats`` (every step)."""
        loads = [n for n in stats.last if n.startswith(("load_right_", "load_left_"))]
        out = {
            "final_x": stats.last["x"], "final_y": stats.last["y"], "final_yaw": stats.last["yaw"],
            "distance": self.distance,
            "peak_beta": (max(abs(stats.max["beta"][0]), abs(stats.min["beta"][0])) if "beta" in stats.max
                          else math.nan),             # beta undefined at every step
            **self.steady(),
            "min_shoe_load": min(stats.min[n][0] for n in loads),
            "max_shoe_load": max(stats.max[n][0] for n in loads),
            "lifted_steps": float(self.lifted_steps),
            "peak_track_force": max(max(abs(stats.max[n][0]), abs(stats.min[n][0]))
                                    for n in ("force_right", "force_left")),
        }
        return {k: float(out[k]) for k in METRICS}
