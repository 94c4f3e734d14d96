"""Registering the engine plugin ``trackforce.tracks`` with MuJoCo, once per process.

The plugin's ``compute``, ``reset`` and ``nstate`` are numba C functions (``callbacks``); its
``init`` is a ctypes callback into Python (``params.init_instance``: it runs when an MjData is
made, and packs the vehicle's parameters into the model). MuJoCo keeps pointers to the
registered struct's strings and functions for ever (a plugin cannot be unregistered), so they
are kept alive here for the life of the process.
"""

from __future__ import annotations

import ctypes
import sys
import threading

import mujoco

from ..native import library
from .layout import CONFIG, PLUGIN_NAME
from .params import init_instance

_INIT = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int)
_KEEP: list = []      # everything MuJoCo points to, alive for the process
_SLOT: int | None = None
_NOTICE_GIVEN = False
_LOCK = threading.Lock()   # runs on several threads build at once: one registers, the others wait
_INTERRUPTS: list[BaseException] = []   # caught in _init (signals reach the main thread only)


def _init(m_ptr, d_ptr, instance):
    """``init``: must return 0 (MuJoCo turns -1 into mju_error) and must not raise (ctypes would print
    the exception and drop it). An interrupt that lands here (Ctrl-C, or SIGTERM as the CLI's
    ``Terminated``, while ``mujoco.MjData(model)`` packs) is kept and raised again by
    ``raise_interrupt`` once MuJoCo has returned, so it is not lost."""
    try:
        init_instance(m_ptr, instance)   # a model it cannot pack from gets a refusal (status says why)
    except Exception:            # noqa: BLE001 - never raised into MuJoCo: the block is left as it was,
        pass                     # which compute refuses (UNPACKED, STALE) and status() explains
    except BaseException as interrupt:   # KeyboardInterrupt, Terminated: for the caller, after MuJoCo
        if threading.current_thread() is threading.main_thread():
            _INTERRUPTS.append(interrupt)   # where signal handlers run; elsewhere it is no signal's
    return 0


def raise_interrupt() -> None:
    """Raise the interrupt that arrived while MuJoCo called ``init`` (``_init``), if one did; call
    it right after making an MjData (``new_data``). Only the main thread raises it (the thread
    that took the signal); other threads leave it there."""
    if _INTERRUPTS and threading.current_thread() is threading.main_thread():
        interrupt = _INTERRUPTS.pop()
        _INTERRUPTS.clear()
        raise interrupt


def new_data(model: mujoco.MjModel) -> mujoco.MjData:
    """``mujoco.MjData(model)``, raising an interrupt that arrived while its plugin was initialised."""
    data = mujoco.MjData(model)
    raise_interrupt()
    return data


def registered() -> bool:
    return _SLOT is not None


def register() -> bool:
    """Register MuJoCo engine plugin ``trackforce.tracks`` for this process (idempotent; also
    ``trackforce.register()``): models that name it can then be compiled and loaded, by
    trackforce or by MuJoCo's own loaders (``MjModel.from_xml_path``, the viewer, a saved XML).
    ``add_vehicle``, ``load_model``, ``Tracks`` and the scenario runs call it. Returns whether it is registered;
    False, with a one-line notice on stderr (once per process), when numba's JIT is disabled (NUMBA_DISABLE_JIT=1:
    the callbacks cannot be compiled, so models that name the plugin cannot be loaded)."""
    if _SLOT is not None:
        return True
    with _LOCK:
        return _register()


def _register() -> bool:
    global _SLOT, _NOTICE_GIVEN
    if _SLOT is not None:
        return True
    import numba

    if numba.config.DISABLE_JIT:
        if not _NOTICE_GIVEN:                 # once per process (import trackforce asks first)
            sys.stderr.write("trackforce: NUMBA_DISABLE_JIT is set: the engine plugin trackforce.tracks is not "
                             "registered (build vehicles with add_vehicle(..., plugin=False); trackforce.mj.debug "
                             "steps them)\n")
            _NOTICE_GIVEN = True
        return False
    from ..._jitcache import announce_cold_compile

    announce_cold_compile()
    from . import callbacks, fields, mjplugin

    fields.check()
    lib = library()
    lib.mjp_getPlugin.restype = ctypes.c_void_p
    lib.mjp_getPlugin.argtypes = (ctypes.c_char_p, ctypes.POINTER(ctypes.c_int))
    slot = ctypes.c_int(-1)
    if lib.mjp_getPlugin(PLUGIN_NAME.encode(), ctypes.byref(slot)):
        raise RuntimeError(f"trackforce: a plugin named {PLUGIN_NAME} is already registered in this process by "
                           f"other code (another copy of trackforce?); it cannot be replaced")
    struct = mjplugin.build()
    plugin = struct()
    lib.mjp_defaultPlugin(ctypes.byref(plugin))
    attributes = (ctypes.c_char_p * len(CONFIG))(*(n.encode() for n in CONFIG))
    init = _INIT(_init)
    plugin.name = PLUGIN_NAME.encode()       # kept alive by the struct (ctypes _objects)
    plugin.nattribute = len(CONFIG)
    plugin.attributes = ctypes.cast(attributes, ctypes.c_void_p)
    plugin.capabilityflags = mjplugin.PLUGIN_ACTUATOR | mjplugin.PLUGIN_PASSIVE | mjplugin.PLUGIN_SENSOR
    plugin.needstage = int(mujoco.mjtStage.mjSTAGE_ACC)      # sensors after both force stages
    plugin.nstate = callbacks.nstate.address
    plugin.nsensordata = callbacks.nsensordata.address
    plugin.init = ctypes.cast(init, ctypes.c_void_p)
    plugin.reset = callbacks.reset.address
    plugin.compute = callbacks.compute.address
    plugin.advance = callbacks.advance.address
    lib.mjp_registerPlugin.restype = ctypes.c_int
    _KEEP.extend([struct, plugin, attributes, init, callbacks.nstate, callbacks.nsensordata, callbacks.reset,
                  callbacks.compute, callbacks.advance])
    _SLOT = lib.mjp_registerPlugin(ctypes.byref(plugin))
    return True
