"""Slip, shear and the wrench (MODEL.md sections 4-7, 9): ``step.evaluate`` against closed forms,
scipy quadrature of MODEL.md's slip integral, and the naive twin (``naive.simulate``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from conftest import make_paper_vehicle
from naive import naive_cells, naive_loads, simulate
from trackforce.physics import layout as L
from trackforce.physics import step as S
from trackforce.physics.history import new_state
from trackforce.physics.layout import P_COL_NUM
from trackforce.physics.packing import pack
from trackforce.physics.params import Options, Terrain, Track, cell_geometry

MU, K = 0.9, 0.075

# ``evaluate`` took the previous step's world-frame acceleration (MuJoCo's qacc) as two extra
# arguments in one version of the kernel; later versions derive it from the velocity change over
# the previous step. Both are the same for an Euler step; the helpers below support either.
_EVAL_ARGS = S.evaluate.py_func.__code__.co_argcount
TAKES_ACC = _EVAL_ARGS == 16


def call_evaluate(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, axw, ayw, vt1, vt2, epoch=1):
    if TAKES_ACC:
        S.evaluate(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, axw, ayw, vt1, vt2, epoch)
    else:
        S.evaluate(par, st, dq, diag, t, x, y, psi, vxw, vyw, om, vt1, vt2, epoch)


class Kernel:
    """``step.evaluate`` with body-frame inputs, outputs parsed into named arrays."""

    def __init__(self, vehicle, terrain, options, dt):
        self.vehicle, self.dt = vehicle, dt
        self.par = pack(vehicle, terrain, options, dt)
        self.st, self.dq = new_state(self.par)
        self.diag = np.zeros(L.diag_size(self.par))
        self.ntot = vehicle.right.n + vehicle.left.n
        self.ncell = len(cell_geometry(vehicle)[0])

    def eval(self, t, vx, vy, om, vt1, vt2, x=0.0, y=0.0, psi=0.0, axw=0.0, ayw=0.0):
        c, s = math.cos(psi), math.sin(psi)
        call_evaluate(self.par, self.st, self.dq, self.diag, t, x, y, psi, c * vx - s * vy, s * vx + c * vy, om,
                      axw, ayw, vt1, vt2)
        return self.parse()

    def parse(self):
        d, par = self.diag, self.par
        shoe = lambda b: d[L.shoe_adr(par, b):L.shoe_adr(par, b) + self.ntot].copy()
        cell = lambda b: d[L.cell_adr(par, b):L.cell_adr(par, b) + self.ncell].copy()
        return dict(P=shoe(L.SHOE_LOAD), Qx=shoe(L.SHOE_QX), Qy=shoe(L.SHOE_QY), Mz=shoe(L.SHOE_MZ),
                    slip=shoe(L.SHOE_SLIP), cj=cell(L.CELL_SLIP), vsx=cell(L.CELL_VSX), vsy=cell(L.CELL_VSY),
                    FX=d[L.G_FX], FY=d[L.G_FY], MZ=d[L.G_MZ], FXB=d[L.G_FXB], FYB=d[L.G_FYB],
                    F1=d[L.G_F1], F2=d[L.G_F2], R1=d[L.G_R1], R2=d[L.G_R2], lifts=(d[L.G_LIFT1], d[L.G_LIFT2]),
                    diag=d.copy())


def cells_of(vehicle):
    """naive_cells with the contact-span distances a = x_lead - xc, b = xc - x_trail."""
    out = naive_cells(vehicle)
    for c in out:
        tr = vehicle.tracks[c["j"]]
        c["a"] = tr.wheel_x[0] + vehicle.shoe_length / 2 - c["xc"]
        c["b"] = c["xc"] - (tr.wheel_x[-1] - vehicle.shoe_length / 2)
    return out


def test_cell_order_matches_model(paper_vehicle):
    track, shoe, xc, yc = cell_geometry(paper_vehicle)
    cells = naive_cells(paper_vehicle)
    assert len(cells) == len(xc) == 40
    np.testing.assert_allclose(xc, [c["xc"] for c in cells], atol=1e-15)
    np.testing.assert_allclose(yc, [c["yc"] for c in cells], atol=1e-15)
    np.testing.assert_array_equal(track, [c["j"] for c in cells])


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
    P = np.concatenate(naive_loads(v, 0, 0, 0, 0).P)          # first evaluation: a = F = 0
    np.testing.assert_allclose(r["P"], P, rtol=1e-12)
    per = cells[0] * cells[1]
    sign = math.copysign(1.0, i * vt)                          # force along +x if i Vt > 0
    qx = np.zeros(len(P))
    mz = np.zeros(len(P))
    for c, cell in enumerate(cells_of(v)):
        d = cell["a"] if vt > 0 else cell["b"]
        assert r["cj"][c] == pytest.approx(abs(i) * d, rel=1e-9)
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
    assert r["FXB"] == pytest.approx(qx.sum(), rel=1e-9)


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
            vs = math.hypot(r["vsx"][c], r["vsy"][c])
            q = math.hypot(r["Qx"][c], r["Qy"][c])
            # (below |Vs| ~ 1e-154 m/s the squares in the kernel's norm underflow and the cell is
            # treated as not slipping: harmless, so such subnormal speeds are left out)
            if r["P"][c] > 0 and vs > 1e-150 and r["cj"][c] > 1e-7:
                assert q == pytest.approx(MU * r["P"][c], rel=1e-12)
                assert r["Qx"][c] == pytest.approx(-MU * r["P"][c] * r["vsx"][c] / vs, rel=1e-12, abs=1e-9)
                assert r["Qy"][c] == pytest.approx(-MU * r["P"][c] * r["vsy"][c] / vs, rel=1e-12, abs=1e-9)
            else:
                assert q <= MU * r["P"][c] * (1 + 1e-12)


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_straight_held_slip_unequal_wheel_counts(slip):
    v = odd_vehicle()
    k = Kernel(v, Terrain(MU, K, 0.0), Options(slip=slip, slip_speed_eps=0.0), 1e-3)
    i, vt = 0.15, 4.0
    r = k.eval(0.0, (1 - i) * vt, 0.0, 0.0, vt, vt)
    P = np.concatenate(naive_loads(v, 0, 0, 0, 0).P)
    np.testing.assert_allclose(r["P"], P, rtol=1e-12)
    qx = np.zeros(len(P))
    for c, cell in enumerate(cells_of(v)):
        assert r["cj"][c] == pytest.approx(i * cell["a"], rel=1e-9)
        qx[cell["shoe"]] += MU * P[cell["shoe"]] / 3 * (1 - math.exp(-i * cell["a"] / K))
    np.testing.assert_allclose(r["Qx"], qx, rtol=1e-9)


def test_coulomb_limit_2x2_cells(paper_vehicle):
    """The same with 2 x 2 cells: each shoe's force is the sum of mu P/4 against each cell's slip."""
    k = Kernel(paper_vehicle, Terrain(MU, 1e-9, 0.0), Options(slip="paper", slip_speed_eps=0.0), 1e-3)
    r = k.eval(0.0, 3.0, 0.4, 0.7, 4.5, 1.0)
    cells = naive_cells(paper_vehicle)
    qx, qy = np.zeros(10), np.zeros(10)
    for c, cell in enumerate(cells):
        vs = math.hypot(r["vsx"][c], r["vsy"][c])
        assert vs > 0 and r["cj"][c] > 1e-6
        qx[cell["shoe"]] -= MU * r["P"][cell["shoe"]] / 4 * r["vsx"][c] / vs
        qy[cell["shoe"]] -= MU * r["P"][cell["shoe"]] / 4 * r["vsy"][c] / vs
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
        vt = (vt1, vt2)[cell["j"]]
        want, _ = material_quad(cell, cell["j"], vx, vy, om, vt, psi0)
        assert r["cj"][c] == pytest.approx(want, rel=1e-4), c


@pytest.mark.parametrize("turn", TURNS)
def test_steady_turn_paper_is_speed_times_window(paper_vehicle, turn):
    vx, vy, om, vt1, vt2 = turn
    k = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="paper", slip_speed_eps=0.0), 1e-3)
    r = k.eval(0.0, vx, vy, om, vt1, vt2, psi=0.4)
    for c, cell in enumerate(cells_of(paper_vehicle)):
        vt = (vt1, vt2)[cell["j"]]
        window = cell["a"] / vt if vt > 0 else cell["b"] / -vt
        vs = math.hypot(vx - cell["yc"] * om - vt, vy + cell["xc"] * om)
        assert r["vsx"][c] == pytest.approx(vx - cell["yc"] * om - vt, rel=1e-12, abs=1e-12)
        assert r["vsy"][c] == pytest.approx(vy + cell["xc"] * om, rel=1e-12, abs=1e-12)
        assert r["cj"][c] == pytest.approx(vs * window, rel=1e-9)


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
# Kernel against the naive twin on a short random manoeuvre
# --------------------------------------------------------------------------------------------
def kernel_simulate(vehicle, terrain, options, dt, T, vt_fn, initial):
    """The kernel in the same semi-implicit Euler loop as ``naive.simulate`` (MuJoCo's Euler:
    velocity first, then the pose with the new velocity); the loads get the previous step's
    world-frame acceleration, as MuJoCo's qacc."""
    k = Kernel(vehicle, terrain, options, dt)
    m, Iz = vehicle.mass, vehicle.yaw_inertia
    X, Y, psi = initial.get("x", 0.0), initial.get("y", 0.0), initial.get("psi", 0.0)
    vxb, vyb, om = initial.get("vx", 0.0), initial.get("vy", 0.0), initial.get("om", 0.0)
    vxw = math.cos(psi) * vxb - math.sin(psi) * vyb
    vyw = math.sin(psi) * vxb + math.cos(psi) * vyb
    axw = ayw = 0.0
    out = []
    for n in range(int(round(T / dt))):
        t = n * dt
        vt1, vt2 = vt_fn(t)
        call_evaluate(k.par, k.st, k.dq, k.diag, t, X, Y, psi, vxw, vyw, om, axw, ayw, vt1, vt2)
        r = k.parse()
        r["state"] = np.array([X, Y, psi])
        out.append(r)
        vxw += dt * r["FX"] / m
        vyw += dt * r["FY"] / m
        om += dt * r["MZ"] / Iz
        X += dt * vxw
        Y += dt * vyw
        psi += dt * om
        axw, ayw = r["FX"] / m, r["FY"] / m
    return out


def random_profile(seed):
    """Piecewise-linear track speeds; the right track reverses between 0.1 and 0.15 s."""
    rng = np.random.default_rng(seed)
    knots = np.array([0.0, 0.05, 0.1, 0.15, 0.2, 0.5])
    right = np.concatenate([rng.uniform(2.0, 6.0, 3), rng.uniform(-3.0, -0.5, 3)])
    left = rng.uniform(-1.0, 6.0, 6)
    left[0] = right[0] + rng.uniform(-1.0, 1.0)

    def vt_fn(t):
        return float(np.interp(t, knots, right)), float(np.interp(t, knots, left))

    initial = dict(vx=0.5 * (right[0] + left[0]) + rng.uniform(-0.5, 0.5), vy=rng.uniform(-0.1, 0.1),
                   om=rng.uniform(-0.3, 0.3), psi=rng.uniform(-3, 3), x=1.0, y=2.0)
    return vt_fn, initial


def compare_runs(vehicle, kr, nr, rtol):
    scale = MU * vehicle.mass * vehicle.gravity / 10        # mu times a static shoe load [N]
    reversed_ = False
    lifted = 0
    for a, b in zip(kr, nr):
        np.testing.assert_allclose(a["state"], [b.state["X"], b.state["Y"], b.state["psi"]], rtol=0, atol=1e-9)
        np.testing.assert_allclose(a["P"], b.P, rtol=rtol, atol=rtol * scale)
        for q in ("Qx", "Qy"):
            np.testing.assert_allclose(a[q], getattr(b, q), rtol=rtol, atol=rtol * scale)
        np.testing.assert_allclose(a["Mz"], b.Mz, rtol=rtol, atol=rtol * scale * 3.0)
        np.testing.assert_allclose(a["slip"], b.slip, rtol=rtol, atol=rtol * 1e-2)
        np.testing.assert_allclose([a["FXB"], a["FYB"], a["MZ"]], [b.Fxb, b.Fyb, b.Mz_total], rtol=rtol,
                                   atol=rtol * scale * 10)
        reversed_ |= b.state["vt1"] < 0
        lifted += sum(b.lifts)
    assert reversed_
    return lifted


def odd_vehicle():
    """Unequal wheel counts and a 3 x 1 cell grid: n_j and the cell layout in general form."""
    return make_paper_vehicle(cells=(3, 1), left=Track(1.05, (1.4, 0.45, -0.5, -1.3), 20.0, 31.0, "left"))


@pytest.mark.parametrize("slip,fr,seed,odd", [("paper", 0.03, 1, False), ("paper", 0.0, 2, False),
                                              ("material", 0.03, 3, False), ("material", 0.0, 4, True),
                                              ("paper", 0.02, 5, True)])
def test_kernel_matches_naive_twin_on_random_manoeuvre(slip, fr, seed, odd):
    """250 steps of 2 ms (125 for the odd vehicle), every force recomputed by the naive twin from
    the full history; the material model is compared with the twin's telescoped form
    P(t) - P(tau0) (the kernel's discretisation; see the next test for MODEL.md's literal
    C_j, D_j form)."""
    v = odd_vehicle() if odd else make_paper_vehicle()
    T = 0.25 if odd else 0.5
    terrain = Terrain(MU, K, fr)
    options = Options(slip=slip, slip_speed_eps=0.02, history=1.0)
    vt_fn, initial = random_profile(seed)
    kr = kernel_simulate(v, terrain, options, 2e-3, T, vt_fn, initial)
    nr = simulate(v, terrain, options, 2e-3, T, vt_fn, initial, material_formula="telescoped")
    lifted = compare_runs(v, kr, nr, 1e-8)
    print(f"{slip}: {lifted} shoe-steps lifted")


def test_overlapping_shoes_sharing_a_cell_column():
    """Shoes closer than their length, so two shoes have cells at the same x (0.875 m, 0.625 m):
    each shoe keeps its own column (the same window, looked up twice) and the kernel still
    matches the naive twin."""
    xs = (1.0, 0.75, 0.5, -0.5, -1.0)
    v = make_paper_vehicle(shoe_length=0.5, right=Track(-1.12, xs, 21.5, 29.6, "right"),
                           left=Track(1.12, xs, 21.5, 29.6, "left"))
    terrain = Terrain(MU, K, 0.02)
    options = Options(slip="paper", slip_speed_eps=0.02, history=1.0)
    par = pack(v, terrain, options, 2e-3)
    assert int(par[P_COL_NUM]) == 2 * len(xs) * v.cells[0]
    vt_fn, initial = random_profile(6)
    kr = kernel_simulate(v, terrain, options, 2e-3, 0.25, vt_fn, initial)
    nr = simulate(v, terrain, options, 2e-3, 0.25, vt_fn, initial, material_formula="telescoped")
    compare_runs(v, kr, nr, 1e-8)


def test_material_literal_formula_converges_to_kernel():
    """MODEL.md's literal material formula with trapezoid running integrals C_j, D_j agrees with the
    kernel's telescoped J = P(t) - P(tau0) only to first order in dt: the identity
    C_j + D_j = S_j e(psi) needs dpsi/dt = omega, which semi-implicit Euler's psi (right-endpoint
    rule) and the trapezoid of omega satisfy only to O(dt). The gap halves with the step."""
    v = make_paper_vehicle()
    terrain = Terrain(MU, K, 0.0)
    options = Options(slip="material", slip_speed_eps=0.02, history=1.0)
    vt_fn, initial = random_profile(3)
    gaps = []
    for dt in (2e-3, 1e-3):
        kr = kernel_simulate(v, terrain, options, dt, 0.2, vt_fn, initial)
        nr = simulate(v, terrain, options, dt, 0.2, vt_fn, initial, material_formula="literal")
        gaps.append(max(np.max(np.abs(a["slip"] - b.slip)) for a, b in zip(kr, nr)))
    assert gaps[0] < 5e-4                             # under 0.5 mm at dt = 2 ms (measured 0.19 mm)
    assert 0.35 < gaps[1] / gaps[0] < 0.65            # first order


# --------------------------------------------------------------------------------------------
# Properties over random states and inputs
# --------------------------------------------------------------------------------------------
STEP = st.tuples(SPEED, st.floats(-5, 5), st.floats(-2, 2), SPEED, SPEED,       # vx vy om vt1 vt2
                 st.one_of(st.floats(-60, 60), st.just(0.0)), st.one_of(st.floats(-60, 60), st.just(0.0)))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(slip=st.sampled_from(["paper", "material"]), veps=st.sampled_from([0.0, 0.01]),
       fr=st.sampled_from([0.0, 0.05]), steps=st.lists(STEP, min_size=1, max_size=6))
def test_properties_random_states(slip, veps, fr, steps):
    v = make_paper_vehicle()
    k = Kernel(v, Terrain(MU, K, fr), Options(slip=slip, slip_speed_eps=veps, history=0.5), 1e-3)
    psi = 0.0
    for n, (vx, vy, om, vt1, vt2, ax, ay) in enumerate(steps):
        r = k.eval(n * 1e-3, vx, vy, om, vt1, vt2, x=0.01 * n, psi=psi, axw=ax, ayw=ay)
        psi += 1e-3 * om
        assert np.all(np.isfinite(r["diag"]))
        assert np.all(r["P"] >= 0.0)
        q = np.hypot(r["Qx"], r["Qy"])
        assert np.all(q <= MU * r["P"] * (1 + 1e-12))
        assert np.all(q[r["P"] == 0.0] == 0.0)
        assert np.all(r["cj"] >= 0.0)
        assert r["F1"] == pytest.approx(r["Qx"][:5].sum(), rel=1e-12, abs=1e-9)
        assert r["F2"] == pytest.approx(r["Qx"][5:].sum(), rel=1e-12, abs=1e-9)
        assert r["FXB"] == pytest.approx(r["Qx"].sum() + r["R1"] + r["R2"], rel=1e-12, abs=1e-9)
        assert abs(r["R1"]) <= fr * r["P"][:5].sum() * (1 + 1e-12)
        assert r["MZ"] == pytest.approx(r["Mz"].sum() + 1.12 * r["R1"] - 1.12 * r["R2"], rel=1e-12, abs=1e-8)
        assert math.hypot(r["FX"], r["FY"]) == pytest.approx(math.hypot(r["FXB"], r["FYB"]), rel=1e-12, abs=1e-9)


def test_large_acceleration_lifts_wheels_and_makes_no_force_there(paper_vehicle):
    k = Kernel(paper_vehicle, Terrain(MU, K, 0.0), Options(slip="paper", slip_speed_eps=0.01), 1e-3)
    k.eval(0.0, 5.0, 0.0, 0.0, 6.0, 6.0)
    # a_x = 25 m/s^2 over the previous step: as a velocity change and as MuJoCo's qacc
    r = k.eval(1e-3, 5.0 + 25.0 * 1e-3, 0.0, 0.0, 6.0, 6.0, axw=25.0)
    assert r["diag"][L.G_AX] == pytest.approx(25.0, rel=1e-9)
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
    assert np.all(r["vsx"] == 0.0) and np.all(r["vsy"] == 0.0)
    assert np.all(r["cj"] > 0.0)
    assert np.all(np.isfinite(r["diag"]))
    np.testing.assert_array_equal(r["Qx"], 0.0)
    np.testing.assert_array_equal(r["Qy"], 0.0)
    np.testing.assert_array_equal(r["Mz"], 0.0)
    # a cell at rest (zero slip velocity) on a spinning hull: exactly that cell is silent
    cells = naive_cells(paper_vehicle)
    c0 = cells[3]
    om = 1.0
    r = k.eval(5.0, c0["yc"] * om, -c0["xc"] * om, om, 0.0, 0.0)   # Vsx = Vx - yc om - 0, Vsy = Vy + xc om
    assert r["vsx"][3] == 0.0 and r["vsy"][3] == 0.0
    assert np.all(np.isfinite(r["diag"]))
    # standstill: no motion, no track speed, no force anywhere
    r = k.eval(10.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert np.all(np.isfinite(r["diag"]))
    assert r["FX"] == 0.0 and r["FY"] == 0.0 and r["MZ"] == 0.0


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
