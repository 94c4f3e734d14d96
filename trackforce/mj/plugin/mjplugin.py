"""MuJoCo's ``mjpPlugin`` struct as a ctypes Structure, read from the installed ``mjplugin.h``.

``mjpPlugin`` is not in ``mujoco.introspect``, and its layout changes between MuJoCo versions (a
callback is added now and then). So the struct is built at import from the header that the
``mujoco`` package ships, and checked against the library: ``mjp_defaultPlugin`` zeroes exactly
``sizeof(mjpPlugin)`` bytes (152 in 4.0.1). A header this parser does not understand, or a size
that disagrees, raises ``PluginLayoutError`` naming the MuJoCo version.
"""

from __future__ import annotations

import ctypes
import re
from pathlib import Path

import mujoco

from ..native import library

REQUIRED = ("name", "nattribute", "attributes", "capabilityflags", "needstage", "nstate", "nsensordata",
            "init", "destroy", "copy", "reset", "compute", "advance")
"""Fields trackforce fills or relies on; a header without any of them is a MuJoCo it does not know."""

PLUGIN_ACTUATOR = 1 << 0  # mjtPluginCapabilityBit.mjPLUGIN_ACTUATOR
PLUGIN_SENSOR = 1 << 1    # mjtPluginCapabilityBit.mjPLUGIN_SENSOR
PLUGIN_PASSIVE = 1 << 2   # mjtPluginCapabilityBit.mjPLUGIN_PASSIVE
DSBL_SPRING = int(mujoco.mjtDisableBit.mjDSBL_SPRING)
DSBL_DAMPER = int(mujoco.mjtDisableBit.mjDSBL_DAMPER)
DSBL_ACTUATION = int(mujoco.mjtDisableBit.mjDSBL_ACTUATION)
"""The ``opt.disableflags`` bits that skip the plugin's force stages (passive: both spring and
damper; actuator: actuation)."""
DSBL_3D = {"contact": int(mujoco.mjtDisableBit.mjDSBL_CONTACT),
           "constraint": int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT),
           "spring": DSBL_SPRING, "damper": DSBL_DAMPER}
"""The ``<option><flag>`` attributes (and bits) without which a 3-D hull has no normal loads
(MuJoCo's contacts and their constraint forces, MODEL.md section 13) or no suspension (its joint
springs and dampers): any of them disabled refuses the vehicle (SKIPPED)."""
DSBL_3D_ANY = sum(DSBL_3D.values())

_SCALARS = {"int": ctypes.c_int, "const char*": ctypes.c_char_p}


class PluginLayoutError(RuntimeError):
    """The installed MuJoCo's ``mjpPlugin`` is not one trackforce can build."""


def header_path() -> Path:
    return Path(mujoco.__file__).resolve().parent / "include" / "mujoco" / "mjplugin.h"


def _fail(why: str) -> PluginLayoutError:
    return PluginLayoutError(f"trackforce: cannot build mjpPlugin for MuJoCo {mujoco.__version__} from "
                             f"{header_path()}: {why}; this MuJoCo version is not supported by the engine plugin")


def parse_fields(header: str) -> list[tuple[str, object]]:
    """(name, ctypes type) of each field of ``struct mjpPlugin_`` in the header text."""
    m = re.search(r"typedef\s+struct\s+mjpPlugin_\s*\{(.*?)\}\s*mjpPlugin\s*;", header, re.S)
    if m is None:
        raise _fail("no 'typedef struct mjpPlugin_ { ... } mjpPlugin;'")
    body = re.sub(r"//[^\n]*", "", m.group(1))
    fields = []
    for decl in (" ".join(d.split()) for d in body.split(";")):
        if not decl:
            continue
        fn = re.fullmatch(r"[\w\s\*]+\(\s*\*\s*(\w+)\s*\)\s*\(.*\)", decl)
        if fn:                                            # a function pointer
            fields.append((fn.group(1), ctypes.c_void_p))
            continue
        var = re.fullmatch(r"(.+?)\s*(\w+)", decl)
        kind = var.group(1).replace(" *", "*").strip() if var else None
        if kind in _SCALARS:
            fields.append((var.group(2), _SCALARS[kind]))
        elif kind is not None and kind.endswith("*"):    # any other pointer (const char* const*)
            fields.append((var.group(2), ctypes.c_void_p))
        else:
            raise _fail(f"unknown field declaration {decl!r}")
    names = [n for n, _ in fields]
    missing = [n for n in REQUIRED if n not in names]
    if missing:
        raise _fail(f"missing field(s) {', '.join(missing)}")
    return fields


def default_size() -> int:
    """How many bytes ``mjp_defaultPlugin`` writes (it zeroes the whole struct)."""
    fill = 0xA5
    buf = (ctypes.c_ubyte * 4096)(*([fill] * 4096))
    library().mjp_defaultPlugin(buf)
    written = [i for i in range(len(buf)) if buf[i] != fill]
    if not written or written[0] != 0:
        raise _fail("mjp_defaultPlugin does not zero the struct from its start")
    return written[-1] + 1


def build() -> type:
    """The ``mjpPlugin`` ctypes Structure of the installed MuJoCo, checked against the library."""
    fields = parse_fields(header_path().read_text())
    struct = type("mjpPlugin", (ctypes.Structure,), {"_fields_": fields})
    size = default_size()
    if ctypes.sizeof(struct) != size:
        raise _fail(f"the header gives {ctypes.sizeof(struct)} bytes but mjp_defaultPlugin writes {size}")
    return struct
