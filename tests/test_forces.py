"""Slip, shear and the wrench (MODEL.md sections 4-7, 9): ``step.evaluate`` against closed forms
and scipy quadrature of MODEL.md's slip integral (the kernel against the reference model on
random manoeuvres: test_reference.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from conftest import make_paper_vehicle
from kernels import Kernel
from trackforce.physics import reference as ref
from trackforce.physics.params import Options, Terrain, Track, cell_geometry

MU, K = 0.9, 0.075

def cells_of(vehicle):
    """The reference's cells (MODEL.md sections 3 and 5), one dict each: track, shoe, xc, yc and
    the contact-span distances a = x_lead - xc, b = xc - x_trail."""
    c = ref.cells(vehicle)
    return [dict(track=int(c.track[k]), shoe=int(c.shoe[k]), xc=c.xc[k], yc=c.yc[k], a=c.a[k], b=c.b[k])
            for k in range(len(c.xc))]


def test_cell_order_matches_model(paper_vehicle):
    """cell_geometry is MODEL.md section 3: xp_k = -pl/2 + (k - 1/2) pl/kx, yp_m likewise, by track,
    shoe front to rear, k, then m."""
    track, shoe, xc, yc = cell_geometry(paper_vehicle)
    pl, pw = paper_vehicle.shoe_length, paper_vehicle.shoe_width
    want = [(j, i, xw - pl / 2 + (k - 0.5) * pl / 2, tr.y - pw / 2 + (m - 0.5) * pw / 2)
            for j, tr in enumerate(paper_vehicle.tracks) for i, xw in enumerate(tr.wheel_x)
            for k in (1, 2) for m in (1, 2)]
    assert len(xc) == len(want) == 40
    np.testing.assert_array_equal(track, [w[0] for w in want])
    np.testing.assert_array_equal(shoe, [w[1] for w in want])
    np.testing.assert_allclose(xc, [w[2] for w in want], atol=1e-15)
    np.testing.assert_allclose(yc, [w[3] for w in want], atol=1e-15)


# --------------------------------------------------------------------------------------------
# Straight running at a held slip ratio
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("slip", ["paper", "material"])
@pytest.mark.parametrize("cells", [(2, 2), (1, 1), (3, 2)])
@pytest.mark.parametrize("vt,i", [(5.0, 0.1), (5.0, 0.35), (2.0, 0.02), (-3.0, 0.2), (4.0, -0.25)])
def test_straight_held_slip(slip, cells, vt, i):
    """Vx = (1 - i) Vt on both tracks, held since -inf: every cell slides i d with
    d = x_lead - xc (Vt > 0) or xc - x_trail (Vt < 0), and makes mu P_cell (1 - exp(-|i| d/K))
    against its slip velocity -i Vt."""
    v = make_paper_vehicle(cells=cells)
    k = Kernel(v, Terrain(MU, K, 0.0), Options(slip=slip, slip_speed_eps=0.0), 1e-3)
    r = k.eval(0.0, (1 - i) * vt, 0.0, 0.0, vt, vt, x=3.0, y=-2.0, psi=0.3)
    P = np.concatenate(ref.normal_loads(v, 0.0, 0.0, (0.0, 0.0)).P)          # first evaluation: a = F = 0
    np.testing.assert_allclose(r["P"], P, rtol=1e-12)
    per = cells[0] * cells[1]
    sign = math.copysign(1.0, i * vt)                          # force along +x if i Vt > 0
    qx = np.zeros(len(P))
    mz = np.zeros(len(P))
    for c, cell in enumerate(cells_of(v)):
        d = cell["a"] if vt > 0 else cell["b"]
        assert r["j"][c] == pytest.approx(abs(i) * d, rel=1e-9)
        f = sign * MU * P[cell["shoe"]] / per * (1 - math.exp(-abs(i) * d / K))
        qx[cell["shoe"]] += f
        mz[cell["shoe"]] += -cell["yc"] * f
    np.testing.assert_allclose(r["Qx"], qx, rtol=1e-9)
    np.testing.assert_allclose(r["Qy"], 0.0, atol=1e-9 * np.max(np.abs(qx)))
    np.testing.assert_allclose(r["Mz"], mz, rtol=1e-9)
    if per == 1:     # one cell per shoe: the shoe force is the cell force itself
        for c, cell in enumerate(cells_of(v)):
            d = cell["a"] if vt > 0 else cell["b"]
            assert r["Qx"][c] == pytest.approx(sign * MU * P[c] * (1 - math.exp(-abs(i) * d / K)), rel=1e-9)
    assert r["body"][0] == pytest.approx(qx.sum(), rel=1e-9)


# --------------------------------------------------------------------------------------------
# Coulomb limit
# --------------------------------------------------------------------------------------------
SPEED = st.one_of(st.floats(-20.0, 20.0), st.just(0.0))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(slip=st.sampled_from(["paper", "material"]),
       states=st.lists(st.tuples(SPEED, st.floats(-3, 3), st.floats(-1.5, 1.5), SPEED, SPEED), min_size=1, max_size=4))
@example(slip="paper", states=[(0.0, 0.0, 0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 0.0, 1.5338248647146025e-159)])
def test_coulomb_limit(slip, states):
    """K -> 1e-9, v_eps = 0: every loaded cell with non-zero slip makes exactly mu P_cell against
    its slip velocity (one cell per shoe, so the shoe force is the cell force)."""
    v = make_paper_vehicle(cells=(1, 1))
    k = Kernel(v, Terrain(MU, 1e-9, 0.0), Options(slip=slip, slip_speed_eps=0.0), 1e-3)
    for n, (vx, vy, om, vt1, vt2) in enumerate(states):
        r = k.eval(n * 1e-3, vx, vy, om, vt1, vt2, psi=0.2 * n)
        for c in range(10):
            vs = math.hypot(r["Vsx"][c], r["Vsy"][c])
            q = math.hypot(r["Qx"][c], r["Qy"][c])
            # (below |Vs| ~ 1e-154 m/s the squares in the kernel's norm underflow and the cell is
            # treated as not slipping: harmless, so such subnormal speeds are left out)
            if r["P"][c] > 0 and vs > 1e-150 and r["j"][c] > 1e-7:
                assert q == pytest.approx(MU * r["P"][c], rel=1e-12)
                assert r["Qx"][c] == pytest.approx(-MU * r["P"][c] * r["Vsx"][c] / vs, rel=1e-12, abs=1e-9)
                assert r["Qy"][c] == pytest.approx(-MU * r["P"][c] * r["Vsy"][c] / vs, rel=1e-12, abs=1e-9)
            else:
                assert q <= MU * r["P"][c] * (1 + 1e-12)


def odd_vehicle():
    """Unequal wheel counts and a 3 x 1 cell grid: n_j and the cell layout in general form."""
    return make_paper_vehicle(cells=(3, 1), left=Track(1.05, (1.4, 0.45, -0.5, -1.3), 20.0, 31.0, "left"))


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_straight_held_slip_unequal_wheel_counts(slip):
    v = odd_vehicle()
    k = Kernel(v, Terrain(MU, K, 0.0), Options(slip=slip, slip_speed_eps=0.0), 1e-3)
    i, vt = 0.15, 4.0
    r = k.eval(0.0, (1 - i) * vt, 0.0, 0.0, vt, vt)
    P = np.concatenate(ref.normal_loads(v, 0.0, 0.0, (0.0, 0.0)).P)
    np.testing.assert_allclose(r["P"], P, rtol=1e-12)
    qx = np.zeros(len(P))
    for c, cell in enumerate(cells_of(v)):
        assert r["j"][c] == pytest.approx(i * cell["a"], rel=1e-9)
        qx[cell["shoe"]] += MU * P[cell["shoe"]] / 3 * (1 - math.exp(-i * cell["a"] / K))
    np.testing.assert_allclose(r["Qx"], qx, rtol=1e-9)


def test_coulomb_limit_2x2_cells(paper_vehicle):
    """The same with 2 x 2 cells: each shoe's force is the sum of mu P/4 against each cell's slip."""
    k = Kernel(paper_vehicle, Terrain(MU, 1e-9, 0.0), Options(slip="paper", slip_speed_eps=0.0), 1e-3)
    r = k.eval(0.0, 3.0, 0.4, 0.7, 4.5, 1.0)
    cells = cells_of(paper_vehicle)
    qx, qy = np.zeros(10), np.zeros(10)
    for c, cell in enumerate(cells):
        vs = math.hypot(r["Vsx"][c], r["Vsy"][c])
        assert vs > 0 and r["j"][c] > 1e-6
        qx[cell["shoe"]] -= MU * r["P"][cell["shoe"]] / 4 * r["Vsx"][c] / vs
        qy[cell["shoe"]] -= MU * r["P"][cell["shoe"]] / 4 * r["Vsy"][c] / vs
    np.testing.assert_allclose(r["Qx"], qx, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(r["Qy"], qy, rtol=1e-12, atol=1e-9)


# --------------------------------------------------------------------------------------------
# Steady turn: the material model against quadrature of MODEL.md's integral
# --------------------------------------------------------------------------------------------
TURNS = [  # vx, vy, om, vt1 (right), vt2 (left)
    (4.0, -0.3, 0.4, 5.0, 3.0),       # left turn, both tracks driving, outer track slipping
    (6.0, 0.5, -0.6, 4.5, 7.0),       # right turn
    (0.5, 0.05, 1.0, 3.0, -2.0),      # near-pivot: the left track runs backwards (window from the rear)
]


def material_quad(cell, j, vx, vy, om, vt, psi0=0.0):
    """MODEL.md section 5's integral, ground frame, material point x(tau) = xc + Vt (t - tau), t = 0."""
    xc, yc = cell["xc"], cell["yc"]
    tau0 = -(cell["a"] / vt if vt > 0 else cell["b"] / -vt)

    def vs_ground(tau, comp):
        p = psi0 + om * tau
        x = xc + vt * (0.0 - tau)
        vsx = vx - yc * om - vt
        vsy = vy + x * om
        return (math.cos(p) * vsx - math.sin(p) * vsy) if comp == 0 else (math.sin(p) * vsx + math.cos(p) * vsy)

    jx = quad(vs_ground, tau0, 0.0, args=(0,), epsabs=1e-13, epsrel=1e-12)[0]
    jy = quad(vs_ground, tau0, 0.0, args=(1,), epsabs=1e-13, epsrel=1e-12)[0]
    return math.hypot(jx, jy), -tau0


@pytest.mark.parametrize("turn", TURNS)
@pytest.mark.parametrize("psi0", [0.0, 2.5])
def test_steady_turn_material_matches_quadrature(paper_vehicle, turn, psi0):
    vx, vy, om, vt1, vt2 = turn
    k = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="material", slip_speed_eps=0.0), 1e-3)
    r = k.eval(0.0, vx, vy, om, vt1, vt2, x=10.0, y=-4.0, psi=psi0)
    for c, cell in enumerate(cells_of(paper_vehicle)):
        vt = (vt1, vt2)[cell["track"]]
        want, _ = material_quad(cell, cell["track"], vx, vy, om, vt, psi0)
        assert r["j"][c] == pytest.approx(want, rel=1e-4), c


@pytest.mark.parametrize("turn", TURNS)
def test_steady_turn_paper_is_speed_times_window(paper_vehicle, turn):
    vx, vy, om, vt1, vt2 = turn
    k = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="paper", slip_speed_eps=0.0), 1e-3)
    r = k.eval(0.0, vx, vy, om, vt1, vt2, psi=0.4)
    for c, cell in enumerate(cells_of(paper_vehicle)):
        vt = (vt1, vt2)[cell["track"]]
        window = cell["a"] / vt if vt > 0 else cell["b"] / -vt
        vs = math.hypot(vx - cell["yc"] * om - vt, vy + cell["xc"] * om)
        assert r["Vsx"][c] == pytest.approx(vx - cell["yc"] * om - vt, rel=1e-12, abs=1e-12)
        assert r["Vsy"][c] == pytest.approx(vy + cell["xc"] * om, rel=1e-12, abs=1e-12)
        assert r["j"][c] == pytest.approx(vs * window, rel=1e-9)


def test_models_differ_most_at_rear_wheels_in_a_turn(paper_vehicle):
    """MODEL.md section 5: the material at the rear wheels has crossed regions of opposite lateral
    slip, so there the material model's displacement falls below the paper model's."""
    turn = (4.0, -0.3, 0.4, 5.0, 3.0)
    kp = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="paper", slip_speed_eps=0.0), 1e-3)
    km = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="material", slip_speed_eps=0.0), 1e-3)
    rp, rm = kp.eval(0.0, *turn), km.eval(0.0, *turn)
    diff = np.abs(rp["slip"] - rm["slip"])
    assert diff[4] > diff[0] and diff[9] > diff[5]


# --------------------------------------------------------------------------------------------
# Properties over random states and inputs
# --------------------------------------------------------------------------------------------
STEP = st.tuples(SPEED, st.floats(-5, 5), st.floats(-2, 2), SPEED, SPEED)       # vx vy om vt1 vt2
"""(The loads' accelerations are the velocity changes between these steps: up to 4e4 m/s^2.)"""


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(slip=st.sampled_from(["paper", "material"]), veps=st.sampled_from([0.0, 0.01]),
       fr=st.sampled_from([0.0, 0.05]), steps=st.lists(STEP, min_size=1, max_size=6))
def test_properties_random_states(slip, veps, fr, steps):
    v = make_paper_vehicle()
    k = Kernel(v, Terrain(MU, K, fr), Options(slip=slip, slip_speed_eps=veps, history=0.5), 1e-3)
    psi = 0.0
    for n, (vx, vy, om, vt1, vt2) in enumerate(steps):
        r = k.eval(n * 1e-3, vx, vy, om, vt1, vt2, x=0.01 * n, psi=psi)
        psi += 1e-3 * om
        assert np.all(np.isfinite(r["diag"]))
        assert np.all(r["P"] >= 0.0)
        q = np.hypot(r["Qx"], r["Qy"])
        assert np.all(q <= MU * r["P"] * (1 + 1e-12))
        assert np.all(q[r["P"] == 0.0] == 0.0)
        assert np.all(r["j"] >= 0.0)
        assert r["F"][0] == pytest.approx(r["Qx"][:5].sum(), rel=1e-12, abs=1e-9)
        assert r["F"][1] == pytest.approx(r["Qx"][5:].sum(), rel=1e-12, abs=1e-9)
        assert r["body"][0] == pytest.approx(r["Qx"].sum() + r["R"][0] + r["R"][1], rel=1e-12, abs=1e-9)
        assert abs(r["R"][0]) <= fr * r["P"][:5].sum() * (1 + 1e-12)
        assert r["world"][2] == pytest.approx(r["Mz"].sum() + 1.12 * r["R"][0] - 1.12 * r["R"][1], rel=1e-12, abs=1e-8)
        assert math.hypot(*r["world"][:2]) == pytest.approx(math.hypot(*r["body"][:2]), rel=1e-12, abs=1e-9)


def test_large_acceleration_lifts_wheels_and_makes_no_force_there(paper_vehicle):
    k = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="paper", slip_speed_eps=0.01), 1e-3)
    k.eval(0.0, 5.0, 0.0, 0.0, 6.0, 6.0)
    # a_x = 25 m/s^2 over the previous step, as the velocity change the kernel derives it from
    r = k.eval(1e-3, 5.0 + 25.0 * 1e-3, 0.0, 0.0, 6.0, 6.0)
    assert r["ax"] == pytest.approx(25.0, rel=1e-9)
    assert r["lifts"][0] > 0 and r["lifts"][1] > 0
    off = r["P"] == 0.0
    assert off[0] and off[5]
    assert np.all(r["Qx"][off] == 0.0) and np.all(r["Qy"][off] == 0.0) and np.all(r["Mz"][off] == 0.0)


# --------------------------------------------------------------------------------------------
# v_eps = 0 and exactly zero slip velocity
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("slip", ["paper", "material"])
def test_zero_slip_velocity_makes_no_force(paper_vehicle, slip):
    k = Kernel(paper_vehicle, Terrain(MU, K, 0.05), Options(slip=slip, slip_speed_eps=0.0), 1e-3)
    k.eval(0.0, 5.0, 0.0, 0.0, 6.0, 6.0)                 # slipping: the history builds up displacement
    r = k.eval(1e-3, 6.0, 0.0, 0.0, 6.0, 6.0)            # now Vs = 0 exactly in every cell
    assert np.all(r["Vsx"] == 0.0) and np.all(r["Vsy"] == 0.0)
    assert np.all(r["j"] > 0.0)
    assert np.all(np.isfinite(r["diag"]))
    np.testing.assert_array_equal(r["Qx"], 0.0)
    np.testing.assert_array_equal(r["Qy"], 0.0)
    np.testing.assert_array_equal(r["Mz"], 0.0)
    # a cell at rest (zero slip velocity) on a spinning hull: exactly that cell is silent
    cells = cells_of(paper_vehicle)
    c0 = cells[3]
    om = 1.0
    r = k.eval(5.0, c0["yc"] * om, -c0["xc"] * om, om, 0.0, 0.0)   # Vsx = Vx - yc om - 0, Vsy = Vy + xc om
    assert r["Vsx"][3] == 0.0 and r["Vsy"][3] == 0.0
    assert np.all(np.isfinite(r["diag"]))
    # standstill: no motion, no track speed, no force anywhere
    r = k.eval(10.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert np.all(np.isfinite(r["diag"]))
    assert r["world"][0] == 0.0 and r["world"][1] == 0.0 and r["world"][2] == 0.0


def test_one_minus_exp_against_expm1():
    """The kernel's inlined 1 - e^(-x) (Eq. 56) against numpy's expm1 over the whole range it
    meets, both sides of its branch points (h = 1/16, 38) and tiny and subnormal x."""
    from numba import njit
    from trackforce.physics.shear import one_minus_exp

    @njit
    def many(xs, out):
        for i in range(xs.size):
            out[i] = one_minus_exp(xs[i])

    rng = np.random.default_rng(7)
    edges = np.array([0.0, 5e-324, 1e-300, 1e-17, 1 / 32, 1 / 16, np.nextafter(1 / 16, 0), 38.0,
                      np.nextafter(38.0, 0), 1e3, 1e300])
    xs = np.concatenate([rng.uniform(0, 40, 200_000), rng.uniform(0, 0.2, 100_000),
                         10 ** rng.uniform(-320, 1, 100_000), edges])
    out = np.empty_like(xs)
    many(xs, out)
    ref = -np.expm1(-xs)
    assert np.all((out >= 0.0) & (out <= 1.0))
    nz = ref > 0
    assert np.max(np.abs(out[nz] - ref[nz]) / ref[nz]) < 1e-14
    assert np.all(out[~nz] == 0.0)
    order = np.argsort(xs)
    assert np.all(np.diff(out[order]) >= 0.0)                  # monotone, as 1 - e^-x is
