"""Hull kinematics, cells and slip velocity: MODEL.md sections 2-4 (Eqs. 1-12), plainly.

Frames (section 1): vehicle frame x forward, y left, origin at the CoG; track 1 (index 0) is
the right track at y < 0, track 2 (index 1) the left at y > 0. SI units: m, s, rad.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import Vehicle, cell_geometry


def body_velocity(psi: float, VX: float, VY: float) -> tuple[float, float]:
    """Body-frame (Vx, Vy) [m/s] of a hull at yaw psi [rad] moving at ground-frame (VX, VY)
    [m/s] (section 2: dX/dt = Vx cos psi - Vy sin psi, dY/dt = Vx sin psi + Vy cos psi, inverted)."""
    c, s = math.cos(psi), math.sin(psi)
    return c * VX + s * VY, -s * VX + c * VY


def ground_vector(psi: float, fx: float, fy: float) -> tuple[float, float]:
    """A body-frame vector (fx, fy) turned into the ground frame at yaw psi [rad]."""
    c, s = math.cos(psi), math.sin(psi)
    return c * fx - s * fy, s * fx + c * fy


@dataclass(frozen=True)
class Cells:
    """Every cell of every loaded shoe (section 3, Fig. 2b), in ``params.cell_geometry`` order.

    Attributes (arrays of length ncell = (n1 + n2) kx ky):
      track: j of the cell (0 right, 1 left); shoe: its shoe over both tracks, right first.
      xc, yc: cell centre in the vehicle frame [m].
      a, b: x_lead - xc and xc - x_trail [m], its distances to the ends of the contact span (section 5).
      area: the cell's area dx dy [m^2]; shoe_area: A_tp = pl pw [m^2].
    """

    track: np.ndarray
    shoe: np.ndarray
    xc: np.ndarray
    yc: np.ndarray
    a: np.ndarray
    b: np.ndarray
    area: float
    shoe_area: float


def cells(vehicle: Vehicle) -> Cells:
    """The cells of ``vehicle`` (section 3) with their distances to the contact span's ends (section 5)."""
    track, shoe_on_track, xc, yc = cell_geometry(vehicle)
    first_shoe = np.array([0, vehicle.right.n])[track]
    span = np.array([vehicle.contact_span(0), vehicle.contact_span(1)])    # (x_lead, x_trail) per track
    kx, ky = vehicle.cells
    pl, pw = vehicle.shoe_length, vehicle.shoe_width
    return Cells(track=track, shoe=first_shoe + shoe_on_track, xc=xc, yc=yc,
                 a=span[track, 0] - xc, b=xc - span[track, 1], area=(pl / kx) * (pw / ky), shoe_area=pl * pw)


def slip_velocity(Vx: float, Vy: float, omega: float, Vt, xc, yc):
    """Slip velocity (Vsx, Vsy) [m/s] of cells at (xc, yc) [m] on tracks moving at Vt [m/s]
    relative to the hull, for a hull at body-frame (Vx, Vy) [m/s] turning at omega [rad/s]
    (section 4, Eqs. 10-11):

        Vsx = Vx - yc omega - Vt_j,    Vsy = Vy + xc omega

    The slip direction psi_km = atan2(Vsy, Vsx) (Eq. 12 with its quadrant kept) is implicit in
    the vector; the shear force opposes it (section 6)."""
    return Vx - yc * omega - Vt, Vy + xc * omega
