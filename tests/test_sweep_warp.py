"""``trackforce sweep --backend warp``: the cases of a vehicle layout as the worlds of one Warp
batch (on Warp's CPU device), whose summary equals the local backend's to float32 tolerance."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("mujoco_warp", reason="the extra warp (mujoco-warp, warp-lang) is not installed")

from trackforce.cli import main as cli_main  # noqa: E402
from trackforce.sweep import run_sweep  # noqa: E402
from trackforce.sweep.table import TIMING_COLUMNS  # noqa: E402


def turn(duration=3.0):
    """A left turn from rest (right track faster) with an [expect] that holds and one that fails."""
    return {"run": {"duration": duration}, "vehicle": {"model": "paper"},
            "input": {"time": [0.0, 0.5, duration], "right": [0.0, 4.0, 4.0], "left": [0.0, 2.5, 2.5]},
            "output": {"rate": 50.0},
            "expect": {"final": {"x": [-100.0, 100.0]}, "max": {"beta": 1e-6}}}


GRID = {"terrain.friction": [0.4, 0.9], "input.scale_left": [1.0, 1.3], "initial.vx": [0.0, 1.0]}


def test_the_warp_summary_equals_the_local_one_to_float32_tolerance():
    local = run_sweep(turn(), GRID, jobs=2)
    warp = run_sweep(turn(), GRID, backend="warp", device="cpu")
    assert list(warp) == list(local)
    assert np.array_equal(warp["status"], local["status"])

    def failed(messages):             # the failed [expect] keys (their values differ in float32's digits)
        return [[m.split(":")[0] for m in text.split("; ")] for text in messages.tolist()]

    assert failed(warp["message"]) == failed(local["message"])
    path = local["distance"]
    mg = 13200.0 * 9.81
    tolerances = {"final_x": 1e-5 * path, "final_y": 1e-5 * path, "distance": 1e-5 * path,
                  "final_yaw": 1e-5 * (np.abs(local["final_yaw"]) + 1e-3), "min_shoe_load": 1e-4 * mg,
                  "max_shoe_load": 1e-4 * mg, "peak_track_force": 1e-4 * mg, "lifted_steps": 2.0,
                  "steady_change": 1e-4}
    for name in local:
        if name in TIMING_COLUMNS or local[name].dtype == object or name == "message":
            continue
        a, b = np.asarray(local[name], float), np.asarray(warp[name], float)
        assert np.array_equal(np.isnan(a), np.isnan(b)), name
        tol = tolerances.get(name, 2e-5 * np.abs(a) + 1e-6)    # speeds, yaw rates, radii, angles
        assert np.all(np.abs(a - b)[~np.isnan(a)] <= np.broadcast_to(tol, a.shape)[~np.isnan(a)]), name


def test_the_command_line_takes_the_warp_backend(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text('[run]\nduration = 0.5\n[vehicle]\nmodel = "paper"\n[input]\ntime = [0.0]\nright = [2.0]\n'
                     'left = [2.0]\n[sweep]\n"terrain.friction" = [0.5, 0.8]\n')
    out = tmp_path / "out"
    assert cli_main(["sweep", str(sweep), "--out-dir", str(out), "--backend", "warp", "--device", "cpu", "-q"]) == 0
    assert len((out / "summary.csv").read_text().splitlines()) == 3
    assert cli_main(["sweep", str(sweep), "--out-dir", str(out), "--device", "cpu", "-q"]) == 2
