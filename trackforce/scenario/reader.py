"""Typed reading of a parsed scenario table, every problem a ScenarioError keyed by its dotted name.

:class:`Reader` is what the table readers (``tables``, ``input_csv``) ask for a number, an
integer, an array, a string or one of a few words: it checks the type, finiteness, the sign
asked for and ``bounds.BOUNDS``, and words the message with ``messages``.
"""

from __future__ import annotations

import difflib
import math
import os
from pathlib import Path
from typing import Any

from trackforce.scenario.bounds import BOUNDS, violation, within
from trackforce.scenario.keys import KEYS, unknown_key
from trackforce.scenario.messages import describe, show, shorten
from trackforce.scenario.spec import ScenarioError

__all__ = ["Reader"]


class Reader:
    """Typed access to the parsed TOML of the file ``path`` (None: messages name no file and
    relative paths are taken from the current folder), raising ScenarioError keyed by the
    dotted name."""

    def __init__(self, path: str | os.PathLike | None):
        self.file = None if path is None else os.fspath(path)
        self.base = Path(self.file).parent if self.file is not None else Path.cwd()

    def error(self, key: str | None, message: str) -> ScenarioError:
        return ScenarioError(message, file=self.file, key=key)

    def resolve(self, value: str) -> Path:
        """An absolute path for a path written in the file (relative to the file's folder)."""
        return Path(os.path.realpath(self.base / Path(value).expanduser()))

    def shown(self, value: str) -> str:
        """The path as the user would type it from the current folder (for messages)."""
        p = Path(value).expanduser()
        return os.path.normpath(p if p.is_absolute() or self.file is None else self.base / p)

    def check_keys(self, tbl: dict, dotted: str) -> None:
        """Raise for the first key of ``tbl`` that table ``dotted`` may not hold (``KEYS``)."""
        allowed = KEYS[dotted]
        for key, value in tbl.items():
            if key not in allowed:
                raise self.error(f"{dotted}.{key}" if dotted else key,
                                 unknown_key(key, value, dotted))

    def table(self, parent: dict, name: str, dotted: str | None = None) -> dict:
        """A sub-table ({} when absent), its keys checked unless it holds column names."""
        dotted = dotted or name
        value = parent.get(name, {})
        if not isinstance(value, dict):
            raise self.error(dotted, f"must be a table, got {describe(value)}")
        if dotted in KEYS:
            self.check_keys(value, dotted)
        return value

    def number(self, tbl: dict, key: str, *, required: bool = False, default: float | None = None,
               gt: float | None = None, ge: float | None = None, lt: float | None = None,
               hint: str = "") -> float | None:
        """The finite number at dotted ``key`` (its last part looked up in ``tbl``), held to
        ``> gt``, ``>= ge``, ``< lt`` and BOUNDS[key]; ``default`` when absent and not
        ``required`` (``hint`` then says what the key is)."""
        name = key.rsplit(".", 1)[-1]
        if name not in tbl:
            if required:
                raise self.error(key, "required" + (f" ({hint})" if hint else ""))
            return default
        return self._number(key, tbl[name], gt=gt, ge=ge, lt=lt)

    def _number(self, key: str, value: Any, *, where: str = "", gt=None, ge=None, lt=None) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(key, f"{where}must be a number, got {describe(value)}")
        try:
            f = float(value)
        except OverflowError:
            f = math.inf
        if not math.isfinite(f):
            raise self.error(key, f"{where}must be finite, got {show(value)}")
        self._check_range(key, value, f, where, gt=gt, ge=ge, lt=lt)
        self.check_bound(key, f, value, where)
        return f

    def integer(self, tbl: dict, key: str, *, ge: int | None = None) -> int | None:
        """The integer at dotted ``key`` (None when absent), ``>= ge`` and within BOUNDS[key]."""
        name = key.rsplit(".", 1)[-1]
        if name not in tbl:
            return None
        return self._integer(key, tbl[name], ge=ge)

    def _integer(self, key: str, value: Any, *, where: str = "", ge: int | None = None) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"{where}must be an integer, got {describe(value)}")
        self._check_range(key, value, value, where, ge=ge)
        self.check_bound(key, value, value, where)
        return value

    def _check_range(self, key: str, raw: Any, value: float, where: str, *, gt=None, ge=None,
                     lt=None) -> None:
        ok = ((gt is None or value > gt) and (ge is None or value >= ge)
              and (lt is None or value < lt))
        if ok:
            return
        parts = []
        if gt is not None:
            parts.append(f"> {gt:g}")
        if ge is not None:
            parts.append(f">= {ge:g}")
        if lt is not None:
            parts.append(f"< {lt:g}")
        raise self.error(key, f"{where}must be {' and '.join(parts)}, got {show(raw)}")

    def check_bound(self, key: str, value: float, raw: Any = None, where: str = "") -> None:
        """Raise if ``value`` lies outside BOUNDS[key] (no entry: no limit)."""
        bound = BOUNDS.get(key)
        if bound is not None and not within(bound, value):
            raise self.error(key, where + violation(bound, value, value if raw is None else raw))

    def _list(self, tbl: dict, key: str) -> list:
        value = tbl[key.rsplit(".", 1)[-1]]
        if not isinstance(value, list):
            raise self.error(key, f"must be an array, got {describe(value)}")
        return value

    def array(self, tbl: dict, key: str) -> list[float]:
        """An array of finite numbers (present in tbl)."""
        items = self._list(tbl, key)
        n = len(items)
        return [self._number(key, v, where=f"value {i + 1} of {n}: ") for i, v in enumerate(items)]

    def int_array(self, tbl: dict, key: str, *, ge: int | None = None) -> list[int]:
        """An array of integers ``>= ge`` (present in tbl)."""
        items = self._list(tbl, key)
        n = len(items)
        return [self._integer(key, v, where=f"value {i + 1} of {n}: ", ge=ge)
                for i, v in enumerate(items)]

    def string(self, tbl: dict, key: str) -> str:
        """The string at dotted ``key`` (present in tbl)."""
        value = tbl[key.rsplit(".", 1)[-1]]
        if not isinstance(value, str):
            raise self.error(key, f"must be a string, got {describe(value)}")
        return value

    def choice(self, tbl: dict, key: str, choices: tuple[str, ...]) -> str | None:
        """One of ``choices`` at dotted ``key`` (None when absent); a close spelling is offered."""
        if key.rsplit(".", 1)[-1] not in tbl:
            return None
        value = self.string(tbl, key)
        if value in choices:
            return value
        close = difflib.get_close_matches(value, choices, n=1, cutoff=0.5)
        hint = f"; did you mean '{close[0]}'?" if close else ""
        options = ", ".join(f"'{c}'" for c in choices)
        raise self.error(key, f"must be one of {options}, got '{shorten(value)}'{hint}")
