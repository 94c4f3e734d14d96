"""Running a scenario: build the model, set the initial state, step, collect the outputs.

The scenario's overrides edit the vehicle's MJCF (an ``MjSpec``) before it is compiled, so the
compiled model stays the single source of truth; the vehicle gets the engine plugin
(``mj.plugin.attach``) with the scenario's model options, and the run steps with MuJoCo's own
loop (``mj.stepping.Stepping``: ``mujoco.rollout``), a chunk of rows at a time.
"""

from __future__ import annotations

import math
import threading
import time as _time
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np

from ..mj import declare, mujoco_warnings, plugin
from ..mj.declare import DeclarationError
from ..mj.geometry import Geometry, vehicle_geometry
from ..mj.plugin import layout as plugin_layout
from ..mj.scene import set_drivetrain
from ..mj.stepping import STOP_MUJOCO_WARNING, STOP_ROLLOVER, Stepping
from ..mj.vehicles import builtin_names, scene_path
from ..physics.params import Vehicle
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
    prefixes = _vehicle_prefixes(spec)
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
        given = {"sprocket_inertia": vs.sprocket_inertia, "servo_gain": vs.servo_gain,
                 "torque_limit": vs.torque_limit}   # the rest: set_drivetrain's defaults
        set_drivetrain(spec, p, vs.drivetrain, **{k: v for k, v in given.items() if v is not None})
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


class Prepared(NamedTuple):
    """A scenario's compiled model and its MjData at the initial state (nothing stepped)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    decl: declare.Declared
    columns: list[str]
    """The output columns (SCENARIO.md), in the rows' order."""


def prepare(scn: Scenario) -> Prepared:
    """The scenario's model with the vehicle's engine plugin, and its data at the initial state."""
    from .load import check_expect_columns, check_timestep

    spec = build_spec(scn)
    # The step may be the vehicle model's: bound the run length and the history at it before
    # anything is allocated for them.
    check_timestep(scn, float(spec.option.timestep))
    prefix = _vehicle_prefixes(spec)[0]
    m = scn.model
    if spec.numeric(prefix + plugin_layout.PAR_SUFFIX) is not None:
        plugin.detach(spec, prefix)           # a saved scene with the plugin: the scenario's options win
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")   # attach packs once to size the state; the run's packing warns
            plugin.attach(spec, prefix, history=m.history, slip=m.slip, slip_speed_eps=m.slip_speed_eps,
                          load_iterations=m.load_iterations)
        model = spec.compile()
    except (DeclarationError, ValueError) as e:
        raise _err(scn, "vehicle.model", _mujoco_message(e)) from None
    data = mujoco.MjData(model)               # the plugin packs the parameters here (warnings: v_eps)
    failed = plugin.packing_error(model, prefix)
    if failed:
        raise _err(scn, "vehicle.model", failed)
    decl = declare.read_vehicle(model, prefix)
    columns = plugin.output_columns(model, prefix)[:-1]
    check_expect_columns(scn, columns)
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
    return Prepared(model, data, decl, columns)


def _vehicle_prefixes(spec: mujoco.MjSpec) -> list[str]:
    return [n.name[: -len(declare.MARKER)] for n in spec.numerics if n.name.endswith(declare.MARKER)]


def run_scenario(scn: Scenario, progress=None, sink=None, keep: bool = True, *, stop=None,
                 start=None, notice=None) -> RunResult:
    """Run a scenario headless.

    Every step goes into ``RunResult.stats`` (what [expect] checks); the output rows, every
    ``output_stride``-th step and the last, go to ``sink`` and ``columns``. The vehicle's engine
    plugin applies the track forces inside MuJoCo's own steps (``mj.stepping``: ``mujoco.rollout``
    a chunk of steps at a time, the rows from the plugin's sensor).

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
        model, data, decl, names = prepare(scn)
        prof = _track_speeds(scn, scn.input, decl.vehicle.sprocket_radius)
        stepping = Stepping(model, data, decl.prefix, prof, CHUNK_ROWS)
    finally:
        if timer is not None:
            timer.cancel()
    compile_time = _time.perf_counter() - prep0
    geometry = vehicle_geometry(model, decl)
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
        if n < n_steps:
            block, bad = stepping.advance(min(CHUNK_ROWS, n_steps - n))
        else:
            block, bad = stepping.final_row()      # the last row: the state after the last step
        if bad >= 0:
            raise DivergedError(f"{scn.path or scn.name}: stopped at t = {(n + bad) * dt:.6g} s (step {n + bad}): "
                                + _stop_reason(stepping, data, names, block, bad))
        rows = len(block)
        stats.update(names, block)
        step = np.arange(n, n + rows)
        out = block[(step % stride == 0) | (step == n_steps)]
        if sink is not None and len(out):
            sink(names, out)
        if keep:
            kept.append(out.copy())
        n += rows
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
    return RunResult(scenario=scn, columns=columns, wall_time=wall, vehicle=decl.vehicle,
                     geometry=geometry, timestep=dt, steps=n_steps, stats=stats,
                     info={"v_eps": plugin.slip_speed_eps(model, decl.prefix)}, row_rate=1.0 / (stride * dt),
                     compile_time=compile_time)


def _stop_reason(stepping: Stepping, data, names: list[str], block: np.ndarray, bad: int) -> str:
    """What stopped a run (``Stepping.stopped``), the quantity and the likely cause, in a line or two."""
    from ..physics import step

    if stepping.stopped == STOP_MUJOCO_WARNING:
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
    # The row of the step that stopped (the rows handed back end before it).
    row = dict(zip(names, stepping.stopped_row(bad).tolist()))
    if stepping.stopped == STOP_ROLLOVER:
        side = "right" if row["liftoff_right"] == stepping.decl.vehicle.right.n else "left"
        return (f"the vehicle is rolling over: the {side} track has carried no load for "
                f"{step.ROLLOVER_TIME:g} s (MODEL.md section 8), which this planar model does not cover;\n"
                f"likely cause: a turn too sharp or too fast for the track width and CoG height")
    vx, vy, om = row["vx"], row["vy"], row["omega"]
    qx, qy, qyaw = row["x"], row["y"], row["yaw"]
    if not all(math.isfinite(row[k]) for k in ("vt_right", "vt_left")):
        return ("the track speeds are NaN or infinite;\nlikely cause: an input (ctrl of the track "
                "actuators) that is NaN or infinite")
    if not all(math.isfinite(v) for v in (vx, vy, om, qx, qy, qyaw)):
        what = "the hull state is NaN or infinite"
    elif not all(math.isfinite(row[k]) for k in ("force_right", "force_left", "ax", "ay", "omega_dot")):
        what = "the track forces are NaN or infinite"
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
