"""Memory against agreement of the knot history (MODEL.md section 5, Decision 5), as a table.

    python tools/history_tradeoff.py                 # against the per-step history of 5e16980
    python tools/history_tradeoff.py --base REV      # against another git revision

Every examples/*.toml runs with both slip models, once with the revision ``--base`` (exported
with ``git archive`` into a temporary directory and run in a subprocess: the per-step history
that the knots replace) and once per knot setting with this tree. A setting is the knot
increment delta (as knots per contact span, ``params.HISTORY_SPAN_KNOTS``; the table gives
delta for the Table 1 vehicle, span 3.082 m) and dt_max (as knots per horizon,
``params.HISTORY_TIME_KNOTS``); the tool sets those module defaults before each run, which is
what sizes the state (``history_knots``). Columns:

- state [B]: the float64 state of one vehicle at T_h = 30 s and dt = 1 ms (8 x
  ``physics.layout.state_doubles``; the int32 search hints add 8 B per column, 160 B for Table 1);
- max path gap: the largest distance between the two CoG paths at any output row, over all
  runs, as a share of that run's path length; final gap: the same at the last row;
- max yaw gap: the largest |yaw difference| at any row [deg].
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BASE = "5e16980"
"""The last revision with the per-step history."""
SETTINGS = [(1233, 120), (616, 120), (300, 120), (154, 120), (62, 120), (300, 60), (300, 240)]
"""(knots per contact span, knots per horizon) of each row: delta = 0.25, 0.5, 1.03 (the
default), 2 and 5 cm for Table 1; dt_max = 0.25 s (the default), 0.5 s and 0.125 s at 30 s."""
SPAN = 3.082
"""x_lead - x_trail of the Table 1 vehicle's tracks [m] (both the same)."""

_RUN = """
import json, sys
import numpy as np
sys.path.insert(0, {tools!r})
from examples_table import SLIPS, examples, run_example
out = {{}}
for path in examples():
    for slip in SLIPS:
        c = run_example(path, slip)
        out[f"{{path.stem}}/{{slip}}"] = [c[k].tolist() for k in ("x", "y", "yaw")]
json.dump(out, open({dest!r}, "w"))
"""


def runs(tree: Path, dest: Path) -> dict[str, np.ndarray]:
    """(x, y, yaw) rows of every example and slip model, run by the package under ``tree``."""
    code = _RUN.format(tools=str(ROOT / "tools"), dest=str(dest))
    subprocess.run([sys.executable, "-c", code], check=True, cwd=tree, env={**os.environ, "PYTHONPATH": str(tree)})
    return {k: np.array(v) for k, v in json.loads(dest.read_text()).items()}


def this_tree(span_knots: int, time_knots: int, dest: Path) -> tuple[dict[str, np.ndarray], int]:
    """``runs`` of this tree with one knot setting, and its state bytes at the defaults."""
    code = (f"import trackforce.physics.params as p; p.HISTORY_SPAN_KNOTS = {span_knots}; "
            f"p.HISTORY_TIME_KNOTS = {time_knots}\n" + _RUN.format(tools=str(ROOT / "tools"), dest=str(dest)))
    code += ("\nfrom trackforce.physics.layout import state_doubles\n"
             f"open({str(dest) + '.size'!r}, 'w').write(str(8 * state_doubles(p.history_knots(30.0, 0.001))))\n")
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)})
    return {k: np.array(v) for k, v in json.loads(dest.read_text()).items()}, int(Path(str(dest) + ".size").read_text())


def gaps(ref: dict[str, np.ndarray], new: dict[str, np.ndarray]) -> tuple[float, float, float]:
    """(max path gap, final gap) as shares of the path length, and the max yaw gap [deg]."""
    worst = final = yaw = 0.0
    for key, (x, y, psi) in ref.items():
        nx, ny, npsi = new[key]
        path = float(np.sum(np.hypot(np.diff(x), np.diff(y))))
        d = np.hypot(nx - x, ny - y) / path
        worst = max(worst, float(np.max(d)))
        final = max(final, float(d[-1]))
        yaw = max(yaw, float(np.degrees(np.max(np.abs(npsi - psi)))))
    return worst, final, yaw


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", default=BASE, help=f"the git revision with the reference history (default {BASE})")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        tar = subprocess.run(["git", "-C", str(ROOT), "archive", args.base, "trackforce", "mjcf", "examples"],
                             check=True, capture_output=True).stdout
        (tmp / "base").mkdir()
        subprocess.run(["tar", "-x", "-C", str(tmp / "base")], input=tar, check=True)
        print(f"running the examples with {args.base}", file=sys.stderr)
        ref = runs(tmp / "base", tmp / "base.json")
        rows = []
        for n, nt in SETTINGS:
            print(f"running the examples with {n} knots per span, {nt} per horizon", file=sys.stderr)
            new, size = this_tree(n, nt, tmp / f"new_{n}_{nt}.json")
            rows.append((100.0 * SPAN / n, 30.0 / nt, size, *gaps(ref, new)))
    print("| delta (Table 1) [cm] | dt_max at T_h = 30 s [s] | state per vehicle [B] | max path gap | "
          "final path gap | max yaw gap [deg] |")
    print("|---:|---:|---:|---:|---:|---:|")
    for delta, dtmax, size, worst, final, yaw in rows:
        print(f"| {delta:.3g} | {dtmax:g} | {size} | {100 * worst:.2g} % | {100 * final:.2g} % | {yaw:.2g} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
