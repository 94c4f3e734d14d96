"""`trackforce bench` runs and reports every figure (timings are checked by the benchmark, not here)."""

import json

from trackforce.cli import main

KEYS = {"bare_python_us", "bare_compiled_us", "python_step_us", "compiled_step_us", "material_compiled_step_us",
        "wheel_workaround_us", "batch_speedup_2_threads", "history_bytes_per_vehicle"}


def test_bench_json_has_every_figure(capsys):
    assert main(["bench", "--json", "--steps", "500", "--repeats", "1"]) == 0
    captured = capsys.readouterr()
    res = json.loads(captured.out)   # stdout is the JSON object alone; the table went to stderr
    assert "history per vehicle" in captured.err
    assert KEYS <= set(res)
    assert all(v is not None and v > 0 for k, v in res.items() if k in KEYS)
    assert res["history_bytes_per_vehicle"] < 2_000_000


def test_bench_rejects_bad_arguments(capsys):
    assert main(["bench", "--steps", "5"]) == 2
    assert "steps" in capsys.readouterr().err
