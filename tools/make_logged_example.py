"""Write examples/logged_steer_speeds.csv: a synthetic "recorded" sprocket-speed log.

    python tools/make_logged_example.py [--out examples/logged_steer_speeds.csv]

The paper's measured sprocket logs are not published, so examples/logged_steer.toml is driven
by this stand-in: a log shaped like a field test's, made deterministically so that the file
(and the scenario's [expect] table) never changes when it is regenerated.

The log, at 100 Hz for 20 s, header ``time,right,left``, sprocket speeds in rpm:

- 0-0.5 s at rest; 0.5-4.5 s a smooth (half-cosine) run-up of both sprockets to 212.2 rpm
  (20 km/h with the paper's 0.25 m sprocket radius);
- 7-10 s a steer to the left: the right sprocket faster, by a raised-cosine pulse of 40 rpm
  peak (each sprocket +-20 rpm about the mean);
- 11.5-15.5 s a longer steer to the right: the left sprocket faster, 60 rpm peak;
- 16.5-19.5 s a smooth run-down to rest, 19.5-20 s at rest.

Measurement effects on top of this ideal signal: independent Gaussian noise of 0.8 rpm standard
deviation on each sprocket (numpy's PCG64 generator, seed 20160912, the conference's first
day), the encoder's dead band (a reading below 0.5 rpm of the ideal signal is logged as 0, so the
vehicle stands still while it is at rest) and the logger's resolution of 0.01 rpm.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

RATE = 100.0           # Hz
DURATION = 20.0        # s
CRUISE_RPM = 212.2     # 20 km/h at r_s = 0.25 m: 5.556 / 0.25 * 60 / (2 pi)
NOISE_RPM = 0.8
DEAD_BAND_RPM = 0.5
SEED = 20160912

HERE = Path(__file__).resolve().parent
DEFAULT_OUT = HERE.parent / "examples" / "logged_steer_speeds.csv"


def _ramp(t, t0, t1):
    """0 before t0, 1 after t1, a half-cosine in between."""
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * s)


def _pulse(t, t0, t1):
    """A raised-cosine pulse: 0 outside [t0, t1], 1 at its middle."""
    s = (t - t0) / (t1 - t0)
    return np.where((s > 0.0) & (s < 1.0), 0.5 - 0.5 * np.cos(2.0 * np.pi * s), 0.0)


def ideal(t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The noise-free sprocket speeds [rpm], right and left."""
    mean = CRUISE_RPM * (_ramp(t, 0.5, 4.5) - _ramp(t, 16.5, 19.5))
    # half the right-minus-left difference: > 0 turns left (counter-clockwise)
    half_diff = 20.0 * _pulse(t, 7.0, 10.0) - 30.0 * _pulse(t, 11.5, 15.5)
    return mean + half_diff, mean - half_diff


def make(seed: int = SEED) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n = int(round(DURATION * RATE))
    t = np.arange(n + 1) / RATE
    right, left = ideal(t)
    rng = np.random.Generator(np.random.PCG64(seed))
    noise = rng.normal(0.0, NOISE_RPM, size=(2, t.size))
    logged = []
    for clean, e in zip((right, left), noise):
        v = np.where(np.abs(clean) < DEAD_BAND_RPM, 0.0, clean + e)
        logged.append(np.round(v, 2) + 0.0)   # + 0.0: no "-0.00"
    return t, logged[0], logged[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    args = ap.parse_args(argv)
    t, right, left = make()
    lines = ["time,right,left"]
    lines += [f"{ti:.2f},{r:.2f},{l:.2f}" for ti, r, l in zip(t, right, left)]
    text = "\n".join(lines) + "\n"
    args.out.write_text(text)
    print(f"wrote {args.out} ({t.size} rows)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
