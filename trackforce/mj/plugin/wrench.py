"""The force body's ``xfrc_applied`` row, where both hulls' force stages write their wrench and a
refusal clears it (a leaf module: ``force``, ``force3d`` and ``checks`` all use it)."""

from __future__ import annotations

from numba import njit

from ...physics.ptr import f64_ptr
from . import fields
from .fields import DATA
from .raw import pointer_at

fields.require("mjData", {"xfrc_applied": "mjtNum*"})

_D_XFRC = DATA["xfrc_applied"]

WRENCH_SIZE = 6
"""Values of an ``xfrc_applied`` row: force (F_X, F_Y, F_Z) [N], then torque [N m], world frame."""


@njit(cache=True, inline="always")
def wrench_row(d, body):
    """Pointer to the ``xfrc_applied`` row of ``body`` in the mjData at ``d``."""
    return f64_ptr(pointer_at(d, _D_XFRC) + 8 * WRENCH_SIZE * body)


@njit(cache=True)
def clear_row(d, body):
    """Zero the ``xfrc_applied`` row of ``body``."""
    row = wrench_row(d, body)
    for k in range(WRENCH_SIZE):
        row[k] = 0.0
