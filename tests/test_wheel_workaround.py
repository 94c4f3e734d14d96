"""The benchmark's peer, tools/wheel_workaround: the paper's hull on 2 x 5 driven wheels."""

from __future__ import annotations

import importlib.util
import os

import mujoco
import numpy as np
import pytest

from conftest import LEFT_X, RIGHT_X

HERE = os.path.dirname(os.path.abspath(__file__))
PEER_PY = os.path.join(HERE, os.pardir, "tools", "wheel_workaround", "peer.py")


@pytest.fixture(scope="module")
def peer():
    spec = importlib.util.spec_from_file_location("wheel_workaround_peer", PEER_PY)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _drive(peer, right, left, seconds=2.0):
    """Settle, drive at (right, left) m/s; return model, data, start yaw, start xy, vx history."""
    model, data = peer.load()
    yaw0, xy0 = peer.yaw(data), data.qpos[0:2].copy()
    peer.set_speeds(model, data, right, left)
    vx = []
    for _ in range(int(round(seconds / model.opt.timestep))):
        mujoco.mj_step(model, data)
        vx.append(peer.body_velocity(data)[0])
    return model, data, yaw0, xy0, np.array(vx)


def _assert_clean(data):
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    assert [w.number for w in data.warning] == [0] * len(data.warning)


def test_model_compiles_with_the_papers_mass_properties(peer):
    model = mujoco.MjModel.from_xml_path(peer.XML)
    assert model.opt.timestep == 0.001
    assert model.nu == 10 and model.nv == 6 + 10
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    hull = model.body("hull").id
    assert model.body_subtreemass[hull] == pytest.approx(13200.0)
    com = data.subtree_com[hull]
    assert np.allclose(com, data.xpos[hull], atol=1e-6)        # CoG at the hull origin...
    assert com[2] == pytest.approx(1.028, abs=1e-6)             # ...1.028 m above the ground
    izz = 0.0                                                   # Iz of the whole vehicle about its CoG
    for b in range(1, model.nbody):
        axis_z = data.ximat[b].reshape(3, 3)                    # principal frame in world
        izz += float(axis_z[2] ** 2 @ model.body_inertia[b])
        izz += model.body_mass[b] * float(np.sum((data.xipos[b, :2] - com[:2]) ** 2))
    assert izz == pytest.approx(22325.0, rel=1e-6)
    for side, y, xs in (("right", -1.12, RIGHT_X), ("left", 1.12, LEFT_X)):
        for i, x in enumerate(xs, 1):
            b = model.body(f"wheel_{side}_{i}").id
            assert np.allclose(data.xpos[b], [x, y, 0.3], atol=1e-9)
            assert model.body_mass[b] == 50.0
            a = model.actuator(f"wheel_{side}_{i}")
            assert a.gear[0] == pytest.approx(0.3)              # ctrl = rim speed, m/s
            assert a.group[0] == (1 if side == "right" else 2)
            g = model.geom(f"wheel_{side}_{i}")
            assert g.friction[0] == pytest.approx(0.9) and g.size[0] == pytest.approx(0.3)
    assert model.geom("floor").friction[0] == pytest.approx(0.9)


def test_settled_on_its_wheels(peer):
    model, data = peer.load()
    _assert_clean(data)
    assert data.ncon == 20                                      # two rim points per wheel
    assert abs(data.qpos[2] - 1.028) < 1e-3
    assert np.max(np.abs(data.qvel)) < 1e-3


def test_straight_at_3_m_s(peer):
    model, data, yaw0, xy0, vx = _drive(peer, 3.0, 3.0)
    _assert_clean(data)
    assert vx[-1] == pytest.approx(3.0, rel=0.2)
    assert vx[-1000:].mean() == pytest.approx(3.0, rel=0.2)     # the last second
    assert data.qpos[0] - xy0[0] > 4.0                          # it went forward (x), not back
    assert abs(data.qpos[1] - xy0[1]) < 0.1
    assert abs(peer.yaw(data) - yaw0) < 0.02


@pytest.mark.parametrize("right, left, sign", [(2.0, 4.0, -1), (4.0, 2.0, +1)])
def test_the_faster_track_turns_it_away(peer, right, left, sign):
    """Left faster: turns right (yaw decreasing); right faster: turns left."""
    model, data, yaw0, _, vx = _drive(peer, right, left)
    _assert_clean(data)
    assert sign * (peer.yaw(data) - yaw0) > 0.01
    assert vx[-1000:].mean() > 2.0


def test_set_speeds_writes_each_track(peer):
    model, data = peer.load(settle_s=0.0)
    peer.set_speeds(model, data, 1.5, -2.5)
    ids = peer.actuator_ids(model)
    assert np.all(data.ctrl[ids["right"]] == 1.5) and np.all(data.ctrl[ids["left"]] == -2.5)


def test_nstep_steps_like_a_python_loop(peer):
    m1, d1 = peer.load()
    m2, d2 = peer.load()
    for m, d in ((m1, d1), (m2, d2)):
        peer.set_speeds(m, d, 2.0, 4.0)
    for _ in range(300):
        mujoco.mj_step(m1, d1)
    mujoco.mj_step(m2, d2, nstep=300)
    assert d2.time == pytest.approx(d1.time)
    np.testing.assert_array_equal(d2.qpos, d1.qpos)
    np.testing.assert_array_equal(d2.qvel, d1.qvel)
    assert peer.nstep_us(200, quiet=True) > 0.0
    assert peer.step_us(200, quiet=True) > 0.0
