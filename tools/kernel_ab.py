"""A/B timing of the force kernel: a git revision against the working tree, in one process.

    python tools/kernel_ab.py HEAD            # the evaluation alone, in a loop
    python tools/kernel_ab.py HEAD~3 --situ   # each evaluation followed by an mj_step

These machines change speed by 2x within seconds, so two runs of one build differ more than
most kernel changes do. Here the revision's ``trackforce`` package is exported (``git archive``)
under another name into a temporary directory and imported next to the tree's, both evaluate
the same synthetic steady turn (5 m/s, 0.3 rad/s, tracks at 5.0 and 5.5 m/s), and slices of
2 000 evaluations alternate; the result is the median over the rounds of the per-round ratio
new/old. Both must print the same force (the check values), or the change altered results.
``--situ`` puts a bare ``mj_step`` of the paper scene after each evaluation, so the kernel
runs with the caches as MuJoCo leaves them (as in a rollout).
"""

from __future__ import annotations

import argparse
import importlib
import inspect
import math
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import ctypes

import mujoco
import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic

ROOT = Path(__file__).resolve().parent.parent


def export(rev: str, into: Path, name: str) -> None:
    """The package ``trackforce`` of revision ``rev`` as package ``name`` under ``into``."""
    tar = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "trackforce", "mjcf"], check=True,
                         capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", str(into)], input=tar, check=True)
    (into / "trackforce").rename(into / name)


@intrinsic
def call_mj(typingctx, fn, m, d):
    """Call ``void fn(const mjModel*, mjData*)`` at address ``fn`` with raw pointers m, d (a
    numba loop around MuJoCo's C step: only this tool needs one)."""
    sig = types.void(types.intp, types.intp, types.intp)

    def codegen(context, builder, signature, args):
        i8p = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [i8p, i8p])
        fptr = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fptr, [builder.inttoptr(args[1], i8p), builder.inttoptr(args[2], i8p)])
        return context.get_dummy_value()

    return sig, codegen


def mj_step_address(native) -> int:
    """Address of mj_step in the MuJoCo library the package loaded."""
    return ctypes.cast(native.library().mj_step, ctypes.c_void_p).value


def timer(pkg: str, situ: bool):
    """A function slice(n) -> ns per evaluation for package ``pkg``, and its diag array."""
    history = importlib.import_module(pkg + ".physics.history")
    step = importlib.import_module(pkg + ".physics.step")
    native = importlib.import_module(pkg + ".mj.native")
    vehicles = importlib.import_module(pkg + ".mj.vehicles")
    declare = importlib.import_module(pkg + ".mj.declare")
    parameters = importlib.import_module(pkg + ".mj.parameters")
    options = importlib.import_module(pkg + ".physics.params").Options()
    model = mujoco.MjModel.from_xml_path(str(vehicles.scene_path("paper")))   # the bare scene: no plugin
    data = mujoco.MjData(model)
    decl = declare.read_vehicle(model, "")
    dt = float(model.opt.timestep)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        par, _ = parameters.vehicle_parameters(model, decl, decl.terrain, options, dt, False)
    st, dq = history.new_state(par)
    layout = importlib.import_module(pkg + ".physics.layout")
    diag = np.zeros((layout.diag_size if hasattr(layout, "diag_size") else step.diag_size)(par))
    evaluate = step.evaluate
    fn = mj_step_address(native)
    # Revisions before issue 23 took a last (unused) argument, the history's epoch.
    epoch = len(inspect.signature(evaluate.py_func).parameters) == 14

    @njit
    def loop(par, st, dq, diag, n, t0, m, d, with_mj):
        for k in range(n):
            t = t0 + k * dt
            psi = 0.3 * t
            if epoch:
                evaluate(par, st, dq, diag, t, 5.0 * t, 0.0, psi, 5.0 * math.cos(psi), 5.0 * math.sin(psi), 0.3,
                         5.0, 5.5, 7)
            else:
                evaluate(par, st, dq, diag, t, 5.0 * t, 0.0, psi, 5.0 * math.cos(psi), 5.0 * math.sin(psi), 0.3,
                         5.0, 5.5)
            if with_mj:
                call_mj(fn, m, d)

    clock = [0.0]

    def slice_ns(n):
        t0 = time.perf_counter()
        loop(par, st, dq, diag, n, clock[0], model._address, data._address, situ)
        clock[0] += n * dt
        return (time.perf_counter() - t0) / n * 1e9

    slice_ns(30_000)                           # compile, then drive into the steady turn
    return slice_ns, diag


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare the working tree with")
    ap.add_argument("--situ", action="store_true", help="an mj_step after each evaluation")
    ap.add_argument("--rounds", type=int, default=30)
    ap.add_argument("--steps", type=int, default=2000, help="evaluations per slice")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        try:
            export(args.rev, Path(tmp), "tf_base")
        except subprocess.CalledProcessError as e:
            print(f"kernel_ab: cannot export revision {args.rev!r}: {e.stderr.decode().strip()}", file=sys.stderr)
            return 2
        sys.path.insert(0, tmp)
        sys.path.insert(0, str(ROOT))
        old, d_old = timer("tf_base", args.situ)
        new, d_new = timer("trackforce", args.situ)
        ratios, t_old, t_new = [], [], []
        for _ in range(args.rounds):
            a, b = old(args.steps), new(args.steps)
            t_old.append(a)
            t_new.append(b)
            ratios.append(b / a)
    mode = "evaluate + mj_step" if args.situ else "evaluate alone"
    print(f"{mode}: {args.rev} {statistics.median(t_old):.0f} ns, tree {statistics.median(t_new):.0f} ns, "
          f"tree/{args.rev} {statistics.median(ratios):.3f} (median of {args.rounds} rounds)")
    print(f"check (F_X, M_z): {args.rev} {d_old[0]:.6f} {d_old[2]:.6f}, tree {d_new[0]:.6f} {d_new[2]:.6f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
