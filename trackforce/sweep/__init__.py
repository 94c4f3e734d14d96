"""Parameter sweeps (``trackforce sweep``, issue 16): one scenario over lists of values of its
keys, run locally or on Ray, summarised one row per case.

``trackforce.sweep(path, grid=..., backend="local")`` is this package called as a function
(``api.run_sweep``); it returns the summary as a dict of numpy columns (or a pyarrow Table with
``table_format="arrow"``). The modules: ``cases``, ``run``, ``metrics``, ``table``,
``backends``, ``plot``, ``paths``, ``api`` and ``cli``.
"""

from __future__ import annotations

import sys
import types

from .api import load_cases, run_sweep, sweep_status

__all__ = ["load_cases", "run_sweep", "sweep_status"]


class _CallableModule(types.ModuleType):
    """``trackforce.sweep(...)`` calls ``run_sweep``; ``trackforce.sweep.cases`` stays a module."""

    def __call__(self, *args, **kwargs):
        return run_sweep(*args, **kwargs)


sys.modules[__name__].__class__ = _CallableModule
