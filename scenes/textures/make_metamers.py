#!/usr/bin/env python3
"""Writes scenes/textures/metamers.exr, a spectral reflectance texture of
three metameric pairs, and tests/fixtures/metamers.csv, their colours under
D65 and A as colour-science computes them.

The picture is 3 x 2 patches of 8 x 8 texels, each inside a 1-texel border
of a dark grey, 30 x 20 texels in all. The top row holds three reflectances
of colour-science's "BabelColor Average" ColorChecker (light skin, blue sky,
neutral 6.5), sampled as published at 380-730 nm every 10 nm; below each,
its metamer under D65: the same spectrum plus a "metameric black", a sine
wave (periods in WAVES_NM, chosen among 60-350 nm for the largest
difference under A) with the part removed that D65 and the CIE 1931
observer see (Wyszecki & Stiles, Color Science, 2nd ed., section 3.8.5), so
the pair has the same XYZ under D65 and under illuminant A differs by
CIE 2000 colour differences of about 11, 13 and 15.

"The same XYZ" is meant the way newton integrates (docs/design.md section 2):
the channels are linear between their wavelengths and, in a texture, hold
their end values outside them (docs/scene-format.md 6.1); XYZ is the sum on
the 1 nm grid of 360-830 nm of rho(l) S(l) cmf(l) over the sum of S(l)
ybar(l). The black is made orthogonal to D65 x cmf on that grid, so the
pair's XYZ under D65 agree to rounding.

The file is written by colour-science's write_spectral_image_Fichet2021
(reflectance channels T.<l>nm, float32, OpenImageIO), the reader that
newton's texture loader is meant to agree with. Needs colour-science,
numpy and OpenImageIO (the validation venv).

    python3 scenes/textures/make_metamers.py            # write both
    python3 scenes/textures/make_metamers.py --check    # compare, write nothing (CI)
"""

import sys
from pathlib import Path

import colour
import numpy as np

ROOT = Path(__file__).resolve().parent.parent.parent
CHART = "BabelColor Average"
PATCHES = ["light skin", "blue sky", "neutral 6.5 (.44 D)"]
PATCH, BORDER = 8, 1
BORDER_REFLECTANCE = 0.03
SHAPE = colour.SpectralShape(360, 830, 1)
WAVES_NM = (150.0, 250.0, 150.0)


def illuminant(name: str) -> np.ndarray:
    """The illuminant on the 1 nm grid as newton holds it (validation/export_tables.py)."""
    if name == "A":
        return colour.sd_CIE_standard_illuminant_A(SHAPE).values
    return colour.SDS_ILLUMINANTS[name].copy().align(SHAPE).values


def cmfs() -> np.ndarray:
    return colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(SHAPE).values


def on_grid(wavelengths: np.ndarray) -> np.ndarray:
    """The matrix L taking a spectrum's values at `wavelengths` to the 1 nm
    grid: linear between them, the end values held beyond them."""
    grid = SHAPE.wavelengths
    eye = np.eye(len(wavelengths))
    return np.stack([np.interp(grid, wavelengths, eye[k]) for k in range(len(wavelengths))], 1)


def xyz(values: np.ndarray, wavelengths: np.ndarray, name: str) -> np.ndarray:
    """XYZ of a reflectance under an illuminant, colour-science's
    sd_to_XYZ by integration on the 1 nm grid (divided by 100)."""
    sd = colour.SpectralDistribution(dict(zip(wavelengths, values)))
    sd = sd.copy().align(SHAPE, interpolator=colour.LinearInterpolator,
                         extrapolator_kwargs={"method": "Constant"})
    light = colour.SpectralDistribution(dict(zip(SHAPE.wavelengths, illuminant(name))))
    observer = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(SHAPE)
    return colour.sd_to_XYZ(sd, observer, light, method="Integration") / 100.0


def metamer(base: np.ndarray, wavelengths: np.ndarray, wave_nm: float) -> np.ndarray:
    """`base` plus the largest metameric black (under D65) of a sine wave of
    period `wave_nm` that keeps the reflectance within [0.02, 0.98]."""
    seen = (illuminant("D65")[:, None] * cmfs()).T @ on_grid(wavelengths)
    wave = np.sin(2 * np.pi * (wavelengths - wavelengths[0]) / wave_nm)
    black = wave - seen.T @ np.linalg.solve(seen @ seen.T, seen @ wave)
    room = np.where(black > 0, (0.98 - base) / black, (0.02 - base) / np.minimum(black, -1e-12))
    return base + 0.95 * room.min() * black


def picture() -> tuple[np.ndarray, np.ndarray, list]:
    """The texels (rows, columns, bands), the wavelengths and the six
    patches' spectra (top row, then bottom row)."""
    chart = colour.SDS_COLOURCHECKERS[CHART]
    wavelengths = chart[PATCHES[0]].wavelengths
    tops = [chart[p].values for p in PATCHES]
    bottoms = [metamer(b, wavelengths, w) for b, w in zip(tops, WAVES_NM)]
    cell = PATCH + 2 * BORDER
    texels = np.full((2 * cell, 3 * cell, len(wavelengths)), BORDER_REFLECTANCE)
    for row, spectra in enumerate([tops, bottoms]):
        for col, s in enumerate(spectra):
            texels[row * cell + BORDER:(row + 1) * cell - BORDER,
                   col * cell + BORDER:(col + 1) * cell - BORDER] = s
    return texels, wavelengths, tops + bottoms


def write_exr(path: Path, texels: np.ndarray, wavelengths: np.ndarray) -> None:
    """The texels as T.<l>nm channels, through colour-science's writer."""
    from colour.io import Specification_Fichet2021, write_spectral_image_Fichet2021

    rows, cols, bands = texels.shape
    msds = colour.MultiSpectralDistributions(
        dict(zip(wavelengths, texels.reshape(-1, bands).T)))
    spec = Specification_Fichet2021(is_emissive=False)
    write_spectral_image_Fichet2021(msds, path, "float32", spec, shape=(rows, cols, bands))


def fixture_text(wavelengths: np.ndarray, spectra: list) -> str:
    """The six patches' XYZ and linear sRGB under D65 and A, as CSV."""
    srgb = colour.RGB_COLOURSPACES["sRGB"].matrix_XYZ_to_RGB
    lines = [
        "# Colours of the six patches of scenes/textures/metamers.exr (row, column from",
        "# the top left; row 1 the metamers of row 0 under D65) lit by D65 and by A, each",
        "# illuminant at Y = 1, CIE 1931 2 deg: XYZ by colour.sd_to_XYZ(method='Integration')",
        "# on 360-830 nm at 1 nm, the spectrum linear between its samples and held beyond",
        "# them; linear sRGB by colour's sRGB matrix, no chromatic adaptation.",
        f"# Written by scenes/textures/make_metamers.py, colour-science {colour.__version__}.",
        "row,column,illuminant,X,Y,Z,R,G,B",
    ]
    for k, s in enumerate(spectra):
        for name in ("D65", "A"):
            x = xyz(s, wavelengths, name)
            rgb = srgb @ x
            numbers = ",".join(f"{v:.6f}" for v in [*x, *rgb])
            lines.append(f"{k // 3},{k % 3},{name},{numbers}")
    return "\n".join(lines) + "\n"


def check(exr: Path, csv: Path, texels: np.ndarray, text: str) -> bool:
    """True if the committed files hold what this script would write, to
    the last bits numpy's results may differ in between CPUs: the fixture's
    numbers (written to 6 decimals) within 2e-6, its comments the same but
    for the version line, and the picture's reflectances as colour-science
    reads them back within 1e-6 (float32 of values up to 1)."""
    from colour.io import read_spectral_image_Fichet2021

    def parts(t: str):
        lines = [l for l in t.splitlines() if not l.startswith("# Written")]
        rows = [l.split(",") for l in lines if l[0].isdigit()]
        numbers = np.array([[float(v) for v in r[3:]] for r in rows])
        return [l for l in lines if not l[0].isdigit()], [r[:3] for r in rows], numbers

    (head, keys, values), (want_head, want_keys, want) = parts(csv.read_text()), parts(text)
    same_csv = head == want_head and keys == want_keys and np.allclose(values, want, 0, 2e-6)
    _, read = read_spectral_image_Fichet2021(exr)["T"]
    same_exr = read.shape == texels.shape and np.allclose(read, texels, 0, 1e-6)
    for ok, name in [(same_csv, csv), (same_exr, exr)]:
        print(f"{'ok' if ok else 'DIFFERS'}: {name.relative_to(ROOT)}")
    return same_csv and same_exr


if __name__ == "__main__":
    texels, wavelengths, spectra = picture()
    out = ROOT / "scenes" / "textures" / "metamers.exr"
    csv = ROOT / "tests" / "fixtures" / "metamers.csv"
    text = fixture_text(wavelengths, spectra)
    if "--check" in sys.argv[1:]:
        sys.exit(0 if check(out, csv, texels, text) else 1)
    write_exr(out, texels, wavelengths)
    csv.write_text(text)
    print(f"wrote {out} ({out.stat().st_size} bytes) and {csv}")
