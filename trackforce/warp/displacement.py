"""Slip displacement of a cell over its contact window in Warp: MODEL.md section 5 (Eqs. 13-14).

As the numba kernel (``physics.slip``) does it: a cell column's window gives four coefficients
(``displacement_coefficients``) and each of its cells its displacement vector from them
(``slip_displacement``), in the same arithmetic, so the two agree to rounding.
"""

from __future__ import annotations

from ..physics.layout import (CELL_JX, CELL_JY, CELL_SLIP, COL_SIZE, COL_TRACK, GEOM_XC, GEOM_YC, P_CELL_ADR,
                              P_CELL_NUM, P_COL_ADR, P_COL_NUM, P_KY, P_SLIP, S_HEADCS, SIG_A, SIG_B, SIG_PSI, SIG_S1)
from ..physics.slip import SLIP_MATERIAL, SLIP_PAPER
from .arrays import Rows, Signals, cell_adr, f64, get_signals, window_adr
from .device import wp

__all__ = ["cell_displacement", "displacement_coefficients", "slip_displacement"]


@wp.func
def displacement_coefficients(model: int, head: Signals, ch: f64, sh: f64, start: Signals, j: int):
    """(u, v, p, q) [m] of a column of cells on track j from the signals now (``head``; ch, sh:
    cos and sin of its yaw) and at the window start (``start``):

    * paper: u = dA - dS_j, v = dB, p = 0, q = dpsi;
    * material: u = dX - c0 dS_j, v = dY - s0 dS_j, p = ch - c0, q = sh - s0 (c0, s0 of the
      start's yaw), the expansion of J = (G + R(psi)(xc, yc)) now - (G + R(psi0)(xc + dS_j, yc)) then."""
    ds = head[SIG_S1 + j] - start[SIG_S1 + j]
    da = head[SIG_A] - start[SIG_A]
    db = head[SIG_B] - start[SIG_B]
    if model == SLIP_PAPER:
        return da - ds, db, f64(0.0), head[SIG_PSI] - start[SIG_PSI]
    c0 = wp.cos(start[SIG_PSI])
    s0 = wp.sin(start[SIG_PSI])
    return da - c0 * ds, db - s0 * ds, ch - c0, sh - s0


@wp.func
def cell_displacement(u: f64, v: f64, p: f64, q: f64, xc: f64, yc: f64):
    """The slip displacement vector (jx, jy) [m] of the cell at (xc, yc) [m] of a column with
    coefficients (u, v, p, q): jx = u + xc p - yc q, jy = v + xc q + yc p (its length is Eq. 56's j)."""
    return u + xc * p - yc * q, v + xc * q + yc * p


@wp.func
def slip_displacement(par: Rows, st: Rows, r: int, head: Signals, diag: Rows):
    """Section 5 for every cell (``physics.slip.slip_displacement``): its slip displacement vector
    (CELL_JX, CELL_JY) and j = |(jx, jy)| (CELL_SLIP) from the signals now (``head``) and at its
    column's window start (``window.contact_window``, in diag at ``window_adr``)."""
    model = int(par[r, P_SLIP])
    ch = f64(1.0)
    sh = f64(0.0)
    if model == SLIP_MATERIAL:
        ch = st[r, S_HEADCS]
        sh = st[r, S_HEADCS + 1]
    ncell = int(par[r, P_CELL_NUM])
    geom = int(par[r, P_CELL_ADR])
    ky = int(par[r, P_KY])
    o = cell_adr(par, r, 0)                     # cell block b of cell cc: o + b ncell + cc
    for col in range(int(par[r, P_COL_NUM])):
        j = int(par[r, int(par[r, P_COL_ADR]) + COL_SIZE * col + COL_TRACK])
        start = get_signals(diag, r, window_adr(par, r, col))
        u, v, p, q = displacement_coefficients(model, head, ch, sh, start, j)
        for cc in range(col * ky, col * ky + ky):
            jx, jy = cell_displacement(u, v, p, q, par[r, geom + GEOM_XC * ncell + cc],
                                       par[r, geom + GEOM_YC * ncell + cc])
            diag[r, o + CELL_JX * ncell + cc] = jx
            diag[r, o + CELL_JY * ncell + cc] = jy
    for cc in range(ncell):
        jx = diag[r, o + CELL_JX * ncell + cc]
        jy = diag[r, o + CELL_JY * ncell + cc]
        diag[r, o + CELL_SLIP * ncell + cc] = wp.sqrt(jx * jx + jy * jy)
