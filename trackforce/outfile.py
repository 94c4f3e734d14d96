"""Writing an output file (the CSV, the ``.rrd``) without ever leaving half of one behind.

``OutputFile(path)`` looks at what ``path`` is and picks how to write it:

- a regular file, or a path that does not exist yet: written **atomically**, to a hidden
  temporary name in the same folder (``.<name>.<random>.part<suffix>``) that ``commit``
  renames over ``path`` once it is complete and ``discard`` removes (an older file of that name
  stays as it was until the rename);
- a symbolic link: followed to its target, which is written atomically as above; the link
  stays a link;
- a special file (a FIFO, a character device such as ``/dev/null``, a socket) and ``-``
  (standard output): written **directly**, since they cannot be replaced (the rename would
  turn the device into a regular file); what was written before a failure stays written;
- a folder, a block device or a symlink loop: refused with an ``OSError`` naming the path.

    with OutputFile("out.csv") as out:          # commit on success, discard on any exception
        with out.open("w") as fh:
            fh.write(text)

Writers that need a file name rather than a file object (rerun writes its file itself) use
``out.stage()``, which returns the name to write (None for standard output).
"""

from __future__ import annotations

import errno
import os
import stat
import sys
import tempfile
from pathlib import Path

__all__ = ["KeptOnSuccess", "OutputFile", "STDOUT"]

STDOUT = "-"
"""The name that means standard output."""


class KeptOnSuccess:
    """``with`` for anything written whole or not at all: ``close()`` when the block ends
    normally, ``discard()`` (nothing left behind) when it ends with an exception."""

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.discard()


class OutputFile(KeptOnSuccess):
    """One output file: where it goes, and whether it is written atomically (see the module).

    Attributes:
      name: the path as given (for messages).
      target: the file that gets the content (a symlink's target), None for standard output.
      direct: True for standard output and special files (written in place, not atomically).
    """

    def __init__(self, path: str | os.PathLike):
        self.name = os.fspath(path)
        self.temp: Path | None = None
        if self.name == STDOUT:
            self.target, self.direct = None, True
            return
        try:
            st = os.stat(self.name)           # follows symlinks
        except FileNotFoundError:
            st = None                         # a new file (or a dangling link: its target is made)
        except OSError as err:                # a symlink loop, a forbidden folder
            raise OSError(err.errno, err.strerror, self.name) from None
        if st is not None and stat.S_ISDIR(st.st_mode):
            raise IsADirectoryError(errno.EISDIR, "is a folder", self.name)
        if st is not None and stat.S_ISBLK(st.st_mode):
            raise OSError(errno.EPERM, "refusing to write to a block device", self.name)
        self.direct = st is not None and not stat.S_ISREG(st.st_mode)
        # A special file is opened by the name given (/proc/self/fd/1 resolves to "pipe:[..]").
        self.target = Path(self.name) if self.direct else Path(os.path.realpath(self.name))

    @property
    def to_stdout(self) -> bool:
        return self.target is None

    def stage(self) -> Path | None:
        """The file to write into: a fresh temporary file beside the target (atomic), the
        special file itself (direct), or None (standard output). Raises OSError if the folder
        cannot be written."""
        if self.direct:
            return self.target
        if self.temp is None:
            fd, temp = tempfile.mkstemp(prefix=f".{self.target.name}.",
                                        suffix=f".part{self.target.suffix}", dir=self.target.parent)
            os.close(fd)
            self.temp = Path(temp)
            os.chmod(self.temp, 0o666 & ~_umask())   # as an ordinary new file, not mkstemp's 0600
        return self.temp

    def open(self, mode: str = "w"):
        """A file object to write (``"w"`` text, UTF-8 with ``\\n`` line ends, or ``"wb"``); for
        standard output one whose ``close`` leaves standard output open."""
        binary = "b" in mode
        if self.to_stdout:
            stream = sys.stdout.buffer if binary else sys.stdout
            return os.fdopen(os.dup(stream.fileno()), mode, **({} if binary else _TEXT)) \
                if _has_fileno(stream) else _Unclosed(stream)
        return open(self.stage(), mode, **({} if binary else _TEXT))

    def commit(self) -> None:
        """Put the complete file in place (atomic: rename the temporary file over the target);
        if that fails, the temporary file is removed."""
        if self.temp is not None:
            try:
                os.replace(self.temp, self.target)
            except BaseException:
                self.discard()
                raise
            self.temp = None

    def discard(self) -> None:
        """Remove the temporary file, if any (never the target). Safe to call twice."""
        if self.temp is not None:
            try:
                self.temp.unlink()
            except OSError:
                pass
            self.temp = None

    close = commit

    def __repr__(self) -> str:
        how = "direct" if self.direct else "atomic"
        return f"OutputFile({self.name!r}, {how})"


_TEXT = {"encoding": "utf-8", "newline": "\n"}


def _has_fileno(stream) -> bool:
    try:
        stream.fileno()
    except (AttributeError, OSError, ValueError):   # pytest's capture, io.StringIO
        return False
    stream.flush()
    return True


class _Unclosed:
    """A stream that ``close`` only flushes (standard output without a file descriptor)."""

    def __init__(self, stream):
        self._stream = stream

    def write(self, text):
        return self._stream.write(text)

    def flush(self):
        self._stream.flush()

    def close(self):
        self._stream.flush()

    @property
    def closed(self) -> bool:
        return False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
