"""The plain reference model: MODEL.md in NumPy, one function per section, no numba, no MuJoCo.

It is the model a reader steps through in a debugger and the fast kernels (``physics.step``)
are tested against (tests/test_reference.py). Read ``model.evaluate`` top to bottom:

    section 2    kinematics.body_velocity
    section 3    kinematics.cells                 (params.cell_geometry)
    section 4    kinematics.slip_velocity         Eqs. 10-12
    section 5    window.contact_window            Eqs. 15-17, Decisions 3-5 (the knot history)
                 displacement.slip_displacement   Eqs. 13-14, both slip models
    section 6    shear.shear_stress, shear.shoe_forces     Eqs. 55-64
    section 7    shear.motion_resistance          Eq. 65
    section 8    loads.normal_loads               Eqs. 18-54, lift-off (Decision 2)
    section 9    shear.wrench                     Eqs. 66-68; model.euler_step integrates it

The 3-D hull of section 13 (MuJoCo's contacts give the loads), read ``hull3d.evaluate_3d``:

    section 13   hull3d.next_sample_3d            the history in the hull's plane (psi~, X~, Y~)
    section 4    hull3d.ground_point_slip         at each cell's ground point
    section 6    hull3d.holding_shear, hull3d.terrain_shoe_forces    the hold; mu per shoe
    section 7    hull3d.shoe_resistance           Eq. 65 per shoe
    section 13   hull3d.contact_forces, hull3d.nose_forces           tangent planes; noses
    section 8    hull3d.tension_pulls             Eqs. 28-43; hull3d.hull_wrench about the CoG
"""

from .displacement import slip_displacement
from .hull3d import (Contact, Hull3d, Memory3d, Model3d, Outputs3d, contact_forces, evaluate_3d, ground_point_slip,
                     holding_shear, hull_wrench, knot_due_3d, next_sample_3d, nose_forces, shoe_resistance,
                     tension_pulls, terrain_shoe_forces)
from .kinematics import Cells, body_velocity, cells, slip_velocity
from .loads import Loads, lift_off, normal_loads, track_tensions
from .model import Hull, Memory, Model, Outputs, euler_step, evaluate, simulate
from .shear import ShoeForces, motion_resistance, shear_stress, shoe_forces, wrench
from .window import TIME_TOL, KnotRule, Sample, contact_window, within_horizon

__all__ = ["Cells", "Contact", "Hull", "Hull3d", "KnotRule", "Loads", "Memory", "Memory3d", "Model", "Model3d",
           "Outputs", "Outputs3d", "Sample", "ShoeForces", "TIME_TOL", "body_velocity", "cells", "contact_forces",
           "contact_window", "euler_step", "evaluate", "evaluate_3d", "ground_point_slip", "holding_shear",
           "hull_wrench", "knot_due_3d", "lift_off", "motion_resistance", "next_sample_3d", "normal_loads",
           "nose_forces", "shear_stress", "shoe_forces", "shoe_resistance", "simulate", "slip_displacement",
           "slip_velocity", "tension_pulls", "terrain_shoe_forces", "track_tensions", "within_horizon", "wrench"]
