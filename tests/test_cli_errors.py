"""The `trackforce` command: exit statuses, short messages, no stray output files.

The simulator and the recorder are replaced by fakes (the ``trackforce.scenario.runner``
attribute the command imports, and a ``sys.modules`` entry for the recorder), so these tests
need neither MuJoCo nor rerun and run in a fraction of a second.
"""

from __future__ import annotations

import re
import sys
import types
from pathlib import Path

import numpy as np

import pytest

import trackforce.scenario
from helpers import scenario_text

from trackforce import cli
from trackforce.cli import main, progress
from trackforce.cli.signals import Terminated
from trackforce.scenario.csvout import read_csv
from trackforce.scenario.expect import ColumnStats as ExpectStats
from trackforce.scenario.spec import ScenarioError

GOOD = scenario_text(2.0, [0.0, 1.0], [0.0, 1.0], [0.0, 1.5])


class DivergedError(RuntimeError):
    """Stands in for trackforce.scenario.runner.DivergedError."""


class FakeRunner:
    """A stand-in for trackforce.scenario.runner: records its calls, returns small columns."""

    def __init__(self):
        self.calls = []
        self.fail = {}  # scenario name -> exception to raise
        self.progress_steps = 0  # calls of progress(fraction) per run
        self.wall_time = 0.5

    def columns(self, scn):
        t = np.linspace(0.0, scn.duration, 5)
        return {"t": t, "x": 1.5 * t, "y": -0.25 * t, "yaw": np.radians(10.0) * t / scn.duration,
                "beta": np.array([0.0, 0.02, 0.05, 0.03, 0.01]),
                "load_right_1": np.array([100.0, 90.0, 80.0, 85.0, 95.0])}

    def run_scenario(self, scn, progress=None, sink=None, keep=True, *, stop=None, start=None,
                     notice=None):
        self.calls.append((scn, progress))
        if scn.name in self.fail:
            raise self.fail[scn.name]
        if start is not None:
            start(GEOMETRY)
        if progress is not None:
            for k in range(1, self.progress_steps + 1):
                progress(k / self.progress_steps)
        cols = self.columns(scn)
        if sink is not None:
            names = list(cols)
            sink(names, np.column_stack([cols[n] for n in names]))
        return types.SimpleNamespace(columns=cols if keep else {}, wall_time=self.wall_time, scenario=scn,
                                     stats=ExpectStats.of(cols), row_rate=2.0, timestep=0.5, info={})

    def run_many(self, scenarios, threads=None, sinks=None, keeps=None, *, starts=None, notice=None):
        out = []
        for k, scn in enumerate(scenarios):
            try:
                out.append(self.run_scenario(scn, sink=None if sinks is None else sinks[k],
                                             keep=True if keeps is None else keeps[k],
                                             start=None if starts is None else starts[k]))
            except (DivergedError, ScenarioError) as err:
                out.append(err)
        return out


@pytest.fixture
def runner(monkeypatch):
    fake = FakeRunner()
    mod = types.ModuleType("trackforce.scenario.runner")
    mod.run_scenario = fake.run_scenario
    mod.run_many = fake.run_many
    mod.DivergedError = DivergedError
    monkeypatch.setattr(trackforce.scenario, "runner", mod, raising=False)
    return fake


GEOMETRY = types.SimpleNamespace(name="geometry")


class FakeRecording:
    """Stands in for trackforce.record.rerun_log.ColumnStream: writes b"RRF2" and the row count."""

    calls: list = []
    fail_on_write: OSError | None = None

    def __init__(self, output, geometry, name, log_rate, plots_every_step):
        assert geometry is GEOMETRY
        self.output, self.rows = output, 0
        self.calls.append((name, Path(output.name), log_rate))

    def write(self, rows, names):
        if self.fail_on_write is not None:
            raise self.fail_on_write
        self.rows += len(rows)

    def close(self):
        Path(self.output.stage()).write_bytes(b"RRF2" + bytes([self.rows]))

    def discard(self):
        self.output.discard()


@pytest.fixture
def recorder(monkeypatch):
    mod = types.ModuleType("trackforce.record.rerun_log")
    monkeypatch.setattr(FakeRecording, "calls", [])
    mod.ColumnStream = FakeRecording
    monkeypatch.setitem(sys.modules, "trackforce.record.rerun_log", mod)
    return FakeRecording


def scenario(folder: Path, name: str = "s", text: str = GOOD) -> Path:
    path = folder / f"{name}.toml"
    path.write_text(text)
    return path


def files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def assert_bad_input(rc, capsys, *fragments, max_lines=3):
    out, err = capsys.readouterr()
    assert rc == 2, err
    assert "Traceback" not in err
    assert 1 <= len(err.strip().splitlines()) <= max_lines, err
    for fragment in fragments:
        assert fragment in err, err
    return out, err


# ------------------------------------------------------------------------------------------
# Bad input: exit 2, a short message, nothing run, nothing written
# ------------------------------------------------------------------------------------------

def test_bad_scenario(tmp_path, capsys, runner):
    path = scenario(tmp_path, text=GOOD.replace("duration = 2.0", "duration = -5"))
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    _, err = assert_bad_input(rc, capsys, str(path), "[run] duration: must be > 0, got -5")
    assert err.startswith("trackforce: error: ")
    assert runner.calls == []
    assert files(tmp_path) == ["s.toml"]


def test_missing_scenario_file(tmp_path, capsys, runner):
    rc = main(["run", str(tmp_path / "nope.toml")])
    assert_bad_input(rc, capsys, "nope.toml", "No such file")


def test_one_bad_file_and_none_runs(tmp_path, capsys, runner):
    good = scenario(tmp_path, "a")
    bad = scenario(tmp_path, "b", GOOD + "[vehicle]\nmass = true\n")
    out_dir = tmp_path / "results"
    out_dir.mkdir()
    rc = main(["run", str(good), str(bad), "--out-dir", str(out_dir)])
    assert_bad_input(rc, capsys, "b.toml", "[vehicle] mass", "boolean")
    assert runner.calls == []
    assert files(out_dir) == []


def test_every_bad_file_is_reported(tmp_path, capsys, runner):
    a = scenario(tmp_path, "a", "[run]\nduration = 1\n")
    b = scenario(tmp_path, "b", "[run\n")
    rc = main(["run", str(a), str(b)])
    _, err = assert_bad_input(rc, capsys, "a.toml: input", "b.toml: not valid TOML", max_lines=2)
    assert runner.calls == []


def test_out_dir_is_created_as_mkdir_p(tmp_path, capsys, runner):
    rc = main(["run", str(scenario(tmp_path)), "--out-dir", str(tmp_path / "results" / "today")])
    assert rc == 0, capsys.readouterr().err
    assert files(tmp_path / "results" / "today") == ["s.csv"]


def test_out_dir_is_not_created_for_a_bad_scenario(tmp_path, capsys, runner):
    bad = scenario(tmp_path, text=GOOD.replace("duration = 2.0", "duration = -5"))
    rc = main(["run", str(bad), "--out-dir", str(tmp_path / "results")])
    assert_bad_input(rc, capsys, "duration")
    assert files(tmp_path) == ["s.toml"]


@pytest.mark.parametrize("in_the_way", ["file", "parent file"])
def test_out_dir_blocked_by_a_file(tmp_path, capsys, runner, in_the_way):
    (tmp_path / "results").write_text("")
    out_dir = tmp_path / "results" if in_the_way == "file" else tmp_path / "results" / "sub"
    rc = main(["run", str(scenario(tmp_path)), "--out-dir", str(out_dir)])
    assert_bad_input(rc, capsys, "--out-dir", "results")
    assert runner.calls == []


@pytest.mark.parametrize("option", ["--csv", "--rrd"])
def test_an_output_under_a_file_is_bad_input(tmp_path, capsys, runner, recorder, option):
    (tmp_path / "afile").write_text("")
    rc = main(["run", str(scenario(tmp_path)), option, str(tmp_path / "afile" / "sub" / "out.x")])
    assert_bad_input(rc, capsys, option, "is not a folder")
    assert runner.calls == [] and files(tmp_path) == ["afile", "s.toml"]


def test_csv_is_not_a_folder(tmp_path, capsys, runner):
    rc = main(["run", str(scenario(tmp_path)), "--csv", str(tmp_path)])
    assert_bad_input(rc, capsys, "is a folder")


@pytest.mark.parametrize("extra, fragment", [
    (["--csv", "out.csv"], "--out-dir"),
    (["--rrd", "out.rrd"], "--out-dir"),
    (["--rrd"], "--out-dir"),
])
def test_several_scenarios_need_out_dir(tmp_path, capsys, runner, recorder, extra, fragment):
    a, b = scenario(tmp_path, "a"), scenario(tmp_path, "b")
    rc = main(["run", str(a), str(b), *extra])
    assert_bad_input(rc, capsys, fragment)
    assert runner.calls == []


@pytest.mark.parametrize("extra, fragment", [
    (["--rrd"], "--rrd needs a file name"),
    (["--log-rate", "30"], "--log-rate"),
    (["--csv", "o.csv", "--out-dir", "."], "do not go together"),
    (["--rrd", "o.rrd", "--out-dir", "."], "takes no file name with --out-dir"),
    (["--csv", "same.out", "--rrd", "same.out"], "same file"),
])
def test_inconsistent_options(tmp_path, capsys, runner, recorder, monkeypatch, extra, fragment):
    monkeypatch.chdir(tmp_path)
    rc = main(["run", str(scenario(tmp_path)), *extra])
    assert_bad_input(rc, capsys, fragment)
    assert runner.calls == []
    assert files(tmp_path) == ["s.toml"]


def test_rrd_does_not_swallow_a_scenario(tmp_path, capsys, runner, recorder):
    a, b = scenario(tmp_path, "a"), scenario(tmp_path, "b")
    rc = main(["run", "--rrd", str(a), str(b)])
    assert_bad_input(rc, capsys, "refusing to write over a scenario")
    assert a.read_text() == GOOD
    assert runner.calls == []


def test_output_never_overwrites_the_input_csv(tmp_path, capsys, runner):
    (tmp_path / "speeds.csv").write_text("time,right,left\n0,1,1\n")
    path = scenario(tmp_path, text='[run]\nduration = 1.0\n[input]\ncsv = "speeds.csv"\n')
    rc = main(["run", str(path), "--csv", str(tmp_path / "speeds.csv")])
    assert_bad_input(rc, capsys, "refusing to write the csv output over the input")
    assert (tmp_path / "speeds.csv").read_text() == "time,right,left\n0,1,1\n"


def test_two_scenarios_with_one_name(tmp_path, capsys, runner):
    (tmp_path / "one").mkdir()
    (tmp_path / "two").mkdir()
    out_dir = tmp_path / "results"
    out_dir.mkdir()
    rc = main(["run", str(scenario(tmp_path / "one")), str(scenario(tmp_path / "two")),
               "--out-dir", str(out_dir)])
    assert_bad_input(rc, capsys, "would both write")
    assert files(out_dir) == []


@pytest.mark.parametrize("argv", [
    ["run", "x.toml", "--bogus"],
    ["run", "x.toml", "--log-rate", "-1", "--rrd", "o.rrd"],
    ["run", "x.toml", "--log-rate", "nan", "--rrd", "o.rrd"],
    ["run"],
    ["frobnicate"],
    [],
])
def test_command_line_errors_are_short(capsys, runner, argv):
    rc = main(argv)
    assert_bad_input(rc, capsys, "error:", max_lines=2)
    assert runner.calls == []


# ------------------------------------------------------------------------------------------
# Errors during a run: exit 2 or 3, no output left (and an older file untouched)
# ------------------------------------------------------------------------------------------

def test_setup_error_from_the_runner(tmp_path, capsys, runner):
    path = scenario(tmp_path)
    runner.fail["s"] = ScenarioError("cannot load MJCF 'x.xml': bad", file=path, key="vehicle.model")
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    assert_bad_input(rc, capsys, "[vehicle] model: cannot load MJCF")
    assert files(tmp_path) == ["s.toml"]


def test_non_finite_run(tmp_path, capsys, runner):
    path = scenario(tmp_path)
    runner.fail["s"] = DivergedError(f"{path}: the simulation went non-finite at t = 1.25 s (step 1250)")
    (tmp_path / "out.csv").write_text("old\n")
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    out, err = capsys.readouterr()
    assert rc == 3
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "non-finite at t = 1.25 s" in err and err.count(str(path)) == 1
    assert (tmp_path / "out.csv").read_text() == "old\n"
    assert files(tmp_path) == ["out.csv", "s.toml"]


def test_non_finite_in_a_later_scenario_leaves_no_output(tmp_path, capsys, runner, recorder):
    a, b = scenario(tmp_path, "a"), scenario(tmp_path, "b")
    runner.fail["b"] = DivergedError("went non-finite at t = 0.5 s")
    out_dir = tmp_path / "results"
    out_dir.mkdir()
    rc = main(["run", str(a), str(b), "--out-dir", str(out_dir), "--rrd"])
    out, err = capsys.readouterr()
    assert rc == 3 and f"{b}: went non-finite at t = 0.5 s" in err
    assert files(out_dir) == []
    assert len(runner.calls) == 2


def test_full_disk_while_recording(tmp_path, capsys, runner, recorder, monkeypatch):
    monkeypatch.setattr(recorder, "fail_on_write", OSError(28, "No space left on device"))
    path = scenario(tmp_path)
    rc = main(["run", str(path), "--csv", str(tmp_path / "o.csv"), "--rrd", str(tmp_path / "o.rrd")])
    assert_bad_input(rc, capsys, "cannot write", "o.rrd", "No space left on device")
    assert files(tmp_path) == ["s.toml"]


def test_full_disk_while_writing_the_csv(tmp_path, capsys, runner, monkeypatch):
    from trackforce.scenario import csvout

    def full(self, chunk, names=None):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(csvout.CsvStream, "write", full)
    rc = main(["run", str(scenario(tmp_path)), "--csv", str(tmp_path / "o.csv")])
    assert_bad_input(rc, capsys, "cannot write", "o.csv", "No space left on device", max_lines=1)
    assert files(tmp_path) == ["s.toml"]


def test_symlink_loop_at_csv(tmp_path, capsys, runner):
    (tmp_path / "loop.csv").symlink_to(tmp_path / "loop.csv")
    rc = main(["run", str(scenario(tmp_path)), "--csv", str(tmp_path / "loop.csv")])
    assert_bad_input(rc, capsys, "--csv", "loop.csv", "symbolic links", max_lines=1)
    assert runner.calls == []


@pytest.mark.parametrize("exc, status, message", [
    (KeyboardInterrupt(), 130, "trackforce: error: interrupted"),
    (Terminated(), 143, "trackforce: error: terminated (SIGTERM)"),
])
def test_interrupt_is_one_line_and_leaves_nothing(tmp_path, capsys, runner, exc, status, message):
    path = scenario(tmp_path)
    runner.fail["s"] = exc
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    out, err = capsys.readouterr()
    assert rc == status and err.strip() == message
    assert files(tmp_path) == ["s.toml"]


def test_internal_error_is_one_line_with_status_4(tmp_path, capsys, runner, monkeypatch):
    monkeypatch.delenv(cli.DEBUG_VARIABLE, raising=False)
    runner.fail["s"] = ZeroDivisionError("float division by zero")
    rc = main(["run", str(scenario(tmp_path)), "--csv", str(tmp_path / "out.csv")])
    out, err = capsys.readouterr()
    assert rc == 4 and "Traceback" not in err
    assert err.startswith("trackforce: error: internal error: ZeroDivisionError: float division by zero")
    assert "please report" in err and len(err.strip().splitlines()) == 1
    assert files(tmp_path) == ["s.toml"]
    monkeypatch.setenv(cli.DEBUG_VARIABLE, "1")
    assert main(["run", str(scenario(tmp_path))]) == 4
    assert "Traceback" in capsys.readouterr().err


def test_python_warnings_become_notes(tmp_path, capsys, runner, monkeypatch):
    import warnings

    def warn(names, rows):
        warnings.warn("the default slip_speed_eps rises to 0.0683 m/s", UserWarning)

    real = runner.run_scenario

    def run_scenario(scn, progress=None, sink=None, keep=True, **kw):
        warn(None, None)
        return real(scn, progress, sink, keep, **kw)

    monkeypatch.setattr(trackforce.scenario.runner, "run_scenario", run_scenario)
    path = scenario(tmp_path)
    assert main(["run", str(path)]) == 0
    err = capsys.readouterr().err
    assert err == "trackforce: note: the default slip_speed_eps rises to 0.0683 m/s\n"
    assert main(["run", str(path), "-q"]) == 0
    assert capsys.readouterr().err == ""


def test_unknown_expect_column_is_bad_input(tmp_path, capsys, runner):
    path = scenario(tmp_path, text=GOOD + "[expect.max]\nbetta = 0.1\n")
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    assert_bad_input(rc, capsys, "[expect.max] betta: unknown column 'betta'; did you mean 'beta'?")
    assert files(tmp_path) == ["s.toml"]


# ------------------------------------------------------------------------------------------
# Successful runs
# ------------------------------------------------------------------------------------------

SUMMARY = re.compile(r"^s: final x=3\.000 m y=-0\.500 m yaw=10\.00° \| 2 s simulated in 0\.50 s "
                     r"\(4\.00x real time\), output rows at 2 Hz$")


def test_run_writes_the_csv_and_prints_a_summary(tmp_path, capsys, runner):
    path = scenario(tmp_path)
    (tmp_path / "out.csv").write_text("old\n")
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    out, err = capsys.readouterr()
    assert rc == 0 and err == ""
    assert SUMMARY.match(out.strip()), out
    back = read_csv(tmp_path / "out.csv")
    expected = runner.columns(runner.calls[0][0])
    assert list(back) == list(expected)
    for k in expected:
        np.testing.assert_array_equal(back[k], expected[k])
    assert files(tmp_path) == ["out.csv", "s.toml"]


def test_run_without_outputs_still_runs(tmp_path, capsys, runner):
    a, b = scenario(tmp_path, "a"), scenario(tmp_path, "s")
    rc = main(["run", str(a), str(b)])
    out, err = capsys.readouterr()
    assert rc == 0 and len(runner.calls) == 2
    assert out.splitlines()[0].startswith("a: final x=") and SUMMARY.match(out.splitlines()[1])
    assert files(tmp_path) == ["a.toml", "s.toml"]


def test_quiet(tmp_path, capsys, runner):
    rc = main(["run", str(scenario(tmp_path)), "--quiet"])
    out, err = capsys.readouterr()
    assert rc == 0 and out == "" and err == ""
    assert runner.calls[0][1] is None


def test_out_dir_with_rrd(tmp_path, capsys, runner, recorder):
    a, b = scenario(tmp_path, "a"), scenario(tmp_path, "b")
    out_dir = tmp_path / "results"
    out_dir.mkdir()
    rc = main(["run", str(a), str(b), "--out-dir", str(out_dir), "--rrd", "--log-rate", "25"])
    assert rc == 0, capsys.readouterr().err
    assert files(out_dir) == ["a.csv", "a.rrd", "b.csv", "b.rrd"]
    assert [c[2] for c in recorder.calls] == [25.0, 25.0]
    assert [c[0] for c in recorder.calls] == ["a", "b"]


def test_out_dir_with_one_scenario(tmp_path, capsys, runner):
    out_dir = tmp_path / "results"
    out_dir.mkdir()
    rc = main(["run", str(scenario(tmp_path)), "--out-dir", str(out_dir)])
    assert rc == 0
    assert files(out_dir) == ["s.csv"]


def test_single_rrd(tmp_path, capsys, runner, recorder):
    path = scenario(tmp_path)
    rc = main(["run", str(path), "--rrd", str(tmp_path / "out.rrd")])
    assert rc == 0
    assert (tmp_path / "out.rrd").read_bytes() == b"RRF2" + bytes([5])   # every row streamed
    assert recorder.calls[0][2] is None
    assert files(tmp_path) == ["out.rrd", "s.toml"]


def test_rrd_is_imported_only_when_asked(tmp_path, capsys, runner, monkeypatch):
    monkeypatch.setitem(sys.modules, "trackforce.record.rerun_log", None)  # an import would fail
    assert main(["run", str(scenario(tmp_path)), "--csv", str(tmp_path / "o.csv")]) == 0


# ------------------------------------------------------------------------------------------
# [expect]
# ------------------------------------------------------------------------------------------

def test_expectations_hold(tmp_path, capsys, runner):
    path = scenario(tmp_path, text=GOOD + "[expect.final]\nx = [2.9, 3.1]\n[expect.max]\nbeta = 0.05\n"
                                          "[expect.min]\nload_right_1 = 80.0\n")
    rc = main(["run", str(path)])
    out, err = capsys.readouterr()
    assert rc == 0 and err == ""


def test_expectations_fail(tmp_path, capsys, runner):
    path = scenario(tmp_path, text=GOOD + "[expect.final]\nx = [2.9, 3.1]\nyaw = [0.2, 0.3]\n"
                                          "[expect.max]\nbeta = 0.04\n[expect.min]\nload_right_1 = 90.0\n")
    rc = main(["run", str(path), "--csv", str(tmp_path / "out.csv")])
    out, err = capsys.readouterr()
    assert rc == 1
    lines = err.strip().splitlines()
    assert lines == [f"{path}: expect.final.yaw: 0.174533 not in [0.2, 0.3]",
                     f"{path}: expect.max.beta: max 0.05 at t = 1 s exceeds 0.04",
                     f"{path}: expect.min.load_right_1: min 80 at t = 1 s is below 90"]
    assert SUMMARY.match(out.strip())
    assert (tmp_path / "out.csv").is_file()  # outputs are still written


def test_a_failed_expectation_does_not_stop_the_other_runs(tmp_path, capsys, runner):
    a = scenario(tmp_path, "a", GOOD + "[expect.final]\nx = [0.0, 1.0]\n")
    b = scenario(tmp_path, "b")
    out_dir = tmp_path / "results"
    out_dir.mkdir()
    rc = main(["run", str(a), str(b), "--out-dir", str(out_dir)])
    assert rc == 1 and len(runner.calls) == 2
    assert files(out_dir) == ["a.csv", "b.csv"]


# ------------------------------------------------------------------------------------------
# Progress bar
# ------------------------------------------------------------------------------------------

class Clock:
    def __init__(self, step):
        self.now, self.step = 0.0, step

    def __call__(self):
        self.now += self.step
        return self.now


def test_no_progress_when_stderr_is_not_a_terminal(tmp_path, capsys, runner, monkeypatch):
    monkeypatch.setattr(progress, "clock", Clock(1.0))
    runner.progress_steps = 10
    assert main(["run", str(scenario(tmp_path))]) == 0
    assert runner.calls[0][1] is None
    assert capsys.readouterr().err == ""


def test_progress_bar_on_a_terminal_after_two_seconds(tmp_path, capsys, runner, monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    monkeypatch.setattr(progress, "clock", Clock(0.5))
    runner.progress_steps = 10
    assert main(["run", str(scenario(tmp_path))]) == 0
    out, err = capsys.readouterr()
    assert "\r" in err and "100%" in err and "[####" in err
    assert err.endswith("\r") and err.split("\r")[-2].strip() == ""  # the bar is erased at the end
    assert "50%" not in err.split("\r")[1]  # the first drawing came after 2 s, not before
    assert SUMMARY.match(out.strip())


def test_no_progress_bar_for_a_quick_run(tmp_path, capsys, runner, monkeypatch):
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    monkeypatch.setattr(progress, "clock", Clock(0.01))
    runner.progress_steps = 10
    assert main(["run", str(scenario(tmp_path))]) == 0
    assert runner.calls[0][1] is not None
    assert capsys.readouterr().err == ""


# ------------------------------------------------------------------------------------------
# check, --version, --help
# ------------------------------------------------------------------------------------------

def test_check(tmp_path, capsys):
    good = scenario(tmp_path, "a")
    bad = scenario(tmp_path, "b", GOOD.replace("[run]", "[rnu]"))
    assert main(["check", str(good)]) == 0
    assert capsys.readouterr().out == f"{good}: ok\n"
    assert main(["check", str(good), str(bad)]) == 2
    out, err = capsys.readouterr()
    assert out == f"{good}: ok\n"
    assert "b.toml: rnu: unknown table 'rnu'; did you mean 'run'?" in err and "Traceback" not in err


def test_version(capsys):
    assert main(["--version"]) == 0
    assert re.match(r"^trackforce \S+\n$", capsys.readouterr().out)


def test_run_help_documents_every_option(capsys):
    assert main(["run", "--help"]) == 0
    out = capsys.readouterr().out
    for option in ("--csv", "--rrd", "--out-dir", "--log-rate", "--quiet", "SCENARIO.toml"):
        assert option in out
    assert "exit status" in out


def test_top_level_help(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "run" in out and "check" in out and "--version" in out


# ------------------------------------------------------------------------------------------
# The subcommand table: a command is one entry (name -> module with add_parser and main)
# ------------------------------------------------------------------------------------------

@pytest.fixture
def extra_command(monkeypatch):
    """A subcommand ``demo`` in a module of its own, entered in the table as sweep and fit
    will be: its parser takes ``--fail``, its main returns 1 with it and 0 without."""
    module = types.ModuleType("demo_command")

    def add_parser(subparsers):
        parser = subparsers.add_parser("demo", help="a command added by one table entry")
        parser.add_argument("--fail", action="store_true")
        return parser

    module.add_parser = add_parser
    module.main = lambda args: 1 if args.fail else 0
    monkeypatch.setitem(sys.modules, "demo_command", module)
    monkeypatch.setitem(cli.COMMANDS, "demo", "demo_command")
    return module


def test_a_table_entry_adds_a_subcommand(capsys, extra_command):
    assert main(["demo"]) == 0
    assert main(["demo", "--fail"]) == 1
    assert main(["--help"]) == 0
    assert "a command added by one table entry" in capsys.readouterr().out
    assert main(["demo", "--frob"]) == 2
    assert "error: unrecognized arguments: --frob" in capsys.readouterr().err


@pytest.mark.parametrize("name", list(cli.COMMANDS))
def test_every_table_entry_is_a_subcommand_of_its_name(capsys, name):
    assert main([name, "--help"]) == 0
    assert capsys.readouterr().out.startswith(f"usage: trackforce {name} ")
