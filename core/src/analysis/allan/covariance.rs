//! Allan covariance of two rate channels (Vaccaro & Zaki, Sensors 2017, 17(2), 352;
//! docs/model.md §6).

use super::stretches::Stretches;
use super::sums::{centred_cumsum, cross_sums, overlapping_sums};
use super::{check_len, cluster_sizes, sums_over, variance_of_sum, AllanError, Estimator, TauGrid};
use crate::record::{Record, Series};
use serde::{Deserialize, Serialize};

/// Allan covariance against τ. All vectors have one entry per τ. With gaps, as the Allan
/// deviation ([`super::oadev`]): only the windows inside one gap-free stretch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AllanCovCurve {
    /// Averaging times actually used, τ = m·τ₀, s.
    pub(crate) tau_s: Vec<f64>,
    /// Samples per cluster.
    pub(crate) m: Vec<usize>,
    /// Allan covariance, (°/s)².
    pub value: Vec<f64>,
    /// Number of products averaged, M − 2m + 1 (summed over the gap-free stretches).
    pub(crate) n_terms: Vec<usize>,
}

/// Overlapping Allan covariance of two channels recorded over the same samples:
/// AC₁₂(τ) = ½ ⟨(ȳ₁(k+m) − ȳ₁(k)) (ȳ₂(k+m) − ȳ₂(k))⟩ over k = 0 … M − 2m, with
/// overlapping cluster means ȳ (Vaccaro & Zaki 2017, eq. for the Allan covariance).
/// AC₁₁ is the overlapping Allan variance of [`super::oadev`], and the same τ grid
/// rules apply (m ≤ ⌊(M−1)/2⌋).
///
/// ```
/// use gyroarray::analysis::allan::{allan_covariance, oadev, TauGrid};
/// use gyroarray::record::Series;
/// let y = [892.0, 809.0, 823.0, 798.0, 671.0, 644.0, 883.0, 903.0, 677.0];
/// let y = Series::new("y", &y, 1.0).unwrap();
/// let ac = allan_covariance(y, y, &TauGrid::Octave).unwrap();
/// let o = oadev(y, &TauGrid::Octave).unwrap();
/// assert!((ac.value[1] - o.adev[1] * o.adev[1]).abs() < 1e-9 * ac.value[1]);
/// ```
///
/// # Errors
/// As [`super::oadev`], plus channels of different lengths, sample periods or gaps.
pub fn allan_covariance(
    y1: Series<'_>,
    y2: Series<'_>,
    grid: &TauGrid,
) -> Result<AllanCovCurve, AllanError> {
    let checked = Checked::new(&[y1, y2])?;
    if y1.period_s() != y2.period_s() {
        return Err(AllanError::PeriodMismatch {
            period1_s: y1.period_s(),
            period2_s: y2.period_s(),
        });
    }
    let tau0_s = y1.period_s();
    let ms = checked.cluster_sizes(grid)?;
    let (s1, s2) = (checked.cumsum(&y1), checked.cumsum(&y2));
    let sums = sums_over(&checked.stretches, &ms, |r, ms| {
        cross_sums(&s1[r.clone()], &s2[r], ms)
    });
    Ok(checked.curve(sums, tau0_s, &ms))
}

/// Allan covariances of every pair of the record's channels, as in [`allan_covariance`]:
/// entry `[i][j]`, j ≤ i, is AC_ij (so `[i][i]` is channel i's Allan variance). Row by row,
/// so at most two cumulative sums (one channel's and another's) exist at a time: channel i's
/// is built once for its row and each earlier channel's again within it.
///
/// # Errors
/// As [`allan_covariance`].
pub fn allan_covariance_matrix(
    record: &Record,
    grid: &TauGrid,
) -> Result<Vec<Vec<AllanCovCurve>>, AllanError> {
    let channels: Vec<Series<'_>> = record.series().map(|(_, s)| s).collect();
    let checked = Checked::new(&channels)?;
    let tau0_s = record.period_s();
    let ms = checked.cluster_sizes(grid)?;
    let stretches = &checked.stretches;
    let mut rows = Vec::with_capacity(channels.len());
    for (i, yi) in channels.iter().enumerate() {
        let si = checked.cumsum(yi);
        let mut row = Vec::with_capacity(i + 1);
        for yj in &channels[..i] {
            let sj = checked.cumsum(yj);
            let sums = sums_over(stretches, &ms, |r, ms| {
                cross_sums(&si[r.clone()], &sj[r], ms)
            });
            row.push(checked.curve(sums, tau0_s, &ms));
        }
        let sums = sums_over(stretches, &ms, |r, ms| overlapping_sums(&si[r], ms));
        row.push(checked.curve(sums, tau0_s, &ms));
        rows.push(row);
    }
    Ok(rows)
}

/// Channels of one length and the same gaps, at least [`super::MIN_SAMPLES`] long.
struct Checked<'a> {
    first: Series<'a>,
    stretches: Stretches,
}

impl<'a> Checked<'a> {
    fn new(channels: &[Series<'a>]) -> Result<Self, AllanError> {
        for y in channels {
            check_len(y)?;
        }
        let first = channels[0];
        if let Some(other) = channels.iter().find(|y| y.len() != first.len()) {
            return Err(AllanError::LengthMismatch {
                len1: first.len(),
                len2: other.len(),
            });
        }
        if channels.iter().any(|y| y.gaps() != first.gaps()) {
            return Err(AllanError::GapMismatch);
        }
        Ok(Checked {
            first,
            stretches: Stretches::of(&first),
        })
    }

    fn cluster_sizes(&self, grid: &TauGrid) -> Result<Vec<usize>, AllanError> {
        cluster_sizes(Estimator::Overlapping, &self.first, &self.stretches, grid)
    }

    /// The centred cumulative sum of `y`.
    fn cumsum(&self, y: &Series<'_>) -> Vec<f64> {
        centred_cumsum(y.samples(), y.mean())
    }

    /// The curve from the sums Σ_k d¹_k d²_k of each m of `ms`.
    fn curve(&self, sums: Vec<f64>, tau0_s: f64, ms: &[usize]) -> AllanCovCurve {
        let mut out = AllanCovCurve {
            tau_s: Vec::with_capacity(ms.len()),
            m: Vec::with_capacity(ms.len()),
            value: Vec::with_capacity(ms.len()),
            n_terms: Vec::with_capacity(ms.len()),
        };
        for (&m, sum) in ms.iter().zip(sums) {
            let n_terms = self.stretches.n_terms(Estimator::Overlapping, m);
            out.tau_s.push(m as f64 * tau0_s);
            out.m.push(m);
            out.value.push(variance_of_sum(sum, m, n_terms));
            out.n_terms.push(n_terms);
        }
        out
    }
}
