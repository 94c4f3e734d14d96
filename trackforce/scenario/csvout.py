"""The run's CSV output (SCENARIO.md, Outputs): one header line, one row per output step.

Numbers are written in their shortest round-trip form (``repr`` of a Python float), so they read
back exactly. A regular file is written to a temporary name in the target folder and renamed
into place when complete, so a reader never sees a partial file and an error leaves none behind;
a FIFO, a device or ``-`` (standard output) is written directly (``trackforce.outfile``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from ..outfile import OutputFile

__all__ = ["CsvStream", "read_csv", "write_csv"]


def write_csv(columns: Mapping[str, np.ndarray], path: str | os.PathLike) -> None:
    """Write ``columns`` (name -> 1-D array, all the same length) to ``path``: atomically for a
    regular file, directly for a special file or ``-`` (``trackforce.outfile.OutputFile``).

    Float columns are written as ``repr(float)`` (``nan`` and ``inf`` as such), integer columns
    as integers and booleans as 0/1. Raises ValueError for unequal lengths, a non-1-D column or
    a name that cannot stand in a header; OSError if the folder cannot be written. On any error
    the temporary file is removed and an existing file at ``path`` is left as it was.
    """
    names = list(columns)
    if not names:
        raise ValueError("write_csv: no columns")
    for name in names:
        if not isinstance(name, str) or not name or any(c in name for c in ',"\r\n'):
            raise ValueError(f"write_csv: column name {name!r} cannot stand in a CSV header")
    texts = []
    nrow = None
    for name in names:
        col = np.asarray(columns[name])
        if col.ndim != 1:
            raise ValueError(f"write_csv: column {name!r} must be 1-D, got shape {col.shape}")
        if nrow is None:
            nrow = len(col)
        elif len(col) != nrow:
            raise ValueError(f"write_csv: column {name!r} has {len(col)} rows, "
                             f"{names[0]!r} has {nrow}")
        texts.append(_column_text(col))
    body = "\n".join(map(",".join, zip(*texts)))
    text = ",".join(names) + "\n" + (body + "\n" if nrow else "")

    with OutputFile(path) as out, out.open("w") as fh:
        fh.write(text)


class CsvStream:
    """A CSV written chunk by chunk (same format as ``write_csv``), for runs too long to keep.

    ``CsvStream(path, names)`` starts the file (``path``: a file name, written as ``write_csv``
    writes it and put in place by ``close``; or an ``OutputFile`` whose ``commit`` is left to
    the caller); ``write(chunk)`` appends a 2-D float array of rows; ``close()`` completes the
    file; ``discard()`` drops it (an atomic file leaves nothing). The header is written with the
    first chunk, so ``names`` may instead come with it (``write(chunk, names)``) when the
    columns are known only once the run has started.
    """

    def __init__(self, path, names=None):
        self._owned = not isinstance(path, OutputFile)
        self.output = OutputFile(path) if self._owned else path
        self.names = None if names is None else list(names)
        self._fh = self.output.open("w")
        self._header_written = False

    def write(self, chunk: np.ndarray, names=None) -> None:
        if not self._header_written:
            if names is not None:
                self.names = list(names)
            if self.names is None:
                raise ValueError("CsvStream: the column names are not known")
            self._fh.write(",".join(self.names) + "\n")
            self._header_written = True
        chunk = np.asarray(chunk, dtype=np.float64)
        if chunk.ndim != 2 or chunk.shape[1] != len(self.names):
            raise ValueError(f"CsvStream: chunk shape {chunk.shape} does not fit {len(self.names)} columns")
        for k in range(0, len(chunk), 512):   # a few hundred rows of text at a time: flat memory
            part = chunk[k:k + 512]
            texts = [list(map(repr, part[:, j].tolist())) for j in range(part.shape[1])]
            self._fh.write("\n".join(map(",".join, zip(*texts))) + "\n")

    def close(self) -> None:
        """Complete the file (and, for a file named by path, put it in place)."""
        if self._fh.closed:
            return
        try:
            if not self._header_written and self.names is not None:
                self._fh.write(",".join(self.names) + "\n")
                self._header_written = True
            self._fh.close()
        except BaseException:
            self.discard()
            raise
        if self._owned:
            self.output.commit()

    def discard(self) -> None:
        """Stop writing and drop the file (its temporary file; a special file keeps what it got)."""
        try:
            self._fh.close()
        except OSError:
            pass
        self.output.discard()


def read_csv(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read a file written by :func:`write_csv`: name -> float64 array, in the header's order."""
    with open(path, encoding="utf-8") as fh:
        names = fh.readline().rstrip("\r\n").split(",")
        rows = [line.rstrip("\r\n").split(",") for line in fh if line.strip()]
    data = np.array(rows, dtype=np.float64).reshape(len(rows), len(names))
    return {name: data[:, j].copy() for j, name in enumerate(names)}


def _column_text(col: np.ndarray) -> list[str]:
    kind = col.dtype.kind
    if kind == "b":
        return list(map(str, col.astype(np.int64).tolist()))
    if kind in "iu":
        return list(map(str, col.tolist()))
    return list(map(repr, col.astype(np.float64, copy=False).tolist()))

