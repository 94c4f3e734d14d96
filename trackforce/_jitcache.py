"""Keep numba's on-disk cache honest.

numba caches a compiled function by its own source file only: a kernel that inlines or calls a
function from another file keeps its stale machine code when only that other file changes (an
editable install after a pull, a local edit). Before any kernel is compiled, this drops every
cached kernel of the package when the sources of the folders that hold kernels and the
constants they compile in (``KERNEL_FOLDERS``), or the installed MuJoCo version (the engine plugin's
callbacks compile in MuJoCo's struct offsets), differ from those the cache was built from. A
read-only installation is left alone (its sources never change).
"""

from __future__ import annotations

import hashlib
from importlib import metadata
from pathlib import Path


KERNEL_FOLDERS = ("physics/", "mj/")
"""Where the kernels, the plugin's callbacks and every constant or offset they compile in live."""
PLAIN_FOLDERS = ("physics/reference/",)
"""Plain NumPy inside those folders (no kernels): editing it keeps the cache."""


def invalidate_if_stale() -> None:
    root = Path(__file__).resolve().parent
    try:
        digest = hashlib.sha1()
        try:
            digest.update(metadata.version("mujoco").encode())
        except metadata.PackageNotFoundError:
            pass
        for path in sorted(root.rglob("*.py")):
            rel = path.relative_to(root).as_posix()
            if not rel.startswith(KERNEL_FOLDERS) or rel.startswith(PLAIN_FOLDERS):
                continue
            digest.update(rel.encode())
            digest.update(path.read_bytes())
        stamp = root / "__pycache__" / "numba-sources.sha1"
        if stamp.is_file() and stamp.read_text() == digest.hexdigest():
            return
        for cached in list(root.rglob("*.nbi")) + list(root.rglob("*.nbc")):
            cached.unlink(missing_ok=True)
        stamp.parent.mkdir(exist_ok=True)
        stamp.write_text(digest.hexdigest())
    except OSError:
        pass


COMPILE_SECONDS = 30
"""About how long [s] the first compile of the kernels and the engine plugin's callbacks takes on
a 2-core machine (measured 27-35 s cold)."""


def announce_cold_compile(stream=None) -> bool:
    """Say in one line, on a terminal, that the kernels are about to be compiled, when numba's
    cache holds none of the plugin's callbacks yet (the first use after an install or an update);
    returns whether it is cold."""
    import sys

    stream = sys.stderr if stream is None else stream
    cache = Path(__file__).resolve().parent / "mj" / "plugin" / "__pycache__"
    cold = not any(cache.glob("callbacks.*.nbi"))
    if cold and getattr(stream, "isatty", lambda: False)():
        stream.write(f"trackforce: compiling the track-force kernels for this machine (first use after an install "
                     f"or update: about {COMPILE_SECONDS} s, then cached)\n")
        stream.flush()
    return cold
