//! Allan deviation of gyro rate samples (IEEE Std 952-1997 Annex C, NIST SP 1065 §5.2).
//!
//! Conventions: rates in °/s, times in s, τ = m·τ₀ with m a whole number of samples per
//! cluster. All estimators work on the cumulative angle θ_k = τ₀ Σ_{i<k} y_i (docs/model.md §5),
//! built once per call, so each τ costs O(M) and allocates nothing. The mean rate
//! is removed before the sum: the Allan variance does not depend on it, and it keeps
//! the cumulative sum small, which preserves precision on biased records.
//!
//! Largest cluster size (documented choice, after SP 1065's requirement of at least two
//! terms): m ≤ ⌊(M−1)/2⌋ for the overlapping estimator (M − 2m + 1 ≥ 2 terms) and
//! m ≤ ⌊M/3⌋ for the non-overlapping one (⌊M/m⌋ − 1 ≥ 2 differences). At least 3
//! samples are needed.
//!
//! Gaps (a series from a log with dropped samples, [`crate::record::Gap`]): only the windows
//! that lie wholly inside one gap-free stretch are used. σ²(mτ₀) is the sum over stretches of
//! the squared second differences of that stretch's own cumulative sum, over 2m² times the
//! number of windows used; `n_terms`, the EDF and the interval count those windows (the EDF
//! pools the stretches' own, weighted by their windows). The largest m is then the largest
//! with at least two windows over all stretches (Σ (M_s − 2m + 1)⁺ ≥ 2 overlapping,
//! Σ (⌊M_s/m⌋ − 1)⁺ ≥ 2 non-overlapping), so it is set by the longest stretches: a grid stops
//! there, and an explicit τ beyond it is an error, as for a short record. The noise is
//! identified from the stretches too. Without gaps all of this is the plain estimator, bit
//! for bit.
//!
//! Confidence intervals follow SP 1065 eq. (45): with ν equivalent degrees of freedom,
//! σ² lies in [ν σ̂²/χ²_{1−α/2}(ν), ν σ̂²/χ²_{α/2}(ν)]. ν is Greenhall's EDF (Greenhall &
//! Riley 2003, as allantools' `edf_greenhall` and Stable32) for the estimator used and the
//! power-law noise dominant at that τ, which by default is identified from the data at each τ
//! by the lag-1 autocorrelation (Riley & Greenhall 2004); the curve says which type each τ
//! assumed and how it was chosen ([`AllanCurve::noise`], [`AllanCurve::noise_basis`]), and
//! [`AllanOptions::noise`] lets the caller fix the type or take it from a model instead.
//!
//! ```
//! use gyroarray::analysis::allan::{adev, oadev, TauGrid};
//! use gyroarray::record::Series;
//! // NBS14 test data (rate samples, τ0 = 1 s).
//! let y = [892.0, 809.0, 823.0, 798.0, 671.0, 644.0, 883.0, 903.0, 677.0];
//! let y = Series::new("NBS14", &y, 1.0).unwrap();
//! let o = oadev(y, &TauGrid::Octave).unwrap();
//! assert!((o.adev[1] / 85.95287 - 1.0).abs() < 1e-6);
//! let n = adev(y, &TauGrid::Octave).unwrap();
//! assert!((n.adev[1] / 115.8082 - 1.0).abs() < 1e-6);
//! ```

pub mod chi2;
mod covariance;
mod edf;
mod error;
mod greenhall;
mod grid;
mod noise;
mod noise_id;
#[cfg(test)]
mod reference;
mod stretches;
mod sums;
#[cfg(test)]
pub(crate) mod testdata;
#[cfg(test)]
mod tests;

pub use covariance::{allan_covariance, allan_covariance_matrix, AllanCovCurve};
pub use edf::{edf_overlapping, NoiseType};
pub(crate) use error::AllanError;
pub(crate) use greenhall::{edf as greenhall_edf, Stride};
pub use grid::{TauGrid, MAX_PER_DECADE};
pub use noise::{EdfNoise, NoiseBasis, PowerLawModel};
use stretches::Stretches;
use sums::{centred_cumsum, second_difference};

use crate::record::{OwnedSeries, Series};
use core::ops::Range;

use serde::{Deserialize, Serialize};

/// Probability content of ±1 standard deviation of a normal distribution, erf(1/√2):
/// the default confidence level (68.3 %).
pub(crate) const ONE_SIGMA_CONFIDENCE: f64 = 0.682_689_492_137_086;

/// An Allan deviation curve with confidence intervals. All vectors have one entry per τ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct AllanCurve {
    /// Averaging times actually used, τ = m·τ₀, s.
    pub tau_s: Vec<f64>,
    /// Samples per cluster.
    pub m: Vec<usize>,
    /// Allan deviation, °/s.
    pub adev: Vec<f64>,
    /// Lower end of the confidence interval, °/s.
    pub lo: Vec<f64>,
    /// Upper end of the confidence interval, °/s.
    pub hi: Vec<f64>,
    /// Number of squared differences averaged.
    pub n_terms: Vec<usize>,
    /// Equivalent degrees of freedom used for the interval.
    pub edf: Vec<f64>,
    /// The power-law noise the EDF assumes.
    pub noise: Vec<NoiseType>,
    /// How that noise was chosen.
    pub noise_basis: Vec<NoiseBasis>,
}

/// Options of [`oadev_with`] and [`adev_with`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct AllanOptions {
    /// Two-sided confidence level of `lo`..`hi`, strictly between 0 and 1.
    pub(crate) confidence: f64,
    /// The noise type each τ's EDF assumes: identified from the data at each τ (the
    /// default), fixed, or from a model.
    pub(crate) noise: EdfNoise,
}

impl Default for AllanOptions {
    fn default() -> Self {
        AllanOptions {
            confidence: ONE_SIGMA_CONFIDENCE,
            noise: EdfNoise::Identified,
        }
    }
}

/// Overlapping or non-overlapping clusters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Estimator {
    /// Every window of 2m samples ([`oadev`]).
    Overlapping,
    /// Consecutive clusters of m samples ([`adev`]).
    NonOverlapping,
}

impl Estimator {
    fn max_m(self, len: usize) -> usize {
        match self {
            Estimator::Overlapping => (len - 1) / 2,
            Estimator::NonOverlapping => len / 3,
        }
    }

    /// Windows at cluster size m in a stretch of `len` samples (none if `len` < 2m).
    fn terms_in(self, len: usize, m: usize) -> usize {
        match self {
            Estimator::Overlapping => (len + 1).saturating_sub(2 * m),
            Estimator::NonOverlapping => (len / m).saturating_sub(1),
        }
    }

    fn stride(self, m: usize) -> usize {
        match self {
            Estimator::Overlapping => 1,
            Estimator::NonOverlapping => m,
        }
    }
}

/// Overlapping Allan deviation with the default options (68.3 % interval, EDF for the noise
/// identified at each τ).
///
/// σ²(τ) = Σ_k (θ_{k+2m} − 2θ_{k+m} + θ_k)² / (2 τ² (M − 2m + 1)), the phase form of
/// NIST SP 1065 eq. (11) (frequency form eq. (10)); IEEE Std 952 Annex C.
///
/// # Errors
/// See [`AllanError`]: too few or non-finite samples, bad τ₀ or τ grid.
pub fn oadev(y: Series<'_>, grid: &TauGrid) -> Result<AllanCurve, AllanError> {
    oadev_with(y, grid, &AllanOptions::default())
}

/// The cluster sizes [`oadev`] evaluates for a record of `len` samples at period `tau0_s`
/// on `grid`, or `None` where it refuses such a record (fewer than 3 samples, a bad τ₀ or
/// grid; [`oadev`] says why). Lets a caller prepare for the curves before it has them
/// ([`crate::analysis::identify::FitPlan::for_record`]).
pub(crate) fn oadev_cluster_sizes(len: usize, tau0_s: f64, grid: &TauGrid) -> Option<Vec<usize>> {
    if len < 3 || !(tau0_s.is_finite() && tau0_s > 0.0) {
        return None;
    }
    let estimator = Estimator::Overlapping;
    grid.cluster_sizes(tau0_s, len, estimator.max_m(len)).ok()
}

/// The cluster sizes [`oadev`] evaluates for `y` (its length, period and gaps) on `grid`, or
/// `None` where it refuses `y`.
pub(crate) fn oadev_cluster_sizes_of(y: Series<'_>, grid: &TauGrid) -> Option<Vec<usize>> {
    prepare(Estimator::Overlapping, &y, grid, &AllanOptions::default())
        .ok()
        .map(|(ms, _)| ms)
}

/// Overlapping Allan deviation ([`oadev`]) with a chosen confidence level and choice of the
/// EDF's noise type.
///
/// # Errors
/// As [`oadev`], plus a confidence level outside (0, 1).
pub(crate) fn oadev_with(
    y: Series<'_>,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<AllanCurve, AllanError> {
    allan_curve(Estimator::Overlapping, y, grid, options)
}

/// [`oadev_with`] of a series given up, summed in place ([`allan_curve_owned`]): the same
/// curve and errors, bit for bit, with one copy of the samples at the peak, not two.
#[cfg(test)]
pub(crate) fn oadev_owned(
    y: OwnedSeries,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<AllanCurve, AllanError> {
    allan_curve_owned(Estimator::Overlapping, y, grid, options)
}

/// [`adev_with`] of a record given up, as [`oadev_owned`].
#[cfg(test)]
pub(crate) fn adev_owned(
    y: OwnedSeries,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<AllanCurve, AllanError> {
    allan_curve_owned(Estimator::NonOverlapping, y, grid, options)
}

/// Non-overlapping Allan deviation with the default options.
///
/// σ²(τ) = Σ_j (ȳ_{j+1} − ȳ_j)² / (2(n − 1)) over the n = ⌊M/m⌋ consecutive cluster
/// means ȳ_j (NIST SP 1065 eqs. (6), (7)). Its EDF is Greenhall's for the non-overlapping
/// estimator.
///
/// # Errors
/// As [`oadev`].
pub fn adev(y: Series<'_>, grid: &TauGrid) -> Result<AllanCurve, AllanError> {
    adev_with(y, grid, &AllanOptions::default())
}

/// Non-overlapping Allan deviation ([`adev`]) with a chosen confidence level and noise.
///
/// # Errors
/// As [`oadev_with`].
pub(crate) fn adev_with(
    y: Series<'_>,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<AllanCurve, AllanError> {
    allan_curve(Estimator::NonOverlapping, y, grid, options)
}

/// Confidence interval (lo, hi) of a deviation `dev` estimated with `edf` degrees of
/// freedom: dev·√(ν/χ²_{1−α/2}(ν)) .. dev·√(ν/χ²_{α/2}(ν)), α = 1 − `confidence`
/// (NIST SP 1065 eq. (45)). Returns NaNs unless `edf > 0` and 0 < confidence < 1.
///
/// ```
/// // 10 degrees of freedom, 90 %: χ²₀.₉₅ = 18.307, χ²₀.₀₅ = 3.940.
/// let (lo, hi) = gyroarray::analysis::allan::confidence_interval(1.0, 10.0, 0.9);
/// assert!((lo - (10.0f64 / 18.307038).sqrt()).abs() < 1e-6);
/// assert!((hi - (10.0f64 / 3.940299).sqrt()).abs() < 1e-6);
/// ```
pub fn confidence_interval(dev: f64, edf: f64, confidence: f64) -> (f64, f64) {
    let tail = 0.5 * (1.0 - confidence);
    let chi2_lo = chi2::chi2_quantile(tail, edf);
    let chi2_hi = chi2::chi2_quantile(1.0 - tail, edf);
    (
        dev * libm::sqrt(edf / chi2_hi),
        dev * libm::sqrt(edf / chi2_lo),
    )
}

/// EDF of the overlapping Allan variance of `y` at cluster size `m` if `noise` dominates
/// (Greenhall's algorithm), as [`oadev`] computes it for its intervals.
///
/// ```
/// use gyroarray::analysis::allan::{oadev_edf, NoiseType};
/// use gyroarray::record::Series;
/// let y = vec![0.0; 100_000];
/// let y = Series::new("y", &y, 1.0).unwrap();
/// // Greenhall & Riley's random-walk FM at m = 4096: 21.1 (white FM would give 34.6).
/// assert!((oadev_edf(y, 4096, NoiseType::RandomWalkFm) - 21.09).abs() < 0.01);
/// ```
///
/// With gaps, the EDF pools the stretches' own (see the module docs).
///
/// # Panics
/// If no gap-free stretch of `y` holds a window at `m` (2m samples).
pub fn oadev_edf(y: Series<'_>, m: usize, noise: NoiseType) -> f64 {
    oadev_edfs(y)(m, noise)
}

/// [`oadev_edf`] of `y` at any m and noise, kept without the samples (so `y` may be given up).
pub(crate) fn oadev_edfs(y: Series<'_>) -> impl Fn(usize, NoiseType) -> f64 {
    let stretches = Stretches::of(&y);
    move |m, noise| stretches.edf(Estimator::Overlapping, noise, m)
}

/// The overlapping Allan curve a record of `len` samples at period `tau0_s` on `grid` has in
/// expectation when its noise is `model`: σ(τ) from the model, and the EDF and interval that
/// [`oadev_with`] gives such a record with [`EdfNoise::Model`] (Greenhall's algorithm for the
/// model's dominant term at each τ). The record-length planner fits it to learn the
/// estimator's standard errors before any data exist.
///
/// # Errors
/// A record [`oadev`] would refuse (fewer than [`MIN_SAMPLES`] samples, a bad τ₀ or grid),
/// or a model with no term (every coefficient zero).
pub(crate) fn model_curve(
    model: &PowerLawModel,
    len: usize,
    tau0_s: f64,
    grid: &TauGrid,
) -> Result<AllanCurve, AllanError> {
    let Some(ms) = oadev_cluster_sizes(len, tau0_s, grid) else {
        return Err(AllanError::TooFewSamples {
            len,
            min: MIN_SAMPLES,
        });
    };
    let mut curve = AllanCurve {
        tau_s: Vec::with_capacity(ms.len()),
        m: Vec::with_capacity(ms.len()),
        adev: Vec::with_capacity(ms.len()),
        lo: Vec::with_capacity(ms.len()),
        hi: Vec::with_capacity(ms.len()),
        n_terms: Vec::with_capacity(ms.len()),
        edf: Vec::with_capacity(ms.len()),
        noise: Vec::with_capacity(ms.len()),
        noise_basis: Vec::with_capacity(ms.len()),
    };
    for m in ms {
        let tau = m as f64 * tau0_s;
        let Some(noise) = model.dominant(tau) else {
            return Err(AllanError::ZeroModel);
        };
        let avar = model.quantization / (tau * tau)
            + model.white / tau
            + model.flicker
            + model.random_walk * tau
            + model.ramp * tau * tau;
        let adev = libm::sqrt(avar);
        let edf = greenhall::edf(noise, len + 1, m, greenhall::Stride::Overlapping);
        let (lo, hi) = confidence_interval(adev, edf, ONE_SIGMA_CONFIDENCE);
        curve.tau_s.push(tau);
        curve.m.push(m);
        curve.adev.push(adev);
        curve.lo.push(lo);
        curve.hi.push(hi);
        curve.n_terms.push(Estimator::Overlapping.terms_in(len, m));
        curve.edf.push(edf);
        curve.noise.push(noise);
        curve.noise_basis.push(NoiseBasis::Model);
    }
    Ok(curve)
}

/// Least rate samples the estimators need.
pub(crate) const MIN_SAMPLES: usize = 3;

/// Checks that `y` has at least [`MIN_SAMPLES`] samples.
pub(crate) fn check_len(y: &Series<'_>) -> Result<(), AllanError> {
    if y.len() < MIN_SAMPLES {
        return Err(AllanError::TooFewSamples {
            len: y.len(),
            min: MIN_SAMPLES,
        });
    }
    Ok(())
}

/// Adds `part` to the running total of one sum over stretches (the first part is the total
/// as it is, so one stretch gives its own sum to the bit).
fn add_part(total: &mut Option<f64>, part: f64) {
    *total = Some(match *total {
        Some(t) => t + part,
        None => part,
    });
}

/// Σ_k Π_c d^c_k(m) over the windows inside one stretch, summed over the stretches, for
/// each m of `ms` (ascending): `sweep` of each stretch's cumulative sums (`s[a ..= b]` for
/// the samples a..b) and the prefix of `ms` whose windows fit in it.
fn sums_over(
    stretches: &Stretches,
    ms: &[usize],
    sweep: impl Fn(Range<usize>, &[usize]) -> Vec<f64>,
) -> Vec<f64> {
    let mut totals: Vec<Option<f64>> = vec![None; ms.len()];
    for r in stretches.ranges() {
        let fit = ms.partition_point(|&m| 2 * m <= r.end - r.start);
        if fit == 0 {
            continue;
        }
        for (t, part) in totals.iter_mut().zip(sweep(r.start..r.end + 1, &ms[..fit])) {
            add_part(t, part);
        }
    }
    totals
        .into_iter()
        .map(|t| t.expect("every m of the grid has windows"))
        .collect()
}

/// Non-overlapping Allan variance from the cumulative sum for cluster size m: the windows at
/// stride m from each stretch's start.
fn allan_variance(s: &[f64], stretches: &Stretches, m: usize, n_terms: usize) -> f64 {
    let stride = Estimator::NonOverlapping.stride(m);
    let mut total = None;
    for r in stretches.ranges() {
        let terms = Estimator::NonOverlapping.terms_in(r.end - r.start, m);
        if terms == 0 {
            continue;
        }
        let part = crate::record::sum::lane_sum_of(terms, |j| {
            let d = second_difference(s, r.start + j * stride, m);
            d * d
        });
        add_part(&mut total, part);
    }
    variance_of_sum(total.expect("m has windows"), m, n_terms)
}

/// σ² from Σ (second differences)² (or their products) over `n_terms` terms at cluster size
/// m: sum / (2 m² n). m² is taken in f64: m·m overflows a 32-bit usize (wasm) from
/// m = 65 536 on.
fn variance_of_sum(sum: f64, m: usize, n_terms: usize) -> f64 {
    sum / (2.0 * (m as f64 * m as f64) * n_terms as f64)
}

fn allan_curve(
    estimator: Estimator,
    y: Series<'_>,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<AllanCurve, AllanError> {
    let (ms, stretches) = prepare(estimator, &y, grid, options)?;
    let s = centred_cumsum(y.samples(), y.mean());
    Ok(curve_of(
        estimator,
        &s,
        &stretches,
        &ms,
        y.period_s(),
        options,
    ))
}

/// [`allan_curve`] that turns `y` into its centred cumulative sum in place.
pub(crate) fn allan_curve_owned(
    estimator: Estimator,
    y: OwnedSeries,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<AllanCurve, AllanError> {
    let ((ms, stretches), mean, tau0_s) = {
        let s = y.as_series();
        (
            prepare(estimator, &s, grid, options)?,
            s.mean(),
            s.period_s(),
        )
    };
    let mut y = y.into_samples();
    sums::centred_cumsum_in_place(&mut y, mean);
    Ok(curve_of(estimator, &y, &stretches, &ms, tau0_s, options))
}

/// Checks the length and the options; returns the cluster sizes and the stretches.
fn prepare(
    estimator: Estimator,
    y: &Series<'_>,
    grid: &TauGrid,
    options: &AllanOptions,
) -> Result<(Vec<usize>, Stretches), AllanError> {
    check_len(y)?;
    let confidence = options.confidence;
    if !(confidence > 0.0 && confidence < 1.0) {
        return Err(AllanError::InvalidConfidence { confidence });
    }
    let stretches = Stretches::of(y);
    let ms = cluster_sizes(estimator, y, &stretches, grid)?;
    Ok((ms, stretches))
}

/// The cluster sizes of `grid` up to the largest the stretches of `y` allow.
fn cluster_sizes(
    estimator: Estimator,
    y: &Series<'_>,
    stretches: &Stretches,
    grid: &TauGrid,
) -> Result<Vec<usize>, AllanError> {
    let len = y.len();
    let m_max = stretches.max_m(estimator);
    if !stretches.is_gapped() {
        return grid.cluster_sizes(y.period_s(), len, m_max);
    }
    if m_max == 0 {
        return Err(AllanError::StretchesTooShort {
            len,
            stretches: stretches.ranges().len(),
            longest: stretches.longest(),
            windows: stretches.n_terms(estimator, 1),
        });
    }
    grid.cluster_sizes(y.period_s(), len, m_max)
        .map_err(|e| match e {
            AllanError::TauAboveMaximum {
                tau_s,
                m,
                m_max,
                max_tau_s,
                ..
            } => AllanError::TauAboveStretches {
                tau_s,
                m,
                m_max,
                max_tau_s,
                longest: stretches.longest(),
            },
            other => other,
        })
}

/// The curve at cluster sizes `ms` from the centred cumulative sum `s` (M + 1 values) over
/// the gap-free `stretches`.
fn curve_of(
    estimator: Estimator,
    s: &[f64],
    stretches: &Stretches,
    ms: &[usize],
    tau0_s: f64,
    options: &AllanOptions,
) -> AllanCurve {
    let (sums, noise) = crate::par::join(
        || match estimator {
            Estimator::Overlapping => {
                sums_over(stretches, ms, |r, ms| sums::overlapping_sums(&s[r], ms))
            }
            Estimator::NonOverlapping => Vec::new(),
        },
        || noise::per_tau(&options.noise, s, stretches.ranges(), ms, tau0_s),
    );
    let mut curve = AllanCurve::with_capacity(ms.len());
    for (i, (&m, &(noise, basis))) in ms.iter().zip(&noise).enumerate() {
        let n_terms = stretches.n_terms(estimator, m);
        let var = match estimator {
            Estimator::Overlapping => variance_of_sum(sums[i], m, n_terms),
            Estimator::NonOverlapping => allan_variance(s, stretches, m, n_terms),
        };
        let dev = libm::sqrt(var);
        let edf = stretches.edf(estimator, noise, m);
        let (lo, hi) = confidence_interval(dev, edf, options.confidence);
        curve.tau_s.push(m as f64 * tau0_s);
        curve.m.push(m);
        curve.adev.push(dev);
        curve.lo.push(lo);
        curve.hi.push(hi);
        curve.n_terms.push(n_terms);
        curve.edf.push(edf);
        curve.noise.push(noise);
        curve.noise_basis.push(basis);
    }
    curve
}

impl AllanCurve {
    fn with_capacity(n: usize) -> Self {
        AllanCurve {
            tau_s: Vec::with_capacity(n),
            m: Vec::with_capacity(n),
            adev: Vec::with_capacity(n),
            lo: Vec::with_capacity(n),
            hi: Vec::with_capacity(n),
            n_terms: Vec::with_capacity(n),
            edf: Vec::with_capacity(n),
            noise: Vec::with_capacity(n),
            noise_basis: Vec::with_capacity(n),
        }
    }

    /// Number of τ points.
    pub fn len(&self) -> usize {
        self.tau_s.len()
    }

    /// True if the curve has no τ point.
    pub fn is_empty(&self) -> bool {
        self.tau_s.is_empty()
    }
}
