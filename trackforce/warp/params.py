"""A batch's per-world parameters on the host: each vehicle's packed ``par`` row (the terrain and
the vehicle's mass, geometry and options of that world) and the hull's mass properties that
MuJoCo Warp integrates with (its batched ``body_mass``, ``body_inertia``, ``body_subtreemass``).

A world may change its terrain (mu, K, f_r), its vehicle's mass, yaw inertia and geometry (CoG
height, pretension, shoe size, track positions and angles, sensor, sprocket radius) but not its
layout: the wheels per track and the cells per shoe size every array of the batch.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from ..mj.declare import Declared
from ..mj.parameters import implicit_integrator, vehicle_parameters
from ..physics.params import Options, Terrain, Track, Vehicle

TERRAIN_FIELDS = tuple(f.name for f in dataclasses.fields(Terrain))
VEHICLE_FIELDS = ("mass", "yaw_inertia", "cog_height", "pretension", "shoe_length", "shoe_width", "sensor",
                  "sprocket_radius")
"""The keywords of ``Batch.set_parameters``: the terrain's fields and the vehicle's (``vehicle=``
takes a whole ``physics.Vehicle``, e.g. other track positions)."""


@dataclasses.dataclass
class WorldVehicle:
    """One vehicle of one world: its declaration (with this world's ``Vehicle``), terrain, options."""

    decl: Declared
    terrain: Terrain
    options: Options


def pack_row(model: mujoco.MjModel, wv: WorldVehicle, width: int | None = None) -> np.ndarray:
    """The vehicle's ``par`` (``mj.parameters.vehicle_parameters``: v_eps its option's or the
    default for the world's terrain and mass), padded to ``width`` values if given."""
    par, _ = vehicle_parameters(model, wv.decl, wv.terrain, wv.options, float(model.opt.timestep),
                                implicit_integrator(model))
    if width is None:
        return par
    if par.size > width:
        raise ValueError(f"Batch: the vehicle {wv.decl.prefix or '(no prefix)'} no longer fits the batch's "
                         f"layout ({par.size} parameters, room for {width})")
    return np.concatenate([par, np.zeros(width - par.size)])


def _per_world(name: str, value, count: int) -> list:
    """``value`` for each of ``count`` worlds: a scalar (or a Vehicle, Terrain, pair) for all, or one per world."""
    if isinstance(value, (Vehicle, Terrain, str)) or np.ndim(value) == 0 or (name == "sensor" and np.ndim(value) == 1):
        return [value] * count
    values = list(value)
    if len(values) != count:
        raise ValueError(f"Batch.set_parameters: {name} has {len(values)} values for {count} worlds")
    return values


def changed(worlds: list[WorldVehicle], fields: dict) -> list[WorldVehicle]:
    """``worlds`` with ``fields`` (``set_parameters``' keywords) set, each checked by its dataclass."""
    unknown = sorted(set(fields) - set(TERRAIN_FIELDS) - set(VEHICLE_FIELDS) - {"vehicle", "terrain"})
    if unknown:
        raise ValueError(f"Batch.set_parameters: unknown parameter {unknown[0]!r}; parameters: "
                         f"{', '.join(('vehicle', 'terrain') + TERRAIN_FIELDS + VEHICLE_FIELDS)}")
    count = len(worlds)
    per = {k: _per_world(k, v, count) for k, v in fields.items()}
    out = []
    for i, wv in enumerate(worlds):
        vehicle = per["vehicle"][i] if "vehicle" in per else wv.decl.vehicle
        terrain = per["terrain"][i] if "terrain" in per else wv.terrain
        try:
            vehicle = vehicle.replace(**{k: per[k][i] for k in VEHICLE_FIELDS if k in per})
            terrain = dataclasses.replace(terrain, **{k: per[k][i] for k in TERRAIN_FIELDS if k in per})
        except (TypeError, ValueError) as e:
            raise ValueError(f"Batch.set_parameters: {e}") from None
        _same_layout(wv.decl.vehicle, vehicle)
        out.append(WorldVehicle(dataclasses.replace(wv.decl, vehicle=vehicle), terrain, wv.options))
    return out


def _same_layout(old: Vehicle, new: Vehicle) -> None:
    for side, a, b in (("right", old.right, new.right), ("left", old.left, new.left)):
        if not isinstance(b, Track) or a.n != b.n:
            raise ValueError(f"Batch.set_parameters: the {side} track must keep its {a.n} road wheels")
    if tuple(old.cells) != tuple(new.cells):
        raise ValueError(f"Batch.set_parameters: the shoes must keep their {old.cells[0]} x {old.cells[1]} cells")


def hull_mass_properties(model: mujoco.MjModel, base: Declared, wv: WorldVehicle) -> tuple[float, float]:
    """The hull body's own mass [kg] and inertia about z [kg m^2] that give the world's vehicle
    its mass and yaw inertia: the model's (``base``, the vehicle as the model declares it),
    changed by the difference; the rest of the subtree (sprockets, force body) stays the model's."""
    hull = base.hull
    return (float(model.body_mass[hull]) + wv.decl.vehicle.mass - base.vehicle.mass,
            float(model.body_inertia[hull][2]) + wv.decl.vehicle.yaw_inertia - base.vehicle.yaw_inertia)
