"""`trackforce bench` runs and reports every figure (timings are checked by the benchmark, not here)."""

import json

from trackforce.cli import main

from trackforce.bench import ALIASES

KEYS = {"bare_nstep_us", "plugin_nstep_us", "bare_python_loop_us", "plugin_python_loop_us", "material_nstep_us",
        "wheel_workaround_us", "rollout_speedup_2_threads", "state_bytes_per_vehicle"}
try:
    import gymnasium  # noqa: F401

    KEYS |= {"env_steps_per_s_single", "env_steps_per_s_vector_64", "env_steps_per_s_sync_64",
             "env_vector_over_sync_64", "env_vector_over_raw_physics"}     # trackforce.envs.bench
except ImportError:
    pass


def test_bench_json_has_every_figure_and_the_old_keys_as_aliases(capsys):
    assert main(["bench", "--json", "--steps", "500", "--repeats", "1"]) == 0
    captured = capsys.readouterr()
    res = json.loads(captured.out)   # stdout is the JSON object alone; the table went to stderr
    assert "state per vehicle" in captured.err and "compiled_step_us" not in captured.err
    assert KEYS <= set(res)
    assert all(v is not None and v > 0 for k, v in res.items() if k in KEYS)
    assert {"compiled_step_us", "python_step_us", "bare_compiled_us", "bare_python_us", "batch_speedup_2_threads",
            "history_bytes_per_vehicle", "compiled_over_bare"} <= set(ALIASES)
    assert all(res[old] == res[new] for old, new in ALIASES.items())
    assert res["state_bytes_per_vehicle"] <= 65_536


def test_bench_rejects_bad_arguments(capsys):
    assert main(["bench", "--steps", "5"]) == 2
    assert "steps" in capsys.readouterr().err


def test_bench_warp_figure_is_keyed_by_nworld_with_the_device(monkeypatch, capsys):
    import pytest

    pytest.importorskip("mujoco_warp", reason="the extra warp (mujoco-warp, warp-lang) is not installed")
    from trackforce import bench

    monkeypatch.setattr(bench, "run", lambda steps, repeats: {})     # the plugin's figures: the test above
    assert main(["bench", "--json", "--warp", "--warp-device", "cpu", "--warp-worlds", "1,3"]) == 0
    res = json.loads(capsys.readouterr().out)["warp_vehicle_steps_per_s"]
    assert res["device"] == "cpu" and set(res) == {"device", "1", "3"}
    assert all(res[k] > 0 for k in ("1", "3"))
    assert main(["bench", "--warp-worlds", "1"]) == 2 and "need --warp" in capsys.readouterr().err
