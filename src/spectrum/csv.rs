//! Reading the CSV tables of spectra and indices: `wavelength_nm,value[,…]`
//! rows, `#` comments anywhere on a line, blank lines, and one optional header
//! line before the data. Shared by [`Spectrum::from_csv`](super::Spectrum) and
//! the index tables of `optics::dispersion`.

use super::SpectrumError;

/// The two columns of each data row: (wavelengths in nm, first value column).
/// Rows must have one of the `widths` numbers of columns (`expected` names them
/// for the message), finite numbers and strictly increasing wavelengths. An
/// error carries the 1-based line it is on.
pub fn read_two_columns(
    text: &str,
    widths: &[usize],
    expected: &str,
) -> Result<(Vec<f32>, Vec<f32>), (usize, SpectrumError)> {
    let (mut lambda_nm, mut values) = (Vec::new(), Vec::new());
    let mut last_line = 1;
    let mut seen_header = false;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        last_line = line_no;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let parsed: Option<Vec<f32>> = fields.iter().map(|f| f.parse().ok()).collect();
        let bad = |e| Err((line_no, e));
        match parsed {
            Some(v) if widths.contains(&v.len()) => {
                if let Some(x) = v.iter().find(|x| !x.is_finite()) {
                    return bad(SpectrumError::NotFinite {
                        what: "table entry",
                        value: *x as f64,
                    });
                }
                if let Some(&prev) = lambda_nm.last() {
                    if v[0] <= prev {
                        return bad(SpectrumError::BadTable(format!(
                            "wavelengths must increase strictly, but {prev} nm is followed by {} nm",
                            v[0]
                        )));
                    }
                }
                lambda_nm.push(v[0]);
                values.push(v[1]);
            }
            // One header line before any data is allowed: words, not
            // numbers joined by another separator (`400;0.5`)
            None if !seen_header && lambda_nm.is_empty() && is_header(&fields) => {
                seen_header = true;
            }
            None if lambda_nm.is_empty() && is_header(&fields) => {
                return bad(SpectrumError::BadTable(format!(
                    "a second header line, \"{line}\": one is allowed, before the data"
                )))
            }
            _ => {
                return bad(SpectrumError::BadTable(format!(
                    "expected {expected}, found \"{line}\""
                )))
            }
        }
    }
    if lambda_nm.len() < 2 {
        return Err((
            last_line,
            SpectrumError::BadTable(format!("needs at least 2 rows, got {}", lambda_nm.len())),
        ));
    }
    Ok((lambda_nm, values))
}

/// Whether the fields of a line make a header: none is a number, and none
/// starts like one.
fn is_header(fields: &[&str]) -> bool {
    fields.iter().all(|f| {
        f.parse::<f32>().is_err()
            && !f.starts_with(|c: char| c.is_ascii_digit() || matches!(c, '+' | '-' | '.'))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Result<(Vec<f32>, Vec<f32>), (usize, String)> {
        read_two_columns(text, &[2], "`wavelength_nm,value`").map_err(|(l, e)| (l, e.to_string()))
    }

    #[test]
    fn one_header_of_words_and_then_numbers() {
        let (l, v) = read("# measured\nwavelength_nm,value\n400,0.1 # blue\n\n500,0.2\n").unwrap();
        assert_eq!((l, v), (vec![400.0, 500.0], vec![0.1, 0.2]));
    }

    #[test]
    fn a_line_that_is_neither_is_named() {
        // Another separator is not taken for a header, and so is a second
        // header; an empty file is an error on its first line
        let cases = [
            ("400;0.1\n500;0.2\n", 1, "found \"400;0.1\""),
            ("400\t0.1\n", 1, "found \"400\t0.1\""),
            (
                "nm,value\nwavelength,reflectance\n400,0.1\n",
                2,
                "a second header line",
            ),
            ("", 1, "needs at least 2 rows, got 0"),
        ];
        for (text, line, message) in cases {
            let (at, e) = read(text).unwrap_err();
            assert_eq!(at, line, "{text:?}: {e}");
            assert!(e.contains(message), "{text:?}: {e}");
        }
    }
}
