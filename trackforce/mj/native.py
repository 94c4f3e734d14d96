"""The MuJoCo C library that the ``mujoco`` package ships and has loaded, through ctypes (the
engine plugin registers itself and reads the plugin struct's size with it)."""

from __future__ import annotations

import ctypes
import glob
import os

import mujoco


_LIB = None


def library() -> ctypes.CDLL:
    """The MuJoCo C library the mujoco package ships and has loaded (ctypes)."""
    global _LIB
    if _LIB is None:
        here = os.path.dirname(mujoco.__file__)
        cands = sorted(glob.glob(os.path.join(here, "libmujoco.so*"))) + sorted(glob.glob(os.path.join(here, "*mujoco*.dylib")))
        if not cands:
            raise RuntimeError("trackforce: cannot find the MuJoCo C library beside the mujoco package")
        _LIB = ctypes.CDLL(cands[0])
    return _LIB
