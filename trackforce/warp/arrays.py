"""The Warp types the force stage works in: float64 inside (MuJoCo Warp itself is float32).

Every per-vehicle array is two-dimensional, one row per vehicle of the batch (world w, vehicle
v at row w * nvehicle + v), each row laid out as the numba kernels lay out their flat arrays
(``physics.layout``: ``par``, the history state ``st``, the scratch and outputs ``diag``; the
int32 search hints ``dq``), so that a row of the Warp batch and the numba kernel's array can be
compared slot for slot.
"""

from __future__ import annotations

from ..physics.layout import (CELL_BLOCKS, CONTACT_BLOCKS, G_HEADER, NOSES, NSIG, P_CELL_NUM, P_COL_NUM,
                              P_WHEEL_NUM, SHOE_BLOCKS)
from .device import wp

f64 = wp.float64
Rows = wp.array2d(dtype=wp.float64)
"""(vehicles, slots) float64: ``par``, ``st``, ``diag``, the output rows."""
Hints = wp.array2d(dtype=wp.int32)
"""(vehicles, hints) int32: the contact-window search hints (any contents give the same results)."""
Signals = wp.types.vector(length=5, dtype=wp.float64)
"""The running signals (A, B, psi, S_1, S_2) of ``physics.layout.SIG_*`` at one instant."""


@wp.func
def get_signals(a: Rows, r: int, o: int) -> Signals:
    """The NSIG signals a[r, o:o + 5]."""
    return Signals(a[r, o], a[r, o + 1], a[r, o + 2], a[r, o + 3], a[r, o + 4])


@wp.func
def put_signals(a: Rows, r: int, o: int, s: Signals):
    """a[r, o:o + 5] = s."""
    for k in range(5):
        a[r, o + k] = s[k]


@wp.func
def wrap(k: int, c: int) -> int:
    """k mod c for 0 <= k < 2c: a ring position (``physics.layout.wrap``)."""
    if k >= c:
        return k - c
    return k


@wp.func
def shoes_num(par: Rows, r: int) -> int:
    """n_1 + n_2, the loaded shoes of both tracks (``physics.layout.shoes_num``)."""
    return int(par[r, P_WHEEL_NUM]) + int(par[r, P_WHEEL_NUM + 1])


@wp.func
def shoe_adr(par: Rows, r: int, block: int) -> int:
    """Offset in diag of the SHOE_* ``block`` (``physics.layout.shoe_adr``)."""
    return G_HEADER + block * shoes_num(par, r)


@wp.func
def cell_adr(par: Rows, r: int, block: int) -> int:
    """Offset in diag of the CELL_* ``block`` (``physics.layout.cell_adr``)."""
    return G_HEADER + SHOE_BLOCKS * shoes_num(par, r) + block * int(par[r, P_CELL_NUM])


@wp.func
def window_adr(par: Rows, r: int, col: int) -> int:
    """Offset in diag of the signals at the window start of column ``col`` (``physics.layout``)."""
    return cell_adr(par, r, CELL_BLOCKS) + NSIG * col


@wp.func
def head_adr(par: Rows, r: int) -> int:
    """Offset in diag of the signals now (``physics.layout.head_adr``)."""
    return window_adr(par, r, int(par[r, P_COL_NUM]))


@wp.func
def contact_adr(par: Rows, r: int, block: int) -> int:
    """Offset in diag of the 3-D hull's CONTACT_* ``block`` (``physics.layout.contact_adr``)."""
    return head_adr(par, r) + NSIG + block * shoes_num(par, r)


@wp.func
def nose_adr(par: Rows, r: int, block: int) -> int:
    """Offset in diag of the 3-D hull's NOSEC_* ``block`` (``physics.layout.nose_adr``)."""
    return contact_adr(par, r, CONTACT_BLOCKS) + block * NOSES
