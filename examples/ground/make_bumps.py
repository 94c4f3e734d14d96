"""Write bumps.png, the heightfield of examples/bumps.toml: egg-crate bumps
z = A sin(2 pi x / L) sin(2 pi y / L), A = 0.1 m, L = 1 m (MODEL.md section 13's heightfield
check; the same surface as ``trackforce.mj.ground.bumps``), 60 x 20 m on a 5 cm grid, as an
8-bit grayscale PNG (MuJoCo scales its 0...255 to the hfield's 0...size[2]: 0.8 mm steps).

    python examples/ground/make_bumps.py        # rewrites examples/ground/bumps.png
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

AMPLITUDE, WAVELENGTH, LENGTH, WIDTH, CELL = 0.1, 1.0, 60.0, 20.0, 0.05


def png_gray8(path: Path, image: np.ndarray) -> None:
    """An 8-bit grayscale PNG of ``image`` (rows top to bottom, values 0...255)."""
    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    rows = b"".join(b"\0" + row.astype(np.uint8).tobytes() for row in image)
    head = struct.pack(">IIBBBBB", image.shape[1], image.shape[0], 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", head) + chunk(b"IDAT", zlib.compress(rows, 9))
                     + chunk(b"IEND", b""))


def main() -> None:
    x = np.linspace(-LENGTH / 2, LENGTH / 2, int(round(LENGTH / CELL)) + 1)
    y = np.linspace(-WIDTH / 2, WIDTH / 2, int(round(WIDTH / CELL)) + 1)
    z = AMPLITUDE * np.outer(np.sin(2 * np.pi * y / WAVELENGTH), np.sin(2 * np.pi * x / WAVELENGTH))
    gray = np.round((z + AMPLITUDE) / (2 * AMPLITUDE) * 255.0)
    png_gray8(Path(__file__).with_name("bumps.png"), gray[::-1])     # a PNG's first row is MuJoCo's last


if __name__ == "__main__":
    main()
