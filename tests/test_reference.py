"""The reference model (``trackforce.physics.reference``): the fast kernels against it on random
manoeuvres, and the closed forms of MODEL.md it meets by itself.

Tolerances. The kernels use the reference's discretisation (the same knots, trapezoid sums and
interpolation, section 5 Decision 5), so the two differ by rounding only: the loads' table
against np.linalg.solve of the 3x3 system (about 1e-13 relative) and the order of the sums.
Over a closed-loop run that stays far below 1e-9 (measured: 2e-9 N on shoe loads of 1e4 N,
1e-15 m on slip displacements, 1e-16 m on the pose after 250 steps), so 1e-9 relative to a
shoe's friction force mu m g / (n1 + n2) is tight and still leaves room for a machine's libm.
"""

from __future__ import annotations

import math

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from conftest import make_paper_vehicle
from kernels import Kernel, kernel_simulate
from trackforce.physics import reference as ref
from trackforce.physics.params import Options, Terrain, Track
from paper_table1 import TABLE1_LOADS

MU, K = 0.9, 0.075
RTOL = 1e-9


def vehicle_with(right_wheels: int, left_wheels: int, cells=(2, 2)):
    """The Table 1 vehicle with n_j wheels spread over the same length on each track."""
    return make_paper_vehicle(
        cells=cells,
        right=Track(-1.12, tuple(np.linspace(1.355, -1.313, right_wheels)), 21.5, 29.6, "right"),
        left=Track(1.12, tuple(np.linspace(1.425, -1.243, left_wheels)), 21.5, 29.6, "left"))


def profile(kind: str, seed: int):
    """Track speeds (Vt_1, Vt_2) [m/s] as functions of time, piecewise linear over 0.3 s, and the
    initial body-frame speed [m/s] that matches them."""
    rng = np.random.default_rng(seed)
    times = np.array([0.0, 0.05, 0.12, 0.2, 0.3])
    base = rng.uniform(2.0, 6.0)
    right = base + rng.uniform(-0.3, 0.3, 5)
    left = right.copy()
    if kind == "turn":
        left = right - rng.uniform(1.0, 3.0, 5) * np.array([0, 1, 1, 1, 1])
    elif kind == "reversal":                   # the right track runs backwards from 0.12 s
        right[2:] = -rng.uniform(0.5, 3.0, 3)
        left = rng.uniform(-1.0, 6.0, 5)
    elif kind == "pivot":
        ramp = np.array([0, 1, 1, 1, 1])
        right, left = rng.uniform(1.0, 2.0) * ramp, -rng.uniform(1.0, 2.0) * ramp
    elif kind == "standstill":                 # at rest, then a creep of one track
        right, left = np.array([0.0, 0.0, 0.0, 0.02, 0.0]), np.zeros(5)
    initial = 0.5 * (right[0] + left[0]) + (rng.uniform(-0.5, 0.5) if kind != "standstill" else 0.0)

    def track_speeds(t):
        return float(np.interp(t, times, right)), float(np.interp(t, times, left))

    return track_speeds, initial


def start(speed: float, psi: float = 0.4) -> ref.Hull:
    return ref.Hull(0.0, 1.0, -2.0, psi, speed * math.cos(psi), speed * math.sin(psi), 0.0, (0.0, 0.0))


def assert_same_run(model, reference_run, kernel_run):
    """Every step: the pose, the loads and lift-off counts, every cell's slip and every shoe's forces."""
    v = model.vehicle
    scale = MU * v.mass * v.gravity / (v.right.n + v.left.n)          # a shoe's friction force [N]
    close = dict(rtol=RTOL, atol=RTOL * scale)
    for (ha, a), (hb, b) in zip(reference_run, kernel_run):
        np.testing.assert_allclose([ha.X, ha.Y, ha.psi, ha.VX, ha.VY, ha.omega],
                                   [hb.X, hb.Y, hb.psi, hb.VX, hb.VY, hb.omega], rtol=0, atol=1e-12)
        assert a.loads.lifts == b["lifts"], ha.t
        np.testing.assert_allclose(a.P, b["P"], **close)
        np.testing.assert_allclose(a.loads.T, b["T"], **close)
        np.testing.assert_allclose(a.j, b["j"], rtol=RTOL, atol=1e-12)
        np.testing.assert_allclose(a.slip, b["slip"], rtol=RTOL, atol=1e-12)
        np.testing.assert_allclose(np.c_[a.Vsx, a.Vsy], np.c_[b["Vsx"], b["Vsy"]], rtol=0, atol=1e-12)
        for q in ("Qx", "Qy", "Mz"):
            np.testing.assert_allclose(getattr(a.forces, q), b[q], **close)
        np.testing.assert_allclose([*a.F, *a.R], [*b["F"], *b["R"]], **close)
        np.testing.assert_allclose(a.world, b["world"], rtol=RTOL, atol=RTOL * scale * 10)
        np.testing.assert_allclose([a.ax, a.ay], [b["ax"], b["ay"]], rtol=0, atol=1e-7)


CASES = [  # profile, slip model, (n1, n2), cells, f_r, load iterations, seed
    ("straight", "paper", (5, 5), (2, 2), 0.0, 0, 1),
    ("turn", "material", (5, 5), (2, 2), 0.03, 0, 2),
    ("turn", "paper", (7, 7), (1, 1), 0.0, 0, 3),
    ("reversal", "paper", (5, 5), (2, 2), 0.02, 0, 4),
    ("reversal", "material", (4, 6), (3, 1), 0.0, 0, 5),
    ("pivot", "material", (2, 2), (2, 3), 0.05, 0, 6),
    ("pivot", "paper", (3, 5), (2, 2), 0.0, 2, 7),
    ("standstill", "material", (5, 5), (2, 2), 0.03, 0, 8),
    ("turn", "material", (6, 3), (1, 2), 0.0, 1, 9),
]


@pytest.mark.parametrize("kind,slip,wheels,cells,fr,iterations,seed", CASES)
def test_kernels_match_the_reference_on_random_manoeuvres(kind, slip, wheels, cells, fr, iterations, seed):
    """150 steps of 2 ms of the same Euler loop with either force model; the horizon (0.5 s) is
    shorter than a slow track's window, so the cap (Decision 4) is exercised too."""
    v = make_paper_vehicle(cells=cells) if wheels == (5, 5) else vehicle_with(*wheels, cells=cells)
    options = Options(slip=slip, slip_speed_eps=0.02, history=0.5, load_iterations=iterations)
    model = ref.Model.of(v, Terrain(MU, K, fr), options, 2e-3)
    track_speeds, speed = profile(kind, seed)
    hull = start(speed)
    a = ref.simulate(model, hull, track_speeds, 150)
    b = kernel_simulate(model, hull, track_speeds, 150)
    assert_same_run(model, a, b)
    if kind == "reversal":
        assert any(h.Vt[0] < 0 for h, _ in a)


def test_overlapping_shoes_sharing_a_cell_column():
    """Shoes closer than their length, so two shoes have cells at the same x (0.875 m, 0.625 m):
    the kernel keeps a column per shoe (the same window, looked up twice) and still matches."""
    xs = (1.0, 0.75, 0.5, -0.5, -1.0)
    v = make_paper_vehicle(shoe_length=0.5, right=Track(-1.12, xs, 21.5, 29.6, "right"),
                           left=Track(1.12, xs, 21.5, 29.6, "left"))
    model = ref.Model.of(v, Terrain(MU, K, 0.02), Options(slip="paper", slip_speed_eps=0.02, history=0.5), 2e-3)
    assert Kernel(v, model.terrain, model.options, model.dt).columns == 2 * len(xs) * v.cells[0]
    track_speeds, speed = profile("reversal", 6)
    assert_same_run(model, ref.simulate(model, start(speed), track_speeds, 100),
                    kernel_simulate(model, start(speed), track_speeds, 100))


def test_every_sample_history_is_close_to_the_knots():
    """The knots (a sample each 1 cm of travel or dt_max, Decision 5) against keeping every
    step: through a turn and a track reversal the shear factor 1 - exp(-j/K) of every cell, its
    force as a share of mu P_cell, differs by less than 0.5 % (measured 0.18 %, where a knot
    interval straddles the reversal's turning point of S_j and the crossing moves by a third of
    a step; 0.05 % in the turn alone)."""
    v = make_paper_vehicle()
    options = Options(slip="paper", slip_speed_eps=0.02, history=0.5)
    track_speeds, speed = profile("reversal", 4)
    runs = [ref.simulate(ref.Model.of(v, Terrain(MU, K, 0.0), options, 2e-3, every_sample=e), start(speed),
                         track_speeds, 150) for e in (False, True)]
    gap = max(np.max(np.abs(np.exp(-a.j / K) - np.exp(-b.j / K))) for (_, a), (_, b) in zip(*runs))
    assert 1e-4 < gap < 5e-3


# --------------------------------------------------------------------------------------------
# Closed forms the reference meets by itself
# --------------------------------------------------------------------------------------------
def test_loads_at_rest_are_table1(paper_vehicle):
    """MODEL.md section 8: the Table 1 vehicle at rest, to the printed precision."""
    loads = ref.normal_loads(paper_vehicle, 0.0, 0.0, (0.0, 0.0))
    for j in range(2):
        np.testing.assert_allclose(loads.P[j], TABLE1_LOADS, rtol=0, atol=0.05 + 1e-9)
        np.testing.assert_allclose(loads.PS[j], 12949.2, rtol=0, atol=0.05)
    np.testing.assert_allclose(loads.pulls, (2847.7, 3837.9, 2847.7, 3837.9), rtol=0, atol=0.05)
    assert loads.T == (7770.0,) * 4 and loads.lifts == (0, 0)


@settings(max_examples=150, deadline=None)
@given(ax=st.floats(-40, 40), ay=st.floats(-30, 30), f1=st.floats(-1e5, 1e5), f2=st.floats(-1e5, 1e5),
       n1=st.integers(2, 7), n2=st.integers(2, 7))
def test_sum_of_loads_is_m_g(ax, ay, f1, f2, n1, n2):
    """Sum P = m g at any acceleration and tractive force, wheels lifted or not (section 8)."""
    v = vehicle_with(n1, n2)
    P = np.concatenate(ref.normal_loads(v, ax, ay, (f1, f2)).P)
    assert np.all(P >= 0.0)
    assert P.sum() == pytest.approx(v.mass * v.gravity, rel=1e-12)


@pytest.mark.parametrize("slip", ["paper", "material"])
@pytest.mark.parametrize("Vt,i", [(5.0, 0.1), (2.0, 0.02), (-3.0, 0.2), (4.0, -0.25)])
def test_straight_steady_slip(paper_vehicle, slip, Vt, i):
    """Vx = (1 - i) Vt on both tracks, held for ever (Decision 3): a cell at distance d from the
    span's leading end (d = x_lead - xc, or xc - x_trail reversing) has slid |i| d and carries
    mu P_cell (1 - exp(-|i| d/K)) against its slip velocity (Eqs. 16-17, 56)."""
    model = ref.Model.of(paper_vehicle, Terrain(MU, K, 0.0), Options(slip=slip, slip_speed_eps=0.0), 1e-3)
    c = model.cells
    out, _ = ref.evaluate(model, None, ref.Hull(0.0, 3.0, -2.0, 0.0, (1 - i) * Vt, 0.0, 0.0, (Vt, Vt)))
    d = c.a if Vt > 0 else c.b
    np.testing.assert_allclose(out.j, abs(i) * d, rtol=1e-12)
    np.testing.assert_allclose(out.tau0, -d / abs(Vt), rtol=1e-12)
    P_cell = out.P[c.shoe] / 4
    np.testing.assert_allclose(out.forces.fx, math.copysign(1.0, i * Vt) * MU * P_cell * (1 - np.exp(-abs(i) * d / K)),
                               rtol=1e-12)
    np.testing.assert_allclose(out.forces.fy, 0.0, atol=1e-9)


TURNS = [(4.0, -0.3, 0.4, 5.0, 3.0), (6.0, 0.5, -0.6, 4.5, 7.0), (0.5, 0.05, 1.0, 3.0, -2.0)]


@pytest.mark.parametrize("turn", TURNS)
def test_steady_turn(paper_vehicle, turn):
    """A turn held for ever: the paper model's j = |Vs| (t - tau0) (section 5), and the material
    model's j is quadrature of MODEL.md's integral along the material point's path."""
    Vx, Vy, om, Vt1, Vt2 = turn
    psi = 2.5
    VX, VY = Vx * math.cos(psi) - Vy * math.sin(psi), Vx * math.sin(psi) + Vy * math.cos(psi)
    hull = ref.Hull(0.0, 10.0, -4.0, psi, VX, VY, om, (Vt1, Vt2))
    outs = {slip: ref.evaluate(ref.Model.of(paper_vehicle, Terrain(MU, K, 0.0), Options(slip=slip, slip_speed_eps=0.0),
                                            1e-3), None, hull)[0] for slip in ("paper", "material")}
    c = ref.cells(paper_vehicle)
    for cell in range(len(c.xc)):
        xc, yc, Vt = c.xc[cell], c.yc[cell], (Vt1, Vt2)[c.track[cell]]
        window = c.a[cell] / Vt if Vt > 0 else c.b[cell] / -Vt
        assert outs["paper"].j[cell] == pytest.approx(math.hypot(Vx - yc * om - Vt, Vy + xc * om) * window, rel=1e-9)

        def slip_ground(tau, axis):             # ground-frame slip velocity of the material point
            p = psi + om * tau
            vsx, vsy = Vx - yc * om - Vt, Vy + (xc - Vt * tau) * om
            return math.cos(p) * vsx - math.sin(p) * vsy if axis == 0 else math.sin(p) * vsx + math.cos(p) * vsy

        J = [quad(slip_ground, -window, 0.0, args=(axis,), epsabs=1e-13, epsrel=1e-12)[0] for axis in (0, 1)]
        assert outs["material"].j[cell] == pytest.approx(math.hypot(*J), rel=1e-4)


@settings(max_examples=60, deadline=None)
@given(Vx=st.floats(-10, 10), Vy=st.floats(-2, 2), om=st.floats(-1.5, 1.5), Vt1=st.floats(-10, 10),
       Vt2=st.floats(-10, 10), slip=st.sampled_from(["paper", "material"]))
def test_coulomb_limit(paper_vehicle, Vx, Vy, om, Vt1, Vt2, slip):
    """K -> 0 and v_eps = 0: every cell that slips makes exactly mu P_cell (section 6), so |Q| <= mu P."""
    model = ref.Model.of(paper_vehicle, Terrain(MU, 1e-9, 0.0), Options(slip=slip, slip_speed_eps=0.0, history=1.0),
                         1e-3)
    out, _ = ref.evaluate(model, None, ref.Hull(0.0, 0.0, 0.0, 0.0, Vx, Vy, om, (Vt1, Vt2)))
    f = np.hypot(out.forces.fx, out.forces.fy)
    P_cell = out.P[model.cells.shoe] / 4
    sliding = (np.hypot(out.Vsx, out.Vsy) > 1e-9) & (out.j > 1e-6)
    np.testing.assert_allclose(f[sliding], MU * P_cell[sliding], rtol=1e-12)
    assert np.all(np.hypot(out.forces.Qx, out.forces.Qy) <= MU * out.P * (1 + 1e-12))


def test_reference_is_plain_numpy():
    """The reference imports no numba and no MuJoCo: only the standard library, NumPy, its own
    modules and the parameter dataclasses (``physics.params``; v_eps's default comes from
    ``physics.stability``, which uses the kernels' static loads)."""
    import ast

    folder = Path(ref.__file__).parent
    for path in sorted(folder.glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     ["." * node.level + (node.module or "")] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                assert not name.startswith(("numba", "mujoco")), (path.name, name)
                if name.startswith(".."):
                    assert name in ("..params", "..stability"), (path.name, name)

def test_evaluate_rejects_a_step_that_is_not_dt():
    """The memory is one step old: evaluating at another time would integrate the wrong interval."""
    model = ref.Model.of(make_paper_vehicle(), Terrain(MU, K, 0.0), Options(slip_speed_eps=0.01, history=0.5), 1e-3)
    hull = start(2.0)
    _, memory = ref.evaluate(model, None, hull)
    with pytest.raises(ValueError, match="one step"):
        ref.evaluate(model, memory, ref.euler_step(ref.Model.of(model.vehicle, model.terrain, model.options, 2e-3),
                                                   hull, (0.0, 0.0, 0.0), (0.0, 0.0)))
    with pytest.raises(ValueError, match="dt must be"):
        ref.Model.of(model.vehicle, model.terrain, model.options, 0.0)
