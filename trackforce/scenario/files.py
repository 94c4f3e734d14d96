"""Reading the files a scenario names: regular files only, as UTF-8 text.

A scenario file and its [input] csv are read with :func:`open_regular`, which never reads a
folder, FIFO, device or socket (a FIFO would block ``trackforce check`` for ever), and decoded
with :func:`decode_utf8`, whose error names the line and column of the first bad byte.
"""

from __future__ import annotations

import io
import os
import stat

__all__ = ["NotRegular", "decode_utf8", "file_kind", "open_regular", "os_reason"]


class NotRegular(OSError):
    """The path names a folder, FIFO, device or socket: never read (a FIFO would block)."""


def file_kind(mode: int) -> str:
    """What a file of ``st_mode`` ``mode`` is, for '... is a FIFO, not a regular file'."""
    for test, kind in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return kind
    return "a special file"


def os_reason(err: OSError) -> str:
    """The operating system's words for ``err`` ("No such file or directory")."""
    return err.strerror or str(err)


def open_regular(path: str | os.PathLike) -> io.BufferedReader:
    """A regular file opened for reading in binary. Anything else raises NotRegular before a
    byte is read: the path is checked with stat, then opened non-blocking (a FIFO swapped in
    meanwhile cannot block) and checked again on the open descriptor."""
    mode = os.stat(path).st_mode
    if not stat.S_ISREG(mode):
        raise NotRegular(f"{file_kind(mode)}, not a regular file")
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise NotRegular(f"{file_kind(mode)}, not a regular file")
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def decode_utf8(raw: bytes) -> str:
    """The text of a file's bytes (a UTF-8 byte-order mark dropped); ValueError naming the line
    and column of the first byte that is not UTF-8."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        column = err.start - (raw.rfind(b"\n", 0, err.start) + 1) + 1
        raise ValueError(f"not UTF-8 text: byte 0x{raw[err.start]:02x} at line {line}, column "
                         f"{column} (save the file as UTF-8)") from None
