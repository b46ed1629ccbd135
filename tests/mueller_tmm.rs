//! The Mueller matrices of films, stacks and interfaces against the `tmm`
//! package (Byrnes, arXiv:1603.02720; tmm 0.2.0): the fixture
//! `tests/fixtures/mueller_tmm.csv`, written by
//! `validation/export_mueller_tmm.py` from tmm's complex r_s, r_p, t_s, t_p
//! and T by the general Jones-to-Mueller formula M_kl = ½ tr(σ_k J σ_l J†)
//! (Chipman, Lam & Young, ch. 6), against newton's amplitudes
//! (`thin_film::multilayer`) and closed form (`mueller::reflection`,
//! `mueller::transmission`). A 300 nm soap film, MgF₂ and TiO₂ on glass, an
//! air gap in glass (frustrated total internal reflection), a gold film on
//! glass, bulk gold, and glass to air (total internal reflection), at 0–75°
//! and 450, 550, 650 nm.

use newton::optics::complex::Complex64;
use newton::optics::mueller::{reflection, transmission, Mueller};
use newton::optics::thin_film::{multilayer, Layer};

const FIXTURE: &str = include_str!("fixtures/mueller_tmm.csv");

/// Both sides are f64 evaluations of the same optics by different methods
/// (newton's characteristic matrices and closed form; tmm's transfer matrices
/// and the trace formula in numpy), which agree to ~1e-15 (measured: at most
/// 1.3e-15 on the Mueller entries, 8.3e-16 on the amplitudes); 1e-12 is the
/// thin-film fixture's tolerance, a thousand times that and far tighter than
/// the 1e-9 issue 5 asked of thin films.
const TOL: f64 = 1e-12;

struct Row {
    what: String,
    cos_theta0: f64,
    n0: f64,
    lambda_nm: f64,
    layers: Vec<Layer>,
    n_sub: Complex64,
    /// r_s, r_p (Born & Wolf's sign, tmm's and newton's).
    r: [Complex64; 2],
    /// (m00, m01, m22, m23) of reflection, then of transmission.
    entries: [f64; 8],
}

fn number(field: &str) -> f64 {
    field
        .parse()
        .unwrap_or_else(|_| panic!("not a number: {field:?}"))
}

fn rows() -> Vec<Row> {
    let mut lines = FIXTURE.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let first_entry = col("R_m00");
    assert_eq!(header.len(), first_entry + 8, "{header:?}");
    lines
        .map(|line| {
            let f: Vec<&str> = line.split(',').collect();
            assert_eq!(f.len(), header.len(), "{line}");
            let x = |name: &str| number(f[col(name)]);
            let layers = f[col("layers")]
                .split_whitespace()
                .map(|layer| {
                    let v: Vec<f64> = layer.split(':').map(number).collect();
                    Layer::new(v[0], v[1], v[2])
                })
                .collect();
            Row {
                what: format!("{} at {} nm, {}°", f[0], f[1], f[2]),
                cos_theta0: x("cos_theta0"),
                n0: x("n0"),
                lambda_nm: x("lambda_nm"),
                layers,
                n_sub: Complex64::new(x("n_sub_re"), x("n_sub_im")),
                r: [
                    Complex64::new(x("r_s_re"), x("r_s_im")),
                    Complex64::new(x("r_p_re"), x("r_p_im")),
                ],
                entries: std::array::from_fn(|k| number(f[first_entry + k])),
            }
        })
        .collect()
}

/// The full matrix of an interface in its s/p frame from (m00, m01, m22, m23).
fn interface_matrix(e: &[f64]) -> Mueller {
    let (a, b, c, d) = (e[0], e[1], e[2], e[3]);
    Mueller([
        [a, b, 0.0, 0.0],
        [b, a, 0.0, 0.0],
        [0.0, 0.0, c, d],
        [0.0, 0.0, -d, c],
    ])
}

// Every entry of newton's reflection and transmission matrices, and the
// amplitudes they come from, equal tmm's.
#[test]
fn film_mueller_matrices_match_tmm() {
    for row in rows() {
        let response = multilayer(
            row.n0,
            &row.layers,
            row.n_sub,
            row.cos_theta0,
            row.lambda_nm,
        );
        for (got, want) in [response.r_s, response.r_p].iter().zip(row.r) {
            assert!(
                (*got - want).abs() < TOL,
                "{}: r {got:?} vs {want:?}",
                row.what
            );
        }
        let r = reflection(&response);
        let t = transmission(&response);
        let (r_want, t_want) = (
            interface_matrix(&row.entries[..4]),
            interface_matrix(&row.entries[4..]),
        );
        assert!(
            r.max_abs_diff(&r_want) < TOL,
            "{}: R {r:?} vs {r_want:?}",
            row.what
        );
        assert!(
            t.max_abs_diff(&t_want) < TOL,
            "{}: T {t:?} vs {t_want:?}",
            row.what
        );
    }
}

// The fixture holds what it says: six structures at three wavelengths and
// five angles, with phases that matter (|m23| of reflection up to 0.6 under
// total internal reflection, and large for gold) and rows of total internal
// reflection (nothing transmitted).
#[test]
fn fixture_covers_the_cases() {
    let rows = rows();
    assert_eq!(rows.len(), 90);
    for case in [
        "soap_film_300nm",
        "mgf2_tio2_on_glass",
        "air_gap_150nm_in_glass",
        "gold_film_30nm_on_glass",
        "bulk_gold",
        "glass_to_air",
    ] {
        assert_eq!(
            rows.iter().filter(|r| r.what.starts_with(case)).count(),
            15,
            "{case}"
        );
    }
    let largest_phase_term = rows.iter().map(|r| r.entries[3].abs()).fold(0.0, f64::max);
    assert!(largest_phase_term > 0.5, "{largest_phase_term}");
    let tir = rows
        .iter()
        .filter(|r| r.what.starts_with("glass_to_air") && r.entries[4] < 1e-12);
    assert_eq!(tir.count(), 9);
}
