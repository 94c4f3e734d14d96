"""Recordings opened in the real rerun viewer (under Xvfb, Mesa's software Vulkan): the main job's
picture is not blank, the follow view shows the vehicle and the map the CoG path; the 3-D
vehicle's shows it on the ramp it climbs, over the drawn ground.

Skipped with the reason when the renderer's packages are missing (``tools/screenshot_rrd.py``
says which: ``apt-get install -y xvfb mesa-vulkan-drivers``). About a minute each: a short run
through the CLI, then one render.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("rerun")
from helpers import load_tool  # noqa: E402

Image = pytest.importorskip("PIL.Image")

ROOT = Path(__file__).resolve().parents[1]


tool = load_tool("screenshot_rrd")
pytestmark = pytest.mark.skipif(bool(tool.missing()), reason="screenshot renderer needs " + "; ".join(tool.missing()))


def olive(a: np.ndarray) -> np.ndarray:
    """Pixels of the hull's olive (seen through, over the dark background)."""
    r, g, b = a[..., 0], a[..., 1], a[..., 2]
    return (g > r) & (r > b) & (g - b > 15) & (g > 40) & (g < 170)


def yellow(a: np.ndarray) -> np.ndarray:
    """Pixels of the CoG path."""
    return (a[..., 0] > 180) & (a[..., 1] > 160) & (a[..., 2] < 90)


def brown(a: np.ndarray) -> np.ndarray:
    """Pixels of the ramp of examples/ground/ramp15.xml (rgba 0.45 0.42 0.35), lit."""
    r, g, b = a[..., 0], a[..., 1], a[..., 2]
    return (r > g) & (g > b) & (r - b > 15) & (r > 60) & (r < 200)


def shot(tmp_path, example: str, duration: float) -> np.ndarray:
    """The opening screen (half size, RGB) of ``example`` cut to ``duration`` [s], run through
    the CLI with --rrd."""
    toml = (ROOT / "examples" / example).read_text()
    toml = re.sub(r"duration = [0-9.]+", f"duration = {duration}", toml.split("[expect")[0])
    toml = toml.replace('mjcf = "ground/', f'mjcf = "{ROOT / "examples" / "ground"}/')
    (tmp_path / "short.toml").write_text(toml)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    run = subprocess.run([sys.executable, "-m", "trackforce", "run", str(tmp_path / "short.toml"),
                          "--rrd", str(tmp_path / "x.rrd"), "-q"],
                         capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    png = tool.render(tmp_path / "x.rrd", tmp_path / "x.png", 1600, 1000)
    tool.shrink(png, 0.5)
    return np.asarray(Image.open(png).convert("RGB")).astype(int)


def test_the_main_job_opens_with_the_vehicle_and_its_path_in_view(tmp_path):
    a = shot(tmp_path, "step_steer.toml", 2.5)
    h, w, _ = a.shape
    assert a.std() > 10.0                                        # not a blank screen
    top = slice(int(0.05 * h), int(0.58 * h))                    # the map (left), the follow view (right)
    follow, top_down = a[top, w // 2:], a[top, : w // 2]
    assert olive(follow).mean() > 0.01, "the follow view does not show the hull"
    assert yellow(top_down).sum() > 200, "the map does not show the CoG path"


def test_a_3d_recording_shows_the_vehicle_on_its_ground(tmp_path):
    """examples/ramp_climb.toml at 5 s, halfway up the 15 deg ramp: the follow view shows the
    hull over the ramp (which fills a good part of it), the map the CoG path over the floor."""
    a = shot(tmp_path, "ramp_climb.toml", 5.0)
    h, w, _ = a.shape
    assert a.std() > 10.0
    top = slice(int(0.05 * h), int(0.58 * h))
    follow, top_down = a[top, w // 2:], a[top, : w // 2]
    assert olive(follow).mean() > 0.01, "the follow view does not show the hull"
    assert brown(follow).mean() > 0.05, "the follow view does not show the ramp"
    assert yellow(top_down).sum() > 200, "the map does not show the CoG path"
