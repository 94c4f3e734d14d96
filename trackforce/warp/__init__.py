"""Thousands of vehicles at once: the force stage as Warp kernels inside MuJoCo Warp (issue 27).

    import trackforce, trackforce.warp
    batch = trackforce.warp.Batch(spec, nworld=4096)     # spec: a scene built with add_vehicle
    batch.set_ctrl(speeds)                               # (nworld, 2) track speeds [m/s]
    batch.step(100)
    batch.outputs()["yaw"]                               # (nworld,) rad

The extra ``warp`` (``pip install 'trackforce[warp]'``: mujoco-warp 4.0.x and warp-lang)
provides MuJoCo Warp; without it importing this package raises ``WarpUnavailable`` (an
ImportError) saying how to install it. Both modes run here: the planar hull (MODEL.md sections
2-9) and the 3-D hull on MuJoCo Warp's contacts (section 13).

Modules, one per stage as the reference model (``physics.reference``) and the numba kernels
(``physics.step``) name them: ``kinematics`` (``body_velocity``, ``slip_velocity``), ``history``
(the knots, ``sync``), ``window`` (``contact_window``), ``displacement`` (``slip_displacement``),
``loads`` (``normal_loads``), ``shear`` (``shear_stress``, ``shoe_forces``, ``motion_resistance``),
``model`` (``load_inputs``, ``wrench``, ``rollover``, ``diverged``, ``evaluate``, ``write_row``);
the 3-D hull's ``contacts`` (the wheels' and noses' loads of each step's constraint solve) and
``hull3d`` (``ground_point_slip``, ``holding_shear``, ``shoe_resistance``, ``contact_forces``,
``nose_forces``, ``tension_pulls``, ``hull_wrench``, ``evaluate_3d``, ``write_row_3d``, as
``physics.hull3d`` names them); ``kernels`` and ``kernels3d`` (the Warp kernels), ``scene`` (the spec without the
plugin), ``params`` (per-world parameters), ``inputs`` (commands, profiles, states, parameters),
``batch`` (``Batch``), ``scenarios`` (scenario files as worlds of one batch), ``bench``.
"""

from .device import INSTALL, WarpUnavailable, wp

from .batch import Batch  # noqa: E402

__all__ = ["INSTALL", "Batch", "WarpUnavailable", "wp"]
