"""Options that need an optional extra (trackforce.extras) are checked before anything runs: with
the extra removed (``sys.modules[name] = None`` in a fresh interpreter), exit status 2, one line
naming the option and the install command, and nothing written."""

import os
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import ROOT, scenario_text

SHORT = scenario_text(0.3, [0.0, 0.3], [2.0, 2.0], [2.0, 2.0])
SWEEP = SHORT + '[sweep]\n"terrain.friction" = [0.5, 0.9]\n'


def _trackforce(cwd: Path, args: list[str], without: str | None = None) -> subprocess.CompletedProcess:
    """``trackforce ARGS`` in ``cwd``, in a fresh interpreter where ``without`` cannot be imported."""
    code = ("import sys\n"
            + (f"sys.modules[{without!r}] = None\n" if without else "")
            + "from trackforce.cli import main\nsys.exit(main(sys.argv[1:]))\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])}
    return subprocess.run([sys.executable, "-c", code, *args], cwd=cwd, capture_output=True, text=True,
                          env=env, timeout=600)


@pytest.fixture()
def folder(tmp_path):
    (tmp_path / "s.toml").write_text(SHORT)
    (tmp_path / "sweep.toml").write_text(SWEEP)
    return tmp_path


@pytest.mark.parametrize("without, args, option, extra", [
    ("rerun", ["run", "s.toml", "--rrd", "out/x.rrd"], "--rrd", "rerun"),
    ("rerun", ["run", "s.toml", "--out-dir", "D", "--rrd"], "--rrd", "rerun"),
    ("rerun", ["sweep", "sweep.toml", "--out-dir", "D", "--each", "csv,rrd"], "--each rrd", "rerun"),
    ("matplotlib", ["sweep", "sweep.toml", "--out-dir", "D", "--plot"], "--plot", "plot"),
    ("ray", ["sweep", "sweep.toml", "--out-dir", "D", "--backend", "ray"], "--backend ray", "ray"),
    ("matplotlib", ["fit", "s.toml", "--log", "log.csv", "--free", "terrain.friction", "--report", "R"],
     "--report", "plot"),
    ("scipy", ["fit", "s.toml", "--log", "log.csv", "--free", "terrain.friction"], "trackforce fit", "fit"),
])
def test_a_missing_extra_is_bad_input_before_anything_runs(folder, without, args, option, extra):
    (folder / "log.csv").write_text("t,yaw\n0,0\n0.2,0\n")
    before = set(folder.iterdir())
    res = _trackforce(folder, args, without)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and option in lines[0] and f"pip install 'trackforce[{extra}]'" in lines[0], lines
    assert set(folder.iterdir()) == before and res.stdout == ""        # nothing written, nothing run


def test_plot_without_rerun_draws_the_summary_and_says_paths_rrd_is_left_out(folder):
    res = _trackforce(folder, ["sweep", "sweep.toml", "--out-dir", "D", "--plot"], "rerun")
    assert res.returncode == 0, res.stderr
    assert (folder / "D" / "summary.png").is_file() and not (folder / "D" / "paths.rrd").exists()
    assert "paths.rrd is not written" in res.stderr and "pip install 'trackforce[rerun]'" in res.stderr


def test_rrd_and_csv_into_missing_folders_create_them(folder):
    res = _trackforce(folder, ["run", "s.toml", "--rrd", "out/deep/x.rrd", "--csv", "csv/x.csv", "-q"])
    assert res.returncode == 0, res.stderr
    assert (folder / "out" / "deep" / "x.rrd").stat().st_size > 0 and (folder / "csv" / "x.csv").is_file()


ROLLOVER = scenario_text(1.0, [0.0, 1.0], [18.0, 18.0], [2.0, 2.0], vehicle={"cog_height": 2.5},
                         initial={"vx": 12.0})
"""A turn too sharp for a high CoG: the vehicle rolls over (exit 3) within a second."""


def test_a_failed_run_removes_the_folders_it_made(folder):
    (folder / "bad.toml").write_text(ROLLOVER)
    res = _trackforce(folder, ["run", "bad.toml", "--csv", "made/deep/x.csv"])
    assert res.returncode == 3 and "rolling over" in res.stderr, res.stderr
    assert not (folder / "made").exists()
