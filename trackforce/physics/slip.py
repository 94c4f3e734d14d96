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

from .history import SIG_A, SIG_B, SIG_PSI, SIG_S1

SLIP_PAPER, SLIP_MATERIAL = 0, 1


@njit(cache=True, error_model="numpy", inline="always")
def slip_velocity(vx, vy, omega, vt, xc, yc):
    """(Vsx, Vsy) [m/s] of a cell at (xc, yc) [m] on a track moving at vt [m/s] (Eqs. 10-11)."""
    return vx - yc * omega - vt, vy + xc * omega


@njit(cache=True, error_model="numpy", inline="always")
def slip_displacement(model, head, ch, sh, start, o, c0, s0, j, xc, yc):
    """Slip displacement magnitude j [m] of a cell (Eqs. 13-14, MODEL.md section 5).

    Args:
      model: SLIP_PAPER or SLIP_MATERIAL.
      head: history signals (A, B, psi, S1, S2) now; ch, sh: cos and sin of head psi.
      start, o: the signals at the window start tau0 are start[o:o + 5]; c0, s0: cos, sin of
        their psi (only the material model uses the trigonometric values).
      j: track index (0 right, 1 left). xc, yc: cell centre in the vehicle frame [m].
    """
    dpsi = head[SIG_PSI] - start[o + SIG_PSI]
    ds = head[SIG_S1 + j] - start[o + SIG_S1 + j]
    if model == SLIP_PAPER:
        jx = head[SIG_A] - start[o + SIG_A] - yc * dpsi - ds
        jy = head[SIG_B] - start[o + SIG_B] + xc * dpsi
        return math.sqrt(jx * jx + jy * jy)
    # material: J = P(t) - P(tau0); the material entered at x_entry = xc + dS in the hull frame.
    xe = xc + ds
    jx = (head[SIG_A] + ch * xc - sh * yc) - (start[o + SIG_A] + c0 * xe - s0 * yc)
    jy = (head[SIG_B] + sh * xc + ch * yc) - (start[o + SIG_B] + s0 * xe + c0 * yc)
    return math.sqrt(jx * jx + jy * jy)
