//! The validated gyro-array model (eqs. 1–2, 6 and 26).
//!
//! [`ArrayModel::new`] checks an [`ArrayConfig`] once: every value finite and in range,
//! per-gyro lists of length N, correlation matrices symmetric, unit-diagonal and positive
//! definite, the record size within a limit (checked before any memory is taken). Everything
//! downstream takes the validated model, in internal units (s, °/s).

use nalgebra::DMatrix;

use crate::model::config::{ArrayConfig, Correlation, InputProfile, PerGyro};
use crate::units;

/// Largest array the model accepts.
pub const MAX_GYROS: usize = 64;
/// Largest sample rate the model accepts (Hz).
pub const MAX_SAMPLE_RATE_HZ: f64 = 1.0e6;
/// Default limit on a record's size, channels × samples (CLI and core): 2.5·10⁸ values,
/// 2 GB of `f64`.
pub const MAX_RECORD_VALUES: usize = 250_000_000;
/// Limit on a record's size in the web page, channels × samples: 5·10⁷ values, 400 MB.
pub const PAGE_MAX_RECORD_VALUES: usize = 50_000_000;
/// Largest file the web page reads, bytes (2 GiB, within wasm32's `usize`), a piece at a
/// time: an 8 h, 400 Hz EuRoC CSV (1.26 GB) holds 4.6·10⁷ of [`PAGE_MAX_RECORD_VALUES`].
pub(crate) const PAGE_MAX_FILE_BYTES: u64 = 2 << 30;
/// Largest magnitude of any number in a config, in its key's unit: beyond it the simulation
/// would overflow, and no gyro comes near it.
pub(crate) const MAX_MAGNITUDE: f64 = 1e9;
/// Smallest sample rate accepted (Hz).
pub(crate) const MIN_SAMPLE_RATE_HZ: f64 = 1e-6;
/// Smallest non-zero quantization step (°/s): finer steps overflow y/q.
pub(crate) const MIN_QUANTIZATION_DEG_S: f64 = 1e-12;
/// Smallest non-zero angle quantization Q (°): finer steps overflow θ/step.
pub(crate) const MIN_ANGLE_QUANTIZATION_DEG: f64 = 1e-12;
/// Tolerance for symmetry and unit diagonal of a given correlation matrix.
pub(crate) const MATRIX_TOLERANCE: f64 = 1e-12;

pub mod config;
mod error;
pub mod json_words;
pub mod presets;
mod validate;

pub use error::ModelError;
use validate::{
    cholesky_lower, correlation_matrix, indexed, out_of_range, per_gyro, positive, signed_per_gyro,
    validate_input, whole_samples,
};

/// Open interval (lower, upper) of constant ρ for which eq (26) is positive definite.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RhoRange {
    /// −1/(N−1); −∞ for N ≤ 1 (ρ does not appear).
    pub lower: f64,
    /// 1; +∞ for N ≤ 1.
    pub(crate) upper: f64,
}

impl RhoRange {
    /// Whether ρ is strictly inside the range.
    pub fn contains(&self, rho: f64) -> bool {
        rho > self.lower && rho < self.upper
    }
}

/// Positive-definite range of constant ρ for N gyros: the eigenvalues of eq (26)'s
/// correlation matrix are 1 + (N−1)ρ (once) and 1 − ρ (N−1 times), so −1/(N−1) < ρ < 1.
/// For N ≤ 1 no ρ appears: (−∞, ∞).
///
/// ```
/// let r = gyroarray::model::rho_range(8);
/// assert!(r.contains(-0.142) && !r.contains(-0.143));
/// ```
pub fn rho_range(n: usize) -> RhoRange {
    if n <= 1 {
        RhoRange {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
        }
    } else {
        RhoRange {
            lower: -1.0 / (n as f64 - 1.0),
            upper: 1.0,
        }
    }
}

/// A validated array and run, in internal units (s, °/s).
#[derive(Clone, Debug)]
pub struct ArrayModel {
    config: ArrayConfig,
    samples: usize,
    arw: Vec<f64>,
    rrw: Vec<f64>,
    bias_instability: Vec<f64>,
    gauss_markov_sigma: Vec<f64>,
    gauss_markov_time_s: Vec<f64>,
    rate_ramp: Vec<f64>,
    constant_bias: Vec<f64>,
    angle_quantization: Vec<f64>,
    rate_quantization: Vec<f64>,
    range: Option<Vec<f64>>,
    rrw_corr: DMatrix<f64>,
    arw_corr: DMatrix<f64>,
    rrw_chol: DMatrix<f64>,
    arw_chol: DMatrix<f64>,
    q_omega: f64,
}

impl ArrayModel {
    /// Validates `config`; `max_values` bounds gyros × samples.
    pub fn new(config: &ArrayConfig, max_values: usize) -> Result<ArrayModel, ModelError> {
        let n = config.gyros;
        if n == 0 || n > MAX_GYROS {
            return Err(out_of_range(
                "gyros",
                n as f64,
                format!("the array has 1 to {MAX_GYROS} gyros"),
            ));
        }
        let rate = positive("sample_rate_hz", config.sample_rate_hz)?;
        if !(MIN_SAMPLE_RATE_HZ..=MAX_SAMPLE_RATE_HZ).contains(&rate) {
            return Err(out_of_range(
                "sample_rate_hz",
                rate,
                format!(
                    "a sample rate lies between {MIN_SAMPLE_RATE_HZ:e} and {MAX_SAMPLE_RATE_HZ} Hz"
                ),
            ));
        }
        let duration = positive("duration_s", config.duration_s)?;
        let samples = whole_samples(duration, rate)?;
        let values = samples as f64 * n as f64;
        if values > max_values as f64 {
            return Err(ModelError::TooLarge {
                values,
                limit: max_values,
            });
        }
        let arw = per_gyro(
            "arw_deg_rt_h",
            &config.arw_deg_rt_h,
            n,
            units::arw_to_internal,
        )?;
        let rrw = per_gyro(
            "rrw_deg_h_rt_h",
            &config.rrw_deg_h_rt_h,
            n,
            units::rrw_to_internal,
        )?;
        let bias_instability = per_gyro(
            "bias_instability_deg_h",
            &config.bias_instability_deg_h,
            n,
            units::bias_to_internal,
        )?;
        let gauss_markov_sigma = per_gyro(
            "gauss_markov_sigma_deg_h",
            &config.gauss_markov_sigma_deg_h,
            n,
            units::bias_to_internal,
        )?;
        let gauss_markov_time_s =
            per_gyro("gauss_markov_time_s", &config.gauss_markov_time_s, n, |v| v)?;
        for (i, (&tc, &s)) in gauss_markov_time_s
            .iter()
            .zip(&gauss_markov_sigma)
            .enumerate()
        {
            if s > 0.0 && tc <= 0.0 {
                return Err(out_of_range(
                    &indexed("gauss_markov_time_s", i, &config.gauss_markov_time_s),
                    tc,
                    "a Gauss–Markov bias (gauss_markov_sigma_deg_h > 0) needs a correlation time above 0 s".into(),
                ));
            }
        }
        let rate_ramp = signed_per_gyro(
            "rate_ramp_deg_h2",
            &config.rate_ramp_deg_h2,
            n,
            units::rate_ramp_to_internal,
        )?;
        let constant_bias = signed_per_gyro(
            "constant_bias_deg_h",
            &config.constant_bias_deg_h,
            n,
            units::bias_to_internal,
        )?;
        let angle_quantization = per_gyro(
            "angle_quantization_deg",
            &config.angle_quantization_deg,
            n,
            |v| v,
        )?;
        if let Some(i) = angle_quantization
            .iter()
            .position(|&q| q > 0.0 && q < MIN_ANGLE_QUANTIZATION_DEG)
        {
            return Err(out_of_range(
                &indexed("angle_quantization_deg", i, &config.angle_quantization_deg),
                angle_quantization[i],
                format!(
                    "an angle quantization Q is 0 (none) or at least {MIN_ANGLE_QUANTIZATION_DEG:e} °"
                ),
            ));
        }
        let rate_quantization =
            per_gyro("quantization_deg_s", &config.quantization_deg_s, n, |v| v)?;
        if let Some(i) = rate_quantization
            .iter()
            .position(|&q| q > 0.0 && q < MIN_QUANTIZATION_DEG_S)
        {
            return Err(out_of_range(
                &indexed("quantization_deg_s", i, &config.quantization_deg_s),
                rate_quantization[i],
                format!(
                    "a quantization step is 0 (none) or at least {MIN_QUANTIZATION_DEG_S:e} °/s"
                ),
            ));
        }
        let range = match &config.range_deg_s {
            None => None,
            Some(r) => {
                let r = per_gyro("range_deg_s", r, n, |v| v)?;
                if let Some(i) = r.iter().position(|&v| v <= 0.0) {
                    return Err(out_of_range(
                        "range_deg_s",
                        r[i],
                        "a measurement range is positive (°/s), or null for none".into(),
                    ));
                }
                Some(r)
            }
        };
        let rrw_corr = correlation_matrix("rrw_correlation", &config.rrw_correlation, n)?;
        let arw_corr = correlation_matrix("arw_correlation", &config.arw_correlation, n)?;
        let rrw_chol = cholesky_lower("rrw_correlation", &rrw_corr)?;
        let arw_chol = cholesky_lower("arw_correlation", &arw_corr)?;
        validate_input(&config.input, rate)?;
        let sqrt_q = positive(
            "filter.sqrt_q_omega_deg_h_rt_s",
            config.filter.sqrt_q_omega_deg_h_rt_s,
        )?;
        Ok(ArrayModel {
            config: config.clone(),
            samples,
            arw,
            rrw,
            bias_instability,
            gauss_markov_sigma,
            gauss_markov_time_s,
            rate_ramp,
            constant_bias,
            angle_quantization,
            rate_quantization,
            range,
            rrw_corr,
            arw_corr,
            rrw_chol,
            arw_chol,
            q_omega: units::q_omega_to_internal(sqrt_q),
        })
    }

    /// The config this model was validated from.
    pub fn config(&self) -> &ArrayConfig {
        &self.config
    }
    /// Number of gyros N.
    pub fn gyros(&self) -> usize {
        self.config.gyros
    }
    /// Number of samples per gyro.
    pub fn samples(&self) -> usize {
        self.samples
    }
    /// Sample rate (Hz).
    pub fn sample_rate_hz(&self) -> f64 {
        self.config.sample_rate_hz
    }
    /// Sample period T (s).
    pub fn period_s(&self) -> f64 {
        1.0 / self.config.sample_rate_hz
    }
    /// Seed of the random generator.
    pub fn seed(&self) -> u64 {
        self.config.seed
    }
    /// ARW N_i of each gyro (°/√s).
    pub fn arw(&self) -> &[f64] {
        &self.arw
    }
    /// RRW K_i of each gyro (°/s/√s).
    pub fn rrw(&self) -> &[f64] {
        &self.rrw
    }
    /// Bias instability B of each gyro (°/s): the flicker coefficient of IEEE Std 952.
    pub fn bias_instability(&self) -> &[f64] {
        &self.bias_instability
    }
    /// Stationary σ of each gyro's Gauss–Markov bias (°/s).
    pub(crate) fn gauss_markov_sigma(&self) -> &[f64] {
        &self.gauss_markov_sigma
    }
    /// Correlation time of each gyro's Gauss–Markov bias (s).
    pub(crate) fn gauss_markov_time_s(&self) -> &[f64] {
        &self.gauss_markov_time_s
    }
    /// Rate ramp R of each gyro (°/s², either sign).
    pub(crate) fn rate_ramp(&self) -> &[f64] {
        &self.rate_ramp
    }
    /// Constant bias of each gyro (°/s).
    pub(crate) fn constant_bias(&self) -> &[f64] {
        &self.constant_bias
    }
    /// Angle quantization Q of each gyro (°; 0 for none): the angle's step is √12·Q.
    pub(crate) fn angle_quantization(&self) -> &[f64] {
        &self.angle_quantization
    }
    /// Rate quantization step of each gyro (°/s; 0 for none).
    pub(crate) fn rate_quantization(&self) -> &[f64] {
        &self.rate_quantization
    }
    /// Measurement range of each gyro (±°/s), if any.
    pub(crate) fn range(&self) -> Option<&[f64]> {
        self.range.as_deref()
    }
    /// Correlation matrix ρ of the RRW noises.
    pub(crate) fn rrw_correlation(&self) -> &DMatrix<f64> {
        &self.rrw_corr
    }
    /// Correlation matrix C^n of the ARW noises.
    pub(crate) fn arw_correlation(&self) -> &DMatrix<f64> {
        &self.arw_corr
    }
    /// Lower Cholesky factor L of the RRW correlation (ρ = L Lᵀ).
    pub(crate) fn rrw_cholesky(&self) -> &DMatrix<f64> {
        &self.rrw_chol
    }
    /// Lower Cholesky factor of the ARW correlation.
    pub(crate) fn arw_cholesky(&self) -> &DMatrix<f64> {
        &self.arw_chol
    }
    /// Continuous RRW covariance Q_b, entries K_i K_j ρ_ij in (°/s)²/s (eq. 6).
    pub fn rrw_covariance(&self) -> DMatrix<f64> {
        scaled_covariance(&self.rrw, &self.rrw_corr)
    }
    /// Continuous ARW covariance R, entries N_i N_j C^n_ij in °²/s.
    pub(crate) fn arw_covariance(&self) -> DMatrix<f64> {
        scaled_covariance(&self.arw, &self.arw_corr)
    }
    /// q_ω of the filter's rate model, (°/s)²/s.
    pub(crate) fn q_omega(&self) -> f64 {
        self.q_omega
    }
    /// The true input rate ω at time `t_s` (°/s).
    pub fn true_rate(&self, t_s: f64) -> f64 {
        config::input_rate(&self.config.input, t_s, self.config.duration_s)
    }
}

fn scaled_covariance(sigma: &[f64], corr: &DMatrix<f64>) -> DMatrix<f64> {
    let n = sigma.len();
    DMatrix::from_fn(n, n, |i, j| sigma[i] * sigma[j] * corr[(i, j)])
}
