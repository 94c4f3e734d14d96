"""The kernels without numba (issue 13 item 4): with NUMBA_DISABLE_JIT=1 the same code runs as
plain Python (``physics.ptr``'s ctypes pointers, ``shear._f64_bits``'s struct fallback) and
gives the compiled numbers; ``mj.debug.step`` steps a model through them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from trackforce.mj import debug
from trackforce.mj.scene import add_vehicle
from trackforce.mj.tracks import Tracks

ROOT = Path(__file__).resolve().parent.parent

MANOEUVRE = """
import json, sys
import mujoco, numba
from trackforce.mj import debug, plugin
from trackforce.mj.scene import add_vehicle
from trackforce.mj.tracks import Tracks

spec = mujoco.MjSpec()
spec.option.timestep = 2e-3
spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
add_vehicle(spec, "paper", prefix="a/", history=2.0, plugin=False)
model = spec.compile()
data = mujoco.MjData(model)
tracks = Tracks(model)
right, left = model.actuator("a/track_right").id, model.actuator("a/track_left").id
data.qvel[model.joint("a/slide_x").dofadr[0]] = 3.0
for n in range(100):                       # 0.2 s: straight at 3 m/s, then a step steer at 0.04 s
    data.ctrl[right] = 3.0
    data.ctrl[left] = 3.0 if n < 20 else 4.5
    debug.step(model, data, tracks)
out = tracks.outputs(data, "a/")
json.dump({"jit": not numba.config.DISABLE_JIT, "plugin": plugin.register(),
           "qpos": data.qpos.tolist(), "qvel": data.qvel.tolist(),
           "outputs": {k: float(v) for k, v in out.items()}}, sys.stdout)
"""


def _run(disable_jit: bool, tmp_path) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    env.pop("NUMBA_DISABLE_JIT", None)
    if disable_jit:
        env["NUMBA_DISABLE_JIT"] = "1"
    res = subprocess.run([sys.executable, "-c", MANOEUVRE], cwd=tmp_path, env=env, capture_output=True, text=True,
                         timeout=600)
    assert res.returncode == 0, res.stderr[-3000:]
    return json.loads(res.stdout), res.stderr


def test_kernels_without_jit_give_the_compiled_numbers(tmp_path):
    """0.2 s of a step steer through ``Tracks.apply`` as plain Python equals the compiled run to
    1e-12 relative (state and every output column), and the plugin is skipped with a notice."""
    plain, notice = _run(True, tmp_path)
    compiled, _ = _run(False, tmp_path)
    assert not plain["jit"] and compiled["jit"]
    assert plain["plugin"] is False and "NUMBA_DISABLE_JIT" in notice
    for key in ("qpos", "qvel"):
        np.testing.assert_allclose(plain[key], compiled[key], rtol=1e-12, atol=1e-12)
    assert plain["outputs"].keys() == compiled["outputs"].keys()
    a = np.array(list(plain["outputs"].values()))
    b = np.array(list(compiled["outputs"].values()))
    np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-9)
    assert abs(compiled["outputs"]["omega"]) > 0.1      # the step steer turned the vehicle


def _scene(integrator=None):
    spec = mujoco.MjSpec()
    spec.option.timestep = 2e-3
    if integrator is not None:
        spec.option.integrator = integrator
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    add_vehicle(spec, "paper", prefix="a/", history=2.0, plugin=False)
    model = spec.compile()
    return model, mujoco.MjData(model), Tracks(model)


def test_debug_step_is_apply_then_mj_step():
    """``debug.step`` (mj_step1, apply, mj_step2) is bit-identical to apply before each mj_step."""
    model, a, tracks = _scene()
    b = mujoco.MjData(model)
    a.ctrl[:] = b.ctrl[:] = (3.0, 3.5)
    debug.step(model, a, tracks, nstep=20)
    for _ in range(20):
        tracks.apply(b)
        mujoco.mj_step(model, b)
    assert a.time == b.time and np.array_equal(a.qpos, b.qpos) and np.array_equal(a.qvel, b.qvel)
    assert a.qvel[model.joint("a/yaw").dofadr[0]] != 0.0


def test_debug_step_refuses_rk4_and_bad_counts():
    model, data, tracks = _scene(mujoco.mjtIntegrator.mjINT_RK4)
    with pytest.raises(ValueError, match="RK4"):
        debug.step(model, data, tracks)
    model, data, tracks = _scene()
    with pytest.raises(ValueError, match="nstep"):
        debug.step(model, data, tracks, nstep=0)
