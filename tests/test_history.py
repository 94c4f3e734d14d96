"""The knot history and contact windows (MODEL.md section 5): ``window.window_start`` against a
plain backward scan over the stored knots (exact) and the reference model's over every knot its
rule makes (``reference.KnotRule``, ``reference.contact_window``; nothing trimmed), the knot
rule, the horizon cap (Decision 4), the steady pre-history (Decision 3), a copied state
continuing bit-identically, and the size."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from trackforce.physics import reference as ref
from trackforce.physics.reference.window import steady_knots
from trackforce.physics import history as H
from trackforce.physics import window as W
from trackforce.physics import layout as L
from trackforce.physics import step as S
from trackforce.physics.layout import (COL_A, COL_B, COL_SIZE, COL_TRACK, COL_X, P_COL_ADR, P_COL_NUM, P_KNOT_CAP,
                                       P_KNOT_DS, P_KNOT_DT, P_NH)
from trackforce.physics.packing import pack
from trackforce.physics.params import HISTORY_SPAN_KNOTS, HISTORY_TIME_KNOTS, Options, history_knots, history_samples

DT = 0.01
T_H = 1.5          # 150 steps: at 2-4 m/s a track runs beyond its span (3.08 m) within the horizon


def columns(vehicle, par):
    """(track, a, b) of every column as packed, checked against MODEL.md section 5's distances
    a = x_lead - xc, b = xc - x_trail, one column per shoe and cell centre x holding ky cells."""
    cols = []
    for c in range(int(par[P_COL_NUM])):
        off = int(par[P_COL_ADR]) + COL_SIZE * c
        j, xc = int(par[off + COL_TRACK]), par[off + COL_X]
        lead, trail = vehicle.contact_span(j)
        assert par[off + COL_A] == pytest.approx(lead - xc, abs=1e-15)
        assert par[off + COL_B] == pytest.approx(xc - trail, abs=1e-15)
        cols.append((j, par[off + COL_A], par[off + COL_B]))
    ky = vehicle.cells[1]
    cells = ref.cells(vehicle)
    want = sorted((int(j), round(float(x), 12)) for j, x in zip(cells.track, cells.xc))
    got = sorted((int(par[int(par[P_COL_ADR]) + COL_SIZE * c + COL_TRACK]),
                  round(par[int(par[P_COL_ADR]) + COL_SIZE * c + COL_X], 12))
                 for c in range(int(par[P_COL_NUM])) for _ in range(ky))
    assert got == want
    return cols


class Driver:
    """Steps ``history.sync`` with given signals and keeps the independent (test-side) record of
    every step's time and travel, steady pre-history included, and the reference model's knots
    of that record (``ref_knots``: every knot its rule makes, nothing trimmed; the travels only)."""

    def __init__(self, vehicle, terrain, slip="paper", dt=DT, T_h=T_H, capacity=None):
        self.vehicle = vehicle
        self.slip = slip
        options = Options(slip=slip, slip_speed_eps=0.01, history=T_h)
        self.rule = ref.KnotRule.of(vehicle, options, dt)
        self.par = pack(vehicle, terrain, options, dt)
        if capacity is not None:
            self.par[P_KNOT_CAP] = capacity
        self.st, self.dq = H.new_state(self.par)
        self.head = np.empty(L.NSIG)
        self.dt = dt
        self.N = int(self.par[P_NH])
        self.H = self.N * dt
        self.cols = columns(vehicle, self.par)
        self.n = -1
        self.t, self.S = [], [[], []]

    def step(self, vt1, vt2, x=0.0, y=0.0, psi=0.0, vx=0.0, vy=0.0, om=0.0):
        self.n += 1
        t = self.n * self.dt
        code = H.sync(self.par, self.st, self.head, t, x, y, psi, vx, vy, om, vt1, vt2)
        if self.n == 0:
            assert code == H.SYNC_REBUILT
            self.t = [-a * self.dt for a in range(self.N, 0, -1)] + [0.0]
            self.S = [[v * tau for tau in self.t] for v in (vt1, vt2)]
            self.ref_knots = [list(k) for k in steady_knots(self.rule, "paper", 0.0, 0, 0, 0, 0, 0, 0, (vt1, vt2))]
        else:
            assert code == H.SYNC_ADVANCED
            last = self.sample(-1)                      # the step before is over: a knot if the rule says so
            for j in range(2):
                if self.rule.due(self.ref_knots[j][-1], last, j):
                    self.ref_knots[j].append(last)
            self.t.append(t)
            for j, v in enumerate((vt1, vt2)):
                self.S[j].append(self.S[j][-1] + 0.5 * self.dt * (self.vt[j] + v))
        self.vt = (vt1, vt2)
        return t

    def sample(self, k):
        """Step k of the record as a reference sample (time and travels; no other signal)."""
        return ref.Sample(self.t[k], 0.0, 0.0, 0.0, (self.S[0][k], self.S[1][k]))

    def ref_window(self, j, a, b):
        """tau0 of a cell of track j by the reference's contact_window over every knot of the record."""
        now = self.sample(-1)
        knots = ref.within_horizon(tuple(self.ref_knots[j]), now.t, self.rule)
        return ref.contact_window(knots, now, j, a, b, self.rule.horizon, False).t

    def knots(self, j, st=None):
        """Track j's stored knots, oldest first: (times, travels, rows of (t, S, A, B, psi))."""
        st = self.st if st is None else st
        m, kb = int(self.par[P_KNOT_CAP]), L.S_HEADER + j * L.KNOT_SIZE * int(self.par[P_KNOT_CAP])
        lo, num = int(st[L.S_KNOT_LO + j]), int(st[L.S_KNOT_NUM + j])
        rows = np.array([st[kb + L.KNOT_SIZE * ((lo + i) % m):][:L.KNOT_SIZE] for i in range(num)])
        return rows[:, L.K_T], rows[:, L.K_S], rows

    def kernel_windows(self, st=None, dq=None):
        """Window starts (tau0, signals) of every column, by window_start and by the stage
        contact_window (into its place in diag), which must agree exactly."""
        st = self.st if st is None else st
        dq = self.dq if dq is None else dq
        diag = np.full(L.diag_size(self.par), np.nan)
        W.contact_window(self.par, st, dq.copy(), self.head, diag)
        every = diag[L.window_adr(self.par, 0):]
        taus, starts = [], []
        for col in range(len(self.cols)):
            out = np.zeros(L.NSIG)
            taus.append(W.window_start(self.par, st, dq, self.head, col, out))
            starts.append(out)
        for col, (j, _, _) in enumerate(self.cols):
            keep = [L.SIG_A, L.SIG_B, L.SIG_PSI, L.SIG_S1 + j]
            np.testing.assert_array_equal(every[L.NSIG * col:][:L.NSIG][keep], starts[col][keep])
        return np.array(taus), np.array(starts)


def stored_scan(drv, j, a, b):
    """The plain backward scan over track j's stored knots and the head, in the kernel's
    arithmetic: (tau0, signals at tau0 as (A, B, psi, S_j), the knot it starts after)."""
    t_k, s_k, rows = drv.knots(j)
    t = drv.n * drv.dt
    head = np.array([t, drv.head[L.SIG_S1 + j], drv.head[L.SIG_A], drv.head[L.SIG_B], drv.head[L.SIG_PSI]])
    pts = np.vstack([rows, head])
    s_now = head[L.K_S]
    for q in range(len(rows) - 1, -1, -1):
        thr = s_now - a if s_k[q] < s_now - a else (s_now + b if s_k[q] > s_now + b else None)
        if thr is None:
            continue
        f = min(max((thr - s_k[q]) / (pts[q + 1, L.K_S] - s_k[q]), 0.0), 1.0)
        tau = t_k[q] + f * (pts[q + 1, L.K_T] - t_k[q])
        if tau >= t - drv.H:
            return tau, between(drv, pts[q], pts[q + 1], f), q
        break
    f = 0.0                                  # the cap: t - T_h, or the oldest knot kept
    if t_k[0] < t - drv.H:
        f = (t - drv.H - t_k[0]) / (pts[1, L.K_T] - t_k[0])
    return t_k[0] + f * (pts[1, L.K_T] - t_k[0]), between(drv, pts[0], pts[1], f), -1


def between(drv, p0, p1, f):
    """Knot fields f of the way from p0 to p1: linear, except the material model's ground
    position, on the arc of a constant body-frame velocity (history._interpolate's rule)."""
    d = p1 - p0
    out = p0 + f * d
    if drv.slip == "material":
        c = -0.5 * f * (1.0 - f) * d[L.K_PSI]
        out[L.K_A] = p0[L.K_A] + f * d[L.K_A] - c * d[L.K_B]
        out[L.K_B] = p0[L.K_B] + f * d[L.K_B] + c * d[L.K_A]
    return out


def check_against_reference(drv, everything=True):
    """Every column's window: exactly the scan over the stored knots; and (``everything``), to
    rounding, the reference's over every knot the rule makes (nothing trimmed) on the test's own record."""
    taus, starts = drv.kernel_windows()
    for j in range(2 if everything else 0):
        t_k, s_k, _ = drv.knots(j)
        # the stored knots are the newest of the rule's (the trimmed ones are older)
        kept = drv.ref_knots[j][len(drv.ref_knots[j]) - len(t_k):]
        np.testing.assert_array_equal(t_k, [k.t for k in kept])
        np.testing.assert_allclose(s_k, [k.S[j] for k in kept], rtol=0, atol=1e-12)
    for col, (j, a, b) in enumerate(drv.cols):
        tau, want, _ = stored_scan(drv, j, a, b)
        assert taus[col] == tau, (drv.n, col)
        np.testing.assert_array_equal(starts[col][[L.SIG_A, L.SIG_B, L.SIG_PSI, L.SIG_S1 + j]], want[[2, 3, 4, 1]])
        if everything and int(drv.par[P_KNOT_CAP]) >= drv.N + 2:   # nothing dropped for room
            assert taus[col] == pytest.approx(drv.ref_window(j, a, b), abs=1e-9), (drv.n, col)
    return taus


def check_fast_path(drv):
    """The fast path alone, with the hints as the last step left them, against the plain scan
    over the stored knots: where it answers, it names the latest knot below S_j(t) - a (above
    S_j(t) + b), on either side of every column. Returns (the sides it answered, the sides with
    a knot beyond the threshold); the search answers the others (``check_against_naive``)."""
    m = int(drv.par[P_KNOT_CAP])
    stored = [drv.knots(j)[1] for j in range(2)]
    out = np.empty(2, np.int64)
    answered = beyond_any = 0
    for col, (j, a, b) in enumerate(drv.cols):
        W.fast_path_knots(drv.par, drv.st, drv.dq, drv.head, col, out)
        s_now = drv.head[L.SIG_S1 + j]
        for side, beyond in enumerate((stored[j] < s_now - a, stored[j] > s_now + b)):
            beyond_any += bool(beyond.any())
            if out[side] >= 0:
                latest = np.flatnonzero(beyond)[-1]
                assert out[side] == (int(drv.st[L.S_KNOT_LO + j]) + latest) % m, (drv.n, col, side)
                answered += 1
    return answered, beyond_any


def piecewise(segments, n):
    """Track-speed samples from (value, length) segments, linear ramps of 3 steps between them."""
    out = []
    prev = segments[0][0]
    for v, length in segments:
        for r in range(length):
            w = min(1.0, (r + 1) / 3.0)
            out.append(prev + w * (v - prev))
        prev = v
    out += [prev] * max(0, n - len(out))
    return np.array(out[:n])


def run_profile(vehicle, terrain, slip, v1, v2, seed, capacity=None):
    rng = np.random.default_rng(seed)
    drv = Driver(vehicle, terrain, slip, capacity=capacity)
    x = y = psi = 0.0
    for n in range(len(v1)):
        vx, vy, om = rng.normal(0, 2), rng.normal(0, 0.3), rng.normal(0, 0.3)
        drv.step(float(v1[n]), float(v2[n]), x, y, psi, vx, vy, om)
        check_fast_path(drv)
        x += drv.dt * (math.cos(psi) * vx - math.sin(psi) * vy)
        y += drv.dt * (math.sin(psi) * vx + math.cos(psi) * vy)
        psi += drv.dt * om
        check_against_reference(drv, everything=n % 4 == 0)
        if n % 37 == 5:
            # the hints only speed the search up: any contents give the same windows
            la, sa = drv.kernel_windows()
            lb, sb = drv.kernel_windows(dq=rng.integers(-5, 10_000, drv.dq.size).astype(np.int32))
            np.testing.assert_array_equal(la, lb)
            np.testing.assert_array_equal(sa, sb)
    return drv


PROFILES = {
    # name: (right segments, left segments) as (speed m/s, steps)
    "reversal": ([(2.0, 45), (-1.5, 80), (0.0, 15), (3.0, 50), (-0.5, 10)],
                 [(-1.0, 25), (1.0, 75), (-2.0, 70), (0.0, 20), (1.2, 10)]),
    "standstill-longer-than-horizon": ([(1.0, 20), (0.0, 160), (0.8, 20)], [(0.0, 170), (0.5, 30)]),
    "creep": ([(0.004, 100), (-0.003, 100)], [(0.02, 75), (-0.01, 50), (0.0, 25), (0.001, 50)]),
    "oscillation": ([(1.0, 5), (-1.0, 5)] * 20, [(0.3, 7), (-0.35, 7)] * 14 + [(0.0, 4)]),
    "acceleration": ([(0.2 + 0.02 * k, 1) for k in range(200)], [(-0.1 - 0.024 * k, 1) for k in range(200)]),
}


@pytest.mark.parametrize("slip", ["paper", "material"])
@pytest.mark.parametrize("name", list(PROFILES))
def test_window_start_matches_backward_scan(paper_vehicle, paper_terrain, slip, name):
    r, l = PROFILES[name]
    n = 200
    drv = run_profile(paper_vehicle, paper_terrain, slip, piecewise(r, n), piecewise(l, n), seed=len(name))
    if name == "acceleration":    # the span trim was exercised: knots within the horizon were dropped
        for j in range(2):
            assert drv.t[-1] - drv.knots(j)[0][0] < drv.H - 10 * DT


@pytest.mark.parametrize("dt", [DT, 1e-3])
def test_fast_path_answers_steady_travel(paper_vehicle, paper_terrain, dt):
    """In steady travel (one track forwards, one backwards, a knot every step or every few) the
    fast path answers every column side with a knot beyond its threshold on every step once the
    hints are set (the other sides' windows are the horizon), and names the same knot as the
    plain scan (``check_fast_path``)."""
    drv = Driver(paper_vehicle, paper_terrain, dt=dt)
    for n in range(60):
        drv.step(2.5, -1.5)
        answered, beyond = check_fast_path(drv)
        assert beyond >= len(drv.cols) // 2
        if n >= 2:
            assert answered == beyond, n
        check_against_reference(drv, everything=False)


def test_full_ring_caps_at_its_oldest_knot(paper_vehicle, paper_terrain):
    """Back and forth for longer than the ring holds (capacity 40 here): the oldest knot goes, and
    the windows that would reach further start at the oldest knot kept (the scan over the
    stored knots still agrees exactly)."""
    r = [(3.0, 4), (-3.0, 4)] * 30
    n = 200
    drv = run_profile(paper_vehicle, paper_terrain, "paper", piecewise(r, n), piecewise(r, n), seed=3, capacity=40)
    assert int(drv.st[L.S_KNOT_NUM]) == 40
    taus, _ = drv.kernel_windows()
    oldest = drv.knots(0)[0][0]
    assert np.any(taus == oldest) and oldest > drv.t[-1] - drv.H


segment = st.tuples(st.one_of(st.floats(-4.0, 4.0), st.just(0.0), st.floats(-0.01, 0.01)), st.integers(1, 80))


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(r=st.lists(segment, min_size=1, max_size=8), l=st.lists(segment, min_size=1, max_size=8),
       seed=st.integers(0, 1000))
def test_window_start_random_histories(paper_vehicle, paper_terrain, r, l, seed):
    n = 120
    run_profile(paper_vehicle, paper_terrain, "paper", piecewise(r, n), piecewise(l, n), seed)


def test_knot_rule(paper_vehicle, paper_terrain):
    """Each knot after the first has travelled delta_j from the one before or is dt_max later, and
    each committed step between two knots met neither condition (MODEL.md section 5, Decision 5)."""
    v = piecewise([(0.0, 50), (0.05, 100), (2.0, 100), (-0.7, 100)], 350)
    drv = Driver(paper_vehicle, paper_terrain)
    for n in range(len(v)):
        drv.step(float(v[n]), -float(v[n]))
    delta, dt_max = drv.par[P_KNOT_DS], drv.par[P_KNOT_DT]
    assert delta == pytest.approx(3.082 / HISTORY_SPAN_KNOTS, abs=1e-12)
    assert dt_max == pytest.approx(T_H / HISTORY_TIME_KNOTS, abs=1e-12)
    t_k, s_k, _ = drv.knots(0)
    steps = {round(t / DT): (t, s) for t, s in zip(drv.t, drv.S[0])}
    kinds = set()
    for (t0, s0), (t1, s1) in zip(zip(t_k, s_k), zip(t_k[1:], s_k[1:])):
        if t1 <= 0.0:
            continue                                  # the pre-history's knots: steady spacing
        moved = abs(s1 - s0) >= delta
        assert moved or t1 - t0 >= dt_max - ref.TIME_TOL * DT
        kinds.add(moved)
        for k in range(round(t0 / DT) + 1, round(t1 / DT)):
            t, s = steps[k]
            assert abs(s - s0) < delta and t - t0 < dt_max - ref.TIME_TOL * DT
    assert kinds == {True, False}                     # both rules made knots


def test_window_at_constant_speed_is_eqs_16_17(paper_vehicle, paper_terrain):
    """Vt > 0: t - tau0 = (x_lead - xc)/Vt (Eq. 16); Vt < 0: (xc - x_trail)/|Vt| (Eq. 17)."""
    drv = Driver(paper_vehicle, paper_terrain, T_h=30.0)
    for _ in range(5):
        drv.step(2.5, -1.5)
    taus, _ = drv.kernel_windows()
    for col, (j, a, b) in enumerate(drv.cols):
        want = a / 2.5 if j == 0 else b / 1.5
        assert drv.n * DT - taus[col] == pytest.approx(want, rel=1e-12)


def test_horizon_cap_standstill_from_start(paper_vehicle, paper_terrain):
    """Vt = 0 for ever (pre-history included): every window is the horizon T_h, its start
    interpolated between the sparse knots in time (dt_max apart)."""
    drv = Driver(paper_vehicle, paper_terrain, slip="material")
    for n in range(int(2.5 * drv.N)):
        drv.step(0.0, 0.0, x=0.3 * n * DT, psi=0.1 * n * DT)
        taus, starts = drv.kernel_windows()
        np.testing.assert_allclose(drv.n * DT - taus, drv.H, rtol=0, atol=1e-12)
        np.testing.assert_allclose(starts[:, L.SIG_A], 0.3 * (drv.n * DT - drv.H) * (drv.n * DT > drv.H), atol=1e-12)
    assert int(drv.st[L.S_KNOT_NUM]) <= HISTORY_TIME_KNOTS + 2
    assert drv.knots(0)[0][0] <= drv.n * DT - drv.H < drv.knots(0)[0][1]


def test_horizon_cap_after_stopping(paper_vehicle, paper_terrain):
    """Drive, then stop for longer than T_h: the material under a cell stays, so its window ages
    one step per step, until the horizon caps it at T_h."""
    drv = Driver(paper_vehicle, paper_terrain, T_h=0.6)
    for _ in range(20):
        drv.step(1.0, -1.0)
    drv.step(0.0, 0.0)
    first = drv.n * DT - check_against_reference(drv)
    assert np.any(first < 0.5 * drv.H) and np.any(np.isclose(first, drv.H, rtol=0, atol=1e-12))
    for k in range(2, 2 * drv.N, 7):
        for _ in range(7 if k > 2 else 1):
            drv.step(0.0, 0.0)
        lens = drv.n * DT - check_against_reference(drv)
        np.testing.assert_allclose(lens, np.minimum(first + (drv.n - 20) * DT, drv.H), rtol=0, atol=1e-9)


def test_rebuild_agrees_with_a_run_in_steady_motion(paper_vehicle, paper_terrain):
    """A history rebuilt in steady motion (Decision 3) sees the same windows and slip signals as
    one that has been in that motion for longer than the horizon."""
    vx, om, vt1, vt2 = 3.0, 0.2, 3.3, 2.6
    def pose(t):
        return 0.0, 0.0, om * t
    long_run = Driver(paper_vehicle, paper_terrain, slip="paper")
    for n in range(long_run.N + 80):
        long_run.step(vt1, vt2, *pose(n * DT), vx=vx, om=om)
    t_end = long_run.n * DT
    fresh = Driver(paper_vehicle, paper_terrain, slip="paper")
    fresh.n = long_run.n - 1
    H.rebuild(fresh.par, fresh.st, t_end, *pose(t_end), vx, 0.0, om, vt1, vt2)
    fresh.head[:] = fresh.st[L.S_HEAD:L.S_HEAD + L.NSIG]
    ta, sa = long_run.kernel_windows()
    tb, sb = fresh.kernel_windows()
    np.testing.assert_allclose(ta, tb, rtol=0, atol=1e-9)
    for col, (j, _, _) in enumerate(long_run.cols):
        for k in (L.SIG_A, L.SIG_B, L.SIG_PSI, L.SIG_S1 + j):   # what the slip displacement uses
            assert long_run.head[k] - sa[col, k] == pytest.approx(fresh.head[k] - sb[col, k], abs=1e-9)


def test_same_instant_again_does_not_advance(paper_vehicle, paper_terrain):
    drv = Driver(paper_vehicle, paper_terrain)
    for _ in range(10):
        drv.step(1.0, 2.0)
    st0 = drv.st.copy()
    t = drv.n * drv.dt
    head = np.empty(L.NSIG)
    code = H.sync(drv.par, drv.st, head, t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0)
    assert code == H.SYNC_SAME
    np.testing.assert_array_equal(drv.st, st0)
    np.testing.assert_array_equal(head, drv.head)
    # a different track speed at the same instant only changes the head
    code = H.sync(drv.par, drv.st, head, t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 2.0)
    assert code == H.SYNC_SAME
    np.testing.assert_array_equal(drv.st[L.S_HEADER:], st0[L.S_HEADER:])
    assert head[L.SIG_S1] == pytest.approx(drv.head[L.SIG_S1] + 0.5 * DT * 2.0)
    # an RK4 stage in between stores nothing
    code = H.sync(drv.par, drv.st, head, t + 0.5 * DT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0)
    assert code == H.SYNC_INTERMEDIATE
    np.testing.assert_array_equal(drv.st[L.S_HEADER:], st0[L.S_HEADER:])
    # a jump rebuilds
    code = H.sync(drv.par, drv.st, head, t + 5 * DT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0)
    assert code == H.SYNC_REBUILT


def test_copied_state_continues_bit_identically(paper_vehicle, paper_terrain):
    """The whole model (step.evaluate) in an Euler loop: the state copied at step k (with fresh,
    empty search hints) continues exactly as the run itself."""
    par = pack(paper_vehicle, paper_terrain, Options(slip="material", history=2.0), 2e-3)
    m, iz = paper_vehicle.mass, paper_vehicle.yaw_inertia

    def run(st, dq, state, n0, n1):
        x, y, psi, vxw, vyw, om = state
        diag = np.zeros(L.diag_size(par))
        rows = []
        for n in range(n0, n1):
            t = n * 2e-3
            vt1, vt2 = 4.0 * math.sin(0.7 * t) + 1.0, 3.0 - 2.0 * t
            S.evaluate(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, vt1, vt2)
            vxw += 2e-3 * diag[L.G_FX] / m
            vyw += 2e-3 * diag[L.G_FY] / m
            om += 2e-3 * diag[L.G_MZ] / iz
            x, y, psi = x + 2e-3 * vxw, y + 2e-3 * vyw, psi + 2e-3 * om
            rows.append(diag.copy())
        return np.array(rows), (x, y, psi, vxw, vyw, om)

    st, dq = H.new_state(par)
    _, mid = run(st, dq, (0.0, 0.0, 0.3, 1.0, 0.0, 0.0), 0, 1500)
    st2, dq2 = st.copy(), np.zeros_like(dq)
    a, end_a = run(st, dq, mid, 1500, 2500)
    b, end_b = run(st2, dq2, mid, 1500, 2500)
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(st, st2)
    assert end_a == end_b


def test_state_size_from_the_layout():
    """<= 64 kB of state per vehicle at T_h = 30 s and dt = 1 ms (the goal of the engine plugin),
    never above 256 kB; layout.state_doubles is the layout's size."""
    knots = history_knots(30.0, 1e-3)
    size = L.S_HEADER + 2 * L.KNOT_SIZE * knots + L.DEQUES * knots
    assert 8 * size <= 65536
    assert L.state_doubles(knots) == size
    for dt in (1e-4, 1e-3, 2e-3, 0.01, 0.1):
        for T_h in (0.05, 1.0, 30.0, 3600.0):
            assert 8 * L.state_doubles(history_knots(T_h, dt)) <= 256 * 1024
            assert history_knots(T_h, dt) <= history_samples(T_h, dt) + 2


def test_state_size_matches_the_arrays(paper_vehicle, paper_terrain):
    par = pack(paper_vehicle, paper_terrain, Options(history=30.0), 1e-3)
    st, dq = H.new_state(par)
    assert st.size == H.state_size(par) == L.state_doubles(history_knots(30.0, 1e-3))
    assert dq.size == H.cache_size(par) == 2 * int(par[P_COL_NUM])
    # the blocks tile the state: the last deque ends where the state does
    m = int(par[P_KNOT_CAP])
    assert L.S_HEADER + 2 * L.KNOT_SIZE * m + L.DEQUES * m == st.size
