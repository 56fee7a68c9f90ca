//! Three ways to combine the array into one virtual gyro, over the same record:
//! the plain average, the optimal linear combination c = Q_b⁻¹1/(1ᵀQ_b⁻¹1) (minimum RRW
//! drift variance D_vg, Vaccaro & Zaki 2017; Section 4, eq 27), and the Kalman virtual gyro
//! of eqs (7)–(10) with the steady gain K_s or the time-varying K_k.
//!
//! The linear combiners are memoryless: they remove nothing from the common input and keep
//! the full ARW of the weighted sum (cᵀRc); the Kalman filter also low-passes with its
//! bandwidth set by q_ω (see `freq`). At zero frequency the steady filter weighs the biases by
//! G(1)·c ([`crate::fusion::theory::kalman_dc_weights`]), so its drift matches the optimal
//! combination as q_ω → ∞.
//!
//! A record with gaps ([`ACROSS_GAPS`]): the combined series has the record's samples and
//! gaps. The linear combiners weigh each sample on its own, so a gap changes nothing for
//! them; the Kalman combiners run each gap-free stretch from x̂₀ (and P₀) as a record of its
//! own ([`crate::fusion::kf::FusionFilter::run_steady`]), since the state cannot be carried
//! over samples the filter never saw.

use crate::fusion::kf::{FusionFilter, KfError, SteadyStateMethod};
use crate::fusion::theory::{optimal_weights, TheoryError};
use crate::record::Record;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// What the combiners do at a gap, in words (for a run's notes).
pub(crate) const ACROSS_GAPS: &str = "the Kalman filter started again from x̂₀ = 0 and P₀ = 0 at each gap-free stretch (its state is not carried over a gap), and the mean and the optimal combination, which have no memory, combined each sample as it is";

/// [`ACROSS_GAPS`] for a run without a Kalman filter: the linear combiners' part alone.
pub(crate) const ACROSS_GAPS_LINEAR: &str =
    "the mean and the optimal combination, which have no memory, combined each sample as it is";

/// How to combine the channels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Combiner {
    /// Plain average (1/N)Σy_i.
    Mean,
    /// Optimal linear combination Σc_i y_i, c = Q_b⁻¹1/(1ᵀQ_b⁻¹1).
    Optimal,
    /// Kalman virtual gyro with the steady-state gain K_s (eq 10), computed by the method.
    Kalman(SteadyStateMethod),
    /// Kalman virtual gyro with the time-varying gain K_k (eqs 7–10).
    KalmanTimeVarying,
}

/// Errors of [`combine`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CombineError {
    /// From the fusion filter (record checks, solver).
    #[error(transparent)]
    Kf(#[from] KfError),
    /// From the optimal weights.
    #[error(transparent)]
    Theory(#[from] TheoryError),
    /// `weights` has a different length than the record has channels.
    #[error("weights has {found} entries: it must have one per channel ({expected})")]
    WeightCount {
        /// Channels of the record.
        expected: usize,
        /// Entries of `weights`.
        found: usize,
    },
}

/// Weights of the linear combiners: 1/N each for [`Combiner::Mean`], c for
/// [`Combiner::Optimal`]; `None` for the Kalman combiners (not memoryless).
///
/// # Errors
/// [`CombineError::Theory`] if Q_b fails its Cholesky factorisation.
pub(crate) fn linear_weights(
    method: Combiner,
    filter: &FusionFilter,
) -> Result<Option<DVector<f64>>, CombineError> {
    let n = filter.n_gyros();
    Ok(match method {
        Combiner::Mean => Some(DVector::from_element(n, 1.0 / n as f64)),
        Combiner::Optimal => Some(optimal_weights(filter.qb())?),
        Combiner::Kalman(_) | Combiner::KalmanTimeVarying => None,
    })
}

/// Σ_i w_i y_i,k for each sample k of `record` (°/s).
///
/// # Errors
/// A weight count other than the record's channel count.
pub(crate) fn weighted_sum(weights: &[f64], record: &Record) -> Result<Vec<f64>, CombineError> {
    if weights.len() != record.gyros() {
        return Err(CombineError::WeightCount {
            expected: record.gyros(),
            found: weights.len(),
        });
    }
    Ok(sum_of(weights, record))
}

/// Σ_i w_i y_i,k, one weight per channel of `record`.
fn sum_of(weights: &[f64], record: &Record) -> Vec<f64> {
    let mut out = Vec::with_capacity(crate::record::channel_capacity(record.len()));
    out.resize(record.len(), 0.0);
    for (w, c) in weights.iter().zip(record.channels()) {
        for (o, y) in out.iter_mut().zip(c) {
            *o += w * y;
        }
    }
    out
}

/// Combines `record` (N channels, °/s) into one rate series (°/s) with the chosen method,
/// with the record's length and gaps (module docs). `filter` supplies Q_b (for the optimal
/// weights) and the Kalman model.
///
/// ```
/// use gyroarray::{fusion::combine::{combine, Combiner}, fusion::kf::FusionFilter};
/// use gyroarray::record::{default_names, Record};
/// use nalgebra::DMatrix;
/// let f = FusionFilter::new(DMatrix::identity(2, 2), DMatrix::identity(2, 2), 1.0, 0.1).unwrap();
/// let r = Record::new(10.0, default_names(2), vec![vec![1.0, 2.0], vec![3.0, 4.0]]).unwrap();
/// let y = combine(Combiner::Mean, &f, &r).unwrap();
/// assert_eq!(y, vec![2.0, 3.0]);
/// ```
///
/// # Errors
/// A record with another channel count than the filter's (before anything else can fail),
/// solver errors ([`CombineError::Kf`]), weight errors.
pub fn combine(
    method: Combiner,
    filter: &FusionFilter,
    record: &Record,
) -> Result<Vec<f64>, CombineError> {
    filter.check_record(record)?;
    match method {
        Combiner::Mean | Combiner::Optimal => {
            let w = linear_weights(method, filter)?.expect("linear combiner has weights");
            Ok(sum_of(w.as_slice(), record))
        }
        Combiner::Kalman(m) => {
            let gain = filter.steady_gain(m)?;
            Ok(filter.run_steady(&gain, record)?)
        }
        Combiner::KalmanTimeVarying => Ok(filter.run_time_varying(record)?),
    }
}

#[cfg(test)]
mod tests;
