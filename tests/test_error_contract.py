"""Nothing a user can type into a scenario produces a traceback (issue 15 item 4, issue 14 item 8).

Each case goes through the real command line: exit status 2, one to three lines on stderr that
name the file (and the key, as ``[table] key``), no traceback. Cases the landed code crashed,
hung or exhausted memory on run in a subprocess with a time and memory limit.
"""

from __future__ import annotations

import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest

from trackforce.cli import main

ROOT = Path(__file__).resolve().parent.parent

RUN = "[run]\nduration = 2.0\n"
INPUT = "[input]\ntime = [0.0, 1.0]\nright = [0.0, 1.0]\nleft = [0.0, 1.5]\n"
CSV = "time,right,left\n0,0,0\n1,1,1.5\n"


def toml(text: str):
    """A case whose scenario is ``text`` (tmp_path/s.toml)."""
    def build(tmp_path: Path) -> Path:
        path = tmp_path / "s.toml"
        path.write_text(text, encoding="utf-8")
        return path
    return build


def with_input_csv(make_csv):
    """A scenario reading ``[input] csv = "speeds.csv"``, that file made by ``make_csv(path)``."""
    def build(tmp_path: Path) -> Path:
        make_csv(tmp_path / "speeds.csv")
        return toml(RUN + '[input]\ncsv = "speeds.csv"\n')(tmp_path)
    return build


def with_model(make_model):
    """A scenario whose ``[vehicle] model = "tank.xml"`` is made by ``make_model(path)``."""
    def build(tmp_path: Path) -> Path:
        make_model(tmp_path / "tank.xml")
        return toml(RUN + '[vehicle]\nmodel = "tank.xml"\n' + INPUT)(tmp_path)
    return build


def loop(path: Path) -> None:
    """A symbolic link loop: path -> path.b -> path."""
    b = path.with_name(path.name + ".b")
    os.symlink(b.name, path)
    os.symlink(path.name, b)


def deep(opening: str, closing: str, depth: int = 100_000) -> str:
    return RUN + INPUT + "[output]\nsensor = " + opening * depth + closing * depth + "\n"


# name: (build(tmp_path) -> scenario path, key shown as "[table] key" or None, fragment)
CASES = {
    # issue 15 item 4, as listed
    "arrays 100 000 deep": (toml(deep("[", "]")), None, "nested too deep"),
    "inline tables 100 000 deep": (toml(deep("{a = ", "}")), None, "nested too deep"),
    "duration 1e308": (toml("[run]\nduration = 1e308\n" + INPUT), "[run] duration", "<= 2e6 s"),
    "duration huge integer": (toml("[run]\nduration = 99999999999999999999\n" + INPUT),
                              "[run] duration", "<= 2e6 s"),
    "rate 1e-308": (toml(RUN + INPUT + "[output]\nrate = 1e-308\n"), "[output] rate",
                    ">= 1/duration = 0.5 Hz"),
    "timestep 1e-9": (toml(RUN + "timestep = 1e-9\n" + INPUT), "[run] timestep", ">= 1e-5 s"),
    "history 1e6": (toml(RUN + INPUT + "[model]\nhistory = 1e6\n"), "[model] history", "<= 3600 s"),
    "cells int64 max": (toml(RUN + INPUT + "[vehicle]\ncells = [9223372036854775807, 1]\n"),
                        "[vehicle] cells", "value 1 of 2: must be <= 64 cells"),
    "cells 3000 x 3000": (toml(RUN + INPUT + "[vehicle]\ncells = [3000, 3000]\n"),
                          "[vehicle] cells", "<= 64 cells"),
    "symlink loop at input csv": (with_input_csv(loop), "[input] csv", "symbolic links"),
    "symlink loop at vehicle model": (with_model(loop), "[vehicle] model", "symbolic links"),
    # issue 14 item 8
    "history 1e-9": (toml(RUN + INPUT + "[model]\nhistory = 1e-9\n"), "[model] history",
                     ">= 1 s (a shorter horizon cuts the contact windows"),
    "load_iterations int64 max": (toml(RUN + INPUT + "[model]\nload_iterations = 9223372036854775807\n"),
                                  "[model] load_iterations", "<= 100"),
    "load_iterations 99999999999": (toml(RUN + INPUT + "[model]\nload_iterations = 99999999999\n"),
                                    "[model] load_iterations", "<= 100"),
    "history 30 s at 1e-6": (toml("[run]\nduration = 0.005\ntimestep = 1e-6\n" + INPUT),
                             "[run] timestep", ">= 1e-5 s"),
    "input time 1e308": (toml(RUN + "[input]\ntime = [-1e308, 1e308]\nright = [0, 1]\nleft = [0, 1]\n"),
                         "[input] time", "value 1 of 2: must be between -1e9 and 1e9 s"),
    "initial x 2e10": (toml(RUN + INPUT + "[initial]\nx = 2e10\n"), "[initial] x", "between -1e6 and 1e6 m"),
    "initial vx 1e11": (toml(RUN + INPUT + "[initial]\nvx = 1e11\n"), "[initial] vx", "100 m/s"),
    "initial yaw_deg 1e308": (toml(RUN + INPUT + "[initial]\nyaw_deg = 1e308\n"), "[initial] yaw_deg",
                              "1e6 deg"),
    # more of the same kinds
    "initial omega": (toml(RUN + INPUT + "[initial]\nomega = -1e3\n"), "[initial] omega", "rad/s"),
    "track speed 1e9": (toml(RUN + "[input]\ntime = [0.0, 1.0]\nright = [0, 1e9]\nleft = [0, 1]\n"),
                        "[input] right", "value 2 of 2: must be between -100 and 100 m/s"),
    "km/h": (toml(RUN + INPUT.replace("1.5", "400") + 'unit = "km/h"\n'), "[input] left", "360 km/h"),
    "rpm": (toml(RUN + INPUT.replace("1.5", "1e6") + 'unit = "rpm"\n'), "[input] left", "1e5 rpm"),
    "torque 1e12": (toml(RUN + '[vehicle]\ndrivetrain = "torque"\n'
                          + INPUT.replace("1.5", "1e12")), "[input] left", "1e7 N m"),
    "csv speed 1e9": (with_input_csv(lambda p: p.write_text(CSV + "2,1e9,1\n")), "[input] csv",
                      "line 4, column right: must be between -100 and 100 m/s"),
    "csv time 1e300": (with_input_csv(lambda p: p.write_text(CSV + "1e300,1,1\n")), "[input] csv",
                       "line 4, column time"),
    "timestep 0.05": (toml(RUN + "timestep = 0.05\n" + INPUT), "[run] timestep",
                      "<= 0.02 s (above it the explicit shear damper"),
    "1e9 steps": (toml("[run]\nduration = 1e5\ntimestep = 1e-4\n" + INPUT), "[run] duration",
                  "1e9 steps at [run] timestep = 0.0001 s: at most 1e8 steps"),
    "rate above the step rate": (toml(RUN + "timestep = 0.001\n" + INPUT + "[output]\nrate = 2000\n"),
                                 "[output] rate", "must not exceed the step rate"),
    "cells per shoe": (toml(RUN + INPUT + "[vehicle]\ncells = [64, 64]\n"), "[vehicle] cells",
                       "kx*ky must be <= 1024"),
    "mass 1e300": (toml(RUN + INPUT + "[vehicle]\nmass = 1e300\n"), "[vehicle] mass", "<= 1e8 kg"),
    "wheel_x 1e300": (toml(RUN + INPUT + "[vehicle.right]\nwheel_x = [1e300, -1e300]\n"),
                      "[vehicle.right] wheel_x", "value 1 of 2"),
    "friction 1e9": (toml(RUN + INPUT + "[terrain]\nfriction = 1e9\n"), "[terrain] friction", "<= 5"),
    "sensor 450 deep": (toml(deep("[", "]", 450)), "[output] sensor", "must be a number, got an array"),
    "sensor 450 deep, one value": (toml(RUN + INPUT + "[output]\nsensor = [" + "[" * 400 + "]" * 400 + "]\n"),
                                   "[output] sensor", "must be a number"),
    "integer of 5000 digits": (toml("[run]\nduration = " + "9" * 5000 + "\n" + INPUT), None,
                               "not valid TOML: Exceeds the limit"),
    "not UTF-8": (lambda tmp: _bytes(tmp, b"[run]\nduration = 1.0 # caf\xe9\n"), None,
                  "byte 0xe9 at line 2, column 21"),
    "folder as scenario": (lambda tmp: tmp, None, "a folder, not a regular file"),
    "missing scenario": (lambda tmp: tmp / "nope.toml", None, "No such file or directory"),
    "FIFO as input csv": (with_input_csv(os.mkfifo), "[input] csv", "a FIFO, not a regular file"),
    "FIFO as vehicle model": (with_model(os.mkfifo), "[vehicle] model", "is a FIFO, not an MJCF file"),
    "folder as input csv": (with_input_csv(os.mkdir), "[input] csv", "a folder, not a regular file"),
    "input csv not UTF-8": (with_input_csv(lambda p: p.write_bytes(b"time,right,left\n0,0,0\n1,\xff,1\n")),
                            "[input] csv", "speeds.csv: not UTF-8 text: byte 0xff at line 3, column 3"),
    "key with newlines": (toml(RUN + INPUT + '[expect.final]\n"a\\nb\\nc\\nd" = [0, 1]\n[expect.max]\n'
                               '"e\\nf\\ng" = "x"\n'), "[expect.max] e\\nf\\ng", "must be a number"),
}


def _bytes(tmp_path: Path, raw: bytes) -> Path:
    path = tmp_path / "s.toml"
    path.write_bytes(raw)
    return path


def assert_contract(rc: int, err: str, path: Path, key: str | None, fragment: str) -> None:
    assert rc == 2, err
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert 1 <= len(lines) <= 3, err
    assert lines[0].startswith(f"trackforce: error: {path}: "), err
    if key is not None:
        assert f"{path}: {key}: " in err, err
    assert fragment in err, err


@pytest.mark.parametrize("command", ["check", "run"])
@pytest.mark.parametrize("case", list(CASES), ids=list(CASES))
def test_bad_scenario_gives_exit_2_and_a_short_message(tmp_path, capsys, case, command):
    build, key, fragment = CASES[case]
    path = build(tmp_path)
    rc = main([command, str(path)])
    out, err = capsys.readouterr()
    assert out == ""
    assert_contract(rc, err, path, key, fragment)
    assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_every_message_is_one_line(tmp_path, capsys):
    """The bounds' reasons keep each message on one line (a terminal wraps it, we do not)."""
    for k, (build, key, fragment) in enumerate(CASES.values()):
        folder = tmp_path / str(k)
        folder.mkdir()
        path = build(folder)
        main(["check", str(path)])
        err = capsys.readouterr().err
        assert len(err.strip().splitlines()) == 1, (key, fragment, err)


def test_a_byte_order_mark_is_accepted(tmp_path, capsys):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + (RUN + INPUT).encode())
    from trackforce.scenario.load import load_scenario

    assert load_scenario(path).duration == 2.0


# ------------------------------------------------------------------------------------------
# In a subprocess: what hung, crashed or ate memory on the landed code
# ------------------------------------------------------------------------------------------

MEMORY_LIMIT = 3 * 2**30


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def cli(args: list[str], cwd: Path, timeout: float = 60.0) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.run([sys.executable, "-m", "trackforce.cli", *args], capture_output=True,
                          text=True, cwd=cwd, env=env, timeout=timeout, preexec_fn=_limit_memory)


def test_check_dev_zero_does_not_read_it(tmp_path):
    out = cli(["check", "/dev/zero"], tmp_path)
    assert_contract(out.returncode, out.stderr, Path("/dev/zero"), None,
                    "a character device, not a regular file")


def test_check_fifo_does_not_block(tmp_path):
    fifo = tmp_path / "s.toml"
    os.mkfifo(fifo)
    out = cli(["check", str(fifo)], tmp_path, timeout=30)
    assert_contract(out.returncode, out.stderr, fifo, None, "a FIFO, not a regular file")
    assert fifo.exists() and not fifo.is_file()


@pytest.mark.parametrize("case", ["arrays 100 000 deep", "history 1e6", "cells 3000 x 3000",
                                  "FIFO as input csv"])
def test_run_in_a_subprocess(tmp_path, case):
    build, key, fragment = CASES[case]
    path = build(tmp_path)
    out = cli(["run", str(path), "--csv", str(tmp_path / "out.csv")], tmp_path)
    assert_contract(out.returncode, out.stderr, path, key, fragment)
    assert not (tmp_path / "out.csv").exists()
