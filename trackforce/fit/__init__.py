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
function and the package share the name ``trackforce.fit``. Importing the package (as the
command line does to register the subcommand) loads neither MuJoCo nor scipy.
"""

import sys
import types

from .errors import FitError

__all__ = ["FitError", "FitResult", "Validation", "cross_validate", "fit"]


def fit(*args, **kwargs):
    """``trackforce.fit.fitting.fit``: see there (imported on first use, with MuJoCo)."""
    from .fitting import fit as _fit
    return _fit(*args, **kwargs)


def __getattr__(name):
    if name in ("FitResult", "Validation", "cross_validate"):
        from . import fitting
        return getattr(fitting, name)
    raise AttributeError(f"module 'trackforce.fit' has no attribute {name!r}")


class _CallableModule(types.ModuleType):
    def __call__(self, *args, **kwargs):
        return fit(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
