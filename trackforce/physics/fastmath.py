"""Fast maths for the per-cell pass: 1 - e^(-x), the shear-stress factor of Eq. 56.

Evaluated for every cell at every step; libm's ``expm1`` is a costly call (it was a third of a
trackforce step), so ``one_minus_exp`` is a short polynomial inlined into the cell pass, with
2^(-n) built from its exponent bits (``f64_bits``) rather than read from a table (a table
gather waits on memory after each ``mj_step``). Nothing here knows the model.
"""

from __future__ import annotations

import math
import struct

from llvmlite import ir
from numba import config, njit, types
from numba.extending import intrinsic

_H = 1.0 / 16.0
_INV_LN2 = 1.4426950408889634
_LN2_HI = 6.93147180369123816490e-01     # ln 2 in two parts (Cody-Waite): n * _LN2_HI is exact
_LN2_LO = 1.90821492927058770002e-10
_C = [(-1.0) ** k / math.factorial(k) for k in range(14)]
_C0, _C1, _C2, _C3, _C4, _C5, _C6, _C7, _C8, _C9, _C10, _C11, _C12, _C13 = _C


@intrinsic
def _f64_bits_intrinsic(typingctx, bits):
    """The float64 whose bit pattern is the int64 ``bits``."""
    sig = types.float64(types.int64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return sig, codegen


def _f64_bits_python(bits):
    """The float64 whose bit pattern is the int64 ``bits`` (plain Python: the JIT is disabled)."""
    return struct.unpack("<d", struct.pack("<q", bits))[0]


f64_bits = _f64_bits_python if config.DISABLE_JIT else _f64_bits_intrinsic
"""``f64_bits(bits)``: the float64 whose bit pattern is the int64 ``bits``."""


@njit(cache=True, error_model="numpy", inline="always")
def one_minus_exp(x):
    """1 - e^(-x) for x >= 0, the shear-stress factor of Eq. 56, to about 1e-14 relative.

    Evaluated for every cell at every step, and libm's expm1 is a costly call (it was a third
    of a trackforce step), so it is done here in a few multiplications, inlined: below h = 1/16
    the Taylor series of -expm1(-x) to x^8 (truncation < 1e-15 relative); up to 38,
    e^(-x) = 2^(-n) e^(-r) with n = round(x / ln 2), r = x - n ln 2 (|r| <= ln 2 / 2, ln 2 in
    two parts), the series of e^(-r) to r^13 in Estrin's scheme (truncation 4e-18) and 2^(-n)
    made from its exponent bits (no table: a table gather waits on memory after each mj_step);
    beyond 38 it is 1.0 exactly (e^-38 < 2^-54, so 1 - e^-x rounds to 1)."""
    if x < _H:
        x2 = x * x
        p = (1.0 - x * 0.5) + x2 * (1.0 / 6.0 - x * (1.0 / 24.0)) \
            + x2 * x2 * ((1.0 / 120.0 - x * (1.0 / 720.0)) + x2 * (1.0 / 5040.0 - x * (1.0 / 40320.0)))
        return x * p
    if x >= 38.0:
        return 1.0
    n = int(x * _INV_LN2 + 0.5)
    r = (x - n * _LN2_HI) - n * _LN2_LO
    r2 = r * r
    r4 = r2 * r2
    r8 = r4 * r4
    q = ((_C0 + _C1 * r) + r2 * (_C2 + _C3 * r)) + r4 * ((_C4 + _C5 * r) + r2 * (_C6 + _C7 * r)) \
        + r8 * (((_C8 + _C9 * r) + r2 * (_C10 + _C11 * r)) + r4 * (_C12 + _C13 * r))
    return 1.0 - f64_bits((1023 - n) << 52) * q


