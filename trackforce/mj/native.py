"""Calling MuJoCo's C library from numba-compiled code.

``mj_step`` and ``mj_forward`` are called through their addresses in the ``libmujoco`` that the
``mujoco`` package ships and has already loaded, with an LLVM intrinsic that casts an integer
to a function pointer. Nothing process-specific is baked into the compiled code, so the
kernels stay cacheable (``cache=True``). No Python control callback may be installed while a
compiled loop steps (MuJoCo would call it from inside ``mj_step``): ``Tracks`` checks this.
"""

from __future__ import annotations

import ctypes
import glob
import os

import mujoco
from llvmlite import ir
from numba import types
from numba.extending import intrinsic


@intrinsic
def call_mj(typingctx, fn, m, d):
    """Call ``void fn(const mjModel*, mjData*)`` at address ``fn`` with raw pointers m, d."""
    sig = types.void(types.intp, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        i8p = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i8p])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fptr, [builder.inttoptr(args[1], i8p), builder.inttoptr(args[2], i8p)])
        return context.get_dummy_value()

    return sig, codegen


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


def function_address(name: str) -> int:
    """Address of a C function of the loaded MuJoCo library (``mj_step``, ``mj_forward``)."""
    return ctypes.cast(getattr(library(), name), ctypes.c_void_p).value
