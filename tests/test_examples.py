"""The example manoeuvres in examples/: they validate, run clean and match examples/README.md.

Every ``examples/*.toml`` passes ``trackforce check``, runs through ``trackforce run`` with exit
status 0 (so its own ``[expect]`` holds) and writes an all-finite CSV. The outcome table in
examples/README.md (written by tools/examples_table.py) must be up to date: the rows of each
file's own slip model (``paper`` for all shipped examples) are recomputed from the CSVs of those
runs, and the other slip model's row is re-run for the cheapest example; both are compared at
the table's printed precision. The whole module takes a few seconds.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from trackforce.cli import main
from trackforce.scenario.csvout import read_csv
from trackforce.scenario.load import load_scenario

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
PATHS = sorted(EXAMPLES.glob("*.toml"))
NAMES = [p.stem for p in PATHS]
BASE_COLUMNS = ("t", "x", "y", "yaw", "vx", "vy", "omega", "ax", "ay", "omega_dot", "speed",
                "beta", "kappa", "vt_right", "vt_left", "force_right", "force_left")


def _load_tool():
    spec = importlib.util.spec_from_file_location("examples_table", ROOT / "tools" / "examples_table.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


table_tool = _load_tool()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """name -> (exit status, CSV columns or None) of `trackforce run <example> --csv <tmp>`."""
    out = tmp_path_factory.mktemp("examples")
    result = {}
    for path in PATHS:
        csv = out / f"{path.stem}.csv"
        rc = main(["run", str(path), "--csv", str(csv), "-q"])
        result[path.stem] = (rc, read_csv(csv) if csv.is_file() else None)
    return result


@pytest.fixture(scope="module")
def table():
    return table_tool.parse_table((EXAMPLES / "README.md").read_text(encoding="utf-8"))


def _matches(cell: str, value: float | None, decimals: int) -> bool:
    """True if the table cell shows ``value`` at ``decimals`` places ("—" for None)."""
    if value is None or cell == table_tool.DASH:
        return value is None and cell == table_tool.DASH
    return abs(float(cell) - value) <= 0.5 * 10.0 ** -decimals + 1e-9


def _compare_row(cells: dict, m: dict, where: str) -> None:
    d = table_tool.DECIMALS
    checks = [("x [m]", m["x"]), ("y [m]", m["y"]), ("yaw [deg]", m["yaw"]),
              ("steady yaw rate [deg/s]", m["omega"]), ("turn radius [m]", m["radius"]),
              ("peak side-slip [deg]", m["beta"])]
    for col, value in checks:
        assert _matches(cells[col], value, d[col]), \
            f"{where}, {col}: table {cells[col]!r}, run {value!r}; run python tools/examples_table.py"
    assert cells["max lift-offs"] == str(m["liftoffs"]), where
    assert math.isclose(float(cells["lift-off time"].rstrip(" %")), 100.0 * m["liftoff_share"], abs_tol=0.05 + 1e-9), where


def test_there_are_examples():
    assert {"straight", "step_steer", "double_lane_change", "pivot_turn", "sudden_steer",
            "logged_steer"} <= set(NAMES)
    assert (EXAMPLES / "logged_steer_speeds.csv").is_file()


@pytest.mark.parametrize("path", PATHS, ids=NAMES)
def test_check_passes(path, capsys):
    assert main(["check", str(path)]) == 0
    assert capsys.readouterr().out.strip().endswith(": ok")


@pytest.mark.parametrize("name", NAMES)
def test_runs_clean_and_finite(name, runs):
    rc, cols = runs[name]
    assert rc == 0, f"trackforce run examples/{name}.toml exited {rc}"
    assert cols is not None
    assert tuple(cols)[: len(BASE_COLUMNS)] == BASE_COLUMNS
    data = np.array(list(cols.values()))
    assert np.all(np.isfinite(data))
    scn = load_scenario(EXAMPLES / f"{name}.toml")
    assert cols["t"][0] == 0.0 and cols["t"][-1] == pytest.approx(scn.duration)


@pytest.mark.parametrize("name", NAMES)
def test_table_row_of_the_file_model_is_current(name, runs, table):
    """The row of the file's own slip model, recomputed from the CSV of `trackforce run`."""
    rc, cols = runs[name]
    assert cols is not None
    slip = load_scenario(EXAMPLES / f"{name}.toml").model.slip or "paper"   # the paper vehicle declares none
    assert (name, slip) in table, f"examples/README.md has no row for {name} ({slip})"
    _compare_row(table[(name, slip)], table_tool.metrics(cols), f"{name} ({slip})")


def test_table_row_of_the_other_model_is_current(table):
    """One cheap example re-run with the other slip model."""
    name = "pivot_turn"
    path = EXAMPLES / f"{name}.toml"
    other = "material" if (load_scenario(path).model.slip or "paper") == "paper" else "paper"
    m = table_tool.metrics(table_tool.run_example(path, other))
    _compare_row(table[(name, other)], m, f"{name} ({other})")


def test_table_lists_every_example_with_both_models(table):
    assert set(table) == {(n, s) for n in NAMES for s in table_tool.SLIPS}
    text = (EXAMPLES / "README.md").read_text(encoding="utf-8")
    assert "python tools/examples_table.py" in text


def test_logged_example_log_is_reproducible(tmp_path):
    """tools/make_logged_example.py writes exactly the shipped log."""
    spec = importlib.util.spec_from_file_location("make_logged_example",
                                                  ROOT / "tools" / "make_logged_example.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    out = tmp_path / "log.csv"
    assert mod.main(["--out", str(out)]) == 0
    assert out.read_bytes() == (EXAMPLES / "logged_steer_speeds.csv").read_bytes()
