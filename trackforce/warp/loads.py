"""Normal loads under the shoes in Warp: MODEL.md section 8 (Eqs. 18-54, lift-off by Decision 2).

``normal_loads`` applies the load table that packing tabulates (``physics.loads.load_table``:
the affine map of Eqs. 18-27 and 40-54 in a_x, a_y and the tension pulls), then the lift-off
rule, as the numba kernel does (``physics.loads``). The loads go into a row of ``diag``.
"""

from __future__ import annotations

from ..physics.layout import (LOAD_AX, LOAD_AY, LOAD_REST, LOAD_TERMS, LOAD_V, P_LOAD_ADR, P_SIN_APPROACH,
                              P_SIN_DEPARTURE, P_TP, P_WHEEL_ADR, P_WHEEL_NUM)
from .arrays import Rows, f64
from .device import wp

__all__ = ["MAX_WHEELS", "lift_off", "normal_loads", "track_tensions"]

MAX_WHEELS = 30
"""Road wheels per track the lift-off rule's active set (a bit set in an int32) can hold."""


@wp.func
def track_tensions(tp: f64, f: f64):
    """(T_1j, T_nj) [N] of a track with pretension tp pulling with tractive force f (Eqs. 28-39)."""
    if tp - f64(0.5) * f <= f64(0.0):
        return f64(0.0), f
    if tp + f64(0.5) * f <= f64(0.0):
        return -f, f64(0.0)
    return tp - f64(0.5) * f, tp + f64(0.5) * f


@wp.func
def _fit(diag: Rows, par: Rows, r: int, o: int, ow: int, n: int, down: int):
    """fit(A) of Decision 2 for the wheels in the bit set ``down`` (two or more) of the track
    whose loads are diag[r, o:o + n] at wheel positions par[r, ow:ow + n]: (c0, c1, xbar), the
    fitted load of wheel i being P_i + c0 + c1 (xw_i - xbar)."""
    d = f64(0.0)
    dx = f64(0.0)
    xbar = f64(0.0)
    na = int(0)
    for i in range(n):
        if (down >> i) & 1:
            xbar = xbar + par[r, ow + i]
            na += 1
        else:
            d = d + diag[r, o + i]
            dx = dx + diag[r, o + i] * par[r, ow + i]
    xbar = xbar / f64(na)
    s2 = f64(0.0)
    for i in range(n):
        if (down >> i) & 1:
            s2 = s2 + (par[r, ow + i] - xbar) * (par[r, ow + i] - xbar)
    return d / f64(na), (dx - d * xbar) / s2, xbar


@wp.func
def lift_off(diag: Rows, par: Rows, r: int, o: int, ow: int, n: int) -> int:
    """Lift-off of one track (Decision 2; ``physics.loads.liftoff``): diag[r, o:o + n] holds the
    loads of Eq. 18 of a track whose total is > 0 and gets them with every lifted wheel at 0,
    the track's total (and with two or more wheels down its pitch moment) kept. Returns the
    number of wheels lifted."""
    lowest = f64(0.0)
    for i in range(n):
        lowest = wp.min(lowest, diag[r, o + i])
    if lowest == f64(0.0):
        return 0
    down = (1 << n) - 1
    na = n
    for it in range(2 * n):
        if na == 1:
            break
        c0, c1, xbar = _fit(diag, par, r, o, ow, n, down)
        worst = int(-1)
        worst_p = f64(0.0)
        best = int(-1)
        best_p = f64(0.0)
        for i in range(n):
            q = diag[r, o + i] + c0 + c1 * (par[r, ow + i] - xbar)
            if (down >> i) & 1:
                if q < worst_p:
                    worst = i
                    worst_p = q
            elif q > best_p:
                best = i
                best_p = q
        if worst >= 0:
            down = down & ~(1 << worst)
            na -= 1
        elif best >= 0:
            down = down | (1 << best)
            na += 1
        else:
            break
    if na == 1:
        total = f64(0.0)
        for i in range(n):
            total = total + diag[r, o + i]
        for i in range(n):
            v = f64(0.0)
            if (down >> i) & 1:
                v = total
            diag[r, o + i] = v
    else:
        c0, c1, xbar = _fit(diag, par, r, o, ow, n, down)
        for i in range(n):
            q = f64(0.0)
            if (down >> i) & 1:
                q = diag[r, o + i] + c0 + c1 * (par[r, ow + i] - xbar)
            diag[r, o + i] = q
    return n - na


@wp.func
def normal_loads(par: Rows, r: int, ax: f64, ay: f64, f1: f64, f2: f64, diag: Rows, o: int, ot: int):
    """Normal load of every loaded shoe [N] into diag[r, o:o + n1 + n2] (right track front to
    rear, then left; all >= 0, summing to m g) and the tensions T_11, T_n1, T_12, T_n2 [N] into
    diag[r, ot:ot + 4], at body-frame acceleration (ax, ay) [m/s^2] and tractive forces f1, f2
    [N] (the previous step's, Decision 1). Returns the wheels lifted per track (n_j: track j
    carries nothing)."""
    n1 = int(par[r, P_WHEEL_NUM])
    n2 = int(par[r, P_WHEEL_NUM + 1])
    tp = par[r, P_TP]
    t11, tn1 = track_tensions(tp, f1)
    t12, tn2 = track_tensions(tp, f2)
    diag[r, ot] = t11
    diag[r, ot + 1] = tn1
    diag[r, ot + 2] = t12
    diag[r, ot + 3] = tn2
    v11 = t11 * par[r, P_SIN_APPROACH]
    vn1 = tn1 * par[r, P_SIN_DEPARTURE]
    v12 = t12 * par[r, P_SIN_APPROACH + 1]
    vn2 = tn2 * par[r, P_SIN_DEPARTURE + 1]
    tab = int(par[r, P_LOAD_ADR])
    total1 = f64(0.0)
    total2 = f64(0.0)
    for i in range(n1 + n2):
        q = tab + LOAD_TERMS * i
        p = (par[r, q + LOAD_REST] + par[r, q + LOAD_AX] * ax + par[r, q + LOAD_AY] * ay
             + par[r, q + LOAD_V] * v11 + par[r, q + LOAD_V + 1] * vn1 + par[r, q + LOAD_V + 2] * v12
             + par[r, q + LOAD_V + 3] * vn2)
        diag[r, o + i] = p
        if i < n1:
            total1 = total1 + p
        else:
            total2 = total2 + p
    if not (total1 == total1 and total2 == total2):
        for i in range(n1 + n2):                   # non-finite inputs: no load, no force
            diag[r, o + i] = f64(0.0)
        return n1, n2
    ow = int(par[r, P_WHEEL_ADR])
    if total1 <= f64(0.0):                         # rolling over: track 1 hands its total on
        for i in range(n1):
            diag[r, o + i] = f64(0.0)
        for i in range(n1, n1 + n2):
            diag[r, o + i] = diag[r, o + i] + total1 / f64(n2)
        return n1, lift_off(diag, par, r, o + n1, ow + n1, n2)
    if total2 <= f64(0.0):
        for i in range(n1, n1 + n2):
            diag[r, o + i] = f64(0.0)
        for i in range(n1):
            diag[r, o + i] = diag[r, o + i] + total2 / f64(n1)
        return lift_off(diag, par, r, o, ow, n1), n2
    return lift_off(diag, par, r, o, ow, n1), lift_off(diag, par, r, o + n1, ow + n1, n2)
