"""The Ray backend on a local instance (``ray.init(num_cpus=2)``): the same summary as local.

Ray's start takes about 20 s on this 2-core machine; the test is skipped without ray.
"""

from __future__ import annotations

import pytest

ray = pytest.importorskip("ray")

from helpers import same_summary  # noqa: E402

from trackforce.sweep import run_sweep  # noqa: E402
from trackforce.sweep.table import TIMING_COLUMNS  # noqa: E402

BASE = {"run": {"duration": 1.0}, "vehicle": {"model": "paper"},
        "input": {"time": [0.0, 0.5, 1.0], "right": [0.0, 4.0, 4.0], "left": [0.0, 2.5, 2.5]}}
GRID = {"terrain.friction": [0.5, 0.9], "input.scale_left": [1.0, 1.2]}


@pytest.fixture
def local_ray():
    yield
    if ray.is_initialized():
        ray.shutdown()


def test_ray_on_a_local_instance_gives_the_local_summary(local_ray, tmp_path):
    local = run_sweep(BASE, GRID, jobs=2)
    remote = run_sweep(BASE, GRID, backend="ray", jobs=2, out_dir=tmp_path, each=("csv",))
    same_summary(remote, local, skip=TIMING_COLUMNS)
    assert sorted(p.name for p in tmp_path.glob("case-*.csv")) == [f"case-{i}.csv" for i in range(4)]
