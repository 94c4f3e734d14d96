"""Slip displacement of a cell over its contact window: MODEL.md section 5 (Eqs. 13-14), plainly.

Both models need only the running signals (``window.Sample``) now and at the window start tau0.
"""

from __future__ import annotations

import math

from .window import Sample


def slip_displacement(slip: str, now: Sample, start: Sample, j: int, xc: float, yc: float) -> tuple[float, float]:
    """The slip displacement vector (jx, jy) [m] of a cell at (xc, yc) [m] on track j, from the
    signals ``now`` (time t) and ``start`` (at tau0). Its length is the j of Eq. 56.

    ``paper`` (Eqs. 13-14 as printed): the slip velocity of the cell's fixed place in the hull
    integrated over the window; Vs is linear in Vx, Vy, omega, Vt_j, so, in the body frame,

        jx = dA - yc dpsi - dS_j,     jy = dB + xc dpsi        (A, B: integrals of Vx, Vy)

    ``material`` (Wong-Chiang, made transient): the ground-frame slip velocity of the material
    point integrated along its path. It is the time derivative of that point's ground position
    G + R(psi) (xc + S_j(t) - S_j(tau), yc), so the integral is its displacement since tau0,

        J = [G + R(psi) (xc, yc)] at t  -  [G + R(psi) (xc + dS_j, yc)] at tau0

    (in the ground frame; G = (X, Y) = (A, B)). MODEL.md's formula with C_j and D_j is the same
    integral written with running integrals (C_j + D_j = S_j e(psi) + const)."""
    dS = now.S[j] - start.S[j]
    if slip == "paper":
        dpsi = now.psi - start.psi
        return now.A - start.A - yc * dpsi - dS, now.B - start.B + xc * dpsi
    c, s = math.cos(now.psi), math.sin(now.psi)
    c0, s0 = math.cos(start.psi), math.sin(start.psi)
    x0 = xc + dS
    return ((now.A + c * xc - s * yc) - (start.A + c0 * x0 - s0 * yc),
            (now.B + s * xc + c * yc) - (start.B + s0 * x0 + c0 * yc))
