"""Render a rerun recording (.rrd) to PNG the way the viewer shows it, on a machine without a display.

    python tools/screenshot_rrd.py out.rrd shot.png                  # the screen the file opens on
    python tools/screenshot_rrd.py out.rrd shot.png --at 0.7 --at 6  # shot_0.7s.png, shot_6s.png
    python tools/screenshot_rrd.py out.rrd shot.png --scale 0.5 --colors 256  # small, for docs

Needs (installs nothing): the ``rerun`` viewer of rerun-sdk, ``xvfb-run`` (Debian package
``xvfb``) and Mesa's software Vulkan driver (``mesa-vulkan-drivers``, the ICD file
``/usr/share/vulkan/icd.d/lvp_icd.x86_64.json``): ``apt-get install -y xvfb mesa-vulkan-drivers``.
The GL backend does not work there ("Adapter does not support drawing to texture format
R32Float"), so the viewer runs on Vulkan. ``--scale`` (Pillow) shrinks the picture, which the
viewer renders at twice the window size.

``--at T`` shows the recording at T seconds of its timeline (``sim_time`` unless
``--timeline``): the viewer has no option for the time it opens at, so the tool cuts the
recording at T (``rerun rrd split``; blueprint and static data are kept) and renders the part
before T. A trackforce recording opens following its latest time, so that is the picture at T;
another recording shows the time its own blueprint opens at. Each render takes about 30 s.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ICD = Path("/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")


def missing() -> list[str]:
    """What the renderer needs and this machine lacks, as one line each (empty: all there)."""
    out = []
    if shutil.which("rerun") is None:
        out.append("the rerun viewer (pip install rerun-sdk)")
    if shutil.which("xvfb-run") is None:
        out.append("xvfb-run (apt-get install -y xvfb)")
    if not ICD.exists():
        out.append(f"Mesa's Vulkan driver {ICD} (apt-get install -y mesa-vulkan-drivers)")
    return out


def render(rrd, png, width: int = 1600, height: int = 1000, timeout: float = 300.0) -> Path:
    """Screenshot of the viewer opened on ``rrd`` in a ``width`` x ``height`` window, to ``png``."""
    lacking = missing()
    if lacking:
        raise RuntimeError("screenshot_rrd needs " + "; ".join(lacking))
    env = dict(os.environ, WGPU_BACKEND="vulkan", VK_ICD_FILENAMES=str(ICD))
    png = Path(png).resolve()
    # A port of its own: a viewer already listening on rerun's default port (another render, a
    # user's viewer) would be sent the file instead, and no picture would come. The screen twice
    # the window: the pointer, at the screen's centre, is off the window (no hover).
    cmd = ["xvfb-run", "-a", "-s", f"-screen 0 {2 * width}x{2 * height}x24", "rerun", str(Path(rrd).resolve()),
           "--port", str(_free_port()), "--screenshot-to", str(png), "--window-size", f"{width}x{height}"]
    with tempfile.TemporaryDirectory() as home:   # the viewer's own state stays out of the user's
        proc = subprocess.run(cmd, env={**env, "XDG_DATA_HOME": home, "XDG_CONFIG_HOME": home},
                              capture_output=True, text=True, timeout=timeout, cwd=home)
    if proc.returncode != 0 or not png.exists():
        tail = "\n".join(proc.stderr.strip().splitlines()[-5:])
        raise RuntimeError(f"the viewer did not write {png} (exit {proc.returncode}):\n{tail}")
    return png


def _free_port() -> int:
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def cut(rrd, at: float, folder, timeline: str = "sim_time") -> Path:
    """The part of ``rrd`` before ``at`` seconds of ``timeline`` (a file in ``folder``)."""
    ns = int(round(at * 1e9))
    proc = subprocess.run(["rerun", "rrd", "split", "--output-dir", str(folder), "--timeline", timeline,
                           "--time", str(ns), str(Path(rrd).resolve())],
                          capture_output=True, text=True, timeout=120)
    parts = sorted(Path(folder).glob("*.rrd"), key=lambda p: p.stat().st_mtime)
    if proc.returncode != 0 or not parts:
        raise RuntimeError(f"rerun rrd split failed at {at} s:\n{proc.stderr.strip()[-400:]}")
    first = [p for p in parts if "_0ns__" in p.name or p.name.split("__")[0].endswith("0ns")]
    return first[0] if first else parts[0]


def shrink(png: Path, scale: float, colors: int = 0) -> None:
    """Scale the picture by ``scale`` and, with ``colors`` > 0, reduce it to that many colours
    (Pillow), saved as an optimised PNG: 0.5 and 256 make a 1600 x 1000 screen about 100 kB."""
    if scale == 1.0 and not colors:
        return
    from PIL import Image

    with Image.open(png) as im:
        small = im.convert("RGB").resize((round(im.width * scale), round(im.height * scale)),
                                         Image.LANCZOS)
    if colors:
        small = small.quantize(colors=colors, method=Image.Quantize.FASTOCTREE)  # keeps small reds
    small.save(png, optimize=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rrd", help="the recording")
    ap.add_argument("png", help="the picture (with --at: <stem>_<T>s.png each)")
    ap.add_argument("--at", type=float, action="append", default=[], metavar="T",
                    help="seconds of the timeline to show (repeatable); default: the opening screen")
    ap.add_argument("--timeline", default="sim_time")
    ap.add_argument("--width", type=int, default=1600)
    ap.add_argument("--height", type=int, default=1000)
    ap.add_argument("--scale", type=float, default=1.0, help="shrink the PNG by this factor (Pillow)")
    ap.add_argument("--colors", type=int, default=0, help="reduce the PNG to this many colours (Pillow)")
    args = ap.parse_args(argv)
    lacking = missing()
    if lacking:
        print("screenshot_rrd: needs " + "; ".join(lacking), file=sys.stderr)
        return 2
    png = Path(args.png)
    try:
        if not args.at:
            shrink(render(args.rrd, png, args.width, args.height), args.scale, args.colors)
            print(png)
        for t in args.at:
            out = png.with_name(f"{png.stem}_{t:g}s{png.suffix}")
            with tempfile.TemporaryDirectory() as folder:
                shrink(render(cut(args.rrd, t, folder, args.timeline), out, args.width, args.height),
                       args.scale, args.colors)
            print(out)
    except (RuntimeError, subprocess.TimeoutExpired) as err:
        print(f"screenshot_rrd: {err}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
