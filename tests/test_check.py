"""`trackforce check` finds everything `run` would reject before simulating (issue 15 item 9),
never steps, and notes what a run would write (issue 15 item 6)."""

from __future__ import annotations

import math
import time
from pathlib import Path

import pytest

from trackforce.cli import main
from trackforce.scenario.load import load_scenario, output_notes
from trackforce.scenario.spec import effective_rate, output_stride, rate_note

ROOT = Path(__file__).resolve().parent.parent
INPUT = "[input]\ntime = [0.0, 1.0]\nright = [0.0, 1.0]\nleft = [0.0, 1.5]\n"


def write(folder: Path, text: str, name: str = "s.toml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def check(capsys, *paths):
    rc = main(["check", *map(str, paths)])
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "Warning" not in err and ".py:" not in err, err
    return rc, out, err


def test_expect_column_of_the_vehicle_is_checked(tmp_path, capsys):
    path = write(tmp_path, "[run]\nduration = 2.0\n" + INPUT + "[expect.final]\nyawn = [0, 1]\n")
    rc, out, err = check(capsys, path)
    assert rc == 2 and out == ""
    assert err == (f"trackforce: error: {path}: [expect.final] yawn: unknown column 'yawn'; "
                   "did you mean 'yaw'?\n")


def test_expect_column_per_road_wheel(tmp_path, capsys):
    """The paper vehicle has five road wheels a side: load_right_5 exists, load_right_6 does not."""
    good = write(tmp_path, "[run]\nduration = 2.0\n" + INPUT + "[expect.min]\nload_right_5 = 0\n", "a.toml")
    bad = write(tmp_path, "[run]\nduration = 2.0\n" + INPUT + "[expect.min]\nload_right_6 = 0\n", "b.toml")
    rc, out, err = check(capsys, good, bad)
    assert rc == 2
    assert out == f"{good}: ok\n"
    assert f"{bad}: [expect.min] load_right_6: unknown column" in err


def test_check_builds_without_stepping(tmp_path, capsys):
    """1e8 steps at the model's 1 ms: stepping would take many minutes; check takes seconds. A
    CSV of it at the default 100 Hz would be 15 GB: a note names the rate to lower (exit 0)."""
    path = write(tmp_path, "[run]\nduration = 1e5\n" + INPUT)
    t0 = time.perf_counter()
    rc, out, err = check(capsys, path)
    assert time.perf_counter() - t0 < 30.0
    assert rc == 0 and out == f"{path}: ok\n"
    from trackforce.physics.outputs import column_count
    cols = column_count(5, 5)
    assert err.startswith(f"trackforce: note: {path}: [output] rate: a CSV of this run would take "
                          f"about {10_000_001 * cols * 20 / 2**30:.1f} GB (10,000,001 rows x {cols} columns at the "
                          f"default 100 Hz)"), err
    assert len(err.splitlines()) == 1


def test_rounded_rate_is_noted(tmp_path, capsys):
    path = write(tmp_path, "[run]\nduration = 2.0\n" + INPUT + "[output]\nrate = 300\n")
    rc, out, err = check(capsys, path)
    assert rc == 0 and out == f"{path}: ok\n"
    assert err == (f"trackforce: note: {path}: [output] rate = 300 Hz at 1 ms gives a row every "
                   "3 steps: 333.3 Hz\n")


def test_whole_rate_and_small_csv_give_no_note(tmp_path, capsys):
    path = write(tmp_path, "[run]\nduration = 2.0\n" + INPUT + "[output]\nrate = 250\n")
    assert check(capsys, path) == (0, f"{path}: ok\n", "")


def test_library_warnings_become_one_line_notes(tmp_path, capsys):
    path = write(tmp_path, "[run]\nduration = 2.0\n" + INPUT + "[model]\nslip_speed_eps = 0.001\n")
    rc, out, err = check(capsys, path)
    assert rc == 0 and out == f"{path}: ok\n"
    assert err.startswith(f"trackforce: note: {path}: ") and "v_min" in err
    assert len(err.splitlines()) == 1


def _scene_with_step(folder: Path, dt: float) -> Path:
    scene = (ROOT / "mjcf" / "paper" / "scene_bare.xml").read_text()
    scene = scene.replace('<include file="paper.xml"/>',
                          f'<include file="{ROOT / "mjcf" / "paper" / "paper.xml"}"/>')
    assert 'timestep="0.001"' in scene
    path = folder / "tank.xml"
    path.write_text(scene.replace('timestep="0.001"', f'timestep="{dt!r}"'))
    return path


def test_the_models_own_step_is_bounded(tmp_path, capsys):
    """No [run] timestep: the vehicle model's is held to the same bounds, before the history
    ring (30 s at 1e-6 s: 1.2 GB) is allocated."""
    _scene_with_step(tmp_path, 1e-6)
    path = write(tmp_path, '[run]\nduration = 2.0\n[vehicle]\nmodel = "tank.xml"\n' + INPUT)
    rc, out, err = check(capsys, path)
    assert rc == 2 and out == ""
    assert err.startswith(f"trackforce: error: {path}: [run] timestep: the vehicle model's "
                          "timestep: must be >= 1e-5 s"), err
    assert err.rstrip().endswith("got 1e-06; set [run] timestep"), err


# ------------------------------------------------------------------------------------------
# The output rate (spec.output_stride, effective_rate, rate_note)
# ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("rate, dt, stride, real", [
    (100.0, 1e-3, 10, 100.0), (300.0, 1e-3, 3, 1000.0 / 3), (1000.0, 1e-3, 1, 1000.0),
    (5000.0, 1e-3, 1, 1000.0), (100.0, 3e-3, 3, 1000.0 / 9), (0.5, 1e-3, 2000, 0.5),
    (1e-3, 1e-5, 10**8, 1e-3)])
def test_output_stride_and_effective_rate(rate, dt, stride, real):
    assert output_stride(rate, dt) == stride
    assert effective_rate(rate, dt) == pytest.approx(real, rel=1e-12)


def test_rate_note_only_when_rounded():
    assert rate_note(100.0, 1e-3) is None
    assert rate_note(300.0, 1e-3) == "rate = 300 Hz at 1 ms gives a row every 3 steps: 333.3 Hz"
    assert rate_note(700.0, 2e-3) == "rate = 700 Hz at 2 ms gives a row every step: 500 Hz"
    assert rate_note(30.0, 2e-5) == "rate = 30 Hz at 20 us gives a row every 1667 steps: 29.99 Hz"


def test_output_stride_refuses_what_it_cannot_round():
    for rate, dt in ((0.0, 1e-3), (1e-308, 1e-3), (math.nan, 1e-3), (100.0, 0.0)):
        with pytest.raises(ValueError):
            output_stride(rate, dt)


def test_output_notes_of_a_scenario(tmp_path):
    scn = load_scenario(write(tmp_path, "[run]\nduration = 2e4\n" + INPUT + "[output]\nrate = 1000\n"))
    assert output_notes(scn, 1e-3, 81) == [
        f"{scn.path}: [output] rate: a CSV of this run would take about 30.2 GB (20,000,001 rows "
        "x 81 columns at 1000 Hz): lower [output] rate to write less"]
    assert output_notes(scn, 1e-3, 0) == []
