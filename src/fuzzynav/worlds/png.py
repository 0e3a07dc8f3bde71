"""An occupancy grid as an 8-bit grey PNG (zlib only), the way :mod:`fuzzynav.maps` reads it.

Occupied cells are black (0), free cells white (255); the grid's row 0 (the bottom) is the
image's last row. With ``[map] threshold`` anywhere in ``[0, 1)`` the image reads back as
the same grid.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

from fuzzynav.scenarios.model import GridMap

__all__ = ["grid_png"]


def _chunk(kind: bytes, body: bytes) -> bytes:
    crc = zlib.crc32(kind + body) & 0xFFFFFFFF
    return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", crc)


def grid_png(grid: GridMap) -> bytes:
    """The PNG file's bytes of ``grid`` (module docstring)."""
    occ = np.asarray(grid.occupied, dtype=bool)
    rows, cols = occ.shape
    grey = np.where(occ[::-1], 0, 255).astype(np.uint8)
    raw = b"".join(b"\x00" + grey[j].tobytes() for j in range(rows))  # filter 0 per row
    header = struct.pack(">IIBBBBB", cols, rows, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + _chunk(b"IHDR", header)
        + _chunk(b"IDAT", zlib.compress(raw, 9))
        + _chunk(b"IEND", b"")
    )
