"""Track-travel history: MODEL.md section 5 (Eqs. 13-17), what the contact windows are found in.

The slip displacement of a cell integrates over the time its piece of track has been on the
ground. Everything it needs reduces to a few running signals (``layout.SIG_*``),

    A, B   paper model: running integrals of body-frame Vx, Vy [m]
           material model: CoG ground position X, Y [m]
    psi    yaw [rad] (continuous)
    S1, S2 track travel S_j = integral of Vt_j [m] (trapezoid rule over the steps)

at the window start tau0 and now. They are computed every step, but kept only at *knots*,
per increment of track travel (Decision 5): track j stores the step just committed as a knot,
(t, S_j, A, B, psi), when it has travelled delta_j since its last knot (|S_j - S_j,last| >=
delta_j, delta_j = span/HISTORY_SPAN_KNOTS) or when dt_max has passed since it (sparse knots in
time, for the horizon cap at standstill and in slow creep). Besides the knots the state keeps
the *head*, the signals at the current time, which is rebuilt (not committed) when MuJoCo
evaluates the same instant again (``mj_forward``, RK4's last stage) and committed when time has
moved on by exactly one step, and the last committed step (the trapezoid's previous sample).

The contact windows over these knots are found in ``window``.

What is kept. A knot can start a window only while it is within one contact span of travel
(L_j = x_lead - x_trail) of the present: once a later knot has been more than L_j (+ delta_j)
from the then current S_j, no earlier knot can ever be a window's start, its successor or the
cap's (the material there has left the span since, one way or the other), so the oldest knot is
dropped then, and when the knot after it is older than t - T_h. A track running one way keeps
about L_j/delta_j knots plus the sparse ones in time; ``params.history_knots`` adds room for
back-and-forth travel. A ring that is full all the same (travel back and forth of more than
1.48 spans within T_h) drops its oldest knot: the window is then capped at the oldest knot kept
rather than at t - T_h. The steady pre-history of Decision 3 fills the rings at a rebuild.

Everything the next step depends on is the float64 state ``st`` (layout: ``layout``; it can
live in MjData.userdata or a plugin's state, and a copy continues bit-identically). The int32
array ``dq`` holds per-column search hints only: any contents give the same results (a hint
only makes the search faster), so it needs no validation when a state is copied or restored.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .layout import (BODY_3D, DEQUES, K_A, K_B, K_PSI, K_S, K_T, KNOT_SIZE, NSIG, P_BODY, P_DT, P_KNOT_CAP,
                     P_KNOT_DS, P_KNOT_DT, P_LEAD, P_NH, P_SLIP, P_TRAIL, S_COUNT, S_DEQUE_LO, S_DEQUE_NUM, S_FRESH, S_HEAD, S_HEADCS,
                     S_HEADF, S_HEADU, S_HEADV, S_HEADW, S_KNOT_LO, S_KNOT_NUM, S_LAST, S_PREVCS, S_PREVF, S_PREVU, S_PREVV, S_PREVW,
                     S_TIME, S_VALID, SIG_A, SIG_B, SIG_PSI, SIG_S1, deque_adr, knots_adr, knots_num,
                     state_doubles, wrap)
from .window import cache_size, horizon

TIME_TOL = 1e-6
"""Times within TIME_TOL dt count as equal (the time MuJoCo accumulates is a sum of steps)."""


def state_size(par) -> int:
    """Length of the float64 state array for parameters ``par``."""
    return state_doubles(int(par[P_KNOT_CAP]))


def new_state(par):
    """Fresh (invalid, to be rebuilt) state and hint arrays for ``par``."""
    return np.zeros(state_size(par)), np.zeros(cache_size(par), np.int32)


@njit(cache=True, error_model="numpy", inline="always")
def _span(par, j):
    """L_j = x_lead - x_trail of track j [m]."""
    return par[P_LEAD + j] - par[P_TRAIL + j]


# ------------------------------------------------------------------------------------------
# The knot rings and their deques
# ------------------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy", inline="always")
def _newest(st, j, m):
    """Ring position of track j's newest knot."""
    return wrap(int(st[S_KNOT_LO + j]) + int(st[S_KNOT_NUM + j]) - 1, m)


@njit(cache=True, error_model="numpy")
def _drop_oldest(par, st, j):
    """Forget track j's oldest knot (it can only be at the front of a deque)."""
    m = knots_num(par)
    lo = int(st[S_KNOT_LO + j])
    for d in range(2 * j, 2 * j + 2):
        db = deque_adr(par, d)
        dlo = int(st[S_DEQUE_LO + d])
        if st[S_DEQUE_NUM + d] > 0.0 and int(st[db + dlo]) == lo:
            st[S_DEQUE_LO + d] = wrap(dlo + 1, m)
            st[S_DEQUE_NUM + d] -= 1.0
    st[S_KNOT_LO + j] = wrap(lo + 1, m)
    st[S_KNOT_NUM + j] -= 1.0


@njit(cache=True, error_model="numpy")
def _add_knot(par, st, j, t, sig, o):
    """Append a knot at time t [s] with the signals sig[o:o + NSIG] to track j's ring (the oldest
    goes if it is full) and to its two deques (popping what it dominates from their backs)."""
    m = knots_num(par)
    if int(st[S_KNOT_NUM + j]) == m:
        _drop_oldest(par, st, j)
    kb = knots_adr(par, j)
    pos = wrap(int(st[S_KNOT_LO + j]) + int(st[S_KNOT_NUM + j]), m)
    k = kb + KNOT_SIZE * pos
    s = sig[o + SIG_S1 + j]
    st[k + K_T] = t
    st[k + K_S] = s
    st[k + K_A] = sig[o + SIG_A]
    st[k + K_B] = sig[o + SIG_B]
    st[k + K_PSI] = sig[o + SIG_PSI]
    st[S_KNOT_NUM + j] += 1.0
    for side in range(2):
        d = 2 * j + side
        sign = 1.0 if side == 0 else -1.0   # min deque: pop back while S >= new; max: while S <= new
        db = deque_adr(par, d)
        dlo = int(st[S_DEQUE_LO + d])
        dn = int(st[S_DEQUE_NUM + d])
        while dn > 0 and sign * st[kb + KNOT_SIZE * int(st[db + wrap(dlo + dn - 1, m)]) + K_S] >= sign * s:
            dn -= 1
        st[db + wrap(dlo + dn, m)] = pos
        st[S_DEQUE_NUM + d] = dn + 1


@njit(cache=True, error_model="numpy")
def _trim(par, st, j, t, s_now):
    """Drop track j's oldest knot while the one after it is older than t - T_h, or further than
    the span L_j (+ delta_j) from the travel s_now: nothing can start a window there any more."""
    m = knots_num(par)
    kb = knots_adr(par, j)
    t_cut = t - horizon(par) + TIME_TOL * par[P_DT]
    reach = _span(par, j) + par[P_KNOT_DS + j]
    while st[S_KNOT_NUM + j] >= 2.0:
        k1 = kb + KNOT_SIZE * wrap(int(st[S_KNOT_LO + j]) + 1, m)
        if st[k1 + K_T] <= t_cut or abs(st[k1 + K_S] - s_now) > reach:
            _drop_oldest(par, st, j)
        else:
            break


@njit(cache=True, error_model="numpy")
def _knot_due(par, st, j, t, s):
    """The knot rule: the step at time t with travel s [m] is a knot of track j if the track has
    travelled delta_j since its newest knot, or (the planar hull only) dt_max has passed since it.
    The 3-D hull has no horizon (section 13), which is what the knots in time are for: its knots
    come by travel alone, so a parked or creeping track keeps the knots its material touched down
    at (with knots in time a track creeping at 1e-6 m/s filled its ring in 142 s, and its rear
    cells' slip displacement stopped growing)."""
    k = knots_adr(par, j) + KNOT_SIZE * _newest(st, j, knots_num(par))
    if abs(s - st[k + K_S]) >= par[P_KNOT_DS + j]:
        return True
    return int(par[P_BODY]) != BODY_3D and t - st[k + K_T] >= par[P_KNOT_DT] - TIME_TOL * par[P_DT]


# ------------------------------------------------------------------------------------------
# Rebuild, head and commit
# ------------------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy")
def _steady_sample(par, out, o, tau, x, y, psi, vx, vy, om, vt1, vt2):
    """Signals of the steady pre-history (Decision 3) at tau [s] relative to the head (tau <= 0),
    into out[o:o + NSIG]."""
    if int(par[P_SLIP]) == 0:
        out[o + SIG_A] = vx * tau
        out[o + SIG_B] = vy * tau
    else:
        # Body-frame velocity constant, yaw rate constant: the CoG runs on a circle (a line if
        # om = 0). integral_0^tau e(psi + om s) ds = tau * sinc(om tau / 2) * e(psi + om tau / 2).
        h = 0.5 * om * tau
        sc = 1.0 if abs(h) < 1e-8 else math.sin(h) / h
        c, s = math.cos(psi + h), math.sin(psi + h)
        out[o + SIG_A] = x + tau * sc * (c * vx - s * vy)
        out[o + SIG_B] = y + tau * sc * (s * vx + c * vy)
    out[o + SIG_PSI] = psi + om * tau
    out[o + SIG_S1] = vt1 * tau
    out[o + SIG_S1 + 1] = vt2 * tau


@njit(cache=True, error_model="numpy")
def _steady_spacing(par, j, v):
    """Steps between two knots of track j at the constant track speed v [m/s] (the knot rule)."""
    dt = par[P_DT]
    steps = max(1, int(math.ceil(par[P_KNOT_DT] / dt - TIME_TOL)))
    travel = abs(v) * dt
    if travel * steps > par[P_KNOT_DS + j]:          # (so the quotient below fits an integer)
        steps = max(1, int(math.ceil(par[P_KNOT_DS + j] / travel)))
    return steps


@njit(cache=True, error_model="numpy")
def rebuild(par, st, t, x, y, psi, vx, vy, om, vt1, vt2):
    """Start the history at time t from the current state, with the steady pre-history of
    MODEL.md section 5, Decision 3 (body-frame Vx, Vy, om and the track speeds held for ever),
    its knots placed as the knot rule places them, back to t - T_h or one span of travel."""
    n = int(par[P_NH])
    dt = par[P_DT]
    m = knots_num(par)
    tmp = np.empty(NSIG)
    _steady_sample(par, st, S_HEAD, 0.0, x, y, psi, vx, vy, om, vt1, vt2)
    _steady_sample(par, st, S_LAST, -dt, x, y, psi, vx, vy, om, vt1, vt2)
    for d in range(DEQUES):
        st[S_DEQUE_LO + d] = 0.0
        st[S_DEQUE_NUM + d] = 0.0
    for j in range(2):
        v = vt1 if j == 0 else vt2
        steps = _steady_spacing(par, j, v)
        reach = _span(par, j) + par[P_KNOT_DS + j]
        count = 1                          # knots at ages steps, 2 steps, ... (the last at most n)
        while count < m and count * steps < n and abs(v) * count * steps * dt <= reach:
            count += 1
        st[S_KNOT_LO + j] = 0.0
        st[S_KNOT_NUM + j] = 0.0
        for k in range(count, 0, -1):       # oldest first
            age = min(k * steps, n)
            _steady_sample(par, tmp, 0, -age * dt, x, y, psi, vx, vy, om, vt1, vt2)
            _add_knot(par, st, j, t - age * dt, tmp, 0)
    st[S_HEADV], st[S_HEADV + 1], st[S_HEADV + 2], st[S_HEADV + 3] = vx, vy, vt1, vt2
    st[S_PREVV], st[S_PREVV + 1], st[S_PREVV + 2], st[S_PREVV + 3] = vx, vy, vt1, vt2
    st[S_HEADF] = st[S_HEADF + 1] = st[S_PREVF] = st[S_PREVF + 1] = 0.0
    st[S_HEADU] = st[S_PREVU] = 0.0
    st[S_HEADW] = st[S_PREVW] = om
    st[S_HEADCS], st[S_HEADCS + 1] = math.cos(psi), math.sin(psi)
    st[S_PREVCS], st[S_PREVCS + 1] = math.cos(psi - om * dt), math.sin(psi - om * dt)
    st[S_VALID] = 1.0
    st[S_COUNT] = 0.0
    st[S_TIME] = t
    st[S_FRESH] = 1.0


@njit(cache=True, error_model="numpy")
def head_sample(par, st, head, x, y, psi, vx, vy, om, vt1, vt2):
    """Signals at the current instant, one step after the last committed one, into ``head``.

    The planar hull's yaw and (material model) ground position are its pose (x, y, psi). The 3-D
    hull's are integrated in its own plane by the trapezoid rule (MODEL.md section 13):
    psi~ = integral of omega, (X~, Y~) = integral of R(psi~) (vx, vy), so that both slip models
    carry over and, on flat level ground, equal the planar model's; (x, y, psi) are unused then."""
    dt = par[P_DT]
    pv = S_PREVV
    if int(par[P_BODY]) == BODY_3D:
        psi = st[S_LAST + SIG_PSI] + 0.5 * dt * (st[S_PREVW] + om)
        if int(par[P_SLIP]) != 0:
            c0, s0 = st[S_PREVCS], st[S_PREVCS + 1]
            c1, s1 = math.cos(psi), math.sin(psi)
            x = st[S_LAST + SIG_A] + 0.5 * dt * ((c0 * st[pv] - s0 * st[pv + 1]) + (c1 * vx - s1 * vy))
            y = st[S_LAST + SIG_B] + 0.5 * dt * ((s0 * st[pv] + c0 * st[pv + 1]) + (s1 * vx + c1 * vy))
    if int(par[P_SLIP]) == 0:
        head[SIG_A] = st[S_LAST + SIG_A] + 0.5 * dt * (st[pv] + vx)
        head[SIG_B] = st[S_LAST + SIG_B] + 0.5 * dt * (st[pv + 1] + vy)
    else:
        head[SIG_A] = x
        head[SIG_B] = y
    head[SIG_PSI] = psi
    head[SIG_S1] = st[S_LAST + SIG_S1] + 0.5 * dt * (st[pv + 2] + vt1)
    head[SIG_S1 + 1] = st[S_LAST + SIG_S1 + 1] + 0.5 * dt * (st[pv + 3] + vt2)


@njit(cache=True, error_model="numpy")
def commit_head(par, st, t):
    """Commit the head (its step is over; t [s] is the new head's time): it becomes the last
    committed step, and a knot of each track whose knot rule it meets; then the rings are trimmed."""
    th = st[S_TIME]
    for j in range(2):
        if _knot_due(par, st, j, th, st[S_HEAD + SIG_S1 + j]):
            _add_knot(par, st, j, th, st, S_HEAD)
        _trim(par, st, j, t, st[S_HEAD + SIG_S1 + j])
    for k in range(NSIG):
        st[S_LAST + k] = st[S_HEAD + k]
    for k in range(4):
        st[S_PREVV + k] = st[S_HEADV + k]
    st[S_PREVF] = st[S_HEADF]
    st[S_PREVF + 1] = st[S_HEADF + 1]
    st[S_PREVCS] = st[S_HEADCS]
    st[S_PREVCS + 1] = st[S_HEADCS + 1]
    st[S_PREVU] = st[S_HEADU]
    st[S_PREVW] = st[S_HEADW]
    st[S_COUNT] += 1.0
    st[S_FRESH] = 0.0


SYNC_SAME, SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT = 0, 1, 2, 3


@njit(cache=True, error_model="numpy")
def sync(par, st, head, t, x, y, psi, vx, vy, om, vt1, vt2):
    """Bring the history to time t and write the head sample to use into ``head``.

    * t equal to the head's time: the same instant evaluated again; the head is recomputed.
    * t one step later: the head is committed and a new head computed (the only advance).
    * t strictly between (an RK4 intermediate stage): a temporary head; nothing is stored.
    * anything else (a reset, a jump, a first call): the history is rebuilt at t.
    Returns one of SYNC_SAME, SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT.
    """
    dt = par[P_DT]
    tol = TIME_TOL * dt
    if st[S_VALID] != 1.0:
        rebuild(par, st, t, x, y, psi, vx, vy, om, vt1, vt2)
        code = SYNC_REBUILT
    else:
        th = st[S_TIME]
        if abs(t - th) <= tol:
            code = SYNC_SAME
        elif abs(t - (th + dt)) <= tol:
            commit_head(par, st, t)
            st[S_TIME] = t
            code = SYNC_ADVANCED
        elif th < t < th + dt:
            code = SYNC_INTERMEDIATE
        else:
            rebuild(par, st, t, x, y, psi, vx, vy, om, vt1, vt2)
            code = SYNC_REBUILT
    if code == SYNC_REBUILT or code == SYNC_INTERMEDIATE:
        # A rebuilt head is the steady sample at t. An RK4 stage between two steps reuses the
        # slip displacements (and the loads' inputs) of the step's start; only the slip
        # velocities follow the stage's state.
        for k in range(NSIG):
            head[k] = st[S_HEAD + k]
        return code
    head_sample(par, st, head, x, y, psi, vx, vy, om, vt1, vt2)
    for k in range(NSIG):
        st[S_HEAD + k] = head[k]
    st[S_HEADV], st[S_HEADV + 1], st[S_HEADV + 2], st[S_HEADV + 3] = vx, vy, vt1, vt2
    st[S_HEADW] = om
    return code
