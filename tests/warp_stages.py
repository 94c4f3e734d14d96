"""The Warp stages of ``trackforce.warp`` called one by one on the CPU device, for the tests that
hold them to the numba kernels (tests/test_warp_stages.py). One Warp module, compiled once and
cached by Warp; the tests import it after skipping when the extra ``warp`` is absent."""

from __future__ import annotations

import numpy as np

from trackforce.warp import hull3d, kinematics, loads, model, shear
from trackforce.warp.arrays import Hints, Rows, f64
from trackforce.warp.device import wp

wp.set_module_options({"enable_backward": False})
_INV_K = wp.constant(wp.float64(1.0 / 0.075))
SCALARS = 12
"""Outputs of ``k_scalars`` per input row (see there)."""


@wp.kernel
def k_evaluate(par: Rows, st: Rows, dq: Hints, diag: Rows, hull: Rows, when: int, status: wp.array(dtype=int)):
    """model.evaluate of row 0 at hull[0] = (t, x, y, psi, vxw, vyw, om, vt1, vt2)."""
    status[0] = model.evaluate(par, st, dq, diag, 0, when, hull[0, 0], hull[0, 1], hull[0, 2], hull[0, 3],
                               hull[0, 4], hull[0, 5], hull[0, 6], hull[0, 7], hull[0, 8])


@wp.kernel
def k_evaluate_3d(par: Rows, st: Rows, dq: Hints, diag: Rows, hull: Rows, when: int, status: wp.array(dtype=int)):
    """hull3d.evaluate_3d of row 0 at hull[0] = (t, vx, vy, vz, wx, wy, wz, vt1, vt2), its contact
    inputs in diag already, the CoG at the origin, the hull upright."""
    v = wp.vec3d(hull[0, 1], hull[0, 2], hull[0, 3])
    w = wp.vec3d(hull[0, 4], hull[0, 5], hull[0, 6])
    status[0] = hull3d.evaluate_3d(par, st, dq, diag, 0, when, hull[0, 0], v, w, hull[0, 7], hull[0, 8],
                                   wp.vec3d(), f64(1.0))


@wp.kernel
def k_loads(par: Rows, inp: Rows, diag: Rows, lifts: wp.array2d(dtype=int), o: int, ot: int):
    """loads.normal_loads of row r at inp[r] = (ax, ay, f1, f2)."""
    r = wp.tid()
    a, b = loads.normal_loads(par, r, inp[r, 0], inp[r, 1], inp[r, 2], inp[r, 3], diag, o, ot)
    lifts[r, 0] = a
    lifts[r, 1] = b


@wp.kernel
def k_scalars(inp: Rows, out: Rows):
    """The scalar stages at inp[r] = (x, vsx, vsy, veps, vx, om): one_minus_exp(x), unit_weight,
    track_resistance (f_r 0.1, load 1e4 N, y 1.1 m), cell_slip_velocity (vt 1.5, xc 0.7, yc -1.1),
    body_velocity (psi x), track_tensions (Tp 7770, F 1e4 vsx), the shear stress (p 2e5 Pa, mu 0.8,
    K 0.075 m, j x)."""
    r = wp.tid()
    x = inp[r, 0]
    out[r, 0] = shear.one_minus_exp(x)
    out[r, 1] = shear.unit_weight(shear.one_minus_exp(x), shear.slip_speed(inp[r, 1], inp[r, 2], inp[r, 3]))
    out[r, 2] = shear.track_resistance(f64(0.1), f64(1e4), inp[r, 4], inp[r, 5], f64(1.1), inp[r, 3])
    a, b = kinematics.cell_slip_velocity(inp[r, 4], inp[r, 1], inp[r, 5], f64(1.5), f64(0.7), f64(-1.1))
    out[r, 3] = a
    out[r, 4] = b
    c, d = kinematics.body_velocity(x, inp[r, 4], inp[r, 2])
    out[r, 5] = c
    out[r, 6] = d
    t1, t2 = loads.track_tensions(f64(7770.0), f64(1e4) * inp[r, 1])
    out[r, 7] = t1
    out[r, 8] = t2
    out[r, 9] = f64(2.0e5) * f64(0.8) * shear.one_minus_exp(x * _INV_K)     # tau of Eq. 56 [Pa]


class WarpKernel:
    """``model.evaluate`` of one vehicle on the CPU device, its state kept between calls (the Warp
    twin of tests/kernels.py's ``Kernel``)."""

    def __init__(self, par: np.ndarray, state_size: int, hints: int, diag_size: int):
        dev = "cpu"
        self.par = wp.array(par[None, :], dtype=f64, device=dev)
        self.st = wp.zeros((1, state_size), dtype=f64, device=dev)
        self.dq = wp.zeros((1, max(hints, 1)), dtype=wp.int32, device=dev)
        self.diag = wp.zeros((1, diag_size), dtype=f64, device=dev)
        self.hull = wp.zeros((1, 9), dtype=f64, device=dev)
        self.status = wp.zeros(1, dtype=int, device=dev)

    def evaluate(self, when: int, t, x, y, psi, vxw, vyw, om, vt1, vt2) -> tuple[np.ndarray, np.ndarray]:
        """(diag, st) after the evaluation."""
        return self._run(k_evaluate, when, [t, x, y, psi, vxw, vyw, om, vt1, vt2])

    def evaluate_3d(self, when: int, t, v, w, vt1, vt2, inputs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(diag, st) after ``hull3d.evaluate_3d`` with diag = ``inputs`` before (the contacts)."""
        self.diag.assign(inputs[None, :])
        return self._run(k_evaluate_3d, when, [t, *v, *w, vt1, vt2])

    def _run(self, kernel, when: int, hull: list) -> tuple[np.ndarray, np.ndarray]:
        self.hull.assign(np.array([hull]))
        wp.launch(kernel, dim=1, inputs=[self.par, self.st, self.dq, self.diag, self.hull, when, self.status],
                  device="cpu")
        return self.diag.numpy()[0], self.st.numpy()[0]


def loads_of(par: np.ndarray, inputs: np.ndarray, diag_size: int, o: int, ot: int):
    """normal_loads at each row of inputs (ax, ay, f1, f2): (diag rows, lifts)."""
    n = len(inputs)
    parw = wp.array(np.repeat(par[None, :], n, axis=0), dtype=f64, device="cpu")
    diag = wp.zeros((n, diag_size), dtype=f64, device="cpu")
    lifts = wp.zeros((n, 2), dtype=int, device="cpu")
    wp.launch(k_loads, dim=n, inputs=[parw, wp.array(inputs, dtype=f64, device="cpu"), diag, lifts, o, ot],
              device="cpu")
    return diag.numpy(), lifts.numpy()


def scalars_of(inputs: np.ndarray) -> np.ndarray:
    out = wp.zeros((len(inputs), SCALARS), dtype=f64, device="cpu")
    wp.launch(k_scalars, dim=len(inputs), inputs=[wp.array(inputs, dtype=f64, device="cpu"), out], device="cpu")
    return out.numpy()
