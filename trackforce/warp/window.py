"""The contact window in Warp: ``physics.window`` (MODEL.md section 5, Eqs. 15-17) on a batch's rows.

``contact_window`` finds tau0 of one cell column exactly as the numba kernel does: the latest
knot of its track beyond either threshold S_j(t) - a or S_j(t) + b, found in the monotone deque
of suffix minima (maxima) by a gallop from the column's hint (the age of last step's answer) and
bisection, then the crossing of the threshold between that knot and the next, every signal
interpolated there; without a crossing after t - T_h, the horizon (Decision 4). The numba
kernel's one fast path (reading the answer off the knot ring) is left out: it only saves the
search's few loads, and the gallop from a good hint is as short.
"""

from __future__ import annotations

from ..physics.layout import (COL_A, COL_B, COL_SIZE, COL_TRACK, K_A, K_B, K_PSI, K_S, K_T, KNOT_SIZE, P_COL_ADR,
                              P_COL_NUM, P_SLIP, S_DEQUE_LO, S_DEQUE_NUM, S_KNOT_LO, S_KNOT_NUM, S_TIME, SIG_A, SIG_B,
                              SIG_PSI, SIG_S1)
from ..physics.window import HINTS
from .arrays import Hints, Rows, Signals, f64, put_signals, window_adr, wrap
from .device import wp
from .history import deque_adr, horizon, knots_adr, knots_num

__all__ = ["contact_window", "window_start"]


@wp.func
def _key(st: Rows, r: int, kb: int, db: int, dlo: int, i: int, m: int, sign: f64) -> f64:
    """sign * S_j of the knot in slot dlo + i of a deque (keys increase along a deque)."""
    return sign * st[r, kb + KNOT_SIZE * int(st[r, db + wrap(dlo + i, m)]) + K_S]


@wp.func
def _last_below(st: Rows, r: int, kb: int, db: int, dlo: int, size: int, m: int, sign: f64, kt: f64,
                hint: int) -> int:
    """The last logical index i of a deque whose key is < kt, given that the front's is: a gallop
    from ``hint`` (any value is correct, a good one is fast), then bisection."""
    i = hint
    if i < 0 or i >= size:
        i = size - 1
    step = int(1)
    lo_i = int(0)
    hi = int(0)
    if _key(st, r, kb, db, dlo, i, m, sign) < kt:
        while i + step < size:                       # towards the newest
            if _key(st, r, kb, db, dlo, i + step, m, sign) < kt:
                i += step
                step *= 2
            else:
                break
        lo_i = i
        hi = wp.min(i + step, size)
    else:
        hi = i                                       # towards the oldest
        while hi - step > 0:
            if _key(st, r, kb, db, dlo, hi - step, m, sign) >= kt:
                hi -= step
                step *= 2
            else:
                break
        lo_i = wp.max(hi - step, 0)
    while hi - lo_i > 1:
        mid = (lo_i + hi) // 2
        if _key(st, r, kb, db, dlo, mid, m, sign) < kt:
            lo_i = mid
        else:
            hi = mid
    return lo_i


@wp.func
def _side(st: Rows, dq: Hints, r: int, hslot: int, kb: int, db: int, dlo: int, size: int, m: int, newest: int,
          sign: f64, thr: f64, front: f64):
    """(age, ring position) of the latest knot beyond ``thr`` on one side (sign 1: S_j < thr, the
    minima's deque; -1: S_j > thr, the maxima's), or (m, 0) if there is none; the hint
    dq[r, hslot] is the answer's age (updated)."""
    if sign * front >= sign * thr:
        return m, 0
    kt = sign * thr
    age = int(dq[r, hslot])
    i = _last_below(st, r, kb, db, dlo, size, m, sign, kt, size - 1 - age)
    pos = int(st[r, db + wrap(dlo + i, m)])
    age = newest - pos
    if age < 0:
        age += m
    dq[r, hslot] = wp.int32(age)
    return age, pos


@wp.func
def _interpolate(st: Rows, r: int, head: Signals, kb: int, pos: int, newest: int, j: int, f: f64, m: int,
                 t_now: f64, ground: bool):
    """(time [s], signals) the fraction f (clamped to [0, 1]) of the way from track j's knot at
    ring position ``pos`` to the next knot (the head, at t_now, after the newest): linear, except
    a ground position (``ground``: the material model's X, Y), which follows the arc of a hull at
    constant body-frame velocity (``physics.window._interpolate``). Of the two travels only S_j is
    set (the other is 0)."""
    f = wp.min(wp.max(f, f64(0.0)), f64(1.0))
    k0 = kb + KNOT_SIZE * pos
    t0 = st[r, k0 + K_T]
    s0 = st[r, k0 + K_S]
    a0 = st[r, k0 + K_A]
    b0 = st[r, k0 + K_B]
    p0 = st[r, k0 + K_PSI]
    t1 = t_now
    s1 = head[SIG_S1 + j]
    a1 = head[SIG_A]
    b1 = head[SIG_B]
    p1 = head[SIG_PSI]
    if pos != newest:
        k1 = kb + KNOT_SIZE * wrap(pos + 1, m)
        t1 = st[r, k1 + K_T]
        s1 = st[r, k1 + K_S]
        a1 = st[r, k1 + K_A]
        b1 = st[r, k1 + K_B]
        p1 = st[r, k1 + K_PSI]
    da = a1 - a0
    db = b1 - b0
    dp = p1 - p0
    c = f64(0.0)
    if ground:
        c = f64(-0.5) * f * (f64(1.0) - f) * dp
    out = Signals(a0 + f * da - c * db, b0 + f * db + c * da, p0 + f * dp, f64(0.0), f64(0.0))
    out[SIG_S1 + j] = s0 + f * (s1 - s0)
    return t0 + f * (t1 - t0), out


@wp.func
def window_start(par: Rows, st: Rows, dq: Hints, r: int, col: int, head: Signals):
    """(tau0 [s], the signals at tau0) of cell column ``col`` (``physics.window.window_start``):
    the start of the contact window of the material now under its cells (section 5), from the
    history ``st`` with the signals now ``head``; the column's search hints in ``dq`` are updated."""
    off = int(par[r, P_COL_ADR]) + COL_SIZE * col
    j = int(par[r, off + COL_TRACK])
    a = par[r, off + COL_A]
    b = par[r, off + COL_B]
    t = st[r, S_TIME]
    cap = horizon(par, r)
    ground = int(par[r, P_SLIP]) != 0
    m = knots_num(par, r)
    lo = int(st[r, S_KNOT_LO + j])
    newest = wrap(lo + int(st[r, S_KNOT_NUM + j]) - 1, m)
    kb = knots_adr(par, r, j)
    db0 = deque_adr(par, r, 2 * j)
    db1 = deque_adr(par, r, 2 * j + 1)
    lo0 = int(st[r, S_DEQUE_LO + 2 * j])
    lo1 = int(st[r, S_DEQUE_LO + 2 * j + 1])
    n0 = int(st[r, S_DEQUE_NUM + 2 * j])
    n1 = int(st[r, S_DEQUE_NUM + 2 * j + 1])
    s_min = st[r, kb + KNOT_SIZE * int(st[r, db0 + lo0]) + K_S]
    s_max = st[r, kb + KNOT_SIZE * int(st[r, db1 + lo1]) + K_S]
    s_now = head[SIG_S1 + j]
    thr_lo = s_now - a
    thr_hi = s_now + b
    age0, pos0 = _side(st, dq, r, HINTS * col, kb, db0, lo0, n0, m, newest, f64(1.0), thr_lo, s_min)
    age1, pos1 = _side(st, dq, r, HINTS * col + 1, kb, db1, lo1, n1, m, newest, f64(-1.0), thr_hi, s_max)
    if age0 < m or age1 < m:
        pos = pos1
        thr = thr_hi
        if age0 < age1:
            pos = pos0
            thr = thr_lo
        s0 = st[r, kb + KNOT_SIZE * pos + K_S]
        s1 = s_now
        if pos != newest:
            s1 = st[r, kb + KNOT_SIZE * wrap(pos + 1, m) + K_S]
        tau0, start = _interpolate(st, r, head, kb, pos, newest, j, (thr - s0) / (s1 - s0), m, t, ground)
        if tau0 >= t - cap:
            return tau0, start
    # No exit after t - T_h: the window is the horizon (Decision 4), or reaches the oldest knot.
    t0 = st[r, kb + KNOT_SIZE * lo + K_T]
    f = f64(0.0)
    if t0 < t - cap:
        t1 = t
        if lo != newest:
            t1 = st[r, kb + KNOT_SIZE * wrap(lo + 1, m) + K_T]
        f = (t - cap - t0) / (t1 - t0)
    return _interpolate(st, r, head, kb, lo, newest, j, f, m, t, ground)


@wp.func
def contact_window(par: Rows, st: Rows, dq: Hints, r: int, head: Signals, diag: Rows):
    """Section 5, the contact window of every cell column (``physics.window.contact_window``): the
    signals at its window start (``window_start``), column ``col``'s into diag at ``window_adr``."""
    for col in range(int(par[r, P_COL_NUM])):
        tau0, start = window_start(par, st, dq, r, col, head)
        put_signals(diag, r, window_adr(par, r, col), start)
