"""Shear stress, cell forces, shoe forces and moments, motion resistance: MODEL.md sections 6-7
(the paper's Eqs. 55-65).

    p = P_ij / A_tp,   tau = p * mu * (1 - exp(-j / K))                          (Eqs. 55-56)
    (fx, fy) = -tau * dx*dy * (Vsx, Vsy) / sqrt(Vsx^2 + Vsy^2 + v_eps^2)         (Eqs. 57-61)
    Mz += xc*fy - yc*fx                                                           (Eqs. 62, 64)

The cells tile the shoe, so tau*dx*dy = mu * P_ij/(kx*ky) * (1 - exp(-j/K)): the shoe area
cancels out of the magnitudes. The force opposes the slip velocity; v_eps regularises its
direction near zero slip (v_eps = 0 is the paper exactly, and then a cell with exactly zero
slip velocity makes no force). Hence |(fx, fy)| <= mu * P_cell and |Q_ij| <= mu * P_ij.

    R_j = -f_r * sum_i P_ij * u / sqrt(u^2 + v_eps^2),   u = Vx - y_j * omega          (Eq. 65)

Decision (section 7): R_j opposes the ground speed u of the track line, not its slip velocity.
"""

from __future__ import annotations

import math
import struct

from llvmlite import ir
from numba import config, njit, types
from numba.extending import intrinsic


V_ZERO = 1e-150
"""m/s: a slip speed below this is zero. Its square would be subnormal, and the norm taken from
it imprecise enough to break |f| <= mu P (hypothesis found |Vs| = 1.5e-159 m/s with v_eps = 0)."""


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


_f64_bits = _f64_bits_python if config.DISABLE_JIT else _f64_bits_intrinsic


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
    return 1.0 - _f64_bits((1023 - n) << 52) * q


@njit(cache=True, error_model="numpy", inline="always")
def slip_speed(vsx, vsy, veps):
    """The regularised slip speed sqrt(Vsx^2 + Vsy^2 + v_eps^2) [m/s] of Eqs. 57-61."""
    return math.sqrt(vsx * vsx + vsy * vsy + veps * veps)


@njit(cache=True, error_model="numpy", inline="always")
def shear_weight(jk, denom):
    """w = (1 - e^(-j/K)) / sqrt(Vsx^2 + Vsy^2 + v_eps^2) [s/m] of a cell with slip displacement
    over shear modulus jk = j/K and regularised slip speed ``denom`` (``slip_speed``): the cell
    carrying p_cell [N] makes the force (fx, fy) = -mu p_cell w (Vsx, Vsy) (Eqs. 55-61), the
    loads entering only there. Zero for a slip speed below V_ZERO (no direction, no force); a
    NaN propagates. Written without a branch around the division, so a loop of it vectorises."""
    w = one_minus_exp(jk) / denom
    return 0.0 if denom < V_ZERO else w


@njit(cache=True, error_model="numpy", inline="always")
def motion_resistance(fr, load, vx, omega, y, veps):
    """R_j [N], along x, of a track at lateral position y [m] carrying ``load`` [N] (Eq. 65)."""
    u = vx - y * omega
    denom = math.sqrt(u * u + veps * veps)
    if fr == 0.0 or denom < V_ZERO:
        return 0.0
    return -fr * load * u / denom
