#!/usr/bin/env python3
"""Writes scenes/textures/logo.png: a grey logo for scenes/anodised-logo.toml,
whose grey levels are oxide thicknesses (a thickness map, black 20 nm and
white 150 nm, read linearly).

A ring with a letter N inside it, above a ramp from black to white: 256 x 256
pixels, 8-bit grey, each pixel the mean of 4 x 4 samples (so the edges are
smooth). The ring's grey gives 50 nm of TiO2 (deep blue), the N's 125 nm
(gold-orange) and the background's 20 nm (pale gold), the thicknesses of the
colours in scenes/anodised-titanium.toml; the ramp runs through all of them.
Only Python's standard library is needed:

    python3 scenes/textures/make_logo.py
"""

import math
import struct
import zlib
from pathlib import Path

SIZE = 256
SUPERSAMPLE = 4
BLACK_NM, WHITE_NM = 20.0, 150.0


def grey_for(nm: float) -> float:
    """The grey level in [0, 1] that the map reads as `nm`."""
    return (nm - BLACK_NM) / (WHITE_NM - BLACK_NM)


RING, LETTER = grey_for(50.0), grey_for(125.0)


def segment_distance(px, py, ax, ay, bx, by) -> float:
    """Distance from (px, py) to the segment from (ax, ay) to (bx, by)."""
    dx, dy = bx - ax, by - ay
    t = max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / (dx * dx + dy * dy)))
    return math.hypot(px - ax - t * dx, py - ay - t * dy)


def logo(x: float, y: float) -> float:
    """The grey at (x, y), both in [0, 1] from the top left."""
    # The ramp: the bottom eighth, black on the left to white on the right
    if y > 0.84:
        return min(max((x - 0.06) / 0.88, 0.0), 1.0) if 0.87 < y < 0.97 else 0.0
    cx, cy = 0.5, 0.42
    r = math.hypot(x - cx, y - cy)
    if 0.33 < r < 0.40:
        return RING
    # The N: two uprights and the diagonal between their ends
    stroke = 0.045
    strokes = [(0.39, 0.58, 0.39, 0.26), (0.61, 0.58, 0.61, 0.26), (0.39, 0.26, 0.61, 0.58)]
    if any(segment_distance(x, y, *s) < stroke for s in strokes):
        return LETTER
    return 0.0


def image() -> bytes:
    """The picture's rows, each with PNG's filter byte 0 in front."""
    rows = []
    n = SUPERSAMPLE
    for j in range(SIZE):
        row = bytearray(b"\x00")
        for i in range(SIZE):
            total = sum(
                logo((i + (a + 0.5) / n) / SIZE, (j + (b + 0.5) / n) / SIZE)
                for a in range(n)
                for b in range(n)
            )
            row.append(round(255 * total / (n * n)))
        rows.append(bytes(row))
    return b"".join(rows)


def write_png(path: Path, raw: bytes, comment: str) -> None:
    """An 8-bit grey PNG with a tEXt `Comment`."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", SIZE, SIZE, 8, 0, 0, 0, 0)
    text = chunk(b"tEXt", b"Comment\x00" + comment.encode("latin-1"))
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + text
                     + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


if __name__ == "__main__":
    out = Path(__file__).resolve().parent / "logo.png"
    comment = (f"thickness map, linear grey: black {BLACK_NM:g} nm, white {WHITE_NM:g} nm; "
               "made by scenes/textures/make_logo.py")
    write_png(out, image(), comment)
    print(f"wrote {out}")
