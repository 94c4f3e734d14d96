"""``Fields``: the one way a flat array's slots are declared, by name and in order.

    _par = Fields()
    P_MASS = _par.add()        # m [kg]
    P_Y = _par.add(2)          # y_j of the two tracks [m]
    P_HEADER = _par.size

Every layout of trackforce (the kernels' parameters, outputs, scratch and history in
``physics.layout``; a vehicle's blocks in a MuJoCo model in ``mj.plugin.layout``; the values of
its custom numerics in ``mj.declare``) is declared so: offsets are derived, never typed by hand.
Plain Python (no numba): the offsets are module constants, which numba reads as constants.
"""

from __future__ import annotations


class Fields:
    """Slots of a flat array, declared in order: ``add(n)`` returns the offset of the next n."""

    def __init__(self):
        self.size = 0

    def add(self, n: int = 1) -> int:
        at = self.size
        self.size += n
        return at
