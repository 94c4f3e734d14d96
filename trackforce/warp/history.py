"""The track-travel history in Warp: ``physics.history`` (MODEL.md section 5) on a batch's rows.

The same knots, kept by the same rule (a knot per delta_j of travel, or every dt_max), in the
same per-track rings with their monotone deques of suffix minima and maxima, in the same
float64 layout (``physics.layout``: S_*, K_*), so a row of the batch's state equals the numba
kernel's state slot for slot; see ``physics.history`` for what is kept and why. 64 208 bytes
per vehicle at the default 30 s horizon (the engine plugin's 65 040 add its status and row).

What differs is only how an evaluation knows where it is in time: the batch counts the steps
of each world (an integer), and the caller says what the evaluation is (``when``: the same
instant again, one step on, an RK4 stage in between), where the plugin compares MuJoCo's
``d.time`` (float32 in MuJoCo Warp: 1 ms steps are not exact beyond a few hours).
"""

from __future__ import annotations

from ..physics.history import SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT, SYNC_SAME, TIME_TOL
from ..physics.layout import (BODY_3D, DEQUES, K_A, K_B, K_PSI, K_S, K_T, KNOT_SIZE, P_BODY, P_DT, P_KNOT_CAP,
                              P_KNOT_DS, P_KNOT_DT, P_LEAD, P_NH, P_SLIP, P_TRAIL, S_COUNT, S_DEQUE_LO, S_DEQUE_NUM,
                              S_FRESH, S_HEAD, S_HEADCS, S_HEADER, S_HEADF, S_HEADU, S_HEADV, S_HEADW, S_KNOT_LO,
                              S_KNOT_NUM, S_LAST, S_PREVCS, S_PREVF, S_PREVU, S_PREVV, S_PREVW, S_TIME, S_VALID, SIG_A,
                              SIG_B, SIG_PSI, SIG_S1)
from .arrays import Rows, Signals, f64, get_signals, put_signals, wrap
from .device import wp

__all__ = ["SYNC_ADVANCED", "SYNC_INTERMEDIATE", "SYNC_REBUILT", "SYNC_SAME", "sync"]


_NO_CAP = wp.constant(wp.float64(1.0e300))
"""[s] the 3-D hull's window cap: none (``physics.window.horizon``)."""


@wp.func
def horizon(par: Rows, r: int) -> f64:
    """The window's cap in time [s]: T_h = N dt (Decision 4); none for the 3-D hull."""
    if int(par[r, P_BODY]) == BODY_3D:
        return _NO_CAP
    return par[r, P_NH] * par[r, P_DT]


@wp.func
def knots_num(par: Rows, r: int) -> int:
    """Knots per track (the capacity of each ring and each deque)."""
    return int(par[r, P_KNOT_CAP])


@wp.func
def knots_adr(par: Rows, r: int, j: int) -> int:
    """Offset of track j's knot ring in the state."""
    return S_HEADER + j * KNOT_SIZE * int(par[r, P_KNOT_CAP])


@wp.func
def deque_adr(par: Rows, r: int, d: int) -> int:
    """Offset of deque d's ring of knots_num slots."""
    m = int(par[r, P_KNOT_CAP])
    return S_HEADER + 2 * KNOT_SIZE * m + d * m


@wp.func
def _drop_oldest(par: Rows, st: Rows, r: int, j: int):
    """Forget track j's oldest knot (it can only be at the front of a deque)."""
    m = knots_num(par, r)
    lo = int(st[r, S_KNOT_LO + j])
    for d in range(2 * j, 2 * j + 2):
        db = deque_adr(par, r, d)
        dlo = int(st[r, S_DEQUE_LO + d])
        if st[r, S_DEQUE_NUM + d] > f64(0.0):
            if int(st[r, db + dlo]) == lo:
                st[r, S_DEQUE_LO + d] = f64(wrap(dlo + 1, m))
                st[r, S_DEQUE_NUM + d] = st[r, S_DEQUE_NUM + d] - f64(1.0)
    st[r, S_KNOT_LO + j] = f64(wrap(lo + 1, m))
    st[r, S_KNOT_NUM + j] = st[r, S_KNOT_NUM + j] - f64(1.0)


@wp.func
def _add_knot(par: Rows, st: Rows, r: int, j: int, t: f64, sig: Signals):
    """Append a knot at time t [s] with the signals ``sig`` to track j's ring (the oldest goes
    if it is full) and to its two deques (popping what it dominates from their backs)."""
    m = knots_num(par, r)
    if int(st[r, S_KNOT_NUM + j]) == m:
        _drop_oldest(par, st, r, j)
    kb = knots_adr(par, r, j)
    pos = wrap(int(st[r, S_KNOT_LO + j]) + int(st[r, S_KNOT_NUM + j]), m)
    k = kb + KNOT_SIZE * pos
    s = sig[SIG_S1 + j]
    st[r, k + K_T] = t
    st[r, k + K_S] = s
    st[r, k + K_A] = sig[SIG_A]
    st[r, k + K_B] = sig[SIG_B]
    st[r, k + K_PSI] = sig[SIG_PSI]
    st[r, S_KNOT_NUM + j] = st[r, S_KNOT_NUM + j] + f64(1.0)
    for side in range(2):
        d = 2 * j + side
        sign = f64(1.0)                    # min deque: pop back while S >= new; max: while S <= new
        if side == 1:
            sign = f64(-1.0)
        db = deque_adr(par, r, d)
        dlo = int(st[r, S_DEQUE_LO + d])
        dn = int(st[r, S_DEQUE_NUM + d])
        while dn > 0:
            back = int(st[r, db + wrap(dlo + dn - 1, m)])
            if sign * st[r, kb + KNOT_SIZE * back + K_S] >= sign * s:
                dn -= 1
            else:
                break
        st[r, db + wrap(dlo + dn, m)] = f64(pos)
        st[r, S_DEQUE_NUM + d] = f64(dn + 1)


@wp.func
def _trim(par: Rows, st: Rows, r: int, j: int, t: f64, s_now: f64):
    """Drop track j's oldest knot while the one after it is older than t - T_h, or further than
    the span L_j (+ delta_j) from the travel s_now: nothing can start a window there any more."""
    m = knots_num(par, r)
    kb = knots_adr(par, r, j)
    dt = par[r, P_DT]
    t_cut = t - horizon(par, r) + f64(TIME_TOL) * dt
    reach = par[r, P_LEAD + j] - par[r, P_TRAIL + j] + par[r, P_KNOT_DS + j]
    while st[r, S_KNOT_NUM + j] >= f64(2.0):
        k1 = kb + KNOT_SIZE * wrap(int(st[r, S_KNOT_LO + j]) + 1, m)
        if st[r, k1 + K_T] <= t_cut or wp.abs(st[r, k1 + K_S] - s_now) > reach:
            _drop_oldest(par, st, r, j)
        else:
            break


@wp.func
def _knot_due(par: Rows, st: Rows, r: int, j: int, t: f64, s: f64) -> bool:
    """The knot rule: travelled delta_j since the newest knot, or (the planar hull only) dt_max
    has passed since it (``physics.history._knot_due``: the 3-D hull's knots come by travel alone)."""
    m = knots_num(par, r)
    newest = wrap(int(st[r, S_KNOT_LO + j]) + int(st[r, S_KNOT_NUM + j]) - 1, m)
    k = knots_adr(par, r, j) + KNOT_SIZE * newest
    travelled = wp.abs(s - st[r, k + K_S])
    if travelled >= par[r, P_KNOT_DS + j]:
        return True
    late = t - st[r, k + K_T] >= par[r, P_KNOT_DT] - f64(TIME_TOL) * par[r, P_DT]
    return late and int(par[r, P_BODY]) != BODY_3D


@wp.func
def steady_sample(par: Rows, r: int, tau: f64, x: f64, y: f64, psi: f64, vx: f64, vy: f64, om: f64, vt1: f64,
                  vt2: f64) -> Signals:
    """The signals of the steady pre-history (Decision 3) at tau [s] relative to now (tau <= 0)."""
    a = vx * tau
    b = vy * tau
    if int(par[r, P_SLIP]) != 0:
        # The CoG on the circle (a line if om = 0) of constant body-frame velocity and yaw rate.
        h = f64(0.5) * om * tau
        sc = f64(1.0)
        if wp.abs(h) >= f64(1e-8):
            sc = wp.sin(h) / h
        c = wp.cos(psi + h)
        s = wp.sin(psi + h)
        a = x + tau * sc * (c * vx - s * vy)
        b = y + tau * sc * (s * vx + c * vy)
    return Signals(a, b, psi + om * tau, vt1 * tau, vt2 * tau)


@wp.func
def _steady_spacing(par: Rows, r: int, j: int, v: f64) -> int:
    """Steps between two knots of track j at the constant track speed v [m/s] (the knot rule)."""
    dt = par[r, P_DT]
    steps = wp.max(1, int(wp.ceil(par[r, P_KNOT_DT] / dt - f64(TIME_TOL))))
    travel = wp.abs(v) * dt
    if travel * f64(steps) > par[r, P_KNOT_DS + j]:
        steps = wp.max(1, int(wp.ceil(par[r, P_KNOT_DS + j] / travel)))
    return steps


@wp.func
def rebuild(par: Rows, st: Rows, r: int, t: f64, x: f64, y: f64, psi: f64, vx: f64, vy: f64, om: f64, vt1: f64,
            vt2: f64):
    """Start the history at time t from the current state, with the steady pre-history of
    MODEL.md section 5, Decision 3 (``physics.history.rebuild``)."""
    n = int(par[r, P_NH])
    dt = par[r, P_DT]
    m = knots_num(par, r)
    put_signals(st, r, S_HEAD, steady_sample(par, r, f64(0.0), x, y, psi, vx, vy, om, vt1, vt2))
    put_signals(st, r, S_LAST, steady_sample(par, r, -dt, x, y, psi, vx, vy, om, vt1, vt2))
    for d in range(DEQUES):
        st[r, S_DEQUE_LO + d] = f64(0.0)
        st[r, S_DEQUE_NUM + d] = f64(0.0)
    for j in range(2):
        v = vt1
        if j == 1:
            v = vt2
        steps = _steady_spacing(par, r, j, v)
        reach = par[r, P_LEAD + j] - par[r, P_TRAIL + j] + par[r, P_KNOT_DS + j]
        count = int(1)                     # knots at ages steps, 2 steps, ... (the last at most n)
        while count < m and count * steps < n and wp.abs(v) * f64(count * steps) * dt <= reach:
            count += 1
        st[r, S_KNOT_LO + j] = f64(0.0)
        st[r, S_KNOT_NUM + j] = f64(0.0)
        for q in range(count):             # oldest first
            age = wp.min((count - q) * steps, n)
            tau = -f64(age) * dt
            _add_knot(par, st, r, j, t + tau, steady_sample(par, r, tau, x, y, psi, vx, vy, om, vt1, vt2))
    st[r, S_HEADV] = vx
    st[r, S_HEADV + 1] = vy
    st[r, S_HEADV + 2] = vt1
    st[r, S_HEADV + 3] = vt2
    for k in range(4):
        st[r, S_PREVV + k] = st[r, S_HEADV + k]
    st[r, S_HEADF] = f64(0.0)
    st[r, S_HEADF + 1] = f64(0.0)
    st[r, S_PREVF] = f64(0.0)
    st[r, S_PREVF + 1] = f64(0.0)
    st[r, S_HEADU] = f64(0.0)
    st[r, S_PREVU] = f64(0.0)
    st[r, S_HEADW] = om
    st[r, S_PREVW] = om
    st[r, S_HEADCS] = wp.cos(psi)
    st[r, S_HEADCS + 1] = wp.sin(psi)
    st[r, S_PREVCS] = wp.cos(psi - om * dt)
    st[r, S_PREVCS + 1] = wp.sin(psi - om * dt)
    st[r, S_VALID] = f64(1.0)
    st[r, S_COUNT] = f64(0.0)
    st[r, S_TIME] = t
    st[r, S_FRESH] = f64(1.0)


@wp.func
def head_sample(par: Rows, st: Rows, r: int, x: f64, y: f64, psi: f64, vx: f64, vy: f64, om: f64, vt1: f64,
                vt2: f64) -> Signals:
    """Signals at the current instant, one step after the last committed one (trapezoid rule).
    The planar hull's yaw and (material model) ground position are its pose (x, y, psi); the 3-D
    hull's are integrated in its own plane (``physics.history.head_sample``)."""
    h = f64(0.5) * par[r, P_DT]
    pv = S_PREVV
    if int(par[r, P_BODY]) == BODY_3D:
        psi = st[r, S_LAST + SIG_PSI] + h * (st[r, S_PREVW] + om)
        if int(par[r, P_SLIP]) != 0:
            c0 = st[r, S_PREVCS]
            s0 = st[r, S_PREVCS + 1]
            c1 = wp.cos(psi)
            s1 = wp.sin(psi)
            x = st[r, S_LAST + SIG_A] + h * ((c0 * st[r, pv] - s0 * st[r, pv + 1]) + (c1 * vx - s1 * vy))
            y = st[r, S_LAST + SIG_B] + h * ((s0 * st[r, pv] + c0 * st[r, pv + 1]) + (s1 * vx + c1 * vy))
    a = st[r, S_LAST + SIG_A] + h * (st[r, pv] + vx)
    b = st[r, S_LAST + SIG_B] + h * (st[r, pv + 1] + vy)
    if int(par[r, P_SLIP]) != 0:
        a = x
        b = y
    return Signals(a, b, psi, st[r, S_LAST + SIG_S1] + h * (st[r, pv + 2] + vt1),
                   st[r, S_LAST + SIG_S1 + 1] + h * (st[r, pv + 3] + vt2))


@wp.func
def commit_head(par: Rows, st: Rows, r: int, t: f64):
    """Commit the head (its step is over; t [s] is the new head's time): it becomes the last
    committed step, and a knot of each track whose knot rule it meets; then the rings are trimmed."""
    th = st[r, S_TIME]
    head = get_signals(st, r, S_HEAD)
    for j in range(2):
        if _knot_due(par, st, r, j, th, head[SIG_S1 + j]):
            _add_knot(par, st, r, j, th, head)
        _trim(par, st, r, j, t, head[SIG_S1 + j])
    put_signals(st, r, S_LAST, head)
    for k in range(4):
        st[r, S_PREVV + k] = st[r, S_HEADV + k]
    st[r, S_PREVF] = st[r, S_HEADF]
    st[r, S_PREVF + 1] = st[r, S_HEADF + 1]
    st[r, S_PREVCS] = st[r, S_HEADCS]
    st[r, S_PREVCS + 1] = st[r, S_HEADCS + 1]
    st[r, S_PREVU] = st[r, S_HEADU]
    st[r, S_PREVW] = st[r, S_HEADW]
    st[r, S_COUNT] = st[r, S_COUNT] + f64(1.0)
    st[r, S_FRESH] = f64(0.0)


@wp.func
def sync(par: Rows, st: Rows, r: int, when: int, t: f64, x: f64, y: f64, psi: f64, vx: f64, vy: f64, om: f64,
         vt1: f64, vt2: f64) -> int:
    """Bring the history to time t [s] and make its head the signals to use (``physics.history.sync``).

    ``when``, from the batch's step counter: SYNC_SAME (the head's instant again: the head is
    recomputed), SYNC_ADVANCED (one step on: the head is committed and a new one computed),
    SYNC_INTERMEDIATE (an RK4 stage within the step: the head as it is, nothing stored) or
    SYNC_REBUILT (a reset or a jump: the history is rebuilt at t, as it is for an invalid
    state whatever ``when`` says). Returns what was done (SYNC_*); the head is at S_HEAD."""
    code = when
    if st[r, S_VALID] != f64(1.0) or when == SYNC_REBUILT:
        rebuild(par, st, r, t, x, y, psi, vx, vy, om, vt1, vt2)
        code = SYNC_REBUILT
    elif when == SYNC_ADVANCED:
        commit_head(par, st, r, t)
        st[r, S_TIME] = t
    if code == SYNC_SAME or code == SYNC_ADVANCED:
        put_signals(st, r, S_HEAD, head_sample(par, st, r, x, y, psi, vx, vy, om, vt1, vt2))
        st[r, S_HEADW] = om
        st[r, S_HEADV] = vx
        st[r, S_HEADV + 1] = vy
        st[r, S_HEADV + 2] = vt1
        st[r, S_HEADV + 3] = vt2
    return code
