"""Running a scenario: build the model, set the initial state, step, collect the outputs.

The scenario's overrides edit the vehicle's MJCF (an ``MjSpec``) before it is compiled, so the
compiled model stays the single source of truth; ``Tracks`` then reads the vehicle back from it
and the run steps in one compiled loop (``Tracks.rollout_chunk``), a chunk of rows at a time.
"""

from __future__ import annotations

import math
import threading
import time as _time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np

from ..mj import declare, mujoco_warnings
from ..mj.declare import DeclarationError
from ..mj.geometry import Geometry
from ..mj.tracks import Tracks
from ..mj.scene import set_drivetrain
from ..mj.vehicles import builtin_names, scene_path
from ..physics.params import Vehicle
from ..physics.layout import P_VEPS
from .expect import ColumnStats
from .spec import DEFAULT_OUTPUT_RATE, InputProfile, Scenario, ScenarioError, output_stride

CHUNK_ROWS = 4096
"""Steps per compiled chunk: the run checks for a stop request, reports progress and hands
rows to its sink between chunks."""
COMPILE_NOTICE_DELAY = 1.0
"""s: ``notice`` is called when preparing a run (building the model, loading or compiling the
kernels) takes longer than this, i.e. when numba compiles (a cached load takes a fraction)."""


class DivergedError(RuntimeError):
    """The run stopped early (exit status 3): the state or the forces went non-finite or left
    physically meaningful ranges, MuJoCo raised a warning, or the vehicle rolled over (a track
    unloaded for 0.1 s, MODEL.md section 8). The message says when, what and the likely cause."""


class Stopped(Exception):
    """The run was asked to stop (``stop`` was set) before it finished."""


@dataclass
class RunResult:
    """A finished run: ``columns`` maps SCENARIO.md column names to arrays, one entry per row
    (empty when the run was not kept); ``stats`` holds each column's last value, max and min."""

    scenario: Scenario
    columns: dict[str, np.ndarray]
    wall_time: float
    vehicle: Vehicle
    geometry: Geometry
    timestep: float
    steps: int
    stats: ColumnStats = field(default_factory=ColumnStats)
    info: dict = field(default_factory=dict)
    row_rate: float = math.nan
    """Hz: output rows per simulated second (``spec.effective_rate``)."""
    compile_time: float = 0.0
    """s: building the model and loading or compiling the kernels, not in ``wall_time``."""


def _err(scn: Scenario, key: str, msg: str) -> ScenarioError:
    return ScenarioError(msg, file=scn.path, key=key)


def build_spec(scn: Scenario) -> mujoco.MjSpec:
    """The scenario's model as an MjSpec, with every [vehicle] and [terrain] override applied."""
    vs = scn.vehicle
    if vs.model in builtin_names():
        path = scene_path(vs.model)
    else:
        path = Path(vs.model)
        if scn.path is not None and not path.is_absolute():
            path = Path(scn.path).parent / path
    if not path.is_file():
        raise _err(scn, "vehicle.model", f"no built-in vehicle or MJCF file {vs.model!r} "
                   f"(built-in: {', '.join(builtin_names())})")
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as e:  # MuJoCo raises ValueError with the parser's message
        raise _err(scn, "vehicle.model", f"cannot load MJCF {str(path)!r}: {_mujoco_message(e)}") from None
    prefixes = [n.name[: -len(declare.MARKER)] for n in spec.numerics if n.name.endswith(declare.MARKER)]
    if len(prefixes) != 1:
        raise _err(scn, "vehicle.model", f"{str(path)!r} must declare exactly one trackforce vehicle "
                   f"(a <numeric name=\"tf_vehicle\">), found {len(prefixes)}")
    p = prefixes[0]
    try:
        if vs.mass is not None:
            declare.set_mass(spec, p, vs.mass)
        if vs.yaw_inertia is not None:
            declare.set_yaw_inertia(spec, p, vs.yaw_inertia)
        if vs.cog_height is not None:
            declare.set_cog_height(spec, p, vs.cog_height)
        if vs.pretension is not None:
            declare.set_numeric(spec, p, "tf_pretension", vs.pretension)
        if vs.shoe_length is not None or vs.shoe_width is not None:
            declare.set_shoe_size(spec, p, vs.shoe_length, vs.shoe_width)
        if vs.cells is not None:
            declare.set_numeric(spec, p, "tf_cells", list(vs.cells))
        if vs.sprocket_radius is not None:
            declare.set_numeric(spec, p, "tf_sprocket_radius", vs.sprocket_radius)
        for side, tr in (("right", vs.right), ("left", vs.left)):
            if tr.y is not None or tr.wheel_x is not None:
                declare.set_track(spec, p, side, tr.y, tr.wheel_x)
            if tr.approach_deg is not None:
                declare.set_angle(spec, p, "tf_approach_deg", side, tr.approach_deg)
            if tr.departure_deg is not None:
                declare.set_angle(spec, p, "tf_departure_deg", side, tr.departure_deg)
        t = scn.terrain
        declare.set_terrain(spec, p, t.friction, t.shear_modulus, t.motion_resistance)
        if scn.output.sensor is not None:
            declare.set_sensor(spec, p, scn.output.sensor)
        set_drivetrain(spec, p, vs.drivetrain,
                       40.0 if vs.sprocket_inertia is None else vs.sprocket_inertia,
                       2.0e4 if vs.servo_gain is None else vs.servo_gain,
                       1.5e4 if vs.torque_limit is None else vs.torque_limit)
    except (DeclarationError, ValueError) as e:
        raise _err(scn, "vehicle.model", str(e)) from None
    if scn.timestep is not None:
        spec.option.timestep = scn.timestep
    return spec


def _mujoco_message(err: Exception) -> str:
    """MuJoCo's whole message on one line: its parser puts the element and line on the lines
    after the first ("XML parse error 14:\nError=... Line=3 ..."), so none is dropped."""
    text = " ".join(line.strip() for line in str(err).splitlines() if line.strip())
    return text or type(err).__name__


def _track_speeds(scn: Scenario, prof: InputProfile, r_s: float) -> np.ndarray:
    """The input profile in the track actuators' ctrl units: track speeds [m/s] (kinematic and
    servo drivetrains) or sprocket torques [N m] (torque drivetrain). Rows: time, right, left."""
    torque = scn.vehicle.drivetrain == "torque"
    scales = {"N m": 1.0} if torque else {"m/s": 1.0, "km/h": 1.0 / 3.6, "rad/s": r_s, "rpm": r_s * 2.0 * math.pi / 60.0}
    scale = scales.get(prof.unit)
    if scale is None:
        raise _err(scn, "input.unit", f"unit {prof.unit!r} does not fit drivetrain {scn.vehicle.drivetrain!r}; "
                   f"use {', '.join(scales)}")
    return np.ascontiguousarray(np.vstack([np.asarray(prof.time, float), scale * np.asarray(prof.right, float),
                                           scale * np.asarray(prof.left, float)]))


def prepare(scn: Scenario):
    """Model, data and Tracks for a scenario, with the initial state set (nothing stepped)."""
    from .load import check_timestep

    spec = build_spec(scn)
    # The step may be the vehicle model's: bound the run length and the history at it before
    # anything is allocated for them.
    check_timestep(scn, float(spec.option.timestep))
    # Room for the track history in userdata: a first compile tells the size.
    try:
        model = spec.compile()
    except Exception as e:
        raise _err(scn, "vehicle.model", f"the MJCF does not compile: {_mujoco_message(e)}") from None
    m = scn.model
    opts = dict(slip=m.slip, slip_speed_eps=m.slip_speed_eps, history=m.history, load_iterations=m.load_iterations)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            probe = Tracks(model, **opts)
    except (DeclarationError, ValueError) as e:
        raise _err(scn, "vehicle.model", str(e)) from None
    declare.ensure_userdata(spec, probe.userdata_size)
    model = spec.compile()
    tracks = Tracks(model, **opts)
    data = mujoco.MjData(model)
    prefix = tracks.prefixes[0]
    from .load import check_expect_columns
    check_expect_columns(scn, tracks.columns(prefix))
    decl = tracks.slots[prefix].decl
    ini = scn.initial
    qx, qy, qyaw = decl.qpos
    dx, dy, dyaw = decl.dof
    data.qpos[qx] = ini.x - decl.origin[0]
    data.qpos[qy] = ini.y - decl.origin[1]
    data.qpos[qyaw] = ini.yaw - decl.yaw0
    c, s = math.cos(ini.yaw), math.sin(ini.yaw)
    data.qvel[dx] = c * ini.vx - s * ini.vy
    data.qvel[dy] = s * ini.vx + c * ini.vy
    data.qvel[dyaw] = ini.omega
    if decl.sprockets[0] >= 0:
        # Sprockets start turning with their tracks: at the commanded speed (servo) or rolling
        # without slip (torque).
        r_s = decl.vehicle.sprocket_radius
        if scn.vehicle.drivetrain == "servo":
            v0 = _track_speeds(scn, scn.input, r_s)[1:, 0]
        else:
            v0 = (ini.vx - decl.vehicle.right.y * ini.omega, ini.vx - decl.vehicle.left.y * ini.omega)
        data.qvel[decl.sprockets[0]] = v0[0] / r_s
        data.qvel[decl.sprockets[1]] = v0[1] / r_s
    return model, data, tracks, prefix


def run_scenario(scn: Scenario, progress=None, sink=None, keep: bool = True, *, stop=None,
                 start=None, notice=None) -> RunResult:
    """Run a scenario headless.

    Every step goes into ``RunResult.stats`` (what [expect] checks); the output rows, every
    ``output_stride``-th step and the last, go to ``sink`` and ``columns``.

    Args:
      progress: ``progress(fraction)``, called about every 0.1 s of wall time.
      sink: ``sink(names, rows)``, called with each chunk of output rows (2-D array, columns in
        ``names`` order) as the run produces it, e.g. a ``CsvStream``; memory then stays flat.
      keep: keep every output row in ``RunResult.columns`` (False: only ``RunResult.stats``).
      stop: a ``threading.Event``; once set, the run raises ``Stopped`` at its next chunk.
      start: ``start(geometry)``, called once the model is built, before the first row (a
        recording streamed from the sink draws the vehicle with it).
      notice: ``notice()``, called once (from a timer thread) if building the model and loading
        the kernels takes more than ``COMPILE_NOTICE_DELAY``: numba is compiling them.

    Raises ScenarioError (bad input found while building), DivergedError (exit status 3: the
    run diverged, MuJoCo warned, or the vehicle rolled over) or Stopped; no sink is called with
    the rows of a stopped chunk. ``wall_time`` counts the stepping only; building and compiling
    is ``compile_time``.
    MuJoCo's own warnings are recorded (``mj.mujoco_warnings``), not printed: no
    ``MUJOCO_LOG.TXT`` is left in the working folder, and a warning during the run stops it
    with ``DivergedError`` naming it.
    """
    with mujoco_warnings.recording():
        return _run_scenario(scn, progress, sink, keep, stop, start, notice)


def _run_scenario(scn, progress, sink, keep, stop, start, notice) -> RunResult:
    prep0 = _time.perf_counter()
    timer = None
    if notice is not None:
        timer = threading.Timer(COMPILE_NOTICE_DELAY, notice)
        timer.daemon = True
        timer.start()
    try:
        model, data, tracks, prefix = prepare(scn)
        slot = tracks.slots[prefix]
        prof = _track_speeds(scn, scn.input, slot.decl.vehicle.sprocket_radius)
        names = slot.columns
        buf = np.empty((CHUNK_ROWS + 1, len(names)))
        # A run of no steps loads (or compiles) the compiled loop before the clock starts.
        tracks.rollout_chunk(data, prefix, prof, 0, 0, 0, 1, buf, 0)
    finally:
        if timer is not None:
            timer.cancel()
    compile_time = _time.perf_counter() - prep0
    vehicle = slot.decl.vehicle
    geometry = tracks.geometry(prefix)
    if start is not None:
        start(geometry)
    dt = float(model.opt.timestep)
    n_steps = max(1, int(round(scn.duration / dt)))
    stride = output_stride(DEFAULT_OUTPUT_RATE if scn.output.rate is None else scn.output.rate, dt)
    kept = []
    stats = ColumnStats()
    wall0 = _time.perf_counter()
    last_report = wall0
    n = 0
    while n <= n_steps:
        if stop is not None and stop.is_set():
            raise Stopped(f"{scn.path or scn.name}: stopped at t = {n * dt:.6g} s")
        n1 = min(n + CHUNK_ROWS, n_steps + 1)
        rows, bad, why = tracks.rollout_chunk(data, prefix, prof, n, n1, n_steps, 1, buf, 0)
        block = buf[:rows]
        if bad >= 0:
            raise DivergedError(f"{scn.path or scn.name}: stopped at t = {bad * dt:.6g} s (step {bad}): "
                                + _stop_reason(why, model, data, tracks, prefix))
        stats.update(names, block)
        step = np.arange(n, n + rows)
        out = block[(step % stride == 0) | (step == n_steps)]
        if sink is not None and len(out):
            sink(names, out)
        if keep:
            kept.append(out.copy())
        n = n1
        now = _time.perf_counter()
        if progress is not None and now - last_report > 0.1:
            progress(min(1.0, n / (n_steps + 1)))
            last_report = now
    wall = _time.perf_counter() - wall0
    if progress is not None:
        progress(1.0)
    columns = {}
    if keep:
        out = np.concatenate(kept) if kept else np.empty((0, len(names)))
        columns = {name: out[:, k].copy() for k, name in enumerate(names)}
    return RunResult(scenario=scn, columns=columns, wall_time=wall, vehicle=vehicle,
                     geometry=geometry, timestep=dt, steps=n_steps, stats=stats,
                     info={"v_eps": float(slot.par[P_VEPS])}, row_rate=1.0 / (stride * dt),
                     compile_time=compile_time)


def _stop_reason(why: int, model, data, tracks, prefix: str) -> str:
    """What stopped a run (``tracks.STOP_*``), the quantity and the likely cause, in a line or two."""
    from ..mj import tracks as mj_tracks
    from ..physics import layout, step

    slot = tracks.slots[prefix]
    diag = tracks.diagnostics(data, prefix)
    if why == mj_tracks.STOP_ROLLOVER:
        side = "right" if diag[layout.G_LIFT1] == slot.decl.vehicle.right.n else "left"
        return (f"the vehicle is rolling over: the {side} track has carried no load for "
                f"{step.ROLLOVER_TIME:g} s (MODEL.md section 8), which this planar model does not cover;\n"
                f"likely cause: a turn too sharp or too fast for the track width and CoG height")
    if why == mj_tracks.STOP_MUJOCO_WARNING:
        kinds = [k for k in range(len(data.warning)) if data.warning[k].number > 0]
        text = "; ".join(mujoco.mju_warningText(k, data.warning[k].lastinfo) for k in kinds) or "a warning"
        w = mujoco.mjtWarning
        if set(kinds) <= {int(w.mjWARN_CONTACTFULL), int(w.mjWARN_CNSTRFULL)}:
            cause = "more contacts than MuJoCo's buffers hold: give the scene more memory (<size memory=...>)"
        elif int(w.mjWARN_BADCTRL) in kinds:
            cause = "an input (ctrl) that is NaN, infinite or huge"
        else:
            cause = ("the simulation diverged (a time step too large for this vehicle, or an initial "
                     "state or input beyond physical ranges)")
        return f"MuJoCo warned: {text}\nlikely cause: {cause}"
    d = slot.decl
    vx, vy, om = (float(data.qvel[k]) for k in d.dof)
    qx, qy, qyaw = (float(data.qpos[k]) for k in d.qpos)
    if not all(math.isfinite(float(diag[k])) for k in (layout.G_VT1, layout.G_VT2)):
        return ("the track speeds are NaN or infinite;\nlikely cause: an input (ctrl of the track "
                "actuators) that is NaN or infinite")
    if not all(math.isfinite(float(diag[k])) for k in (layout.G_FX, layout.G_FY, layout.G_MZ)):
        what = "the track forces are NaN or infinite"
    elif not all(math.isfinite(v) for v in (vx, vy, om, qx, qy, qyaw)):
        what = "the hull state is NaN or infinite"
    elif math.hypot(vx, vy) > step.DIVERGED_SPEED:
        what = f"the hull speed is {math.hypot(vx, vy):.3g} m/s (> {step.DIVERGED_SPEED:g} m/s)"
    elif abs(om) > step.DIVERGED_YAW_RATE:
        what = f"the yaw rate is {om:.3g} rad/s (> {step.DIVERGED_YAW_RATE:g} rad/s)"
    else:
        what = f"the hull pose (x, y, yaw) = ({qx:.3g}, {qy:.3g}, {qyaw:.3g}) is beyond {step.DIVERGED_POSITION:g}"
    return (f"the simulation diverged: {what};\nlikely cause: a time step too large for this vehicle, "
            f"or an initial state or input beyond physical ranges")


def run_many(scenarios, threads: int | None = None, sinks=None, keeps=None, *, starts=None,
             notice=None) -> list:
    """Run independent scenarios in parallel, one MjData each, on ``threads`` threads (default:
    the machine's cores). The compiled loop releases the GIL, so the runs use every core; each
    result equals the one-by-one run exactly. Returns, in order, a RunResult or the exception
    (ScenarioError, DivergedError) that scenario raised. ``sinks``/``keeps``/``starts``: per
    scenario, as ``run_scenario``'s ``sink``/``keep``/``start``; ``notice`` as there.

    The calling thread waits interruptibly: on KeyboardInterrupt (or any exception raised in it
    by a signal handler) every run stops at its next chunk, and the exception is re-raised once
    the workers have returned (within one chunk's time).
    """
    import os
    from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait

    scenarios = list(scenarios)
    threads = max(1, min(len(scenarios), threads or os.cpu_count() or 1))
    sinks = [None] * len(scenarios) if sinks is None else list(sinks)
    keeps = [True] * len(scenarios) if keeps is None else list(keeps)
    starts = [None] * len(scenarios) if starts is None else list(starts)
    stop = threading.Event()

    def one(k):
        try:
            return run_scenario(scenarios[k], sink=sinks[k], keep=keeps[k], stop=stop,
                                start=starts[k], notice=notice)
        except (ScenarioError, DivergedError) as e:
            return e

    pool = ThreadPoolExecutor(max_workers=threads)
    futures = []
    try:
        futures = [pool.submit(one, k) for k in range(len(scenarios))]
        pending = set(futures)
        while pending:   # short waits, so that a signal handler runs in this thread promptly
            done, pending = wait(pending, timeout=0.1, return_when=FIRST_EXCEPTION)
            for f in done:
                if f.exception() is not None:
                    raise f.exception()
        return [f.result() for f in futures]
    finally:
        stop.set()   # after an exception, the runs still going stop at their next chunk
        pool.shutdown(wait=True, cancel_futures=True)


def run(scenario, progress=None) -> dict[str, np.ndarray]:
    """Run a scenario (a path to a TOML file, or a ``Scenario``) and return its output columns."""
    if not isinstance(scenario, Scenario):
        from .load import load_scenario
        scenario = load_scenario(scenario)
    return run_scenario(scenario, progress).columns
