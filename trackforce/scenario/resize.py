"""What a scenario keeps of its base vehicle when its [vehicle] keys change the vehicle's size.

A scenario that overrides a size key (``SIZE_KEYS``: mass, tread, wheel positions, shoe sizes)
gets one note listing every vehicle value it kept from the base model
(``kept_note``), and the hull box, visuals and sensor follow the new running gear
(``mj.refit``). ``base_values`` reads the base model's values from its MjSpec before any edit;
``trackforce check --explain`` prints them with their origins (``explain``).
"""

from __future__ import annotations

import mujoco

from .spec import VehicleSpec

SIZE_KEYS = ("mass", "shoe_length", "shoe_width", "right.y", "left.y", "right.wheel_x", "left.wheel_x")
"""The [vehicle] keys that change the vehicle's size (a note lists what the others keep)."""
GEOMETRY_KEYS = ("shoe_length", "shoe_width", "cog_height", "right.y", "left.y", "right.wheel_x", "left.wheel_x")
"""The [vehicle] keys that move the running gear: the hull's drawing and the sensor follow them."""
VEHICLE_KEYS = ("mass", "yaw_inertia", "cog_height", "pretension", "shoe_length", "shoe_width", "cells",
                "sprocket_radius", "right.y", "right.wheel_x", "right.approach_angle_deg", "right.departure_angle_deg",
                "left.y", "left.wheel_x", "left.approach_angle_deg", "left.departure_angle_deg")
"""Every [vehicle] key the MJCF declares, in SCENARIO.md's order."""
UNITS = {"mass": "kg", "yaw_inertia": "kg m^2", "cog_height": "m", "pretension": "N", "shoe_length": "m",
         "shoe_width": "m", "sprocket_radius": "m", "y": "m", "wheel_x": "m", "approach_angle_deg": "deg",
         "departure_angle_deg": "deg"}


def set_keys(vs: VehicleSpec) -> list[str]:
    """The dotted [vehicle] keys (without ``vehicle.``) the scenario sets, in VEHICLE_KEYS order."""
    field = {"approach_angle_deg": "approach_deg", "departure_angle_deg": "departure_deg"}
    out = []
    for key in VEHICLE_KEYS:
        side, _, name = key.rpartition(".")
        owner = getattr(vs, side) if side else vs
        if getattr(owner, field.get(name, name)) is not None:
            out.append(key)
    return out


def base_values(spec: mujoco.MjSpec, prefix: str) -> dict[str, object]:
    """The base vehicle's value of every VEHICLE_KEYS key, read from its MjSpec (no compile): the
    hull's mass and Iz are its own (the vehicle files put the whole vehicle's in the hull)."""
    def numeric(name):
        num = spec.numeric(prefix + name)
        return [float(v) for v in num.data] if num is not None else None

    hull = spec.body(prefix + "hull")
    out: dict[str, object] = {"mass": float(hull.mass), "yaw_inertia": float(hull.inertia[2])}
    for key, name in (("cog_height", "tf_cog_height"), ("pretension", "tf_pretension"),
                      ("sprocket_radius", "tf_sprocket_radius")):
        v = numeric(name)
        out[key] = v[0] if v else None
    cells = numeric("tf_cells")
    out["cells"] = [int(round(c)) for c in cells] if cells else None
    ipos = list(hull.ipos)
    for j, side in enumerate(("right", "left")):
        xs, i = [], 1
        while (s := spec.site(f"{prefix}shoe_{side}_{i}")) is not None:
            xs.append(float(s.pos[0] - ipos[0]))
            out[f"{side}.y"] = float(s.pos[1] - ipos[1])
            out["shoe_length"], out["shoe_width"] = 2.0 * float(s.size[0]), 2.0 * float(s.size[1])
            i += 1
        out[f"{side}.wheel_x"] = xs
        for key, name in (("approach_angle_deg", "tf_approach_deg"), ("departure_angle_deg", "tf_departure_deg")):
            v = numeric(name)
            out[f"{side}.{key}"] = v[j] if v and len(v) == 2 else None
    return out


def shown(key: str, value) -> str:
    """``value`` with its unit, as the note and ``--explain`` write it."""
    unit = UNITS.get(key.rpartition(".")[2], "")
    if isinstance(value, (list, tuple)):
        text = "[" + ", ".join(f"{v:.6g}" for v in value) + "]"
    elif isinstance(value, float):
        text = f"{value:.6g}"
    else:
        text = str(value)
    return f"{text} {unit}".rstrip()


def kept_note(model: str, base: dict, given: list[str]) -> str | None:
    """The note for a scenario whose [vehicle] sets ``given`` keys of vehicle ``model``: None
    unless it sets a size key; else one line naming what it changes and every value it keeps."""
    resized = [k for k in given if k in SIZE_KEYS]
    if not resized:
        return None
    kept = [f"{k} = {shown(k, base[k])}" for k in VEHICLE_KEYS if k not in given and base.get(k) is not None]
    follows = ("its hull box, visuals and sensor follow the new size; " if any(k in GEOMETRY_KEYS for k in resized)
               else "")
    keeps = " and keeps from it " + ", ".join(kept) if kept else ""
    return (f"trackforce: [vehicle] resizes {model} ({', '.join(resized)}){keeps}; {follows}"
            f"'trackforce check --explain' lists every value and where it comes from")
