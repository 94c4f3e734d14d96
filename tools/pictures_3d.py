"""The README's pictures of the 3-D vehicle (MODEL.md section 13), from the real rerun viewer.

    python tools/pictures_3d.py                    # docs/img/step_steer_3d.png, ramp_15deg.png, bumps_3ms.png
    python tools/pictures_3d.py --out /tmp/pics --keep /tmp/runs   # elsewhere; keep scenarios and .rrd

Three scenarios, written to a temporary folder (with their ground files) and run with
``trackforce run S.toml --rrd`` (the recording a user gets), then rendered by
``tools/screenshot_rrd.py`` (needs ``xvfb`` and ``mesa-vulkan-drivers``, see there) at half size
in 256 colours:

- ``step_steer_3d``: ``examples/step_steer.toml`` with ``[vehicle] body = "3d"`` on the flat
  floor, at 9.3 s (the steady turn, the vehicle's left side towards the follow view's eye);
- ``ramp_15deg``: a 10 m long 15 deg ramp (a tilted box) from flat ground up to a plateau 2.6 m
  high, climbed at 2.5 m/s, at 6 s (halfway up);
- ``bumps_3ms``: the +-0.1 m egg-crate bumps at 1 m wavelength (``mj.ground.bumps``: 60 x 20 m,
  5 cm cells) crossed at 3 m/s, at 8 s.

About two minutes (three runs, three renders of about 30 s each).
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _screenshot_tool():
    spec = importlib.util.spec_from_file_location("screenshot_rrd", ROOT / "tools" / "screenshot_rrd.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def step_steer_3d() -> str:
    """The paper's step steer as a 3-D vehicle on the flat floor (no [expect]: its bounds are the
    planar run's)."""
    text = (ROOT / "examples" / "step_steer.toml").read_text().split("# Outcome")[0]
    return text.replace('[vehicle]\nmodel = "paper"\n', '[vehicle]\nmodel = "paper"\nbody = "3d"\n')


def ramp_ground(angle_deg: float = 15.0, length: float = 10.0, half_width: float = 4.0,
                thickness: float = 1.0, plateau: float = 12.0) -> str:
    """MJCF of a floor, a ramp from x = 0 rising at ``angle_deg`` over ``length`` [m] along its
    slope (a box tilted about y) and a plateau at its top."""
    a = math.radians(angle_deg)
    top = length * math.sin(a)
    cx = 0.5 * length * math.cos(a) + 0.5 * thickness * math.sin(a)
    cz = 0.5 * top - 0.5 * thickness * math.cos(a)
    px = length * math.cos(a) + 0.5 * plateau - 0.01
    return f"""<mujoco model="ramp">
  <asset>
    <texture type="2d" name="floor" builtin="checker" rgb1=".25 .26 .25" rgb2=".2 .21 .2" width="300" height="300"/>
    <material name="floor" texture="floor" texrepeat="5 5"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor"/>
    <geom name="ramp" type="box" size="{0.5 * length:.6g} {half_width:.6g} {0.5 * thickness:.6g}"
          pos="{cx:.6g} 0 {cz:.6g}" euler="0 {-angle_deg:.6g} 0" rgba="0.55 0.5 0.4 1"/>
    <geom name="plateau" type="box" size="{0.5 * plateau:.6g} {half_width:.6g} {0.5 * top:.6g}"
          pos="{px:.6g} 0 {0.5 * top:.6g}" rgba="0.48 0.45 0.37 1"/>
  </worldbody>
  <compiler angle="degree"/>
</mujoco>
"""


RAMP = """# A 15 deg ramp climbed at 2.5 m/s: flat run-up, the ramp, the plateau; stop there.
[run]
duration = 12.0

[vehicle]
model = "paper"
body = "3d"

[ground]
mjcf = "ramp.xml"

[initial]
x = -8.0

[input]
time  = [0.0, 1.0, 9.0, 10.0]
right = [0.0, 2.5, 2.5, 0.0]
left  = [0.0, 2.5, 2.5, 0.0]
"""

BUMPS = """# The +-0.1 m egg-crate bumps (1 m wavelength) crossed at 3 m/s.
[run]
duration = 8.0

[vehicle]
model = "paper"
body = "3d"

[ground]
mjcf = "bumps.xml"

[initial]
x = -25.0
vx = 3.0

[input]
time  = [0.0, 8.0]
right = [3.0, 3.0]
left  = [3.0, 3.0]
"""


def bumps_ground() -> str:
    import mujoco

    from trackforce.mj import ground

    spec = mujoco.MjSpec()
    ground.bumps(spec)
    return spec.to_xml()


def scenarios(folder: Path) -> list[tuple[str, Path, float | None]]:
    """(picture name, scenario file, time shown [s] or None for the end) of each picture."""
    (folder / "ramp.xml").write_text(ramp_ground())
    (folder / "bumps.xml").write_text(bumps_ground())
    out = []
    for name, text, at in (("step_steer_3d", step_steer_3d(), 9.3), ("ramp_15deg", RAMP, 6.0),
                           ("bumps_3ms", BUMPS, None)):
        path = folder / f"{name}.toml"
        path.write_text(text)
        out.append((name, path, at))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "img"), help="folder of the pictures")
    ap.add_argument("--keep", default=None, help="write the scenarios and recordings here (kept)")
    ap.add_argument("--only", action="append", default=[], help="make only this picture (repeatable)")
    args = ap.parse_args(argv)
    tool = _screenshot_tool()
    if tool.missing():
        print("pictures_3d: needs " + "; ".join(tool.missing()), file=sys.stderr)
        return 2
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(args.keep or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for name, path, at in scenarios(folder):
            if args.only and name not in args.only:
                continue
            rrd = folder / f"{name}.rrd"
            run = subprocess.run([sys.executable, "-m", "trackforce", "run", str(path), "--rrd", str(rrd), "-q"],
                                 capture_output=True, text=True, env=env, cwd=folder, timeout=900)
            if run.returncode != 0:
                print(f"pictures_3d: {name}: trackforce run exited {run.returncode}:\n{run.stderr[-1500:]}",
                      file=sys.stderr)
                return 1
            png = out / f"{name}.png"
            with tempfile.TemporaryDirectory() as cut:
                source = rrd if at is None else tool.cut(rrd, at, cut)
                tool.shrink(tool.render(source, png), 0.5, 256)
            print(png, f"{png.stat().st_size / 1e3:.0f} kB")
    return 0


if __name__ == "__main__":
    sys.exit(main())
