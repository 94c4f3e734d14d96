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
"""

from .displacement import slip_displacement
from .kinematics import Cells, body_velocity, cells, slip_velocity
from .loads import Loads, lift_off, normal_loads, track_tensions
from .model import Hull, Memory, Model, Outputs, euler_step, evaluate, simulate
from .shear import ShoeForces, motion_resistance, shear_stress, shoe_forces, wrench
from .window import TIME_TOL, KnotRule, Sample, contact_window, within_horizon

__all__ = ["Cells", "Hull", "KnotRule", "Loads", "Memory", "Model", "Outputs", "Sample", "ShoeForces", "TIME_TOL",
           "body_velocity", "cells", "contact_window", "euler_step", "evaluate", "lift_off", "motion_resistance",
           "normal_loads", "shear_stress", "shoe_forces", "simulate", "slip_displacement", "slip_velocity",
           "track_tensions", "within_horizon", "wrench"]
