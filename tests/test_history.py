"""Contact windows (MODEL.md section 5): ``history.window_start`` against a plain backward scan
(``naive.naive_window_start``) over the same samples, the horizon cap (Decision 4), and the deque
cache rebuilt from the state."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from naive import naive_cells, naive_window_start
from trackforce.physics import history as H
from trackforce.physics.params import (COL_A, COL_B, COL_STRIDE, COL_TRACK, COL_X, P_NCOL, P_NH, P_OFF_COL,
                                       Options, pack)

DT = 0.01
T_H = 0.6          # 60 samples: the ring wraps many times in a test


def columns(vehicle, par):
    """(track, xc, a, b) of every column, from MODEL.md (not the packed layout), in the packed
    column order; checks the packed values on the way."""
    cols = []
    for c in range(int(par[P_NCOL])):
        off = int(par[P_OFF_COL]) + COL_STRIDE * c
        j, xc = int(par[off + COL_TRACK]), par[off + COL_X]
        tr = vehicle.tracks[j]
        a = tr.wheel_x[0] + vehicle.shoe_length / 2 - xc
        b = xc - (tr.wheel_x[-1] - vehicle.shoe_length / 2)
        assert par[off + COL_A] == pytest.approx(a, abs=1e-15)
        assert par[off + COL_B] == pytest.approx(b, abs=1e-15)
        cols.append((j, xc, a, b))
    # a column per shoe and cell centre x of MODEL.md section 3, holding its ky cells
    ky = vehicle.cells[1]
    want = sorted((c["j"], round(c["xc"], 12)) for c in naive_cells(vehicle))
    assert sorted((j, round(x, 12)) for j, x, _, _ in cols for _ in range(ky)) == want
    return cols


class Driver:
    """Steps ``history.sync`` with given signals and keeps the independent (test-side) record."""

    def __init__(self, vehicle, terrain, slip="paper", dt=DT, T_h=T_H):
        self.vehicle = vehicle
        self.par = pack(vehicle, terrain, Options(slip=slip, slip_speed_eps=0.01, history=T_h), dt)
        self.st, self.dq = H.new_state(self.par)
        self.head = np.empty(H.NSIG)
        self.dt = dt
        self.c = int(self.par[P_NH])
        self.T_h = self.c * dt
        self.cols = columns(vehicle, self.par)
        self.n = -1
        self.S = None            # test-side track travel samples (trapezoid), oldest first
        self.t = None

    def step(self, vt1, vt2, x=0.0, y=0.0, psi=0.0, vx=0.0, vy=0.0, om=0.0, epoch=7):
        self.n += 1
        t = self.n * self.dt
        code = H.sync(self.par, self.st, self.dq, self.head, t, x, y, psi, vx, vy, om, vt1, vt2, epoch)
        if self.n == 0:
            assert code == H.SYNC_REBUILT
            taus = -self.dt * np.arange(self.c, -1, -1)
            self.t = list(taus)
            self.S = [list(vt1 * taus), list(vt2 * taus)]
            self.vt = (vt1, vt2)
        else:
            assert code == H.SYNC_ADVANCED
            self.t.append(t)
            for j, v in enumerate((vt1, vt2)):
                self.S[j].append(self.S[j][-1] + 0.5 * self.dt * (self.vt[j] + v))
            self.vt = (vt1, vt2)
        return t

    def ring(self):
        """The kernel's committed samples in time order (oldest first) plus the head: (c+1, NSIG)."""
        newest = int(self.st[H.S_NEWEST])
        rows = [self.st[H.S_RING + ((newest - a) % self.c) * H.NSIG: H.S_RING + ((newest - a) % self.c + 1) * H.NSIG]
                for a in range(self.c - 1, -1, -1)]
        return np.vstack(rows + [self.head])

    def kernel_windows(self, st=None, dq=None):
        st = self.st if st is None else st
        dq = self.dq if dq is None else dq
        # every column at once (what the kernel uses: track-level reads shared), on a copy of
        # the cache since both update the columns' hints; it must agree exactly
        every = np.empty(H.NSIG * len(self.cols))
        H.window_starts(self.par, st, dq.copy(), self.head, every, 0)
        out = np.empty(H.NSIG)
        lens, starts = [], []
        for col in range(len(self.cols)):
            lens.append(H.window_start(self.par, st, dq, self.head, col, out))
            starts.append(out.copy())
        np.testing.assert_array_equal(every.reshape(len(self.cols), H.NSIG), np.array(starts))
        return np.array(lens), np.array(starts)


def check_against_naive(drv: Driver):
    t = drv.n * drv.dt
    ring = drv.ring()
    times = t - drv.dt * np.arange(drv.c, -1, -1)
    # the kernel's stored travel is the trapezoid of the inputs (test-side record)
    for j in range(2):
        np.testing.assert_allclose(ring[:, H.SIG_S1 + j], drv.S[j][-(drv.c + 1):], rtol=1e-12, atol=1e-12)
    lens, starts = drv.kernel_windows()
    for col, (j, xc, a, b) in enumerate(drv.cols):
        S = ring[:, H.SIG_S1 + j]
        tau0, k, f, capped = naive_window_start(S, times, S[-1], a, b, drv.T_h)
        assert lens[col] == pytest.approx(t - tau0, abs=1e-9), (drv.n, col)
        want = ring[k] + f * (ring[k + 1] - ring[k])
        np.testing.assert_allclose(starts[col], want, rtol=1e-12, atol=1e-12)
        if capped:
            assert lens[col] == pytest.approx(drv.T_h, abs=1e-12)
        else:
            s0 = starts[col][H.SIG_S1 + j]
            thr = S[-1] - a if S[k] < S[-1] - a else S[-1] + b
            assert s0 == pytest.approx(thr, abs=1e-12)
            # nothing later than tau0 is outside the contact span
            later = S[k + 1:]
            assert np.all(S[-1] - later <= a + 1e-12) and np.all(later - S[-1] <= b + 1e-12)
        # also the naive scan on the test's own trapezoid record
        tau0b, _, _, _ = naive_window_start(np.array(drv.S[j]), np.array(drv.t), drv.S[j][-1], a, b, drv.T_h)
        assert lens[col] == pytest.approx(t - tau0b, abs=1e-9)
    return lens


def check_fall_markers(drv: Driver, dq=None):
    """The fast path's per-track marker (D_DEC): no fall of S_j in the ring after the marked
    sample, which itself fell (unless it is the oldest, whose predecessor is gone); -1 only if
    the ring has no fall at all."""
    dq = drv.dq if dq is None else dq
    ring = drv.ring()[:-1]                          # committed samples, oldest first
    newest = int(drv.st[H.S_NEWEST])
    for j in range(2):
        S = ring[:, H.SIG_S1 + j]
        falls = np.nonzero(S[1:] < S[:-1])[0] + 1   # rows that fell relative to the row before
        mark = int(dq[H.D_DEC + j])
        if mark < 0:
            assert falls.size == 0, (drv.n, j)
            continue
        row = drv.c - 1 - (newest - mark) % drv.c   # the marked sample's row (age order)
        assert falls.size == 0 or falls[-1] <= row, (drv.n, j)
        assert row == 0 or S[row] < S[row - 1], (drv.n, j)


def deque_items(par, dq, d):
    """Ring positions held by deque d (0: min S1, 1: max S1, 2: min S2, 3: max S2), front first."""
    c = int(par[P_NH])
    base = H.D_HINT + H.HINTS * int(par[P_NCOL]) + d * c
    lo, size = int(dq[H.D_LO + d]), int(dq[H.D_SIZE + d])
    return [int(dq[base + (lo + i) % c]) for i in range(size)]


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


def run_profile(vehicle, terrain, slip, v1, v2, seed):
    rng = np.random.default_rng(seed)
    drv = Driver(vehicle, terrain, slip)
    x = y = psi = 0.0
    cache_checks = 0
    for n in range(len(v1)):
        vx, vy, om = rng.normal(0, 2), rng.normal(0, 0.3), rng.normal(0, 0.3)
        drv.step(float(v1[n]), float(v2[n]), x, y, psi, vx, vy, om)
        x += drv.dt * (math.cos(psi) * vx - math.sin(psi) * vy)
        y += drv.dt * (math.sin(psi) * vx + math.cos(psi) * vy)
        psi += drv.dt * om
        check_against_naive(drv)
        check_fall_markers(drv)
        if n % 17 == 5:
            # The cache rebuilt from a copy of the state answers exactly as the live one.
            st2 = drv.st.copy()
            dq2 = np.zeros_like(drv.dq)
            H.rebuild_cache(drv.par, st2, dq2)
            la, sa = drv.kernel_windows()
            lb, sb = drv.kernel_windows(st2, dq2)
            np.testing.assert_array_equal(la, lb)
            np.testing.assert_array_equal(sa, sb)
            for d in range(4):       # same deques, element by element (their front slot may differ)
                assert deque_items(drv.par, dq2, d) == deque_items(drv.par, drv.dq, d)
            check_fall_markers(drv, dq2)
            # ensure_cache notices a foreign cache (epoch mismatch) and rebuilds it
            dq3 = np.zeros_like(drv.dq)
            dq3[H.D_EPOCH] = 123456
            st3 = drv.st.copy()
            H.ensure_cache(drv.par, st3, dq3, 99)
            assert st3[H.S_EPOCH] == 99 and dq3[H.D_EPOCH] == 99
            lc, sc = drv.kernel_windows(st3, dq3)
            np.testing.assert_array_equal(la, lc)
            np.testing.assert_array_equal(sa, sc)
            cache_checks += 1
    assert cache_checks > 0
    return drv


PROFILES = {
    # name: (right segments, left segments) as (speed m/s, steps)
    "reversal": ([(2.0, 40), (-1.5, 60), (0.0, 30), (3.0, 40), (-0.5, 70)],
                 [(-1.0, 50), (1.0, 50), (-2.0, 40), (0.0, 90), (1.2, 40)]),
    "standstill-longer-than-horizon": ([(1.0, 30), (0.0, 90), (0.8, 40), (0.0, 10), (-0.3, 100)],
                                       [(0.0, 120), (0.5, 40), (-0.5, 40), (0.0, 70)]),
    "creep": ([(0.004, 150), (-0.003, 150)], [(0.02, 100), (-0.01, 50), (0.0, 50), (0.001, 100)]),
    "oscillation": ([(1.0, 5), (-1.0, 5)] * 30, [(0.3, 7), (-0.35, 7)] * 21 + [(0.0, 6)]),
}


@pytest.mark.parametrize("slip", ["paper", "material"])
@pytest.mark.parametrize("name", list(PROFILES))
def test_window_start_matches_backward_scan(paper_vehicle, paper_terrain, slip, name):
    r, l = PROFILES[name]
    n = 300
    run_profile(paper_vehicle, paper_terrain, slip, piecewise(r, n), piecewise(l, n), seed=len(name))


segment = st.tuples(st.one_of(st.floats(-4.0, 4.0), st.just(0.0), st.floats(-0.01, 0.01)), st.integers(1, 80))


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(r=st.lists(segment, min_size=1, max_size=8), l=st.lists(segment, min_size=1, max_size=8),
       seed=st.integers(0, 1000))
def test_window_start_random_histories(paper_vehicle, paper_terrain, r, l, seed):
    n = 200
    run_profile(paper_vehicle, paper_terrain, "paper", piecewise(r, n), piecewise(l, n), seed)


def test_window_at_constant_speed_is_eqs_16_17(paper_vehicle, paper_terrain):
    """Vt > 0: t - tau0 = (x_lead - xc)/Vt (Eq. 16); Vt < 0: (xc - x_trail)/|Vt| (Eq. 17)."""
    drv = Driver(paper_vehicle, paper_terrain, T_h=30.0)
    for _ in range(5):
        drv.step(2.5, -1.5)
    lens, _ = drv.kernel_windows()
    for col, (j, xc, a, b) in enumerate(drv.cols):
        want = a / 2.5 if j == 0 else b / 1.5
        assert lens[col] == pytest.approx(want, rel=1e-12)


def test_horizon_cap_standstill_from_start(paper_vehicle, paper_terrain):
    """Vt = 0 for ever (pre-history included): every window is the horizon T_h."""
    drv = Driver(paper_vehicle, paper_terrain)
    for n in range(2 * drv.c + 5):
        drv.step(0.0, 0.0)
        lens, starts = drv.kernel_windows()
        np.testing.assert_allclose(lens, drv.T_h, rtol=0, atol=1e-12)
        assert drv.T_h == pytest.approx(T_H)
        oldest = drv.ring()[0]
        for s in starts:
            np.testing.assert_array_equal(s, oldest)


def test_horizon_cap_after_stopping(paper_vehicle, paper_terrain):
    """Drive, then stop for longer than T_h: the material under a cell stays, so its window ages
    one step per step, until the horizon caps it at T_h."""
    drv = Driver(paper_vehicle, paper_terrain)
    for _ in range(20):
        drv.step(1.0, -1.0)
    drv.step(0.0, 0.0)
    first = check_against_naive(drv)
    assert np.any(first < 0.5 * drv.T_h) and np.any(np.isclose(first, drv.T_h, rtol=0, atol=1e-12))
    for k in range(2, 2 * drv.c):
        drv.step(0.0, 0.0)
        lens = check_against_naive(drv)
        np.testing.assert_allclose(lens, np.minimum(first + (k - 1) * drv.dt, drv.T_h), rtol=0, atol=1e-9)
        if k * drv.dt > drv.T_h:
            np.testing.assert_allclose(lens, drv.T_h, atol=1e-12)


def test_same_instant_again_does_not_advance(paper_vehicle, paper_terrain):
    drv = Driver(paper_vehicle, paper_terrain)
    for _ in range(10):
        drv.step(1.0, 2.0)
    st0 = drv.st.copy()
    t = drv.n * drv.dt
    head = np.empty(H.NSIG)
    code = H.sync(drv.par, drv.st, drv.dq, head, t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 7)
    assert code == H.SYNC_SAME
    np.testing.assert_array_equal(drv.st[H.S_RING:], st0[H.S_RING:])
    np.testing.assert_array_equal(head, drv.head)
    # a different track speed at the same instant only changes the head
    code = H.sync(drv.par, drv.st, drv.dq, head, t, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 2.0, 7)
    assert code == H.SYNC_SAME
    np.testing.assert_array_equal(drv.st[H.S_RING:], st0[H.S_RING:])
    assert head[H.SIG_S1] == pytest.approx(drv.head[H.SIG_S1] + 0.5 * DT * 2.0)
    # a jump rebuilds
    code = H.sync(drv.par, drv.st, drv.dq, head, t + 5 * DT, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 7)
    assert code == H.SYNC_REBUILT
