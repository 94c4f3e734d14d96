"""The main job's recording opened in the real rerun viewer (under Xvfb, Mesa's software Vulkan):
the picture is not blank, the follow view shows the vehicle and the map the CoG path.

Skipped with the reason when the renderer's packages are missing (``tools/screenshot_rrd.py``
says which: ``apt-get install -y xvfb mesa-vulkan-drivers``). About a minute: a 2.5 s run of
``examples/step_steer.toml`` through the CLI, then one render.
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


def test_the_main_job_opens_with_the_vehicle_and_its_path_in_view(tmp_path):
    toml = (ROOT / "examples" / "step_steer.toml").read_text()
    toml = re.sub(r"duration = [0-9.]+", "duration = 2.5", toml.split("[expect")[0])
    (tmp_path / "short.toml").write_text(toml)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    run = subprocess.run([sys.executable, "-m", "trackforce", "run", str(tmp_path / "short.toml"),
                          "--rrd", str(tmp_path / "x.rrd"), "-q"],
                         capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]
    png = tool.render(tmp_path / "x.rrd", tmp_path / "x.png", 1600, 1000)
    tool.shrink(png, 0.5)
    a = np.asarray(Image.open(png).convert("RGB")).astype(int)
    h, w, _ = a.shape
    assert a.std() > 10.0                                        # not a blank screen
    top = slice(int(0.05 * h), int(0.58 * h))                    # the map (left), the follow view (right)
    follow, top_down = a[top, w // 2:], a[top, : w // 2]
    assert olive(follow).mean() > 0.01, "the follow view does not show the hull"
    assert yellow(top_down).sum() > 200, "the map does not show the CoG path"
