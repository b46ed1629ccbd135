#!/usr/bin/env python3
"""Export Hošek & Wilkie's spectral sky and sun data into src/scene/sky_model/data.rs.

Reads ``validation/data/hosek_wilkie/ArHosekSkyModelData_Spectral.h``, the data
header of the authors' sample implementation, version 1.4a (22 February 2013),
committed byte for byte (its README names where it was taken from), and writes
its numbers as Rust statics, every value the same IEEE double that the C
compiler makes of the header's decimal text (Python's ``float`` reads it
correctly rounded, and ``repr`` writes the shortest text that reads back to it).

What the header holds, per wavelength band of 320, 360, ..., 720 nm (the
``dataset<nm>`` names), and how this script lays it out:

* ``dataset<nm>``: the sky's nine coefficients A-I (Hošek & Wilkie 2012)
  at the six control points of a quintic Bézier curve in the sun's elevation,
  for 2 ground albedos (0, 1) and 10 turbidities (1-10): the header's comments
  ``// albedo a, turbidity t`` open each block of 6 x 9 values, albedo-major.
  The header stores each control point's coefficients in the order
  A, B, C, D, E, F, G, I, H (its reference code reads the 8th as the weight
  of cos^(1/2) theta and the 9th as the anisotropy of chi); this script swaps
  the last two, so ``SKY_PARAMS[band][albedo][turbidity - 1][point]`` is
  [A, B, C, D, E, F, G, H, I] in the paper's order.
* ``datasetRad<nm>``: the radiance scale L_M (W m^-2 sr^-1 nm^-1) at the same
  six control points, for the same albedos and turbidities:
  ``SKY_RADIANCE[band][albedo][turbidity - 1][point]``.
* ``solarDataset<nm>``: the solar radiance function of Hošek & Wilkie 2013, 45
  cubic pieces in the elevation of the viewed point of the disc, for the 10
  turbidities, turbidity-major. The header stores each piece's coefficients
  from the cubic term down to the constant; this script reverses them, so
  ``SOLAR[band][turbidity - 1][piece]`` is [c0, c1, c2, c3] in ascending powers
  of the elevation above the piece's start. The order is checked here: with it
  the pieces join continuously (to the header's 7 significant digits); with the
  other they do not.
* ``limbDarkeningDataset<nm>``: the six coefficients of the limb-darkening
  polynomial in cos psi, ascending powers: ``LIMB_DARKENING[band]``.

Standard library only. Usage: ``python validation/export_sky_model.py
[--check]``; with ``--check`` nothing is written and the exit status is 1 if the
committed file differs from what would be written (the conversion is exact, so
the comparison is of the text).
"""

import argparse
import math
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
SOURCE = ROOT / "validation/data/hosek_wilkie/ArHosekSkyModelData_Spectral.h"
TARGET = ROOT / "src/scene/sky_model/data.rs"

BANDS_NM = list(range(320, 721, 40))
ALBEDOS, TURBIDITIES, POINTS, PARAMS = 2, 10, 6, 9
PIECES, ORDER, LD_COEFFS = 45, 4, 6
# The header's A, B, C, D, E, F, G, I, H -> the paper's A ... I
PAPER_ORDER = [0, 1, 2, 3, 4, 5, 6, 8, 7]


def read_arrays(text):
    """Every ``double name[] = { ... };`` of the header: name -> (values, the
    index of the value that follows each ``// albedo a, turbidity t`` comment)."""
    arrays = {}
    for m in re.finditer(r"double\s+(\w+)\[\]\s*=\s*\{(.*?)\};", text, re.S):
        values, marks = [], {}
        for line in m.group(2).splitlines():
            comment = re.search(r"//\s*albedo (\d), turbidity (\d+)", line)
            if comment:
                marks[(int(comment.group(1)), int(comment.group(2)))] = len(values)
            code = line.split("//")[0]
            values += [float(t) for t in code.split(",") if t.strip()]
        arrays[m.group(1)] = (values, marks)
    return arrays


def check_blocks(name, marks, block):
    """The comments open blocks of `block` values, albedo-major."""
    for a in range(ALBEDOS):
        for t in range(1, TURBIDITIES + 1):
            expected = (a * TURBIDITIES + t - 1) * block
            if marks.get((a, t)) != expected:
                sys.exit(f"{name}: block albedo {a}, turbidity {t} at {marks.get((a, t))}, not {expected}")


def take(arrays, name, count):
    values, marks = arrays[name]
    if len(values) != count:
        sys.exit(f"{name}: {len(values)} values, expected {count}")
    return values, marks


def sky_tables(arrays):
    params, radiance = [], []
    for nm in BANDS_NM:
        p, marks = take(arrays, f"dataset{nm}", ALBEDOS * TURBIDITIES * POINTS * PARAMS)
        check_blocks(f"dataset{nm}", marks, POINTS * PARAMS)
        r, marks = take(arrays, f"datasetRad{nm}", ALBEDOS * TURBIDITIES * POINTS)
        check_blocks(f"datasetRad{nm}", marks, POINTS)
        params.append([[[[p[(((a * TURBIDITIES + t) * POINTS + k) * PARAMS) + i] for i in PAPER_ORDER]
                         for k in range(POINTS)] for t in range(TURBIDITIES)] for a in range(ALBEDOS)])
        radiance.append([[[r[(a * TURBIDITIES + t) * POINTS + k] for k in range(POINTS)]
                          for t in range(TURBIDITIES)] for a in range(ALBEDOS)])
    return params, radiance


def piece_start(piece):
    """Where a piece of the solar radiance function starts: elevations
    (k/45)^3 pi/2 (Hošek & Wilkie 2013, the pieces are uniform in the cube
    root of the elevation)."""
    return (piece / PIECES) ** 3 * math.pi / 2


def solar_tables(arrays):
    solar = []
    for nm in BANDS_NM:
        s, _ = take(arrays, f"solarDataset{nm}", TURBIDITIES * PIECES * ORDER)
        bands = [[list(reversed(s[(t * PIECES + k) * ORDER:(t * PIECES + k + 1) * ORDER]))
                  for k in range(PIECES)] for t in range(TURBIDITIES)]
        check_continuity(nm, bands)
        solar.append(bands)
    return solar


def check_continuity(nm, bands):
    """Each cubic, at the end of its piece, gives the next piece's constant."""
    for t, pieces in enumerate(bands):
        for k in range(PIECES - 1):
            x = piece_start(k + 1) - piece_start(k)
            end = sum(c * x**i for i, c in enumerate(pieces[k]))
            start = pieces[k + 1][0]
            if abs(end - start) > 1e-5 * max(1.0, abs(start)):
                sys.exit(f"solarDataset{nm}: turbidity {t + 1}, pieces {k}/{k + 1} do not join: {end} vs {start}")


def limb_tables(arrays):
    return [take(arrays, f"limbDarkeningDataset{nm}", LD_COEFFS)[0] for nm in BANDS_NM]


def rows(nested, depth, indent):
    """Nested lists as Rust array literals, the innermost list on one line."""
    pad = "    " * indent
    if depth == 1:
        return pad + "[" + ", ".join(number(v) for v in nested) + "],"
    inner = "\n".join(rows(item, depth - 1, indent + 1) for item in nested)
    return f"{pad}[\n{inner}\n{pad}],"


def number(v):
    text = repr(v)
    return text if any(c in text for c in ".e") else text + ".0"


def static(doc, name, ty, nested, depth):
    body = "\n".join(rows(item, depth - 1, 1) for item in nested)
    return f"{doc}\n#[rustfmt::skip]\npub static {name}: {ty} = [\n{body}\n];\n"


def licence(text):
    m = re.search(r"/\*\s*(This source is published.*?DAMAGE\.)\s*\*/", text, re.S)
    lines = ["```text", *m.group(1).splitlines(), "```"]
    return "\n".join(("//! " + line).rstrip() for line in lines)


def render(text):
    arrays = read_arrays(text)
    params, radiance = sky_tables(arrays)
    solar, limb = solar_tables(arrays), limb_tables(arrays)
    n = len(BANDS_NM)
    parts = [
        "//! The coefficients of the Hošek–Wilkie sky and sun (generated data: do not edit).",
        "//!",
        "//! Written by `validation/export_sky_model.py` from",
        "//! `validation/data/hosek_wilkie/ArHosekSkyModelData_Spectral.h`, the data of",
        "//! L. Hošek and A. Wilkie's sample implementation, version 1.4a (2013-02-22),",
        "//! for \"An Analytic Model for Full Spectral Sky-Dome Radiance\", ACM TOG 31(4),",
        "//! 2012, and \"Adding a Solar-Radiance Function to the Hošek–Wilkie Skylight",
        "//! Model\", IEEE CG&A 33(3), 2013. The script's docstring says how the header's",
        "//! arrays map onto these; `validation/data/hosek_wilkie/README.md` names the",
        "//! source. The data are redistributed under the authors' licence:",
        "//!",
        licence(text),
        "",
        static("/// The model's wavelength bands, nm.", "BANDS_NM", f"[f64; {n}]", [[float(b) for b in BANDS_NM]], 2)
        .replace("[\n    [", "[").replace("],\n];", "];"),
        static("/// Per band, albedo (0, 1), turbidity (1–10) and Bézier control point, the\n"
               "/// sky's coefficients [A, B, C, D, E, F, G, H, I] (Hošek & Wilkie 2012).",
               "SKY_PARAMS", f"[[[[[f64; {PARAMS}]; {POINTS}]; {TURBIDITIES}]; {ALBEDOS}]; {n}]", params, 5),
        static("/// Per band, albedo, turbidity and Bézier control point, the radiance scale\n"
               "/// L_M of the sky, W·m⁻²·sr⁻¹·nm⁻¹ (Hošek & Wilkie 2012).",
               "SKY_RADIANCE", f"[[[[f64; {POINTS}]; {TURBIDITIES}]; {ALBEDOS}]; {n}]", radiance, 4),
        static("/// Per band, turbidity and piece, the solar radiance function's cubic in the\n"
               "/// elevation above the piece's start (radians), ascending powers, giving\n"
               "/// W·m⁻²·sr⁻¹·nm⁻¹ (Hošek & Wilkie 2013).",
               "SOLAR", f"[[[[f64; {ORDER}]; {PIECES}]; {TURBIDITIES}]; {n}]", solar, 4),
        static("/// Per band, the limb-darkening polynomial's coefficients in ascending powers\n"
               "/// of cos ψ (Hošek & Wilkie 2013).",
               "LIMB_DARKENING", f"[[f64; {LD_COEFFS}]; {n}]", limb, 2),
    ]
    return "\n".join(parts)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed file; write nothing")
    args = parser.parse_args()
    out = render(SOURCE.read_text(encoding="utf-8"))
    if args.check:
        same = TARGET.exists() and TARGET.read_text(encoding="utf-8") == out
        print(f"{TARGET.relative_to(ROOT)}: {'matches' if same else 'DIFFERS from'} {SOURCE.name}")
        sys.exit(0 if same else 1)
    TARGET.write_text(out, encoding="utf-8")
    print(f"wrote {TARGET.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
