"""Track-travel history and contact windows: MODEL.md section 5 (Eqs. 13-17).

The slip displacement of a cell integrates over the time its piece of track has been on the
ground. Everything it needs reduces to a few running signals sampled once per step,

    A, B   paper model: running integrals of body-frame Vx, Vy [m]
           material model: CoG ground position X, Y [m]
    psi    yaw [rad] (continuous)
    S1, S2 track travel S_j = integral of Vt_j [m]

kept in a ring of N = round(T_h/dt) committed samples, plus the *head*: the sample of the
current time, which is rebuilt (not committed) when MuJoCo evaluates the same instant again
(``mj_forward``, RK4's last stage) and committed when time has moved on by exactly one step.

Contact window (section 5): the material now at xc entered the contact span [x_trail, x_lead]
at tau0, the latest time at which S_j(t) - S_j(tau) > a = x_lead - xc or < -b, b = xc - x_trail.
The latest sample with S_j below a threshold is always a *suffix minimum* of S_j (everything
after it is larger), so a monotone deque of suffix minima (and one of suffix maxima) per track
answers the query by bisection: O(1) amortised per step to maintain, O(log N) per query, and
O(1) in practice because each column keeps a hint from its previous answer. The usual case, a
track running one way, needs no deque at all: if the hinted sample is below the threshold, the
next is not and S_j has not fallen since (a per-track marker of its newest fall), it is the
one. Between the found sample and the next one tau0 is placed where the linearly interpolated
S_j crosses the threshold, and every signal is interpolated there. Without an exit inside the
ring the window is the horizon T_h (Decision 4). The steady pre-history of Decision 3 fills
the ring at a rebuild.

The ring ``st`` (float64) is the canonical state (it can live in MjData.userdata); the deques
and hints ``dq`` (int32) are a cache derived from it, tagged with the ring's (epoch, count) so a
copied or restored state is detected and the cache rebuilt (``ensure_cache``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from .params import P_DT, P_NCOL, P_NH, P_OFF_COL, P_SLIP, COL_STRIDE, COL_TRACK, COL_A, COL_B

NSIG = 5
SIG_A, SIG_B, SIG_PSI, SIG_S1, SIG_S2 = range(NSIG)

# Layout of the float64 state ``st``.
S_VALID, S_EPOCH, S_COUNT, S_TIME, S_NEWEST, S_FRESH = range(6)
S_HEAD = 6            # NSIG head signals
S_HEADV = 11          # vx, vy, vt1, vt2 at the head
S_HEADF = 15          # F1, F2 computed at the head
S_PREVV = 17          # vx, vy, vt1, vt2 at the newest committed sample
S_PREVF = 21          # F1, F2 computed at the newest committed sample
S_HEADA = 23          # ax, ay (body frame) the loads used at the head
S_HEADCS = 25         # cos, sin of the head's yaw
S_PREVCS = 27         # cos, sin of the newest committed sample's yaw (the loads' previous frame)
S_HEADU = 29          # how long a track has carried no load, up to and including the head's step [s]
S_PREVU = 30          # the same at the newest committed sample [s]
S_RING = 31

# Layout of the int32 cache ``dq``: 4 deques (min S1, max S1, min S2, max S2).
D_EPOCH, D_COUNT = 0, 1
D_LO = 2              # 4 front slots
D_SIZE = 6            # 4 sizes
D_DEC = 10            # per track: ring position of the newest sample where S_j fell, or -1
D_HINT = 12           # HINTS per column: min and max deque slot, then H_POS
HINTS = 3
H_POS = 2             # the fast path's hint: a ring position


def state_size(par) -> int:
    """Length of the float64 state array for parameters ``par``."""
    return S_RING + NSIG * int(par[P_NH])


def cache_size(par) -> int:
    """Length of the int32 deque cache for parameters ``par``."""
    return D_HINT + HINTS * int(par[P_NCOL]) + 4 * int(par[P_NH])


def new_state(par):
    """Fresh (invalid, to be rebuilt) state and cache arrays for ``par``."""
    return np.zeros(state_size(par)), np.zeros(cache_size(par), np.int32)


@njit(cache=True, error_model="numpy", inline="always")
def _dbase(par, d):
    return D_HINT + HINTS * int(par[P_NCOL]) + d * int(par[P_NH])


@njit(cache=True, error_model="numpy", inline="always")
def _ring(st, pos, sig):
    return st[S_RING + pos * NSIG + sig]


@njit(cache=True, error_model="numpy", inline="always")
def _wrap(k, c):
    """k mod c for 0 <= k < 2c."""
    return k - c if k >= c else k


@njit(cache=True, error_model="numpy")
def _push(par, st, dq, pos):
    """Add ring sample ``pos`` (just written, newest) to the four deques."""
    c = int(par[P_NH])
    for d in range(4):
        sig = SIG_S1 if d < 2 else SIG_S2
        sign = 1.0 if d % 2 == 0 else -1.0     # min deque: pop back while S >= new; max: S <= new
        base = _dbase(par, d)
        lo = dq[D_LO + d]
        size = dq[D_SIZE + d]
        # The overwritten oldest sample can only sit at the front. (Indices wrap by a
        # conditional subtraction: an integer modulo costs tens of cycles, four deques a step.)
        if size > 0 and dq[base + lo] == pos:
            lo = _wrap(lo + 1, c)
            size -= 1
        v = sign * _ring(st, pos, sig)
        while size > 0 and sign * _ring(st, dq[base + _wrap(lo + size - 1, c)], sig) >= v:
            size -= 1
        dq[base + _wrap(lo + size, c)] = pos
        dq[D_LO + d] = lo
        dq[D_SIZE + d] = size + 1


@njit(cache=True, error_model="numpy", inline="always")
def _mark_fall(par, st, dq, pos, prev):
    """Keep D_DEC: ring sample ``pos`` (just written, newest) follows ``prev``. A marker on the
    sample being overwritten (the oldest) leaves the ring: no fall is left in it then."""
    for j in range(2):
        sig = SIG_S1 + j
        if dq[D_DEC + j] == pos:
            dq[D_DEC + j] = -1
        if _ring(st, pos, sig) < _ring(st, prev, sig):
            dq[D_DEC + j] = pos


@njit(cache=True, error_model="numpy")
def rebuild_cache(par, st, dq):
    """Rebuild the deques from the ring (after a copy, restore or reset of the state)."""
    c = int(par[P_NH])
    for d in range(4):
        dq[D_LO + d] = 0
        dq[D_SIZE + d] = 0
    for k in range(HINTS * int(par[P_NCOL])):
        dq[D_HINT + k] = 0
    dq[D_DEC] = dq[D_DEC + 1] = -1
    newest = int(st[S_NEWEST])
    for a in range(c - 1, -1, -1):
        pos = (newest - a) % c
        _push(par, st, dq, pos)
        if a < c - 1:                      # the oldest sample has no predecessor in the ring
            _mark_fall(par, st, dq, pos, (pos - 1) % c)
    dq[D_EPOCH] = int(st[S_EPOCH])
    dq[D_COUNT] = int(st[S_COUNT])


@njit(cache=True, error_model="numpy")
def fresh_epoch(epoch):
    """``epoch`` if it is a valid tag (>= 1), else a random one: callers that cannot keep a
    counter pass 0 (a collision of two random 31-bit tags only costs a needless cache reuse
    check, and needs two copies of one state at the same step count)."""
    if epoch >= 1:
        return epoch
    return np.random.randint(1, 2**31 - 1)


@njit(cache=True, error_model="numpy")
def ensure_cache(par, st, dq, epoch):
    """Make the cache match the state; cheap when it already does.

    A mismatch means the state was copied from another MjData or restored: the cache is rebuilt
    and the state re-tagged with the fresh ``epoch``, so two copies that go on separately can
    never be mistaken for each other later."""
    if dq[D_EPOCH] != int(st[S_EPOCH]) or dq[D_COUNT] != int(st[S_COUNT]):
        st[S_EPOCH] = float(fresh_epoch(epoch))
        rebuild_cache(par, st, dq)


@njit(cache=True, error_model="numpy")
def _steady_sample(par, out, tau, x, y, psi, vx, vy, om, vt1, vt2):
    """Signals of the steady pre-history (Decision 3) at tau [s] relative to the head (tau <= 0)."""
    if int(par[P_SLIP]) == 0:
        out[SIG_A] = vx * tau
        out[SIG_B] = vy * tau
    else:
        # Body-frame velocity constant, yaw rate constant: the CoG runs on a circle (a line if
        # om = 0). integral_0^tau e(psi + om s) ds = tau * sinc(om tau / 2) * e(psi + om tau / 2).
        h = 0.5 * om * tau
        sc = 1.0 if abs(h) < 1e-8 else math.sin(h) / h
        c, s = math.cos(psi + h), math.sin(psi + h)
        out[SIG_A] = x + tau * sc * (c * vx - s * vy)
        out[SIG_B] = y + tau * sc * (s * vx + c * vy)
    out[SIG_PSI] = psi + om * tau
    out[SIG_S1] = vt1 * tau
    out[SIG_S2] = vt2 * tau


@njit(cache=True, error_model="numpy")
def rebuild(par, st, dq, t, x, y, psi, vx, vy, om, vt1, vt2, epoch):
    """Start the history at time t from the current state, with the steady pre-history of
    MODEL.md section 5, Decision 3: body-frame Vx, Vy, om and the track speeds held for ever."""
    c = int(par[P_NH])
    dt = par[P_DT]
    tmp = np.empty(NSIG)
    for a in range(c):
        pos = c - 1 - a                    # newest committed sample (age 0) at position c - 1
        _steady_sample(par, tmp, -(a + 1) * dt, x, y, psi, vx, vy, om, vt1, vt2)
        for k in range(NSIG):
            st[S_RING + pos * NSIG + k] = tmp[k]
    _steady_sample(par, tmp, 0.0, x, y, psi, vx, vy, om, vt1, vt2)
    for k in range(NSIG):
        st[S_HEAD + k] = tmp[k]
    st[S_HEADV], st[S_HEADV + 1], st[S_HEADV + 2], st[S_HEADV + 3] = vx, vy, vt1, vt2
    st[S_PREVV], st[S_PREVV + 1], st[S_PREVV + 2], st[S_PREVV + 3] = vx, vy, vt1, vt2
    st[S_HEADF] = st[S_HEADF + 1] = st[S_PREVF] = st[S_PREVF + 1] = 0.0
    st[S_HEADU] = st[S_PREVU] = 0.0
    st[S_HEADCS], st[S_HEADCS + 1] = math.cos(psi), math.sin(psi)
    st[S_PREVCS], st[S_PREVCS + 1] = math.cos(psi - om * dt), math.sin(psi - om * dt)
    st[S_VALID] = 1.0
    st[S_EPOCH] = float(fresh_epoch(epoch))
    st[S_COUNT] = 0.0
    st[S_TIME] = t
    st[S_NEWEST] = float(c - 1)
    st[S_FRESH] = 1.0
    rebuild_cache(par, st, dq)


@njit(cache=True, error_model="numpy")
def head_sample(par, st, head, x, y, psi, vx, vy, vt1, vt2):
    """Signals at the current instant, one step after the newest committed sample, into ``head``."""
    dt = par[P_DT]
    newest = int(st[S_NEWEST])
    pv = S_PREVV
    if int(par[P_SLIP]) == 0:
        head[SIG_A] = _ring(st, newest, SIG_A) + 0.5 * dt * (st[pv] + vx)
        head[SIG_B] = _ring(st, newest, SIG_B) + 0.5 * dt * (st[pv + 1] + vy)
    else:
        head[SIG_A] = x
        head[SIG_B] = y
    head[SIG_PSI] = psi
    head[SIG_S1] = _ring(st, newest, SIG_S1) + 0.5 * dt * (st[pv + 2] + vt1)
    head[SIG_S2] = _ring(st, newest, SIG_S2) + 0.5 * dt * (st[pv + 3] + vt2)


@njit(cache=True, error_model="numpy")
def commit_head(par, st, dq):
    """Move the head into the ring as the newest committed sample."""
    c = int(par[P_NH])
    pos = _wrap(int(st[S_NEWEST]) + 1, c)
    for k in range(NSIG):
        st[S_RING + pos * NSIG + k] = st[S_HEAD + k]
    for k in range(4):
        st[S_PREVV + k] = st[S_HEADV + k]
    st[S_PREVF] = st[S_HEADF]
    st[S_PREVF + 1] = st[S_HEADF + 1]
    st[S_PREVCS] = st[S_HEADCS]
    st[S_PREVCS + 1] = st[S_HEADCS + 1]
    st[S_PREVU] = st[S_HEADU]
    st[S_NEWEST] = float(pos)
    count = int(st[S_COUNT]) + 1
    st[S_COUNT] = float(count if count < 2147483647 else 0)
    st[S_FRESH] = 0.0
    _push(par, st, dq, pos)
    _mark_fall(par, st, dq, pos, pos - 1 if pos > 0 else c - 1)   # c >= 2 (history_samples)
    dq[D_COUNT] = int(st[S_COUNT])


SYNC_SAME, SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT = 0, 1, 2, 3


@njit(cache=True, error_model="numpy")
def sync(par, st, dq, head, t, x, y, psi, vx, vy, om, vt1, vt2, epoch):
    """Bring the history to time t and write the head sample to use into ``head``.

    * t equal to the head's time: the same instant evaluated again; the head is recomputed.
    * t one step later: the head is committed and a new head computed (the only advance).
    * t strictly between (an RK4 intermediate stage): a temporary head; nothing is stored.
    * anything else (a reset, a jump, a first call): the history is rebuilt at t.
    Returns one of SYNC_SAME, SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT.
    """
    dt = par[P_DT]
    tol = 1e-6 * dt
    if st[S_VALID] != 1.0:
        rebuild(par, st, dq, t, x, y, psi, vx, vy, om, vt1, vt2, epoch)
        code = SYNC_REBUILT
    else:
        ensure_cache(par, st, dq, epoch)
        th = st[S_TIME]
        if abs(t - th) <= tol:
            code = SYNC_SAME
        elif abs(t - (th + dt)) <= tol:
            commit_head(par, st, dq)
            st[S_TIME] = t
            code = SYNC_ADVANCED
        elif th < t < th + dt:
            code = SYNC_INTERMEDIATE
        else:
            rebuild(par, st, dq, t, x, y, psi, vx, vy, om, vt1, vt2, epoch)
            code = SYNC_REBUILT
    if code == SYNC_REBUILT:
        for k in range(NSIG):
            head[k] = st[S_HEAD + k]
        return code
    if code == SYNC_INTERMEDIATE:
        # An RK4 stage between two steps: the slip displacements (and the loads' inputs) of the
        # step's start are reused; only the slip velocities follow the stage's state.
        for k in range(NSIG):
            head[k] = st[S_HEAD + k]
        return code
    head_sample(par, st, head, x, y, psi, vx, vy, vt1, vt2)
    for k in range(NSIG):
        st[S_HEAD + k] = head[k]
    st[S_HEADV], st[S_HEADV + 1], st[S_HEADV + 2], st[S_HEADV + 3] = vx, vy, vt1, vt2
    return code


@njit(cache=True, error_model="numpy", inline="always")
def _key(st, dq, base, lo, i, c, sig, sign):
    k = lo + i                              # 0 <= lo, i < c: a conditional subtraction wraps
    if k >= c:
        k -= c
    return sign * st[S_RING + dq[base + k] * NSIG + sig]


@njit(cache=True, error_model="numpy", inline="always")
def _last_below(st, dq, base, lo, size, c, sig, sign, thr, hint):
    """Last logical index i of a deque whose key sign*S is < sign*thr (keys increase with i), or -1.

    Gallops from ``hint`` (a logical index; any value is correct, a good one is fast)."""
    if size == 0:
        return -1
    kt = sign * thr
    # The front holds the smallest key: nothing below the threshold at all (the usual answer on
    # the side the track is not moving towards).
    if _key(st, dq, base, lo, 0, c, sig, sign) >= kt:
        return -1
    i = hint
    if i < 0 or i >= size:
        i = size - 1
    # The common case, a window of unchanged length: the answer is exactly the hint.
    if _key(st, dq, base, lo, i, c, sig, sign) < kt and (i + 1 == size or _key(st, dq, base, lo, i + 1, c, sig, sign) >= kt):
        return i
    if _key(st, dq, base, lo, i, c, sig, sign) < kt:
        # Answer is at i or after: gallop towards the newest end.
        step = 1
        while i + step < size and _key(st, dq, base, lo, i + step, c, sig, sign) < kt:
            i += step
            step *= 2
        hi = min(i + step, size)           # key at hi is >= kt (or hi == size)
        lo_i = i                            # key at lo_i is < kt
        while hi - lo_i > 1:
            mid = (lo_i + hi) // 2
            if _key(st, dq, base, lo, mid, c, sig, sign) < kt:
                lo_i = mid
            else:
                hi = mid
        return lo_i
    # Answer is before i: gallop towards the oldest end.
    step = 1
    hi = i                                  # key at hi is >= kt
    while hi - step >= 0 and _key(st, dq, base, lo, hi - step, c, sig, sign) >= kt:
        hi -= step
        step *= 2
    lo_i = hi - step                        # key at lo_i is < kt, or lo_i < 0
    if lo_i < 0:
        if _key(st, dq, base, lo, 0, c, sig, sign) >= kt:
            return -1
        lo_i = 0
    while hi - lo_i > 1:
        mid = (lo_i + hi) // 2
        if _key(st, dq, base, lo, mid, c, sig, sign) < kt:
            lo_i = mid
        else:
            hi = mid
    return lo_i


@njit(cache=True, error_model="numpy", inline="always")
def _track_view(par, st, dq, head, j, newest):
    """What every column of track j looks at: (S_j now, the largest S_j in the ring or -inf,
    and the age of the newest sample where S_j fell, or the ring size c if it never falls)."""
    c = int(par[P_NH])
    sig = SIG_S1 + j
    d1 = 2 * j + 1
    s_max = -np.inf
    if dq[D_SIZE + d1] > 0:
        s_max = _ring(st, dq[_dbase(par, d1) + dq[D_LO + d1]], sig)
    fall = dq[D_DEC + j]
    fall_age = c
    if fall >= 0:
        fall_age = newest - fall
        if fall_age < 0:
            fall_age += c
    return head[sig], s_max, fall_age


@njit(cache=True, error_model="numpy", inline="always")
def _hinted(st, dq, head, hpos, a, b, sig, s_now, s_max, fall_age, newest, c, dt, out, o):
    """The usual case of a track running one way, or -1.0 when it does not apply: no exit on the
    far side (``s_max``, the largest S_j in the ring, is not beyond s_now + b), and the ring
    sample at the column's position hint (at ``hpos``) is the last one below the near threshold:
    it is below, the next one is not, and S_j does not fall anywhere after that (``fall_age``,
    the age of the newest sample where it falls), so nothing later is below either. Where it
    applies it gives exactly what ``_search`` gives, with two dependent loads (hint, ring) where
    the deques need four. Everything the columns share comes in as arguments: read once per
    track, not reloaded after each store (the compiler cannot tell the arrays apart)."""
    if s_max > s_now + b:
        return -1.0
    pos = dq[hpos]
    age = newest - pos
    if age < 0:
        age += c
    if fall_age < age - 1:
        return -1.0
    thr = s_now - a
    s_k = _ring(st, pos, sig)
    s_n = head[sig] if age == 0 else _ring(st, _wrap(pos + 1, c), sig)
    if not (s_k < thr and s_n >= thr):
        return -1.0
    dq[hpos] = _wrap(pos + 1, c)     # next step a steadily moving track's window starts one later
    return _interpolate(st, head, pos, age, (thr - s_k) / (s_n - s_k), c, dt, out, o)


@njit(cache=True, error_model="numpy", inline="always")
def window_start(par, st, dq, head, col, out, o=0):
    """Signals at tau0, the start of the contact window of column ``col``, into
    ``out[o:o + NSIG]`` (an offset, not a slice: slices cost reference counting in the hot loop).

    Returns the window length t - tau0 [s]. ``head`` holds the signals at t.
    """
    off = int(par[P_OFF_COL]) + COL_STRIDE * col
    j = int(par[off + COL_TRACK])
    newest = int(st[S_NEWEST])
    s_now, s_max, fall_age = _track_view(par, st, dq, head, j, newest)
    w = _hinted(st, dq, head, D_HINT + HINTS * col + H_POS, par[off + COL_A], par[off + COL_B], SIG_S1 + j,
                s_now, s_max, fall_age, newest, int(par[P_NH]), par[P_DT], out, o)
    if w >= 0.0:
        return w
    return _search(par, st, dq, head, col, out, o)


@njit(cache=True, error_model="numpy")
def window_starts(par, st, dq, head, out, o):
    """``window_start`` of every column, column ``col`` into ``out[o + NSIG*col:][:NSIG]``.

    The columns come track by track, so what all columns of a track look at is read once."""
    c = int(par[P_NH])
    dt = par[P_DT]
    newest = int(st[S_NEWEST])
    off_col = int(par[P_OFF_COL])
    jv = -1
    s_now = s_max = 0.0
    fall_age = 0
    for col in range(int(par[P_NCOL])):
        off = off_col + COL_STRIDE * col
        j = int(par[off + COL_TRACK])
        if j != jv:
            jv = j
            s_now, s_max, fall_age = _track_view(par, st, dq, head, j, newest)
        oc = o + NSIG * col
        if _hinted(st, dq, head, D_HINT + HINTS * col + H_POS, par[off + COL_A], par[off + COL_B], SIG_S1 + j,
                   s_now, s_max, fall_age, newest, c, dt, out, oc) < 0.0:
            _search(par, st, dq, head, col, out, oc)


@njit(cache=True, error_model="numpy")
def _search(par, st, dq, head, col, out, o):
    """``window_start`` by search of both deques: the general case."""
    c = int(par[P_NH])
    dt = par[P_DT]
    off = int(par[P_OFF_COL]) + COL_STRIDE * col
    j = int(par[off + COL_TRACK])
    sig = SIG_S1 + j
    s_now = head[sig]
    newest = int(st[S_NEWEST])
    best_age = c                            # sentinel: no exit found
    best_f = 0.0
    for side in range(2):
        d = 2 * j + side
        sign = 1.0 if side == 0 else -1.0
        thr = s_now - par[off + COL_A] if side == 0 else s_now + par[off + COL_B]
        base = _dbase(par, d)
        lo = dq[D_LO + d]
        size = dq[D_SIZE + d]
        hslot = D_HINT + HINTS * col + side
        hint = dq[hslot] - lo
        if hint < 0:
            hint += c
        i = _last_below(st, dq, base, lo, size, c, sig, sign, thr, hint)
        if i < 0:
            continue
        slot = lo + i
        if slot >= c:
            slot -= c
        pos = dq[base + slot]
        # Next step the window of a steadily moving track ends one sample later: predict that.
        dq[hslot] = _wrap(slot + 1, c)
        if side == 0:
            dq[D_HINT + HINTS * col + H_POS] = _wrap(pos + 1, c)   # and the fast path's ring position
        age = newest - pos
        if age < 0:
            age += c
        if age < best_age:
            s_k = _ring(st, pos, sig)
            nxt = _wrap(pos + 1, c)
            s_n = head[sig] if age == 0 else _ring(st, nxt, sig)
            best_age = age
            best_f = (thr - s_k) / (s_n - s_k)
    if best_age == c:
        # No exit within the horizon: the window is the whole ring (Decision 4).
        pos = _wrap(newest + 1, c)
        for k in range(NSIG):
            out[o + k] = _ring(st, pos, k)
        return c * dt
    pos = newest - best_age
    if pos < 0:
        pos += c
    return _interpolate(st, head, pos, best_age, best_f, c, dt, out, o)


@njit(cache=True, error_model="numpy", inline="always")
def _interpolate(st, head, pos, age, f, c, dt, out, o):
    """Signals at tau0 = the fraction f (clamped to [0, 1]) of the way from ring sample ``pos``
    (``age`` steps before the head) to the next sample (the head when age is 0), into
    ``out[o:o + NSIG]``; returns the window length t - tau0 [s]."""
    nxt = _wrap(pos + 1, c)
    f = min(max(f, 0.0), 1.0)
    for k in range(NSIG):
        v0 = _ring(st, pos, k)
        v1 = head[k] if age == 0 else _ring(st, nxt, k)
        out[o + k] = v0 + f * (v1 - v0)
    return (age + 1 - f) * dt
