#!/usr/bin/env python3
"""Writes the relief of hammered metal for scenes/hammered-titanium.toml, as a
bump map and as the normal map of the same relief:

- scenes/textures/hammered-height.png: 16-bit grey heights, black the
  deepest point of a dent and white the highest ridge;
- scenes/textures/hammered-normal.png: 8-bit RGB tangent-space normals,
  (R, G, B) = (x, y, z)/2 + 1/2, green towards the picture's top (the
  "OpenGL" convention newton reads), of that relief when white stands
  HEIGHT_OVER_TILE tile widths above black.

Each hammer blow leaves a shallow spherical dent, a paraboloid
h = d^2 / (2 R) about its centre; the surface is the lowest of the dents at
each point, so that the dents meet in ridges (a Voronoi pattern of bowls).
DENTS x DENTS blows, one in each cell of a grid, jittered by a fixed
pseudo-random sequence; distances wrap, so the picture tiles. The normals are
those of the analytic gradient of h, not finite differences of the
quantised picture. Only Python's standard library is needed:

    python3 scenes/textures/make_hammered.py
"""

import math
import struct
import zlib
from pathlib import Path

SIZE = 256
DENTS = 6
RADIUS = 0.25  # R of the dents' spheres, in tile widths
HEIGHT_OVER_TILE = 0.012  # the relief's full height over the tile's width


def centres():
    """The dents' centres in [0, 1)^2: a jittered grid (a linear
    congruential sequence with a fixed seed, so the picture is
    reproducible)."""
    state = 20261222
    out = []
    for j in range(DENTS):
        for i in range(DENTS):
            jitter = []
            for _ in range(2):
                state = (1103515245 * state + 12345) % 2**31
                jitter.append(state / 2**31)
            out.append(((i + 0.2 + 0.6 * jitter[0]) / DENTS, (j + 0.2 + 0.6 * jitter[1]) / DENTS))
    return out


def wrapped(d: float) -> float:
    """The signed difference d taken to [-1/2, 1/2): the tile repeats."""
    return (d + 0.5) % 1.0 - 0.5


def relief(x: float, y: float, dents):
    """h and its gradient (dh/dx, dh/dy) at (x, y), in tile widths, y up."""
    best = None
    for cx, cy in dents:
        dx, dy = wrapped(x - cx), wrapped(y - cy)
        h = (dx * dx + dy * dy) / (2.0 * RADIUS)
        if best is None or h < best[0]:
            best = (h, dx / RADIUS, dy / RADIUS)
    return best


def png(path: Path, width: int, height: int, colour_type: int, depth: int, rows):
    """A PNG of the given rows (bytes each, without the filter byte)."""
    raw = b"".join(b"\x00" + row for row in rows)

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", width, height, depth, colour_type, 0, 0, 0)
    path.write_bytes(
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 9))
        + chunk(b"IEND", b"")
    )


def main():
    dents = centres()
    # Texel centres at (i + 1/2)/SIZE; the first row is the top (y = 1)
    samples = [
        [relief((i + 0.5) / SIZE, 1.0 - (j + 0.5) / SIZE, dents) for i in range(SIZE)]
        for j in range(SIZE)
    ]
    top = max(h for row in samples for h, _, _ in row)
    heights, normals = [], []
    for row in samples:
        heights.append(b"".join(struct.pack(">H", round(65535 * h / top)) for h, _, _ in row))
        line = b""
        for _, gx, gy in row:
            # The picture's heights are h / top, HEIGHT_OVER_TILE tile widths
            # at white: the surface's slope is that scale times h's gradient
            scale = HEIGHT_OVER_TILE / top
            nx, ny, nz = -scale * gx, -scale * gy, 1.0
            norm = math.sqrt(nx * nx + ny * ny + nz * nz)
            line += bytes(round(255 * (c / norm * 0.5 + 0.5)) for c in (nx, ny, nz))
        normals.append(line)
    folder = Path(__file__).parent
    png(folder / "hammered-height.png", SIZE, SIZE, 0, 16, heights)
    png(folder / "hammered-normal.png", SIZE, SIZE, 2, 8, normals)


if __name__ == "__main__":
    main()
