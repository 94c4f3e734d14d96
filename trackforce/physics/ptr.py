"""Raw pointers to array data, for the hot kernels.

Numba reference-counts every array it passes to a function or slices, and in a loop of small
calls (one per contact-window column, per cell) those atomic counter updates cost more than
the arithmetic. The kernels therefore take their arrays once, turn them into raw pointers with
``fptr``/``iptr`` (which index like arrays: ``p[i]``), and pass the pointers on. The public
kernels keep array arguments; the arrays outlive the call, so the pointers stay valid.

With numba's JIT disabled (``NUMBA_DISABLE_JIT=1``, to step through the kernels in a debugger
or measure their coverage) the pointers are ctypes pointers, which index the same way, so the
same kernels run as plain Python on the same memory.
"""

from __future__ import annotations

import ctypes

from numba import config, njit, types
from numba.extending import intrinsic

_CTYPES = {types.float64: ctypes.c_double, types.int32: ctypes.c_int32, types.int64: ctypes.c_int64,
           types.uint8: ctypes.c_uint8}
"""The ctypes element of each numba element type a pointer may have (the pure-Python pointers)."""


def _python_pointer(element, name: str):
    """``name(addr)`` as plain Python: a ctypes pointer to ``element`` values at ``addr``."""
    pointer = ctypes.POINTER(_CTYPES[element])

    def ptr(addr):
        return ctypes.cast(int(addr), pointer)

    ptr.__name__ = ptr.__qualname__ = name
    ptr.__doc__ = f"The {element} pointer at integer address ``addr`` (a ctypes pointer: the JIT is disabled)."
    return ptr


def pointer_intrinsic(element, name: str):
    """An intrinsic ``name(addr)``: the pointer to ``element`` values (a numba type) at integer
    address ``addr``. One definition for every element type the kernels and the plugin use; a
    ctypes pointer when numba's JIT is disabled."""
    if config.DISABLE_JIT:
        return _python_pointer(element, name)

    def ptr(typingctx, addr):
        sig = types.CPointer(element)(types.intp)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(types.CPointer(element)))

        return sig, codegen

    ptr.__name__ = ptr.__qualname__ = name
    ptr.__doc__ = f"The {element} pointer at integer address ``addr``."
    return intrinsic(ptr)


f64_ptr = pointer_intrinsic(types.float64, "f64_ptr")
i32_ptr = pointer_intrinsic(types.int32, "i32_ptr")


@njit(cache=True, inline="always")
def fptr(arr, offset=0):
    """Pointer to ``arr[offset]`` of a contiguous float64 array."""
    return f64_ptr(arr.ctypes.data + 8 * offset)


@njit(cache=True, inline="always")
def iptr(arr, offset=0):
    """Pointer to ``arr[offset]`` of a contiguous int32 array."""
    return i32_ptr(arr.ctypes.data + 4 * offset)


def _address_python(p):
    """The integer address held by the ctypes pointer ``p``."""
    return ctypes.cast(p, ctypes.c_void_p).value


@intrinsic
def _address_intrinsic(typingctx, p):
    """The integer address held by pointer ``p``."""
    if not isinstance(p, types.CPointer):
        return None
    sig = types.intp(p)

    def codegen(context, builder, signature, args):
        return builder.ptrtoint(args[0], context.get_value_type(types.intp))

    return sig, codegen


address = _address_python if config.DISABLE_JIT else _address_intrinsic
"""``address(p)``: the integer address held by pointer ``p``."""


@njit(cache=True, inline="always")
def fptr_at(p, offset):
    """Pointer ``offset`` elements past the float64 pointer ``p``."""
    return f64_ptr(address(p) + 8 * offset)
