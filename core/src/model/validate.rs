//! The checks a config's fields go through on their way to an [`ArrayModel`]: finite and
//! positive numbers, whole records, per-gyro lists, correlation matrices and the input
//! profile, each refusal naming its field and what is allowed.

use super::*;

pub(super) fn out_of_range(field: &str, value: f64, allowed: String) -> ModelError {
    ModelError::OutOfRange {
        field: field.to_string(),
        value,
        allowed,
    }
}

/// A finite number within ±[`MAX_MAGNITUDE`].
fn finite(field: &str, v: f64) -> Result<f64, ModelError> {
    if !v.is_finite() {
        return Err(ModelError::NotFinite {
            field: field.to_string(),
        });
    }
    if v.abs() > MAX_MAGNITUDE {
        return Err(out_of_range(
            field,
            v,
            format!("magnitudes above {MAX_MAGNITUDE:e} in this key's unit are outside any gyro's range"),
        ));
    }
    Ok(v)
}

pub(super) fn positive(field: &str, v: f64) -> Result<f64, ModelError> {
    let v = finite(field, v)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err(out_of_range(field, v, "it must be greater than 0".into()))
    }
}

pub(super) fn whole_samples(duration: f64, rate: f64) -> Result<usize, ModelError> {
    let exact = duration * rate;
    let rounded = libm::round(exact);
    if (exact - rounded).abs() > 1e-9 * rounded.max(1.0) {
        return Err(ModelError::NotWholeSamples { samples: exact });
    }
    if rounded < 2.0 {
        return Err(out_of_range(
            "duration_s",
            duration,
            "a record has at least 2 samples (duration_s × sample_rate_hz ≥ 2)".into(),
        ));
    }
    Ok(rounded as usize)
}

pub(super) fn indexed(field: &str, i: usize, v: &PerGyro) -> String {
    match v {
        PerGyro::Shared(_) => field.to_string(),
        PerGyro::Each(_) => format!("{field}[{}]", i + 1),
    }
}

fn expand(field: &str, v: &PerGyro, n: usize) -> Result<Vec<f64>, ModelError> {
    let values = match v {
        PerGyro::Shared(x) => vec![*x; n],
        PerGyro::Each(list) if list.len() == n => list.clone(),
        PerGyro::Each(list) => {
            return Err(ModelError::WrongLength {
                field: field.to_string(),
                expected: n,
                got: list.len(),
            })
        }
    };
    for (i, &x) in values.iter().enumerate() {
        finite(&indexed(field, i, v), x)?;
    }
    Ok(values)
}

/// A non-negative per-gyro value, converted to internal units.
pub(super) fn per_gyro(
    field: &str,
    v: &PerGyro,
    n: usize,
    convert: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, ModelError> {
    let values = expand(field, v, n)?;
    if let Some(i) = values.iter().position(|&x| x < 0.0) {
        return Err(out_of_range(
            &indexed(field, i, v),
            values[i],
            "it must be 0 (absent) or positive".into(),
        ));
    }
    Ok(values.into_iter().map(convert).collect())
}

/// A per-gyro value of either sign, converted to internal units.
pub(super) fn signed_per_gyro(
    field: &str,
    v: &PerGyro,
    n: usize,
    convert: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, ModelError> {
    Ok(expand(field, v, n)?.into_iter().map(convert).collect())
}

pub(super) fn correlation_matrix(
    field: &str,
    c: &Correlation,
    n: usize,
) -> Result<DMatrix<f64>, ModelError> {
    match c {
        Correlation::Constant(rho) => {
            let rho = finite(field, *rho)?;
            if n > 1 && !rho_range(n).contains(rho) {
                return Err(ModelError::RhoOutOfRange {
                    field: field.to_string(),
                    rho,
                    gyros: n,
                });
            }
            Ok(DMatrix::from_fn(
                n,
                n,
                |i, j| if i == j { 1.0 } else { rho },
            ))
        }
        Correlation::Matrix(rows) => {
            if rows.len() != n {
                return Err(ModelError::WrongLength {
                    field: field.to_string(),
                    expected: n,
                    got: rows.len(),
                });
            }
            for (i, row) in rows.iter().enumerate() {
                if row.len() != n {
                    return Err(ModelError::WrongLength {
                        field: format!("{field}[{}]", i + 1),
                        expected: n,
                        got: row.len(),
                    });
                }
                for (j, &v) in row.iter().enumerate() {
                    finite(&format!("{field}[{}][{}]", i + 1, j + 1), v)?;
                }
            }
            check_correlation_entries(field, rows)?;
            // Symmetric to MATRIX_TOLERANCE: the lower triangle is used.
            Ok(DMatrix::from_fn(n, n, |i, j| rows[i.max(j)][i.min(j)]))
        }
    }
}

// Index loops read as the matrix entries (i, j) they check.
#[allow(clippy::needless_range_loop)]
fn check_correlation_entries(field: &str, rows: &[Vec<f64>]) -> Result<(), ModelError> {
    let n = rows.len();
    for i in 0..n {
        if (rows[i][i] - 1.0).abs() > MATRIX_TOLERANCE {
            return Err(ModelError::NotUnitDiagonal {
                field: field.to_string(),
                i: i + 1,
                value: rows[i][i],
            });
        }
        for j in 0..i {
            if (rows[i][j] - rows[j][i]).abs() > MATRIX_TOLERANCE {
                return Err(ModelError::NotSymmetric {
                    field: field.to_string(),
                    i: i + 1,
                    j: j + 1,
                });
            }
            if rows[i][j].abs() > 1.0 {
                return Err(out_of_range(
                    &format!("{field}[{}][{}]", i + 1, j + 1),
                    rows[i][j],
                    "a correlation factor lies in [−1, 1]".into(),
                ));
            }
        }
    }
    Ok(())
}

pub(super) fn cholesky_lower(field: &str, corr: &DMatrix<f64>) -> Result<DMatrix<f64>, ModelError> {
    match corr.clone().cholesky() {
        Some(ch) => Ok(ch.l()),
        None => {
            let eig = corr.clone().symmetric_eigenvalues();
            Err(ModelError::NotPositiveDefinite {
                field: field.to_string(),
                min_eigenvalue: eig.iter().cloned().fold(f64::INFINITY, f64::min),
            })
        }
    }
}

pub(super) fn validate_input(input: &InputProfile, rate_hz: f64) -> Result<(), ModelError> {
    let nyquist = rate_hz / 2.0;
    let freq = |field: &str, f: f64| -> Result<(), ModelError> {
        let f = finite(field, f)?;
        if !(0.0..=nyquist).contains(&f) {
            return Err(out_of_range(
                field,
                f,
                format!("a frequency lies between 0 and the Nyquist frequency {nyquist} Hz"),
            ));
        }
        Ok(())
    };
    match *input {
        InputProfile::Zero => Ok(()),
        InputProfile::Constant { rate_deg_s } => finite("input.rate_deg_s", rate_deg_s).map(|_| ()),
        InputProfile::Sine {
            amplitude_deg_s,
            frequency_hz,
            phase_deg,
            offset_deg_s,
        } => {
            finite("input.amplitude_deg_s", amplitude_deg_s)?;
            finite("input.phase_deg", phase_deg)?;
            finite("input.offset_deg_s", offset_deg_s)?;
            freq("input.frequency_hz", frequency_hz)
        }
        InputProfile::Step { rate_deg_s, at_s } => {
            finite("input.rate_deg_s", rate_deg_s)?;
            finite("input.at_s", at_s).map(|_| ())
        }
        InputProfile::Chirp {
            amplitude_deg_s,
            f0_hz,
            f1_hz,
        } => {
            finite("input.amplitude_deg_s", amplitude_deg_s)?;
            freq("input.f0_hz", f0_hz)?;
            freq("input.f1_hz", f1_hz)
        }
    }
}
