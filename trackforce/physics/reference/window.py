"""The track history and the contact window: MODEL.md section 5 (Eqs. 13-17), plainly.

The slip displacement of a cell needs a few *running signals* at the window start tau0 and now:

    A, B   paper model: running integrals of body-frame Vx, Vy [m]; material model: ground X, Y [m]
    psi    yaw [rad]
    S_j    track travel, the running integral of Vt_j [m]

integrated by the trapezoid rule over the time steps (Decision 5). Track j keeps a sample as a
*knot* when it has travelled delta_j since its last knot or dt_max has passed since it (the
package's discretisation: ``params.HISTORY_SPAN_KNOTS``, ``HISTORY_TIME_KNOTS``); between knots
every signal is taken as linear in time, except the material model's ground position, which
follows the arc of a hull at constant body-frame velocity. ``KnotRule(..., every_sample=True)``
keeps every sample instead (the plain discretisation the knots approximate).

Before the first step the vehicle has been in its initial state for ever (Decision 3), and no
window is longer than the horizon T_h = N dt (Decision 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

from ..params import HISTORY_SPAN_KNOTS, HISTORY_TIME_KNOTS, Options, Vehicle, history_samples

class Sample(NamedTuple):
    """The running signals at time t [s] (module docstring): A, B [m], psi [rad], S = (S_1, S_2) [m]."""

    t: float
    A: float
    B: float
    psi: float
    S: tuple[float, float]


TIME_TOL = 1e-6
"""Times within TIME_TOL dt count as equal (a simulator's time is a sum of steps)."""


@dataclass(frozen=True)
class KnotRule:
    """Which samples the history keeps, and for how long (Decisions 4-5).

    Attributes:
      dt: the time step [s].
      horizon: T_h = N dt [s], the longest window.
      delta: (delta_1, delta_2) [m], a knot each time track j has travelled this far.
      dt_max: [s], a knot at least this often.
      span: (L_1, L_2) = x_lead - x_trail of each track [m].
    """

    dt: float
    horizon: float
    delta: tuple[float, float]
    dt_max: float
    span: tuple[float, float]

    @classmethod
    def of(cls, vehicle: Vehicle, options: Options, dt: float, every_sample: bool = False) -> "KnotRule":
        """The package's rule for ``vehicle`` at time step dt [s] (or every sample a knot)."""
        n = history_samples(options.history, dt)
        span = tuple(lead - trail for lead, trail in (vehicle.contact_span(0), vehicle.contact_span(1)))
        if every_sample:
            return cls(dt, n * dt, (0.0, 0.0), 0.0, span)
        return cls(dt, n * dt, (span[0] / HISTORY_SPAN_KNOTS, span[1] / HISTORY_SPAN_KNOTS),
                   n * dt / HISTORY_TIME_KNOTS, span)

    def due(self, knot: Sample, sample: Sample, j: int) -> bool:
        """Whether ``sample`` is track j's next knot after ``knot``."""
        return (abs(sample.S[j] - knot.S[j]) >= self.delta[j]
                or sample.t - knot.t >= self.dt_max - TIME_TOL * self.dt)

    def steady_spacing(self, j: int, Vt: float) -> int:
        """Steps between two knots of track j at the constant track speed Vt [m/s]."""
        steps = max(1, math.ceil(self.dt_max / self.dt - TIME_TOL))
        if abs(Vt) * self.dt * steps > self.delta[j]:
            steps = max(1, math.ceil(self.delta[j] / (abs(Vt) * self.dt)))
        return steps


def steady_sample(slip: str, t0: float, tau: float, X: float, Y: float, psi: float, Vx: float, Vy: float,
                  omega: float, Vt: tuple[float, float]) -> Sample:
    """The signals at t0 + tau (tau <= 0) of the steady pre-history of Decision 3: body-frame
    (Vx, Vy) [m/s], omega [rad/s] and the track speeds Vt [m/s] held for ever, the hull at
    (X, Y, psi) at t0. The integrals are relative to t0 (only differences matter); the CoG runs
    on the circle (or line) this motion traces: integral_0^tau e(psi + omega s) ds =
    tau sinc(omega tau / 2) e(psi + omega tau / 2)."""
    if slip == "paper":
        A, B = Vx * tau, Vy * tau
    else:
        h = 0.5 * omega * tau
        sinc = 1.0 if abs(h) < 1e-8 else math.sin(h) / h
        c, s = math.cos(psi + h), math.sin(psi + h)
        A, B = X + tau * sinc * (c * Vx - s * Vy), Y + tau * sinc * (s * Vx + c * Vy)
    return Sample(t0 + tau, A, B, psi + omega * tau, (Vt[0] * tau, Vt[1] * tau))


def steady_knots(rule: KnotRule, slip: str, t0: float, X, Y, psi, Vx, Vy, omega, Vt) -> tuple[tuple[Sample, ...], ...]:
    """Each track's knots of the steady pre-history before t0 (Decision 3), oldest first, where
    the knot rule puts them at its constant speed: every ``steady_spacing`` steps back from t0,
    as far as the horizon t0 - T_h or the first knot more than a span (plus delta_j) of travel
    back (no window can start before it)."""
    n = round(rule.horizon / rule.dt)
    out = []
    for j in range(2):
        steps = rule.steady_spacing(j, Vt[j])
        count = 1
        while count * steps < n and abs(Vt[j]) * count * steps * rule.dt <= rule.span[j] + rule.delta[j]:
            count += 1
        out.append(tuple(steady_sample(slip, t0, -min(k * steps, n) * rule.dt, X, Y, psi, Vx, Vy, omega, Vt)
                         for k in range(count, 0, -1)))
    return tuple(out)


def next_sample(slip: str, last: Sample, last_velocity, t: float, X: float, Y: float, psi: float,
                velocity) -> Sample:
    """The signals at time t [s], one step after ``last``: trapezoid integrals of the body-frame
    (Vx, Vy) and the track speeds, velocity = (Vx, Vy, Vt_1, Vt_2) [m/s] now and
    ``last_velocity`` then; the material model's A, B are the ground position (X, Y) [m]."""
    h = 0.5 * (t - last.t)
    vx0, vy0, vt10, vt20 = last_velocity
    vx, vy, vt1, vt2 = velocity
    if slip == "paper":
        A, B = last.A + h * (vx0 + vx), last.B + h * (vy0 + vy)
    else:
        A, B = X, Y
    return Sample(t, A, B, psi, (last.S[0] + h * (vt10 + vt1), last.S[1] + h * (vt20 + vt2)))


def between(s0: Sample, s1: Sample, f: float, ground: bool) -> Sample:
    """The signals f of the way (clamped to [0, 1]) from s0 to s1: linear, except a ground
    position (``ground``: the material model's A, B), which follows the arc of a hull at constant
    body-frame velocity turning by dpsi: the chord turned by -(1 - f) dpsi/2 (to second order)."""
    f = min(max(f, 0.0), 1.0)
    dA, dB, dpsi = s1.A - s0.A, s1.B - s0.B, s1.psi - s0.psi
    c = -0.5 * f * (1.0 - f) * dpsi if ground else 0.0
    return Sample(s0.t + f * (s1.t - s0.t), s0.A + f * dA - c * dB, s0.B + f * dB + c * dA, s0.psi + f * dpsi,
                  (s0.S[0] + f * (s1.S[0] - s0.S[0]), s0.S[1] + f * (s1.S[1] - s0.S[1])))


def within_horizon(knots: tuple[Sample, ...], t: float, rule: KnotRule) -> tuple[Sample, ...]:
    """``knots`` without those no window at time t can start at: each knot whose successor is
    already at or before t - T_h (Decision 4). The first one kept is the horizon's."""
    cut = t - rule.horizon + TIME_TOL * rule.dt
    first = 0
    while first + 1 < len(knots) and knots[first + 1].t <= cut:
        first += 1
    return knots[first:]


def contact_window(knots: tuple[Sample, ...], now: Sample, j: int, a: float, b: float, horizon: float,
                   ground: bool) -> Sample:
    """The signals at tau0, the start of the contact window of a cell on track j whose distances
    to the ends of the contact span are a = x_lead - xc and b = xc - x_trail [m] (section 5).

    tau0 is the latest time at which the material now at xc was outside [x_trail, x_lead], i.e.
    S_j(t) - S_j(tau) > a or < -b: a plain backward scan over track j's ``knots`` (oldest first,
    ``within_horizon``) for the latest one beyond either threshold, then the crossing of the
    threshold by S_j, linear between it and the next knot (or ``now``). At constant Vt_j this is
    t - tau0 = a/Vt_j (Eq. 16) or b/|Vt_j| (Eq. 17). Without a crossing after t - T_h
    (``horizon`` [s]) the window starts at t - T_h (Decision 4), interpolated in time between
    the knots around it."""
    points = knots + (now,)
    s_now = now.S[j]
    for q in range(len(knots) - 1, -1, -1):
        s = knots[q].S[j]
        if s < s_now - a:                 # the material was ahead of x_lead
            threshold = s_now - a
        elif s > s_now + b:               # it was behind x_trail
            threshold = s_now + b
        else:
            continue
        start = between(points[q], points[q + 1], (threshold - s) / (points[q + 1].S[j] - s), ground)
        if start.t >= now.t - horizon:
            return start
        break
    t0, t1 = points[0].t, points[1].t
    f = (now.t - horizon - t0) / (t1 - t0) if t0 < now.t - horizon else 0.0
    return between(points[0], points[1], f, ground)
