"""Occupancy maps from images: PNG and PGM readers and the ROS ``map_server`` YAML (issue 15).

No imaging library: PNG is inflated with :mod:`zlib` and unfiltered here (8-bit and 16-bit
grey, grey + alpha, RGB, RGBA and palette images, not interlaced), PGM (``P2`` text and
``P5`` binary) is parsed by hand. An image becomes a grid of booleans, *occupied* where its
darkness ``1 - v`` (``v`` the grey level in ``[0, 1]``; RGB averaged, alpha ignored) is
above the threshold. Row 0 of the grid is the image's *bottom* row, so that cell ``(i, j)``
(column ``i``, row ``j``) covers ``[x0 + i res, x0 + (i + 1) res] x [y0 + j res, y0 + (j + 1)
res]`` with ``(x0, y0)`` the map's origin: the lower-left corner of the image, as in ROS.

Every failure is a :class:`MapError` with one line naming the file and what was expected.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from fuzzynav.errors import InputValueError

__all__ = ["MapError", "RosMap", "occupancy", "read_image", "read_ros_yaml"]

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# Channels per PNG colour type: grey, RGB, palette, grey + alpha, RGBA.
_CHANNELS = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}
#: Largest image side read [pixels] (a guard against a header asking for gigabytes).
MAX_SIDE = 20000


class MapError(InputValueError):
    """An occupancy map image or YAML file cannot be read."""


def read_image(path: str | Path) -> FloatArray:
    """Grey levels in ``[0, 1]`` (0 black, 1 white), shape ``(rows, columns)``, top row first.

    ``.pgm``/``.pnm`` files are read as PGM, everything else as PNG.

    Raises:
        MapError: unreadable, not a PNG/PGM, or an unsupported PNG variant.
    """
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise MapError(f"{p}: cannot read the map image: {exc.strerror or exc}") from None
    if data.startswith((b"P2", b"P5")):
        return _pgm(p, data)
    if data.startswith(_PNG_SIGNATURE):
        return _png(p, data)
    raise MapError(f"{p}: expected a PNG or PGM (P2/P5) image, got neither signature")


def occupancy(grey: FloatArray, threshold: float, *, negate: bool = False) -> BoolArray:
    """Occupied cells (bottom row first) of an image: darkness ``1 - v > threshold``."""
    darkness = grey if negate else 1.0 - grey
    return np.ascontiguousarray((darkness > threshold)[::-1])


def _pgm(p: Path, data: bytes) -> FloatArray:
    # Header: magic, width, height, maxval, separated by whitespace; '#' comments.
    fields: list[bytes] = []
    i = 2
    n = len(data)
    while len(fields) < 3 and i < n:
        c = data[i : i + 1]
        if c == b"#":
            end = data.find(b"\n", i)
            i = n if end < 0 else end + 1
        elif c.isspace():
            i += 1
        else:
            j = i
            while j < n and not data[j : j + 1].isspace() and data[j : j + 1] != b"#":
                j += 1
            fields.append(data[i:j])
            i = j
    try:
        width, height, maxval = (int(f) for f in fields)
    except ValueError:
        raise MapError(f"{p}: expected a PGM header 'P5 width height maxval'") from None
    _check_size(p, width, height)
    if not 0 < maxval < 65536:
        raise MapError(f"{p}: expected a PGM maxval in 1..65535, got {maxval}")
    i += 1  # exactly one whitespace byte after maxval
    count = width * height
    if data.startswith(b"P5"):
        dtype = ">u2" if maxval > 255 else "u1"
        size = count * np.dtype(dtype).itemsize
        if len(data) - i < size:
            raise MapError(f"{p}: expected {size} bytes of PGM pixels, got {len(data) - i}")
        pixels = np.frombuffer(data, dtype=dtype, count=count, offset=i).astype(np.float64)
    else:
        try:
            pixels = np.array([int(t) for t in data[i:].split()[:count]], dtype=np.float64)
        except ValueError:
            raise MapError(f"{p}: expected integer PGM pixels") from None
        if pixels.shape[0] != count:
            raise MapError(f"{p}: expected {count} PGM pixels, got {pixels.shape[0]}")
    return np.clip(pixels.reshape(height, width) / maxval, 0.0, 1.0)


def _check_size(p: Path, width: int, height: int) -> None:
    if not (0 < width <= MAX_SIDE and 0 < height <= MAX_SIDE):
        raise MapError(
            f"{p}: expected an image of 1..{MAX_SIDE} pixels a side, got {width} x {height}"
        )


def _png(p: Path, data: bytes) -> FloatArray:
    pos = len(_PNG_SIGNATURE)
    header: tuple[int, ...] | None = None
    palette = b""
    idat = bytearray()
    while pos + 8 <= len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind = data[pos + 4 : pos + 8]
        body = data[pos + 8 : pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"PLTE":
            palette = body
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    if header is None:
        raise MapError(f"{p}: expected a PNG IHDR chunk")
    width, height, depth, colour, _, _, interlace = header
    _check_size(p, width, height)
    if colour not in _CHANNELS or depth not in (8, 16) or interlace:
        raise MapError(
            f"{p}: expected an 8- or 16-bit, non-interlaced PNG, got bit depth {depth}, "
            f"colour type {colour}, interlace {interlace}"
        )
    if colour == 3 and depth != 8:
        raise MapError(f"{p}: expected an 8-bit palette PNG, got bit depth {depth}")
    channels = _CHANNELS[colour]
    bpp = channels * depth // 8  # bytes per pixel
    stride = width * bpp
    try:
        raw = zlib.decompress(bytes(idat))
    except zlib.error as exc:
        raise MapError(f"{p}: corrupt PNG data: {exc}") from None
    if len(raw) < height * (stride + 1):
        raise MapError(f"{p}: expected {height * (stride + 1)} bytes of PNG rows, got {len(raw)}")
    rows = _unfilter(p, raw, height, stride, bpp)
    if depth == 16:
        pixels = rows.view(">u2").astype(np.float64).reshape(height, width, channels) / 65535.0
    else:
        pixels = rows.astype(np.float64).reshape(height, width, channels) / 255.0
    if colour == 3:
        entries = np.frombuffer(palette, dtype=np.uint8)
        if entries.shape[0] % 3 or entries.shape[0] == 0:
            raise MapError(f"{p}: expected a PNG palette (PLTE) of RGB triples")
        lut = entries.reshape(-1, 3).astype(np.float64) / 255.0
        index = rows.reshape(height, width).astype(np.intp)
        if index.max() >= lut.shape[0]:
            raise MapError(f"{p}: a PNG pixel indexes past its palette")
        return np.asarray(lut[index].mean(axis=2), dtype=np.float64)
    colours = pixels[..., :3] if channels >= 3 else pixels[..., :1]
    return np.asarray(colours.mean(axis=2), dtype=np.float64)


def _unfilter(p: Path, raw: bytes, height: int, stride: int, bpp: int) -> NDArray[np.uint8]:
    """Undo PNG's per-row filters (none, sub, up, average, Paeth)."""
    buf = np.frombuffer(raw, dtype=np.uint8, count=height * (stride + 1)).reshape(height, -1)
    out = np.zeros((height, stride), dtype=np.uint8)
    prev = np.zeros(stride, dtype=np.int64)
    for r in range(height):
        kind = int(buf[r, 0])
        line = buf[r, 1:].astype(np.int64)
        if kind == 0:
            cur = line
        elif kind == 2:
            cur = (line + prev) & 0xFF
        elif kind == 1:
            # Sub: a running sum per byte position modulo bpp.
            cur = (np.cumsum(line.reshape(-1, bpp), axis=0).ravel()) & 0xFF
        elif kind in (3, 4):
            cur = _sequential(line, prev, bpp, paeth=kind == 4)
        else:
            raise MapError(f"{p}: unknown PNG filter type {kind} in row {r}")
        out[r] = cur.astype(np.uint8)
        prev = cur
    return out


def _sequential(
    line: NDArray[np.int64], prev: NDArray[np.int64], bpp: int, *, paeth: bool
) -> NDArray[np.int64]:
    """Average and Paeth filters: each byte depends on the one decoded before it."""
    vals = line.tolist()
    up = prev.tolist()
    cur = [0] * len(vals)
    for i, x in enumerate(vals):
        a = cur[i - bpp] if i >= bpp else 0
        b = up[i]
        if paeth:
            c = up[i - bpp] if i >= bpp else 0
            pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
            pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
        else:
            pred = (a + b) >> 1
        cur[i] = (x + pred) & 0xFF
    return np.array(cur, dtype=np.int64)


class RosMap:
    """The content of a ROS ``map_server`` YAML file (the keys fuzzynav uses).

    Attributes:
        image: the image path, resolved against the YAML file's folder.
        resolution: [m per pixel]; origin_x, origin_y: lower-left corner [m] (yaw must be 0).
        occupied_thresh: a pixel of occupancy probability ``p > occupied_thresh`` is
            occupied, ``p = 1 - v`` (``p = v`` with ``negate: 1``).
        negate: whether white means occupied.
    """

    __slots__ = ("image", "negate", "occupied_thresh", "origin_x", "origin_y", "resolution")

    def __init__(  # noqa: PLR0917
        self,
        image: Path,
        resolution: float,
        origin_x: float,
        origin_y: float,
        occupied_thresh: float,
        negate: bool,
    ) -> None:
        self.image = image
        self.resolution = resolution
        self.origin_x = origin_x
        self.origin_y = origin_y
        self.occupied_thresh = occupied_thresh
        self.negate = negate


def read_ros_yaml(path: str | Path) -> RosMap:
    """Read a ``map_server`` YAML file (flat ``key: value`` lines; no YAML library needed).

    Keys used: ``image``, ``resolution``, ``origin`` (``[x, y, yaw]``, yaw 0),
    ``occupied_thresh`` (default 0.65), ``negate`` (default 0); others are ignored.

    Raises:
        MapError: unreadable, a missing or malformed key.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise MapError(f"{p}: cannot read the map YAML: {exc}") from None
    values: dict[str, str] = {}
    for n, line in enumerate(text.splitlines(), 1):
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        key, sep, value = body.partition(":")
        if not sep:
            raise MapError(f"{p}:{n}: expected 'key: value', got {line.strip()!r}")
        values[key.strip()] = value.strip().strip("'\"")
    for key in ("image", "resolution", "origin"):
        if key not in values:
            raise MapError(f"{p}: {key}: missing required key")
    try:
        resolution = float(values["resolution"])
        origin = [float(t) for t in values["origin"].strip("[]").split(",")]
        thresh = float(values.get("occupied_thresh", "0.65"))
        negate = bool(int(values.get("negate", "0")))
    except ValueError:
        raise MapError(
            f"{p}: expected numbers for resolution, origin [x, y, yaw], occupied_thresh and "
            "an integer negate"
        ) from None
    if not (resolution > 0.0 and np.isfinite(resolution)):
        raise MapError(f"{p}: resolution: expected a number > 0, got {resolution!r}")
    if len(origin) != 3 or not np.isfinite(origin).all():
        raise MapError(f"{p}: origin: expected [x, y, yaw] (3 finite numbers), got {origin!r}")
    if origin[2] != 0.0:
        raise MapError(f"{p}: origin: expected yaw 0 (rotated maps are not supported)")
    if not 0.0 <= thresh <= 1.0:
        raise MapError(f"{p}: occupied_thresh: expected a number in [0, 1], got {thresh!r}")
    image = Path(values["image"])
    if not image.is_absolute():
        image = p.parent / image
    return RosMap(image, resolution, origin[0], origin[1], thresh, negate)
