"""Contact windows over the track history's knots: MODEL.md section 5 (Eqs. 13-17).

Contact window (section 5): the material now at xc entered the contact span [x_trail, x_lead]
at tau0, the latest time at which S_j(t) - S_j(tau) > a = x_lead - xc or < -b, b = xc - x_trail,
never earlier than t - T_h (Decision 4; T_h = N dt). It is found exactly among what is stored:
the latest knot with S_j below S_j(t) - a or above S_j(t) + b, then tau0 where S_j, linear
between that knot and the next one (or the head), crosses the threshold, every signal
interpolated there with the same fraction. The latest knot below a threshold is always a
*suffix minimum* of S_j (every later knot is larger), so a monotone deque of suffix minima
and one of suffix maxima per track answer it by a search (a gallop from a hint, then bisection),
O(1) amortised to maintain per knot. One fast path answers the usual case from the knot ring
without the search: a knot of about the age of last step's answer, when every knot since is in
the deque (``_run_knot``; tests check it against a plain scan on every step).
Without a crossing after t - T_h the window starts at t - T_h, the signals interpolated in time
between the knots around it (Decision 4).

The int32 array ``dq`` holds per-column search hints only (``HINTS`` each): any contents give
the same results (a hint only makes the search faster), so it needs no validation when a state
is copied or restored.
"""

from __future__ import annotations

from collections import namedtuple

import math

from numba import njit

from .layout import (BODY_3D, COL_A, COL_B, COL_SIZE, COL_TRACK, K_A, K_B, K_PSI, K_S, K_T, KNOT_SIZE, NSIG, P_BODY, P_COL_ADR,
                     P_DT, P_NH, P_SLIP, S_DEQUE_LO, S_DEQUE_NUM, S_KNOT_LO, S_KNOT_NUM, S_TIME, SIG_A, SIG_B, SIG_PSI,
                     SIG_S1, columns_num, deque_adr, knots_adr, knots_num, window_adr, wrap)

HINTS = 2
"""Search hints per column in ``dq``: the age (knots before the newest) of the knot found last
step, on the near (min) and far side."""


@njit(cache=True, error_model="numpy", inline="always")
def horizon(par):
    """The window's cap in time [s]: T_h (Decision 4); none for the 3-D hull, whose windows are
    found in track travel only (MODEL.md section 13, holding on a slope: the window of a stopped
    track reaches back to when its material touched down, however long ago)."""
    return math.inf if int(par[P_BODY]) == BODY_3D else par[P_NH] * par[P_DT]


def cache_size(par) -> int:
    """Length of the int32 hint array for parameters ``par``."""
    return HINTS * columns_num(par)


# ------------------------------------------------------------------------------------------
# The contact-window search
# ------------------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy", inline="always")
def _key(st, kb, db, dlo, i, m, sign):
    """sign * S_j of the knot in slot dlo + i of a deque (keys increase along a deque)."""
    return sign * st[kb + KNOT_SIZE * int(st[db + wrap(dlo + i, m)]) + K_S]


@njit(cache=True, error_model="numpy", inline="always")
def _last_below(st, kb, db, dlo, size, m, sign, kt, hint):
    """The search: the last logical index i of a deque whose key sign*S_j is < kt (keys increase
    with i), given that the front's is (``_side`` checks that against the ``track_view``).

    Gallops from ``hint`` (a logical index; any value is correct, a good one is fast), then
    bisects."""
    i = hint
    if i < 0 or i >= size:
        i = size - 1
    step = 1
    if _key(st, kb, db, dlo, i, m, sign) < kt:
        while i + step < size and _key(st, kb, db, dlo, i + step, m, sign) < kt:   # towards the newest
            i += step
            step *= 2
        lo_i, hi = i, min(i + step, size)   # key at lo_i is < kt; at hi >= kt (or hi == size)
    else:
        hi = i                              # key at hi is >= kt: gallop towards the oldest
        while hi - step > 0 and _key(st, kb, db, dlo, hi - step, m, sign) >= kt:
            hi -= step
            step *= 2
        lo_i = max(hi - step, 0)            # key at lo_i is < kt (the front's is)
    while hi - lo_i > 1:
        mid = (lo_i + hi) // 2
        if _key(st, kb, db, dlo, mid, m, sign) < kt:
            lo_i = mid
        else:
            hi = mid
    return lo_i


@njit(cache=True, error_model="numpy", inline="always")
def _run_knot(st, kb, db, dlo, size, m, newest, sign, kt, age):
    """The fast path: the search's answer read off the knot ring, or -1 (ask the search).

    ``age``: the answer's age (in knots before the newest) last step. In steady travel the
    answer and the newest knot move on together, so the age changes by at most one: the
    candidates are the knots of ages age + 1, age, age - 1 (those in the deque). If the deque's
    last top + 1 entries are the ring's last top + 1 knots, top the oldest candidate's age
    (checked at one entry: ring positions strictly increase in age along a deque, so the entry
    top places from the back is the knot of age top only then), the keys sign*S_j strictly
    increase from that knot to the newest, and the latest knot with key < kt is the candidate
    whose key is < kt and whose next one's is >= kt. Loads that do not depend on each other
    (one deque entry, a few adjacent knots), where the search reads a deque entry and then its
    knot."""
    if age < 0:
        return -1
    top = min(age + 1, size - 1)           # (the deque's front: the oldest knot that can answer)
    pos = wrap(newest - top + m, m)
    if int(st[db + wrap(dlo + size - 1 - top, m)]) != pos or sign * st[kb + KNOT_SIZE * pos + K_S] >= kt:
        return -1                          # not a run of every knot since, or the answer is older
    for a in range(top, age - 2, -1):      # pos: the candidate of age a, its key < kt
        if a == 0:
            return pos                     # the newest
        nxt = wrap(pos + 1, m)
        if sign * st[kb + KNOT_SIZE * nxt + K_S] >= kt:
            return pos
        pos = nxt
    return -1                              # the answer is newer still


@njit(cache=True, error_model="numpy", inline="always")
def _interpolate(st, head, kb, pos, newest, j, f, m, t_now, ground, out, o):
    """Signals the fraction f (clamped to [0, 1]) of the way from track j's knot at ring position
    ``pos`` to the next knot (the head, at t_now, after the newest), into out[o:o + NSIG] (S_j
    only of the two travels); returns their time [s].

    Every signal is linear between knots, except a ground position (``ground``: the material
    model's X, Y), which follows the arc that a hull at constant body-frame velocity turning by
    dpsi traces: the chord turned by -(1 - f) dpsi/2, to second order in dpsi (a chord's error
    in a turn of radius R is delta^2/(8 R): with knots 1 cm apart, a few µm against mm of slip).
    Everything is read before anything is written (the compiler cannot tell the arrays apart)."""
    f = min(max(f, 0.0), 1.0)
    k0 = kb + KNOT_SIZE * pos
    t0, s0, a0, b0, p0 = st[k0 + K_T], st[k0 + K_S], st[k0 + K_A], st[k0 + K_B], st[k0 + K_PSI]
    if pos == newest:
        t1, s1, a1, b1, p1 = t_now, head[SIG_S1 + j], head[SIG_A], head[SIG_B], head[SIG_PSI]
    else:
        k1 = kb + KNOT_SIZE * wrap(pos + 1, m)
        t1, s1, a1, b1, p1 = st[k1 + K_T], st[k1 + K_S], st[k1 + K_A], st[k1 + K_B], st[k1 + K_PSI]
    da, db, dp = a1 - a0, b1 - b0, p1 - p0
    c = -0.5 * f * (1.0 - f) * dp if ground else 0.0
    out[o + SIG_A] = a0 + f * da - c * db
    out[o + SIG_B] = b0 + f * db + c * da
    out[o + SIG_PSI] = p0 + f * dp
    out[o + SIG_S1 + j] = s0 + f * (s1 - s0)
    return t0 + f * (t1 - t0)


@njit(cache=True, error_model="numpy", inline="always")
def _side(st, dq, hslot, kb, db, dlo, size, m, newest, sign, thr, front):
    """The latest knot of track j beyond ``thr`` on one side (sign 1: S_j < thr, the suffix
    minima's deque; -1: S_j > thr, the maxima's): by the fast path ``_run_knot`` from the
    column's hint in dq[hslot] (the age of the knot found last step; updated), else by the
    search ``_last_below`` from where a knot of that age would be in the deque. Returns (its age
    in knots before the newest, its ring position), or (m, 0) if there is none. ``front``: S_j
    at the deque's front, the ring's extreme."""
    if sign * front >= sign * thr:
        return m, 0                        # the usual answer on the side the track is not moving to
    kt = sign * thr
    age = dq[hslot]
    pos = _run_knot(st, kb, db, dlo, size, m, newest, sign, kt, age)
    if pos < 0:                            # the search, from where the knot of that age would be
        pos = int(st[db + wrap(dlo + _last_below(st, kb, db, dlo, size, m, sign, kt, size - 1 - age), m)])
    age = newest - pos
    if age < 0:
        age += m
    dq[hslot] = age                        # next step the answer is about as many knots old
    return age, pos


TrackView = namedtuple("TrackView", ["m", "kb", "db0", "db1", "lo0", "n0", "lo1", "n1", "s_min", "s_max",
                                     "oldest", "newest"])
"""What every column of track j looks at, read once per track (``track_view``): the ring capacity
m, the knot ring's offset kb, its two deques' offsets (db0 the suffix minima of S_j, db1 the
maxima), their fronts and sizes (lo0, n0, lo1, n1), the smallest and largest S_j in the ring (the
deques' front knots), and the oldest and newest knots' ring positions."""


@njit(cache=True, error_model="numpy", inline="always")
def track_view(par, st, j):
    """The ``TrackView`` of track j (a ring always holds a knot)."""
    m = knots_num(par)
    lo = int(st[S_KNOT_LO + j])
    newest = wrap(lo + int(st[S_KNOT_NUM + j]) - 1, m)
    kb = knots_adr(par, j)
    db0, db1 = deque_adr(par, 2 * j), deque_adr(par, 2 * j + 1)
    lo0, lo1 = int(st[S_DEQUE_LO + 2 * j]), int(st[S_DEQUE_LO + 2 * j + 1])
    s_min = st[kb + KNOT_SIZE * int(st[db0 + lo0]) + K_S]
    s_max = st[kb + KNOT_SIZE * int(st[db1 + lo1]) + K_S]
    return TrackView(m, kb, db0, db1, lo0, int(st[S_DEQUE_NUM + 2 * j]), lo1, int(st[S_DEQUE_NUM + 2 * j + 1]),
                     s_min, s_max, lo, newest)


@njit(cache=True, error_model="numpy", inline="always")
def _window(st, dq, head, col, a, b, j, tv, t, cap, ground, out, o):
    """The contact-window search of one column (the one search; MODEL.md section 5): the latest
    knot of its track j beyond either threshold, S_j(t) - a or S_j(t) + b, then the crossing
    between it and the next; no crossing after t - T_h: the horizon (Decision 4). Signals at tau0
    into out[o:o + NSIG]; returns tau0 [s]. ``tv``: the track's ``TrackView``; ``cap``: the
    horizon [s] (``horizon``)."""
    m, kb, newest = tv.m, tv.kb, tv.newest
    s_now = head[SIG_S1 + j]
    thr_lo = s_now - a
    thr_hi = s_now + b
    age0, pos0 = _side(st, dq, HINTS * col, kb, tv.db0, tv.lo0, tv.n0, m, newest, 1.0, thr_lo, tv.s_min)
    age1, pos1 = _side(st, dq, HINTS * col + 1, kb, tv.db1, tv.lo1, tv.n1, m, newest, -1.0, thr_hi, tv.s_max)
    if age0 < m or age1 < m:
        pos, thr = (pos0, thr_lo) if age0 < age1 else (pos1, thr_hi)
        k0 = kb + KNOT_SIZE * pos
        s0 = st[k0 + K_S]
        s1 = s_now if pos == newest else st[kb + KNOT_SIZE * wrap(pos + 1, m) + K_S]
        tau0 = _interpolate(st, head, kb, pos, newest, j, (thr - s0) / (s1 - s0), m, t, ground, out, o)
        if tau0 >= t - cap:
            return tau0
    # No exit after t - T_h: the window is the horizon (Decision 4), or reaches the oldest knot.
    oldest = tv.oldest
    k0 = kb + KNOT_SIZE * oldest
    t0 = st[k0 + K_T]
    f = 0.0
    if t0 < t - cap:
        t1 = t if oldest == newest else st[kb + KNOT_SIZE * wrap(oldest + 1, m) + K_T]
        f = (t - cap - t0) / (t1 - t0)
    return _interpolate(st, head, kb, oldest, newest, j, f, m, t, ground, out, o)


@njit(cache=True, error_model="numpy")
def window_start(par, st, dq, head, col, out, o=0):
    """Signals at tau0, the start of the contact window of column ``col``, into
    ``out[o:o + NSIG]`` (an offset, not a slice: slices cost reference counting in the hot loop;
    of the two travels only the column's track's is written). ``head`` holds the signals at t;
    ``dq`` the search hints (updated). Returns tau0 [s]; the window is t - tau0 long."""
    off = int(par[P_COL_ADR]) + COL_SIZE * col
    j = int(par[off + COL_TRACK])
    return _window(st, dq, head, col, par[off + COL_A], par[off + COL_B], j, track_view(par, st, j), st[S_TIME],
                   horizon(par), int(par[P_SLIP]) != 0, out, o)


@njit(cache=True, error_model="numpy")
def contact_window(par, st, dq, head, diag):
    """Section 5, the contact window of every cell column: the signals at its window start tau0
    (``window_start``), column ``col``'s into diag at ``layout.window_adr(par, col)``.

    The columns come track by track, so what all columns of a track look at is read once."""
    t = st[S_TIME]
    cap = horizon(par)
    ground = int(par[P_SLIP]) != 0          # the material model's signals A, B are X, Y
    off_col = int(par[P_COL_ADR])
    o = window_adr(par, 0)
    jv = 0
    tv = track_view(par, st, 0)
    for col in range(columns_num(par)):
        off = off_col + COL_SIZE * col
        j = int(par[off + COL_TRACK])
        if j != jv:
            jv = j
            tv = track_view(par, st, j)
        _window(st, dq, head, col, par[off + COL_A], par[off + COL_B], j, tv, t, cap, ground, diag,
                o + NSIG * col)


@njit(cache=True, error_model="numpy")
def fast_path_knots(par, st, dq, head, col, out):
    """What the fast path alone (``_run_knot``) answers for column ``col`` with the hints ``dq``
    (not updated): the ring positions of the latest knot below S_j(t) - a and of the latest
    above S_j(t) + b into out[0], out[1], -1 where it leaves the answer to the search. For
    checking the fast path against the search and a plain scan (tests)."""
    off = int(par[P_COL_ADR]) + COL_SIZE * col
    j = int(par[off + COL_TRACK])
    tv = track_view(par, st, j)
    s_now = head[SIG_S1 + j]
    out[0] = _run_knot(st, tv.kb, tv.db0, tv.lo0, tv.n0, tv.m, tv.newest, 1.0, s_now - par[off + COL_A],
                       dq[HINTS * col])
    out[1] = _run_knot(st, tv.kb, tv.db1, tv.lo1, tv.n1, tv.m, tv.newest, -1.0, -(s_now + par[off + COL_B]),
                       dq[HINTS * col + 1])
