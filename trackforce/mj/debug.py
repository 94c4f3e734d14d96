"""Stepping a model through the kernels by hand, for a debugger or a coverage tool.

    import mujoco, trackforce
    from trackforce.mj import debug
    tracks = trackforce.Tracks(model)
    debug.step(model, data, tracks, nstep=100)

Each step is MuJoCo's own step split in two (``mj_step1``: position, velocity and the forces
that do not depend on the controls; ``mj_step2``: actuation, acceleration, integration) with
the track forces (``tracks.apply(data)``: ``physics.step.evaluate``, MODEL.md sections 4-9)
written into ``xfrc_applied`` between them, as one ``tracks.apply`` then ``mj_step`` does. Run
it with ``NUMBA_DISABLE_JIT=1`` and the kernels are plain Python (``physics.ptr``): a
breakpoint in ``physics/step.py`` stops there, and the numbers are the compiled ones. The
engine plugin cannot run then (its callbacks are compiled C functions), so this path steps a
vehicle declared without it (``add_vehicle(..., plugin=False)``).
"""

from __future__ import annotations

import mujoco

from .tracks import Tracks


def step(model: mujoco.MjModel, data: mujoco.MjData, tracks: Tracks, nstep: int = 1) -> None:
    """Advance ``data`` by ``nstep`` time steps: ``mj_step1``, ``tracks.apply(data)``, ``mj_step2``.

    Only MuJoCo's single-stage integrators split a step so (Euler, implicit, implicitfast);
    RK4 evaluates the forces four times per step and raises ValueError here.
    """
    if model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
        raise ValueError("trackforce.mj.debug.step: model.opt.integrator is RK4, which mj_step1/mj_step2 cannot "
                         "split; set it to Euler or implicitfast to step through the kernels")
    if isinstance(nstep, bool) or int(nstep) != nstep or nstep < 1:
        raise ValueError(f"trackforce.mj.debug.step: nstep must be an integer >= 1, got {nstep!r}")
    for _ in range(int(nstep)):
        mujoco.mj_step1(model, data)
        tracks.apply(data)
        mujoco.mj_step2(model, data)
