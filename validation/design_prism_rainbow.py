"""Geometry of scenes/prism-rainbow.toml, from the committed N-SF11 data.

Prints the scene's numbers: a 60° N-SF11 prism turned to minimum deviation
at the d line (587.5618 nm) for a horizontal beam travelling +x, the slit
card in front of it, the screen across the deviated beam, and N-SF11's
absorption coefficient σ_a = 4πk/λ from the tabulated extinction
coefficient k in spectra/glasses/N-SF11.toml. Only the Python standard
library is needed:

    python3 validation/design_prism_rainbow.py

At minimum deviation the ray inside the prism is parallel to its base and
meets both faces at the same angle (Hecht, Optics, 5th ed., §5.5.1):
sin i = n sin(A/2) and D = 2i − A for apex angle A. The prism's axis is
vertical (y); the beam and the deviation lie in the horizontal xz plane.
"""

import math
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
APEX_DEG = 60.0
SIDE = 0.06  # prism face width, m
HEIGHT = 0.06  # prism height along its axis, m
LAMBDA_D = 587.5618  # nm
SCREEN_DISTANCE = 1.0  # from the exit face's centre along the d-line ray, m
CARD_GAP = 0.01  # slit card in front of the entrance face, m
SLIT_HALF_WIDTH = 0.001  # m
BEAM_RADIUS = 0.02  # m
BEAM_START = 0.35  # beam disc's distance before the entrance face, m

GLASS = tomllib.loads((ROOT / "spectra" / "glasses" / "N-SF11.toml").read_text())


def n_sf11(lam_nm):
    c = GLASS["coefficients"]
    l2 = (lam_nm / 1000.0) ** 2
    s = c.get("A", 0.0)
    for i in (1, 2, 3):
        s += c[f"B{i}"] * l2 / (l2 - c[f"C{i}"])
    return math.sqrt(1.0 + s)


def rot(v, deg):
    """Rotates (x, z) by deg about +y, positive from +x towards −z."""
    a = math.radians(deg)
    x, z = v
    return (x * math.cos(a) + z * math.sin(a), -x * math.sin(a) + z * math.cos(a))


def add(a, b, s=1.0):
    return (a[0] + s * b[0], a[1] + s * b[1])


def fmt(p, y):
    return f"[{p[0]:.6f}, {y:.6f}, {p[1]:.6f}]"


def main():
    n = n_sf11(LAMBDA_D)
    half = math.radians(APEX_DEG / 2)
    i = math.degrees(math.asin(n * math.sin(half)))
    dev = 2 * i - APEX_DEG
    print(f"n_d = {n:.6f}; incidence at minimum deviation {i:.4f}°, deviation {dev:.4f}°")
    # Inside, the ray is parallel to the base: the beam (+x) turned by i − A/2
    # towards the base (−z)
    t = rot((1.0, 0.0), i - APEX_DEG / 2)
    u = (-t[1], t[0])  # apex direction, perpendicular to the base
    # u must point away from the base, i.e. towards +z-ish
    if u[1] < 0:
        u = (-u[0], -u[1])
    h = SIDE * math.sqrt(3) / 2
    centroid = (0.0, 0.0)
    apex = add(centroid, u, 2 * h / 3)
    base_mid = add(centroid, u, -h / 3)
    left = add(base_mid, t, -SIDE / 2)
    right = add(base_mid, t, SIDE / 2)
    m_in = ((apex[0] + left[0]) / 2, (apex[1] + left[1]) / 2)
    m_out = ((apex[0] + right[0]) / 2, (apex[1] + right[1]) / 2)
    y0, y1 = -HEIGHT / 2, HEIGHT / 2
    verts = [left, right, apex]
    print("prism positions (bottom left, right, apex; top left, right, apex):")
    print("  [" + ", ".join(fmt(p, y0) for p in verts) + ", " + ", ".join(fmt(p, y1) for p in verts) + "]")
    print(f"entrance face centre {fmt(m_in, 0.0)}, exit face centre {fmt(m_out, 0.0)}")
    # The beam travels +x along z = m_in.z at y = 0
    print(f"beam centre {fmt((m_in[0] - BEAM_START, m_in[1]), 0.0)}, direction [1, 0, 0], radius {BEAM_RADIUS}")
    card_x = min(left[0], apex[0]) - CARD_GAP
    print(f"slit card at x = {card_x:.6f}, slit z = {m_in[1]:.6f} ± {SLIT_HALF_WIDTH}")
    out_dir = rot((1.0, 0.0), dev)
    centre = add(m_out, out_dir, SCREEN_DISTANCE)
    print(f"d-line exit direction {fmt(out_dir, 0.0)}; screen centre {fmt(centre, 0.0)}, normal {fmt((-out_dir[0], -out_dir[1]), 0.0)}")
    tang = (out_dir[1], -out_dir[0])
    print(f"screen tangent (horizontal) {fmt(tang, 0.0)}")
    for lam in (400.0, 450.0, 500.0, 550.0, 600.0, 650.0, 700.0):
        nl = n_sf11(lam)
        # the same incidence i at every wavelength: refraction to r1, then
        # the exit face at A − r1
        r1 = math.asin(math.sin(math.radians(i)) / nl)
        r2 = math.radians(APEX_DEG) - r1
        e = math.degrees(math.asin(min(1.0, nl * math.sin(r2))))
        d = i + e - APEX_DEG
        print(f"  {lam:.0f} nm: n = {nl:.5f}, deviation {d:.3f}°")
    ab = GLASS["absorption"]
    sig = [4 * math.pi * k / (lam * 1e-9) for lam, k in zip(ab["wavelength_nm"], ab["k"])]
    print("sigma_a_per_m (4πk/λ at the tabulated wavelengths):")
    print("  wavelengths_nm = [" + ", ".join(f"{x:g}" for x in ab["wavelength_nm"]) + "]")
    print("  values = [" + ", ".join(f"{s:.4g}" for s in sig) + "]")


if __name__ == "__main__":
    main()
