#!/usr/bin/env python3
"""Converts a Poly Haven HDRI from the npm package @pmndrs/assets into a
Radiance HDR file that newton reads.

    npm pack @pmndrs/assets@1.7.0 && tar xzf pmndrs-assets-1.7.0.tgz
    python3 scenes/hdri/convert_pmndrs.py package/hdri/studio.exr.js scenes/hdri/studio.hdr

The package holds each map as a JavaScript module exporting a data URI of
an OpenEXR (512 × 256, half float, DWAB-compressed). DWAB is lossy and not
read by the OpenEXR crate newton uses, so the picture is decoded here with
OpenImageIO (`pip install openimageio`), its values below zero (DWAB's
ringing next to the bright lamps) set to 0, and written as RGBE.
"""

import base64
import os
import sys

import numpy as np
import OpenImageIO as oiio


def main(module: str, out: str) -> None:
    text = open(module, encoding="ascii").read()
    data = text.split("base64,", 1)[1].split("'", 1)[0]
    exr = out + ".tmp.exr"
    with open(exr, "wb") as f:
        f.write(base64.b64decode(data))
    pixels = oiio.ImageBuf(exr).get_pixels(oiio.FLOAT)
    if pixels is None or pixels.ndim != 3 or pixels.shape[2] < 3:
        sys.exit(f"{module}: not an RGB picture")
    rgb = np.maximum(pixels[:, :, :3], 0.0)
    spec = oiio.ImageSpec(rgb.shape[1], rgb.shape[0], 3, oiio.FLOAT)
    target = oiio.ImageOutput.create(out)
    if target is None or not target.open(out, spec):
        sys.exit(f"cannot write {out}: {oiio.geterror()}")
    target.write_image(rgb)
    target.close()
    os.remove(exr)
    print(f"{out}: {rgb.shape[1]} × {rgb.shape[0]}, max {rgb.max():.1f}, mean {rgb.mean():.3f}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
