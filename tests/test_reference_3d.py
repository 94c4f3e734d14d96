"""The 3-D hull's numba stages (``physics.hull3d.evaluate_3d``) against their plain NumPy twin
(``reference.evaluate_3d``, MODEL.md section 13), and the properties section 13 promises.

Tolerances. The kernel and the twin share the discretisation (the knots, the trapezoids, the
window's interpolation), so they differ by rounding only: the order of the sums, the kernel's
1 - e^(-x) polynomial (1e-14 relative) against expm1, hypot against a square root. Measured:
1e-10 N on shoe forces of 1e4 N after 300 steps; forces are held to 1e-9 of mu m g (a moment to
1e-9 of mu m g times 1 m), slip displacements to 1e-12 m.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from conftest import make_paper_vehicle
from kernels import Kernel, Kernel3d
from trackforce.physics import reference as ref
from trackforce.physics.params import Noses, Options, Terrain, Track

RTOL = 1e-9
MU_MAX = 1.2                                        # the largest friction the states draw


def vehicle_with(right_wheels: int, left_wheels: int, cells=(2, 2)):
    """The Table 1 vehicle with n_j wheels spread over the same length on each track."""
    return make_paper_vehicle(
        cells=cells,
        right=Track(-1.12, tuple(np.linspace(1.355, -1.313, right_wheels)), 21.5, 29.6, "right"),
        left=Track(1.12, tuple(np.linspace(1.425, -1.243, left_wheels)), 21.5, 29.6, "left"))


VEHICLES = [make_paper_vehicle(), vehicle_with(4, 6, (3, 1)), vehicle_with(3, 3, (1, 2))]


def noses_of(vehicle) -> Noses:
    """The noses' directions of the vehicle's runs: backwards down the approach run at theta_f
    (front), backwards up the departure run at theta_r (rear)."""
    dirs = []
    for tr in vehicle.tracks:
        f, r = math.radians(tr.approach_deg), math.radians(tr.departure_deg)
        dirs += [(-math.cos(f), 0.0, -math.sin(f)), (-math.cos(r), 0.0, math.sin(r))]
    return Noses(tuple(dirs))


def shoe_places(vehicle):
    """(x, y) of each shoe's wheel, right track front to rear, then left."""
    return [(x, tr.y) for tr in vehicle.tracks for x in tr.wheel_x]


def nose_places(vehicle):
    """(x, y, z) of a nose contact near each run's end (``params.NOSE_NAMES`` order)."""
    h = vehicle.cog_height
    return [(x + dx, tr.y, -h + 0.3) for tr in vehicle.tracks
            for x, dx in ((tr.wheel_x[0], 0.4), (tr.wheel_x[-1], -0.4))]


def unit(polar: float, azimuth: float):
    """The unit normal tilted by ``polar`` [rad] from the hull's z axis towards ``azimuth``."""
    return (math.sin(polar) * math.cos(azimuth), math.sin(polar) * math.sin(azimuth), math.cos(polar))


def scale(vehicle) -> float:
    """mu m g [N] at the largest friction drawn: the force scale the tolerances are relative to."""
    return MU_MAX * vehicle.mass * vehicle.gravity


# --------------------------------------------------------------------------------------------
# Random 3-D states
# --------------------------------------------------------------------------------------------
terrains = st.builds(Terrain, st.floats(0.2, MU_MAX), st.floats(0.01, 0.2), st.floats(0.0, 0.1))
loads = st.one_of(st.just(0.0), st.floats(1.0, 3.0e4))
normals = st.one_of(st.builds(unit, st.one_of(st.just(0.0), st.floats(0.0, 1.2)), st.floats(-math.pi, math.pi)),
                    st.sampled_from([(1.0, 0.0, 0.0), (-1.0, 0.0, 0.0)]))    # along x: t is z's projection
rates = st.one_of(st.just(0.0), st.floats(-1.0, 1.0))
slips = st.one_of(st.just(0.0), st.floats(-1e-3, 1e-3), st.floats(-6.0, 6.0))


@st.composite
def contacts(draw, places, loaded=loads):
    return tuple(ref.Contact(draw(loaded), (x + draw(st.floats(-0.2, 0.2)), y + draw(st.floats(-0.1, 0.1)), z),
                             draw(normals), draw(terrains)) for x, y, z in places)


@st.composite
def states(draw, vehicle, t: float):
    """A 3-D state at time t [s]: track speeds, a slip near zero or large (or exactly none: the
    hull at the tracks' common speed, no turning), pitch, roll and yaw rates, tilted normals, a
    terrain per shoe, loads zero or not, noses loaded and not."""
    h = vehicle.cog_height
    shoes = draw(contacts([(x, y, -h + draw(st.floats(-0.1, 0.1))) for x, y in shoe_places(vehicle)]))
    noses = draw(contacts(nose_places(vehicle), st.one_of(st.just(0.0), st.floats(1.0, 1.0e4))))
    if draw(st.integers(0, 5)) == 0:                     # no slip at all: every cell's Vs = 0
        vt = draw(st.floats(-6.0, 6.0))
        return ref.Hull3d(t, (vt, 0.0, 0.0), (0.0, 0.0, 0.0), (vt, vt), shoes, noses)
    vt1, vt2 = draw(st.floats(-6.0, 6.0)), draw(st.floats(-6.0, 6.0))
    v = (0.5 * (vt1 + vt2) + draw(slips), draw(slips), draw(st.floats(-0.5, 0.5)))
    return ref.Hull3d(t, v, (draw(rates), draw(rates), draw(rates)), (vt1, vt2), shoes, noses)


def assert_same(vehicle, a: ref.Outputs3d, b: dict, step=None):
    """The twin's outputs ``a`` against the kernel's ``b``, field by field."""
    force = dict(rtol=RTOL, atol=RTOL * scale(vehicle))
    length = dict(rtol=RTOL, atol=1e-12)
    for name in ("j", "J", "slip"):
        np.testing.assert_allclose(getattr(a, name), b[name], **length, err_msg=f"{name} at step {step}")
    for name in ("Vsx", "Vsy", "shear", "ux", "uy"):
        np.testing.assert_allclose(getattr(a, name), b[name], rtol=RTOL, atol=1e-12, err_msg=f"{name} at step {step}")
    for name in ("Qx", "Qy", "Mz"):
        np.testing.assert_allclose(getattr(a.forces, name), b[name], **force, err_msg=f"{name} at step {step}")
    for name in ("F", "R", "R_shoe", "contact_force", "contact_moment", "nose_force", "T", "pulls", "wrench"):
        np.testing.assert_allclose(np.asarray(getattr(a, name)), b[name], **force, err_msg=f"{name} at step {step}")
    assert a.lifts == b["lifts"], step


def pair(vehicle, slip: str, v_eps: float, dt: float = 2e-3, history: float = 2.0, terrain=Terrain()):
    """The twin's model and the kernel of ``vehicle`` with the same options."""
    options = Options(slip=slip, slip_speed_eps=v_eps, history=history)
    noses = noses_of(vehicle)
    return ref.Model3d.of(vehicle, options, dt, noses), Kernel3d(vehicle, terrain, options, dt, noses)


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=st.data(), vehicle=st.sampled_from(VEHICLES), slip=st.sampled_from(["paper", "material"]),
       v_eps=st.sampled_from([0.0, 1e-4, 0.0169]), steps=st.integers(1, 4))
def test_the_kernel_is_its_twin_on_random_states(data, vehicle, slip, v_eps, steps):
    """A few evaluations one step apart, each at a random state (section 13: the kernel takes
    MuJoCo's contacts as they come), from the steady pre-history of the first."""
    model, kernel = pair(vehicle, slip, v_eps)
    memory = None
    for n in range(steps):
        hull = data.draw(states(vehicle, n * model.dt))
        a, memory = ref.evaluate_3d(model, memory, hull)
        b = kernel.evaluate(hull)
        assert_same(vehicle, a, b, n)
        c = model.cells                                  # section 13: Vs at the ground point, v + w x r
        r = np.c_[c.xc, c.yc, np.array([sh.point[2] for sh in hull.shoes])[c.shoe]]
        ground = np.asarray(hull.v) + np.cross(hull.w, r)
        np.testing.assert_allclose(b["Vsx"], ground[:, 0] - np.asarray(hull.Vt)[c.track], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(b["Vsy"], ground[:, 1], rtol=1e-12, atol=1e-12)


# --------------------------------------------------------------------------------------------
# Whole trajectories: the history in the hull's plane
# --------------------------------------------------------------------------------------------
def trajectory(vehicle, kind: str, seed: int, dt: float, steps: int):
    """``steps`` states dt [s] apart along a smooth random manoeuvre: a turn with pitch and roll
    oscillations (``turn``), a track running backwards through zero (``reversal``), a pivot, or
    a stop: the tracks at exactly zero from 0.2 s while the hull slides to rest at 0.45 s (``stop``),
    or to a creep at 0.1 mm/s (``creep``). Loads
    breathe by 30 %, normals tilt, a shoe leaves the ground now and then, noses touch down."""
    rng = np.random.default_rng(seed)
    h = vehicle.cog_height
    places, n_shoes = shoe_places(vehicle), vehicle.right.n + vehicle.left.n
    base = rng.uniform(0.6, 1.0, n_shoes) * vehicle.mass * vehicle.gravity / n_shoes
    phase = rng.uniform(0, 2 * math.pi, (n_shoes, 3))
    ground = [Terrain(rng.uniform(0.4, MU_MAX), rng.uniform(0.03, 0.12), rng.uniform(0.0, 0.05)) for _ in places]
    speed = rng.uniform(2.0, 5.0)
    out = []
    for n in range(steps):
        t = n * dt
        wob = math.sin(2 * math.pi * 1.5 * t)
        vt = [speed, speed]
        if kind == "turn":
            vt = [speed + 0.8 * min(t / 0.2, 1.0), speed - 0.8 * min(t / 0.2, 1.0)]
        elif kind == "reversal":
            vt = [speed * (1.0 - 2.5 * t / (steps * dt)), speed]
        elif kind == "pivot":
            vt = [2.0 * min(t / 0.1, 1.0), -2.0 * min(t / 0.1, 1.0)]
        elif kind in ("stop", "creep"):
            vt = [max(speed * (1.0 - t / 0.2), 1e-4 if kind == "creep" else 0.0)] * 2
        ramp = max(1.0 - t / 0.45, 1e-4 / speed if kind == "creep" else 0.0) if kind in ("stop", "creep") else 1.0
        v = ramp * np.array([0.5 * (vt[0] + vt[1]) + 0.2 * wob, 0.15 * math.cos(5 * t), 0.05 * wob])
        w = ramp * np.array([0.3 * math.sin(9 * t), 0.4 * math.cos(7 * t), (vt[0] - vt[1]) / 2.24 * 0.8])
        shoes = tuple(ref.Contact(0.0 if (n // 40 + k) % 7 == 0 else base[k] * (1 + 0.3 * math.sin(11 * t + phase[k, 0])),
                                  (x, y, -h + 0.03 * math.sin(13 * t + phase[k, 1])),
                                  unit(0.25 * (1 + math.sin(3 * t + phase[k, 2])), phase[k, 2]), ground[k])
                      for k, (x, y) in enumerate(places))
        noses = tuple(ref.Contact(max(0.0, 4e3 * math.sin(17 * t + k)), p, unit(0.3, k), ground[0])
                      for k, p in enumerate(nose_places(vehicle)))
        out.append(ref.Hull3d(t, tuple(v), tuple(w), tuple(vt), shoes, noses))
    return out


TRAJECTORIES = [  # kind, slip model, vehicle, seed
    ("turn", "paper", 0, 1), ("turn", "material", 0, 2), ("reversal", "paper", 1, 3), ("reversal", "material", 2, 4),
    ("pivot", "material", 0, 5), ("stop", "paper", 0, 6), ("stop", "material", 1, 7),
]


@pytest.mark.parametrize("kind,slip,vehicle,seed", TRAJECTORIES)
def test_the_kernel_is_its_twin_along_a_trajectory(kind, slip, vehicle, seed):
    """300 evaluations 2 ms apart: the twin's memory (psi~, X~, Y~ and the knots) follows the
    kernel's, every cell's window and slip displacement and every force agree at every step."""
    v = VEHICLES[vehicle]
    model, kernel = pair(v, slip, 0.0169)
    memory = None
    for n, hull in enumerate(trajectory(v, kind, seed, model.dt, 300)):
        a, memory = ref.evaluate_3d(model, memory, hull)
        b = kernel.evaluate(hull)
        assert b["status"] == 0 and b["knots"] < b["knot_cap"], n     # (a ring that is full drops knots)
        assert b["psi"] == pytest.approx(memory.last.psi, rel=1e-12, abs=1e-14), n
        assert_same(v, a, b, n)
    if kind == "stop":                                   # the hold acted: slip below v_eps, j > 0
        assert np.all(np.hypot(a.Vsx, a.Vsy) < model.v_eps) and np.all(a.j > 1e-3)


def test_a_creeping_track_keeps_its_window_whatever_the_horizon():
    """Section 13: no horizon, knots by travel alone. A track creeping at 0.1 mm/s for 1.4 s
    with T_h = 0.5 s: its ring (sized by the contact span, not by T_h) never fills, and every
    window and force is still the twin's, which keeps every knot (with knots in time every
    T_h/120 and a ring of N + 2, it filled after 1 s and capped the rear cells' windows)."""
    v = VEHICLES[0]
    model, kernel = pair(v, "paper", 0.0169, history=0.5)
    memory = None
    for n, hull in enumerate(trajectory(v, "creep", 8, model.dt, 700)):
        a, memory = ref.evaluate_3d(model, memory, hull)
        b = kernel.evaluate(hull)
        assert b["status"] == 0 and b["knots"] < b["knot_cap"], n
        assert_same(v, a, b, n)
    assert b["knot_cap"] > model.rule.horizon / model.dt + 2


# --------------------------------------------------------------------------------------------
# Properties (section 13)
# --------------------------------------------------------------------------------------------
extreme = st.one_of(st.just(0.0), st.floats(-1e-300, 1e-300), st.floats(-50.0, 50.0))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(data=st.data(), slip=st.sampled_from(["paper", "material"]), v_eps=st.sampled_from([0.0, 1e-6, 0.0169]),
       steps=st.integers(1, 3))
def test_forces_lie_in_the_tangent_planes_and_below_friction(data, slip, v_eps, steps):
    """Never NaN; each shoe's force lies in its contact's tangent plane (F . n = 0 to rounding)
    with |F| <= mu P + |R|; a nose's force is normal to its contact normal and <= mu N. Over
    states as extreme as MuJoCo could hand over: slip speeds of 1e-300 m/s, v_eps = 0, 50 m/s."""
    vehicle = VEHICLES[0]
    _, kernel = pair(vehicle, slip, v_eps)
    for n in range(steps):
        hull = data.draw(states(vehicle, n * kernel.dt))
        if data.draw(st.booleans()):
            hull = ref.Hull3d(hull.t, tuple(data.draw(extreme) for _ in range(3)),
                              tuple(data.draw(extreme) for _ in range(3)), (data.draw(extreme), data.draw(extreme)),
                              hull.shoes, hull.noses)
        b = kernel.evaluate(hull)
        for name, value in b.items():
            assert np.all(np.isfinite(value)), (name, n)
        for contacts_, forces, extra in ((hull.shoes, b["contact_force"], np.abs(b["R_shoe"])),
                                         (hull.noses, b["nose_force"], 0.0)):
            normal = np.array([c.normal for c in contacts_])
            cap = np.array([c.terrain.friction * c.load for c in contacts_]) + extra
            size = np.linalg.norm(forces, axis=1)
            assert np.all(np.abs(np.sum(forces * normal, axis=1)) <= 1e-12 * (size + 1.0)), n
            assert np.all(size <= cap * (1 + 1e-12)), n


def level(hull: ref.Hull3d, P) -> ref.Hull3d:
    """``hull`` on flat level ground: normal (0, 0, 1), one terrain, the contact points under the
    wheels' track lines, the shoe loads P [N], no pitch or roll rate and no noses touching."""
    shoes = tuple(ref.Contact(p, (c.point[0], y, c.point[2]), (0.0, 0.0, 1.0), Terrain(0.8, 0.06, 0.04))
                  for p, c, (_, y) in zip(P, hull.shoes, shoe_places(VEHICLES[0])))
    noses = tuple(ref.Contact(0.0, c.point, c.normal) for c in hull.noses)
    return ref.Hull3d(hull.t, (hull.v[0], hull.v[1], 0.0), (0.0, 0.0, hull.w[2]), hull.Vt, shoes, noses)


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_on_level_ground_sliding_it_is_the_planar_model(slip):
    """With a level normal, no pitch or roll rate and |Vs| >> v_eps at every cell (the tracks
    spin 2.5 m/s or more faster than the ground under them), the 3-D stages give the planar model's shoe
    forces, track forces and wrench to 1e-9 of mu m g, and its slip displacements to 1e-12 m:
    the hold term is s (1 - |Vs| / |Vs|_reg) <= s (v_eps / |Vs|)^2 / 2 = 2e-10 s at v_eps =
    5e-5 m/s. The planar kernel is given the pose of the 3-D hull's plane (psi~, X~, Y~)."""
    v, eps, terrain = VEHICLES[0], 5e-5, Terrain(0.8, 0.06, 0.04)
    model, kernel = pair(v, slip, eps, history=30.0, terrain=terrain)
    planar = Kernel(v, terrain, Options(slip=slip, slip_speed_eps=eps, history=30.0), model.dt)
    memory = None
    force = dict(rtol=RTOL, atol=RTOL * scale(v))
    for n, hull in enumerate(trajectory(v, "turn", 8, model.dt, 250)):
        hull = ref.Hull3d(hull.t, (1.0 + 0.3 * math.sin(6 * hull.t), hull.v[1], 0.0), hull.w,
                          (hull.Vt[0] + 3.5, hull.Vt[1] + 3.5), hull.shoes, hull.noses)
        now = ref.next_sample_3d(slip, memory.last, memory.velocity, memory.omega, hull.t, (*hull.v[:2], *hull.Vt),
                                 hull.w[2]) if memory else None
        pose = (now.A, now.B, now.psi) if now and slip == "material" else (0.0, 0.0, now.psi if now else 0.0)
        p = planar.eval(hull.t, hull.v[0], hull.v[1], hull.w[2], *hull.Vt, *pose)
        flat = level(hull, p["P"])
        a, memory = ref.evaluate_3d(model, memory, flat)
        b = kernel.evaluate(flat)
        assert np.min(np.hypot(b["Vsx"], b["Vsy"])) > 2.5
        np.testing.assert_allclose(b["j"], p["j"], rtol=1e-12, atol=1e-12)
        for q in ("Qx", "Qy", "Mz"):
            np.testing.assert_allclose(b[q], p[q], **force)
            np.testing.assert_allclose(getattr(a.forces, q), p[q], **force)
        np.testing.assert_allclose([*b["F"], *b["R"]], [*p["F"], *p["R"]], **force)
        np.testing.assert_allclose(np.array(b["wrench"])[[0, 1, 5]], p["body"], **force)
        np.testing.assert_allclose(b["contact_force"][:, 2], 0.0, atol=1e-12)


@settings(max_examples=80, deadline=None)
@given(slip=st.sampled_from(["paper", "material"]), vx=st.floats(-6.0, 6.0), vy=st.floats(-3.0, 3.0),
       wz=st.floats(-1.5, 1.5), vt1=st.floats(-9.0, 9.0), vt2=st.floats(-9.0, 9.0))
def test_on_level_ground_any_steady_slide_is_the_planar_model(slip, vx, vy, wz, vt1, vt2):
    """The same at random steady states (section 5's pre-history) whose every cell slips faster
    than 2.5 m/s: shoe forces to 1e-9 of mu m g, slip displacements to 1e-12 m."""
    v, eps, terrain = VEHICLES[0], 5e-5, Terrain(0.8, 0.06, 0.04)
    c = ref.cells(v)
    assume(np.min(np.hypot(vx - c.yc * wz - np.array([vt1, vt2])[c.track], vy + c.xc * wz)) > 2.5)
    _, kernel = pair(v, slip, eps, history=30.0, terrain=terrain)
    p = Kernel(v, terrain, Options(slip=slip, slip_speed_eps=eps, history=30.0), kernel.dt).eval(
        0.0, vx, vy, wz, vt1, vt2)
    shoes = tuple(ref.Contact(0.0, (x, y, -v.cog_height), (0.0, 0.0, 1.0)) for x, y in shoe_places(v))
    noses = tuple(ref.Contact(0.0, q, (0.0, 0.0, 1.0)) for q in nose_places(v))
    b = kernel.evaluate(level(ref.Hull3d(0.0, (vx, vy, 0.0), (0.0, 0.0, wz), (vt1, vt2), shoes, noses), p["P"]))
    np.testing.assert_allclose(b["j"], p["j"], rtol=1e-12, atol=1e-12)
    for q in ("Qx", "Qy", "Mz"):
        np.testing.assert_allclose(b[q], p[q], rtol=RTOL, atol=RTOL * scale(v))


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_at_zero_slip_speed_the_force_is_along_the_slip_displacement(slip):
    """A turn with slip, then the hull at exactly the tracks' common speed, no turning: every
    cell's slip velocity is zero and its force is the hold's alone, -mu P_cell (1 - e^(-j/K))
    J / |J| with J in the hull frame (the material model's turned by -psi~): exactly the slip
    displacement's direction, and a shoe on level ground carries sum -mu P_cell s J / |J|."""
    v = VEHICLES[0]
    model, kernel = pair(v, slip, 0.0169)
    memory = None
    for hull in trajectory(v, "turn", 9, model.dt, 150):
        a, memory = ref.evaluate_3d(model, memory, hull)
        kernel.evaluate(hull)
    still = ref.Hull3d(hull.t + model.dt, (3.0, 0.0, 0.0), (0.0, 0.0, 0.0), (3.0, 3.0), hull.shoes, hull.noses)
    a, memory = ref.evaluate_3d(model, memory, still)
    b = kernel.evaluate(still)
    assert np.all(b["Vsx"] == 0.0) and np.all(b["Vsy"] == 0.0) and np.all(b["j"] > 1e-3)
    c, s = (math.cos(b["psi"]), math.sin(b["psi"])) if slip == "material" else (1.0, 0.0)
    if slip == "material":
        assert abs(b["psi"]) > 0.05                     # the plane's frame has turned
    jx, jy = c * b["J"][:, 0] + s * b["J"][:, 1], c * b["J"][:, 1] - s * b["J"][:, 0]
    np.testing.assert_allclose(b["ux"], -b["shear"] * jx / b["j"], rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(b["uy"], -b["shear"] * jy / b["j"], rtol=1e-14, atol=1e-15)
    cells = model.cells
    mu = np.array([sh.terrain.friction for sh in still.shoes])
    per_cell = (mu * b["P"])[cells.shoe] / np.bincount(cells.shoe)[cells.shoe]
    np.testing.assert_allclose(b["Qx"], np.bincount(cells.shoe, per_cell * b["ux"]), rtol=1e-12,
                               atol=1e-12 * scale(v))
    assert_same(v, a, b)
    np.testing.assert_allclose(np.hypot(b["ux"], b["uy"]), -np.expm1(-b["j"] / np.array(
        [sh.terrain.shear_modulus for sh in still.shoes])[cells.shoe]), rtol=1e-13)   # |u| = s(j), Eq. 56


def test_the_twin_rejects_what_it_cannot_evaluate():
    """The memory is one step old (evaluating at another time would integrate the wrong interval),
    dt is a step, and a hull names a contact for every shoe."""
    v = VEHICLES[0]
    model, _ = pair(v, "paper", 0.0169)
    hull = trajectory(v, "turn", 1, model.dt, 1)[0]
    _, memory = ref.evaluate_3d(model, None, hull)
    with pytest.raises(ValueError, match="one step"):
        ref.evaluate_3d(model, memory, ref.Hull3d(hull.t + 2 * model.dt, hull.v, hull.w, hull.Vt, hull.shoes,
                                                  hull.noses))
    with pytest.raises(ValueError, match="dt must be"):
        ref.Model3d.of(v, model.options, 0.0, model.noses)
    with pytest.raises(ValueError, match="hull.shoes must hold 10 contacts"):
        ref.evaluate_3d(model, None, ref.Hull3d(hull.t, hull.v, hull.w, hull.Vt, hull.shoes[:9], hull.noses))
