"""Every command of the READMEs runs as written, from a clean copy of the repository, does what
the text around it says, and leaves ``git status`` clean (whatever it writes is ignored).

The ``bash`` blocks of README.md, examples/README.md, examples/fit/README.md and
tools/wheel_workaround/README.md are run in order in one copy (a later command may use what an
earlier one wrote, as a reader would); ``trackforce`` is this checkout's code, imported from here
rather than from the copy: the same files, whose numba cache (keyed by their path) the rest of
the suite has warmed, where the copy's would compile every kernel again (80 s). Not run here:
``pip install`` (the environment is installed already) and ``python -m pytest`` of the whole
suite (it is this suite). Run only with TRACKFORCE_LONG=1, since they take a minute or more:
``trackforce bench``, the sweeps on a Ray instance (which starts one) and on Warp (which
compiles its kernels), the peer model's own tests and the PPO training (13 minutes, and the rl extra,
not in the test extra).
"""

from __future__ import annotations

import csv
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
READMES = ("README.md", "examples/README.md", "examples/fit/README.md", "tools/wheel_workaround/README.md")
NOT_RUN = ("python -m pip install", "python -m pytest")
LONG = ("trackforce bench", "--backend ray", "--backend warp", "tests/test_wheel_workaround.py", "train_ppo.py")
LONG_VARIABLE = "TRACKFORCE_LONG"


def commands(text: str) -> list[str]:
    """The shell commands of the text's ``bash`` blocks: continuation lines joined, comments
    dropped, ``a && b`` split."""
    out = []
    for block in text.split("```bash\n")[1:]:
        joined = block.split("```", 1)[0].replace("\\\n", " ")
        for line in joined.splitlines():
            line = line.split(" #", 1)[0].strip()
            out += [c.strip() for c in line.split("&&") if c.strip()]
    return out


def all_commands() -> list[tuple[str, str]]:
    return [(name, c) for name in READMES for c in commands((ROOT / name).read_text(encoding="utf-8"))]


def _clean_copy(folder: Path) -> Path:
    """The repository's tracked files, as committed or changed, in a fresh git repository."""
    files = subprocess.run(["git", "ls-files", "-z"], cwd=ROOT, capture_output=True, check=True).stdout
    copy = folder / "repo"
    for name in filter(None, files.decode().split("\0")):
        if (ROOT / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    git = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run(git + ["init", "-q"], cwd=copy, check=True)
    subprocess.run(git + ["add", "-A"], cwd=copy, check=True)
    subprocess.run(git + ["commit", "-qm", "copy"], cwd=copy, check=True)
    return copy


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    """The copy after every command ran, and (README, command, exit status, output) of each."""
    folder = tmp_path_factory.mktemp("readme")
    copy = _clean_copy(folder)
    bin_dir = folder / "bin"
    bin_dir.mkdir()
    # -P: the copy (the working directory) is not put first on sys.path, so trackforce comes from here
    (bin_dir / "trackforce").write_text(f"#!/bin/sh\nexec {shlex.quote(sys.executable)} -P -m trackforce \"$@\"\n")
    (bin_dir / "trackforce").chmod(0o755)
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"}
    results = []
    for readme, command in all_commands():
        if command.startswith(NOT_RUN) or (any(k in command for k in LONG) and not os.environ.get(LONG_VARIABLE)):
            continue
        res = subprocess.run(["bash", "-c", command], cwd=copy, env=env, capture_output=True, text=True,
                             timeout=1200)
        results.append((readme, command, res.returncode, res.stdout + res.stderr))
    return copy, results


def test_the_readmes_have_commands():
    cmds = [c for _, c in all_commands()]
    assert any(c.startswith("trackforce run") for c in cmds) and any(c.startswith("trackforce sweep") for c in cmds)
    assert not any(w in " ".join(cmds) for w in ("S.toml", "measured.csv", "cd examples"))   # as written


def test_every_command_exits_0(ran):
    _, results = ran
    failed = [f"{readme}: {command}: exit {rc}\n{out[-600:]}" for readme, command, rc, out in results if rc != 0]
    assert not failed, "\n\n".join(failed)


def test_the_checkout_stays_clean(ran):
    copy, _ = ran
    status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=all"], cwd=copy,
                            capture_output=True, text=True, check=True).stdout
    assert status == "", f"README commands left files that .gitignore does not list:\n{status}"


def test_the_outputs_are_where_the_text_says(ran):
    copy, _ = ran
    for name in ("results/step_steer.csv", "results/step_steer.rrd", "results/pivot_turn.csv",
                 "out/step_steer.csv", "out/step_steer.rrd", "out/stops/summary.png", "out/stops/paths.rrd",
                 "out/turns/case-0.csv", "out/turns/case-0.rrd", "out/fit/fitted.toml", "out/fit/fit.json",
                 "out/fit/fit.png", "out/fit/report/fit.png"):
        assert (copy / name).is_file(), name
    mu = _summary(copy / "out" / "mu" / "summary.csv")
    assert len(mu) == 6 and {row["status"] for row in mu} == {"0"}     # "six cases, every [expect] holds"
    assert len(_summary(copy / "out" / "stops" / "summary.csv")) == 12


def _summary(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))
