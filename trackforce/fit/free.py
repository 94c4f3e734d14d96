"""The fitted parameters (``--free``) and the measurement noise per column (``--sigma``).

A free parameter is any scalar scenario key (``terrain.friction``, ``vehicle.mass``,
``initial.vx`` ...) or ``time_offset``, the delay of the log behind the inputs [s]. Its bounds
are the key's physical range in the loader's table ``scenario.load.BOUNDS`` (a missing floor is
0: the loader refuses negative values of those keys), or given as ``key=low:high``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..scenario.load import BOUNDS
from .errors import FitError

TIME_OFFSET = "time_offset"
"""The pseudo-key of the log's delay [s]: the log's time t is the run's time t + time_offset."""
TIME_OFFSET_RANGE = (-1.0, 1.0)
"""s: default bounds of ``time_offset``; a logger a second out of step is a setup problem."""

DEFAULT_SIGMA = {
    **dict.fromkeys(("x", "y", "sensor_x", "sensor_y"), 0.02),   # m: RTK GNSS
    "yaw": math.radians(0.2),                                    # rad: a dual-antenna heading
    **dict.fromkeys(("vx", "vy", "speed"), 0.05),                # m/s: Doppler or wheel speed
    "omega": math.radians(0.3),                                  # rad/s: a MEMS gyro
}
"""Measurement noise [SI] of the usual vehicle sensors, used for a column ``--sigma`` omits."""


@dataclass(frozen=True)
class FreeParameter:
    """A fitted key with its bounds low < value < high (scenario units, e.g. m for
    ``terrain.shear_modulus``)."""

    key: str
    low: float
    high: float

    @property
    def simulated(self) -> bool:
        """True when the key changes the run (False for ``time_offset``: only the comparison)."""
        return self.key != TIME_OFFSET


def parse_free(items: list[str]) -> list[FreeParameter]:
    """``["terrain.friction", "terrain.shear_modulus=0.01:0.2"]`` -> FreeParameters (also
    accepts one comma-separated string)."""
    if isinstance(items, str):
        items = [items]
    words = [w.strip() for item in items for w in item.split(",") if w.strip()]
    if not words:
        raise FitError("--free: name at least one scenario key to fit, e.g. terrain.friction")
    out = [_free_one(w) for w in words]
    keys = [p.key for p in out]
    for k in keys:
        if keys.count(k) > 1:
            raise FitError(f"--free: {k} is named twice")
    return out


def _free_one(word: str) -> FreeParameter:
    key, sep, rng = word.partition("=")
    key = key.strip()
    if sep:
        low, colon, high = rng.partition(":")
        try:
            lo, hi = float(low), float(high)
        except ValueError:
            raise FitError(f"--free: {word!r}: bounds are written key=low:high, e.g. "
                           f"terrain.friction=0.3:1.2") from None
        if not colon or not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
            raise FitError(f"--free: {word!r}: needs finite low < high, e.g. terrain.friction=0.3:1.2")
        return FreeParameter(key, lo, hi)
    if key == TIME_OFFSET:
        return FreeParameter(key, *TIME_OFFSET_RANGE)
    bound = BOUNDS.get(key)
    if bound is None or bound.high is None:
        raise FitError(f"--free: {key}: no physical range is known for this key; give one as "
                       f"{key}=low:high")
    return FreeParameter(key, 0.0 if bound.low is None else float(bound.low), float(bound.high))


def parse_sigma(items: list[str] | str | dict | None, columns: list[str]) -> dict[str, float]:
    """The noise [SI] of each measured column: ``--sigma sensor_x=0.02,yaw=0.003`` (or a dict),
    DEFAULT_SIGMA for the rest. A measured column with neither raises FitError."""
    given: dict[str, float] = {}
    if isinstance(items, dict):
        given = {k: float(v) for k, v in items.items()}
    elif items:
        for item in [items] if isinstance(items, str) else items:
            for word in (w.strip() for w in item.split(",") if w.strip()):
                name, sep, value = word.partition("=")
                try:
                    given[name.strip()] = float(value) if sep else math.nan
                except ValueError:
                    given[name.strip()] = math.nan
                if not given[name.strip()] > 0.0 or not math.isfinite(given[name.strip()]):
                    raise FitError(f"--sigma: {word!r}: write column=noise with noise > 0 in SI "
                                   f"units, e.g. yaw=0.0035")
    for name in given:
        if name not in columns:
            raise FitError(f"--sigma: {name!r} is not a column of the measured log "
                           f"({', '.join(columns)})")
    out = {}
    for c in columns:
        s = given.get(c, DEFAULT_SIGMA.get(c))
        if s is None:
            raise FitError(f"--sigma: the measured column {c!r} has no default noise; give it, "
                           f"e.g. --sigma {c}=0.1 (SI units)")
        out[c] = s
    return out
