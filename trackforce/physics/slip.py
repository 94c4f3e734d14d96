"""Slip velocity and slip displacement of a cell: MODEL.md sections 4-5 (Eqs. 10-17).

For cell (k, m) of shoe ij at (xc, yc) in the vehicle frame, on track j moving at Vt_j relative
to the hull (positive driving forward):

    Vsx = Vx - yc*omega - Vt_j,    Vsy = Vy + xc*omega                         (Eqs. 10-11)

and the slip direction is atan2(Vsy, Vsx) (Eq. 12 with the quadrant kept, Decision of section 4).

Two slip-displacement models (section 5), both from the signals of ``history`` at the window
start tau0 and now (t):

* ``paper`` (Eqs. 13-14 as printed): the slip velocity of the cell's fixed place in the hull,
  integrated over the window. Vs is linear in Vx, Vy, omega, Vt_j, so
      jx = dA - yc*dpsi - dS_j,  jy = dB + xc*dpsi,   with A, B the integrals of Vx, Vy.
* ``material`` (Wong and Chiang, made transient): the ground-frame slip velocity of the material
  point integrated along its path. That velocity is the time derivative of the point's ground
  position P(tau) = G(tau) + R(psi(tau)) (x(tau), yc), x(tau) = xc + S_j(t) - S_j(tau), so the
  integral telescopes to J = P(t) - P(tau0): the ground displacement of the piece of track since
  it touched down. (MODEL.md's formula with the running integrals C_j and D_j reduces to this,
  since C_j + D_j = S_j e(psi) + const.) Only G = (X, Y), psi and S_j are needed at tau0.
"""

from __future__ import annotations

import math

from numba import njit

from .layout import (CELL_JX, CELL_JY, CELL_SLIP, CELL_VSX, CELL_VSY, COL_SIZE, COL_TRACK, GEOM_TRACK, GEOM_XC,
                     GEOM_YC, P_CELL_ADR, P_COL_ADR, P_KY, P_SLIP, S_HEADCS, SIG_A, SIG_B, SIG_PSI, SIG_S1,
                     cell_adr, cells_num, window_adr)

SLIP_PAPER, SLIP_MATERIAL = 0, 1


@njit(cache=True, error_model="numpy", inline="always")
def cell_slip_velocity(vx, vy, omega, vt, xc, yc):
    """(Vsx, Vsy) [m/s] of a cell at (xc, yc) [m] on a track moving at vt [m/s] (Eqs. 10-11)."""
    return vx - yc * omega - vt, vy + xc * omega


@njit(cache=True, error_model="numpy", inline="always")
def slip_velocity(par, diag, vx, vy, omega, vt1, vt2):
    """Section 4 for every cell: its slip velocity (Vsx, Vsy) [m/s] (Eqs. 10-11) into CELL_VSX,
    CELL_VSY, for body-frame (vx, vy) [m/s], yaw rate omega [rad/s] and track speeds vt1 (right),
    vt2 (left) [m/s]."""
    ncell = cells_num(par)
    geom = int(par[P_CELL_ADR])
    oxc, oyc, otr = geom + GEOM_XC * ncell, geom + GEOM_YC * ncell, geom + GEOM_TRACK * ncell
    ovx, ovy = cell_adr(par, CELL_VSX), cell_adr(par, CELL_VSY)
    for cc in range(ncell):
        vsx, vsy = cell_slip_velocity(vx, vy, omega, vt2 if par[otr + cc] != 0.0 else vt1, par[oxc + cc], par[oyc + cc])
        diag[ovx + cc] = vsx
        diag[ovy + cc] = vsy


@njit(cache=True, error_model="numpy", inline="always")
def displacement_coefficients(model, head, ch, sh, start, o, j):
    """(u, v, p, q) [m] of a column of cells on track j (Eqs. 13-14, MODEL.md section 5): the
    slip displacement vector of its cell at (xc, yc) is

        jx = u + xc*p - yc*q,   jy = v + xc*q + yc*p,

    so a column's window is looked at once and each cell costs four multiply-adds.

    * paper: u = dA - dS_j, v = dB, p = 0, q = dpsi (the differences now minus at tau0);
    * material: u = dX - c0*dS_j, v = dY - s0*dS_j, p = ch - c0, q = sh - s0, the expansion of
      J = (G + R(psi) (xc, yc)) now - (G + R(psi0) (xc + dS_j, yc)) at tau0, with G = (X, Y).

    Args:
      model: SLIP_PAPER or SLIP_MATERIAL.
      head: history signals (A, B, psi, S1, S2) now; ch, sh: cos and sin of head psi (only the
        material model uses them).
      start, o: the signals at the window start tau0 are start[o:o + 5].
      j: track index (0 right, 1 left).
    """
    ds = head[SIG_S1 + j] - start[o + SIG_S1 + j]
    da = head[SIG_A] - start[o + SIG_A]
    db = head[SIG_B] - start[o + SIG_B]
    if model == SLIP_PAPER:
        return da - ds, db, 0.0, head[SIG_PSI] - start[o + SIG_PSI]
    c0, s0 = math.cos(start[o + SIG_PSI]), math.sin(start[o + SIG_PSI])
    return da - c0 * ds, db - s0 * ds, ch - c0, sh - s0


@njit(cache=True, error_model="numpy", inline="always")
def slip_displacement(par, st, head, diag):
    """Section 5 for every cell: its slip displacement vector (jx, jy) [m] (CELL_JX, CELL_JY) and
    j = |(jx, jy)| (CELL_SLIP), from the signals now (``head``) and at its column's window start
    (``window.contact_window``, in diag at ``layout.window_adr``) through the column's
    ``displacement_coefficients``: one look at a column's window, four multiply-adds per cell.
    The material model needs cos and sin of the head's yaw (st's S_HEADCS)."""
    model = int(par[P_SLIP])
    ch, sh = 1.0, 0.0
    if model == SLIP_MATERIAL:
        ch, sh = st[S_HEADCS], st[S_HEADCS + 1]
    ncell = cells_num(par)
    geom = int(par[P_CELL_ADR])
    oxc, oyc = geom + GEOM_XC * ncell, geom + GEOM_YC * ncell
    col_adr = int(par[P_COL_ADR])
    ky = int(par[P_KY])
    ojx, ojy, oj = cell_adr(par, CELL_JX), cell_adr(par, CELL_JY), cell_adr(par, CELL_SLIP)
    col = -1
    mc = ky - 1
    u = v = p = q = 0.0
    for cc in range(ncell):                                  # a column's ky cells are contiguous
        mc += 1
        if mc == ky:                                         # the next column (one loop over the
            mc = 0                                           # cells: no short inner loops)
            col += 1
            j = int(par[col_adr + COL_SIZE * col + COL_TRACK])
            u, v, p, q = displacement_coefficients(model, head, ch, sh, diag, window_adr(par, col), j)
        xc, yc = par[oxc + cc], par[oyc + cc]
        diag[ojx + cc] = u + xc * p - yc * q
        diag[ojy + cc] = v + xc * q + yc * p
    for cc in range(ncell):
        jx, jy = diag[ojx + cc], diag[ojy + cc]
        diag[oj + cc] = math.sqrt(jx * jx + jy * jy)
