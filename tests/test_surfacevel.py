"""The 3-D peer, tools/surfacevel: MuJoCo's surfacevel tank with the paper's mass and track geometry."""

from __future__ import annotations

import math
import os
import runpy
import types

import mujoco
import numpy as np
import pytest

from conftest import LEFT_X, RIGHT_X

HERE = os.path.dirname(os.path.abspath(__file__))
PEER_PY = os.path.join(HERE, os.pardir, "tools", "surfacevel", "peer.py")
SHOE_HALF = 0.207          # pl / 2, m


@pytest.fixture(scope="module")
def peer():
    return types.SimpleNamespace(**runpy.run_path(PEER_PY))    # tools/ is not a package


def _drive(peer, right, left, seconds=2.0, ground="flat"):
    model, data = peer.load(ground)
    yaw0 = peer.yaw(data)
    peer.set_speeds(model, data, right, left)
    mujoco.mj_step(model, data, nstep=int(round(seconds / model.opt.timestep)))
    assert np.all(np.isfinite(data.qpos)) and all(w.number == 0 for w in data.warning)
    return model, data, yaw0


def test_the_tank_has_the_papers_mass_tread_and_contact_length(peer):
    model = mujoco.MjModel.from_xml_path(peer.XML)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    hull = model.body("hull").id
    assert model.body_subtreemass[hull] == 13200.0 and np.array_equal(model.body_inertia[hull], [9000, 20000, 22325])
    assert np.allclose(data.subtree_com[hull], [0, 0, 1.028])
    for side, xs, y in (("right", RIGHT_X, -1.12), ("left", LEFT_X, 1.12)):
        g = model.geom(f"track_{side}")
        lead, trail = xs[0] + SHOE_HALF, xs[-1] - SHOE_HALF         # the contact span, MODEL.md section 5
        assert g.size[0] * 2 == pytest.approx(lead - trail) and g.pos[0] == pytest.approx((lead + trail) / 2)
        assert g.pos[1] == y and data.geom_xpos[g.id][2] - g.size[2] == pytest.approx(0.0)   # on the ground
        assert g.friction[0] == 0.9 and g.condim[0] == 3
    assert model.geom("floor").friction[0] == 0.9


def test_surface_velocities_need_the_flag(peer):
    model = mujoco.MjModel.from_xml_path(peer.XML)
    assert not model.flg_surfacevel            # compiled with the belts at rest
    data = mujoco.MjData(model)
    peer.set_speeds(model, data, 3.0, 3.0)
    mujoco.mj_step(model, data, nstep=1000)
    assert abs(data.qvel[0]) < 1e-9            # written at run time, ignored without the flag
    model.flg_surfacevel = 1
    mujoco.mj_step(model, data, nstep=1000)
    assert data.qvel[0] == pytest.approx(3.0, rel=1e-3)
    assert peer.load(settle_s=0.0)[0].flg_surfacevel


def test_straight_and_turning(peer):
    model, data, yaw0 = _drive(peer, 3.0, 3.0)
    assert peer.body_velocity(data)[0] == pytest.approx(3.0, rel=1e-3) and abs(peer.yaw(data) - yaw0) < 0.01
    for right, left, sign in ((2.0, 4.0, -1), (4.0, 2.0, +1)):       # the faster track turns it away
        model, data, yaw0 = _drive(peer, right, left)
        assert sign * (peer.yaw(data) - yaw0) > 0.02


def test_the_step_steer_turns_right_far_less_than_the_paper_model(peer):
    run = peer.step_steer(duration=6.0)
    assert np.all(np.diff(run["t"]) > 0) and run["speed"][2900] == pytest.approx(5.56, rel=0.01)
    late = run["omega"][run["t"] > 3.5]
    assert np.all(late < 0.0) and math.degrees(late.mean()) > -0.6 * 35.3   # the paper model: -35.3 deg/s


def test_over_the_bumps_the_normal_forces_carry_the_weight(peer):
    model, data = peer.load("bumps")
    peer.set_speeds(model, data, 3.0, 3.0)
    mujoco.mj_step(model, data, nstep=1000)
    total = []
    for _ in range(400):                        # 4 s, 12 m of bumps: the mean, not the spikes
        mujoco.mj_step(model, data, nstep=10)
        total.append(peer.normal_force(model, data))
    assert np.all(np.isfinite(data.qpos)) and data.qpos[0] > 14.0
    assert np.mean(total) == pytest.approx(13200 * 9.81, rel=0.05)


def test_timings_run(peer):
    assert peer.surfacevel_nstep_us(50) > 0.0 and peer.surfacevel_hfield_nstep_us(50) > 0.0
    with pytest.raises(ValueError, match="leave the bumps"):
        peer.surfacevel_hfield_nstep_us(10**6)
