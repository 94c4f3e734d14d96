"""Outputs that are not regular files: FIFOs, character devices, symlinks, standard output.

They are written in place (a FIFO or device cannot be replaced atomically: the rename would
turn it into a regular file) and stay what they were; a symlink is followed, its target gets
the file and the link stays. Only nodes made in tmp_path are used, never the machine's /dev.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from helpers import scenario_text

from trackforce.cli import main
from trackforce.outfile import OutputFile
from trackforce.scenario.csvout import read_csv, write_csv

ROOT = Path(__file__).resolve().parent.parent

SHORT = scenario_text(0.5, [0.0, 0.2], [0.0, 1.0], [0.0, 1.2])


@pytest.fixture
def short(tmp_path) -> Path:
    path = tmp_path / "short.toml"
    path.write_text(SHORT)
    return path


def listing(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_fifo_stays_a_fifo_and_its_reader_gets_the_csv(tmp_path, short, capsys):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    got = []
    reader = threading.Thread(target=lambda: got.append(fifo.read_text()))
    reader.start()
    rc = main(["run", str(short), "--csv", str(fifo), "-q"])
    reader.join(timeout=60)
    assert rc == 0, capsys.readouterr().err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    lines = got[0].splitlines()
    assert lines[0].startswith("t,x,y,yaw,") and len(lines) == 1 + 51   # 100 Hz rows over 0.5 s
    assert listing(tmp_path) == ["pipe.csv", "short.toml"]   # no temporary file beside it


@pytest.mark.skipif(os.geteuid() != 0, reason="making a device node needs root")
def test_character_device_stays_a_device(tmp_path, short, capsys):
    null = tmp_path / "null"
    os.mknod(null, stat.S_IFCHR | 0o666, os.makedev(1, 3))   # the null device's numbers
    rc = main(["run", str(short), "--csv", str(null), "-q"])
    assert rc == 0, capsys.readouterr().err
    st = os.lstat(null)
    assert stat.S_ISCHR(st.st_mode) and st.st_rdev == os.makedev(1, 3)
    assert listing(tmp_path) == ["null", "short.toml"]


def test_symlink_stays_a_link_and_its_target_gets_the_csv(tmp_path, short, capsys):
    target = tmp_path / "data" / "real.csv"
    target.parent.mkdir()
    target.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    rc = main(["run", str(short), "--csv", str(link), "-q"])
    assert rc == 0, capsys.readouterr().err
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert read_csv(target)["t"][-1] == 0.5
    assert listing(tmp_path) == ["data", "link.csv", "short.toml"]
    assert listing(target.parent) == ["real.csv"]


def test_dangling_symlink_makes_its_target(tmp_path):
    link = tmp_path / "link.csv"
    link.symlink_to(tmp_path / "new.csv")
    write_csv({"t": [0.0, 1.0]}, link)
    assert link.is_symlink() and (tmp_path / "new.csv").read_text() == "t\n0.0\n1.0\n"


def test_csv_to_stdout_puts_the_summary_on_stderr(tmp_path, short):
    proc = subprocess.run([sys.executable, "-m", "trackforce.cli", "run", str(short), "--csv", "-"],
                          capture_output=True, text=True, timeout=300, cwd=tmp_path,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[0].startswith("t,x,y,yaw,") and len(lines) == 52
    assert "short: final x=" in proc.stderr and "output rows at 100 Hz" in proc.stderr
    assert listing(tmp_path) == ["short.toml"]


@pytest.mark.parametrize("make, fragment", [
    (lambda p: p.mkdir(), "is a folder"),
    (lambda p: p.symlink_to(p), "symbolic links"),
])
def test_refused_paths(tmp_path, make, fragment):
    path = tmp_path / "out.csv"
    make(path)
    with pytest.raises(OSError, match=fragment):
        OutputFile(path)


def test_output_file_kinds(tmp_path):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    assert OutputFile(fifo).direct and not OutputFile(tmp_path / "new.csv").direct
    assert OutputFile("-").to_stdout and OutputFile("-").stage() is None
    regular = tmp_path / "old.csv"
    regular.write_text("old\n")
    out = OutputFile(regular)
    with out.open("w") as fh:
        fh.write("new\n")
    assert regular.read_text() == "old\n"          # in place only once committed
    out.commit()
    assert regular.read_text() == "new\n" and listing(tmp_path) == ["fifo", "old.csv"]


@pytest.fixture
def full_disk(tmp_path):
    """A 200 kB tmpfs mounted in tmp_path (root only): a disk that fills up mid-run."""
    folder = tmp_path / "tiny"
    folder.mkdir()
    if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", str(folder)],
                                           capture_output=True).returncode != 0:
        pytest.skip("cannot mount a small tmpfs here")
    try:
        yield folder
    finally:
        subprocess.run(["umount", str(folder)], check=True)


@pytest.mark.parametrize("option", ["--csv", "--rrd"])
def test_full_disk_is_exit_2_and_leaves_no_file(tmp_path, full_disk, option):
    path = tmp_path / "long.toml"
    path.write_text(SHORT.replace("duration = 0.5", "duration = 20.0") + "[output]\nrate = 1000.0\n")
    proc = subprocess.run([sys.executable, "-m", "trackforce.cli", "run", str(path), option,
                           str(full_disk / f"out.{option[2:]}"), "-q"], capture_output=True, text=True,
                          timeout=300, env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr == f"trackforce: error: cannot write {full_disk}/out.{option[2:]}: No space left on device\n"
    assert listing(full_disk) == []
