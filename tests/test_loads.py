"""Normal loads under the shoes (MODEL.md section 8): the kernel against Table 1, the reference
model (``reference.normal_loads``, np.linalg.solve of the 3x3 system as MODEL.md writes it) and
the balance checks MODEL.md lists."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import make_paper_vehicle
from kernels import kernel_loads as kernel
from trackforce.physics import reference as ref
from trackforce.physics.loads import normal_loads
from trackforce.physics.packing import pack
from trackforce.physics.params import Options, Track
from paper_table1 import TABLE1_LOADS, TABLE1_PS, TABLE1_T1, TABLE1_TN



def reference(vehicle, ax=0.0, ay=0.0, F=(0.0, 0.0), L_G=0.0):
    r = ref.normal_loads(vehicle, ax, ay, F, L_G)
    return np.concatenate(r.P), np.asarray(r.T), r.lifts, r


def shoe_xy(vehicle):
    x = np.concatenate([vehicle.right.wheel_x, vehicle.left.wheel_x])
    y = np.concatenate([np.full(vehicle.right.n, vehicle.right.y), np.full(vehicle.left.n, vehicle.left.y)])
    return x, y


# --------------------------------------------------------------------------------------------
# Table 1 at rest
# --------------------------------------------------------------------------------------------
def test_table1_at_rest(paper_vehicle):
    v = paper_vehicle
    pk, tk, lk = kernel(v)
    pn, tn, ln, r = reference(v)
    # The reference reproduces Table 1 at its printed precision ...
    for j in range(2):
        np.testing.assert_allclose(r.P[j], TABLE1_LOADS, rtol=0, atol=0.05 + 1e-9)
        np.testing.assert_allclose(r.PS[j], TABLE1_PS, rtol=0, atol=0.05)
    assert r.pulls[0] == pytest.approx(TABLE1_T1, abs=0.05) and r.pulls[2] == pytest.approx(TABLE1_T1, abs=0.05)
    assert r.pulls[1] == pytest.approx(TABLE1_TN, abs=0.05) and r.pulls[3] == pytest.approx(TABLE1_TN, abs=0.05)
    # ... and the kernel matches the reference's extra digits far below 1e-6 relative.
    np.testing.assert_allclose(pk, pn, rtol=1e-6, atol=0)
    np.testing.assert_allclose(pk, pn, rtol=1e-11, atol=0)
    np.testing.assert_allclose(pk[:5], TABLE1_LOADS, rtol=0, atol=0.05 + 1e-9)
    np.testing.assert_allclose(pk[5:], TABLE1_LOADS, rtol=0, atol=0.05 + 1e-9)
    np.testing.assert_array_equal(tk, [7770.0] * 4)
    assert lk == ln == (0, 0)
    # the pulls the tensions make, from the printed angles
    assert 7770 * math.sin(math.radians(21.5)) == pytest.approx(TABLE1_T1, abs=0.05)
    assert 7770 * math.sin(math.radians(29.6)) == pytest.approx(TABLE1_TN, abs=0.05)


def test_table1_normal_loads_kernel_direct(paper_vehicle, paper_terrain):
    """The njit kernel itself (not only its Python face), with the paper's terrain and dt."""
    par = pack(paper_vehicle, paper_terrain, Options(slip_speed_eps=0.01), 1e-3)
    p, t = np.zeros(10), np.zeros(4)
    lifts = normal_loads(par, 0.0, 0.0, 0.0, 0.0, p, t)
    assert tuple(lifts) == (0, 0)
    np.testing.assert_allclose(p, np.concatenate(reference(paper_vehicle)[3].P), rtol=1e-12)


# --------------------------------------------------------------------------------------------
# Kernel against the reference
# --------------------------------------------------------------------------------------------
ACC = st.floats(-15.0, 15.0, allow_nan=False)
FORCE = st.floats(-40000.0, 40000.0, allow_nan=False)


def _compare(v, ax, ay, F, L_G=0.0):
    pk, tk, lk = kernel(v, ax, ay, F, L_G)
    pn, tn, ln, r = reference(v, ax, ay, F, L_G)
    scale = v.mass * v.gravity / 10
    np.testing.assert_allclose(pk, pn, rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(tk, tn, rtol=1e-12, atol=1e-9)
    raw = np.concatenate(r.raw)
    if np.all(np.abs(raw) > 1e-6 * scale):     # away from the clamp's edge the counts agree exactly
        assert lk == ln
    assert np.all(pk >= 0.0)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ax=ACC, ay=ACC, f1=FORCE, f2=FORCE)
def test_kernel_vs_reference_random(paper_vehicle, ax, ay, f1, f2):
    _compare(paper_vehicle, ax, ay, (f1, f2))


@pytest.mark.parametrize("F", [(0.0, 0.0), (15000.0, -15000.0),     # middle branch on both
                               (15540.0, -15540.0),                   # exactly on both edges
                               (20000.0, 1000.0), (-20000.0, -1000.0),
                               (30000.0, -30000.0), (-1e5, 1e5)])
@pytest.mark.parametrize("acc", [(0.0, 0.0), (2.0, -3.0), (-4.0, 5.0)])
def test_kernel_vs_reference_all_tension_branches(paper_vehicle, F, acc):
    v = paper_vehicle
    _compare(v, acc[0], acc[1], F)
    _, tk, _ = kernel(v, acc[0], acc[1], F)
    tp = v.pretension
    for j, f in enumerate(F):
        t1, tn = tk[2 * j], tk[2 * j + 1]
        if tp - f / 2 <= 0:
            assert (t1, tn) == (0.0, f)
        elif tp + f / 2 <= 0:
            assert (t1, tn) == (-f, 0.0)
        else:
            assert (t1, tn) == (tp - f / 2, tp + f / 2)
        assert t1 >= 0 and tn >= 0 and tn - t1 == pytest.approx(f)


def test_branches_are_all_reached(paper_vehicle):
    """The three tension branches (slack front, slack rear, both taut) all occur."""
    seen = set()
    for f in np.linspace(-40000, 40000, 81):
        _, t, _ = kernel(paper_vehicle, 0, 0, (f, -f))
        seen.add("front slack" if t[0] == 0 else "rear slack" if t[1] == 0 else "taut")
    assert seen == {"front slack", "rear slack", "taut"}


# --------------------------------------------------------------------------------------------
# The checks of MODEL.md section 8
# --------------------------------------------------------------------------------------------
@settings(max_examples=200, deadline=None)
@given(ax=st.floats(-30.0, 30.0), ay=st.floats(-30.0, 30.0), f1=st.floats(-1e5, 1e5), f2=st.floats(-1e5, 1e5))
def test_total_load_is_weight_wheels_lifted_or_not(paper_vehicle, ax, ay, f1, f2):
    v = paper_vehicle
    p, _, lifts = kernel(v, ax, ay, (f1, f2))
    assert np.all(p >= 0.0)
    assert p.sum() == pytest.approx(v.mass * v.gravity, rel=1e-12)


@settings(max_examples=200, deadline=None)
@given(ax=st.floats(-15.0, 15.0), ay=st.floats(-8.0, 8.0), f1=st.floats(-12000, 12000), f2=st.floats(-12000, 12000))
def test_roll_moment_balances_m_ay_H(paper_vehicle, ax, ay, f1, f2):
    """sum P_ij y_j = -m a_y H: in a left turn (a_y > 0) the right track (y < 0) gains load."""
    v = paper_vehicle
    p, _, lifts = kernel(v, ax, ay, (f1, f2))
    if max(lifts) == 5:
        return                               # a track unloaded: rolling over, beyond the model
    _, y = shoe_xy(v)
    mg = v.mass * v.gravity
    assert np.sum(p * y) == pytest.approx(-v.mass * ay * v.cog_height, abs=1e-9 * mg)


def test_left_turn_loads_the_right_track(paper_vehicle):
    p0, _, _ = kernel(paper_vehicle)
    p, _, _ = kernel(paper_vehicle, 0.0, 2.0)
    assert np.all(p[:5] > p0[:5]) and np.all(p[5:] < p0[5:])
    assert p[:5].sum() - p0[:5].sum() == pytest.approx(13200 * 2.0 * 1.028 / 2.24, rel=1e-12)


@settings(max_examples=200, deadline=None)
@given(ax=st.floats(-15.0, 15.0), f1=st.floats(-12000, 12000), f2=st.floats(-12000, 12000))
def test_pitch_moment_balances_m_ax_H(paper_vehicle, ax, f1, f2):
    """With a_y = 0: sum P_ij x_ij = -m a_x H (accelerating loads the rear wheels), lifted
    wheels or not while each track has two wheels down (Decision 2 keeps the moment)."""
    v = paper_vehicle
    p, _, lifts = kernel(v, ax, 0.0, (f1, f2))
    if max(lifts) >= 4:
        return
    x, _ = shoe_xy(v)
    assert np.sum(p * x) == pytest.approx(-v.mass * ax * v.cog_height, abs=1e-9 * v.mass * v.gravity)


@pytest.mark.parametrize("ay", [-3.0, 1.5, 4.0])
def test_pitch_moment_with_lateral_acceleration(paper_vehicle, ay):
    """With a_y != 0 and the tracks' wheels at different x, alpha adds m a_y H (xo_1 - xo_2)/B."""
    v = paper_vehicle
    ax = 1.0
    p, _, lifts = kernel(v, ax, ay)
    assert lifts == (0, 0)
    x, _ = shoe_xy(v)
    xo1, xo2 = np.mean(v.right.wheel_x), np.mean(v.left.wheel_x)
    m, H = v.mass, v.cog_height
    expect = -m * ax * H + m * ay * H * (xo1 - xo2) / v.tread
    assert np.sum(p * x) == pytest.approx(expect, abs=1e-9 * m * v.gravity)


@pytest.mark.parametrize("L_G", [-7.5, -1.313, 0.3, 1.425, 12.0])
@pytest.mark.parametrize("case", [(0, 0, 0, 0), (2.5, -1.5, 9000, -4000), (-3, 3, -20000, 30000), (15, 0, 0, 0)])
def test_loads_do_not_depend_on_lever_origin(paper_vehicle, L_G, case):
    ax, ay, f1, f2 = case
    p0, t0, l0 = kernel(paper_vehicle, ax, ay, (f1, f2), 0.0)
    p1, t1, l1 = kernel(paper_vehicle, ax, ay, (f1, f2), L_G)
    np.testing.assert_allclose(p1, p0, rtol=1e-10, atol=1e-7)
    assert l1 == l0
    pn, _, _, _ = reference(paper_vehicle, ax, ay, (f1, f2), L_G)
    np.testing.assert_allclose(pn, p0, rtol=1e-10, atol=1e-7)


@pytest.mark.parametrize("wheel_x", [(1.3, 0.65, 0.0, -0.65, -1.3), (1.5, 0.4, -0.6, -1.3), (2.0, -2.0)])
def test_no_pretension_cog_midway_equal_shares(wheel_x):
    v = make_paper_vehicle(pretension=0.0, right=Track(-1.12, wheel_x, 21.5, 29.6, "right"),
                           left=Track(1.12, wheel_x, 21.5, 29.6, "left"))
    n = len(wheel_x)
    p, _, lifts = kernel(v)
    np.testing.assert_allclose(p, v.mass * v.gravity / (2 * n), rtol=1e-12)
    assert lifts == (0, 0)
    np.testing.assert_allclose(reference(v)[0], v.mass * v.gravity / (2 * n), rtol=1e-12)


def test_unequal_wheel_counts(paper_vehicle):
    """n_j replaces n where the tracks differ (MODEL.md section 8)."""
    v = make_paper_vehicle(left=Track(1.12, (1.4, 0.45, -0.5, -1.3), 21.5, 29.6, "left"))
    for case in [(0, 0, 0, 0), (1.0, -2.0, 5000, -3000), (-2, 1, 20000, -20000)]:
        _compare(v, case[0], case[1], case[2:])
        p, _, lifts = kernel(v, *case[:2], case[2:])
        if lifts == (0, 0):
            assert p.sum() == pytest.approx(v.mass * v.gravity, rel=1e-12)


@pytest.mark.parametrize("ax", [8.0, 12.0, 20.0, -8.0, -20.0])
def test_liftoff_redistributes_keeping_total_and_pitch_moment(paper_vehicle, ax):
    """MODEL.md section 8, Decision 2 (revised): a lifted wheel carries 0 and its load goes to the
    wheels of its track that stay down, keeping each track's total and, with two or more
    wheels down, its pitch moment; so sum(P) = m g with wheels lifted."""
    v = paper_vehicle
    pk, _, lk = kernel(v, ax, 0.0)
    pn, _, ln, r = reference(v, ax, 0.0)
    raw = np.concatenate(r.raw)
    assert np.all(pk >= 0.0)
    assert lk == ln and sum(lk) > 0
    assert lk == (int(np.sum(pk[:5] == 0.0)), int(np.sum(pk[5:] == 0.0)))
    np.testing.assert_allclose(pk, pn, rtol=1e-10, atol=1e-6)
    mg = v.mass * v.gravity
    assert pk.sum() == pytest.approx(mg, rel=1e-12)
    xw = np.array(v.right.wheel_x + v.left.wheel_x)
    for track in (slice(0, 5), slice(5, 10)):
        assert pk[track].sum() == pytest.approx(raw[track].sum(), rel=1e-12)
        if np.sum(pk[track] > 0) >= 2:
            assert (pk[track] * xw[track]).sum() == pytest.approx((raw[track] * xw[track]).sum(), rel=1e-9, abs=1e-6)
    # accelerating lifts front wheels, braking lifts rear wheels
    first, last = (0, 5) if ax > 0 else (4, 9)
    assert pk[first] == 0.0 and pk[last] == 0.0


def test_liftoff_on_a_single_wheel_and_rollover(paper_vehicle):
    """A track pitching over its last wheel puts its whole total on it; a track whose total is
    <= 0 carries nothing and the other track carries m g (sum(P) = m g still)."""
    v = paper_vehicle
    mg = v.mass * v.gravity
    pk, _, lk = kernel(v, 60.0, 0.0)          # 6 g: the rear wheel alone is down
    assert lk == (4, 4)
    assert pk[4] == pytest.approx(pk[:5].sum()) and pk[9] == pytest.approx(pk[5:].sum())
    assert pk.sum() == pytest.approx(mg, rel=1e-12)
    pk, _, lk = kernel(v, 0.0, 25.0)          # 2.5 g to the left: the left track is unloaded
    pn, _, ln, _ = reference(v, 0.0, 25.0)
    assert lk == ln and lk[1] == 5 and np.all(pk[5:] == 0.0)
    assert pk.sum() == pytest.approx(mg, rel=1e-12)
    np.testing.assert_allclose(pk, pn, rtol=1e-10, atol=1e-6)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ax=st.floats(-60, 60), ay=st.floats(-40, 40), f1=st.floats(-2e5, 2e5), f2=st.floats(-2e5, 2e5),
       wheels=st.integers(2, 7), tp=st.floats(0, 5e4))
def test_liftoff_kernel_vs_reference_random(paper_vehicle, ax, ay, f1, f2, wheels, tp):
    """The kernel's active set against the reference written from MODEL.md, over accelerations
    and tractive forces far past lift-off, wheel counts and pretensions; sum(P) = m g always."""
    xs = tuple(np.linspace(1.4, -1.3, wheels))
    v = paper_vehicle.replace(pretension=tp, right=Track(-1.12, xs, 21.5, 29.6, "right"),
                              left=Track(1.12, tuple(x + 0.07 for x in xs), 21.5, 29.6, "left"))
    pk, _, lk = kernel(v, ax, ay, (f1, f2))
    pn, _, ln, _ = reference(v, ax, ay, (f1, f2))
    assert lk == ln
    assert np.all(pk >= 0.0)
    scale = v.mass * v.gravity
    np.testing.assert_allclose(pk, pn, rtol=1e-9, atol=1e-9 * scale)
    assert pk.sum() == pytest.approx(scale, rel=1e-12)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(ax=st.floats(-30, 30), ay=st.floats(-30, 30), v=st.lists(st.floats(0, 5e4), min_size=4, max_size=4),
       lg=st.floats(-3, 3))
def test_load_table_reproduces_the_load_equations(paper_vehicle, paper_terrain, ax, ay, v, lg):
    """The kernel applies a table of the (affine) load equations: it must give what the
    equations themselves give (``affine_loads``) for any accelerations, tension pulls and L_G."""
    from trackforce.physics.loads import affine_loads, load_table
    par = pack(paper_vehicle, paper_terrain, Options(), 1e-3, lever_origin=lg)
    want = np.empty(10)
    affine_loads(par, ax, ay, *v, want)
    tab = load_table(par)
    got = tab @ np.array([1.0, ax, ay, *v])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-9 * float(np.abs(want).max()))
