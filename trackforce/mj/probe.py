"""MjData that trackforce makes only to look at a model, without packing the engine plugin.

Making an MjData runs the plugin's ``init``, which packs a vehicle's parameters for the model
as it is now (``mj.plugin.params``): that is how a user's new MjData picks up an edit of a
compiled model. trackforce's own looks at a model (``declare.read_vehicle``'s kinematics,
``Tracks.outputs``' forward pass on a copy) must not do that, or reading a vehicle would mend a
model that its running MjData still refuses, and two status readers would disagree. Inside
``idle()`` the plugin's ``init`` does nothing on this thread; the packing itself runs inside it
too (it makes MjData of the model it packs).

    data = probe_data(model)        # an MjData of model; nothing packed
    twin = probe_copy(data)         # copy.copy(data), nothing packed
"""

from __future__ import annotations

import contextlib
import copy
import threading

import mujoco

_local = threading.local()


def packing_idle() -> bool:
    """Whether the plugin's ``init`` is to do nothing on this thread now."""
    return getattr(_local, "idle", False)


@contextlib.contextmanager
def idle():
    """The plugin's ``init`` does nothing on this thread inside the block (nestable)."""
    was = packing_idle()
    _local.idle = True
    try:
        yield
    finally:
        _local.idle = was


def _raise_interrupt() -> None:
    """An interrupt that landed in the plugin's init while MuJoCo called it (``registration``)."""
    from .plugin.registration import raise_interrupt   # registration imports this module

    raise_interrupt()


def probe_data(model: mujoco.MjModel) -> mujoco.MjData:
    """``mujoco.MjData(model)`` with nothing packed."""
    with idle():
        data = mujoco.MjData(model)
    _raise_interrupt()
    return data


def probe_copy(data: mujoco.MjData) -> mujoco.MjData:
    """``copy.copy(data)`` with nothing packed."""
    with idle():
        out = copy.copy(data)
    _raise_interrupt()
    return out
