"""``pack``: the kernels' flat parameters of a vehicle on a terrain at a time step (layout:
``layout``), with the options' v_eps or the default for the step (``stability``)."""

from __future__ import annotations

import numpy as np

from .flat import flat_parameters
from .params import Noses, Options, Terrain, Vehicle
from .stability import default_slip_speed_eps


def pack(vehicle: Vehicle, terrain: Terrain, options: Options, dt: float, lever_origin: float = 0.0,
         sprocket_inertia: float | None = None, noses: Noses | None = None) -> np.ndarray:
    """Flat float64 parameter array for the kernels at time step dt [s]. v_eps is
    ``options.slip_speed_eps``, or when None the default max(0.01, 1.5 v_min) of the step and of
    a drivetrain of ``sprocket_inertia`` [kg m^2] (``stability.default_slip_speed_eps``).
    ``lever_origin`` is L_G of Eqs. 44-54 [m]; ``noses``: the 3-D hull's (None: planar)."""
    eps = options.slip_speed_eps
    if eps is None:
        eps = default_slip_speed_eps(vehicle, terrain, dt, sprocket_inertia)
    return flat_parameters(vehicle, terrain, options, dt, eps, lever_origin, noses)
