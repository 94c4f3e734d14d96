"""trackforce's 3-D hull and MuJoCo's surfacevel tank side by side, on the same manoeuvres (issue 24, item 8).

    python tools/surfacevel/compare.py             # the markdown table (1-2.5 minutes on a loaded 2-core machine)
    python tools/surfacevel/compare.py --json      # the same figures as JSON
    python tools/surfacevel/compare.py --short     # the main figures in 15 lines
    python tools/surfacevel/compare.py --from-json res.json --short    # an earlier --json run, formatted

Both vehicles run the examples' setups (rigs.py): the hull (the paper vehicle, ``[vehicle] body =
"3d"``, MODEL.md section 13) built by the scenario runner's ``prepare`` from the example's TOML,
the tank (peer.py) on the same ground at the same friction, each stepped one ``mj_step`` at a
time with its track speeds set before every step from the same profile (the tank through
``peer.set_speeds``, as ``peer.step_steer`` does). The tank settles ``peer.SETTLE_S`` at rest
first, as ``peer.load`` does; t = 0 is the end of that. The costs are ``trackforce bench``'s 3-D
cases (``trackforce.bench3d.makers``), medians of rounds in which each case runs beside its peer.

Angles are degrees, pitch positive nose up; creep is positive down the slope.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import math
import os
import statistics
import sys
import warnings
from pathlib import Path

import numpy as np


def _rigs():
    """rigs.py of this folder (tools/ is not a package); it loads peer.py."""
    spec = importlib.util.spec_from_file_location("surfacevel_rigs", Path(__file__).resolve().parent / "rigs.py")
    module = sys.modules[spec.name] = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


rigs = _rigs()
MU, G = rigs.MU, rigs.G
STEP_STEER_LATE = 8.0
"""[s]: the step steer's steady turn is taken over t > this."""
RAMP_DEG, RAMP_FOOT, RAMP_TOP = 15.0, 6.0, 6.0 + 2.0 / math.tan(math.radians(15.0))
"""examples/ground/ramp15.xml: its grade [deg], and where it starts and meets the plateau [m of world x]."""
TRACK_SPAN = (-1.52, 1.632)
"""[m] the tracks' contact span about the CoG (rearmost, foremost), tools/surfacevel/tank.xml."""
RAMP_SPEED = 3.0
RAMP_CLIMB = ((0.0, 1.0), (0.0, RAMP_SPEED))
"""Up the ramp at 3 m/s (examples/ramp_climb.toml's run-up, faster) and on to the plateau: 6 s."""
RAMP_STOP = ((0.0, 1.0, 3.0, 4.0), (0.0, RAMP_SPEED, RAMP_SPEED, 0.0))
"""The same run-up, the tracks stopping between 3 and 4 s with the whole vehicle on the slope."""
PARK_GRADES = (10.0, 20.0, 35.0, 45.0)
SETTLE, CREEP, LONG = 30.0, 60.0, 300.0
"""[s]: creep is measured over the CREEP after SETTLE from the release (or the tracks' stop); a
vehicle still moving faster than HOLD then is followed to LONG, and measured over its last CREEP."""
SLID_S = 10.0
"""[s]: how far a parked vehicle slid first is its largest displacement down the slope in this time."""
HOLD = 10.0 / 60.0
"""[mm/s]: MODEL.md section 13's bound for holding, 1 cm per minute."""
SLIDE = (1.0, 5.0)
"""[s]: the window of a slide (steeper than atan mu) over which its acceleration is fitted."""
BUMPS_SPEED, BUMPS_X, BUMPS_S = 3.0, -25.0, 10.0
"""[m/s], [m], [s]: over the bumps as examples/bumps.toml and bench3d (start, run length)."""
KERB = ((0.0, 1.0), (0.0, 2.0))
"""examples/kerb.toml's profile: 2 m/s after a 1 s run-up, 14 s."""
KERB_EDGES, KERB_S = (8.0, 14.0), 14.0


def _vehicles(example: str, ground: dict | None = None, x: float = 0.0, vx: float = 0.0, **tables):
    """(name, maker) of both vehicles on the same ground: the hull from ``example``'s TOML."""
    if ground is not None:
        tables["ground"] = ground
    return (("hull", lambda: rigs.hull(example, **tables)), ("tank", lambda: rigs.tank(ground, x, vx)))


def step_steer(duration: float = 12.0, late: float = STEP_STEER_LATE) -> dict:
    """The paper's step steer on flat ground (examples/step_steer.toml's profile) for both, and
    trackforce's planar hull (the scenario runner): yaw rates [deg/s] over t > ``late``, their
    mean, min and max, and the yaw [deg] at the end."""
    from trackforce.scenario.load import parse_scenario
    from trackforce.scenario.runner import run_scenario

    toml, path = rigs.example_toml("step_steer", run={"duration": duration})
    profile = tuple(tuple(toml["input"][k]) for k in ("time", "right", "left"))
    runs = {name: rigs.run(make(), profile, duration, every=1) for name, make in _vehicles("step_steer", run=toml["run"])}
    cols = run_scenario(parse_scenario(toml, path)).columns
    runs["planar"] = {"t": cols["t"], "omega": cols["omega"], "yaw": cols["yaw"]}
    out = {}
    for name, r in runs.items():
        w = np.degrees(r["omega"][r["t"] > late])
        out[name] = dict(mean=float(w.mean()), min=float(w.min()), max=float(w.max()), yaw=math.degrees(r["yaw"][-1]))
    return out


def ramp() -> dict:
    """Up examples/ground/ramp15.xml at 3 m/s (speed along it and pitch while the whole track span
    is on it), and stopped on it (where, and its creep after SETTLE)."""
    up = math.radians(RAMP_DEG)
    downhill = -np.array([math.cos(up), 0.0, math.sin(up)])
    out = {}
    for name, make in _vehicles("ramp_climb", {"mjcf": "ground/ramp15.xml"}):
        r = rigs.run(make(), RAMP_CLIMB, 6.0)
        x = r["pos"][:, 0]
        on = (x + TRACK_SPAN[0] * math.cos(up) > RAMP_FOOT) & (x + TRACK_SPAN[1] * math.cos(up) < RAMP_TOP)
        speed, pitch = r["vel"][on, 0], np.degrees(r["pitch"][on])
        stop = rigs.run(make(), RAMP_STOP, RAMP_STOP[0][-1] + SETTLE + CREEP, every=100)
        t_stop = RAMP_STOP[0][-1]
        out[name] = dict(speed=float(speed.mean()), speed_min=float(speed.min()), speed_max=float(speed.max()),
                         pitch=float(pitch.mean()), on_s=float(np.ptp(r["t"][on])),
                         x_stop=float(stop["pos"][-1, 0]),
                         creep=rigs.creep(stop, downhill, (t_stop + SETTLE, t_stop + SETTLE + CREEP)))
    return out


def park(grade: float) -> dict:
    """Parked with tracks at zero on a tilted plane of ``grade`` [deg] for both: the creep [mm/s]
    after SETTLE (followed to LONG while above HOLD), how far it slid first and where it ends
    [mm down the slope from where it was released]; beyond
    atan mu, the acceleration down the slope [m/s^2] over SLIDE."""
    from trackforce.mj.ground import slope_frame

    downhill = -slope_frame(grade, 0.0)[:, 0]
    sliding = math.tan(math.radians(grade)) > MU
    out = {}
    for name, make in _vehicles("park_grade", {"grade_deg": grade}):
        rig = make()
        if sliding:
            r = rigs.run(rig, ((0.0,), (0.0,)), SLIDE[1])
            out[name] = dict(accel=rigs.acceleration(r, downhill, SLIDE), pitch=float(np.degrees(r["pitch"][-1])))
            continue
        r = rigs.run(rig, ((0.0,), (0.0,)), SETTLE + CREEP, every=100)
        window = (SETTLE, SETTLE + CREEP)
        rate = rigs.creep(r, downhill, window)
        if abs(rate) > HOLD:
            r = rigs.run(rig, ((0.0,), (0.0,)), LONG - SETTLE - CREEP, every=100, into=r)
            window = (LONG - CREEP, LONG)
        first = r["t"] <= SLID_S
        s = (r["pos"][first] - r["pos"][0]) @ downhill
        out[name] = dict(creep=rate, late=rigs.creep(r, downhill, window), window=window, slid=float(1e3 * s.max()),
                         end=float(1e3 * (r["pos"][-1] - r["pos"][0]) @ downhill), end_t=float(r["t"][-1]),
                         pitch=float(np.degrees(r["pitch"][-1])))
    out["coulomb"] = G * (math.sin(math.radians(grade)) - MU * math.cos(math.radians(grade)))
    return out


def bumps() -> dict:
    """Straight at 3 m/s over ``mj.ground.bumps`` (+-0.1 m, 1 m; bench3d's), and the peaks over
    examples/ground/bumps.xml (the same surface in an 8-bit PNG: 0.8 mm steps), after 1 s: the
    forward speed [m/s], the total normal force over m g, contacts per step."""
    out = {}
    for name, make in (("hull", rigs.hull_on_bumps), ("tank", lambda: rigs.tank({"bumps": True}, BUMPS_X, BUMPS_SPEED)),
                       ("hull_png", lambda: rigs.hull("bumps")),
                       ("tank_png", lambda: rigs.tank({"mjcf": "ground/bumps.xml"}, BUMPS_X, BUMPS_SPEED))):
        with _quiet():
            rig = make()
        r = rigs.run(rig, ((0.0,), (BUMPS_SPEED,)), BUMPS_S, forces=True)
        late, step = r["t"] > 1.0, r["t_step"] > 1.0
        fn = r["fn"][step] / rig.weight
        out[name] = dict(speed=float(r["vel"][late, 0].mean()), speed_min=float(r["vel"][late, 0].min()),
                         fn_mean=float(fn.mean()), fn_peak=float(fn.max()), fn_p99=float(np.percentile(fn, 99)),
                         ncon=float(r["ncon"][step].mean()), ncon_max=int(r["ncon"][step].max()),
                         yaw=float(np.degrees(r["yaw"][-1])))
    return out


def kerb() -> dict:
    """examples/kerb.toml: at 2 m/s at the 0.2 m kerb of examples/ground/kerb.xml (x = 8 ... 14 m):
    over it and down again, or stopped at its face; the largest pitch [deg]."""
    out = {}
    for name, make in _vehicles("kerb", {"mjcf": "ground/kerb.xml"}):
        r = rigs.run(make(), KERB, KERB_S)
        x = r["pos"][:, 0]
        out[name] = dict(crosses=bool(x[-1] + TRACK_SPAN[0] > KERB_EDGES[1]), x=float(x[-1]),
                         z_max=float(r["pos"][:, 2].max() - r["pos"][0, 2]), pitch_max=float(np.degrees(np.abs(r["pitch"]).max())))
    return out


@contextlib.contextmanager
def _quiet():
    """Without MuJoCo's note on bench3d's attachment of its ground with an empty prefix."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*empty prefix")
        yield


def cost(steps: int = 2000, repeats: int = 5) -> dict:
    """µs per ``mj_step`` of ``trackforce bench``'s 3-D cases (bench3d.makers): medians of
    ``repeats`` rounds of ``steps`` steps, each case beside its peer, and the medians of the
    per-round ratios (issue 24's goals: <= 1.5 flat, <= 1.2 on the bumps)."""
    from trackforce import bench3d

    with _quiet():
        cases = {k: make() for k, make in bench3d.makers().items()}
    samples = {k: [] for k in cases}
    for _ in range(repeats):
        for k, case in cases.items():
            samples[k].append(case.us(steps))
    out = {k: statistics.median(v) for k, v in samples.items()}
    for name, (a, b) in bench3d.RATIOS.items():
        out[name] = statistics.median(x / y for x, y in zip(samples[a], samples[b]))
    return out


def measure(repeats: int = 5) -> dict:
    """Every figure of the table, as a dict (JSON-ready)."""
    return {"step_steer": step_steer(), "ramp": ramp(), "park": {f"{g:g}": park(g) for g in PARK_GRADES},
            "bumps": bumps(), "kerb": kerb(), "cost": cost(repeats=repeats),
            "load_average": os.getloadavg()[0], "cores": os.cpu_count()}


def _span(lo: float, hi: float, fmt: str = ".1f") -> str:
    return f"{lo:{fmt}} … {hi:{fmt}}"


def _mm(v: float) -> str:
    """A creep [mm/s] to 3 decimals, without a sign on zero."""
    return f"{round(v, 3) + 0.0:.3f}"


def _park_row(grade: str, p: dict) -> tuple:
    h, t = p["hull"], p["tank"]
    if "accel" in h:
        return (f"{grade}° (beyond atan {MU:g} = {math.degrees(math.atan(MU)):.0f}°): acceleration down it over "
                f"{SLIDE[0]:g}–{SLIDE[1]:g} s, m/s²", f"{h['accel']:.2f}", f"{t['accel']:.2f}",
                f"g (sin θ − μ cos θ) = {p['coulomb']:.3f}; the hull slides nose up {h['pitch']:.0f}°")
    cells = [_mm(v["creep"]) + (f" ({_mm(v['late'])})" if v["window"][0] != SETTLE else "") for v in (h, t)]
    return (f"{grade}°: creep over {SETTLE:g}–{SETTLE + CREEP:g} s, mm/s", *cells,
            f"slid in the first {SLID_S:g} s: {h['slid']:.0f} mm (hull), {t['slid']:.0f} mm (tank); "
            f"the hull ends {h['end']:.0f} mm down at {h['end_t']:g} s")


def table(res: dict) -> str:
    """The markdown table of ``measure``'s figures."""
    s, r, b, k, c = (res[key] for key in ("step_steer", "ramp", "bumps", "kerb", "cost"))
    stop = RAMP_STOP[0][-1]
    rows = [("**Step steer** on flat ground (examples/step_steer.toml)",),
            (f"yaw rate, mean over t > {STEP_STEER_LATE:g} s, °/s", f"{s['hull']['mean']:.1f}", f"{s['tank']['mean']:.1f}",
             f"trackforce planar (the paper's model): {s['planar']['mean']:.1f}"),
            (f"yaw rate, min … max over t > {STEP_STEER_LATE:g} s, °/s", _span(s["hull"]["min"], s["hull"]["max"]),
             _span(s["tank"]["min"], s["tank"]["max"]), f"planar: {_span(s['planar']['min'], s['planar']['max'])}"),
            ("yaw at 12 s, °", f"{s['hull']['yaw']:.1f}", f"{s['tank']['yaw']:.1f}", f"planar: {s['planar']['yaw']:.1f}"),
            (f"**{RAMP_DEG:g}° ramp at {RAMP_SPEED:g} m/s** (examples/ground/ramp15.xml)",),
            ("speed along the ramp, whole track span on it: mean (min … max), m/s",
             *(f"{r[n]['speed']:.2f} ({_span(r[n]['speed_min'], r[n]['speed_max'], '.2f')})" for n in ("hull", "tank")),
             f"over {r['hull']['on_s']:.1f} s (hull), {r['tank']['on_s']:.1f} s (tank)"),
            ("pitch on the ramp, mean, °", f"{r['hull']['pitch']:.1f}", f"{r['tank']['pitch']:.1f}",
             "the hull squats on its rear springs"),
            (f"tracks stopped on it ({RAMP_STOP[0][-2]:g}–{stop:g} s): creep over {stop + SETTLE:g}–{stop + SETTLE + CREEP:g} s, mm/s",
             _mm(r["hull"]["creep"]), _mm(r["tank"]["creep"]),
             f"both stop with the whole span on the ramp, CoG at x = {r['hull']['x_stop']:.2f} m (hull), "
             f"{r['tank']['x_stop']:.2f} m (tank)"),
            ("**Parked, tracks at zero**, on a tilted plane (examples/park_grade.toml)",)]
    rows += [_park_row(grade, p) for grade, p in res["park"].items()]
    rows += [(f"**±0.1 m bumps at {BUMPS_SPEED:g} m/s** (mj.ground.bumps, 1 m, as bench3d), after 1 s",),
             ("forward speed, mean (min), m/s", *(f"{b[n]['speed']:.2f} ({b[n]['speed_min']:.2f})" for n in ("hull", "tank")),
              f"yaw after {BUMPS_S:g} s: {b['hull']['yaw']:.1f}° (hull), {b['tank']['yaw']:.1f}° (tank)"),
             ("total normal force / m g: mean, peak", *(f"{b[n]['fn_mean']:.3f}, {b[n]['fn_peak']:.2f}" for n in ("hull", "tank")),
              "every contact's normal force, every step; contact normals tilt on the bumps' flanks"),
             ("contacts per step, mean (max)", *(f"{b[n]['ncon']:.1f} ({b[n]['ncon_max']})" for n in ("hull", "tank")), ""),
             ("the same on examples/ground/bumps.xml (8-bit PNG): normal force / m g, mean, peak",
              *(f"{b[n]['fn_mean']:.3f}, {b[n]['fn_peak']:.1f}" for n in ("hull_png", "tank_png")),
              f"the same surface in 0.8 mm steps; 99th percentile {b['hull_png']['fn_p99']:.2f} (hull), "
              f"{b['tank_png']['fn_p99']:.2f} (tank)"),
             ("**0.2 m kerb at 2 m/s** (examples/kerb.toml)",),
             ("crosses it", *(f"yes: x = {k[n]['x']:.1f} m at {KERB_S:g} s, pitch up to {k[n]['pitch_max']:.1f}°" if k[n]["crosses"]
                              else f"no: stopped at its face, x = {k[n]['x']:.2f} m" for n in ("hull", "tank")),
              "the tank's box has a vertical front face and no approach angle"),
             (f"**Cost**, µs per mj_step (median of rounds of 2000 steps; a loaded {res['cores']}-core machine, "
              f"load average {res['load_average']:.1f})",),
             ("flat, turning at (5.0, 5.5) m/s", f"{c['plugin3d_nstep_us']:.1f}", f"{c['surfacevel_nstep_us']:.1f}",
              f"ratio {c['plugin3d_over_surfacevel']:.2f} (goal ≤ 1.5)"),
             ("bumps at 3 m/s", f"{c['plugin3d_hfield_nstep_us']:.1f}", f"{c['surfacevel_hfield_nstep_us']:.1f}",
              f"ratio {c['plugin3d_over_surfacevel_hfield']:.2f} (goal ≤ 1.2)")]
    lines = ["| | trackforce 3-D hull | surfacevel tank | notes |", "|---|---:|---:|---|"]
    lines += ["| " + " | ".join(row if len(row) > 1 else (row[0], "", "", "")) + " |" for row in rows]
    return "\n".join(lines + [""] + [f"* {note}" for note in NOTES])


def short_table(res: dict) -> str:
    """The table's main figures in 15 lines (for the project's README)."""
    s, r, p, b, k, c = (res[key] for key in ("step_steer", "ramp", "park", "bumps", "kerb", "cost"))
    held = [g for g in p if "creep" in p[g]["hull"]]
    steep = next(g for g in p if "accel" in p[g]["hull"])

    def parks(n):
        return ", ".join(_mm(p[g][n]["creep"]) + (f" ({_mm(p[g][n]['late'])} at {LONG - CREEP:g}–{LONG:g} s)"
                                                   if n == "hull" and p[g][n]["window"][0] != SETTLE else "") for g in held)
    rows = [(f"step steer, yaw rate over t > {STEP_STEER_LATE:g} s: mean (min … max), °/s "
             f"(trackforce planar: {s['planar']['mean']:.1f})",
             *(f"{s[n]['mean']:.1f} ({_span(s[n]['min'], s[n]['max'])})" for n in ("hull", "tank"))),
            (f"step steer, yaw at 12 s, ° (planar: {s['planar']['yaw']:.1f})", *(f"{s[n]['yaw']:.1f}" for n in ("hull", "tank"))),
            (f"{RAMP_DEG:g}° ramp at {RAMP_SPEED:g} m/s: speed along it, m/s; pitch, °",
             *(f"{r[n]['speed']:.2f}; {r[n]['pitch']:.1f}" for n in ("hull", "tank"))),
            (f"stopped on the {RAMP_DEG:g}° ramp: creep, mm/s", _mm(r["hull"]["creep"]), _mm(r["tank"]["creep"])),
            (f"parked on {', '.join(g + '°' for g in held)}: creep over {SETTLE:g}–{SETTLE + CREEP:g} s, mm/s", parks("hull"), parks("tank")),
            (f"parked on {steep}°: slides at, m/s² (g (sin θ − μ cos θ) = {p[steep]['coulomb']:.3f})",
             f"{p[steep]['hull']['accel']:.2f}", f"{p[steep]['tank']['accel']:.2f}"),
            (f"±0.1 m bumps at {BUMPS_SPEED:g} m/s: forward speed, m/s", *(f"{b[n]['speed']:.2f}" for n in ("hull", "tank"))),
            ("bumps: total normal force / m g, mean, peak", *(f"{b[n]['fn_mean']:.3f}, {b[n]['fn_peak']:.2f}" for n in ("hull", "tank"))),
            ("bumps: contacts per step, mean", *(f"{b[n]['ncon']:.1f}" for n in ("hull", "tank"))),
            ("examples/ground/bumps.xml (8-bit PNG): peak normal force / m g",
             *(f"{b[n]['fn_peak']:.1f}" for n in ("hull_png", "tank_png"))),
            ("0.2 m kerb at 2 m/s", *("crosses" if k[n]["crosses"] else "stops at its face" for n in ("hull", "tank"))),
            ("µs per step, flat (loaded machine)", f"{c['plugin3d_nstep_us']:.1f}", f"{c['surfacevel_nstep_us']:.1f}"),
            ("µs per step, bumps (loaded machine)", f"{c['plugin3d_hfield_nstep_us']:.0f}", f"{c['surfacevel_hfield_nstep_us']:.0f}")]
    lines = ["| | trackforce 3-D hull | surfacevel tank |", "|---|---:|---:|"]
    return "\n".join(lines + ["| " + " | ".join(row) + " |" for row in rows])


NOTES = (
    "Both vehicles: 13 200 kg, μ = 0.9, dt = 1 ms (Euler), the same track-speed profile set before every step; the "
    "hull's track speeds are imposed (kinematic drivetrain), the tank's are its boxes' `geom_surfacevel`: neither "
    "has a motor or a torque limit. Every ground geom of the tank's scene has friction 0.9 (MuJoCo takes the larger of "
    "two geoms' friction, and the examples' ground files leave theirs at MuJoCo's 1). The tank settles 0.5 s at rest first (`peer.load`); the hull starts placed on the "
    "ground at rest (the scenario runner's placement). On the grades both are released with no slip history.",
    f"Parks: in brackets, the creep over {LONG - CREEP:g}–{LONG:g} s of a vehicle still moving more than 1 cm/min "
    f"at {SETTLE + CREEP:g} s; positive is down the slope.",
    "Bumps: the hull as `trackforce bench` builds it (`bench3d.hull3d`: set down with its wheels level with the bump "
    f"crests at x = {BUMPS_X:g} m, at {BUMPS_SPEED:g} m/s), the tank at the same x and speed after settling there; the "
    "tank has no suspension, so its boxes ride the bump tops.",
)
"""What the table's figures mean, printed under it."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print the figures as JSON instead of the table")
    ap.add_argument("--short", action="store_true", help="the main figures only, in 15 lines")
    ap.add_argument("--from-json", metavar="FILE", help="format the figures of an earlier --json run instead of measuring")
    ap.add_argument("--repeats", type=int, default=5, help="rounds of the cost figures (default 5)")
    a = ap.parse_args()
    if a.from_json:
        with open(a.from_json, encoding="utf-8") as f:
            res = json.load(f)
    else:
        res = measure(a.repeats)
    print(json.dumps(res, indent=1) if a.json else short_table(res) if a.short else table(res))


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent.parent))
    main()
