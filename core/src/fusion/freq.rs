//! Frequency response of the steady-state fusion filter from a common input rate ω to the
//! virtual-gyro output ω̂ (docs/model.md §3; the paper's Figure 11).
//!
//! With A = (I − K_sH)Φ (Φ = I):
//! G(z) = e_ωᵀ (I − A z⁻¹)⁻¹ K_s 1_N, evaluated at z = e^{j2πfT}.
//!
//! A has the eigenvalue 1 (eigenvector: the unobservable mode [1 … 1, −1]), so I − A z⁻¹ is
//! singular at z = 1. The pole cancels (the left eigenvector w of that eigenvalue has
//! wᵀK_s = 0), and by the push-through identity (I − (I − KH)z⁻¹)⁻¹K = K(I − (I − HK)z⁻¹)⁻¹
//! the same response is the N×N form
//! G(z) = k_ω (I − (I − HK_s) z⁻¹)⁻¹ 1_N  (k_ω: ω-row of K_s),
//! which is regular at z = 1. [`response`] uses it; [`response_full`] is the literal
//! (N+1)-dimensional formula, kept as a cross-check (tests compare them).
#![allow(non_snake_case)]

use nalgebra::{Complex, DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// 1/√2: the half-power magnitude.
const HALF_POWER: f64 = core::f64::consts::FRAC_1_SQRT_2;

/// Errors of the frequency-response functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FreqError {
    /// `gain` is not (N+1)×N or has non-finite entries.
    #[error(
        "gain is {rows}×{cols} or has non-finite entries: it must be a finite (N+1)×N \
         steady-state gain"
    )]
    BadGain {
        /// Rows of the gain given.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// `period_s` is not finite and positive.
    #[error("period_s = {period_s}: it must be finite and > 0")]
    BadPeriod {
        /// The value given, s.
        period_s: f64,
    },
    /// A frequency is negative, non-finite or above Nyquist.
    #[error("frequency {f_hz} Hz: it must be in [0, {nyquist_hz}] Hz (0 to Nyquist)")]
    BadFrequency {
        /// The frequency given, Hz.
        f_hz: f64,
        /// The Nyquist frequency 1/(2T), Hz.
        nyquist_hz: f64,
    },
    /// The linear system at a frequency is singular.
    #[error("I − (I − HK)z⁻¹ is singular at {f_hz} Hz")]
    Singular {
        /// The frequency, Hz.
        f_hz: f64,
    },
    /// `n_points` of a grid below 2.
    #[error("n_points = {n_points}: a grid needs at least 2")]
    BadGrid {
        /// The value given.
        n_points: usize,
    },
    /// |G(0)| is already ≤ 1/√2: no −3 dB point above DC.
    #[error("DC gain |G(0)| = {dc_gain} ≤ 1/√2: no −3 dB bandwidth (raise q_omega)")]
    DcGainBelowHalfPower {
        /// |G(0)|.
        dc_gain: f64,
    },
    /// |G| stays above 1/√2 up to Nyquist.
    #[error(
        "|G| = {magnitude_at_nyquist} > 1/√2 at Nyquist ({nyquist_hz} Hz): the −3 dB \
         bandwidth is not reached below Nyquist"
    )]
    NotReachedBelowNyquist {
        /// The Nyquist frequency, Hz.
        nyquist_hz: f64,
        /// |G| there.
        magnitude_at_nyquist: f64,
    },
}

/// Frequency response sampled on a grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrequencyResponse {
    /// Frequencies (Hz).
    pub freq_hz: Vec<f64>,
    /// |G|.
    pub(crate) magnitude: Vec<f64>,
    /// 20·log10|G| (dB).
    pub magnitude_db: Vec<f64>,
    /// arg G (rad, in (−π, π]).
    pub phase_rad: Vec<f64>,
}

fn check(gain: &DMatrix<f64>, period_s: f64) -> Result<usize, FreqError> {
    let n = gain.ncols();
    if n == 0 || gain.nrows() != n + 1 || gain.iter().any(|v| !v.is_finite()) {
        return Err(FreqError::BadGain {
            rows: gain.nrows(),
            cols: n,
        });
    }
    if !(period_s.is_finite() && period_s > 0.0) {
        return Err(FreqError::BadPeriod { period_s });
    }
    Ok(n)
}

fn z_inverse(f_hz: f64, period_s: f64) -> Result<Complex<f64>, FreqError> {
    let nyquist_hz = 0.5 / period_s;
    if !(f_hz.is_finite() && (0.0..=nyquist_hz).contains(&f_hz)) {
        return Err(FreqError::BadFrequency { f_hz, nyquist_hz });
    }
    let theta = 2.0 * core::f64::consts::PI * f_hz * period_s;
    Ok(Complex::new(libm::cos(theta), -libm::sin(theta)))
}

/// G(e^{j2πfT}) by the N×N form k_ω (I − (I − HK_s)z⁻¹)⁻¹ 1_N (module docs), LU solve.
///
/// # Errors
/// Bad gain, period or frequency (0 ≤ f ≤ 1/(2T)); a singular system.
pub(crate) fn response(
    gain: &DMatrix<f64>,
    period_s: f64,
    f_hz: f64,
) -> Result<Complex<f64>, FreqError> {
    let n = check(gain, period_s)?;
    let zi = z_inverse(f_hz, period_s)?;
    // HK = K_b + 1 k_ω (rows 0..N plus the ω-row).
    let M = DMatrix::from_fn(n, n, |i, j| {
        let hk = gain[(i, j)] + gain[(n, j)];
        let delta = if i == j { 1.0 } else { 0.0 };
        Complex::new(delta, 0.0) - zi * (delta - hk)
    });
    let ones = DVector::from_element(n, Complex::new(1.0, 0.0));
    let y = M.lu().solve(&ones).ok_or(FreqError::Singular { f_hz })?;
    Ok((0..n).fold(Complex::new(0.0, 0.0), |acc, i| acc + y[i] * gain[(n, i)]))
}

/// [`response`] at many frequencies of one gain: HK is reduced once to Hessenberg form
/// HK = Q T Qᵀ (Q orthogonal, T upper Hessenberg), so that
/// G = (Qᵀk_ω)ᵀ ((1 − z⁻¹)I + z⁻¹T)⁻¹ Qᵀ1_N costs one Hessenberg solve, O(N²), a frequency
/// instead of an LU's O(N³). The same G to rounding (tests compare them); the bandwidth
/// search and Figure 11 evaluate thousands of frequencies.
struct Responses {
    n: usize,
    period_s: f64,
    /// T, row-major.
    t: Vec<f64>,
    /// Qᵀk_ω and Qᵀ1_N.
    left: Vec<f64>,
    right: Vec<f64>,
    /// The system of one frequency, row-major, and its right-hand side (reused).
    work: Vec<Complex<f64>>,
    rhs: Vec<Complex<f64>>,
}

impl Responses {
    fn new(gain: &DMatrix<f64>, period_s: f64) -> Result<Responses, FreqError> {
        let n = check(gain, period_s)?;
        let hk = DMatrix::from_fn(n, n, |i, j| gain[(i, j)] + gain[(n, j)]);
        let (q, t) = hk.hessenberg().unpack();
        let k_omega = DVector::from_fn(n, |i, _| gain[(n, i)]);
        Ok(Responses {
            n,
            period_s,
            t: (0..n * n).map(|k| t[(k / n, k % n)]).collect(),
            left: (q.transpose() * k_omega).iter().copied().collect(),
            right: (0..n).map(|i| q.column(i).sum()).collect(),
            work: vec![Complex::new(0.0, 0.0); n * n],
            rhs: vec![Complex::new(0.0, 0.0); n],
        })
    }

    /// G(e^{j2πfT}).
    fn at(&mut self, f_hz: f64) -> Result<Complex<f64>, FreqError> {
        let n = self.n;
        let zi = z_inverse(f_hz, self.period_s)?;
        let c = Complex::new(1.0, 0.0) - zi;
        let (a, b) = (&mut self.work, &mut self.rhs);
        for i in 0..n {
            for j in 0..n {
                let diag = if i == j { c } else { Complex::new(0.0, 0.0) };
                a[i * n + j] = diag + zi * self.t[i * n + j];
            }
            b[i] = Complex::new(self.right[i], 0.0);
        }
        // Gaussian elimination with partial pivoting: below the diagonal only the
        // subdiagonal is non-zero, so each column pivots between two rows.
        for k in 0..n.saturating_sub(1) {
            if a[(k + 1) * n + k].norm_sqr() > a[k * n + k].norm_sqr() {
                for j in k..n {
                    a.swap(k * n + j, (k + 1) * n + j);
                }
                b.swap(k, k + 1);
            }
            let pivot = a[k * n + k];
            if pivot.norm_sqr() == 0.0 {
                return Err(FreqError::Singular { f_hz });
            }
            let l = a[(k + 1) * n + k] / pivot;
            for j in k..n {
                let v = a[k * n + j];
                a[(k + 1) * n + j] -= l * v;
            }
            let v = b[k];
            b[k + 1] -= l * v;
        }
        for i in (0..n).rev() {
            let mut acc = b[i];
            for j in i + 1..n {
                acc -= a[i * n + j] * b[j];
            }
            let d = a[i * n + i];
            if d.norm_sqr() == 0.0 {
                return Err(FreqError::Singular { f_hz });
            }
            b[i] = acc / d;
        }
        Ok((0..n).fold(Complex::new(0.0, 0.0), |acc, i| acc + b[i] * self.left[i]))
    }
}

/// G(e^{j2πfT}) by the literal formula e_ωᵀ(I − Az⁻¹)⁻¹K_s1_N with A = I − K_sH
/// ((N+1)-dimensional). Singular at f = 0 (see module docs); use [`response`] there.
///
/// # Errors
/// As [`response`]; [`FreqError::Singular`] at f = 0.
#[cfg(test)]
pub(crate) fn response_full(
    gain: &DMatrix<f64>,
    period_s: f64,
    f_hz: f64,
) -> Result<Complex<f64>, FreqError> {
    let n = check(gain, period_s)?;
    let zi = z_inverse(f_hz, period_s)?;
    // (KH)_ij = K_ij for j < N, Σ_l K_il for j = N.
    let kh = |i: usize, j: usize| {
        if j < n {
            gain[(i, j)]
        } else {
            gain.row(i).sum()
        }
    };
    let M = DMatrix::from_fn(n + 1, n + 1, |i, j| {
        let delta = if i == j { 1.0 } else { 0.0 };
        Complex::new(delta, 0.0) - zi * (delta - kh(i, j))
    });
    let rhs = DVector::from_fn(n + 1, |i, _| Complex::new(gain.row(i).sum(), 0.0));
    if f_hz == 0.0 {
        return Err(FreqError::Singular { f_hz });
    }
    let y = M.lu().solve(&rhs).ok_or(FreqError::Singular { f_hz })?;
    Ok(y[n])
}

/// G on `freqs_hz`: magnitude (linear and dB) and phase.
///
/// # Errors
/// As [`response`].
pub fn frequency_response(
    gain: &DMatrix<f64>,
    period_s: f64,
    freqs_hz: &[f64],
) -> Result<FrequencyResponse, FreqError> {
    let mut out = FrequencyResponse {
        freq_hz: freqs_hz.to_vec(),
        magnitude: Vec::with_capacity(freqs_hz.len()),
        magnitude_db: Vec::with_capacity(freqs_hz.len()),
        phase_rad: Vec::with_capacity(freqs_hz.len()),
    };
    let mut g_at = Responses::new(gain, period_s)?;
    for &f in freqs_hz {
        let g = g_at.at(f)?;
        let mag = libm::hypot(g.re, g.im);
        out.magnitude.push(mag);
        out.magnitude_db.push(20.0 * libm::log10(mag));
        out.phase_rad.push(libm::atan2(g.im, g.re));
    }
    Ok(out)
}

/// `n_points` frequencies Nyquist·at(i/(n_points − 1)) for i = 0 … n_points − 1, the last
/// exactly at Nyquist 1/(2T); `at(x)` maps x ∈ [0, 1) to a fraction of Nyquist.
fn nyquist_grid(
    period_s: f64,
    n_points: usize,
    at: impl Fn(f64) -> f64,
) -> Result<Vec<f64>, FreqError> {
    if !(period_s.is_finite() && period_s > 0.0) {
        return Err(FreqError::BadPeriod { period_s });
    }
    if n_points < 2 {
        return Err(FreqError::BadGrid { n_points });
    }
    let nyq = 0.5 / period_s;
    let last = (n_points - 1) as f64;
    Ok((0..n_points)
        .map(|i| {
            if i + 1 == n_points {
                nyq
            } else {
                nyq * at(i as f64 / last)
            }
        })
        .collect())
}

/// `n_points` frequencies evenly spaced from 0 to Nyquist 1/(2T), both included.
///
/// # Errors
/// `n_points` < 2, bad period.
#[cfg(test)]
pub(crate) fn linear_grid(period_s: f64, n_points: usize) -> Result<Vec<f64>, FreqError> {
    nyquist_grid(period_s, n_points, |x| x)
}

/// `n_points` frequencies log-spaced from Nyquist·10^(−`decades`) to Nyquist, both included.
///
/// # Errors
/// `n_points` < 2, bad period, `decades` not finite and positive.
pub fn log_grid(period_s: f64, decades: f64, n_points: usize) -> Result<Vec<f64>, FreqError> {
    // A bad period is reported before bad decades (nyquist_grid checks the period).
    if period_s.is_finite() && period_s > 0.0 && !(decades.is_finite() && decades > 0.0) {
        return Err(FreqError::BadGrid { n_points });
    }
    nyquist_grid(period_s, n_points, |x| {
        libm::pow(10.0, -decades * (1.0 - x))
    })
}

/// Decades below Nyquist covered by the bandwidth search grid.
pub(crate) const BANDWIDTH_GRID_DECADES: f64 = 9.0;
/// Points of the bandwidth search grid.
pub(crate) const BANDWIDTH_GRID_POINTS: usize = 1800;

/// [`bandwidth_3db`], `None` where it errs only by staying above −3 dB up to Nyquist.
pub(crate) fn bandwidth_below_nyquist(
    gain: &DMatrix<f64>,
    period_s: f64,
) -> Result<Option<f64>, FreqError> {
    match bandwidth_3db(gain, period_s) {
        Ok(f) => Ok(Some(f)),
        Err(FreqError::NotReachedBelowNyquist { .. }) => Ok(None),
        Err(e) => Err(e),
    }
}

/// −3 dB bandwidth: the lowest f with |G(e^{j2πfT})| ≤ 1/√2 (docs/model.md §3).
///
/// The first crossing is bracketed on a log grid of [`BANDWIDTH_GRID_POINTS`] points over
/// [`BANDWIDTH_GRID_DECADES`] decades below Nyquist (200 points per decade: a dip narrower
/// than ~1.2 % in frequency between two grid points could be missed), then refined by
/// bisection to a relative width of 1e-13.
///
/// # Errors
/// [`FreqError::DcGainBelowHalfPower`] if |G(0)| ≤ 1/√2;
/// [`FreqError::NotReachedBelowNyquist`] if |G| > 1/√2 at every grid point;
/// bad gain or period.
pub(crate) fn bandwidth_3db(gain: &DMatrix<f64>, period_s: f64) -> Result<f64, FreqError> {
    let mut g_at = Responses::new(gain, period_s)?;
    let mut mag = |f: f64| g_at.at(f).map(|g| libm::hypot(g.re, g.im));
    let dc = mag(0.0)?;
    if dc <= HALF_POWER {
        return Err(FreqError::DcGainBelowHalfPower { dc_gain: dc });
    }
    let grid = log_grid(period_s, BANDWIDTH_GRID_DECADES, BANDWIDTH_GRID_POINTS)?;
    let mut lo = 0.0;
    let mut hi = None;
    for &f in &grid {
        if mag(f)? <= HALF_POWER {
            hi = Some(f);
            break;
        }
        lo = f;
    }
    let Some(mut hi) = hi else {
        let nyquist_hz = 0.5 / period_s;
        return Err(FreqError::NotReachedBelowNyquist {
            nyquist_hz,
            magnitude_at_nyquist: mag(nyquist_hz)?,
        });
    };
    // Invariant: |G(lo)| > 1/√2 ≥ |G(hi)|.
    for _ in 0..200 {
        if hi - lo <= 1e-13 * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if mag(mid)? <= HALF_POWER {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}

#[cfg(test)]
mod tests;
