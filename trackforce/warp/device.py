"""Warp and MuJoCo Warp, imported once for the package (the extra ``warp``), and the device.

Warp prints a banner when it starts and a line for every module it loads; trackforce keeps the
console quiet (``warp.config.quiet``, ``log_level``), set before MuJoCo Warp's import starts Warp.
"""

from __future__ import annotations

INSTALL = "the Warp batch needs warp-lang and mujoco-warp: pip install 'trackforce[warp]'"


class WarpUnavailable(ImportError):
    """The extra ``warp`` is not installed (the message says how to install it)."""


try:
    import warp as wp

    wp.config.quiet = True
    wp.config.log_level = wp.LOG_WARNING
    import mujoco_warp as mjw
except ImportError as _err:           # pragma: no cover - the extra is part of the test extra
    raise WarpUnavailable(f"{INSTALL} ({_err})") from None


def resolve(device=None):
    """The Warp device to run on: ``device`` (a name such as "cpu" or "cuda:0", or a Warp
    device), else Warp's default (the first GPU if there is one, else the CPU)."""
    wp.init()
    return wp.get_device(device)


__all__ = ["INSTALL", "WarpUnavailable", "mjw", "resolve", "wp"]
