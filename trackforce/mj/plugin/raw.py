"""Raw memory access and MuJoCo's C functions for the plugin's compiled callbacks.

The callbacks get ``mjModel*``/``mjData*`` as plain integers and read fields at the byte
offsets of ``fields``. MuJoCo's stack functions are declared as external symbols resolved by
name in the ``libmujoco`` that the ``mujoco`` package ships (made visible to LLVM once, here), so
no process address is baked into numba's cache.
"""

from __future__ import annotations

import ctypes

from llvmlite import binding
from numba import config, njit, types
from numba.extending import intrinsic

from ...physics.ptr import f64_ptr, i32_ptr, pointer_intrinsic
from ..native import library

binding.load_library_permanently(library()._name)

if config.DISABLE_JIT:
    # The same C functions through ctypes, for the debug path run as plain Python.
    _lib = library()
    mj_markStack = _lib.mj_markStack
    mj_markStack.argtypes, mj_markStack.restype = (ctypes.c_void_p,), None
    mj_freeStack = _lib.mj_freeStack
    mj_freeStack.argtypes, mj_freeStack.restype = (ctypes.c_void_p,), None
    mj_stackAllocNum = _lib.mj_stackAllocNum
    mj_stackAllocNum.argtypes, mj_stackAllocNum.restype = (ctypes.c_void_p, ctypes.c_size_t), ctypes.c_void_p
else:
    mj_markStack = types.ExternalFunction("mj_markStack", types.void(types.intp))
    mj_freeStack = types.ExternalFunction("mj_freeStack", types.void(types.intp))
    mj_stackAllocNum = types.ExternalFunction("mj_stackAllocNum", types.intp(types.intp, types.uintp))
    """``mjtNum* mj_stackAllocNum(mjData*, size_t)`` (pointers passed as 64-bit integers: same ABI)."""


@intrinsic
def void_address(typingctx, p):
    """The integer address of a ``void*`` callback argument."""
    sig = types.intp(types.voidptr)

    def codegen(context, builder, signature, args):
        return builder.ptrtoint(args[0], context.get_value_type(types.intp))

    return sig, codegen


i64_ptr = pointer_intrinsic(types.int64, "i64_ptr")
u8_ptr = pointer_intrinsic(types.uint8, "u8_ptr")


@njit(cache=True, inline="always")
def size_at(base, off):
    """An ``mjtSize`` (int64) field."""
    return i64_ptr(base + off)[0]


@njit(cache=True, inline="always")
def pointer_at(base, off):
    """The address held by a pointer field."""
    return i64_ptr(base + off)[0]


@njit(cache=True, inline="always")
def int_elem(base, off, k):
    """Element k of an ``int*`` array field."""
    return i32_ptr(pointer_at(base, off))[k]


@njit(cache=True, inline="always")
def num_elem(base, off, k):
    """Element k of an ``mjtNum*`` array field."""
    return f64_ptr(pointer_at(base, off))[k]
