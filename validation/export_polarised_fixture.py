#!/usr/bin/env python3
"""Write ``tests/fixtures/polarised_art_pixels.csv``: the S0-S3 values of a
few pixels of ART's polarised spectral EXR (``tests/fixtures/art/Polarised.exr``,
rendered by ART 2.0.4-dev, from colour-science 0.4.7's test resources) as
OpenImageIO reads them, for ``tests/spectral_exr_read.rs``.

OpenImageIO decodes the file on its own (it is not the ``exr`` crate newton
uses); the script finds the ``S0``-``S3`` channels by name, takes their
wavelengths from the names (``S0.400,000000nm``: decimal comma, nm), and
writes, for each pixel, each wavelength and each component, the float32
value as Python's ``repr`` of it widened to float64, which is exact: the
file's channels are 32-bit floats (asserted here), so newton must read the
same bits. Pixel (x, y): x from the left, y from the top (OpenImageIO's
and newton's order).

Usage: ``python validation/export_polarised_fixture.py [--check]`` in a
virtual environment with ``openimageio==3.2.2.0`` and ``numpy`` (the
validation venv). With ``--check`` the table is regenerated in memory and
compared with the committed file (text exactly, numbers exactly: they are
decoded, not computed); exit status 1 if they differ.
"""

import argparse
import io
import pathlib
import sys

import numpy as np
import OpenImageIO as oiio

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from fixture_compare import check_files, version_line, write_unless_same  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
EXR = ROOT / "tests" / "fixtures" / "art" / "Polarised.exr"
OUT = ROOT / "tests" / "fixtures" / "polarised_art_pixels.csv"
VERSION_LINE = version_line("# written by")

# Corners, the centre and a few pixels between (32 x 32 image)
PIXELS = [(0, 0), (31, 0), (0, 31), (31, 31), (16, 16), (10, 10), (5, 23), (27, 9)]


def read():
    image = oiio.ImageInput.open(str(EXR))
    if image is None:
        raise SystemExit(f"cannot open {EXR}: {oiio.geterror()}")
    spec = image.spec()
    names = list(spec.channelnames)
    formats = [str(f) for f in spec.channelformats] or [str(spec.format)] * len(names)
    pixels = image.read_image(format="float")
    image.close()
    assert pixels.shape == (spec.height, spec.width, len(names)), pixels.shape
    groups = {}
    for i, name in enumerate(names):
        prefix, _, rest = name.partition(".")
        if prefix in ("S0", "S1", "S2", "S3"):
            assert formats[i] == "float", (name, formats[i])
            assert rest.endswith("nm"), name
            groups.setdefault(prefix, []).append((float(rest[:-2].replace(",", ".")), i))
    for g in groups.values():
        g.sort()
    lambdas = [l for l, _ in groups["S0"]]
    for k in ("S1", "S2", "S3"):
        assert [l for l, _ in groups[k]] == lambdas, k
    handedness = spec.getattribute("polarisationHandedness")
    return spec, pixels, groups, lambdas, handedness


def render():
    spec, pixels, groups, lambdas, handedness = read()
    out = io.StringIO()
    out.write("# S0-S3 of pixels of tests/fixtures/art/Polarised.exr (ART 2.0.4-dev, from\n")
    out.write("#   colour-science 0.4.7's test resources) as OpenImageIO decodes them; float32\n")
    out.write(f"#   values widened to float64 (exact); {spec.width}x{spec.height} pixels, "
              f"polarisationHandedness = {handedness}.\n")
    out.write(f"# written by validation/export_polarised_fixture.py with OpenImageIO "
              f"{oiio.__version__}, numpy {np.__version__}\n")
    out.write("x,y,wavelength_nm,S0,S1,S2,S3\n")
    for x, y in PIXELS:
        for j, lam in enumerate(lambdas):
            values = [float(np.float32(pixels[y, x, groups[k][j][1]]))
                      for k in ("S0", "S1", "S2", "S3")]
            out.write(",".join([str(x), str(y), repr(lam)] + [repr(v) for v in values]) + "\n")
    return out.getvalue()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="compare with the committed fixture instead of writing it")
    args = parser.parse_args()
    text = render()
    if args.check:
        if check_files({OUT: text}, ROOT, 0.0, 0.0, VERSION_LINE):
            print("stale fixture (run validation/export_polarised_fixture.py):",
                  OUT.relative_to(ROOT))
            return 1
        print("tests/fixtures/polarised_art_pixels.csv matches OpenImageIO", oiio.__version__)
        return 0
    write_unless_same(OUT, text, ROOT, 0.0, 0.0, VERSION_LINE)
    return 0


if __name__ == "__main__":
    sys.exit(main())
