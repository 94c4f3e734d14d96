"""The optional extras (``pip install 'trackforce[NAME]'``) and what needs each, checked before
anything runs or is written.

    need("rerun", "--rrd")       # ExtraMissing: "--rrd: recording needs rerun-sdk: pip install ..."

| extra | package | needed by |
|---|---|---|
| rerun | rerun-sdk | ``run --rrd``, ``sweep --each rrd``, ``paths.rrd`` of ``sweep --plot``, ``write_rrd`` |
| plot | matplotlib | ``summary.png`` of ``sweep --plot``, ``fit.png`` of ``fit --report`` |
| ray | ray | ``sweep --backend ray`` |
| fit | scipy | ``fit`` |
| warp | warp-lang, mujoco-warp | ``sweep --backend warp``, ``bench --warp``, ``trackforce.warp`` (checked there: ``WarpUnavailable``) |

Each check imports the package (a broken install fails here, not after the work is done); the
callers turn ``ExtraMissing`` into their own bad-input error (exit status 2), one line naming the
option and the install command.
"""

from __future__ import annotations

import importlib

__all__ = ["EXTRAS", "ExtraMissing", "missing", "need"]

EXTRAS = {
    "rerun": ("rerun", "recording needs rerun-sdk"),
    "plot": ("matplotlib", "plots need matplotlib"),
    "ray": ("ray", "the ray backend needs ray"),
    "fit": ("scipy", "fitting needs scipy"),
}
"""extra -> (the module it provides, what lacks without it)."""


class ExtraMissing(ImportError):
    """An optional extra that an option needs is not installed (the message says which and how)."""


def missing(extra: str) -> str | None:
    """Why ``extra`` cannot be used, with its install command, or None when it can."""
    module, why = EXTRAS[extra]
    try:
        importlib.import_module(module)
    except ImportError as err:
        # The package itself is missing, or a dependency of it (then reinstalling is not all)
        broken = "" if err.name == module else f" (importing {module} failed: {err})"
        return f"{why}: pip install 'trackforce[{extra}]'{broken}"
    return None


def need(extra: str, option: str) -> None:
    """Raise ExtraMissing ``"<option>: <why>: pip install 'trackforce[<extra>]'"`` unless the
    extra is installed."""
    why = missing(extra)
    if why is not None:
        raise ExtraMissing(f"{option}: {why}")
