"""How sure the fit is: standard errors, correlations and non-identifiability warnings.

With J the Jacobian of the weighted residuals r (noise units) at the optimum and A = J^T J:

- white-noise standard errors: cov = s^2 A^-1, s^2 = sum r^2 / (m - p);
- corrected for correlated residuals (what is reported): a sandwich over the measured columns
  c, cov = A^-1 (sum_c f_c s_c^2 J_c^T J_c) A^-1, with s_c^2 the column's residual variance and
  f_c = (1 + rho_c) / (1 - rho_c) the variance inflation of an AR(1) process with the column's
  lag-one autocorrelation rho_c: the column carries n_c / f_c effectively independent samples.
  Model error and a smooth GNSS drift make the residuals of neighbouring samples alike (rho near
  1), and the white-noise formula then claims far more certainty than the data hold.

A parameter is flagged as not identifiable from the run when its Jacobian column is zero (it
does not change the measured columns), its standard error exceeds its value, or its correlation
with another is beyond ``CORRELATION_LIMIT``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

CORRELATION_LIMIT = 0.98
"""|correlation| above which two fitted parameters are reported as not separable by the run."""


@dataclass(frozen=True)
class Uncertainty:
    """Standard errors by key (corrected, and white-noise), the correlation matrix (``keys``
    order), the effective sample size per column and the warnings (one line each)."""

    keys: tuple[str, ...]
    std_error: dict[str, float]
    std_error_white: dict[str, float]
    correlation: np.ndarray
    effective_samples: dict[str, float]
    warnings: list[str]


def lag_one_autocorrelation(r: np.ndarray) -> float:
    """rho of a residual series (0 for fewer than three samples), clipped to [0, 1)."""
    if len(r) < 3:
        return 0.0
    d = r - r.mean()
    den = float(d @ d)
    rho = float(d[1:] @ d[:-1]) / den if den > 0.0 else 0.0
    return min(max(rho, 0.0), 1.0 - 1e-9)


def uncertainty(keys, values: dict[str, float], residual: np.ndarray, jacobian: np.ndarray,
                slices: dict[str, slice], signed: set[str] = frozenset()) -> Uncertainty:
    """Standard errors and correlations of the fitted ``values`` (see the module docstring).
    ``signed``: keys whose value may be zero or negative (``time_offset``, ``initial.*``): no
    warning when their standard error exceeds their value."""
    m, p = jacobian.shape
    dof = max(m - p, 1)
    norms = np.sqrt((jacobian ** 2).sum(axis=0))
    dead = norms == 0.0
    d = np.where(dead, 1.0, norms)
    Jn = jacobian / d                        # unit columns: A is well scaled
    A_inv = np.linalg.pinv(Jn.T @ Jn, rcond=1e-12)
    s2 = float(residual @ residual) / dof
    cov_white = s2 * A_inv
    meat = np.zeros((p, p))
    n_eff = {}
    for c, sl in slices.items():
        r, Jc = residual[sl], Jn[sl]
        rho = lag_one_autocorrelation(r)
        f = min((1.0 + rho) / (1.0 - rho), max(len(r), 1))
        n_eff[c] = len(r) / f
        meat += f * float(r @ r) / max(len(r) - p * len(r) / m, 1.0) * (Jc.T @ Jc)
    cov = A_inv @ meat @ A_inv
    se = np.sqrt(np.maximum(np.diag(cov), 0.0)) / d
    se_white = np.sqrt(np.maximum(np.diag(cov_white), 0.0)) / d
    se[dead] = se_white[dead] = np.inf
    sd = np.sqrt(np.maximum(np.diag(cov), 0.0))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(sd, sd)
    corr[dead, :] = corr[:, dead] = np.nan
    np.fill_diagonal(corr, 1.0)
    keys = tuple(keys)
    return Uncertainty(keys=keys, std_error=dict(zip(keys, se.tolist())),
                       std_error_white=dict(zip(keys, se_white.tolist())), correlation=corr,
                       effective_samples=n_eff, warnings=_warnings(keys, values, se, corr, dead, signed))


def _warnings(keys, values, se, corr, dead, signed) -> list[str]:
    out = []
    for i, k in enumerate(keys):
        if dead[i]:
            out.append(f"{k} is not identifiable from this run: it does not change the measured "
                       f"columns (choose a manoeuvre that excites it, or fix it)")
        elif k not in signed and se[i] > abs(values[k]):
            out.append(f"{k} is not identifiable from this run: its standard error {se[i]:.3g} "
                       f"exceeds its value {values[k]:.6g}")
        for j in range(i):
            if abs(corr[i, j]) > CORRELATION_LIMIT:
                out.append(f"{keys[j]} and {k} are not separable by this run: correlation "
                           f"{corr[i, j]:+.3f} (fix one, or add a manoeuvre that tells them apart)")
    return out
