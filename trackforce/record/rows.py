"""Rows of one vehicle buffered for a recording written on ``close`` (``Recording``,
``SceneRecording``): the same columns every row, in a growing float64 buffer."""

from __future__ import annotations

import numpy as np


class Rows:
    """Output rows (mappings column -> number) of one vehicle; ``label`` starts every error."""

    def __init__(self, label: str):
        self.label = label
        self._names: tuple[str, ...] | None = None
        self._buf = np.empty((0, 0))
        self._n = 0

    def __len__(self) -> int:
        return self._n

    def clear(self) -> None:
        self._buf = np.empty((0, 0))

    def columns(self) -> dict[str, np.ndarray]:
        """The rows so far as name -> 1-D float64 array (copies)."""
        if self._names is None or self._buf.size == 0:
            return {}
        return {k: self._buf[: self._n, j].copy() for j, k in enumerate(self._names)}

    def append(self, row) -> None:
        """Buffer one row; the first fixes the columns (t, x, y, yaw required)."""
        label = self.label
        if self._names is None:
            names = tuple(row)
            missing = [k for k in ("t", "x", "y", "yaw") if k not in names]
            if missing:
                raise ValueError(f"{label}: the first row lacks columns {missing}")
            self._names = names
            self._buf = np.empty((1024, len(names)))
        names = self._names
        try:
            values = [row[k] for k in names]
        except KeyError as err:
            raise ValueError(f"{label}: row {self._n} has no column {err.args[0]!r}") from None
        if len(row) != len(names):
            extra = sorted(set(row) - set(names))
            raise ValueError(f"{label}: row {self._n} has columns the first row did not: {extra}")
        if self._n == self._buf.shape[0]:
            self._buf = np.concatenate([self._buf, np.empty_like(self._buf)])
        try:
            self._buf[self._n] = values
        except (TypeError, ValueError):
            bad = [k for k, v in zip(names, values) if not isinstance(v, (int, float, np.number))]
            raise ValueError(f"{label}: row {self._n}: columns {bad} are not numbers") from None
        self._n += 1
