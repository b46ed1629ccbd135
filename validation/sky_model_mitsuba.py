#!/usr/bin/env python3
"""The Hošek–Wilkie sky and sun as Mitsuba 3.9.1's ``sunsky`` emitter gives them,
for newton's tests: writes ``tests/fixtures/sky_model_mitsuba.csv``.

Mitsuba 3's ``sunsky`` is an independent implementation of the same model
(Hošek & Wilkie 2012 for the sky, 2013 for the sun), from its own conversion of
the authors' data. This script evaluates it in the ``scalar_spectral`` variant
(float32, no LLVM needed) for every combination of sun elevation 5°, 20°, 45°,
70°, turbidity 2, 5, 9 and ground albedo 0, 0.5, and writes three kinds of row:

* ``sky``: the sky alone (``sun_scale = 0``) towards a few directions, at a few
  wavelengths, W m^-2 sr^-1 nm^-1;
* ``sun``: the sun alone (``sky_scale = 0``, ``complex_sun = true``: the 2013
  solar radiance function with limb darkening) at the disc's centre and at 0.5
  and 0.9 of its radius towards the zenith and sideways;
* ``sun_mean``: the sun alone with ``complex_sun = false``, Mitsuba's default:
  a uniform disc whose radiance is its tabulated irradiance over the disc's
  solid angle, at the centre;
* ``xyz``: the sky alone, CIE 1931 XYZ in newton's normalisation
  (X = sum L xbar / sum ybar over the 1 nm grid of 360-830 nm, docs/design.md
  section 2) with colour-science's colour-matching functions, from Mitsuba's
  radiance at every nanometre.

Conventions mapped here (docs/sky-model.md lists them):

* Mitsuba's sky is z-up; newton's y-up. A newton direction (x, y, z) is the
  Mitsuba direction (x, -z, y), a rotation, so every angle is kept. The sun is
  at newton azimuth 0: (cos e, sin e, 0). Directions are given in newton's
  frame by their elevation and their azimuth from the sun's.
* ``eval`` takes the direction of the ray that meets the emitter: ``si.wi`` is
  minus the direction looked at.
* The sun keeps Mitsuba's default aperture, 0.5358 deg (SUN_HALF_APERTURE,
  include/mitsuba/render/sunsky.h), at which Mitsuba applies no scale to the
  model's solar radiance. (Another aperture scales it by
  (1 - cos 0.2679 deg) / (1 - cos rho), which Mitsuba computes in float32,
  where 1 - cos rho ~ 1e-5 keeps only three or four digits: at newton's real
  Sun, 0.26648 deg, its factor comes out 1.6e-4 above the exact one.) The sun
  rows sample that disc, and newton's test builds its sky with the same
  radius and divides out its own scale.

Usage: ``python validation/sky_model_mitsuba.py [--check]``. The first run makes
``bench/race/.venv`` with mitsuba 3.9.1, numpy and colour-science (as
``bench/race/race.py`` does). ``--check`` compares with the committed file,
numbers to 1e-6 relative (float32 results, printed to 9 digits, may differ in
their last bits between CPUs).
"""

import argparse
import math
import os
import pathlib
import subprocess
import sys

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent
VENV = ROOT / "bench/race/.venv"
TARGET = ROOT / "tests/fixtures/sky_model_mitsuba.csv"
PACKAGES = ["mitsuba==3.9.1", "numpy", "colour-science==0.4.7"]

ELEVATIONS_DEG = [5.0, 20.0, 45.0, 70.0]
TURBIDITIES = [2.0, 5.0, 9.0]
ALBEDOS = [0.0, 0.5]
# (elevation, azimuth from the sun), degrees
SKY_DIRECTIONS = [(90.0, 0.0), (0.5, 45.0), (2.0, 180.0), (10.0, 0.0), (30.0, 90.0), (60.0, 180.0)]
WAVELENGTHS_NM = [320.0, 340.0, 400.0, 455.0, 560.0, 610.0, 700.0, 720.0]
COLOUR_DIRECTIONS = [(90.0, 0.0), (2.0, 180.0), (10.0, 0.0), (30.0, 90.0)]
MITSUBA_HALF_APERTURE_DEG = 0.5358 / 2
# (fraction of the radius, towards the zenith (0) or sideways (90))
SUN_POINTS = [(0.0, 0.0), (0.5, 0.0), (0.9, 0.0), (0.9, 90.0)]


def ensure_venv():
    if pathlib.Path(sys.prefix).resolve() == VENV.resolve():
        return
    python = VENV / "bin/python"
    if not python.exists():
        print(f"making {VENV} and installing {', '.join(PACKAGES)}", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(python), "-m", "pip", "install", "-q", *PACKAGES], check=True)
    os.execv(str(python), [str(python), __file__, *sys.argv[1:]])


def newton_direction(elevation_deg, azimuth_deg):
    """newton's unit vector, y up, azimuth from +x towards +z."""
    e, a = math.radians(elevation_deg), math.radians(azimuth_deg)
    return (math.cos(e) * math.cos(a), math.sin(e), math.cos(e) * math.sin(a))


def to_mitsuba(d):
    return (d[0], -d[2], d[1])


def sun_point(elevation_deg, fraction, towards_deg):
    """The direction `fraction` of the disc's radius from its centre, towards
    the zenith (0°) or sideways (90°), in newton's frame."""
    sun = newton_direction(elevation_deg, 0.0)
    up = newton_direction(elevation_deg + 90.0, 0.0)
    side = (0.0, 0.0, 1.0)
    g, t = math.radians(fraction * MITSUBA_HALF_APERTURE_DEG), math.radians(towards_deg)
    return tuple(sun[i] * math.cos(g) + (up[i] * math.cos(t) + side[i] * math.sin(t)) * math.sin(g) for i in range(3))


def emitter(mi, elevation_deg, turbidity, albedo, **extra):
    return mi.load_dict({
        "type": "sunsky",
        "sun_direction": list(to_mitsuba(newton_direction(elevation_deg, 0.0))),
        "turbidity": turbidity,
        "albedo": albedo,
        **extra,
    })


def radiance(mi, em, d, wavelengths):
    """Mitsuba's radiance looking along newton direction d, four wavelengths at a time."""
    si = mi.SurfaceInteraction3f()
    m = to_mitsuba(d)
    si.wi = mi.Vector3f(-m[0], -m[1], -m[2])
    out = []
    for i in range(0, len(wavelengths), 4):
        chunk = list(wavelengths[i:i + 4])
        si.wavelengths = chunk + [chunk[-1]] * (4 - len(chunk))
        value = em.eval(si)
        out += [float(value[k]) for k in range(len(chunk))]
    return out


def xyz(mi, em, d, cmf):
    import numpy as np
    lambdas = list(range(360, 831))
    l = np.array(radiance(mi, em, d, [float(x) for x in lambdas]))
    return (l @ cmf) / cmf[:, 1].sum()


def rows(mi, cmf):
    out = []
    for e in ELEVATIONS_DEG:
        for t in TURBIDITIES:
            for a in ALBEDOS:
                sky = emitter(mi, e, t, a, sun_scale=0.0)
                sun = emitter(mi, e, t, a, sky_scale=0.0, complex_sun=True)
                mean = emitter(mi, e, t, a, sky_scale=0.0)
                for de, da in SKY_DIRECTIONS:
                    d = newton_direction(de, da)
                    for lam, v in zip(WAVELENGTHS_NM, radiance(mi, sky, d, WAVELENGTHS_NM)):
                        out.append(("sky", e, t, a, d, lam, [v]))
                for fraction, towards in SUN_POINTS:
                    d = sun_point(e, fraction, towards)
                    for lam, v in zip(WAVELENGTHS_NM, radiance(mi, sun, d, WAVELENGTHS_NM)):
                        out.append(("sun", e, t, a, d, lam, [v]))
                d = newton_direction(e, 0.0)
                for lam, v in zip(WAVELENGTHS_NM, radiance(mi, mean, d, WAVELENGTHS_NM)):
                    out.append(("sun_mean", e, t, a, d, lam, [v]))
                for de, da in COLOUR_DIRECTIONS:
                    d = newton_direction(de, da)
                    out.append(("xyz", e, t, a, d, 0.0, list(xyz(mi, sky, d, cmf))))
    return out


def render():
    import colour
    import mitsuba as mi
    import numpy as np
    mi.set_variant("scalar_spectral")
    shape = colour.SpectralShape(360, 830, 1)
    cmf = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(shape).values
    lines = [
        f"# The Hošek–Wilkie sky and sun of Mitsuba {mi.__version__}'s sunsky emitter (scalar_spectral),",
        f"# colour-science {colour.__version__}, numpy {np.__version__}; written by validation/sky_model_mitsuba.py,",
        "# whose docstring gives the conventions. Directions in newton's frame (y up, sun at azimuth 0).",
        f"# Mitsuba's default sun_aperture, half-aperture {MITSUBA_HALF_APERTURE_DEG} deg.",
        "# kind,sun_elevation_deg,turbidity,albedo,dir_x,dir_y,dir_z,lambda_nm,value (xyz rows: X,Y,Z)",
    ]
    for kind, e, t, a, d, lam, values in rows(mi, cmf):
        fields = [kind, f"{e:g}", f"{t:g}", f"{a:g}", *(f"{c:.12f}" for c in d), f"{lam:g}"]
        lines.append(",".join(fields + [f"{v:.9g}" for v in values]))
    return "\n".join(lines) + "\n"


def same_numbers(a, b):
    if len(a.splitlines()) != len(b.splitlines()):
        return False
    for la, lb in zip(a.splitlines(), b.splitlines()):
        if la.startswith("#") or lb.startswith("#"):
            continue
        fa, fb = la.split(","), lb.split(",")
        if len(fa) != len(fb) or fa[0] != fb[0]:
            return False
        for x, y in zip(fa[1:], fb[1:]):
            x, y = float(x), float(y)
            if abs(x - y) > 1e-6 * max(abs(x), abs(y), 1e-30):
                return False
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed file; write nothing")
    args = parser.parse_args()
    ensure_venv()
    text = render()
    if args.check:
        ok = TARGET.exists() and same_numbers(TARGET.read_text(encoding="utf-8"), text)
        print(f"{TARGET.relative_to(ROOT)}: {'matches' if ok else 'DIFFERS'}")
        sys.exit(0 if ok else 1)
    TARGET.write_text(text, encoding="utf-8")
    print(f"wrote {TARGET.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
