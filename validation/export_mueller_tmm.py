#!/usr/bin/env python3
"""Write ``tests/fixtures/mueller_tmm.csv``: the Mueller matrices of reflection
and transmission of films, stacks and interfaces from the ``tmm`` package, for
``tests/mueller_tmm.rs``.

Each row is one structure (ambient n0 | layers | substrate), one vacuum
wavelength (nm) and one angle of incidence in the ambient. The complex
amplitudes r_s, r_p, t_s, t_p and the powers T_s, T_p are those of
``tmm.coh_tmm`` (Byrnes, "Multilayer optical calculations", arXiv:1603.02720;
tmm 0.2.0), one call per polarisation, wavelength and angle. The Mueller
matrices are computed here from the Jones matrices diag(r_s, r_p) and
diag(sqrt(f_s) t_s, sqrt(f_p) t_p), f = T / |t|^2 (tmm's own power factors),
by the general Jones-to-Mueller formula

    M_kl = 1/2 tr(sigma_k J sigma_l J^H)

(Chipman, Lam & Young, "Polarized Light and Optical Systems", ch. 6),
with the Pauli matrices of newton's Stokes convention (src/optics/mueller.rs,
docs/polarisation.md): S_k = E^H sigma_k E, sigma_0 = I, sigma_1 = diag(1, -1),
sigma_2 = [[0, 1], [1, 0]], sigma_3 = [[0, i], [-i, 0]], so that
S3 = 2 Im(E_x E_y*), positive for right-handed light. This is independent of
newton's closed form (``from_jones_diagonal``): the script asserts that the
other 12 entries have the block structure of an interface (m10 = m01,
m11 = m00, m33 = m22, m32 = -m23, the rest 0, to 1e-15) and writes the four
that remain, for reflection and for transmission.

Conventions. tmm, like newton, writes fields as exp(i(kz - wt)), absorbing
media as n + ik with k >= 0, and takes the forward (decaying, Im n cos th > 0)
wave in every layer (tmm's ``is_forward_angle``), so evanescent waves beyond a
critical angle carry the same phases. Its p amplitudes have Born & Wolf's
sign (section 1.5.2; ``tmm.interface_r``: r_p = (n_f cos th_i - n_i cos th_f) /
(n_f cos th_i + n_i cos th_f)), newton's: r_p = -r_s at normal incidence,
which the script asserts. So no amplitude is converted. (colour-science
0.4.7's r_p has the other sign; see make_thin_film_fixtures.py.) T follows
Byrnes eqs. 21-22, T_p with Re(n_s conj(cos th_s)), as newton's FilmResponse.

Usage: ``python validation/export_mueller_tmm.py [--check]`` in a virtual
environment with ``tmm`` and ``numpy`` (``pip install tmm==0.2.0 numpy``;
tmm is not in requirements.txt, so CI does not run this script). With
``--check`` the table is regenerated in memory and compared with the
committed file (text exactly, numbers to 1e-12 absolute); exit status 1 if
they differ. Writing leaves a file that agrees within that tolerance as it is.
"""

import argparse
import io
import math
import pathlib
import sys

import numpy as np
import tmm

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from fixture_compare import check_files, version_line, write_unless_same  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "fixtures" / "mueller_tmm.csv"
VERSION_LINE = version_line("# written by")

# float64 results of O(1) quantities differ between CPUs by a few units in the
# last place; 1e-12 absolute, as make_thin_film_fixtures.py.
TOLERANCE = 1e-12

# Gold at 548.6 nm, Johnson & Christy 1972 (spectra/metals/Au.csv), used at every
# wavelength here: the test checks the optics, not gold's dispersion.
GOLD = 0.43 + 2.455j

# (case, n0, layers [(n, thickness_nm)], substrate n, angles in degrees)
CASES = [
    ("soap_film_300nm", 1.0, [(1.33, 300.0)], 1.0, [0.0, 30.0, 45.0, 60.0, 75.0]),
    ("mgf2_tio2_on_glass", 1.0, [(1.38, 100.0), (2.35, 60.0)], 1.52,
     [0.0, 30.0, 45.0, 60.0, 75.0]),
    # Frustrated total internal reflection: beyond 41.8 deg the gap is evanescent
    ("air_gap_150nm_in_glass", 1.5, [(1.0, 150.0)], 1.5, [0.0, 30.0, 45.0, 60.0, 75.0]),
    ("gold_film_30nm_on_glass", 1.0, [(GOLD, 30.0)], 1.52, [0.0, 30.0, 45.0, 60.0, 75.0]),
    ("bulk_gold", 1.0, [], GOLD, [0.0, 30.0, 45.0, 60.0, 75.0]),
    # Total internal reflection at a bare interface: tmm's phases of r_s, r_p
    ("glass_to_air", 1.5, [], 1.0, [0.0, 30.0, 45.0, 60.0, 75.0]),
]
WAVELENGTHS_NM = [450.0, 550.0, 650.0]

SIGMA = [
    np.eye(2, dtype=complex),
    np.array([[1, 0], [0, -1]], dtype=complex),
    np.array([[0, 1], [1, 0]], dtype=complex),
    np.array([[0, 1j], [-1j, 0]], dtype=complex),
]


def mueller(j):
    """The 4 x 4 Mueller matrix of the 2 x 2 Jones matrix j (module doc)."""
    jh = j.conj().T
    m = np.array([[0.5 * np.trace(SIGMA[k] @ j @ SIGMA[l] @ jh) for l in range(4)]
                  for k in range(4)])
    assert np.abs(m.imag).max() < 1e-15, m
    return m.real


def interface_entries(m, what):
    """(m00, m01, m22, m23) of a matrix with the block structure of an
    interface in its s/p frame, which is asserted."""
    a, b, c, d = m[0, 0], m[0, 1], m[2, 2], m[2, 3]
    expected = np.array([[a, b, 0, 0], [b, a, 0, 0], [0, 0, c, d], [0, 0, -d, c]])
    assert np.abs(m - expected).max() < 1e-15, (what, m)
    return a, b, c, d


def coh(pol, n_list, d_list, theta, wavelength):
    return tmm.coh_tmm(pol, n_list, d_list, math.radians(theta), wavelength)


def row(n0, layers, n_sub, theta, wavelength, what):
    """Amplitudes, powers and Mueller entries of one structure, angle, wavelength."""
    n_list = [n0] + [n for n, _ in layers] + [n_sub]
    d_list = [math.inf] + [d for _, d in layers] + [math.inf]
    s = coh("s", n_list, d_list, theta, wavelength)
    p = coh("p", n_list, d_list, theta, wavelength)
    r_s, r_p, t_s, t_p = complex(s["r"]), complex(p["r"]), complex(s["t"]), complex(p["t"])
    big_t_s, big_t_p = float(s["T"]), float(p["T"])
    f_s = big_t_s / abs(t_s) ** 2 if t_s != 0 else 0.0
    f_p = big_t_p / abs(t_p) ** 2 if t_p != 0 else 0.0
    m_r = interface_entries(mueller(np.diag([r_s, r_p])), what)
    m_t = interface_entries(mueller(np.diag([math.sqrt(f_s) * t_s, math.sqrt(f_p) * t_p])), what)
    return (r_s, r_p, t_s, t_p), (big_t_s, big_t_p), m_r + m_t


def check_sign_convention():
    """tmm's r_p is Born & Wolf's: r_p = -r_s at normal incidence (air | glass)."""
    s = coh("s", [1.0, 1.5], [math.inf, math.inf], 0.0, 550.0)["r"]
    p = coh("p", [1.0, 1.5], [math.inf, math.inf], 0.0, 550.0)["r"]
    assert abs(s + 0.2) < 1e-15 and abs(p - 0.2) < 1e-15, (s, p)


HEADER = [
    "case", "lambda_nm", "theta_deg", "cos_theta0", "n0", "layers", "n_sub_re", "n_sub_im",
    "r_s_re", "r_s_im", "r_p_re", "r_p_im", "t_s_re", "t_s_im", "t_p_re", "t_p_im", "T_s", "T_p",
    "R_m00", "R_m01", "R_m22", "R_m23", "T_m00", "T_m01", "T_m22", "T_m23",
]


def render():
    check_sign_convention()
    out = io.StringIO()
    out.write("# Mueller matrices of reflection (R_m..) and transmission (T_m..) of films, stacks\n")
    out.write("#   and interfaces, for tests/mueller_tmm.rs, from tmm.coh_tmm's r, t, T\n")
    out.write("#   (Byrnes 2016, arXiv:1603.02720) by M_kl = 1/2 tr(sigma_k J sigma_l J^H),\n")
    out.write("#   J = diag(r_s, r_p) or diag(sqrt(f_s) t_s, sqrt(f_p) t_p), f = T/|t|^2;\n")
    out.write("#   s/p frames, S3 = 2 Im(E_s conj(E_p)) (src/optics/mueller.rs). The other entries are\n")
    out.write("#   m10 = m01, m11 = m00, m33 = m22, m32 = -m23 and 0 (checked by the script).\n")
    out.write("# exp(i(kz - wt)), n + ik with k >= 0; r_p with Born & Wolf's sign (tmm's own).\n")
    out.write("# layers: space-separated n_re:n_im:thickness_nm, ambient side first; lambda in vacuum, nm.\n")
    out.write(f"# written by validation/export_mueller_tmm.py with tmm {tmm_version()}, "
              f"numpy {np.__version__}\n")
    out.write(",".join(HEADER) + "\n")
    for case, n0, layers, n_sub, angles in CASES:
        n_sub = complex(n_sub)
        for wavelength in WAVELENGTHS_NM:
            for theta in angles:
                what = f"{case} {wavelength} nm {theta} deg"
                amplitudes, powers, entries = row(n0, layers, n_sub, theta, wavelength, what)
                stack = " ".join(f"{complex(n).real!r}:{complex(n).imag!r}:{d!r}" for n, d in layers)
                fields = [case, repr(wavelength), repr(theta), repr(math.cos(math.radians(theta))),
                          repr(float(n0)), stack, repr(n_sub.real), repr(n_sub.imag)]
                for a in amplitudes:
                    fields += [repr(a.real), repr(a.imag)]
                fields += [repr(float(x)) for x in powers + entries]
                out.write(",".join(fields) + "\n")
    return out.getvalue()


def tmm_version():
    from importlib.metadata import version
    return version("tmm")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="compare with the committed fixture instead of writing it")
    args = parser.parse_args()
    text = render()
    if args.check:
        if check_files({OUT: text}, ROOT, 0.0, TOLERANCE, VERSION_LINE):
            print("stale fixture (run validation/export_mueller_tmm.py):", OUT.relative_to(ROOT))
            return 1
        print("tests/fixtures/mueller_tmm.csv matches tmm", tmm_version())
        return 0
    write_unless_same(OUT, text, ROOT, 0.0, TOLERANCE, VERSION_LINE)
    return 0


if __name__ == "__main__":
    sys.exit(main())
