"""What several test modules share (a plain module: no test module imports another one)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def scenario_text(duration: float, time, right, left, **tables) -> str:
    """A scenario file's text: ``[run] duration``, ``[input]`` time/right/left (lists of numbers)
    and any other table, ``name={"key": value}`` (values written with ``repr``: numbers, lists)."""
    lines = ["[run]", f"duration = {duration!r}"]
    for table, keys in tables.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {v!r}" for k, v in keys.items()]
    lines += ["[input]", f"time = {list(time)!r}", f"right = {list(right)!r}", f"left = {list(left)!r}"]
    return "\n".join(lines) + "\n"


def load_tool(name: str):
    """The script ``tools/<name>.py`` as a module (the tools are scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def same_summary(a: dict, b: dict, skip=()) -> None:
    """Two sweep summaries hold the same columns, value for value (``skip``: the timing columns)."""
    assert list(a) == list(b)
    for name in a:
        if name in skip:
            continue
        if a[name].dtype == object:
            assert a[name].tolist() == b[name].tolist(), name
        else:
            np.testing.assert_array_equal(a[name], b[name], err_msg=name)


def saved_and_reloaded(spec, path: Path, ctrl, nstep: int, load: str = "trackforce.load_model({path!r})"):
    """Save ``spec`` as XML at ``path``, step it here ``nstep`` steps at ``ctrl``, and the saved file
    in a fresh interpreter (loaded by ``load``, a Python expression with ``{path!r}``) the same
    way; the two qpos (here, there) as lists of floats."""
    import mujoco

    model = spec.compile()
    path.write_text(spec.to_xml())
    data = mujoco.MjData(model)
    data.ctrl[:] = ctrl
    mujoco.mj_step(model, data, nstep=nstep)
    code = textwrap.dedent(f"""
        import mujoco, trackforce
        m = {load.format(path=str(path))}
        d = mujoco.MjData(m)
        d.ctrl[:] = {tuple(ctrl)!r}
        mujoco.mj_step(m, d, nstep={nstep})
        print(repr([float(v) for v in d.qpos]))
    """)
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    return [float(v) for v in data.qpos], eval(res.stdout)
