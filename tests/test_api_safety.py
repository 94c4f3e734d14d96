"""Memory safety of the drop-in API (issue 14 item 1): every entry point that takes an MjData
refuses data of another model with a ValueError, accepts a copy, and never crashes the
interpreter. Each case runs in a subprocess, so a crash fails the test instead of pytest."""

import subprocess
import sys
import textwrap

import pytest

SCRIPT = textwrap.dedent('''
    import copy, sys, warnings
    import mujoco, numpy as np
    warnings.simplefilter("ignore")
    from trackforce.mj.scene import add_vehicle
    from trackforce.mj.tracks import Tracks

    def model(dt=0.001, extra=False):
        spec = mujoco.MjSpec()
        spec.option.timestep = dt
        if extra:
            spec.worldbody.add_body(name="crate", pos=[9, 0, 1]).add_geom(size=[0.5, 0, 0])
        add_vehicle(spec, "paper", prefix="a/")
        return spec.compile()

    entry = sys.argv[1]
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
            if entry == "apply":
                tracks.apply(data)
                mujoco.mj_step(m, data) if which in ("own", "copy", "model_copy") else None
            elif entry == "outputs":
                tracks.outputs(data, "a/")
            elif entry == "reset":
                tracks.reset(data)
            elif entry == "diagnostics":
                tracks.diagnostics(data, "a/")
            elif entry == "rollout_chunk":
                prof = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 1.0]])
                out = np.empty((11, len(tracks.columns("a/"))))
                tracks.rollout_chunk(data, "a/", prof, 0, 10, 10, 1, out, 0)
            elif entry == "callback":
                with tracks:
                    mujoco.mj_step(m, data)   # the callback sees its own model with this data


    if entry == "callback":
        # mj_step(m, d) of a data of another structure crashes inside MuJoCo itself, before any
        # callback; the callback's own check matters for data MuJoCo steps: the same structure.
        kinds = {k: kinds[k] for k in ("own", "copy", "model_copy", "dt2ms", "not_data")}
    for which, make in kinds.items():
        try:
            use(which, make())
            print(which, "=", "OK", flush=True)
        except (ValueError, TypeError) as e:
            print(which, "=", type(e).__name__ + ": " + str(e), flush=True)
''')

ENTRIES = ["apply", "outputs", "reset", "diagnostics", "rollout_chunk", "callback"]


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
    for which in ("other", "free") if entry != "callback" else ():
        assert got[which].startswith("ValueError: trackforce: this MjData belongs to another model"), got
    if entry == "callback":
        assert got["not_data"].startswith("TypeError"), got      # mujoco.mj_step's own argument check
    else:
        assert got["not_data"] == "TypeError: trackforce: expected a mujoco.MjData, got MjModel", got


ROLLOUT = textwrap.dedent('''
    import sys, warnings
    import mujoco, numpy as np
    warnings.simplefilter("ignore")
    from trackforce.mj.scene import add_vehicle
    from trackforce.mj.tracks import Tracks
    spec = mujoco.MjSpec()
    spec.option.timestep = 0.001
    add_vehicle(spec, "paper", prefix="a/")
    m = spec.compile()
    tracks = Tracks(m)
    d = mujoco.MjData(m)
    ncol = len(tracks.columns("a/"))
    prof = np.array([[0.0, 1.0], [1.0, 1.0], [1.0, 1.0]])
    args = dict(prof=prof, n0=0, n1=10, n_last=10, stride=1, out=np.empty((11, ncol)), r0=0)
    cases = {"ok": {},
           "ok_stride": dict(stride=4, out=np.empty((3, ncol))),
           "short_out": dict(out=np.empty((5, ncol))),
           "r0_past_end": dict(r0=8),
           "few_columns": dict(out=np.empty((11, 3))),
           "out_1d": dict(out=np.empty(11 * ncol)),
           "out_f32": dict(out=np.empty((11, ncol), np.float32)),
           "out_fortran": dict(out=np.asfortranarray(np.empty((11, ncol)))),
           "prof_shape": dict(prof=np.zeros((2, 4))),
           "prof_empty": dict(prof=np.zeros((3, 0))),
           "prof_times": dict(prof=np.array([[0.0, 2.0, 1.0], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]])),
           "prof_list": dict(prof=[[0.0], [1.0], [1.0]]),
           "n_range": dict(n0=5, n1=3),
           "n_past_last": dict(n1=20),
           "n_negative": dict(n0=-1),
           "stride_zero": dict(stride=0),
           "n_float": dict(n1=10.0)}
    for case, bad in cases.items():
        mujoco.mj_resetData(m, d)
        a = dict(args, **bad)
        try:
            rows, stop, _ = tracks.rollout_chunk(d, "a/", a["prof"], a["n0"], a["n1"], a["n_last"], a["stride"],
                                                 a["out"], a["r0"])
            print(case, "=", f"OK {rows} {stop}", flush=True)
        except ValueError as e:
            print(case, "=", "ValueError: " + str(e), flush=True)
''')


def test_rollout_chunk_checks_what_the_kernel_writes_through():
    got = _run(ROLLOUT, "all")
    assert len(got) == 17, got
    assert got.pop("ok") == "OK 10 -1"               # steps 0..9 (n_last = 10 is not among them)
    assert got.pop("ok_stride") == "OK 3 -1"         # steps 0, 4, 8
    for case, msg in got.items():
        assert msg.startswith("ValueError: rollout_chunk: "), (case, msg)
