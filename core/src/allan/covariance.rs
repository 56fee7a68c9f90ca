//! Allan covariance of two rate channels (Vaccaro & Zaki, Sensors 2017, 17(2), 352;
//! model.md §6).

use super::{centred_cumsum, check_input, second_difference, AllanError, TauGrid};
use serde::{Deserialize, Serialize};

/// Allan covariance against τ. All vectors have one entry per τ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AllanCovCurve {
    /// Averaging times actually used, τ = m·τ₀, s.
    pub tau_s: Vec<f64>,
    /// Samples per cluster.
    pub m: Vec<usize>,
    /// Allan covariance, (°/s)².
    pub value: Vec<f64>,
    /// Number of products averaged, M − 2m + 1.
    pub n_terms: Vec<usize>,
}

/// Overlapping Allan covariance of two channels recorded over the same samples:
/// AC₁₂(τ) = ½ ⟨(ȳ₁(k+m) − ȳ₁(k)) (ȳ₂(k+m) − ȳ₂(k))⟩ over k = 0 … M − 2m, with
/// overlapping cluster means ȳ (Vaccaro & Zaki 2017, eq. for the Allan covariance).
/// AC₁₁ is the overlapping Allan variance of [`super::oadev`], and the same τ grid
/// rules apply (m ≤ ⌊(M−1)/2⌋).
///
/// ```
/// use gyroarray::allan::{allan_covariance, oadev, TauGrid};
/// let y = [892.0, 809.0, 823.0, 798.0, 671.0, 644.0, 883.0, 903.0, 677.0];
/// let ac = allan_covariance(&y, &y, 1.0, &TauGrid::Octave).unwrap();
/// let o = oadev(&y, 1.0, &TauGrid::Octave).unwrap();
/// assert!((ac.value[1] - o.adev[1] * o.adev[1]).abs() < 1e-9 * ac.value[1]);
/// ```
///
/// # Errors
/// As [`super::oadev`], plus channels of different lengths.
pub fn allan_covariance(
    y1: &[f64],
    y2: &[f64],
    tau0_s: f64,
    grid: &TauGrid,
) -> Result<AllanCovCurve, AllanError> {
    check_input(y1, "y1", tau0_s)?;
    check_input(y2, "y2", tau0_s)?;
    if y1.len() != y2.len() {
        return Err(AllanError::LengthMismatch {
            len1: y1.len(),
            len2: y2.len(),
        });
    }
    let len = y1.len();
    let ms = grid.cluster_sizes(tau0_s, len, (len - 1) / 2)?;
    let (s1, s2) = (centred_cumsum(y1), centred_cumsum(y2));
    let mut out = AllanCovCurve {
        tau_s: Vec::with_capacity(ms.len()),
        m: Vec::with_capacity(ms.len()),
        value: Vec::with_capacity(ms.len()),
        n_terms: Vec::with_capacity(ms.len()),
    };
    for m in ms {
        let n_terms = len - 2 * m + 1;
        let sum: f64 = (0..n_terms)
            .map(|k| second_difference(&s1, k, m) * second_difference(&s2, k, m))
            .sum();
        out.tau_s.push(m as f64 * tau0_s);
        out.m.push(m);
        out.value
            .push(sum / (2.0 * (m * m) as f64 * n_terms as f64));
        out.n_terms.push(n_terms);
    }
    Ok(out)
}
