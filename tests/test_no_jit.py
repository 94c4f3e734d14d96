"""The kernels without numba (issue 13 item 4): with NUMBA_DISABLE_JIT=1 the same code runs as
plain Python (``physics.ptr``'s ctypes pointers, ``fastmath.f64_bits``'s struct fallback) and
gives the compiled numbers; ``mj.debug.Driver`` steps a model through the force stage, the same
one the engine plugin runs inside ``mj_step`` (issue 23 item 1)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from trackforce.mj.debug import Driver
from trackforce.mj.scene import add_vehicle

ROOT = Path(__file__).resolve().parent.parent

MANOEUVRE = """
import json, sys
import mujoco, numba
from trackforce.mj import plugin
from trackforce.mj.debug import Driver
from trackforce.mj.scene import add_vehicle
from trackforce.mj.tracks import Tracks

spec = mujoco.MjSpec()
spec.option.timestep = 2e-3
spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
add_vehicle(spec, "paper", prefix="a/", history=2.0, plugin=False)
model = spec.compile()
data = mujoco.MjData(model)
driver = Driver(model)
right, left = model.actuator("a/track_right").id, model.actuator("a/track_left").id
data.qvel[model.joint("a/slide_x").dofadr[0]] = 3.0
for n in range(100):                       # 0.2 s: straight at 3 m/s, then a step steer at 0.04 s
    data.ctrl[right] = 3.0
    data.ctrl[left] = 3.0 if n < 20 else 4.5
    driver.step(data)
out = Tracks(model).outputs(data, "a/")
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
    """0.2 s of a step steer through ``Driver.step`` as plain Python equals the compiled run to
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


def _scene(integrator=None, plugin=False, drivetrain="kinematic"):
    spec = mujoco.MjSpec()
    spec.option.timestep = 2e-3
    if integrator is not None:
        spec.option.integrator = integrator
    spec.worldbody.add_geom(type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05])
    add_vehicle(spec, "paper", prefix="a/", history=2.0, plugin=plugin, drivetrain=drivetrain, sprocket_inertia=200.0)
    model = spec.compile()
    return model, mujoco.MjData(model)


@pytest.mark.parametrize("drivetrain", ["kinematic", "servo"])
def test_debug_step_is_the_plugins_mj_step(drivetrain):
    """``Driver.step`` (mj_step1, the force stage, mj_step2) is bit-identical to the engine
    plugin's ``mj_step``: one force stage, written to the same rows (a drivetrain's sprocket
    reactions into qfrc_passive)."""
    model, a = _scene(drivetrain=drivetrain)
    with_plugin, b = _scene(plugin=True, drivetrain=drivetrain)
    driver = Driver(model)
    for n in range(300):
        a.ctrl[:] = b.ctrl[:] = (3.0, 3.0 if n < 100 else 4.0)
        driver.step(a)
        mujoco.mj_step(with_plugin, b)
    assert a.time == b.time and np.array_equal(a.qpos, b.qpos) and np.array_equal(a.qvel, b.qvel)
    assert np.array_equal(a.xfrc_applied, b.xfrc_applied)
    assert a.qvel[model.joint("a/yaw").dofadr[0]] != 0.0


def test_debug_step_refuses_rk4_and_bad_counts():
    model, data = _scene(mujoco.mjtIntegrator.mjINT_RK4)
    with pytest.raises(ValueError, match="RK4"):
        Driver(model).step(data)
    model, data = _scene()
    with pytest.raises(ValueError, match="nstep"):
        Driver(model).step(data, nstep=0)


def test_driver_needs_a_vehicle_without_the_plugin():
    model, _ = _scene(plugin=True)
    with pytest.raises(ValueError, match="no vehicle without the engine plugin"):
        Driver(model)
