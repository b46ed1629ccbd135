#!/usr/bin/env python3
"""The newton–Mitsuba 3 race: the same scenes rendered by both, side by side.

    python3 bench/race/race.py            # everything (about an hour on 2 cores)
    python3 bench/race/race.py --quick    # smaller images and fewer samples
    python3 bench/race/race.py --scenes glass-rough-05 --height-correlated
                                          # Mitsuba with newton's masking-shadowing

The first run makes a virtual environment in bench/race/.venv and installs
Mitsuba 3.9.1 and numpy into it with pip; the script then runs itself inside
it. Mitsuba's `llvm_ad_spectral` variant needs LLVM 19's shared library
(Debian/Ubuntu: `apt-get install libllvm19`; the LLVM 14 and 15 libraries
some systems carry are refused or crash on the first kernel); without it the
script says so and races `scalar_spectral` only.

Every scene is described once (`SCENES`) and written both as a newton TOML
file and as a Mitsuba scene dictionary with the same camera, lights,
materials, resolution, pixel filter (a one-pixel box) and depth. What has to
be said to make them the same:

- Mitsuba's default exterior index is air's (1.000277): `ext_ior = 1.0`.
- Spectra: Mitsuba's `d65` and newton's `named = "D65"` are both the CIE
  illuminant normalised to luminance Y = 1 before the scale; reflectances
  are `uniform` spectra; copper and gold are newton's own Johnson & Christy
  tables (spectra/metals/Cu.csv, Au.csv) handed to Mitsuba as `irregular`
  spectra, so the comparison tests the renderers, not two data sets.
- The rough metals ("copper-rough": the "copper" scene with GGX alpha 0.25;
  "gold-rough": gold, alpha 0.05): newton's conductor `roughness` is the
  GGX alpha, isotropic, the same number as Mitsuba's `roughconductor`
  `alpha` (`distribution = "ggx"`, `sample_visible = true`). Neither adds
  energy compensation for multiple scattering between microfacets. They
  differ in the masking-shadowing term: Mitsuba 3.9.1's
  `MicrofacetDistribution::G` is the separable Smith G1(wi)·G1(wo)
  (include/mitsuba/render/microfacet.h), newton's the height-correlated
  one (Heitz 2014), which is never smaller; the two differ most at grazing
  angles and large alpha, so "copper-rough" is slightly brighter in newton
  at the sphere's rim: Mitsuba's own roughconductor rewritten with the
  height-correlated G (a Python BSDF; the separable one reproduces the
  built-in to 1e-10) is 0.35 % brighter in the outer ring of the sphere,
  0.07 % over it and 0.03 % over the image, well below the noise the
  difference check sees; at gold's alpha 0.05 it is 0.004 % at the rim.
- The rough glasses ("glass-rough-015" and "glass-rough-05": the "glass"
  scene with GGX alpha 0.15 and 0.5): newton's dielectric `roughness`
  against Mitsuba's `roughdielectric` (`distribution = "ggx"`, Mitsuba's
  default being Beckmann; `sample_visible = true`), the same index 1.5 and
  `ext_ior = 1.0`. Both are Walter et al.'s (2007) single-scattering BSDF
  with the Fresnel reflectance at the microfacet's angle; both sample a
  visible normal and then reflect with probability F, refract otherwise, and
  even where they chose differently the choice only changes the noise, not
  the expected image. The masking-shadowing term differs as for the rough
  metals (Mitsuba's separable G1·G1, newton's height-correlated
  1/(1 + Λi + Λo), never smaller), so newton's rough glass is brighter at
  grazing angles, and at alpha 0.5 the race sees it: in the 256×256, 1024-spp
  renders newton is 2.1 % brighter over the sphere (the pixels within 0.95
  of its radius), 3.6 % between 0.7 and 0.95 of its radius and 0.22 % over
  the image, and the 8×8-block ratio is 1.92. `--height-correlated` renders
  Mitsuba's rough BSDFs with newton's G instead (`height_correlated_g`, a
  Python BSDF around the built-in; `llvm_ad_spectral` only), and then the
  two agree: −0.11 ± 0.06 % over the sphere, blocks 1.05. At alpha 0.15 the
  difference is below the noise (+0.07 ± 0.09 % over the sphere, blocks
  1.06). Neither compensates the energy lost between the microfacets
  (newton's `multiple_scattering` is off, its default; bench/race/furnace.py
  measures the loss). The transport conventions differ (newton carries L/n²,
  Mitsuba scales radiance by 1/η² at each refraction) but agree wherever a
  path starts and ends in air.
- The floor: newton's infinite plane with its checker in metres; in Mitsuba
  a 100 m square whose checkerboard `to_uv` scale makes the same 0.5 m
  squares in the same places, and a 20 km one 1 mm below it out to the
  horizon (its edge is 0.007° below it, less than a pixel); see `floor`.
- The environment map ("envmap-copper", "envmap-studio"):
  scenes/hdri/studio.hdr as newton's `[background] type = "envmap"` and
  Mitsuba's `envmap` (`filename`, the same `scale`; newton's `rotate` as
  its `to_world`, identity by default). Both read the RGBE file alike
  (mantissa · 2^(e − 136), no half-unit offset: Mitsuba's Bitmap matches a
  plain decoder bit for bit), both take a direction d to u = atan2(d_x,
  −d_z)/2π, v = acos(d_y)/π, y up, and both make an RGB texel an
  illuminant, the Jakob–Hanika sigmoid of rgb/(2 max) times 2 max times D65
  of luminance 1: on uniform maps, camera rays only, they agree to 0.05 %
  for grey, 0.3 % for a red (0.3, 0.05, 0.02) and within 1.5 % in the weak
  channels of a saturated blue (0.02, 0.05, 0.4) (the two renderers'
  sigmoid fits). The frame was checked with a smooth copper sphere under the
  control map below (128×128, 256 spp, two seeds each): MAD / noise 1.10
  (8×8 blocks 1.15) in the same frame, 1.05 (0.95) with both maps turned
  90° about y, 1.10 (0.86) with both turned 30° about x; newton's turned by
  2° alone gives 1.69 (1.43), newton's mirrored 6.94 (24.4).
  They interpolate differently, in two ways (Mitsuba's
  src/emitters/envmap.cpp, `eval_spectrum`). Mitsuba puts row j at
  v = j/(h − 1), its first and last rows on the poles, newton at the
  texel's centre, (j + ½)/h: Mitsuba's picture is stretched by h/(h − 1)
  about the horizon, by up to half a row (0.35° here) at the poles. And in
  its spectral variants Mitsuba interpolates the corners' sigmoid spectra
  s and their amplitudes a = 2 max apart and multiplies the two,
  (Σ w s)(Σ w a), where newton's radiance is bilinear, Σ w s a. They agree
  where neighbours share a colour; next to a black texel (sigmoid 0)
  Mitsuba's radiance falls quadratically, not linearly. The studio map has
  553 black texels (convert_pmndrs.py sets DWAB's small negative values to
  0), some beside its lamps, and colours change at the lamps' edges.
  Modelled on the map in numpy (4·10⁶ uniform directions), the second
  makes Mitsuba's mean radiance over the sphere 1.99 % lower and the
  irradiance of an upward-facing surface 2.64 % lower, the first 0.18 %
  and 0.47 % higher (with the black texels a 1e-6 grey the second is
  0.50 % and 0.66 %); Mitsuba's renders of the map alone follow that model
  (within 0.8 % in every eighth of the image, mostly 0.2 %). The race sees
  it: newton's images are about 2 % brighter and the blocks disagree.
  "envmap-studio-grey" is the control, the same scene under a map the
  script writes from the studio map (`grey_rows_map`): grey texels, none
  black, so that s is the same everywhere and the two interpolations are
  one, and each row repeated 8 times, which shrinks the row offset
  eightfold (to 0.06 of a row of the original). There the two agree.
- The Hošek–Wilkie sky ("sky-model"): newton's `[background] type =
  "sky_model"` against Mitsuba's `sunsky` (`SKY`: the sun 30° high at
  newton azimuth 45°, turbidity 3, albedo 0.3), lighting a grey and a rough
  copper sphere on the floor. Mitsuba's sky is z up in its own frame:
  `to_world` turns it by −90° about x, and `sun_direction` is in the world
  frame. Both suns are the 2013 limb-darkened one (Mitsuba's `complex_sun`)
  on the same disc, Mitsuba's default aperture (radius 0.2679°, newton's
  `sun_radius_deg`); newton keeps the real Sun's irradiance on any disc
  and Mitsuba that of its own default disc, so Mitsuba's `sun_scale` is
  the ratio of the two discs' solid angles, (1 − cos 0.26648°)/(1 − cos
  0.2679°). docs/sky-model.md has the other conventions, and the emitters'
  radiance compared direction by direction (tests/fixtures/sky_model_mitsuba.csv).
- The image texture ("textured-chart"): scenes/textures/colorchecker.png
  on a diffuse 2 m card (`CARD`, `card`), alone in a D65 background of
  radiance 1, so that each pixel of the card is the texture's reflectance
  under D65; newton's `{ type = "image" }` against Mitsuba's `bitmap`
  (`filter_type = "bilinear"`, `wrap_mode = "clamp"`). Both decode the PNG
  from sRGB, read texel centres at (i + ½)/w, turn every texel into a
  Jakob–Hanika sigmoid at load and blend the four texels' spectra
  bilinearly. The card shows the chart's top-left 2 × 2 cells (80 × 80
  texels), magnified (a texel is about 5 pixels of the race image, 2.6 of
  the reference), so that newton's MIP lookup reads level 0 and is the same
  bilinear lookup. newton's picture has its top at v = 1, Mitsuba's
  bitmap reads it from the top at v = 0: the rectangle's `to_uv` flips v
  (with the flip left out the card shows the chart's bottom-left cells,
  white and blue where dark skin and orange belong). The two differ in the
  upsampling tables: newton's texels use its 32³ table interpolated
  trilinearly, Mitsuba's its 64³ one, and on this chart newton's round trip
  is further from the picture: dark skin 1.3–1.6 % darker than its linear
  sRGB, orange's blue 3.4 % (a numpy model of newton's table lookup gives
  the render's patch colours to 10⁻⁴), Mitsuba's render 0.3–0.4 % and 1.7 %. In the
  256×256, 1024-spp renders newton's dark skin is 1.0–1.4 % below
  Mitsuba's and orange's blue 2.1 % (noise ±0.03 %); the other two patches
  within 0.3 %, and the background within noise. The 8×8 blocks see it
  (1.55 over the image: 2.36 on the card, 1.09 on the background).
- Normal and bump maps ("bump-card", "normal-card"): the hammered relief
  of scenes/textures/make_hammered.py once over the 2 m card (`RELIEF`),
  rough copper (GGX α 0.1) under the studio map, seen from a little above
  its normal: newton's `bump_map` (`height_m` 0.024, white) against
  Mitsuba's `bumpmap` (`scale` 0.024, a raw bitmap), and newton's
  `normal_map` against Mitsuba's `normalmap` (a raw bitmap of the same
  relief's normals). Both compute a bump map's normal alike (the tangents
  tilted by the exact gradient of the bilinear blend), read a normal map
  linearly with x along ∂p/∂u and green towards the picture's top (here
  +y on the card, with the same `to_uv` flip as the chart's), and drop a
  sampled direction that the tilted and the geometric normal put on
  different sides. They differ where the view falls behind a tilted
  normal: Mitsuba mirrors the tilt (`flip_invalid_normals`), newton turns
  the normal towards the geometric one (Keller et al. 2017); at the card's
  tilts (at most about 11°) and this view neither happens.
- Depth: both count path segments (`max_depth` 1 sees only emitters).
- The path tracer: newton's `[render.path]` is set to Mitsuba's algorithm,
  one shadow ray per vertex to an emitter (the lamp or the sky) chosen
  uniformly, and Russian roulette from the fifth surface vertex on
  (`rr_depth = 5` in both), so that equal spp means equal work per sample
  of the same estimator. newton's default sends a shadow ray to every
  emitter, which costs more per sample and gives less noise.
- The Whitted scenes: newton's Whitted tree with point lights against
  Mitsuba's path tracer. They compute the same image where every path
  Mitsuba can find is one the tree traces: a point light is a delta, so
  Mitsuba's paths end in a shadow ray from a diffuse vertex; the tree traces
  exactly the camera → specular chain → diffuse → light paths. The scenes
  therefore have a black background (the tree does not gather sky light at
  diffuse surfaces), opaque shadow rays (Mitsuba's shadow rays stop at
  glass), no contribution cut-off, and a depth that stops Mitsuba at the
  specular chains the tree follows (Mitsuba depth = tree depth + 2), which
  also rules out diffuse → specular → diffuse paths with the copper
  sphere. With the glass sphere one such family survives at that depth:
  the floor lit by the lamp's image in the sphere's outer surface (R ≈ 4 %,
  over the small solid angle the sphere fills); the difference check
  reports its size.

Per scene the script reports both renderers' render time (median of
`--runs`), Msamples/s and the ratio at equal spp; the time each needs to
reach the same RMSE against a reference (both renderers' long renders
averaged), extrapolated from the error at the race spp with RMSE ∝ 1/√spp;
and whether the two long renders agree: the mean absolute difference of the
two, against what noise alone gives (from two seeds of each). For the
path-traced scenes it also times newton's default estimator (a shadow ray
to every emitter) and its equal-error time. For the mesh scene it also
reports newton's scene load + BVH build, and its BVH build alone, against
Mitsuba's `load_dict` (which reads the mesh and builds its BVH in one call,
so its build cannot be timed apart).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
VENV = HERE / ".venv"
OUT = HERE / "out"
MITSUBA = "mitsuba==3.9.1"


def ensure_venv(script: str | Path = __file__) -> None:
    """Re-runs `script` (this one unless another script that imports this
    module says otherwise) inside bench/race/.venv, making it first."""
    if Path(sys.prefix).resolve() == VENV.resolve():
        return
    python = VENV / "bin" / "python"
    if not python.exists():
        print(f"making {VENV} and installing {MITSUBA} and numpy with pip", flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run(
            [str(python), "-m", "pip", "install", "-q", MITSUBA, "numpy"], check=True
        )
    os.execv(str(python), [str(python), str(script), *sys.argv[1:]])


# ---------------------------------------------------------------------------
# The scenes, once


@dataclass
class Scene:
    """One race scene, in terms both renderers can express."""

    name: str
    integrator: str  # newton's: "path" or "whitted"
    newton_depth: int
    mitsuba_depth: int
    spheres: list = field(default_factory=list)  # (material, centre, radius)
    mesh: dict | None = None  # {"ply": path, "scale", "translate", "material"}
    sphere_light: bool = True  # the small spherical area light
    point_light: bool = False
    background: float = 0.05  # D65 scale; 0 = black
    whitted: bool = False
    envmap: dict | None = None  # {"path", "scale"}: the background instead
    sky: dict | None = None  # `SKY`: the Hošek–Wilkie sky instead
    card: dict | None = None  # {"half", "crop"}: the textured card (`CARD`)
    camera: dict | None = None  # CAMERA unless said
    floor: bool = True  # the checkerboard floor
    relief: dict | None = None  # {"kind", "path", "height_m"}: the card is
    # rough copper with this normal ("normal") or bump ("bump") map

    @property
    def one_emitter(self) -> bool:
        """Lit by one emitter only, where newton's two light samplers are
        the same estimator."""
        return (self.sphere_light + self.point_light
                + (self.background > 0 or self.envmap is not None
                   or self.sky is not None)) == 1


# Russian roulette from the fifth surface vertex on: Mitsuba's default,
# set in both renderers
RR_DEPTH = 5
CAMERA = dict(position=[0.0, 1.2, 4.5], look_at=[0.0, 0.6, 0.0], fov_deg=40.0)
# The textured card ("textured-chart"): a 2 m square at z = 0 facing +z, its
# texture scenes/textures/colorchecker.png (240 × 160 texels, 6 × 4 cells of
# 40) cropped to the top-left 2 × 2 cells (80 × 80 texels: dark skin, light
# skin over orange, purplish blue), `crop` = (u0, v0, u1, v1) in newton's
# (u, v), the picture's top at v = 1. Seen straight on from CARD_CAMERA, a
# texel covers about 5 pixels of the 512-pixel race image (2.6 of the
# 256-pixel reference, 1.3 of the --quick one's 128): magnified, so that
# newton's MIP lookup reads level 0, bilinearly, as Mitsuba's bitmap does
CARD = dict(path=ROOT / "scenes/textures/colorchecker.png", half=1.0,
            crop=(0.0, 0.5, 1.0 / 3.0, 1.0))
CARD_CAMERA = dict(position=[0.0, 0.0, 3.4], look_at=[0.0, 0.0, 0.0], fov_deg=40.0)
# The hammered relief (scenes/textures/make_hammered.py) once over the
# whole card: as heights up to 0.024 m at white (the script's normal map is
# of a relief 0.012 of its tile's width high: 0.024 m over the 2 m card),
# and as that normal map; on rough copper, seen from a little above
RELIEF_CARD = dict(CARD, crop=(0.0, 0.0, 1.0, 1.0))
RELIEF_ALPHA = 0.1
BUMP = dict(kind="bump", path=ROOT / "scenes/textures/hammered-height.png", height_m=0.024)
NORMALS = dict(kind="normal", path=ROOT / "scenes/textures/hammered-normal.png")
RELIEF_CAMERA = dict(position=[0.0, 0.9, 3.3], look_at=[0.0, 0.0, 0.0], fov_deg=40.0)
# The Hošek–Wilkie sky ("sky-model"): the sun 30° high, behind the camera
# on its right, a clear day; newton's `sky_model` against Mitsuba's `sunsky`
SKY = dict(elevation_deg=30.0, azimuth_deg=45.0, turbidity=3.0, albedo=0.3)
REAL_SUN_RADIUS_DEG = 0.26648  # newton's default disc, the real Sun's
SUNSKY_RADIUS_DEG = 0.5358 / 2  # Mitsuba's default sun_aperture, halved
LAMP = dict(center=[1.5, 3.0, 1.5], radius=0.3, d65=10.0)
POINT = dict(position=[1.5, 3.0, 1.5], d65=12.0)
FLOOR = dict(even=0.7, odd=0.2, size=0.5, near=50.0, far=1.0e4, far_drop=1e-3)
# The studio map (scenes/hdri/studio.hdr), in its own frame in both renderers:
# the round lamp to the camera's right, the softbox behind it on the left
STUDIO = dict(path=ROOT / "scenes/hdri/studio.hdr", scale=0.25)
# The control: the studio map as grey (each texel its luminance, at least
# 1e-6) with every row repeated 8 times, where Mitsuba's envmap and newton's
# agree texel for texel (see the docstring); `grey_rows_map` writes it
STUDIO_GREY = dict(path=OUT / "studio-grey-rows8.hdr", scale=0.25,
                   source=STUDIO["path"], rows=8)


def scenes(mesh_path: Path) -> list[Scene]:
    sphere = ([0.0, 0.6, 0.0], 0.6)
    # A diffuse and a rough copper sphere side by side, under a map or the sky
    pair = [("grey", [-0.65, 0.55, 0.0], 0.55), ("copper-rough", [0.65, 0.55, 0.0], 0.55)]
    return [
        Scene("glass", "path", 16, 16, spheres=[("glass", *sphere)]),
        Scene("copper", "path", 16, 16, spheres=[("copper", *sphere)]),
        Scene("copper-rough", "path", 16, 16, spheres=[("copper-rough", *sphere)]),
        Scene("gold-rough", "path", 16, 16, spheres=[("gold-rough", *sphere)]),
        Scene("glass-rough-015", "path", 16, 16, spheres=[("glass-rough-015", *sphere)]),
        Scene("glass-rough-05", "path", 16, 16, spheres=[("glass-rough-05", *sphere)]),
        Scene(
            "glass-whitted", "whitted", 2, 4, spheres=[("glass", *sphere)],
            sphere_light=False, point_light=True, background=0.0, whitted=True,
        ),
        Scene(
            "copper-whitted", "whitted", 1, 3, spheres=[("copper", *sphere)],
            sphere_light=False, point_light=True, background=0.0, whitted=True,
        ),
        Scene(
            "mesh-1M", "path", 2, 2,
            mesh=dict(ply=mesh_path, scale=0.6, translate=[0.0, 0.63, 0.0]),
        ),
        # Under the environment map alone: a smooth copper mirror, which
        # shows the map's orientation, and a diffuse and a rough copper sphere
        Scene("envmap-copper", "path", 16, 16, spheres=[("copper", *sphere)],
              sphere_light=False, background=0.0, envmap=STUDIO),
        Scene(
            "envmap-studio", "path", 16, 16,
            spheres=pair,
            sphere_light=False, background=0.0, envmap=STUDIO,
        ),
        Scene(
            "envmap-studio-grey", "path", 16, 16,
            spheres=pair,
            sphere_light=False, background=0.0, envmap=STUDIO_GREY,
        ),
        # An image texture: the colour chart on a diffuse card, alone in a
        # D65 background of radiance 1, so that every pixel of the card is
        # the texture's reflectance under D65
        Scene("textured-chart", "path", 16, 16, sphere_light=False, background=1.0,
              card=CARD, camera=CARD_CAMERA, floor=False),
        # The Hošek–Wilkie sky alone: a grey and a rough copper sphere on the
        # floor, lit by the sky and its sun
        Scene(
            "sky-model", "path", 16, 16,
            spheres=pair,
            sphere_light=False, background=0.0, sky=SKY,
        ),
        # Normal and bump maps: the hammered relief on a rough copper card
        Scene("bump-card", "path", 16, 16, sphere_light=False, background=0.0,
              envmap=STUDIO, card=RELIEF_CARD, relief=BUMP, camera=RELIEF_CAMERA,
              floor=False),
        Scene("normal-card", "path", 16, 16, sphere_light=False, background=0.0,
              envmap=STUDIO, card=RELIEF_CARD, relief=NORMALS, camera=RELIEF_CAMERA,
              floor=False),
    ]


# The metals: material name -> (newton's table in spectra/metals/, GGX alpha;
# 0 = smooth). Both renderers get the same table and the same alpha.
METALS = {
    "copper": ("Cu", 0.0),
    "copper-rough": ("Cu", 0.25),
    "gold-rough": ("Au", 0.05),
}


# The glasses: material name -> GGX alpha (0 = smooth), index 1.5 in both
GLASS_IOR = 1.5
GLASSES = {
    "glass": 0.0,
    "glass-rough-015": 0.15,
    "glass-rough-05": 0.5,
}


def metal_table(metal: str) -> tuple[list[float], list[float], list[float]]:
    """newton's spectra/metals/<metal>.csv: wavelengths (nm), n and k."""
    rows = [
        line.split(",")
        for line in (ROOT / f"spectra/metals/{metal}.csv").read_text().splitlines()
        if line and not line.startswith("#") and not line.startswith("wavelength")
    ]
    return ([float(r[0]) for r in rows], [float(r[1]) for r in rows],
            [float(r[2]) for r in rows])


# ---------------------------------------------------------------------------
# newton


def newton_toml(sc: Scene, width: int, height: int, spp: int,
                light_sampler: str = "uniform") -> str:
    c = sc.camera or CAMERA
    out = [
        f"# The race scene '{sc.name}' (bench/race/race.py writes it)",
        "[render]",
        f"width = {width}\nheight = {height}\nspp = {spp}",
        f'max_depth = {sc.newton_depth}\nintegrator = "{sc.integrator}"',
        'filter = { type = "box", radius_px = 0.5 }',
    ]
    if sc.whitted:
        out += ["[render.whitted]", 'shadows = "opaque"', "min_throughput = 0.0",
                "termination = 0.0"]
    else:
        out += ["[render.path]", f'light_sampler = "{light_sampler}"\nrr_depth = {RR_DEPTH}']
    out += [
        "[camera]", 'type = "perspective"', f"position = {c['position']}",
        f"look_at = {c['look_at']}", f"fov_deg = {c['fov_deg']}",
        "[background]",
        *(sky_toml(sc.sky) if sc.sky else envmap_toml(sc.envmap) if sc.envmap else
          [f'spectrum = {{ type = "named", name = "D65", scale = {sc.background} }}']),
        "[materials.floor]", 'type = "diffuse"', f"reflectance = {FLOOR['even']}",
        f"checker = {{ reflectance = {FLOOR['odd']}, size = {FLOOR['size']} }}",
    ]
    # The glasses the scene uses, and the smooth one always (as before)
    glasses = {"glass"} | {material for material, _, _ in sc.spheres}
    for name, alpha in GLASSES.items():
        if name in glasses:
            out += [f"[materials.{name}]", 'type = "dielectric"', f"ior = {GLASS_IOR}"]
            if alpha > 0:
                out += [f"roughness = {alpha}"]
    out += ["[materials.grey]", 'type = "diffuse"', "reflectance = 0.6"]
    # The metals the scene uses, and copper always (as before the rough ones)
    used = {"copper"} | {material for material, _, _ in sc.spheres}
    for name, (metal, alpha) in METALS.items():
        if name in used:
            out += [f"[materials.{name}]", 'type = "conductor"', f'metal = "{metal}"']
            if alpha > 0:
                out += [f"roughness = {alpha}"]
    if sc.card and sc.relief:
        out += relief_toml(sc.relief)
    elif sc.card:
        out += ["[materials.chart]", 'type = "diffuse"',
                f'reflectance = {{ type = "image", path = "{sc.card["path"]}", wrap = "clamp" }}']
    if sc.sphere_light:
        out += ["[[lights]]", 'type = "sphere"', f"center = {LAMP['center']}",
                f"radius = {LAMP['radius']}",
                f'spectrum = {{ type = "named", name = "D65", scale = {LAMP["d65"]} }}']
    if sc.point_light:
        out += ["[[lights]]", 'type = "point"', f"position = {POINT['position']}",
                f'spectrum = {{ type = "named", name = "D65", scale = {POINT["d65"]} }}']
    for material, centre, radius in sc.spheres:
        out += ["[[objects]]",
                f'shape = {{ type = "sphere", center = {centre}, radius = {radius} }}',
                f'material = "{material}"']
    if sc.mesh:
        m = sc.mesh
        out += ["[[objects]]", f'shape = {{ type = "ply", path = "{m["ply"]}" }}',
                f"transform = {{ scale = [{m['scale']}, {m['scale']}, {m['scale']}], "
                f"translate = {m['translate']} }}",
                'material = "grey"']
    if sc.card:
        # The square's corners counter-clockwise from the bottom left, each
        # with its corner of the crop
        h, (u0, v0, u1, v1) = sc.card["half"], sc.card["crop"]
        out += ["[[objects]]",
                f'shape = {{ type = "mesh", positions = [[{-h}, {-h}, 0.0], [{h}, {-h}, 0.0], '
                f'[{h}, {h}, 0.0], [{-h}, {h}, 0.0]], indices = [0, 1, 2, 0, 2, 3], '
                f'uvs = [[{u0}, {v0}], [{u1}, {v0}], [{u1}, {v1}], [{u0}, {v1}]] }}',
                f'material = "{"relief" if sc.relief else "chart"}"']
    if sc.floor:
        out += ["[[objects]]",
                'shape = { type = "plane", point = [0.0, 0.0, 0.0], normal = [0.0, 1.0, 0.0] }',
                'material = "floor"']
    return "\n".join(out) + "\n"


def relief_toml(relief: dict) -> list[str]:
    """newton's rough copper card with the map `relief` (`BUMP`, `NORMALS`)."""
    if relief["kind"] == "bump":
        key = f'bump_map = {{ path = "{relief["path"]}", height_m = {relief["height_m"]} }}'
    else:
        key = f'normal_map = {{ path = "{relief["path"]}" }}'
    return ["[materials.relief]", 'type = "conductor"', 'metal = "Cu"',
            f"roughness = {RELIEF_ALPHA}", key]


def grey_rows_map(spec: dict) -> None:
    """Writes `spec`'s control map: the `source` picture's luminance as grey
    texels (at least 1e-6, so that none is black), each row repeated `rows`
    times, as a Radiance HDR file at `path`."""
    import mitsuba as mi
    import numpy as np

    rgb = np.array(mi.Bitmap(str(spec["source"])), dtype=np.float32)[:, :, :3]
    grey = np.maximum(rgb @ np.array([0.2126, 0.7152, 0.0722], dtype=np.float32), 1e-6)
    grey = np.repeat(grey, spec["rows"], axis=0)
    mi.Bitmap(np.repeat(grey[:, :, None], 3, axis=2)).write(str(spec["path"]))
    # Mitsuba signs the file "#?RGBE", which newton's reader refuses; the
    # format's own signature is "#?RADIANCE"
    data = spec["path"].read_bytes()
    spec["path"].write_bytes(data.replace(b"#?RGBE", b"#?RADIANCE", 1))


def sun_direction(sky: dict) -> list[float]:
    """The unit direction towards the sun's centre in newton's frame (y up,
    azimuth from +x towards +z)."""
    e, a = math.radians(sky["elevation_deg"]), math.radians(sky["azimuth_deg"])
    return [math.cos(e) * math.cos(a), math.sin(e), math.cos(e) * math.sin(a)]


def sky_toml(sky: dict) -> list[str]:
    """newton's `[background]` keys for the sky `sky` (`SKY`), its disc the
    radius of Mitsuba's default aperture."""
    return ['type = "sky_model"', f"sun_elevation_deg = {sky['elevation_deg']}",
            f"sun_azimuth_deg = {sky['azimuth_deg']}", f"turbidity = {sky['turbidity']}",
            f"ground_albedo = {sky['albedo']}", f"sun_radius_deg = {SUNSKY_RADIUS_DEG}"]


def sunsky(T, sky: dict) -> dict:
    """Mitsuba's `sunsky` for the sky `sky`: z up in its own frame, turned to
    newton's y up by `to_world` (local (x, y, z) is newton's (x, z, −y));
    `sun_direction` is in the world frame. The limb-darkened sun
    (`complex_sun`) at Mitsuba's default aperture (radius 0.2679°, where it
    scales nothing), times the ratio of the real Sun's solid angle to that
    disc's: newton keeps the real Sun's irradiance whatever the disc
    (docs/sky-model.md)."""
    real, disc = math.radians(REAL_SUN_RADIUS_DEG), math.radians(SUNSKY_RADIUS_DEG)
    return {"type": "sunsky", "to_world": T().rotate(axis=[1, 0, 0], angle=-90),
            "sun_direction": sun_direction(sky), "turbidity": sky["turbidity"],
            "albedo": sky["albedo"], "complex_sun": True,
            "sun_scale": (1.0 - math.cos(real)) / (1.0 - math.cos(disc))}


def envmap_toml(envmap: dict) -> list[str]:
    """newton's `[background]` keys for the map `envmap` ({"path", "scale"},
    and "rotate": (axis, degrees) if it is turned)."""
    out = ['type = "envmap"', f'path = "{envmap["path"]}"', f"scale = {envmap['scale']}"]
    if "rotate" in envmap:
        axis, angle_deg = envmap["rotate"]
        out += [f"rotate = {{ axis = {list(axis)}, angle_deg = {angle_deg} }}"]
    return out


def newton_bin() -> Path:
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "--bin", "newton", "--bin", "newton-meshgen"],
        cwd=ROOT, check=True,
    )
    return ROOT / "target/release/newton"


def newton_render(sc: Scene, width: int, height: int, spp: int, seed: int, exr: Path,
                  light_sampler: str = "uniform"):
    """Renders with newton; returns (render seconds, load + BVH seconds, BVH
    seconds)."""
    suffix = "" if light_sampler == "uniform" else f"-{light_sampler}"
    toml = OUT / f"{sc.name}{suffix}.toml"
    toml.write_text(newton_toml(sc, width, height, spp, light_sampler))
    run = subprocess.run(
        [str(ROOT / "target/release/newton"), "render", str(toml), "--seed", str(seed),
         "-o", str(exr.with_suffix(".png")), "--exr", str(exr)],
        capture_output=True, text=True, check=True,
    )
    m = re.search(r" in ([0-9.]+) s: .*scene loaded in ([0-9.]+) s \(BVH built in ([0-9.]+) s\)",
                  run.stdout)
    if not m:
        sys.exit(f"cannot read newton's summary line: {run.stdout!r}")
    return float(m.group(1)), float(m.group(2)), float(m.group(3))


# ---------------------------------------------------------------------------
# Mitsuba


def mitsuba_dict(mi, sc: Scene, width: int, height: int, spp: int,
                 height_correlated: bool = False) -> dict:
    """The scene for Mitsuba; with `height_correlated`, its rough BSDFs
    wrapped to use newton's masking-shadowing (`height_correlated_g`)."""
    T = mi.ScalarTransform4f
    rough = height_correlated_g if height_correlated else (lambda bsdf: bsdf)
    c = sc.camera or CAMERA
    d65 = lambda s: {"type": "d65", "scale": s}  # noqa: E731
    uniform = lambda v: {"type": "uniform", "value": v}  # noqa: E731
    irregular = lambda wl, v: {  # noqa: E731
        "type": "irregular",
        "wavelengths": ", ".join(map(str, wl)),
        "values": ", ".join(map(str, v)),
    }
    materials = {"grey": {"type": "diffuse", "reflectance": uniform(0.6)}}
    for name, alpha in GLASSES.items():
        bsdf = {"type": "dielectric", "int_ior": GLASS_IOR, "ext_ior": 1.0}
        if alpha > 0:
            # Mitsuba's default distribution is Beckmann: GGX said explicitly
            bsdf = rough(dict(bsdf, type="roughdielectric", distribution="ggx",
                              alpha=alpha, sample_visible=True))
        materials[name] = bsdf
    for name, (metal, alpha) in METALS.items():
        wl, n, k = metal_table(metal)
        bsdf = {"type": "conductor", "eta": irregular(wl, n), "k": irregular(wl, k)}
        if alpha > 0:
            bsdf = rough(dict(bsdf, type="roughconductor", distribution="ggx",
                              alpha=alpha, sample_visible=True))
        materials[name] = bsdf
    d = {
        "type": "scene",
        "integrator": {"type": "path", "max_depth": sc.mitsuba_depth, "rr_depth": RR_DEPTH},
        "sensor": {
            "type": "perspective",
            "fov": c["fov_deg"],
            "fov_axis": "y",
            "to_world": T().look_at(origin=c["position"], target=c["look_at"], up=[0, 1, 0]),
            "film": {"type": "hdrfilm", "width": width, "height": height,
                     "rfilter": {"type": "box"}, "pixel_format": "rgb"},
            "sampler": {"type": "independent", "sample_count": spp},
        },
    }
    if sc.floor:
        d["floor"] = floor(T, FLOOR["near"], 0.0, uniform)
        d["far-floor"] = floor(T, FLOOR["far"], -FLOOR["far_drop"], uniform)
    if sc.card:
        d["card"] = card(T, sc.card, relief_bsdf(T, sc.relief, irregular, rough)
                         if sc.relief else None)
    if sc.background > 0:
        d["sky"] = {"type": "constant", "radiance": d65(sc.background)}
    if sc.sky:
        d["sky"] = sunsky(T, sc.sky)
    if sc.envmap:
        d["sky"] = {"type": "envmap", "filename": str(sc.envmap["path"]),
                    "scale": sc.envmap["scale"]}
        if "rotate" in sc.envmap:
            axis, angle_deg = sc.envmap["rotate"]
            d["sky"]["to_world"] = T().rotate(axis=axis, angle=angle_deg)
    if sc.sphere_light:
        d["lamp"] = {"type": "sphere", "center": LAMP["center"], "radius": LAMP["radius"],
                     "emitter": {"type": "area", "radiance": d65(LAMP["d65"])}}
    if sc.point_light:
        d["point"] = {"type": "point", "position": POINT["position"],
                      "intensity": d65(POINT["d65"])}
    for i, (material, centre, radius) in enumerate(sc.spheres):
        d[f"sphere{i}"] = {"type": "sphere", "center": centre, "radius": radius,
                           "bsdf": materials[material]}
    if sc.mesh:
        m = sc.mesh
        d["mesh"] = {"type": "ply", "filename": str(m["ply"]),
                     "to_world": T().translate(m["translate"]).scale(m["scale"]),
                     "bsdf": materials["grey"]}
    return d


def floor(T, half: float, y: float, uniform) -> dict:
    """A square of side 2·`half` at height `y` with newton's checkerboard.

    newton's plane has u = x, v = −z and odd squares where ⌊u/s⌋ + ⌊v/s⌋ is
    odd. The rectangle's uv is ((x/h + 1)/2, (−z/h + 1)/2); scaled by 2h it
    is (x + h, −z + h), and Mitsuba 3.9's checkerboard, squares of 0.5 uv
    units, gives color1 where exactly one of the two cell indices is odd:
    newton's odd squares (h a whole number of squares keeps the phase).
    f32 rounds that uv to 6e-8·2h m, so the near square is small (0.006 mm
    at 50 m) and the far one, 1 mm lower and hidden by the near one where
    they overlap, takes the floor to the horizon, where its 1.2 mm are
    0.02 pixels.
    """
    return {
        "type": "rectangle",
        "to_world": T().translate([0, y, 0]).rotate(axis=[1, 0, 0], angle=-90).scale(half),
        "bsdf": {"type": "diffuse", "reflectance": {
            "type": "checkerboard", "color0": uniform(FLOOR["even"]),
            "color1": uniform(FLOOR["odd"]),
            "to_uv": T().scale([2 * half * 0.5 / FLOOR["size"]] * 2 + [1]),
        }},
    }


def relief_bsdf(T, relief: dict, irregular, rough) -> dict:
    """Mitsuba's rough copper with the map `relief`: a `bumpmap` of the
    heights (`scale` the height of white) or a `normalmap`, each reading
    its picture raw (linearly) and bilinearly, v flipped as the chart's."""
    wl, n, k = metal_table("Cu")
    base = rough({"type": "roughconductor", "distribution": "ggx", "alpha": RELIEF_ALPHA,
                  "sample_visible": True, "eta": irregular(wl, n), "k": irregular(wl, k)})
    texture = {"type": "bitmap", "filename": str(relief["path"]), "raw": True,
               "filter_type": "bilinear",
               "to_uv": T().translate([0.0, 1.0, 0.0]).scale([1.0, -1.0, 1.0])}
    if relief["kind"] == "bump":
        return {"type": "bumpmap", "height": texture, "scale": relief["height_m"],
                "bsdf": base}
    return {"type": "normalmap", "normalmap": texture, "bsdf": base}


def card(T, spec: dict, bsdf: dict | None = None) -> dict:
    """The textured card `spec` (`CARD`) as a Mitsuba rectangle.

    The rectangle is [−1, 1]² in its own (x, y), facing +z, with uv
    ((x + 1)/2, (y + 1)/2): v = 1 at its top. Mitsuba's bitmap reads row
    (v·h − ½) from the picture's top row, newton's ((1 − v′)·h − ½) (its
    top at v′ = 1), so the bitmap's v is 1 − v′, and `to_uv` takes the
    rectangle's uv to the crop (u0, v0, u1, v1) of newton's: u = u0 +
    (u1 − u0)·u_r, v = (1 − v0) − (v1 − v0)·v_r. Both read texel centres at
    (i + ½)/w, clamp at the edges and interpolate the four texels' spectra
    bilinearly.
    """
    h, (u0, v0, u1, v1) = spec["half"], spec["crop"]
    if bsdf is not None:
        return {"type": "rectangle", "to_world": T().scale([h, h, 1.0]), "bsdf": bsdf}
    return {
        "type": "rectangle",
        "to_world": T().scale([h, h, 1.0]),
        "bsdf": {"type": "diffuse", "reflectance": {
            "type": "bitmap", "filename": str(spec["path"]), "filter_type": "bilinear",
            "wrap_mode": "clamp",
            "to_uv": T().translate([u0, 1.0 - v0, 0.0]).scale([u1 - u0, -(v1 - v0), 1.0]),
        }},
    }


# The rough BSDFs `height_correlated_g` has wrapped, by the key their
# wrapper's `inner` property names
HEIGHT_CORRELATED: dict[str, dict] = {}


def height_correlated_g(bsdf: dict) -> dict:
    """A Mitsuba `roughconductor` or `roughdielectric` (isotropic GGX, visible
    normals) given newton's height-correlated masking-shadowing: the
    `heightcorrelated` plugin (`register_height_correlated`) around it."""
    key = json.dumps(bsdf, sort_keys=True)
    HEIGHT_CORRELATED[key] = bsdf
    return {"type": "heightcorrelated", "inner": key}


def register_height_correlated(mi, dr) -> None:
    """Registers the `heightcorrelated` BSDF for the variant set now.

    It calls the built-in rough BSDF and multiplies every value and sample
    weight by G2/(G1(wi) G1(wo)) = (1 + Λi)(1 + Λo)/(1 + Λi + Λo), which
    turns Mitsuba's separable masking-shadowing into the height-correlated
    one newton uses, 1/(1 + Λi + Λo); the densities stay the built-in's.
    Both G1s and G2 depend on the directions only (Λ of GGX:
    (√(1 + α² tan²θ) − 1)/2), and where a microfacet's side rules out a
    configuration the built-in value is already 0. Python BSDFs are traced
    into the JIT variants' kernels but are slow in the scalar ones.
    """

    class HeightCorrelated(mi.BSDF):
        def __init__(self, props):
            mi.BSDF.__init__(self, props)
            spec = HEIGHT_CORRELATED[props.get("inner")]
            self.alpha2 = float(spec["alpha"]) ** 2
            self.inner = mi.load_dict(spec)
            self.m_components = [self.inner.flags(i)
                                 for i in range(self.inner.component_count())]
            self.m_flags = self.inner.flags()

        def ratio(self, wi, wo):
            def lam(v):
                c2 = dr.square(mi.Frame3f.cos_theta(v))
                return (dr.sqrt(1.0 + self.alpha2 * dr.maximum(1.0 - c2, 0.0) / c2) - 1.0) * 0.5

            li, lo = lam(wi), lam(wo)
            r = (1.0 + li) * (1.0 + lo) / (1.0 + li + lo)
            return dr.select(dr.isfinite(r), r, 1.0)

        def sample(self, ctx, si, sample1, sample2, active):
            bs, weight = self.inner.sample(ctx, si, sample1, sample2, active)
            return bs, weight * self.ratio(si.wi, bs.wo)

        def eval(self, ctx, si, wo, active):
            return self.inner.eval(ctx, si, wo, active) * self.ratio(si.wi, wo)

        def pdf(self, ctx, si, wo, active):
            return self.inner.pdf(ctx, si, wo, active)

        def eval_pdf(self, ctx, si, wo, active):
            value, pdf = self.inner.eval_pdf(ctx, si, wo, active)
            return value * self.ratio(si.wi, wo), pdf

        def traverse(self, callback):
            pass

        def to_string(self):
            return f"HeightCorrelated[{self.inner}]"

    mi.register_bsdf("heightcorrelated", lambda props: HeightCorrelated(props))


class Mitsuba:
    """One Mitsuba variant, set up for rendering race scenes (with newton's
    height-correlated G in its rough BSDFs if `height_correlated`)."""

    def __init__(self, variant: str, threads: int, height_correlated: bool = False):
        import drjit as dr
        import mitsuba as mi

        mi.set_variant(variant)
        dr.set_thread_count(threads)
        if height_correlated:
            register_height_correlated(mi, dr)
        self.mi, self.dr, self.variant = mi, dr, variant
        self.height_correlated = height_correlated

    def load(self, sc: Scene, width: int, height: int, spp: int):
        """The scene and the seconds load_dict took (reading, BVH build)."""
        start = time.perf_counter()
        scene = self.mi.load_dict(mitsuba_dict(self.mi, sc, width, height, spp,
                                               self.height_correlated))
        return scene, time.perf_counter() - start

    def render(self, scene, spp: int, seed: int, exr: Path | None) -> float:
        """Renders; returns the seconds from the call to the evaluated image."""
        start = time.perf_counter()
        image = self.mi.render(scene, spp=spp, seed=seed)
        self.dr.eval(image)
        self.dr.sync_thread()
        seconds = time.perf_counter() - start
        if exr is not None:
            self.mi.Bitmap(image).write(str(exr))
        return seconds


# ---------------------------------------------------------------------------
# Images and errors


def read_rgb(path: Path):
    import mitsuba as mi
    import numpy as np

    return np.array(mi.Bitmap(str(path)), dtype=np.float64)[:, :, :3]


def rmse(a, b) -> float:
    """RMSE over the displayable range: linear values clamped to [0, 1], so
    that a firefly counts as one wrong pixel, not as the whole error."""
    import numpy as np

    return float(np.sqrt(np.mean((np.clip(a, 0, 1) - np.clip(b, 0, 1)) ** 2)))


def mad(a, b) -> float:
    import numpy as np

    return float(np.mean(np.abs(a - b)))


def median(xs):
    return statistics.median(xs)


# ---------------------------------------------------------------------------


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="small images, few samples")
    ap.add_argument("--runs", type=int, default=3, help="timed runs per renderer (median)")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 2,
                    help="threads of each renderer; at least 2: with one, Mitsuba 3.9.1's EXR reader hangs")
    ap.add_argument("--scenes", default="", help="comma-separated subset of the scenes")
    ap.add_argument("--height-correlated", action="store_true",
                    help="Mitsuba's rough BSDFs with newton's height-correlated G (a Python "
                    "wrapper; llvm_ad_spectral only): checks the agreement, its times are "
                    "not Mitsuba's own")
    args = ap.parse_args()
    ensure_venv()
    import numpy as np

    size, spp, ref_size, ref_spp = (512, 64, 256, 1024)
    if args.quick:
        size, spp, ref_size, ref_spp = (256, 16, 128, 256)
    OUT.mkdir(parents=True, exist_ok=True)
    newton_bin()
    mesh_path = OUT / "bumpy-1M.ply"
    if not mesh_path.exists():
        subprocess.run([str(ROOT / "target/release/newton-meshgen"), "bumpy-sphere",
                        "--triangles", "1000000", "-o", str(mesh_path)], check=True)
    todo = scenes(mesh_path)
    if args.scenes:
        wanted = args.scenes.split(",")
        todo = [s for s in todo if s.name in wanted]
    for sc in todo:
        if sc.envmap and "source" in sc.envmap and not sc.envmap["path"].exists():
            grey_rows_map(sc.envmap)

    variants = ["llvm_ad_spectral", "scalar_spectral"]
    if args.height_correlated:
        variants = variants[:1]
    results = []
    for variant in variants:
        try:
            mts = Mitsuba(variant, args.threads, args.height_correlated)
        except Exception as e:  # the variant cannot start here
            print(f"Mitsuba {variant} cannot run here ({e}); skipped", flush=True)
            continue
        for sc in todo:
            label = variant + (", height-correlated G" if args.height_correlated else "")
            r = {"scene": sc.name, "variant": label, "size": size, "spp": spp}
            # Equal spp: render time, medians of the runs
            scene, load_s = mts.load(sc, size, size, spp)
            mts.render(scene, spp, 0, None)  # compiles the kernels
            m_times = [mts.render(scene, spp, 1 + i, OUT / f"{sc.name}-mts.exr")
                       for i in range(args.runs)]
            n_runs = [newton_render(sc, size, size, spp, 1 + i, OUT / f"{sc.name}-newton.exr")
                      for i in range(args.runs)]
            n_times = [t for t, _, _ in n_runs]
            r.update(
                newton_s=median(n_times), mitsuba_s=median(m_times),
                newton_load_s=median([b for _, b, _ in n_runs]),
                newton_bvh_s=median([b for _, _, b in n_runs]), mitsuba_load_s=load_s,
            )
            samples = size * size * spp
            r["newton_msps"] = samples / r["newton_s"] / 1e6
            r["mitsuba_msps"] = samples / r["mitsuba_s"] / 1e6
            r["ratio"] = r["newton_msps"] / r["mitsuba_msps"]
            if variant == variants[0]:
                r.update(compare(mts, sc, ref_size, ref_spp, np))
                # Equal error, at the race size: both race images against the
                # long renders' average (upsampled by pixel repetition would
                # mix sizes, so the race image is box-downsampled instead)
                ref = r.pop("_reference")
                f = size // ref_size
                down = lambda a: a.reshape(ref_size, f, ref_size, f, 3).mean(axis=(1, 3))  # noqa: E731
                e_n = rmse(down(read_rgb(OUT / f"{sc.name}-newton.exr")), ref)
                e_m = rmse(down(read_rgb(OUT / f"{sc.name}-mts.exr")), ref)
                target = e_m
                r["rmse_target"] = target
                r["newton_rmse"], r["mitsuba_rmse"] = e_n, e_m
                r["newton_time_to_target_s"] = r["newton_s"] * (e_n / target) ** 2
                r["mitsuba_time_to_target_s"] = r["mitsuba_s"]
                if sc.integrator == "path" and not sc.one_emitter:
                    # newton's default estimator, a shadow ray to every
                    # emitter: more work per sample, less noise (under one
                    # emitter alone, a map or the sky, the same estimator)
                    exr = OUT / f"{sc.name}-newton-all.exr"
                    a_s = median([newton_render(sc, size, size, spp, 1 + i, exr, "all")[0]
                                  for i in range(args.runs)])
                    e_a = rmse(down(read_rgb(exr)), ref)
                    r.update(newton_all_s=a_s, newton_all_msps=samples / a_s / 1e6,
                             newton_all_rmse=e_a,
                             newton_all_time_to_target_s=a_s * (e_a / target) ** 2)
            results.append(r)
            print(json.dumps(r), flush=True)
    (OUT / "results.json").write_text(json.dumps(results, indent=1))
    report(results)


def compare(mts: Mitsuba, sc: Scene, size: int, spp: int, np) -> dict:
    """Two long renders of each renderer (two seeds): do they agree?"""
    scene, _ = mts.load(sc, size, size, spp)
    imgs = {}
    for who in ("newton", "mts"):
        for seed in (101, 102):
            exr = OUT / f"{sc.name}-{who}-ref{seed}.exr"
            if who == "newton":
                newton_render(sc, size, size, spp, seed, exr)
            else:
                mts.render(scene, spp, seed, exr)
            imgs[(who, seed)] = read_rgb(exr)
    n1, n2, m1, m2 = (imgs[("newton", 101)], imgs[("newton", 102)],
                      imgs[("mts", 101)], imgs[("mts", 102)])
    n_mean, m_mean = (n1 + n2) / 2, (m1 + m2) / 2
    # E|X − Y| for independent noisy X, Y grows as √(σx² + σy²): the two
    # seeds' differences give the noise, and the averages' difference is
    # what noise alone would give if the images agree
    expected = np.sqrt((mad(n1, n2) ** 2 + mad(m1, m2) ** 2) / 4)
    # The same on 8×8-pixel block means: noise falls 8×, a difference in the
    # expected images (a colour, a brightness) does not, so this ratio is
    # the sharper test; edges and sub-pixel placement average out
    b = lambda a: a.reshape(size // 8, 8, size // 8, 8, 3).mean(axis=(1, 3))  # noqa: E731
    expected8 = np.sqrt((mad(b(n1), b(n2)) ** 2 + mad(b(m1), b(m2)) ** 2) / 4)
    return {
        "mad": mad(n_mean, m_mean),
        "mad_noise": float(expected),
        "mad_ratio": mad(n_mean, m_mean) / float(expected),
        "mad_ratio_8x8": mad(b(n_mean), b(m_mean)) / float(expected8),
        "mean_newton": float(n_mean.mean()),
        "mean_mitsuba": float(m_mean.mean()),
        "_reference": (n_mean + m_mean) / 2,
    }


def report(results: list[dict]) -> None:
    print()
    print("| scene | Mitsuba variant | newton s | Mitsuba s | newton Msamples/s | "
          "Mitsuba Msamples/s | ratio | equal-error s (newton / Mitsuba) | "
          "MAD / noise (8×8 blocks) | mean newton / Mitsuba | load+BVH s (newton / Mitsuba) | "
          "newton BVH s |")
    print("|---" * 12 + "|")
    for r in results:
        eq = (f"{r['newton_time_to_target_s']:.2f} / {r['mitsuba_time_to_target_s']:.2f}"
              if "rmse_target" in r else "—")
        agree = (f"{r['mad_ratio']:.2f} ({r['mad_ratio_8x8']:.2f})"
                 if "mad_ratio" in r else "—")
        means = (f"{r['mean_newton'] / r['mean_mitsuba']:.4f}" if "mean_newton" in r else "—")
        print(f"| {r['scene']} | {r['variant']} | {r['newton_s']:.2f} | {r['mitsuba_s']:.2f} | "
              f"{r['newton_msps']:.2f} | {r['mitsuba_msps']:.2f} | {r['ratio']:.2f} | {eq} | "
              f"{agree} | {means} | {r['newton_load_s']:.3f} / {r['mitsuba_load_s']:.3f} | "
              f"{r['newton_bvh_s']:.3f} |")
        if "newton_all_s" in r:
            print(f"| {r['scene']}, newton light_sampler = \"all\" | {r['variant']} | "
                  f"{r['newton_all_s']:.2f} | {r['mitsuba_s']:.2f} | "
                  f"{r['newton_all_msps']:.2f} | {r['mitsuba_msps']:.2f} | "
                  f"{r['newton_all_msps'] / r['mitsuba_msps']:.2f} | "
                  f"{r['newton_all_time_to_target_s']:.2f} / {r['mitsuba_time_to_target_s']:.2f}"
                  " | — | — | — | — |")


if __name__ == "__main__":
    main()
