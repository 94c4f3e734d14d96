"""Write the measured logs of examples/fit/: step_steer_log.csv and pivot_turn_log.csv.

Each is the run of the scenario beside it on a known terrain, sampled and spoiled like a real
test's instruments:

- the "true" ground: friction mu = TRUE["terrain.friction"] = 0.62 and shear modulus
  K = TRUE["terrain.shear_modulus"] = 0.042 m (the scenarios start from the paper's 0.9 and
  0.075 m);
- a GNSS antenna at the vehicle's sensor point (sensor_x, sensor_y), 10 Hz, Gaussian noise of
  2 cm per axis;
- a dual-antenna heading (yaw), 10 Hz, Gaussian noise of 0.2 deg, logged wrapped to (-pi, pi]
  as a receiver reports it (the fit unwraps it);
- fixed seeds, so the files do not change when regenerated: ``python examples/fit/make_logs.py``.
"""

from __future__ import annotations

import math
import sys
import tomllib
from pathlib import Path

import numpy as np

from trackforce.fit.simulate import with_values
from trackforce.scenario.load import parse_scenario
from trackforce.scenario.runner import run_scenario

HERE = Path(__file__).resolve().parent
TRUE = {"terrain.friction": 0.62, "terrain.shear_modulus": 0.042}
LOG_RATE = 10.0                   # Hz, GNSS and heading
GNSS_NOISE = 0.02                 # m, per axis
HEADING_NOISE = math.radians(0.2)  # rad
CASES = {"step_steer": 1, "pivot_turn": 2}   # scenario name: noise seed


def measured_log(scenario: Path, seed: int) -> str:
    """The CSV text of the scenario's run on the TRUE terrain, sampled at LOG_RATE, with noise."""
    data = tomllib.loads(scenario.read_text())
    run = run_scenario(parse_scenario(with_values(data, {**TRUE, "output.rate": LOG_RATE}), scenario))
    cols = run.columns
    rng = np.random.default_rng(seed)
    n = len(cols["t"])
    x = cols["sensor_x"] + rng.normal(0.0, GNSS_NOISE, n)
    y = cols["sensor_y"] + rng.normal(0.0, GNSS_NOISE, n)
    yaw = np.angle(np.exp(1j * (cols["yaw"] + rng.normal(0.0, HEADING_NOISE, n))))
    rows = ["t,sensor_x,sensor_y,yaw"]
    rows += [f"{t:.2f},{a:.4f},{b:.4f},{c:.5f}" for t, a, b, c in zip(cols["t"], x, y, yaw)]
    return "\n".join(rows) + "\n"


def main(out: Path = HERE) -> None:
    for name, seed in CASES.items():
        target = out / f"{name}_log.csv"
        target.write_text(measured_log(HERE / f"{name}.toml", seed))
        print(f"wrote {target}")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE)
