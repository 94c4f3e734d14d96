"""The README's pictures of the 3-D vehicle (MODEL.md section 13), from the real rerun viewer.

    python tools/pictures_3d.py                    # docs/img/step_steer_3d.png, ramp_15deg.png, bumps_3ms.png
    python tools/pictures_3d.py --out /tmp/pics --keep /tmp/runs   # elsewhere; keep scenarios and .rrd

Three scenarios, run with ``trackforce run S.toml --rrd`` (the recording a user gets) and
rendered by ``tools/screenshot_rrd.py`` (needs ``xvfb`` and ``mesa-vulkan-drivers``, see there)
at half size in 256 colours:

- ``step_steer_3d``: ``examples/step_steer.toml`` with ``[vehicle] body = "3d"`` (written to a
  temporary folder) on the flat floor, at 9.3 s: the steady turn, the vehicle's left side
  towards the follow view's eye;
- ``ramp_15deg``: ``examples/ramp_climb.toml``, the 15 deg ramp climbed at 2 m/s, at 5 s
  (halfway up);
- ``bumps_3ms``: ``examples/bumps.toml``, the +-0.1 m egg-crate bumps at 1 m wavelength crossed
  at 3 m/s, at its end (10 s).

About two minutes (three runs, three renders of about 30 s each).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def step_steer_3d() -> str:
    """The paper's step steer as a 3-D vehicle on the flat floor (no [expect]: its bounds are the
    planar run's)."""
    text = (ROOT / "examples" / "step_steer.toml").read_text().split("# Outcome")[0]
    return text.replace('[vehicle]\nmodel = "paper"\n', '[vehicle]\nmodel = "paper"\nbody = "3d"\n')


def scenarios(folder: Path) -> list[tuple[str, Path, float | None]]:
    """(picture name, scenario file, time shown [s] or None for the end) of each picture."""
    step_steer = folder / "step_steer_3d.toml"
    step_steer.write_text(step_steer_3d())
    return [("step_steer_3d", step_steer, 9.3),
            ("ramp_15deg", ROOT / "examples" / "ramp_climb.toml", 5.0),
            ("bumps_3ms", ROOT / "examples" / "bumps.toml", None)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "img"), help="folder of the pictures")
    ap.add_argument("--keep", default=None, help="keep the derived scenario and the recordings in this folder")
    ap.add_argument("--only", action="append", default=[], help="make only this picture (repeatable)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(ROOT / "tools"))
    import screenshot_rrd as tool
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
