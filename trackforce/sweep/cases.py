"""Sweep files: the ``[sweep]`` table and ``--set``, expanded into validated cases.

A sweep is a scenario file (SCENARIO.md) with a ``[sweep]`` table naming scenario keys by their
dotted path and a list of values for each::

    [sweep]
    mode = "grid"                        # every combination ("zip": the lists side by side)
    "terrain.friction" = [0.3, 0.5, 0.7]
    "input.scale_left" = [1.0, 1.2]      # a factor on the [input] left values

Every case is a copy of the file's tables with the case's values set, validated by
``scenario.load.parse_scenario`` before any case runs; an error names the file, the case and
the key. Only the standard library, numpy and ``scenario`` are imported here.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import json
import math
import os
import stat
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from trackforce.scenario.load import INPUT_BOUNDS, parse_scenario
from trackforce.scenario.spec import Scenario, ScenarioError

__all__ = ["MODES", "SCALE_KEYS", "Case", "Sweep", "case_error", "expand", "parse_set", "read_sweep_file",
           "sweep_of"]

MODES = ("grid", "zip")
"""[sweep] mode: "grid", every combination of the lists; "zip", the i-th value of each list."""
SCALE_KEYS = {"input.scale_right": "right", "input.scale_left": "left"}
"""Sweep keys that scale the [input] right / left values (speeds or torques) by a factor."""
CASE_LIMIT = 1_000_000
"""Most cases in one sweep: a grid that large is a typing slip more often than a study."""


@dataclass(frozen=True)
class Sweep:
    """The swept keys in order, each with its values, combined by ``mode`` (MODES)."""

    axes: dict[str, list]
    mode: str = "grid"

    @property
    def keys(self) -> list[str]:
        return list(self.axes)


@dataclass(frozen=True)
class Case:
    """One case of a sweep: its ``index`` (from 0, in expansion order), the swept ``values``
    (key -> value), the case's scenario ``data`` (TOML tables, scale keys removed), the factors
    on the inputs and the validated ``scenario``. ``hash`` identifies the case by its full
    scenario (``--resume``), whatever its index."""

    index: int
    values: dict[str, Any]
    data: dict
    scales: dict[str, float]
    scenario: Scenario
    hash: str

    def label(self) -> str:
        """``case 3 (terrain.friction = 0.5, input.scale_left = 1.2)``."""
        shown = ", ".join(f"{k} = {_show(v)}" for k, v in self.values.items())
        return f"case {self.index}" + (f" ({shown})" if shown else "")


# ------------------------------------------------------------------------------------------
# Reading
# ------------------------------------------------------------------------------------------

def read_sweep_file(path: str | os.PathLike) -> tuple[dict, dict | None]:
    """The scenario tables of a sweep file and its [sweep] table (None when absent).

    Raises ScenarioError naming the file for an unreadable file or text that is not TOML.
    """
    shown = os.fspath(path)
    try:
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            raise ScenarioError("cannot read the sweep: not a regular file", file=shown)
        raw = Path(path).read_bytes()
    except OSError as err:
        raise ScenarioError(f"cannot read the sweep: {err.strerror or err}", file=shown) from None
    try:
        data = tomllib.loads(raw.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise ScenarioError("not UTF-8 text (save the file as UTF-8)", file=shown) from None
    except (tomllib.TOMLDecodeError, ValueError, RecursionError) as err:
        raise ScenarioError(f"not valid TOML: {err}", file=shown) from None
    table = data.pop("sweep", None)
    if table is not None and not isinstance(table, dict):
        raise ScenarioError("must be a table of dotted keys and lists of values", file=shown,
                            key="sweep")
    return data, table


def sweep_of(table: dict | None, settings: list[str] = (), zip_mode: bool = False,
             file: str | None = None) -> Sweep:
    """The sweep of a file's [sweep] table and ``--set KEY=V1,V2`` settings (which add keys, or
    replace the file's list of the same key). ``zip_mode`` (``--zip``) pairs the lists; else the
    file's mode, grid by default. Raises ScenarioError naming the key."""
    table = dict(table or {})
    mode = table.pop("mode", "grid")
    if mode not in MODES:
        raise ScenarioError(f"must be one of 'grid', 'zip', got {_show(mode)}", file=file,
                            key="sweep.mode")
    axes: dict[str, list] = {}
    for key, values in _dotted(table):
        _check_values(key, values, f'[sweep] "{key}"', file)
        axes[key] = values
    for text in settings:
        key, values = parse_set(text)
        _check_values(key, values, f"--set {key}")
        axes[key] = values
    sweep = Sweep(axes=axes, mode="zip" if zip_mode else mode)
    _check_sizes(sweep, file)
    return sweep


def parse_set(text: str) -> tuple[str, list]:
    """``KEY=V1,V2,...`` -> (key, values). Values are TOML (``0.3``, ``"paper"``, ``[0, 5]``);
    a bare word is taken as a string (``slip=paper,material``). Raises ScenarioError."""
    key, eq, rest = text.partition("=")
    key = key.strip()
    if not eq or not key or not rest.strip():
        raise ScenarioError(f"--set {text!r}: write KEY=V1,V2,... (e.g. terrain.friction=0.3,0.5)")
    try:
        values = tomllib.loads(f"v = [{rest}]")["v"]
    except tomllib.TOMLDecodeError:
        values = [item.strip() for item in rest.split(",")]
    return key, values


def _dotted(table: dict, prefix: str = ""):
    """(dotted key, values) of a [sweep] table, whether keys are quoted ("terrain.friction")
    or dotted TOML (terrain.friction, which TOML nests as a table)."""
    for key, value in table.items():
        full = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from _dotted(value, full + ".")
        else:
            yield full, value


def _check_values(key: str, values: Any, where: str, file: str | None = None) -> None:
    """A swept key's values: a non-empty list (factors: finite numbers). ``where`` prefixes
    the message: '[sweep] "terrain.friction"' or '--set terrain.friction'."""
    if not isinstance(values, list) or not values:
        raise _sweep_error(where, key, f"must be a non-empty list of values, got {_show(values)}",
                           file)
    if key in SCALE_KEYS:
        for i, v in enumerate(values):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise _sweep_error(where, key, f"value {i + 1} of {len(values)}: a factor must "
                                               f"be a finite number, got {_show(v)}", file)


def _sweep_error(where: str, key: str, message: str, file: str | None = None) -> ScenarioError:
    err = ScenarioError(f"{where}: {message}", file=file)
    err.key = f"sweep.{key}"
    return err


def _check_sizes(sweep: Sweep, file: str | None) -> None:
    lengths = {k: len(v) for k, v in sweep.axes.items()}
    if sweep.mode == "zip" and len(set(lengths.values())) > 1:
        shown = ", ".join(f"{k}: {n}" for k, n in lengths.items())
        raise ScenarioError(f"zip needs lists of one length, got {shown}", file=file,
                            key="sweep.mode")
    count = math.prod(lengths.values()) if sweep.mode == "grid" else max(lengths.values(), default=1)
    if count > CASE_LIMIT:
        raise ScenarioError(f"the grid has {count:,} cases, more than {CASE_LIMIT:,}: use fewer "
                            "values or mode = \"zip\"", file=file, key="sweep")


# ------------------------------------------------------------------------------------------
# Expanding and validating
# ------------------------------------------------------------------------------------------

def expand(base: dict, sweep: Sweep, path: str | os.PathLike | None = None) -> list[Case]:
    """Every case of ``sweep`` over the scenario tables ``base``, each validated (grid order:
    the first key varies slowest). Raises ScenarioError for the first bad case, naming the
    file, the case and the key, before anything runs."""
    keys = sweep.keys
    rows = (itertools.product(*sweep.axes.values()) if sweep.mode == "grid"
            else zip(*sweep.axes.values()))
    if not keys:
        rows = [()]
    return [_case(i, base, dict(zip(keys, row)), path) for i, row in enumerate(rows)]


def _case(index: int, base: dict, values: dict, path) -> Case:
    data = copy.deepcopy(base)
    scales = _base_scales(data)
    for key, value in values.items():
        if key in SCALE_KEYS:
            scales[SCALE_KEYS[key]] = float(value)
        else:
            _set_key(data, key, value, index, path, values)
    try:
        scn = _scaled(parse_scenario(data, path), scales)
    except ScenarioError as err:
        raise case_error(err, index, values, path) from None
    digest = hashlib.sha256(json.dumps([data, scales], sort_keys=True, default=str)
                            .encode()).hexdigest()[:16]
    return Case(index=index, values=values, data=data, scales=scales, scenario=scn, hash=digest)


def _base_scales(data: dict) -> dict[str, float]:
    """The factors a sweep file sets in its own [input] table (removed from ``data``: they are
    not keys of a single scenario), 1 where it sets none."""
    inp = data.get("input")
    scales = {}
    for key, side in SCALE_KEYS.items():
        name = key.split(".")[1]
        value = inp.pop(name, 1.0) if isinstance(inp, dict) else 1.0
        _check_values(key, [value], f"[input] {name}")
        scales[side] = float(value)
    return scales


def _set_key(data: dict, key: str, value: Any, index: int, path, values: dict) -> None:
    """data[a][b][c] = value for key "a.b.c", making the tables on the way."""
    *tables, name = key.split(".")
    node = data
    for i, part in enumerate(tables):
        node = node.setdefault(part, {})
        if not isinstance(node, dict):
            where = ".".join(tables[:i + 1])
            raise case_error(ScenarioError(f"[{where}] is not a table, so {key} cannot be set",
                                         file=path), index, values, path)
    node[name] = copy.deepcopy(value)


def _scaled(scn: Scenario, scales: dict[str, float]) -> Scenario:
    """``scn`` with its [input] right and left values times ``scales["right"|"left"]``, each
    held to the unit's bound (``scenario.load.INPUT_BOUNDS``)."""
    if all(f == 1.0 for f in scales.values()):
        return scn
    inp = scn.input
    bound = INPUT_BOUNDS[inp.unit]
    changed = {}
    for side, factor in scales.items():
        values = factor * np.asarray(getattr(inp, side), dtype=np.float64)
        outside = [v for v in values if not (bound.low <= v <= bound.high)]
        if outside:
            raise ScenarioError(f"times {factor:g}, a value of [input] {side} is {outside[0]:.6g} "
                                f"{bound.unit}, outside [{bound.low:g}, {bound.high:g}] "
                                f"({bound.reason})", file=scn.path, key=f"input.scale_{side}")
        changed[side] = values
    return dataclasses.replace(scn, input=dataclasses.replace(inp, **changed))


def case_error(err: ScenarioError, index: int, values: dict, path) -> ScenarioError:
    """The error of one case, the case and its values named after the file."""
    text = str(err)
    file = None if path is None else os.fspath(path)
    if file and text.startswith(file + ": "):
        text = text[len(file) + 2:]
    shown = ", ".join(f"{k} = {_show(v)}" for k, v in values.items())
    case = f"sweep case {index}" + (f" ({shown})" if shown else "")
    out = ScenarioError(f"{case}: {text}", file=file)
    out.key = err.key
    return out


def _show(value: Any) -> str:
    """A value as TOML writes it, shortened."""
    if isinstance(value, bool):
        text = "true" if value else "false"
    elif isinstance(value, str):
        text = json.dumps(value)
    elif isinstance(value, list):
        text = "[" + ", ".join(_show(v) for v in value) + "]"
    elif isinstance(value, dict):
        text = "{...}"
    else:
        text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
