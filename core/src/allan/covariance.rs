//! Allan covariance of two rate channels (Vaccaro & Zaki, Sensors 2017, 17(2), 352;
//! model.md §6).

use super::{centred_cumsum, check_input, second_difference, AllanError, TauGrid, LANES};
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
    let sums = cross_sums(&s1, &s2, &ms);
    for (m, sum) in ms.into_iter().zip(sums) {
        let n_terms = len - 2 * m + 1;
        out.tau_s.push(m as f64 * tau0_s);
        out.m.push(m);
        out.value
            .push(sum / (2.0 * (m as f64 * m as f64) * n_terms as f64));
        out.n_terms.push(n_terms);
    }
    Ok(out)
}

/// Σ_k d¹_k(m)·d²_k(m) over k = 0 … M − 2m (d the second differences of `s1`, `s2`, of
/// equal length M + 1) for each m of `ms` (ascending), [`LANES`] cluster sizes per sweep
/// as in `overlapping_sums`: each sum in index order (bit-identical to one m at a time).
fn cross_sums(s1: &[f64], s2: &[f64], ms: &[usize]) -> Vec<f64> {
    let len = s1.len() - 1;
    let term = |k: usize, m: usize| second_difference(s1, k, m) * second_difference(s2, k, m);
    let mut out = Vec::with_capacity(ms.len());
    for group in ms.chunks(LANES) {
        // −0.0 is where `Iterator::sum` starts for f64.
        let mut acc = [-0.0; LANES];
        // A short last group repeats its largest m; the extra sums are dropped.
        let m: [usize; LANES] = core::array::from_fn(|i| group[i.min(group.len() - 1)]);
        let common = len - 2 * m[LANES - 1] + 1;
        let (a0, b0) = (&s1[..common], &s2[..common]);
        let a1: [&[f64]; LANES] = core::array::from_fn(|i| &s1[m[i]..][..common]);
        let a2: [&[f64]; LANES] = core::array::from_fn(|i| &s1[2 * m[i]..][..common]);
        let b1: [&[f64]; LANES] = core::array::from_fn(|i| &s2[m[i]..][..common]);
        let b2: [&[f64]; LANES] = core::array::from_fn(|i| &s2[2 * m[i]..][..common]);
        for k in 0..common {
            for i in 0..LANES {
                let da = a2[i][k] - 2.0 * a1[i][k] + a0[k];
                let db = b2[i][k] - 2.0 * b1[i][k] + b0[k];
                acc[i] += da * db;
            }
        }
        for (a, &m) in acc.iter_mut().zip(group) {
            for k in common..len - 2 * m + 1 {
                *a += term(k, m);
            }
        }
        out.extend_from_slice(&acc[..group.len()]);
    }
    out
}
