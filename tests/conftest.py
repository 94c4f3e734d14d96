"""Shared fixtures: the paper's vehicle of MODEL.md section 11 (Table 1), built in code."""

from __future__ import annotations

import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(__file__))   # so tests can `import conftest` and the kernels adapter `kernels`

from trackforce.physics.params import Options, Terrain, Track, Vehicle  # noqa: E402

RIGHT_X = (1.355, 0.688, 0.022, -0.645, -1.313)
LEFT_X = (1.425, 0.758, 0.092, -0.575, -1.243)


def make_paper_vehicle(**changes) -> Vehicle:
    """Table 1 of the paper (MODEL.md section 11); keyword arguments replace fields."""
    v = Vehicle(mass=13200.0, yaw_inertia=22325.0, cog_height=1.028, pretension=7770.0,
                shoe_length=0.414, shoe_width=0.056, cells=(2, 2),
                right=Track(-1.12, RIGHT_X, 21.5, 29.6, "right"),
                left=Track(1.12, LEFT_X, 21.5, 29.6, "left"),
                gravity=9.81)
    return v.replace(**changes) if changes else v


@pytest.fixture(scope="session")
def paper_vehicle() -> Vehicle:
    return make_paper_vehicle()


@pytest.fixture(scope="session")
def paper_terrain() -> Terrain:
    """Table 1 terrain: mu = 0.9, K = 0.075 m, f_r = 0."""
    return Terrain(friction=0.9, shear_modulus=0.075, motion_resistance=0.0)


@pytest.fixture(scope="session")
def paper_options() -> Options:
    return Options(slip="paper", slip_speed_eps=0.01)
