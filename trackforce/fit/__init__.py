"""``trackforce fit``: terrain and vehicle parameters from a recorded run (issue 17).

    import trackforce
    result = trackforce.fit("step_steer.toml", "measured.csv",
                            ["terrain.friction", "terrain.shear_modulus"])
    result.values, result.std_error, result.warnings

The modules, one job each: ``log`` (the measured CSV), ``free`` (fitted keys, bounds, noise),
``simulate`` (runs with keys set, in parallel), ``residuals`` (simulated minus measured),
``solve`` (scipy least squares, parallel Jacobian), ``uncertainty`` (standard errors,
correlations, warnings), ``fitted_toml`` (``--out``), ``report`` (``--report``), ``fitting`` (the
whole fit and cross-validation), ``cli`` (the subcommand). Needs scipy (``trackforce[fit]``);
the report's picture needs matplotlib.

This package is callable: ``trackforce.fit(...)`` is ``trackforce.fit.fitting.fit(...)``, so the
function and the package share the name ``trackforce.fit``.
"""

import sys
import types

from .errors import FitError
from .fitting import FitResult, Validation, cross_validate, fit

__all__ = ["FitError", "FitResult", "Validation", "cross_validate", "fit"]


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        return fit(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
