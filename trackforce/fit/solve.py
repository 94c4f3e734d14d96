"""The least-squares fit: scipy's ``least_squares`` over the free parameters, with a
finite-difference Jacobian whose runs go in parallel.

The parameters are scaled by their starting values (``z = x / scale``), so the trust region
and the difference steps are relative. The Jacobian is forward differences, one run per
simulated parameter, all at once on the simulator's pool; ``time_offset`` needs no run (it only
shifts the comparison). Each residual evaluation is one full run, cached by its values, since
``least_squares`` asks for the Jacobian at the point it has just evaluated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import FitError
from .free import TIME_OFFSET, FreeParameter
from .residuals import Residuals

LOSSES = ("linear", "soft_l1", "huber", "cauchy", "arctan")
"""scipy's losses; all but "linear" are robust (residuals beyond ``loss_scale`` noise units count less)."""
FAILED_RUN_RESIDUAL = 1e6
"""Residual [noise units] of every sample when a trial step's run fails (diverges, or the
vehicle model refuses the values): the optimiser rejects the step and shrinks its region."""
DIFF_STEP = 1e-6
"""Forward-difference step, relative to a parameter's scale: the runs are deterministic to
rounding, so the step error (about the step) dominates, far below any noise."""


@dataclass
class Solution:
    """The optimum: ``values`` by key; ``jacobian`` of the weighted residuals by the physical
    parameters (rows: residuals, columns: ``keys``); ``run`` the optimum's columns."""

    keys: tuple[str, ...]
    values: dict[str, float]
    residual: np.ndarray
    jacobian: np.ndarray
    run: dict[str, np.ndarray]
    iterations: int
    status: str
    failed_runs: int = 0
    """Trial steps whose run failed (rejected by the optimiser)."""


class Problem:
    """The residual vector and its Jacobian as functions of the scaled parameters z."""

    def __init__(self, free: list[FreeParameter], start: dict[str, float], res: Residuals,
                 sim):
        self.free, self.res, self.sim = free, res, sim
        self.keys = tuple(p.key for p in free)
        self.scale = np.array([abs(start[p.key]) or (p.high - p.low) / 20.0 for p in free])
        self.z0 = np.array([start[p.key] for p in free]) / self.scale
        self.lo = np.array([p.low for p in free]) / self.scale
        self.hi = np.array([p.high for p in free]) / self.scale
        for p in free:
            if not p.low < start[p.key] < p.high:
                raise FitError(f"--free: {p.key}: the starting value {start[p.key]:g} is not "
                               f"inside the bounds {p.low:g}:{p.high:g}")
        self._cache: dict[tuple, dict] = {}
        self.failed_runs = 0

    def values(self, z) -> dict[str, float]:
        return {k: float(v) for k, v in zip(self.keys, np.asarray(z) * self.scale)}

    def _split(self, values):
        run_values = {k: v for k, v in values.items() if k != TIME_OFFSET}
        return run_values, values.get(TIME_OFFSET, 0.0)

    def run(self, values) -> dict:
        run_values, _ = self._split(values)
        key = tuple(sorted(run_values.items()))
        if key not in self._cache:
            self._cache = {key: self.sim.run(run_values)}
        return self._cache[key]

    def fun(self, z) -> np.ndarray:
        values = self.values(z)
        try:
            run = self.run(values)
        except FitError:
            if np.array_equal(z, self.z0):
                raise
            self.failed_runs += 1
            return np.full(self.res.size, FAILED_RUN_RESIDUAL)
        return self.res.weighted(run, self._split(values)[1])

    def jac(self, z) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        f0 = self.fun(z)
        base = self.run(self.values(z))
        steps = DIFF_STEP * np.maximum(np.abs(z), 1.0)
        steps = np.where(z + steps > self.hi, -steps, steps)
        points = [z + h * e for h, e in zip(steps, np.eye(len(z)))]
        simulated = [i for i, p in enumerate(self.free) if p.simulated]
        runs = dict(zip(simulated, self.sim.run_all([self._split(self.values(points[i]))[0]
                                                     for i in simulated]))) if simulated else {}
        J = np.empty((len(f0), len(z)))
        for i, point in enumerate(points):
            values = self.values(point)
            f = self.res.weighted(runs.get(i, base), self._split(values)[1])
            J[:, i] = (f - f0) / steps[i]
        return J


def solve(free: list[FreeParameter], start: dict[str, float], res: Residuals, sim,
          loss: str = "linear", loss_scale: float = 3.0, max_iterations: int = 50) -> Solution:
    """Weighted least squares of the residuals over ``free`` from ``start`` (MODEL.md units)."""
    from scipy.optimize import least_squares   # the extra trackforce[fit]; fit() checked it
    if loss not in LOSSES:
        raise FitError(f"--loss: {loss!r} is not one of {', '.join(LOSSES)}")
    prob = Problem(free, start, res, sim)
    out = least_squares(prob.fun, prob.z0, jac=prob.jac, bounds=(prob.lo, prob.hi), method="trf",
                        loss=loss, f_scale=loss_scale, max_nfev=max_iterations, x_scale=1.0)
    values = prob.values(out.x)
    # scipy's Jacobian at the optimum is the plain one for the linear loss (scaled by the robust
    # loss's weights otherwise: then evaluate it again)
    J = (np.asarray(out.jac) if loss == "linear" else prob.jac(out.x)) / prob.scale
    return Solution(keys=prob.keys, values=values, residual=prob.fun(out.x), jacobian=J,
                    run=prob.run(values), iterations=int(out.nfev), status=str(out.message),
                    failed_runs=prob.failed_runs)
