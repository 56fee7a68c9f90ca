//! The noise-density side of Table 5: Welch estimates with their standard errors, and the
//! model's PSD of a gyro and of the steady Kalman filter's output.

use nalgebra::{Complex, DMatrix, DVector};

use super::TABLE5_ND_BAND_HZ;
use crate::analysis::measure::{Basis, Value};
use crate::analysis::psd::level::noise_density_with_error;
use crate::analysis::psd::{welch, Psd};
use crate::model::ArrayModel;
use crate::record::Series;
use crate::reproduce::ReproduceError;

/// Noise density over [`TABLE5_ND_BAND_HZ`] (default Welch segments) with its standard
/// error from the Welch estimator's degrees of freedom ([`noise_density_with_error`]).
pub(super) fn nd(y: Series<'_>) -> Result<(Value, Psd), ReproduceError> {
    let psd = welch(y, None)?;
    let v = noise_density_with_error(y, &psd, Some(TABLE5_ND_BAND_HZ))?;
    let value = Value {
        value: v.value,
        std_err: v.std_err,
        basis: Basis::Welch,
    };
    Ok((value, psd))
}

pub(super) fn band_bins(psd: &Psd) -> Vec<f64> {
    let (lo, hi) = TABLE5_ND_BAND_HZ;
    psd.freq_hz
        .iter()
        .copied()
        .filter(|f| *f >= lo && *f <= hi)
        .collect()
}

/// Transfer h(z) from each gyro's output to the steady filter's ω̂,
/// h = k_ω (I − (I − HK_s) z⁻¹)⁻¹ (the N×N form of [`crate::fusion::freq`], per gyro instead of
/// summed over gyros).
pub(super) fn kalman_transfer(gain: &DMatrix<f64>, period_s: f64, f_hz: f64) -> Vec<Complex<f64>> {
    let n = gain.ncols();
    let theta = 2.0 * core::f64::consts::PI * f_hz * period_s;
    let zi = Complex::new(libm::cos(theta), -libm::sin(theta));
    let m = DMatrix::from_fn(n, n, |i, j| {
        let delta = if i == j { 1.0 } else { 0.0 };
        let hk = gain[(i, j)] + gain[(n, j)];
        Complex::new(delta, 0.0) - zi * (delta - hk)
    });
    let k_omega = DVector::from_fn(n, |j, _| Complex::new(gain[(n, j)], 0.0));
    let x = m
        .transpose()
        .lu()
        .solve(&k_omega)
        .expect("I − (I − HK)z⁻¹ is regular for f > 0 below Nyquist");
    x.iter().copied().collect()
}

/// One-sided PSD ((°/s)²/Hz) at `f_hz` of Σ_i h_i (n_i + b_i): white noise of covariance
/// R (PSD 2R) plus discrete random walks with step covariance Q_b·T
/// (PSD 2Q_b T²/|1 − z⁻¹|²).
pub(super) fn output_psd(
    h: &[Complex<f64>],
    r: &DMatrix<f64>,
    qb: &DMatrix<f64>,
    period_s: f64,
    f_hz: f64,
) -> f64 {
    let quad = |m: &DMatrix<f64>| {
        let mut acc = Complex::new(0.0, 0.0);
        for (i, hi) in h.iter().enumerate() {
            for (j, hj) in h.iter().enumerate() {
                acc += hi.conj() * m[(i, j)] * hj;
            }
        }
        acc.re
    };
    let s = libm::sin(core::f64::consts::PI * f_hz * period_s);
    let one_minus_z2 = 4.0 * s * s;
    2.0 * quad(r) + 2.0 * period_s * period_s * quad(qb) / one_minus_z2
}

/// The model's noise density over `bins` (Hz): single gyro (mean over gyros) and the
/// steady Kalman filter's output.
pub(super) fn theory_noise_density(
    model: &ArrayModel,
    gain: &DMatrix<f64>,
    bins: &[f64],
) -> (f64, f64) {
    let (r, qb, t) = (
        model.arw_covariance(),
        model.rrw_covariance(),
        model.period_s(),
    );
    let n = model.gyros();
    let band_mean = |h: &dyn Fn(f64) -> Vec<Complex<f64>>| {
        let sum: f64 = bins.iter().map(|&f| output_psd(&h(f), &r, &qb, t, f)).sum();
        libm::sqrt(sum / bins.len() as f64)
    };
    let single = (0..n)
        .map(|i| {
            band_mean(&|_| {
                (0..n)
                    .map(|j| Complex::new(if i == j { 1.0 } else { 0.0 }, 0.0))
                    .collect()
            })
        })
        .sum::<f64>()
        / n as f64;
    let vg = band_mean(&|f| kalman_transfer(gain, t, f));
    (single, vg)
}
