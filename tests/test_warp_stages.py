"""Each Warp stage of ``trackforce.warp`` against the numba kernel's (or the reference model's) on
identical float64 inputs, to 1e-12 (issue 27): the scalar stages, the loads with lift-off and
rollover, and whole evaluations along a trajectory (history, contact windows, slip
displacement, shear, wrench) in both slip models, with re-evaluations, RK4 stages and a rebuild."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

pytest.importorskip("mujoco_warp", reason="the extra warp (mujoco-warp, warp-lang) is not installed")

from conftest import make_paper_vehicle  # noqa: E402
from trackforce.physics import fastmath  # noqa: E402
from trackforce.physics import layout as L  # noqa: E402
from trackforce.physics import loads as nloads  # noqa: E402
from trackforce.physics import reference as ref  # noqa: E402
from trackforce.physics import shear as nshear  # noqa: E402
from trackforce.physics import slip as nslip  # noqa: E402
from trackforce.physics import step as nstep  # noqa: E402
from trackforce.physics.history import (SYNC_ADVANCED, SYNC_INTERMEDIATE, SYNC_REBUILT, SYNC_SAME,  # noqa: E402
                                        new_state)
from trackforce.physics.packing import pack  # noqa: E402
from trackforce.physics.params import Options, Terrain  # noqa: E402

import warp_stages as ws  # noqa: E402
from kernels import Kernel3d  # noqa: E402
from test_reference_3d import noses_of  # noqa: E402

TOL = 1e-12


def close(warp, numba, what, scale=1.0):
    """|warp - numba| <= 1e-12 (|numba| + scale), elementwise (``scale``: the quantity's natural size)."""
    warp, numba = np.asarray(warp, float), np.asarray(numba, float)
    diff = np.abs(warp - numba)
    err = np.divide(diff, np.abs(numba) + scale, out=np.where(diff == 0.0, 0.0, np.inf), where=diff > 0.0)
    assert np.all(err <= TOL), f"{what}: worst relative difference {err.max():.3g} at {np.argmax(err)}"


def test_scalar_stages_equal_numba():
    rng = np.random.default_rng(27)
    n = 400
    x = np.concatenate([10.0 ** rng.uniform(-12, 1.7, n - 4), [0.0, 1.0 / 16.0, 38.0, 60.0]])
    vsx, vsy = rng.normal(0, 2, n), rng.normal(0, 2, n)
    vsx[:5] = 0.0
    vsy[:5] = 0.0
    veps = np.where(rng.random(n) < 0.2, 0.0, 0.01)
    vx, om = rng.normal(0, 5, n), rng.normal(0, 1, n)
    out = ws.scalars_of(np.column_stack([x, vsx, vsy, veps, vx, om]))
    close(out[:, 0], [fastmath.one_minus_exp(v) for v in x], "one_minus_exp", 0.0)
    close(out[:, 1], [nshear.unit_weight(fastmath.one_minus_exp(a), nshear.slip_speed(b, c, e))
                      for a, b, c, e in zip(x, vsx, vsy, veps)], "unit_weight", 0.0)
    close(out[:, 2], [nshear.track_resistance(0.1, 1e4, a, b, 1.1, e) for a, b, e in zip(vx, om, veps)],
          "track_resistance", 0.0)
    sv = np.array([nslip.cell_slip_velocity(a, b, c, 1.5, 0.7, -1.1) for a, b, c in zip(vx, vsx, om)])
    close(out[:, 3:5], sv, "cell_slip_velocity")
    close(out[:, 5:7], [ref.kinematics.body_velocity(a, b, c) for a, b, c in zip(x, vx, vsy)], "body_velocity")
    close(out[:, 7:9], [nloads.track_tensions(7770.0, 1e4 * v) for v in vsx], "track_tensions")
    close(out[:, 9], ref.shear_stress(2.0e5, 0.8, x, 0.075), "shear_stress (reference)", 0.0)


def test_loads_equal_numba_with_lift_off_and_rollover():
    vehicle = make_paper_vehicle()
    par = pack(vehicle, Terrain(), Options(), 1e-3)
    rng = np.random.default_rng(1)
    n = 600
    inputs = np.column_stack([rng.uniform(-20, 20, n), rng.uniform(-25, 25, n), rng.uniform(-9e4, 9e4, n),
                              rng.uniform(-9e4, 9e4, n)])
    ntot = L.shoes_num(par)
    o, ot = L.shoe_adr(par, L.SHOE_LOAD), L.G_T
    diag, lifts = ws.loads_of(par, inputs, L.diag_size(par), o, ot)
    seen = set()
    for k, (ax, ay, f1, f2) in enumerate(inputs):
        p, t = np.zeros(ntot), np.zeros(4)
        l1, l2 = nloads.normal_loads(par, ax, ay, f1, f2, p, t)
        assert tuple(lifts[k]) == (l1, l2)
        seen.add(min(l1, 1) + 2 * (l1 == vehicle.right.n or l2 == vehicle.left.n))
        close(diag[k, o:o + ntot], p, f"loads at {inputs[k]}", vehicle.mass * vehicle.gravity)
        close(diag[k, ot:ot + 4], t, f"tensions at {inputs[k]}", 1e4)
    assert seen >= {0, 1, 3}, "the inputs should reach no lift-off, lift-off and a rolling-over track"


def _speeds(t: float) -> tuple[float, float]:
    """Track speeds [m/s]: run-up, turn, reverse through zero, a stop longer than the horizon."""
    if t < 0.5:
        return 6.0 * t, 6.0 * t
    if t < 1.5:
        return 2.0, 4.0
    if t < 2.5:
        return 2.0 - 4.0 * (t - 1.5), 4.0 - 5.0 * (t - 1.5)
    if t < 3.0:
        return -2.0 * (3.0 - t) * 2, -1.0 * (3.0 - t) * 2
    return 0.0, 0.0


def _scales(par: np.ndarray, mg: float, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """The natural scale of each slot of diag and of the state: m g for forces and moments (sums
    of shoe terms of that size), 1 m/s / dt for the accelerations (differences of velocities over
    a step), 1 (m, m/s, rad, s) for the rest."""
    d = np.ones(L.diag_size(par))
    for slot in (L.G_FX, L.G_FY, L.G_MZ, L.G_FXB, L.G_FYB, L.G_F1, L.G_F2, L.G_R1, L.G_R2, *range(L.G_T, L.G_T + 4)):
        d[slot] = mg
    d[[L.G_AX, L.G_AY]] = 1.0 / dt
    n = L.shoes_num(par)
    for block in (L.SHOE_LOAD, L.SHOE_QX, L.SHOE_QY, L.SHOE_MZ):
        d[L.shoe_adr(par, block):L.shoe_adr(par, block) + n] = mg
    st = np.ones(L.state_doubles(int(par[L.P_KNOT_CAP])))
    st[[L.S_HEADF, L.S_HEADF + 1, L.S_PREVF, L.S_PREVF + 1]] = mg
    st[[L.S_HEADA, L.S_HEADA + 1]] = 1.0 / dt
    return d, st


@pytest.mark.parametrize("slip, iterations", [("paper", 0), ("material", 1)])
def test_evaluations_along_a_trajectory_equal_numba(slip, iterations):
    """The whole evaluation (history, windows, displacements, loads, shear, wrench) on the same
    hull states, integrated by semi-implicit Euler from the numba kernel's forces; the state and
    every output slot compared after each evaluation."""
    vehicle = make_paper_vehicle()
    dt = 1e-3
    par = pack(vehicle, Terrain(0.8, 0.06, 0.05), Options(slip=slip, history=0.8, load_iterations=iterations), dt)
    st, dq = new_state(par)
    diag = np.zeros(L.diag_size(par))
    warp = ws.WarpKernel(par, st.size, dq.size, diag.size)
    wild = L.cell_adr(par, L.CELL_BLOCKS)          # the window signals: the other track's travel is not set
    keep = np.ones(diag.size, bool)
    for col in range(L.columns_num(par)):
        j = int(par[int(par[L.P_COL_ADR]) + L.COL_SIZE * col + L.COL_TRACK])
        keep[wild + L.NSIG * col + L.SIG_S1 + 1 - j] = False
    dscale, sscale = _scales(par, vehicle.mass * vehicle.gravity, dt)
    x, y, psi, vxw, vyw, om = 0.0, 0.0, 0.3, 0.0, 0.0, 0.0
    m, iz = vehicle.mass, vehicle.yaw_inertia
    t = 0.0
    steps = 4200
    for k in range(steps + 1):
        vt1, vt2 = _speeds(t)
        when = SYNC_REBUILT if k in (0, 3100) else SYNC_ADVANCED
        tt = t + (10.0 if k >= 3100 else 0.0)      # a jump in time: the history starts again
        calls = [(when, tt)]
        if k % 700 == 350:                          # mj_forward twice, then RK4's midpoint stages
            calls += [(SYNC_SAME, tt), (SYNC_SAME, tt), (SYNC_INTERMEDIATE, tt + 0.5 * dt)]
        for code, time in calls:
            nstep.evaluate(par, st, dq, diag, time, x, y, psi, vxw, vyw, om, vt1, vt2)
            wdiag, wst = warp.evaluate(code, time, x, y, psi, vxw, vyw, om, vt1, vt2)
            assert wdiag[L.G_SYNC] == diag[L.G_SYNC] == code, f"step {k}: sync"
            close(wst, st, f"step {k}: state", sscale)
            close(wdiag[keep], diag[keep], f"step {k}: outputs", dscale[keep])
        vxw += dt * diag[L.G_FX] / m
        vyw += dt * diag[L.G_FY] / m
        om += dt * diag[L.G_MZ] / iz
        x, y, psi = x + dt * vxw, y + dt * vyw, psi + dt * om
        t = (k + 1) * dt


def _state_3d(rng, vehicle, t: float) -> ref.Hull3d:
    """A random 3-D state at t [s] (as tests/test_reference_3d.py draws them): track speeds, a slip
    near zero or large, pitch, roll and yaw rates, tilted normals, a terrain per shoe, some shoes
    and noses unloaded."""
    h = vehicle.cog_height

    def contact(x, y, z, loaded):
        polar, azimuth = rng.uniform(0.0, 1.0), rng.uniform(-math.pi, math.pi)
        normal = (math.sin(polar) * math.cos(azimuth), math.sin(polar) * math.sin(azimuth), math.cos(polar))
        terrain = Terrain(rng.uniform(0.2, 1.2), rng.uniform(0.01, 0.2), rng.uniform(0.0, 0.1))
        load = rng.uniform(1.0, 3.0e4) if loaded and rng.uniform() < 0.85 else 0.0
        return ref.Contact(load, (x + rng.uniform(-0.2, 0.2), y + rng.uniform(-0.1, 0.1), z), normal, terrain)

    shoes = tuple(contact(x, tr.y, -h + rng.uniform(-0.1, 0.1), True) for tr in vehicle.tracks for x in tr.wheel_x)
    noses = tuple(contact(x + dx, tr.y, -h + 0.3, rng.uniform() < 0.5) for tr in vehicle.tracks
                  for x, dx in ((tr.wheel_x[0], 0.4), (tr.wheel_x[-1], -0.4)))
    vt1, vt2 = rng.uniform(-6.0, 6.0, 2)
    slip = rng.choice([0.0, 1e-3, 3.0]) * rng.uniform(-1.0, 1.0, 2)
    v = (0.5 * (vt1 + vt2) + slip[0], slip[1], rng.uniform(-0.5, 0.5))
    return ref.Hull3d(t, v, tuple(rng.uniform(-1.0, 1.0, 3)), (vt1, vt2), shoes, noses)


@pytest.mark.parametrize("slip", ["paper", "material"])
def test_3d_evaluations_equal_numba(slip):
    """The 3-D hull's evaluation (``hull3d.evaluate_3d``: history in the hull's plane, windows by
    travel, the hold, contact-plane forces, noses, pulls, wrench) on random contact states one
    step apart, with mj_forward's repeats, RK4's midpoint stages and a jump in time; the state
    and every output slot against the numba kernel's."""
    vehicle = make_paper_vehicle()
    dt = 2e-3
    kernel = Kernel3d(vehicle, Terrain(), Options(slip=slip, slip_speed_eps=0.0169, history=2.0), dt,
                      noses_of(vehicle))
    warp = ws.WarpKernel(kernel.par, kernel.st.size, kernel.dq.size, kernel.diag.size)
    par = kernel.par
    wild = L.cell_adr(par, L.CELL_BLOCKS)          # the window signals: the other track's travel is not set
    keep = np.ones(kernel.diag.size, bool)
    for col in range(L.columns_num(par)):
        j = int(par[int(par[L.P_COL_ADR]) + L.COL_SIZE * col + L.COL_TRACK])
        keep[wild + L.NSIG * col + L.SIG_S1 + 1 - j] = False
    mg = vehicle.mass * vehicle.gravity
    dscale, sscale = _scales(par, mg, dt)
    n = L.shoes_num(par)
    for block, count in ((L.CONTACT_RES, 1), (L.CONTACT_F, 3), (L.CONTACT_MN, 1)):   # forces [N], moments [N m]
        dscale[L.contact_adr(par, block):L.contact_adr(par, block) + count * n] = mg
    dscale[L.nose_adr(par, L.NOSEC_F):L.nose_adr(par, L.NOSEC_F) + 3 * L.NOSES] = mg
    dscale[[L.G_FZB, L.G_MXB, L.G_MYB, *range(L.G_PULL, L.G_PULL + 4)]] = mg
    rng = np.random.default_rng(27)
    hull = _state_3d(rng, vehicle, 0.0)
    for k in range(400):
        t = k * dt + (10.0 if k >= 300 else 0.0)  # a jump in time: the history starts again
        when = SYNC_REBUILT if k in (0, 300) else SYNC_ADVANCED
        if k % 3 == 0:                             # a new contact state now and then, else the same
            hull = _state_3d(rng, vehicle, t)
        calls = [(when, t)]
        if k % 50 == 25:                           # mj_forward twice, then RK4's midpoint stage
            calls += [(SYNC_SAME, t), (SYNC_SAME, t), (SYNC_INTERMEDIATE, t + 0.5 * dt)]
        for code, time in calls:
            at = dataclasses.replace(hull, t=time)
            kernel._inputs(at)
            inputs = kernel.diag.copy()
            kernel.evaluate(at)
            wdiag, wst = warp.evaluate_3d(code, time, at.v, at.w, at.Vt[0], at.Vt[1], inputs)
            assert wdiag[L.G_SYNC] == kernel.diag[L.G_SYNC] == code, f"step {k}: sync"
            close(wst, kernel.st, f"step {k}: state", sscale)
            close(wdiag[keep], kernel.diag[keep], f"step {k}: outputs", dscale[keep])
