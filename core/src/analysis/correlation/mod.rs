//! Estimating the RRW correlation matrix of an array from its record (Section 3).
//!
//! Two methods, so they can be compared on the same data:
//! - [`paper_method`]: eqs. (12)–(17) of the paper. ρ_y is the sample correlation of two
//!   outputs (means removed); each output's variance σ_y² splits into a white part σ_n² = N²/T
//!   (N, the ARW, from the Allan analysis) and a bias part σ_d² = σ_y² − σ_n² (eqs. 15–16);
//!   eq. (17) gives ρ_b = ρ_y σ_y1 σ_y2 / (σ_d1 σ_d2). Step 2, lost from the paper's text
//!   copy: for random-walk biases b = Σ w_b T, E\[b₁b₂\]/√(E\[b₁²\]E\[b₂²\]) = ρ_wb, so
//!   ρ_wb = ρ_b. Its weakness: two random walks from one record have a sample correlation that
//!   does not settle as the record grows (spurious correlation), so this estimate stays noisy.
//! - [`allan_method`]: the Allan covariance (Vaccaro & Zaki, Sensors 2017, 17(2), 352),
//!   AC_ij(τ) = ½⟨(ȳ_i(k+m) − ȳ_i(k))(ȳ_j(k+m) − ȳ_j(k))⟩, fitted over τ as
//!   AC_ij(τ) = R_ij/τ + Q_ij τ/3. This gives the ARW covariance R and the RRW covariance
//!   Q_b, and ρ_ij = Q_ij/√(Q_ii Q_jj).
//!
//! [`monte_carlo`] runs both over many seeds of a known array and reports each estimate's
//! mean and spread against the truth.
//!
//! Honest numbers: each ρ comes with a standard error — analytic for the Allan covariance
//! ([`uncertainty`]: Isserlis' theorem over the fitted model's spectra, the delta method for
//! the ratio), a parametric bootstrap on the identified model for the paper's method
//! ([`bootstrap_paper_method`]) — and a verdict: an estimate outside [−1, 1] is not a
//! correlation and is marked invalid (eq. 17 divides by drift variances that can be smaller
//! than the covariance); a matrix that is not positive definite is marked so and the nearest
//! correlation matrix ([`nearest_correlation`], Higham 2002) is offered beside it; a record
//! whose RRW the fit does not resolve gives `resolved: false` with the reason. Only an
//! estimate that is resolved, valid and definite feeds a filter or a combination's weights
//! ([`Estimate::for_model`]); otherwise they take the drifts as independent and say so.

mod allan;
mod bootstrap;
mod correlate;
mod monte_carlo;
mod nearest;
mod paper;
#[cfg(test)]
mod tests;
mod uncertainty;
mod verdict;

pub(crate) use allan::{allan_method, allan_method_on, allan_method_with, lower_pairs};
pub use bootstrap::{
    bootstrap_paper_method, bootstrap_runs_within_budget, BOOTSTRAP_BUDGET_VALUES, BOOTSTRAP_RUNS,
    MIN_BOOTSTRAP_RUNS,
};
pub use correlate::{correlate, Correlated};
pub(crate) use correlate::{estimate_rrw, BootstrapRuns};
pub use monte_carlo::{check_runs, monte_carlo, MonteCarlo, Spread};
pub use nearest::nearest_correlation;
#[cfg(test)]
pub(crate) use paper::paper_method;
pub(crate) use paper::{paper_method_on, paper_method_plan, paper_method_with};
pub(crate) use verdict::require_channel_rrw;

use crate::record::Record;
use nalgebra::DMatrix;
use serde::Serialize;

use crate::analysis::allan::AllanError;
use crate::analysis::identify::IdentifyError;
use crate::catalogue::{name_traits, Catalogue};
use crate::model::ModelError;

/// Why a correlation could not be estimated.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CorrelationError {
    /// Fewer than two channels.
    #[error(
        "correlation: the record has {}; at least 2 are needed",
        crate::format::count(*.0, "channel", "channels")
    )]
    TooFewChannels(usize),
    /// The Allan computation refused the data.
    #[error("correlation: {0}")]
    Allan(#[from] AllanError),
    /// The noise identification refused a channel's Allan curve.
    #[error("correlation: {0}")]
    Identify(IdentifyError),
    /// A channel's ARW could not be resolved, so its white-noise variance is unknown.
    #[error(
        "correlation (paper method): the ARW of channel {channel} is not resolved by the Allan analysis, so its white-noise variance is unknown"
    )]
    ArwNotResolved {
        /// 1-based channel.
        channel: usize,
    },
    /// A channel's bias part σ_d² = σ_y² − σ_n² is not positive: no drift to correlate.
    #[error(
        "correlation (paper method): channel {channel}'s variance is all white noise (σ_d² ≤ 0); there is no drift to correlate"
    )]
    NoDrift {
        /// 1-based channel.
        channel: usize,
    },
    /// The Allan-covariance fit found no positive RRW variance for a channel.
    #[error(
        "correlation (Allan method): the fit gives no positive RRW variance for channel {channel}; record longer so the +½ slope shows"
    )]
    NoRrw {
        /// 1-based channel.
        channel: usize,
    },
    /// The Monte Carlo configuration is invalid.
    #[error("monte carlo: {0}")]
    Model(ModelError),
    /// A bootstrap replica could not take the record's gaps.
    #[error("correlation: {0}")]
    Record(crate::record::RecordError),
    /// Monte Carlo run count out of range.
    #[error("monte carlo: {0} runs is not allowed; use {MIN_RUNS} to {MAX_RUNS}")]
    Runs(usize),
    /// Too few bootstrap runs for a standard error.
    #[error("bootstrap: {0} runs is not allowed; use at least {MIN_BOOTSTRAP_RUNS}")]
    BootstrapRuns(usize),
}

/// Fewest Monte Carlo runs accepted: a spread needs two.
pub const MIN_RUNS: usize = 2;
/// Most Monte Carlo runs accepted.
pub const MAX_RUNS: usize = 1000;

/// The two estimators, by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CorrelationMethod {
    /// [`paper_method`]: eqs. (12)–(17) of the paper.
    Paper,
    /// [`allan_method`]: the Allan covariance.
    Allan,
}

impl Catalogue for CorrelationMethod {
    const KIND: &'static str = "method";
    const ALL: &'static [CorrelationMethod] = &[CorrelationMethod::Paper, CorrelationMethod::Allan];

    fn name(self) -> &'static str {
        match self {
            CorrelationMethod::Paper => "paper",
            CorrelationMethod::Allan => "allan",
        }
    }

    fn label(self) -> &'static str {
        match self {
            CorrelationMethod::Paper => "the paper's method (Section 3, eqs 12–17)",
            CorrelationMethod::Allan => "Allan covariance (Vaccaro & Zaki 2017)",
        }
    }
}

name_traits!(CorrelationMethod);

impl CorrelationMethod {
    /// Estimates the RRW correlation of `record` with this method.
    ///
    /// # Errors
    /// As [`paper_method`] or [`allan_method`].
    #[cfg(test)]
    pub(crate) fn estimate(self, record: &Record) -> Result<Estimate, CorrelationError> {
        match self {
            CorrelationMethod::Paper => paper_method(record),
            CorrelationMethod::Allan => allan_method(record),
        }
    }
}

/// An estimate that could be made, or why not.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Estimated<T> {
    /// The estimate.
    Estimate(T),
    /// Why there is none, in words.
    Failed(String),
}

impl<T> Estimated<T> {
    /// The estimate, if there is one.
    pub fn ok(&self) -> Option<&T> {
        match self {
            Estimated::Estimate(t) => Some(t),
            Estimated::Failed(_) => None,
        }
    }
}

/// An estimate of one pair that is not a correlation.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct InvalidPair {
    /// 0-based channels, i > j.
    pub i: usize,
    /// The other channel.
    pub j: usize,
    /// The number the method gave.
    pub(crate) value: f64,
    /// Why it is not a ρ, in words.
    pub reason: String,
}

/// An estimated RRW correlation matrix, with its standard errors and what it can be used for.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Estimate {
    /// ρ_ij, N×N, unit diagonal; `None` where the method's number is not a correlation
    /// (see `invalid`).
    pub rrw_correlation: Vec<Vec<Option<f64>>>,
    /// One standard error of each ρ_ij (0 on the diagonal), when known.
    pub std_err: Option<Vec<Vec<f64>>>,
    /// How the standard errors were obtained, or why there are none.
    pub std_err_basis: String,
    /// 95 % interval of each ρ_ij, [lo, hi] (the diagonal [1, 1]), when known: ρ̂ ± 1.96 se
    /// for the Allan covariance, Fisher's z = atanh ρ ± 1.96 se_z back-transformed for the
    /// paper method's bootstrap (its estimates are bounded and far from normal).
    pub(crate) interval95: Option<Vec<Vec<[f64; 2]>>>,
    /// Whether every channel's RRW is resolved, so the estimate means something.
    pub resolved: bool,
    /// Why not, when it is not.
    pub unresolved_reason: Option<String>,
    /// The pairs whose number is outside [−1, 1].
    pub invalid: Vec<InvalidPair>,
    /// Whether the matrix (invalid entries clipped to ±1) is positive definite.
    pub(crate) positive_definite: bool,
    /// Its smallest eigenvalue.
    pub smallest_eigenvalue: f64,
    /// The nearest positive definite correlation matrix, offered when it is not.
    pub nearest_positive_definite: Option<Vec<Vec<f64>>>,
    /// Allan method: ARW covariance R (°²/s); paper method: `None`.
    pub(crate) arw_covariance: Option<Vec<Vec<f64>>>,
    /// Allan method: RRW covariance Q_b ((°/s)²/s); paper method: `None`.
    pub(crate) rrw_covariance: Option<Vec<Vec<f64>>>,
    /// Allan method: the covariance of R's entries R_ij, j ≤ i, taken row by row
    /// ([`lower_pairs`]), analytic ([`uncertainty`]); `None` for the paper method or
    /// when the standard errors were not computed.
    #[serde(skip)]
    pub(crate) arw_covariance_errors: Option<Vec<Vec<f64>>>,
}

impl Estimate {
    /// The estimate from the method's raw matrix `rho` (unit diagonal): invalid entries
    /// marked, definiteness checked, the nearest definite matrix offered if needed.
    fn from_raw(
        rho: Vec<Vec<f64>>,
        std_err: Option<Vec<Vec<f64>>>,
        std_err_basis: String,
        arw_covariance: Option<Vec<Vec<f64>>>,
        rrw_covariance: Option<Vec<Vec<f64>>>,
    ) -> Estimate {
        let n = rho.len();
        let mut invalid = Vec::new();
        for (i, row) in rho.iter().enumerate() {
            for (j, &v) in row.iter().enumerate().take(i) {
                if !(-1.0..=1.0).contains(&v) {
                    invalid.push(InvalidPair {
                        i,
                        j,
                        value: v,
                        reason: format!(
                            "{v:.3} is outside [−1, 1]: the method's covariance is larger than its variances allow, so it is not a correlation"
                        ),
                    });
                }
            }
        }
        let clipped = DMatrix::from_fn(n, n, |i, j| rho[i][j].clamp(-1.0, 1.0));
        let smallest = nearest::smallest_eigenvalue(&clipped);
        let definite = smallest > 0.0 && clipped.clone().cholesky().is_some();
        let nearest = (!definite).then(|| matrix_rows(&nearest_correlation(&clipped)));
        Estimate {
            rrw_correlation: rho
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|&v| (-1.0..=1.0).contains(&v).then_some(v))
                        .collect()
                })
                .collect(),
            interval95: std_err.as_ref().map(|se| {
                (0..n)
                    .map(|i| {
                        (0..n)
                            .map(|j| {
                                let v = rho[i][j];
                                [
                                    (v - Z95 * se[i][j]).clamp(-1.0, 1.0),
                                    (v + Z95 * se[i][j]).clamp(-1.0, 1.0),
                                ]
                            })
                            .collect()
                    })
                    .collect()
            }),
            std_err,
            std_err_basis,
            resolved: true,
            unresolved_reason: None,
            invalid,
            positive_definite: definite,
            smallest_eigenvalue: smallest,
            nearest_positive_definite: nearest,
            arw_covariance,
            rrw_covariance,
            arw_covariance_errors: None,
        }
    }

    /// ρ_ij, or `None` if invalid.
    pub fn rho(&self, i: usize, j: usize) -> Option<f64> {
        self.rrw_correlation[i][j]
    }

    /// Whether the estimate may feed a filter or a combination's weights: resolved, every
    /// entry a correlation, and positive definite.
    pub(crate) fn usable_for_model(&self) -> bool {
        self.resolved && self.invalid.is_empty() && self.positive_definite
    }

    /// The RRW correlation a filter or a combination's weights use (docs/model.md §6): the
    /// estimate itself when [`Estimate::usable_for_model`], else independence (the identity),
    /// with a sentence saying why. The nearest definite matrix is not used there: it keeps
    /// an eigenvalue near 0, so its Q_b is nearly singular, and weights optimal for it run
    /// far outside [0, 1] on noise (an estimate with a smallest eigenvalue of −0.34 gave
    /// weights from −0.92 to 1.08 and a theory RF of 1754).
    pub(crate) fn for_model(&self) -> (Vec<Vec<f64>>, Option<String>) {
        let n = self.rrw_correlation.len();
        if self.usable_for_model() {
            let m = self
                .rrw_correlation
                .iter()
                .map(|row| {
                    row.iter()
                        .map(|v| v.expect("a usable estimate has every entry"))
                        .collect()
                })
                .collect();
            return (m, None);
        }
        let why = if !self.resolved {
            format!(
                "it is not resolved ({})",
                self.unresolved_reason
                    .as_deref()
                    .unwrap_or("the record does not resolve it")
            )
        } else if !self.invalid.is_empty() {
            format!(
                "{} outside [−1, 1]",
                crate::format::count(self.invalid.len(), "entry is", "entries are")
            )
        } else {
            format!(
                "it is not positive definite (smallest eigenvalue {:.3})",
                self.smallest_eigenvalue
            )
        };
        let identity = (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
        (
            identity,
            Some(format!(
                "the estimated RRW correlation is not used, as {why}: the gyros' drifts are taken as independent (ρ = 0)"
            )),
        )
    }

    /// A positive definite correlation matrix to simulate records from (the bootstrap's
    /// replicas): the estimate where it is one, else the nearest one (Higham 2002), entries
    /// outside [−1, 1] clipped first.
    pub(crate) fn for_simulation(&self) -> Vec<Vec<f64>> {
        match &self.nearest_positive_definite {
            Some(m) => m.clone(),
            None => self
                .rrw_correlation
                .iter()
                .map(|row| row.iter().map(|v| v.unwrap_or(0.0)).collect())
                .collect(),
        }
    }
}

fn matrix_rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

fn check(channels: &[Vec<f64>]) -> Result<usize, CorrelationError> {
    match channels.len() {
        n if n >= 2 => Ok(n),
        n => Err(CorrelationError::TooFewChannels(n)),
    }
}

fn mean_var(y: &[f64]) -> (f64, f64) {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    (
        mean,
        y.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n,
    )
}

/// The two-sided 95 % normal quantile.
const Z95: f64 = 1.959_963_984_540_054;
