"""SIGTERM and SIGINT stop `trackforce run` promptly, with no traceback and no file left behind.

``timeout``, CI cancellation and ``docker stop`` send SIGTERM (exit status 143); Ctrl-C sends
SIGINT (130). Each case runs the real command in a subprocess on a long scenario, signals it once
its outputs are being written, and checks that it exits within a few seconds and that neither an
output nor a hidden temporary (``.<name>.*.part.*``) file is left.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import scenario_text

ROOT = Path(__file__).resolve().parent.parent

LONG = scenario_text(600.0, [0.0, 1.0], [0.0, 3.0], [0.0, 3.5])


def _all_files(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def _wait_for_part_file(folder: Path, proc, timeout: float) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end and proc.poll() is None:
        if any(".part" in p.name for p in folder.rglob(".*")):
            return
        time.sleep(0.05)
    raise AssertionError(f"no temporary output appeared (exit status {proc.poll()})")


@pytest.mark.parametrize("sig, status", [(signal.SIGTERM, 143), (signal.SIGINT, 130)],
                         ids=["SIGTERM", "SIGINT"])
@pytest.mark.parametrize("several", [False, True], ids=["one", "out-dir"])
def test_signal_stops_the_run_and_leaves_nothing(tmp_path, sig, status, several):
    names = ["a.toml", "b.toml"] if several else ["a.toml"]
    for name in names:
        (tmp_path / name).write_text(LONG)
    outputs = ["--out-dir", "results", "--rrd"] if several else ["--csv", "out.csv", "--rrd", "out.rrd"]
    if several:
        (tmp_path / "results").mkdir()
    proc = subprocess.Popen(
        [sys.executable, "-m", "trackforce.cli", "run", *names, *outputs], cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)}, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        _wait_for_part_file(tmp_path, proc, timeout=120)
        time.sleep(2.0)                       # well into the run (600 s would take minutes)
        sent = time.monotonic()
        proc.send_signal(sig)
        out, err = proc.communicate(timeout=30)
        took = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == status, err
    assert took < 5.0, f"took {took:.1f} s to stop"
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err
    expected = names + (["results"] if several else [])
    assert _all_files(tmp_path) == sorted(expected)


def test_an_interrupt_inside_the_plugins_init_is_not_lost(monkeypatch):
    """Ctrl-C while ``mujoco.MjData(model)`` runs the plugin's init (a ctypes callback, which would
    print and drop the exception) comes out of ``new_data`` once MuJoCo has returned."""
    import mujoco

    from trackforce.mj.plugin import registration
    from trackforce.mj.scene import add_vehicle

    assert registration.register()
    spec = mujoco.MjSpec()
    add_vehicle(spec, "paper", prefix="a/", history=0.5)
    model = spec.compile()

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr(registration, "init_instance", interrupted)
    with pytest.raises(KeyboardInterrupt):
        registration.new_data(model)
    registration.raise_interrupt()            # raised once: nothing left over
