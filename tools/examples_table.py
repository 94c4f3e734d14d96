"""The outcome table of the example manoeuvres, written into examples/README.md.

    python tools/examples_table.py            # run every examples/*.toml, rewrite the table
    python tools/examples_table.py --check    # exit 1 if the table in the README is out of date
    python tools/examples_table.py --print    # print the table, touch nothing

Every scenario runs twice, with each slip model of MODEL.md section 5 (``paper`` and
``material``): the scenario is loaded with ``load_scenario`` and its ``[model] slip`` replaced,
so everything else (vehicle, inputs, time step) is the file's. The Markdown table goes between
the lines ``<!-- table:start -->`` and ``<!-- table:end -->`` of examples/README.md; the rest of
the README is left as it is. Columns, per manoeuvre and slip model:

- final pose: x, y [m] of the CoG and yaw [deg] in the last row;
- steady yaw rate [deg/s]: the mean of omega over the last 10 % of the run;
- turn radius [m]: 1/|kappa| in the last row, or "—" when the path is straight there
  (|kappa| < 1e-3 1/m, a radius over 1 km, or the hull at rest, where kappa is reported as 0);
- peak side-slip |beta| [deg]: the largest |beta| while the CoG moves faster than 1 m/s ("—" if
  it never does). Below that beta = atan2(vy, vx) of a hull that is nearly still (a pivot turn,
  the start and stop of a noisy log) swings widely and says nothing about the manoeuvre;
- lift-offs: the largest number of road wheels off the ground at once (max over the run of
  liftoff_right + liftoff_left), and the share of the run's time with any wheel off.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
README = EXAMPLES / "README.md"
START = "<!-- table:start -->"
END = "<!-- table:end -->"
SLIPS = ("paper", "material")
ORDER = ("straight", "step_steer", "double_lane_change", "pivot_turn", "sudden_steer", "logged_steer", "ramp_climb", "kerb",
         "bumps", "park_grade")
"""Table order of the known examples; any other examples follow in name order."""

STRAIGHT_KAPPA = 1e-3      # 1/m: below this the final path counts as straight
MOVING_SPEED = 1.0         # m/s: side-slip is taken only while the CoG is faster than this
STEADY_SHARE = 0.10        # the steady yaw rate is the mean over this last share of the run
DASH = "—"

HEADER = ("manoeuvre", "slip", "x [m]", "y [m]", "yaw [deg]", "steady yaw rate [deg/s]",
          "turn radius [m]", "peak side-slip [deg]", "max lift-offs", "lift-off time")
# printed decimals of the numeric columns (the test compares at this precision)
DECIMALS = {"x [m]": 2, "y [m]": 2, "yaw [deg]": 1, "steady yaw rate [deg/s]": 2,
            "turn radius [m]": 2, "peak side-slip [deg]": 2}


def examples() -> list[Path]:
    """examples/*.toml in table order."""
    paths = {p.stem: p for p in EXAMPLES.glob("*.toml")}
    known = [paths.pop(n) for n in ORDER if n in paths]
    return known + [paths[n] for n in sorted(paths)]


def run_example(path: str | Path, slip: str) -> dict[str, np.ndarray]:
    """The output columns of one scenario file run with ``[model] slip = slip``."""
    from trackforce.scenario.load import load_scenario
    from trackforce.scenario.runner import run_scenario
    scn = load_scenario(path)
    scn = dataclasses.replace(scn, model=dataclasses.replace(scn.model, slip=slip))
    return run_scenario(scn).columns


def metrics(c: dict[str, np.ndarray]) -> dict[str, float | None]:
    """The table's quantities of one run (SI columns in; degrees out; None for "—")."""
    t = c["t"]
    duration = t[-1] - t[0]
    last = t >= t[-1] - STEADY_SHARE * duration
    kappa = float(c["kappa"][-1])
    moving = c["speed"] > MOVING_SPEED
    lifted = (c["liftoff_right"] + c["liftoff_left"])
    # row n holds what applies from t_n to t_n+1: weight each row by the interval after it
    dt = np.diff(t)
    share = float(np.sum(dt * (lifted[:-1] > 0)) / duration) if duration > 0 else 0.0
    return {
        "x": float(c["x"][-1]),
        "y": float(c["y"][-1]),
        "yaw": math.degrees(float(c["yaw"][-1])),
        "omega": math.degrees(float(np.mean(c["omega"][last]))),
        "radius": None if abs(kappa) < STRAIGHT_KAPPA else 1.0 / abs(kappa),
        "beta": math.degrees(float(np.max(np.abs(c["beta"][moving])))) if moving.any() else None,
        "liftoffs": int(round(float(np.max(lifted)))),
        "liftoff_share": share,
    }


def _num(value: float | None, decimals: int) -> str:
    if value is None:
        return DASH
    text = f"{value:.{decimals}f}"
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text   # no "-0.00"


def row(name: str, slip: str, m: dict) -> list[str]:
    d = DECIMALS
    return [f"`{name}`", slip,
            _num(m["x"], d["x [m]"]), _num(m["y"], d["y [m]"]), _num(m["yaw"], d["yaw [deg]"]),
            _num(m["omega"], d["steady yaw rate [deg/s]"]), _num(m["radius"], d["turn radius [m]"]),
            _num(m["beta"], d["peak side-slip [deg]"]), str(m["liftoffs"]),
            f"{100.0 * m['liftoff_share']:.1f} %"]


def markdown(rows: list[list[str]]) -> str:
    align = ["---", "---"] + ["---:"] * (len(HEADER) - 2)
    lines = ["| " + " | ".join(HEADER) + " |", "|" + "|".join(align) + "|"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)


def build_table(paths=None, slips=SLIPS, progress=None) -> str:
    rows = []
    for path in (examples() if paths is None else paths):
        for slip in slips:
            if progress:
                progress(f"{Path(path).stem} ({slip})")
            rows.append(row(Path(path).stem, slip, metrics(run_example(path, slip))))
    return markdown(rows)


def replace_table(text: str, table: str) -> str:
    """``text`` with everything between the markers replaced by ``table``."""
    i, j = text.find(START), text.find(END)
    if i < 0 or j < i:
        raise ValueError(f"{README}: needs the lines {START} and {END} (in this order)")
    return text[: i + len(START)] + "\n" + table + "\n" + text[j:]


def parse_table(text: str) -> dict[tuple[str, str], dict[str, str]]:
    """The README's table as {(manoeuvre, slip): {column header: cell text}}."""
    i, j = text.find(START), text.find(END)
    if i < 0 or j < i:
        raise ValueError(f"no table between {START} and {END}")
    lines = [ln.strip() for ln in text[i + len(START): j].strip().splitlines() if ln.strip()]
    split = lambda ln: [c.strip() for c in ln.strip("|").split(" | ")]  # noqa: E731
    header = split(lines[0])
    out = {}
    for ln in lines[2:]:
        cells = dict(zip(header, split(ln)))
        out[(cells["manoeuvre"].strip("`"), cells["slip"])] = cells
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--check", action="store_true", help="exit 1 if the README's table is out of date")
    g.add_argument("--print", action="store_true", help="print the table only")
    args = ap.parse_args(argv)
    table = build_table(progress=lambda s: print(f"running {s}", file=sys.stderr))
    if args.print:
        print(table)
        return 0
    old = README.read_text(encoding="utf-8")
    new = replace_table(old, table)
    if args.check:
        if new != old:
            print(f"{README} is out of date: run python tools/examples_table.py", file=sys.stderr)
            return 1
        print(f"{README}: the table is up to date")
        return 0
    if new != old:
        README.write_text(new, encoding="utf-8")
        print(f"wrote the table into {README}")
    else:
        print(f"{README}: the table was already up to date")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
