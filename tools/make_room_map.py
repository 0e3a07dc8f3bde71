"""Write the packaged example's occupancy image, ``scenarios/data/worlds/room.png``.

A 40 x 100 pixel greyscale PNG (0.02 m per pixel: 0.8 m x 2.0 m) written with zlib only:
white is free, black is occupied. Two blocks: one across the lower part of the strip and one
across the upper part, so that the robot weaves between them. Run from the repository root:
``python tools/make_room_map.py``.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parents[1] / "src/fuzzynav/scenarios/data/worlds/room.png"


def write_png(path: Path, grey: np.ndarray) -> None:
    """An 8-bit greyscale PNG of ``grey`` (rows top first), filter type 0 on every row."""
    height, width = grey.shape
    raw = b"".join(b"\x00" + bytes(row) for row in grey.astype(np.uint8))

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = zlib.crc32(kind + body) & 0xFFFFFFFF
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    data = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9))
    path.write_bytes(data + chunk(b"IEND", b""))


def main() -> None:
    grey = np.full((100, 40), 255, dtype=np.uint8)  # 40 columns (x), 100 rows (y), top first
    # Rows from the top: y = 1.0 - 0.02 * (row + 1) with the map's origin at (2.6, -1.0).
    grey[70:100, 5:20] = 0  # lower block: x 2.70..3.00, y -1.00..-0.40
    grey[20:45, 22:34] = 0  # upper block: x 3.04..3.28, y 0.10..0.60
    write_png(OUT, grey)


if __name__ == "__main__":
    main()
