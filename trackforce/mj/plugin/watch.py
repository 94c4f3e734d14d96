"""What a vehicle's packed parameters depend on in the model, kept beside them: the watch list.

The packing (``params``) reads more of a compiled model than the ``layout.PAR_*`` signature names:
the vehicle's ``tf_*`` numerics (terrain, CoG height, pretension, cells, angles), the masses,
inertias and frames of the hull's subtree, the shoe and sensor sites, the planar joints' qpos0,
the sprockets' armature, the track actuators' gear and bias, and a 3-D hull's nose orientations
(``geom_quat``). Each of those is a span of an ``mjModel`` array (``layout.WATCHED``); the block
keeps the spans and their values as they were packed, and the compiled ``compute`` compares them
bit for bit at every evaluation, so an edit of any of them after compiling is seen at the next
step (``Status.STALE``: no force until the parameters are packed again). ``changes`` says, in
words, what was edited.

    spans, values = watch_list(model, "a/")     # spans: rows (field, byte offset, count)
    changes(model, block)                        # ["numeric a/tf_terrain[0]: 0.9 -> 0.05", ...]
"""

from __future__ import annotations

import mujoco
import numpy as np

import ctypes

from ..declare import NUMERICS, signature, subtree
from ..declare3d import NOSES
from .fields import MODEL
from .layout import (PAR_GRAVITY, PAR_HEADER, PAR_INTEGRATOR, PAR_NBODY, PAR_NNUMERICDATA, PAR_NQ, PAR_NSITE, PAR_NU,
                     PAR_NV, PAR_TIMESTEP, PAR_WATCH_ADR, PAR_WATCH_NUM, WATCH_SPAN, WATCHED)

_FIELD = {name: k for k, (name, _, _) in enumerate(WATCHED)}
_BODY_FIELDS = ("body_mass", "body_inertia", "body_ipos", "body_iquat", "body_pos", "body_quat")
_SITE_FIELDS = ("site_pos", "site_size")
_OBJECT = {"numeric_data": None, "body": mujoco.mjtObj.mjOBJ_BODY, "site": mujoco.mjtObj.mjOBJ_SITE,
           "qpos0": None, "dof": None, "actuator": mujoco.mjtObj.mjOBJ_ACTUATOR, "geom": mujoco.mjtObj.mjOBJ_GEOM}
_SIGNATURE = (("opt.timestep", PAR_TIMESTEP), ("opt.gravity[0]", PAR_GRAVITY), ("opt.gravity[1]", PAR_GRAVITY + 1),
              ("opt.gravity[2]", PAR_GRAVITY + 2), ("opt.integrator", PAR_INTEGRATOR), ("nq", PAR_NQ), ("nv", PAR_NV),
              ("nu", PAR_NU), ("nbody", PAR_NBODY), ("nsite", PAR_NSITE), ("nnumericdata", PAR_NNUMERICDATA))


def _vehicle_sites(model: mujoco.MjModel, prefix: str) -> list[int]:
    """The shoe sites of both tracks and the sensor site (as ``declare.read_vehicle`` finds them)."""
    sites = []
    for side in ("right", "left"):
        i = 1
        while (sid := mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"{prefix}shoe_{side}_{i}")) >= 0:
            sites.append(sid)
            i += 1
    sensor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, prefix + "sensor")
    return sites + ([sensor] if sensor >= 0 else [])


def _merged(spans: list[tuple[int, int, int]]) -> list[tuple[int, int, int]]:
    """Spans sorted by field and start, overlapping or adjacent ones joined."""
    out: list[list[int]] = []
    for field, start, count in sorted(set(spans)):
        if out and out[-1][0] == field and start <= out[-1][1] + out[-1][2]:
            out[-1][2] = max(out[-1][2], start + count - out[-1][1])
        else:
            out.append([field, start, count])
    return [tuple(s) for s in out]


def watch_list(model: mujoco.MjModel, prefix: str) -> tuple[np.ndarray, np.ndarray]:
    """The spans (rows: index in ``layout.WATCHED``, byte offset of the first value in the
    model's ``buffer``, count of values) and their values now, of everything the packing of the
    vehicle under ``prefix`` reads beyond the ``PAR_*`` signature. Found by name, so it works for a
    vehicle whose values are bad."""
    spans = []

    def add(name: str, index: int, count: int = 1):
        width = WATCHED[_FIELD[name]][2]
        spans.append((_FIELD[name], width * index, width * count))

    for name in NUMERICS:
        k = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_NUMERIC, prefix + name)
        if k >= 0:
            add("numeric_data", int(model.numeric_adr[k]), int(model.numeric_size[k]))
    hull, qpos, dof, actuators, sprockets = signature(model, prefix)
    for b in subtree(model, hull):
        for name in _BODY_FIELDS:
            add(name, b)
    for s in _vehicle_sites(model, prefix):
        for name in _SITE_FIELDS:
            add(name, s)
    for adr in qpos:
        if adr >= 0:
            add("qpos0", adr)
    for adr in sprockets:
        if adr >= 0:
            add("dof_armature", adr)
    for a in actuators:
        if a >= 0:
            add("actuator_gear", a)
            add("actuator_biasprm", a)
    for name in NOSES:                      # a 3-D hull's (a planar one has none)
        g = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, prefix + name)
        if g >= 0:
            add("geom_quat", g)
    merged = _merged(spans)
    table = np.array([(f, _offset(model, f) + 8 * s, n) for f, s, n in merged], dtype=float).reshape(-1, WATCH_SPAN)
    values = np.concatenate([_flat(model, f)[s:s + n] for f, s, n in merged]) if merged else np.zeros(0)
    return table, values


def _flat(model: mujoco.MjModel, field: int) -> np.ndarray:
    return getattr(model, WATCHED[field][0]).reshape(-1)


def _offset(model: mujoco.MjModel, field: int) -> int:
    """[bytes] where the array ``WATCHED[field]`` starts in the model's ``buffer``."""
    return _flat(model, field).ctypes.data - ctypes.c_void_p.from_address(model._address + MODEL["buffer"]).value


def _element(model: mujoco.MjModel, field: int, index: int) -> str:
    """``name[element]`` of one watched value, for people: numerics and bodies by name."""
    name, _, width = WATCHED[field]
    if name == "numeric_data":
        for k in range(model.nnumeric):
            adr = int(model.numeric_adr[k])
            if adr <= index < adr + int(model.numeric_size[k]):
                return f"numeric {model.numeric(k).name}[{index - adr}]"
    kind = name.split("_")[0]
    objtype = _OBJECT.get(kind)
    row, col = divmod(index, width)
    label = mujoco.mj_id2name(model, objtype, row) if objtype is not None else None
    where = f"[{label or row}]" + (f"[{col}]" if width > 1 else "")
    return f"model.{name}{where}"


def changes(model: mujoco.MjModel, block: np.ndarray, most: int = 3) -> list[str]:
    """What differs between the model now and the one the block was packed for: at most
    ``most`` lines ``"what: then -> now"``, and a count of the rest."""
    now = {"opt.timestep": model.opt.timestep, "opt.gravity[0]": model.opt.gravity[0],
           "opt.gravity[1]": model.opt.gravity[1], "opt.gravity[2]": model.opt.gravity[2],
           "opt.integrator": int(model.opt.integrator), "nq": model.nq, "nv": model.nv, "nu": model.nu,
           "nbody": model.nbody, "nsite": model.nsite, "nnumericdata": model.nnumericdata}
    out = [f"{what}: {block[slot]:g} -> {float(now[what]):g}" for what, slot in _SIGNATURE
           if block[slot] != float(now[what])]
    if out and any(w in out[-1] for w in ("nq", "nv", "nu", "nbody", "nsite", "nnumericdata")):
        return out[:most] + ["(another model: its sizes differ)"]
    table_at, nspan = int(block[PAR_WATCH_ADR]), int(block[PAR_WATCH_NUM])
    if table_at < PAR_HEADER:
        return out
    table = block[table_at:table_at + WATCH_SPAN * nspan].reshape(-1, WATCH_SPAN).astype(int)
    kept = block[table_at + WATCH_SPAN * nspan:]
    n = 0
    for field, offset, count in table:
        flat = _flat(model, field)
        start = (offset - _offset(model, field)) // 8
        for i in range(count):
            then, value = kept[n + i], (flat[start + i] if start + i < flat.size else np.nan)
            if then.tobytes() != np.float64(value).tobytes():
                out.append(f"{_element(model, field, start + i)}: {then:g} -> {value:g}")
        n += count
    if len(out) > most:
        out = out[:most] + [f"and {len(out) - most} more"]
    return out
