"""Rendering (``render_mode="rgb_array"``, MuJoCo's renderer through EGL in a subprocess: the GL
backend is chosen when mujoco is imported) and the episode recorder (a .rrd per episode)."""

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
import trackforce.envs as tfe  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]

_RENDER = r"""
import json, sys, numpy as np, gymnasium, trackforce.envs as tfe
from gymnasium.utils.env_checker import check_env
out = {}
for env_id in sorted(tfe.IDS):
    check_env(gymnasium.make(env_id, time_limit=1.0).unwrapped)         # render checks included
    env = gymnasium.make(env_id, render_mode="rgb_array")
    obs, _ = env.reset(seed=2)
    plain = gymnasium.make(env_id)
    ref, _ = plain.reset(seed=2)
    frames = []
    for _ in range(3):
        a = np.array([0.7, 0.5], np.float32)
        obs, *_ = env.step(a); ref, *_ = plain.step(a)
        frames.append(env.render())
    f = frames[-1]
    out[env_id] = {"shape": list(f.shape), "dtype": str(f.dtype), "std": float(f.std()),
                   "moved": float(np.abs(frames[0].astype(int) - f.astype(int)).mean()),
                   "same_obs": bool(np.array_equal(obs, ref))}
    env.close()
print(json.dumps(out))
"""


def test_rgb_array_frames_follow_the_vehicle_and_leave_the_trajectory_alone():
    env = {**os.environ, "MUJOCO_GL": "egl", "PYTHONPATH": str(ROOT)}
    run = subprocess.run([sys.executable, "-c", _RENDER], capture_output=True, text=True, env=env, timeout=600)
    if run.returncode != 0 and ("EGL" in run.stderr or "OpenGL" in run.stderr):
        pytest.skip(f"no EGL here: {run.stderr.strip().splitlines()[-1]}")
    assert run.returncode == 0, run.stderr[-2000:]
    res = json.loads(run.stdout.strip().splitlines()[-1])
    for env_id, r in res.items():
        assert r["shape"] == [480, 640, 3] and r["dtype"] == "uint8", env_id
        assert r["std"] > 3 and r["moved"] > 0.5, env_id          # a picture, and it changes as the vehicle drives
        assert r["same_obs"], env_id                                # rendering never changes a step


def test_without_opengl_render_says_how_to_get_it():
    import mujoco

    if os.environ.get("MUJOCO_GL") or os.environ.get("DISPLAY"):
        pytest.skip("an OpenGL backend may be there")
    env = gymnasium.make("trackforce/Waypoints-v0", render_mode="rgb_array")
    env.reset(seed=0)
    from trackforce.envs.render import RenderUnavailable

    with pytest.raises(RenderUnavailable, match="MUJOCO_GL=egl"), warnings.catch_warnings():
        warnings.simplefilter("ignore")             # glfw's own note that there is no display
        env.render()
    assert mujoco is not None


def test_record_episodes_writes_one_rrd_per_episode(tmp_path):
    pytest.importorskip("rerun")
    env = tfe.RecordEpisodes(gymnasium.make("trackforce/Waypoints-v0", time_limit=0.5), tmp_path / "eps")
    for seed in (0, 1):
        env.reset(seed=seed)
        done = False
        while not done:
            *_, term, trunc, _ = env.step(np.array([0.5, 0.6], np.float32))
            done = term or trunc
    env.reset(seed=2)
    env.step(np.zeros(2, np.float32))
    env.close()                                                    # the cut-short third episode too
    names = sorted(p.name for p in (tmp_path / "eps").iterdir())
    assert names == ["episode_0000.rrd", "episode_0001.rrd", "episode_0002.rrd"]
    assert [p.name for p in env.paths] == names and all(p.stat().st_size > 10_000 for p in env.paths)
    import rerun as rr

    chunks = list(rr.chunk.RrdReader(str(env.paths[0])).stream()) if hasattr(rr, "chunk") else []
    if chunks:
        assert any("plots/vx" in str(c.entity_path) for c in chunks)
