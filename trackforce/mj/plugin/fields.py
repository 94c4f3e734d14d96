"""Byte offsets of ``mjModel``/``mjData`` fields, from ``mujoco.introspect`` at import.

The engine plugin's callbacks receive raw ``mjModel*``/``mjData*`` pointers. The offsets of the
fields they read are computed here from the struct declarations that the ``mujoco`` package
ships (``mujoco.introspect.structs``), by laying the structs out as ``ctypes.Structure``s, and
checked against the Python binding's own array addresses (``check``). They are never typed by
hand: MuJoCo adds fields between versions.

    MODEL["qpos0"], DATA["qvel"]      # byte offsets
    OPTION["timestep"]                # offset inside mjOption (MODEL["opt"] + ...)
"""

from __future__ import annotations

import ctypes

import mujoco
from mujoco.introspect import ast_nodes, structs

_VALUES = {
    "int": ctypes.c_int, "unsigned int": ctypes.c_uint, "float": ctypes.c_float, "double": ctypes.c_double,
    "mjtNum": ctypes.c_double, "mjtSize": ctypes.c_int64, "mjtByte": ctypes.c_ubyte, "mjtBool": ctypes.c_ubyte,
    "char": ctypes.c_char, "size_t": ctypes.c_size_t, "uintptr_t": ctypes.c_size_t, "uint64_t": ctypes.c_uint64,
    "int64_t": ctypes.c_int64, "uint8_t": ctypes.c_uint8,
}
_BUILT: dict[str, type] = {}


class FieldLayoutError(RuntimeError):
    """``mujoco.introspect`` describes a field this module cannot lay out, or the layout is wrong."""


def _ctype(t, where: str):
    if isinstance(t, ast_nodes.PointerType):
        return ctypes.c_void_p
    if isinstance(t, ast_nodes.ArrayType):
        ct = _ctype(t.inner_type, where)
        for n in reversed(t.extents):
            ct = ct * int(n)
        return ct
    if isinstance(t, ast_nodes.AnonymousStructDecl):
        return _struct(f"{where}_anon", t.fields)
    if isinstance(t, ast_nodes.ValueType):
        if t.name in _VALUES:
            return _VALUES[t.name]
        if t.name in structs.STRUCTS:
            return struct(t.name)
        if t.name.startswith("mjt"):           # an enum stored as int
            return ctypes.c_int
    raise FieldLayoutError(f"trackforce: MuJoCo {mujoco.__version__}: cannot lay out {where} of type {t}")


def _struct(name: str, fields) -> type:
    return type(name, (ctypes.Structure,), {"_fields_": [(f.name, _ctype(f.type, f"{name}.{f.name}")) for f in fields]})


def struct(name: str) -> type:
    """The ctypes Structure of MuJoCo struct ``name`` (``mjModel``, ``mjData``, ``mjOption``)."""
    if name not in _BUILT:
        _BUILT[name] = _struct(name, structs.STRUCTS[name].fields)
    return _BUILT[name]


def _offsets(name: str) -> dict[str, int]:
    s = struct(name)
    return {f[0]: getattr(s, f[0]).offset for f in s._fields_}


MODEL = _offsets("mjModel")
DATA = _offsets("mjData")
OPTION = _offsets("mjOption")
CONTACT = _offsets("mjContact")
CONTACT_SIZE = ctypes.sizeof(struct("mjContact"))
"""Bytes of one ``mjContact`` in ``mjData.contact``."""


def check() -> None:
    """Compare the offsets with the binding on a small model: every pointer field's address."""
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint name='j'/><geom size='.1'/></body></worldbody>"
        "<actuator><motor joint='j'/></actuator><custom><numeric name='n' data='1'/></custom></mujoco>")
    data = mujoco.MjData(model)
    for obj, offsets, names in ((model, MODEL, ("qpos0", "body_mass", "numeric_data", "name_numericadr", "names",
                                                 "plugin_stateadr", "body_subtreemass")),
                                (data, DATA, ("qpos", "qvel", "ctrl", "xfrc_applied", "qfrc_passive"))):
        for n in names:
            arr = getattr(obj, n)
            want = arr.ctypes.data if hasattr(arr, "ctypes") else None
            got = ctypes.c_void_p.from_address(obj._address + offsets[n]).value
            if want is not None and arr.size and got != want:
                raise FieldLayoutError(f"trackforce: MuJoCo {mujoco.__version__}: the offset of {n} from "
                                       f"mujoco.introspect ({offsets[n]}) does not match the binding")
    for n, want in (("nq", model.nq), ("nv", model.nv), ("nu", model.nu), ("nbody", model.nbody),
                    ("nnumeric", model.nnumeric)):
        if ctypes.c_int64.from_address(model._address + MODEL[n]).value != want:
            raise FieldLayoutError(f"trackforce: MuJoCo {mujoco.__version__}: model.{n} is not at offset {MODEL[n]}")
    dt = ctypes.c_double.from_address(model._address + MODEL["opt"] + OPTION["timestep"]).value
    if dt != model.opt.timestep:
        raise FieldLayoutError(f"trackforce: MuJoCo {mujoco.__version__}: opt.timestep is not where introspect says")
    if ctypes.c_double.from_address(data._address + DATA["time"]).value != data.time:
        raise FieldLayoutError(f"trackforce: MuJoCo {mujoco.__version__}: data.time is not where introspect says")


def require(name: str, kinds: dict[str, str]) -> None:
    """Check that struct ``name`` declares each field with the given C type (``"int*"`` for a
    pointer to int, ``"mjtNum[3]"`` for an array): the compiled callbacks read them with these
    widths."""
    declared = {f.name: f.type for f in structs.STRUCTS[name].fields}
    for field, kind in kinds.items():
        t = declared.get(field)
        if isinstance(t, ast_nodes.PointerType):
            got = t.inner_type.name + "*"
        elif isinstance(t, ast_nodes.ArrayType):
            got = t.inner_type.name + "".join(f"[{n}]" for n in t.extents)
        else:
            got = getattr(t, "name", None)
        if got != kind:
            raise FieldLayoutError(f"trackforce: MuJoCo {mujoco.__version__} declares {name}.{field} as {got}, "
                                   f"the engine plugin reads it as {kind}; this MuJoCo version is not supported")
