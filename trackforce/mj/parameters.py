"""A declared vehicle's kernel parameters at a model's time step: the one packing of a vehicle,
for the engine plugin (``mj.plugin.params``) and ``Tracks`` alike."""

from __future__ import annotations

import dataclasses
import warnings

import mujoco
import numpy as np

from ..physics.layout import P_VEPS, P_X0, P_Y0, P_YAW0
from ..physics.packing import pack
from ..physics.params import Noses
from ..physics.params import Options, Terrain
from ..physics.stability import check_stability, default_slip_speed_eps, safe_time_step
from .declare import Declared, drivetrain
from .declare3d import hull_inertia


def vehicle_parameters(model: mujoco.MjModel, decl: Declared, terrain: Terrain, options: Options, dt: float,
                       implicit: bool):
    """Flat parameters (``physics.packing.pack``) of one declared vehicle of ``model`` at time step
    dt [s], and what was chosen (``Tracks.info``): v_eps is the option's or the default of the
    vehicle's drivetrain, checked against its stability limit (``physics.stability.check_stability``;
    ``implicit``: MuJoCo integrates the servo implicitly). The one packing of a vehicle, for
    ``Tracks`` and the engine plugin alike."""
    name = decl.prefix or "(no prefix)"
    drive = drivetrain(model, decl)
    tilt = tilt_inertia(model, decl)
    eps = options.slip_speed_eps
    try:
        vmin = check_stability(decl.vehicle, terrain, dt, drive.sprocket_inertia, drive.servo_gain, implicit,
                               user_eps=eps is not None, tilt_inertia=tilt)
    except ValueError as e:
        raise ValueError(f"trackforce: vehicle {name}: {e}") from None
    if eps is None:
        eps = default_slip_speed_eps(decl.vehicle, terrain, dt, drive.sprocket_inertia, drive.servo_gain, implicit,
                                     tilt)
    elif eps < vmin:
        safe = safe_time_step(decl.vehicle, terrain, eps, dt, drive.sprocket_inertia, drive.servo_gain, implicit,
                              tilt)
        warnings.warn(f"trackforce: vehicle {name}: slip_speed_eps = {eps:g} m/s is below the stability limit "
                      f"v_min = {vmin:.4g} m/s at time step {dt:g} s (drivetrain {drive.mode}): expect chatter "
                      f"or divergence near zero slip. It is safe at a time step of {safe:.3g} s or less (v_min "
                      f"falls with the step) or with slip_speed_eps >= {1.5 * vmin:.3g} m/s; unset, it takes "
                      f"the default for the step", stacklevel=5)
    par = pack(decl.vehicle, terrain, dataclasses.replace(options, slip_speed_eps=eps), dt,
               sprocket_inertia=drive.sprocket_inertia, noses=noses(model, decl))
    par[P_X0], par[P_Y0] = decl.origin
    par[P_YAW0] = decl.yaw0
    info = {"dt": dt, "v_eps": float(par[P_VEPS]), "v_min": vmin, "v_eps_default": options.slip_speed_eps is None,
            "drivetrain": drive.mode, "sprocket_inertia": drive.sprocket_inertia, "servo_gain": drive.servo_gain}
    return par, info


def implicit_integrator(model: mujoco.MjModel) -> bool:
    """Whether MuJoCo integrates velocity-dependent actuator forces (the servo) implicitly."""
    return model.opt.integrator in (mujoco.mjtIntegrator.mjINT_IMPLICIT, mujoco.mjtIntegrator.mjINT_IMPLICITFAST)


def tilt_inertia(model: mujoco.MjModel, decl: Declared) -> tuple[float, float] | None:
    """(Ixx, Iyy) [kg m^2] of the 3-D vehicle (hull and wheels, about its CoG, at rest), for the
    stability bound (``physics.stability.shear_damping``); None for the planar hull."""
    if decl.body3d is None:
        return None
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    tensor = hull_inertia(model, data, decl.hull)
    return float(tensor[0, 0]), float(tensor[1, 1])


def noses(model: mujoco.MjModel, decl: Declared) -> Noses | None:
    """The 3-D hull's track noses (``physics.params.Noses``; None for the planar hull): each nose
    capsule's axis in the hull frame, turned to point backwards, the way its track's material
    runs over it at a positive track speed (down the approach run, up the departure run)."""
    if decl.body3d is None:
        return None
    dirs = []
    for g in decl.body3d.noses:
        r = np.zeros(9)
        mujoco.mju_quat2Mat(r, model.geom_quat[g])
        axis = r.reshape(3, 3)[:, 2]
        dirs.append(tuple(float(v) for v in (-axis if axis[0] > 0.0 else axis)))
    return Noses(tuple(dirs))
