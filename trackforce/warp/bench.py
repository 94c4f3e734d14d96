"""``trackforce bench --warp``: vehicle-steps per second of the Warp batch (issue 27).

The Table 1 vehicle with 2 x 2 cells at 1 ms, turning (``bench.SPEEDS``), as ``nworld`` worlds of
one batch for each nworld of ``NWORLDS``, on one Warp device: after a warm-up that records the
step graphs and runs them once, replays of a GRAPH_STEPS-step graph are timed until at least
``seconds`` have passed (the device synchronised before the clock stops). The figure is nworld
times the steps over that time: ``warp_vehicle_steps_per_s = {"device": name, "1": ..., "64":
..., "1024": ..., "4096": ...}``.
"""

from __future__ import annotations

import time

import mujoco
import numpy as np

from ..mj.plugin import attach
from ..mj.vehicles import scene_path
from .batch import GRAPH_STEPS, Batch
from .device import resolve, wp

NWORLDS = (1, 64, 1024, 4096)
"""The batch sizes timed (issue 27)."""


def vehicle_steps_per_s(device=None, nworlds=NWORLDS, seconds: float = 1.0) -> dict:
    """The figure of the module docstring: {"device": its name, str(nworld): vehicle-steps/s}."""
    from ..bench import SPEEDS

    dev = resolve(device)
    spec = mujoco.MjSpec.from_file(str(scene_path("paper")))
    attach(spec, "")
    out: dict = {"device": str(dev.alias)}
    for n in nworlds:
        batch = Batch(spec, int(n), dev)
        batch.set_ctrl(np.tile(np.array(SPEEDS, dtype=np.float32), (int(n), 1)))
        batch.step(GRAPH_STEPS)                  # records the graph and runs it once
        wp.synchronize_device(dev)
        steps = 0
        start = time.perf_counter()
        while True:
            batch.step(GRAPH_STEPS)
            wp.synchronize_device(dev)
            steps += GRAPH_STEPS
            elapsed = time.perf_counter() - start
            if elapsed >= seconds:
                break
        out[str(int(n))] = int(n) * steps / elapsed
        del batch
    return out
