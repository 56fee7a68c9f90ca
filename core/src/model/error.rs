//! Why a configuration was refused.

use super::rho_range;

/// Why a configuration was refused. Each message names the field and what is allowed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// The JSON could not be read into a config (syntax, unknown key, wrong type).
    #[error("{}: {message}", json_prefix(.path))]
    Json {
        /// Key path such as `input.frequency_hz`; empty for the top level.
        path: String,
        /// What the JSON reader said, with line and column.
        message: String,
    },
    /// A value is NaN or infinite.
    #[error("{field}: must be a finite number (got NaN or infinity)")]
    NotFinite {
        /// The field.
        field: String,
    },
    /// A value is outside its allowed range.
    #[error("{field}: {value} is not allowed; {allowed}")]
    OutOfRange {
        /// The field.
        field: String,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        allowed: String,
    },
    /// A per-gyro list or a matrix has the wrong size.
    #[error(
        "{field}: has {got} entries but the array has {expected} gyros; give one number for all or exactly {expected}"
    )]
    WrongLength {
        /// The field.
        field: String,
        /// The length required (N).
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A constant correlation outside the positive-definite range −1/(N−1) < ρ < 1.
    #[error(
        "{field}: ρ = {rho} makes the correlation matrix of {gyros} gyros not positive definite; a constant ρ must satisfy {:.6} < ρ < 1 (−1/(N−1) for N = {gyros})",
        rho_range(*.gyros).lower
    )]
    RhoOutOfRange {
        /// The field.
        field: String,
        /// ρ given.
        rho: f64,
        /// The number of gyros.
        gyros: usize,
    },
    /// A correlation matrix that is not symmetric.
    #[error("{field}: the matrix is not symmetric: entry ({i}, {j}) differs from ({j}, {i})")]
    NotSymmetric {
        /// The field.
        field: String,
        /// Row (1-based).
        i: usize,
        /// Column (1-based).
        j: usize,
    },
    /// A correlation matrix whose diagonal is not 1.
    #[error(
        "{field}: a correlation matrix has 1 on its diagonal, but entry ({i}, {i}) is {value}"
    )]
    NotUnitDiagonal {
        /// The field.
        field: String,
        /// Row (1-based).
        i: usize,
        /// The diagonal value given.
        value: f64,
    },
    /// A correlation matrix that is symmetric but not positive definite.
    #[error(
        "{field}: the matrix is not positive definite (smallest eigenvalue {min_eigenvalue:.3e}); no set of gyros can have these correlations"
    )]
    NotPositiveDefinite {
        /// The field.
        field: String,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// A key this format no longer reads, with what to write instead.
    #[error("{key}: {advice}")]
    RetiredKey {
        /// The key as written.
        key: String,
        /// What replaces it.
        advice: String,
    },
    /// `duration_s × sample_rate_hz` is not a whole number of samples.
    #[error(
        "duration_s: duration_s × sample_rate_hz = {samples} is not a whole number of samples"
    )]
    NotWholeSamples {
        /// duration × rate.
        samples: f64,
    },
    /// The record would be larger than the limit.
    #[error(
        "duration_s: gyros × samples = {values:.0} values is above the limit of {limit} values; shorten the record, lower the rate or use fewer gyros"
    )]
    TooLarge {
        /// channels × samples requested.
        values: f64,
        /// The limit.
        limit: usize,
    },
}

/// The place a JSON error names: its key path, or `config` for the text as a whole.
fn json_prefix(path: &str) -> &str {
    if path.is_empty() {
        "config"
    } else {
        path
    }
}

impl ModelError {
    /// The config key the error is about (`input.frequency_hz`, `rrw_correlation[2][3]`…);
    /// empty when the JSON text as a whole is at fault.
    pub fn field(&self) -> &str {
        match self {
            ModelError::Json { path, .. } => path,
            ModelError::RetiredKey { key, .. } => key,
            ModelError::NotFinite { field }
            | ModelError::OutOfRange { field, .. }
            | ModelError::WrongLength { field, .. }
            | ModelError::RhoOutOfRange { field, .. }
            | ModelError::NotSymmetric { field, .. }
            | ModelError::NotUnitDiagonal { field, .. }
            | ModelError::NotPositiveDefinite { field, .. } => field,
            ModelError::NotWholeSamples { .. } | ModelError::TooLarge { .. } => "duration_s",
        }
    }
}
