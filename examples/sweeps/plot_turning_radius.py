"""Turning radius against track-speed ratio, beside the kinematic no-slip radius.

    trackforce sweep examples/sweeps/turning_radius.toml --out-dir out/turning
    python examples/sweeps/plot_turning_radius.py out/turning   # -> out/turning/turning_radius.png

The kinematic radius of a tracked vehicle whose tracks do not slip is (B/2) (Vo + Vi) / (Vo - Vi),
B the track gauge (2.24 m on the paper's vehicle), Vo and Vi the outer and inner track speeds.
"""

import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GAUGE = 2.24   # m, B: 2 x 1.12 m (vehicle.right.y, vehicle.left.y of the paper model)

folder = Path(sys.argv[1])
with open(folder / "summary.csv", newline="") as fh:
    rows = list(csv.DictReader(fh))
vo = np.array([float(r["input.scale_right"]) for r in rows])
vi = np.array([float(r["input.scale_left"]) for r in rows])
radius = np.array([float(r["turning_radius"] or "nan") for r in rows])
fig, ax = plt.subplots(figsize=(6.4, 4.0))
for speed in sorted(set(vo)):
    pick = vo == speed
    ax.plot(vi[pick] / vo[pick], radius[pick], "o-", label=f"trackforce, Vo = {speed:g} m/s")
ratio = np.linspace(0.45, 0.92, 100)
ax.plot(ratio, GAUGE / 2 * (1 + ratio) / (1 - ratio), "k--", label="kinematic, no slip")
ax.set_xlabel("track-speed ratio Vi / Vo")
ax.set_ylabel("steady turning radius [m]")
ax.set_yscale("log")
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(folder / "turning_radius.png", dpi=110)
print(folder / "turning_radius.png")
