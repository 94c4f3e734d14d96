"""Named layout of the track history's float64 state (``history``), declared once.

Every slot is declared here, in order, with its size; offsets are derived by ``Fields`` and never
typed by hand. The state is one float64 array per vehicle, so it can live wherever MuJoCo keeps
float64 state (``userdata``, a plugin's ``plugin_state``): integers in it (counts, ring
positions) are exact integers, far below 2**53.

    header         the fixed slots below (S_*)
    knots          per track j, knots_num(par) knots of KNOT_SIZE fields at knots_adr(par, j)
    deques         4 deques (min S_1, max S_1, min S_2, max S_2) of knots_num(par) ring
                   positions each, deque d at deque_adr(par, d)

The signal vectors (the head, the last step, a window start) hold NSIG signals (SIG_*).
"""

from __future__ import annotations

from numba import njit

from .params import P_KNOT_CAP


class Fields:
    """Slots of a flat array, declared in order: ``add(n)`` returns the offset of the next n."""

    def __init__(self):
        self.size = 0

    def add(self, n: int = 1) -> int:
        at = self.size
        self.size += n
        return at


_sig = Fields()
SIG_A = _sig.add()       # paper model: integral of body-frame Vx [m]; material model: ground X [m]
SIG_B = _sig.add()       # paper model: integral of body-frame Vy [m]; material model: ground Y [m]
SIG_PSI = _sig.add()     # yaw psi [rad], continuous
SIG_S1 = _sig.add(2)     # track travel S_1, S_2 = integral of Vt_j [m] (SIG_S1 + j)
NSIG = _sig.size

_knot = Fields()
K_T = _knot.add()        # time of the knot [s]
K_S = _knot.add()        # the track's travel S_j [m]
K_A = _knot.add()        # SIG_A at the knot
K_B = _knot.add()        # SIG_B at the knot
K_PSI = _knot.add()      # SIG_PSI at the knot
KNOT_SIZE = _knot.size

_st = Fields()
S_VALID = _st.add()      # 1.0 while the history holds a run; anything else: rebuild at the next call
S_COUNT = _st.add()      # steps committed since the last rebuild
S_TIME = _st.add()       # time of the head [s]
S_FRESH = _st.add()      # 1.0 until the first step after a rebuild is committed
S_HEAD = _st.add(NSIG)   # the signals now (the head: recomputed, not yet committed)
S_LAST = _st.add(NSIG)   # the signals one step before the head (the last committed step)
S_HEADV = _st.add(4)     # vx, vy, vt1, vt2 at the head [m/s]
S_PREVV = _st.add(4)     # vx, vy, vt1, vt2 at the last committed step [m/s]
S_HEADF = _st.add(2)     # F1, F2 computed at the head [N]
S_PREVF = _st.add(2)     # F1, F2 computed at the last committed step [N]
S_HEADA = _st.add(2)     # ax, ay (body frame) the loads used at the head [m/s^2]
S_HEADCS = _st.add(2)    # cos, sin of the head's yaw
S_PREVCS = _st.add(2)    # cos, sin of the last committed step's yaw (the loads' previous frame)
S_HEADU = _st.add()      # how long a track has carried no load, up to and including the head's step [s]
S_PREVU = _st.add()      # the same at the last committed step [s]
S_KNOT_LO = _st.add(2)   # per track: ring position of its oldest knot
S_KNOT_NUM = _st.add(2)  # per track: knots held
S_DEQUE_LO = _st.add(4)  # per deque: slot of its front (its oldest entry)
S_DEQUE_NUM = _st.add(4)  # per deque: entries held
S_HEADER = _st.size
DEQUES = 4               # deque d = 2 j + side: side 0 the suffix minima of S_j, side 1 the maxima


def state_doubles(knots: int) -> int:
    """Length of the state for ``knots`` knots per track (``params.history_knots``)."""
    return S_HEADER + 2 * KNOT_SIZE * knots + DEQUES * knots


@njit(cache=True, inline="always")
def knots_num(par):
    """Knots per track (the capacity of each ring and each deque)."""
    return int(par[P_KNOT_CAP])


@njit(cache=True, inline="always")
def knots_adr(par, j):
    """Offset of track j's knot ring: knot at ring position p is at knots_adr + KNOT_SIZE p."""
    return S_HEADER + j * KNOT_SIZE * int(par[P_KNOT_CAP])


@njit(cache=True, inline="always")
def deque_adr(par, d):
    """Offset of deque d's ring of knots_num slots (each a ring position of track d // 2)."""
    m = int(par[P_KNOT_CAP])
    return S_HEADER + 2 * KNOT_SIZE * m + d * m
