"""``--out fitted.toml``: the scenario file with the fitted values written in.

The text of the original file is kept (its comments and layout); each fitted key's line is
replaced, or added to its table, with a comment saying where the value came from, and a header
comment names the log, the fit and its standard errors. ``model.slip_speed_eps`` is written as
frozen during the fit, so the fitted file reproduces the fitted run exactly. Relative paths
(``[input] csv``, an MJCF ``[vehicle] model``) are re-based to the new file's folder. The
result is read back and checked: a layout this editor cannot follow (dotted keys, inline
tables) raises FitError rather than writing a wrong file.
"""

from __future__ import annotations

import json
import os
import re
import tomllib
from pathlib import Path

from ..outfile import OutputFile
from .errors import FitError
from .free import TIME_OFFSET
from .simulate import with_values

PATH_KEYS = ("input.csv", "vehicle.model")
"""String keys that may hold a path relative to the scenario file's folder."""


def write_fitted(result, source: Path, out) -> None:
    """Write ``result``'s values into a copy of the scenario ``source`` at ``out`` (atomically;
    its folder is created when missing, as ``mkdir -p`` would)."""
    out = Path(out)
    text = source.read_bytes().decode("utf-8-sig")
    values = {k: v for k, v in result.values.items() if k != TIME_OFFSET}
    notes = {k: f"fitted from {result.log}: {_pm(v, result.std_error[k])} (was {result.start[k]:.6g})"
             for k, v in values.items()}
    for k, v in result.frozen.items():
        values[k] = v
        notes[k] = "frozen during the fit (its default depends on mu); delete to use the default"
    rebased = _rebased_paths(result.data, source, out)
    for k, v in rebased.items():
        notes[k] = f"re-based from {source}'s folder"
    text = fitted_text(text, {**values, **rebased}, notes)
    header = [f"# Fitted by `trackforce fit` from {source} and the measured log {result.log}:"]
    header += [f"#   {k} = {_pm(v, result.std_error[k])}" for k, v in result.values.items()]
    header += [f"#   RMS {c}: {result.rms_before[c]:.4g} -> {result.rms_after[c]:.4g}" for c in result.rms_after]
    if TIME_OFFSET in result.values:
        header.append(f"#   (the log's time offset, {result.values[TIME_OFFSET]:.6g} s, is not a scenario key)")
    text = "\n".join(header) + "\n\n" + text
    expected = with_values(result.data, {**values, **rebased})
    if tomllib.loads(text) != expected:
        raise FitError(f"{source}: cannot write the fitted values into this file's layout (dotted "
                       f"keys or inline tables?); set them by hand: "
                       + ", ".join(f"{k} = {v!r}" for k, v in values.items()))
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        with OutputFile(out) as f, f.open("w") as fh:
            fh.write(text)
    except OSError as err:
        raise FitError(f"--out: cannot write {out}: {err.strerror or err}") from None


def _pm(value: float, se: float) -> str:
    return f"{value:.6g} +- {se:.2g}" if se == se and se != float("inf") else f"{value:.6g} (not identifiable)"


def _rebased_paths(data: dict, source: Path, out: Path) -> dict[str, str]:
    """Relative path keys rewritten relative to ``out``'s folder (none if the folder is the same)."""
    from ..scenario.load import builtin_vehicle_names

    moved = {}
    for key in PATH_KEYS:
        table, name = key.split(".")
        value = data.get(table, {}).get(name)
        if not isinstance(value, str) or Path(value).is_absolute():
            continue
        if key == "vehicle.model" and value in builtin_vehicle_names():
            continue
        target = os.path.relpath(source.resolve().parent / value, out.resolve().parent)
        if target != value:
            moved[key] = Path(target).as_posix()
    return moved


def fitted_text(text: str, values: dict, notes: dict[str, str]) -> str:
    """``text`` (TOML) with each dotted key set to its value on its own line, commented."""
    lines = text.splitlines()
    for key, value in values.items():
        table, _, name = key.rpartition(".")
        line = f"{name} = {_toml(value)}   # {notes.get(key, 'fitted')}"
        start, end = _section(lines, table)
        if start is None:
            lines += ["", f"[{table}]", line]
            continue
        for i in range(start + 1, end):
            if re.match(rf"\s*{re.escape(name)}\s*=", lines[i]):
                lines[i] = line
                break
        else:
            lines.insert(start + 1, line)
    return "\n".join(lines) + "\n"


def _section(lines: list[str], table: str):
    """(header line, end) of ``[table]``, or (None, None)."""
    header = re.compile(rf"\s*\[\s*{re.escape(table)}\s*\]\s*(#.*)?$")
    for i, line in enumerate(lines):
        if header.match(line):
            end = next((j for j in range(i + 1, len(lines)) if re.match(r"\s*\[", lines[j])), len(lines))
            return i, end
    return None, None


def _toml(value) -> str:
    return json.dumps(value) if isinstance(value, str) else repr(float(value))
