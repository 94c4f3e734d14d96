"""``trackforce check --explain``: the vehicle a scenario runs, every value with its origin.

Each line is a scenario key, its resolved value (read back from the compiled model, so it is what
the run uses) and where it comes from: ``scenario`` (the file sets it), ``vehicle '<name>'`` (the
base model's value, kept), or ``default`` (the documented default; for v_eps its rule and the
numbers it took, MODEL.md section 6).
"""

from __future__ import annotations

import inspect

import mujoco

from ..mj import parameters
from ..physics.params import Options
from ..physics.stability import slip_speed_floor
from . import resize
from .build import Prepared, _model_name, _model_path, _vehicle_prefixes
from .spec import ModelSpec, Scenario, VehicleSpec

__all__ = ["lines"]


def _resolved(prep: Prepared) -> dict[str, object]:
    v = prep.decl.vehicle
    out: dict[str, object] = {"mass": v.mass, "yaw_inertia": v.yaw_inertia, "cog_height": v.cog_height,
                              "pretension": v.pretension, "shoe_length": v.shoe_length, "shoe_width": v.shoe_width,
                              "cells": list(v.cells), "sprocket_radius": v.sprocket_radius}
    for side, tr in (("right", v.right), ("left", v.left)):
        out[f"{side}.y"], out[f"{side}.wheel_x"] = tr.y, list(tr.wheel_x)
        out[f"{side}.approach_angle_deg"], out[f"{side}.departure_angle_deg"] = tr.approach_deg, tr.departure_deg
    return out


def lines(scn: Scenario, prep: Prepared) -> list[str]:
    """The explanation of ``scn`` (prepared as ``prep``): one line per value."""
    name = _model_name(scn)
    base_spec = mujoco.MjSpec.from_file(str(_model_path(scn)))
    prefix = _vehicle_prefixes(base_spec)[0]
    given = set(resize.set_keys(scn.vehicle))
    resized = any(k in resize.GEOMETRY_KEYS for k in given)
    vehicle = f"vehicle {name}"
    rows = []
    for key, value in _resolved(prep).items():
        origin = "scenario" if key in given else vehicle
        rows.append((f"vehicle.{key}", resize.shown(key, value), origin))
    sensor = prep.decl.vehicle.sensor
    if scn.output.sensor is not None:
        s_origin = "scenario ([output] sensor)"
    elif base_spec.site(prefix + "sensor") is None:
        s_origin = f"the CoG: {vehicle} declares no sensor"
    else:
        s_origin = f"{vehicle}, moved with the new size" if resized else vehicle
    rows.append(("output.sensor", f"[{sensor[0]:.6g}, {sensor[1]:.6g}] m", s_origin))
    terrain = prep.decl.terrain
    for key, unit in (("friction", ""), ("shear_modulus", " m"), ("motion_resistance", "")):
        origin = "scenario" if getattr(scn.terrain, key) is not None else vehicle
        rows.append((f"terrain.{key}", f"{getattr(terrain, key):.6g}{unit}", origin))
    dt = float(prep.model.opt.timestep)
    rows.append(("run.timestep", f"{dt:.6g} s", "scenario" if scn.timestep is not None else f"the scene of {vehicle}"))
    rows += _model_rows(scn, prep, dt)
    rows += _drivetrain_rows(scn.vehicle)
    width = max(len(k) for k, _, _ in rows)
    vwidth = max(len(v) for _, v, _ in rows)
    head = f"{scn.path or 'scenario'}: the vehicle as it runs ({name}{', resized' if resized else ''}):"
    return [head] + [f"  {k:<{width}}  {v:<{vwidth}}  {o}" for k, v, o in rows]


def _model_rows(scn: Scenario, prep: Prepared, dt: float):
    m, default = scn.model, ModelSpec()
    decl = prep.decl
    slip = m.slip or decl.slip or Options.slip
    options = Options(slip=slip, slip_speed_eps=m.slip_speed_eps, history=m.history, load_iterations=m.load_iterations)
    _, info = parameters.vehicle_parameters(prep.model, decl, decl.terrain, options, dt,
                                            parameters.implicit_integrator(prep.model))
    if m.slip_speed_eps is not None:
        eps_origin = "scenario"
    else:
        floor = slip_speed_floor(decl.vehicle)
        eps_origin = (f"default: max(the vehicle's floor {floor:.3g}, 1.5 v_min = {1.5 * info['v_min']:.3g}) m/s at "
                      f"this step (MODEL.md section 6)")
    slip_origin = "scenario" if m.slip else (f"vehicle {_model_name(scn)}" if decl.slip else "default")
    rows = [("model.slip", slip, slip_origin), ("model.slip_speed_eps", f"{info['v_eps']:.4g} m/s", eps_origin)]
    for key, unit in (("history", " s"), ("load_iterations", "")):
        value = getattr(m, key)
        rows.append((f"model.{key}", f"{value}{unit}", "default" if value == getattr(default, key) else "scenario"))
    return rows


def _drivetrain_rows(vs: VehicleSpec):
    rows = [("vehicle.drivetrain", vs.drivetrain, "default" if vs.drivetrain == VehicleSpec.drivetrain else "scenario")]
    if vs.drivetrain != "kinematic":
        from ..mj.scene import set_drivetrain

        defaults = {k: p.default for k, p in inspect.signature(set_drivetrain).parameters.items()}
        for key, unit in (("sprocket_inertia", "kg m^2"), ("servo_gain", "N m s/rad"), ("torque_limit", "N m")):
            value = getattr(vs, key)
            rows.append((f"vehicle.{key}", f"{defaults[key] if value is None else value:.6g} {unit}",
                         "default" if value is None else "scenario"))
    return rows

