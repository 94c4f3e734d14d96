"""How values and limits are written in the one-line messages about scenario files.

``must be a number, got a string ('fast')``, ``must be <= 0.02 s (why), got 0.05``: the
readers (``reader``, ``tables``, ``input_csv``) and the bounds (``bounds``) put their messages
together from these pieces, so a value reads the same wherever it is reported.
"""

from __future__ import annotations

import datetime
from typing import Any

__all__ = ["count", "data_size", "describe", "limit", "show", "shorten"]


def describe(value: Any) -> str:
    """What a TOML value is, for 'must be a number, got …'."""
    if isinstance(value, bool):
        return f"a boolean ({'true' if value else 'false'})"
    if isinstance(value, str):
        return f"a string ('{shorten(value)}')"
    if isinstance(value, int):
        return f"an integer ({value})"
    if isinstance(value, float):
        return f"a float ({show(value)})"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (datetime.date, datetime.time)):
        return "a date or time"
    return type(value).__name__


def show(value: Any, depth: int = 0) -> str:
    """A value as written in TOML, short (arrays: the first few values, nested a few deep)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        return f"'{shorten(value)}'"
    if isinstance(value, list):
        if depth >= 3:
            return "[...]"
        items = [show(v, depth + 1) for v in value[:8]] + (["..."] if len(value) > 8 else [])
        return shorten("[" + ", ".join(items) + "]")
    if isinstance(value, dict):
        return "{...}"
    return shorten(str(value))


def limit(x: float) -> str:
    """A limit as a person writes it: 0.02, 3600, 1e-5, 1e5, 2e6."""
    if x != 0 and not 1e-4 <= abs(x) < 1e4:
        mantissa, exponent = f"{x:e}".split("e")
        return f"{mantissa.rstrip('0').rstrip('.')}e{int(exponent)}"
    return f"{x:g}"


def count(n: int, noun: str) -> str:
    """``1 value``, ``3 values``."""
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def shorten(text: str, most: int = 60) -> str:
    """``text`` cut to at most ``most`` characters, ``...`` marking the cut."""
    return text if len(text) <= most else text[:most - 3] + "..."


def data_size(n: float) -> str:
    """A size of ``n`` bytes in MB or GB (binary), three significant digits."""
    return f"{n / 2**30:.3g} GB" if n >= 2**30 else f"{n / 2**20:.3g} MB"
