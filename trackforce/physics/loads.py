"""Normal loads under the track shoes: MODEL.md section 8, the paper's Eqs. 18-54.

    P_ij = PS_ij + alpha_ij + beta_ij + delta_ij                                  (Eq. 18)

static share PS (Eq. 19), lateral transfer alpha (Eq. 23), longitudinal transfer beta
(Eqs. 24-27), and the suspension change delta from the track tensions (Eqs. 28-54). Track 1 is
the right track at y = -L1, track 2 the left at y = +L2; wheels are numbered front to rear.

Decisions (MODEL.md section 8): a_x, a_y and the tractive forces F_j come from the previous
step (Decision 1). A negative load means that wheel has lifted off (Decision 2, revised
2026-12-16): its load is 0 and what it would carry goes to the wheels of the same track that
stay down, keeping the track's total and, while two or more wheels are down, its pitch moment
(``liftoff``); a track whose total is <= 0 carries nothing and hands its total to the other
track. So sum(P) = m g always. (The clamp alone, which the paper implies, made sum(P) exceed
m g and let a locked-track stop decelerate at 1.19 mu g.) With n_j wheels on track j, n_j
replaces n in Eqs. 19, 23 and the 3x3 system.

The equations are affine in (a_x, a_y) and the tension pulls, so packing tabulates them once
(``load_table`` over ``affine_loads``, which keeps them as written) and the kernel
``normal_loads`` applies the table: 7 multiply-adds per shoe instead of the 3x3 elimination.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .layout import (LOAD_AX, LOAD_AY, LOAD_REST, LOAD_TERMS, LOAD_V, P_G, P_H, P_LG, P_LOAD_ADR, P_MASS, P_SIN_APPROACH, P_SIN_DEPARTURE, P_TP,
                     P_WHEEL_ADR, P_Y, shoes_num, wheels_num)


@njit(cache=True, error_model="numpy")
def track_tensions(tp, f):
    """Front and rear track tensions (T_1j, T_nj) [N] for tractive force f [N] (Eqs. 28-39).

    A driving track (f > 0) is tight at the rear, slack at the front; a track cannot push, so
    past Tp = |f|/2 the slack side goes to zero and the tight side carries all of f.
    """
    if tp - 0.5 * f <= 0.0:
        return 0.0, f
    if tp + 0.5 * f <= 0.0:
        return -f, 0.0
    return tp - 0.5 * f, tp + 0.5 * f


@njit(cache=True, error_model="numpy")
def affine_loads(par, ax, ay, v11, vn1, v12, vn2, p_out):
    """Unclamped shoe loads [N] (Eqs. 18-27, 40-54) for body-frame accelerations ax, ay [m/s^2]
    and the vertical pulls of the track tensions on the first and last wheels [N]
    (V_11 = T_11 sin theta_f1, V_n1 = T_n1 sin theta_r1, and the same for track 2, Eqs. 40-43).

    This is the model's load equations as written; they are affine in (ax, ay, V), so ``pack``
    tabulates them once (``load_table``) and the kernel (``normal_loads``) applies the table.
    """
    m, g, h, lg = par[P_MASS], par[P_G], par[P_H], par[P_LG]
    n1, n2 = wheels_num(par, 0), wheels_num(par, 1)
    off = int(par[P_WHEEL_ADR])
    l1, l2 = -par[P_Y], par[P_Y + 1]
    b = l1 + l2
    mg = m * g
    ntot = n1 + n2
    for j in range(2):
        n = n1 if j == 0 else n2
        base = 0 if j == 0 else n1
        # Eq. 19 and Eq. 23: static share and lateral transfer (the right track gains in a left turn).
        ps = mg * (l2 if j == 0 else l1) / (b * n)
        alpha = (1.0 if j == 0 else -1.0) * m * ay * h / (n * b)
        # Eqs. 24-27: longitudinal transfer about the track's mean wheel position.
        xo = 0.0
        for i in range(n):
            xo += par[off + base + i]
        xo /= n
        s2 = 0.0
        for i in range(n):
            d = par[off + base + i] - xo
            s2 += d * d
        bp = -m * ax * h / (2.0 * s2)
        for i in range(n):
            p_out[base + i] = ps + alpha + bp * (par[off + base + i] - xo)
    # Eqs. 44-54: suspension changes Delta_ij = gamma*L_ij + gamma_j, L_ij = L_G - xw_ij.
    # Rows 1-2: each track's Delta balances its tension pulls; row 3: the pitch moment about O1-O2.
    ps1, ps2 = mg * l2 / (b * n1), mg * l1 / (b * n2)
    sl1 = 0.0
    sl2 = 0.0
    sll = 0.0
    spsl = 0.0
    for i in range(ntot):
        li = lg - par[off + i]
        if i < n1:
            sl1 += li
            spsl += ps1 * li
        else:
            sl2 += li
            spsl += ps2 * li
        sll += li * li
    lf1, ln1 = lg - par[off], lg - par[off + n1 - 1]
    lf2, ln2 = lg - par[off + n1], lg - par[off + ntot - 1]
    r1 = mg * l2 / b - n1 * ps1 + v11 + vn1
    r2 = mg * l1 / b - n2 * ps2 + v12 + vn2
    r3 = mg * lg - spsl + v11 * lf1 + vn1 * ln1 + v12 * lf2 + vn2 * ln2
    # Eliminate gamma_1, gamma_2 (rows 1-2) from row 3; the pivot is sum_j sum_i (L_ij - mean_j)^2 > 0.
    gamma = (r3 - sl1 * r1 / n1 - sl2 * r2 / n2) / (sll - sl1 * sl1 / n1 - sl2 * sl2 / n2)
    gamma1 = (r1 - sl1 * gamma) / n1
    gamma2 = (r2 - sl2 * gamma) / n2
    for i in range(ntot):
        delta = gamma * (lg - par[off + i]) + (gamma1 if i < n1 else gamma2)
        if i == 0:
            delta -= v11
        elif i == n1 - 1:
            delta -= vn1
        elif i == n1:
            delta -= v12
        elif i == ntot - 1:
            delta -= vn2
        p_out[i] += delta


def load_table(par: np.ndarray) -> np.ndarray:
    """The affine map of ``affine_loads`` as a (n1 + n2, LOAD_TERMS) table (columns LOAD_*):
    the loads at rest, then the load per unit of each input (a_x, a_y, V_11, V_n1, V_12, V_n2).

    Each column is a difference at a large input (2^20), so its rounding error is ~1e-16 of
    the column itself, not of the loads at rest."""
    ntot = shoes_num(par)
    table = np.empty((ntot, LOAD_TERMS))
    p0 = np.empty(ntot)
    affine_loads(par, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, p0)
    table[:, LOAD_REST] = p0
    s = 2.0**20
    p = np.empty(ntot)
    for k in range(LOAD_AX, LOAD_TERMS):           # the inputs in affine_loads' argument order
        u = [0.0] * (LOAD_TERMS - LOAD_AX)
        u[k - LOAD_AX] = s
        affine_loads(par, *u, p)
        table[:, k] = (p - p0) / s
    return table


@njit(cache=True, error_model="numpy", inline="always")
def _fit(p_out, par, ow, base, n, down):
    """The active-set fit of MODEL.md section 8, Decision 2, for the wheels in the bit set
    ``down`` (at least two) of the track whose loads P_ij of Eq. 18 are p_out[base:base + n]
    and whose wheel positions are par[ow + base:ow + base + n] [m]: the lifted wheels' load D and moment
    Dx go to the wheels down as c0 + c1 (xw - xbar), keeping the track's total and pitch moment.
    Returns (c0, c1, xbar): the fitted load of wheel i is P_i + c0 + c1 (xw_i - xbar)."""
    d = dx = xbar = 0.0
    na = 0
    for i in range(n):
        if down >> i & 1:
            xbar += par[ow + base + i]
            na += 1
        else:
            d += p_out[base + i]
            dx += p_out[base + i] * par[ow + base + i]
    xbar /= na
    s2 = 0.0
    for i in range(n):
        if down >> i & 1:
            s2 += (par[ow + base + i] - xbar) ** 2
    return d / na, (dx - d * xbar) / s2, xbar


@njit(cache=True, error_model="numpy")
def liftoff(p_out, par, ow, base, n):
    """Redistribute the loads of one track for lift-off (MODEL.md section 8, Decision 2).

    p_out[base:base + n] holds the loads P_ij of Eq. 18 [N] of a track whose total is > 0, front
    to rear, at wheel positions par[ow + base:ow + base + n] [m]; on return it holds the loads with every
    lifted wheel at 0 and its load carried by the wheels down, the track's total (and, while
    two or more wheels are down, its pitch moment) unchanged. The set of wheels down changes
    one wheel at a time: remove the most negative fitted load, else put back the lifted wheel
    with the largest positive virtual load, else stop (at most 2 n changes). Returns the number
    of wheels lifted. The usual case, every load >= 0, returns at once.
    """
    lowest = 0.0
    for i in range(n):
        if p_out[base + i] < lowest:
            lowest = p_out[base + i]
    if lowest == 0.0:
        return 0
    down = (1 << n) - 1
    na = n
    c0 = c1 = xbar = 0.0
    for _ in range(2 * n):
        if na == 1:
            break                                  # pitching over its last wheel: nothing to put back
        c0, c1, xbar = _fit(p_out, par, ow, base, n, down)
        worst, worst_p = -1, 0.0                   # the wheel down with the most negative fit
        best, best_p = -1, 0.0                     # the lifted wheel with the largest virtual load
        for i in range(n):
            q = p_out[base + i] + c0 + c1 * (par[ow + base + i] - xbar)
            if down >> i & 1:
                if q < worst_p:
                    worst, worst_p = i, q
            elif q > best_p:
                best, best_p = i, q
        if worst >= 0:
            down &= ~(1 << worst)
            na -= 1
        elif best >= 0:
            down |= 1 << best
            na += 1
        else:
            break
    if na == 1:
        total = 0.0
        for i in range(n):
            total += p_out[base + i]
        for i in range(n):
            p_out[base + i] = total if down >> i & 1 else 0.0
    else:
        c0, c1, xbar = _fit(p_out, par, ow, base, n, down)
        for i in range(n):
            q = p_out[base + i] + c0 + c1 * (par[ow + base + i] - xbar)
            p_out[base + i] = q if down >> i & 1 else 0.0
    return n - na


@njit(cache=True, error_model="numpy")
def normal_loads(par, ax, ay, f1, f2, p_out, t_out):
    """Normal load of every loaded shoe [N] (Eqs. 18-54, lift-off by MODEL.md section 8,
    Decision 2) and the track tensions it used.

    Args:
      par: flat parameters (``packing.pack``), with the load table of ``load_table``.
      ax, ay: body-frame acceleration of the CoG [m/s^2] (the previous step's).
      f1, f2: tractive force of the right and left track [N] (the previous step's).
      p_out: (n1 + n2,) out: loads, right track front to rear then left track, all >= 0,
        summing to m g.
      t_out: (4,) out: T_11, T_n1, T_12, T_n2 [N].
    Returns:
      (liftoff_right, liftoff_left): how many wheels of each track are lifted; n_j when track j
      carries nothing (its total was <= 0: the vehicle is rolling over onto the other track).
    """
    n1, n2 = wheels_num(par, 0), wheels_num(par, 1)
    tp = par[P_TP]
    # Eqs. 28-43: tensions and their vertical pulls on the first and last wheels.
    t11, tn1 = track_tensions(tp, f1)
    t12, tn2 = track_tensions(tp, f2)
    t_out[0], t_out[1], t_out[2], t_out[3] = t11, tn1, t12, tn2
    v11, vn1 = t11 * par[P_SIN_APPROACH], tn1 * par[P_SIN_DEPARTURE]
    v12, vn2 = t12 * par[P_SIN_APPROACH + 1], tn2 * par[P_SIN_DEPARTURE + 1]
    # Eqs. 18-27, 44-54 through their table (``affine_loads``).
    tab = int(par[P_LOAD_ADR])
    total1 = total2 = 0.0
    for i in range(n1 + n2):
        r = tab + LOAD_TERMS * i
        p = (par[r + LOAD_REST] + par[r + LOAD_AX] * ax + par[r + LOAD_AY] * ay + par[r + LOAD_V] * v11
             + par[r + LOAD_V + 1] * vn1 + par[r + LOAD_V + 2] * v12 + par[r + LOAD_V + 3] * vn2)
        p_out[i] = p
        if i < n1:
            total1 += p
        else:
            total2 += p
    if not (total1 == total1 and total2 == total2):
        for i in range(n1 + n2):                   # non-finite inputs: no load, no force
            p_out[i] = 0.0
        return n1, n2
    # Decision 2: a track whose total is <= 0 hands it to the other track (rolling over).
    ow = int(par[P_WHEEL_ADR])
    if total1 <= 0.0:
        for i in range(n1):
            p_out[i] = 0.0
        for i in range(n1, n1 + n2):
            p_out[i] += total1 / n2
        return n1, liftoff(p_out, par, ow, n1, n2)
    if total2 <= 0.0:
        for i in range(n1, n1 + n2):
            p_out[i] = 0.0
        for i in range(n1):
            p_out[i] += total2 / n1
        return liftoff(p_out, par, ow, 0, n1), n2
    return liftoff(p_out, par, ow, 0, n1), liftoff(p_out, par, ow, n1, n2)
