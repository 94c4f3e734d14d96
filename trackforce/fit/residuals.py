"""Residuals: simulated minus measured, at the measurement times, divided by the noise.

For column c at measured time t_i: r_i = (sim_c(t_i + time_offset) - meas_c(t_i)) / sigma_c,
the run interpolated linearly between its rows (one per step); 0 where the run's value is
undefined (beta, kappa below ``physics.outputs.V_DIRECTION``: NaN). The measured yaw is unwrapped
once, when the residuals are set up: along the log (``np.unwrap``) and then by the whole turns
that bring its first sample nearest the starting run's yaw there. The run's yaw is continuous
(SCENARIO.md), so later runs are compared with the same measured yaw, never re-wrapped.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .log import MeasuredLog

YAW = "yaw"


@dataclass(frozen=True)
class Residuals:
    """The measured side of the comparison: for each column its times [s], values and noise."""

    columns: tuple[str, ...]
    times: dict[str, np.ndarray]
    measured: dict[str, np.ndarray]
    sigma: dict[str, float]

    @classmethod
    def from_log(cls, log: MeasuredLog, sigma: dict[str, float], start: dict[str, np.ndarray]):
        """Residuals for ``log``; ``start`` is the starting run's columns (yaw's whole turns)."""
        times, measured = {}, {}
        for c in log.columns:
            m = log.mask(c)
            times[c], measured[c] = log.t[m], log.values[c][m]
        if YAW in measured:
            measured[YAW] = _unwrap_near(measured[YAW], np.interp(times[YAW][0], start["t"], start[YAW]))
        return cls(tuple(log.columns), times, measured, dict(sigma))

    @property
    def size(self) -> int:
        return sum(len(self.times[c]) for c in self.columns)

    def slices(self) -> dict[str, slice]:
        """Where each column's residuals sit in the stacked vector."""
        out, k = {}, 0
        for c in self.columns:
            out[c] = slice(k, k + len(self.times[c]))
            k += len(self.times[c])
        return out

    def simulated(self, run: dict[str, np.ndarray], column: str, offset: float = 0.0) -> np.ndarray:
        """The run's ``column`` at the measurement times (shifted by ``offset``; clamped to the run)."""
        return np.interp(self.times[column] + offset, run["t"], run[column])

    def weighted(self, run: dict[str, np.ndarray], offset: float = 0.0) -> np.ndarray:
        """The stacked residual vector (dimensionless, in noise units). Where the run's value is
        undefined (NaN: beta and kappa below ``physics.outputs.V_DIRECTION``), the residual is 0:
        that measurement says nothing about the parameters (the vector keeps its length)."""
        r = np.concatenate([(self.simulated(run, c, offset) - self.measured[c]) / self.sigma[c]
                            for c in self.columns])
        return np.where(np.isnan(r), 0.0, r)

    def rms(self, run: dict[str, np.ndarray], offset: float = 0.0) -> dict[str, float]:
        """RMS of simulated minus measured per column [SI], over the measurements where the run's
        value is defined (NaN when it is defined at none)."""
        out = {}
        for c in self.columns:
            d = self.simulated(run, c, offset) - self.measured[c]
            d = d[~np.isnan(d)]
            out[c] = float(np.sqrt(np.mean(d ** 2))) if d.size else math.nan
        return out


def _unwrap_near(yaw: np.ndarray, reference: float) -> np.ndarray:
    """``yaw`` unwrapped along time, shifted by whole turns so that its first value is within
    half a turn of ``reference`` [rad]."""
    y = np.unwrap(yaw)
    turns = round((reference - y[0]) / (2.0 * math.pi))
    return y + 2.0 * math.pi * turns
