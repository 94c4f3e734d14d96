"""Normal loads under the shoes: MODEL.md section 8 (Eqs. 18-54, lift-off by Decision 2), plainly.

Track 1 (index 0) is the right track at y = -L1, track 2 the left at y = +L2; wheels front to
rear; n_j wheels on track j. Loads in N, accelerations in m/s^2, lengths in m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import Vehicle


@dataclass(frozen=True)
class Loads:
    """The shoe loads and the terms they are made of, per track (lists of two arrays, right, left).

    Attributes:
      P: the loads after lift-off (Decision 2), >= 0, summing to m g [N].
      raw: P_ij of Eq. 18 before lift-off [N]; PS, alpha, beta, delta: its four terms (Eqs. 19-54).
      T: (T_11, T_n1, T_12, T_n2) the track tensions [N]; pulls: their vertical pulls t_1j, t_nj [N].
      gamma: (gamma, gamma_1, gamma_2) of the suspension system (Eqs. 44-54).
      lifts: wheels lifted per track (n_j: the track carries nothing).
    """

    P: list
    raw: list
    PS: list
    alpha: list
    beta: list
    delta: list
    T: tuple
    pulls: tuple
    gamma: tuple
    lifts: tuple


def track_tensions(Tp: float, F: float) -> tuple[float, float]:
    """(T_1j, T_nj) [N] of a track with pretension Tp pulling with tractive force F (Eqs. 28-39):
    a track cannot push, so past Tp = |F|/2 the slack side carries nothing."""
    if Tp - F / 2 <= 0:
        return 0.0, F
    if Tp + F / 2 <= 0:
        return -F, 0.0
    return Tp - F / 2, Tp + F / 2


def normal_loads(vehicle: Vehicle, ax: float, ay: float, F: tuple[float, float], L_G: float = 0.0) -> Loads:
    """Shoe loads at body-frame acceleration (ax, ay) [m/s^2] with tractive forces F = (F_1, F_2)
    [N] (the previous step's, Decision 1); L_G [m] places the axis O1-O2 (the loads do not
    depend on it). Eq. 18: P = PS + alpha + beta + delta, then lift-off (Decision 2)."""
    m, g, H, Tp = vehicle.mass, vehicle.gravity, vehicle.cog_height, vehicle.pretension
    tracks = vehicle.tracks
    L1, L2 = -vehicle.right.y, vehicle.left.y
    B = L1 + L2
    n = [tr.n for tr in tracks]
    xw = [np.array(tr.wheel_x) for tr in tracks]

    PS = [np.full(n[0], m * g * L2 / (B * n[0])), np.full(n[1], m * g * L1 / (B * n[1]))]       # Eq. 19
    alpha = [np.full(n[0], m * ay * H / (n[0] * B)), np.full(n[1], -m * ay * H / (n[1] * B))]   # Eq. 23
    beta = []                                                                                    # Eqs. 24-27
    for j in range(2):
        xo = xw[j].mean()
        beta.append(-m * ax * H / (2 * np.sum((xw[j] - xo) ** 2)) * (xw[j] - xo))
    T = [track_tensions(Tp, F[j]) for j in range(2)]                                            # Eqs. 28-39
    pulls = [(T[j][0] * math.sin(math.radians(tr.approach_deg)),                                 # Eqs. 40-43
              T[j][1] * math.sin(math.radians(tr.departure_deg))) for j, tr in enumerate(tracks)]

    # Eqs. 44-54: Delta_ij = gamma L_ij + gamma_j, L_ij = L_G - xw_ij, from the three equations.
    L = [L_G - xw[0], L_G - xw[1]]
    (t11, tn1), (t12, tn2) = pulls
    M = np.array([[L[0].sum(), n[0], 0.0],
                  [L[1].sum(), 0.0, n[1]],
                  [np.sum(L[0] ** 2) + np.sum(L[1] ** 2), L[0].sum(), L[1].sum()]])
    rhs = np.array([m * g * L2 / B - PS[0].sum() + t11 + tn1,
                    m * g * L1 / B - PS[1].sum() + t12 + tn2,
                    m * g * L_G - np.sum(PS[0] * L[0]) - np.sum(PS[1] * L[1])
                    + t11 * L[0][0] + tn1 * L[0][-1] + t12 * L[1][0] + tn2 * L[1][-1]])
    gamma = np.linalg.solve(M, rhs)
    delta = []
    for j in range(2):
        d = gamma[0] * L[j] + gamma[1 + j]
        d[0] -= pulls[j][0]
        d[-1] -= pulls[j][1]
        delta.append(d)

    raw = [PS[j] + alpha[j] + beta[j] + delta[j] for j in range(2)]                            # Eq. 18
    P, lifts = lift_off(raw, xw)
    return Loads(P=P, raw=raw, PS=PS, alpha=alpha, beta=beta, delta=delta, T=(*T[0], *T[1]),
                 pulls=(*pulls[0], *pulls[1]), gamma=tuple(gamma), lifts=lifts)


def lift_off(raw: list, xw: list) -> tuple[list, tuple[int, int]]:
    """Section 8, Decision 2: a track whose total is <= 0 carries nothing and hands it to the
    other track; then per track, the active set of wheels down (``wheels_down``). Returns the
    loads (two arrays) and the wheels lifted per track."""
    raw = [np.array(r, dtype=float) for r in raw]
    totals = [r.sum() for r in raw]
    rolled = [False, False]
    for j, k in ((0, 1), (1, 0)):
        if totals[j] <= 0:
            raw[k] = raw[k] + totals[j] / len(raw[k])
            raw[j] = np.zeros_like(raw[j])
            rolled[j] = True
    P, lifts = [], []
    for j in range(2):
        if rolled[j]:
            P.append(raw[j])
            lifts.append(len(raw[j]))
            continue
        down, fitted = wheels_down(raw[j], xw[j])
        P.append(np.where(down, fitted, 0.0))
        lifts.append(int(len(down) - down.sum()))
    return P, tuple(lifts)


def redistribute(P: np.ndarray, xw: np.ndarray, down: np.ndarray) -> np.ndarray:
    """fit(A) of Decision 2: what the lifted wheels (not ``down``) would carry goes to the wheels
    down, keeping the track's total and, with two or more down, its pitch moment. Returns the
    fitted load of every wheel (down or not)."""
    up = ~down
    D, Dx = P[up].sum(), (P[up] * xw[up]).sum()
    if down.sum() == 1:
        return np.where(down, P.sum(), 0.0)
    xbar = xw[down].mean()
    c0 = D / down.sum()
    c1 = (Dx - D * xbar) / np.sum((xw[down] - xbar) ** 2)
    return P + c0 + c1 * (xw - xbar)


def wheels_down(P: np.ndarray, xw: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The active set A of Decision 2 for one track with loads P (Eq. 18) at wheel positions xw:
    start with every wheel down and change one wheel at a time (remove the most negative fitted
    load, else put back the lifted wheel with the largest positive virtual load), at most 2 n
    times. Returns (A as a boolean array, the fitted loads)."""
    down = np.ones(len(P), bool)
    for _ in range(2 * len(P)):
        fitted = redistribute(P, xw, down)
        if down.sum() == 1:
            break
        negative = np.flatnonzero(down & (fitted < 0))
        back = np.flatnonzero(~down & (fitted > 0))
        if len(negative):
            down[negative[np.argmin(fitted[negative])]] = False
        elif len(back):
            down[back[np.argmax(fitted[back])]] = True
        else:
            break
    return down, redistribute(P, xw, down)
