"""tools/surfacevel/compare.py and rigs.py: the 3-D hull and the surfacevel tank on the same manoeuvres (issue 24, item 8)."""

from __future__ import annotations

import math
import os
import runpy
import types

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
COMPARE_PY = os.path.join(HERE, os.pardir, "tools", "surfacevel", "compare.py")


@pytest.fixture(scope="module")
def compare():
    return types.SimpleNamespace(**runpy.run_path(COMPARE_PY))      # tools/ is not a package


def test_the_step_steer_turns_the_3d_hull_faster_than_the_tank(compare):
    res = compare.step_steer(duration=4.0, late=3.5)                 # the turn starts at 3 s
    for name in ("hull", "tank", "planar"):
        assert all(math.isfinite(v) for v in res[name].values()), name
    assert res["hull"]["mean"] < res["tank"]["mean"] < 0.0           # both turn right, the hull faster
    assert res["hull"]["mean"] == pytest.approx(res["planar"]["mean"], rel=0.1)


def test_a_run_continued_is_the_run_in_one_go(compare):
    rigs = compare.rigs
    profile = ((0.0, 0.2), (0.0, 2.0), (0.0, 3.0))
    whole = rigs.run(rigs.tank(), profile, 0.4, every=50)
    rig = rigs.tank()
    halves = rigs.run(rig, profile, 0.2, every=50, into=rigs.run(rig, profile, 0.2, every=50))
    assert np.array_equal(whole["t"], halves["t"]) and np.array_equal(whole["pos"], halves["pos"])
    assert np.array_equal(whole["yaw"], halves["yaw"]) and whole["yaw"][-1] < 0.0     # the faster left turns it right


def test_the_tank_stands_on_the_tilted_plane(compare):
    from trackforce.mj.ground import slope_frame

    rigs = compare.rigs
    rig = rigs.tank({"grade_deg": 20.0})
    axes = slope_frame(20.0, 0.0)
    height = rig.data.qpos[:3] @ axes[:, 2]                            # the CoG above the plane through the origin
    assert height == pytest.approx(1.028, abs=2e-3)
    assert abs(rig.data.qpos[:3] @ axes[:, 0]) < 2e-3                  # settled where it was put
    assert rigs.peer.hull_axes(rig.data)[:, 0] @ axes[:, 0] == pytest.approx(1.0, abs=1e-6)


def test_creep_and_acceleration_of_a_known_motion(compare):
    rigs = compare.rigs
    t = np.linspace(0.0, 10.0, 101)
    downhill = np.array([-math.cos(0.3), 0.0, -math.sin(0.3)])
    s = 0.002 * t + 0.5 * 0.7 * t**2                                   # m along the slope: 2 mm/s, 0.7 m/s^2
    r = {"t": t, "pos": np.outer(s, downhill), "v": np.outer(0.002 + 0.7 * t, downhill)}
    assert rigs.acceleration(r, downhill, (2.0, 6.0)) == pytest.approx(0.7, rel=1e-9)
    r["pos"] = np.outer(0.002 * t, downhill)
    assert rigs.creep(r, downhill, (3.0, 9.0)) == pytest.approx(2.0, rel=1e-9)
    assert rigs.creep(r, -downhill, (3.0, 9.0)) == pytest.approx(-2.0, rel=1e-9)
