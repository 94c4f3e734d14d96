"""Memory safety of the drop-in API (issue 14 item 1): every entry point that takes an MjData
refuses data of another model with a ValueError, accepts a copy, and never crashes the
interpreter. Each case runs in a subprocess, so a crash fails the test instead of pytest."""

import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent('''
    import copy, sys, warnings
    import mujoco
    warnings.simplefilter("ignore")
    from trackforce.mj.debug import Driver
    from trackforce.mj.scene import add_vehicle
    from trackforce.mj.tracks import Tracks

    entry = sys.argv[1]
    plugin = entry.endswith("_plugin")

    def model(dt=0.001, extra=False):
        spec = mujoco.MjSpec()
        spec.option.timestep = dt
        if extra:
            spec.worldbody.add_body(name="crate", pos=[9, 0, 1]).add_geom(size=[0.5, 0, 0])
        add_vehicle(spec, "paper", prefix="a/", plugin=plugin)
        return spec.compile()

    m = model()
    tracks = Tracks(m)
    own = mujoco.MjData(m)
    kinds = {"own": lambda: own,
            "copy": lambda: copy.copy(own),
            "model_copy": lambda: mujoco.MjData(copy.copy(m)),
            "other": lambda: mujoco.MjData(model(extra=True)),
            "free": lambda: mujoco.MjData(mujoco.MjModel.from_xml_string(
                "<mujoco><worldbody><body><freejoint/><geom size='1'/></body></worldbody></mujoco>")),
            "dt2ms": lambda: mujoco.MjData(model(0.002)),
            "not_data": lambda: m}


    def use(which, data):
        for _ in range(20):
            if entry == "step":
                Driver(m).step(data)
            elif entry.startswith("outputs"):
                tracks.outputs(data, "a/")
                mujoco.mj_step(m, data) if which in ("own", "copy", "model_copy") else None
            elif entry.startswith("reset"):
                tracks.reset(data)


    for which, make in kinds.items():
        try:
            use(which, make())
            print(which, "=", "OK", flush=True)
        except (ValueError, TypeError) as e:
            print(which, "=", type(e).__name__ + ": " + str(e), flush=True)
''')

ENTRIES = ["step", "outputs", "reset", "outputs_plugin", "reset_plugin"]
"""Without the engine plugin (``add_vehicle(plugin=False)``, the debug path) and with it."""


def _run(script, arg):
    """{case: what it printed} of a script run in a subprocess; a crash fails with the output."""
    p = subprocess.run([sys.executable, "-c", script, arg], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, f"{arg}: exit {p.returncode}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}"
    return dict(line.split(" = ", 1) for line in p.stdout.splitlines() if " = " in line)


@pytest.mark.parametrize("entry", ENTRIES)
def test_entry_points_refuse_data_of_another_model(entry):
    got = _run(SCRIPT, entry)
    assert got["own"] == "OK" and got["copy"] == "OK" and got["model_copy"] == "OK", got
    # Same sizes (the knot history's size does not depend on the step): the time step tells.
    assert got["dt2ms"] == ("ValueError: trackforce: this MjData belongs to another model (time step 0.002 s, "
                            "expected 0.001 s): build Tracks(model) for that model"), got
    for which in ("other", "free"):
        assert got[which].startswith("ValueError: trackforce: this MjData belongs to another model"), got
    assert got["not_data"] == "TypeError: trackforce: expected a mujoco.MjData, got MjModel", got
