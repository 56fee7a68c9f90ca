//! Flicker rate noise (IEEE Std 952's bias instability B) as a bank of first-order
//! Gauss–Markov processes.
//!
//! # Target
//! One-sided PSD S(f) = B²/(π f), whose Allan variance is (2 ln 2/π)·B² at every τ, so the
//! Allan deviation's floor is √(2 ln 2/π)·B ≈ 0.664·B. (IEEE 952 Annex C writes
//! S_Ω(f) = B²/(2π f) for the two-sided density: its eq. C.2 has the factor 4 that goes with
//! one. NIST SP 1065 writes the same noise as flicker FM, S_y = h₋₁/f with σ² = 2 ln 2·h₋₁;
//! here h₋₁ = B²/π.)
//!
//! # Construction
//! The sum of independent first-order Gauss–Markov processes x_j with corner frequencies
//! f_j spaced by a constant ratio r and equal variances σ_j². Each has the one-sided PSD
//! (2σ_j²/(π f_j)) / (1 + (f/f_j)²). With u = ln(f/f_j) a term is (2σ_j²/(π f))·F(u),
//! F(u) = 1/(2 cosh u), and the sum over poles spaced h = ln r in u is, by Poisson's
//! summation formula with F̂(ω) = (π/2)·sech(πω/2),
//!
//! Σ_j F(u − j h) = (π/(2h))·[1 + 2 Σ_{k≥1} sech(π² k/h)·cos(2π k u/h)],
//!
//! so σ_j² = B²·h/π gives S(f) = B²/(π f) with a relative ripple of at most
//! 2 sech(π²/h) + …: for two poles per decade (h = ln √10) that is 7.6·10⁻⁴ (for one per
//! decade it would be 5.5·10⁻²).
//!
//! The bank is cut at both ends. A continuum of poles from f_a to f_b gives
//! S(f)·π f/B² = (2/π)·(arctan(f_b/f) − arctan(f_a/f)): the missing poles below f_a still
//! take (2/π)·f_a/f from the PSD well above f_a, so the Allan variance at τ loses a
//! fraction of order f_a·τ. The poles therefore run from [`TOP_POLE_FRACTION`]·f_s down to
//! the first one at or below [`BOTTOM_POLE_FRACTION`]/T_record. At the top, a pole near
//! Nyquist is nearly white once sampled and adds to the short-τ Allan variance (the bank's
//! aliased tail), while one far below it leaves a deficit there; f_s/4 balances the two.
//!
//! # Accuracy (exact for this bank: [`FlickerBank::psd`], [`FlickerBank::allan_variance`])
//! Checked in the tests over records of 10² to 10⁷ samples at 1 to 200 Hz:
//! - the PSD is within 1 % of B²/(π f) (−0.75 %…+0.07 %) from 1/T_record to f_s/100,
//!   3 % to f_s/20, and −8 %…+17 % from there to Nyquist (the sampled bank's own shape
//!   near Nyquist);
//! - the overlapping Allan deviation is within 1.5 % of 0.664·B (−0.7 %…+1.3 %) from
//!   τ = 2τ₀ to T_record/2, and 8 % high at τ₀.
//!
//! Cost: one normal draw per pole, gyro and sample, with ⌈2·log₁₀(25·M)⌉ + 1 poles for M
//! samples (13 for 36 000 samples, 18 for 10⁷).
//!
//! # Discrete form
//! Sampled at T = 1/f_s, each process is the AR(1) recursion
//! x_{k+1} = φ_j x_k + σ_j √(1 − φ_j²)·z_k, φ_j = exp(−2π f_j T), z_k ~ N(0, 1), started
//! from its stationary law N(0, σ_j²); the sampled process has exactly the continuous one's
//! autocovariance σ_j² φ_j^|l|. Everything is computed with `libm`, so the bank, and with the
//! seed the record, is the same natively and in WebAssembly.

use core::f64::consts::{LN_10, PI, TAU};

use rand_distr::{Distribution, StandardNormal};

use crate::sim::rng::SimRng;

/// Poles per decade of frequency.
pub(crate) const POLES_PER_DECADE: u32 = 2;
/// The highest pole's frequency as a fraction of the sample rate.
pub(crate) const TOP_POLE_FRACTION: f64 = 0.25;
/// The lowest pole lies at or below this fraction of 1/T_record.
pub(crate) const BOTTOM_POLE_FRACTION: f64 = 0.01;

/// The Gauss–Markov bank that makes flicker noise of unit coefficient B = 1 for one record.
#[derive(Clone, Debug, PartialEq)]
pub struct FlickerBank {
    sample_rate_hz: f64,
    poles_hz: Vec<f64>,
    phi: Vec<f64>,
    drive: Vec<f64>,
    sigma: f64,
}

impl FlickerBank {
    /// The bank for a record of `samples` samples at `sample_rate_hz`.
    ///
    /// ```
    /// let bank = gyroarray::sim::flicker::FlickerBank::new(10.0, 36_000);
    /// // f_s/4 = 2.5 Hz down to ≤ 1/(100 · 3600 s), two per decade.
    /// assert_eq!(bank.poles_hz().len(), 13);
    /// ```
    ///
    /// # Panics
    /// If the rate is not positive and finite or `samples` is 0 (a validated model has
    /// neither).
    pub fn new(sample_rate_hz: f64, samples: usize) -> FlickerBank {
        assert!(
            sample_rate_hz.is_finite() && sample_rate_hz > 0.0 && samples > 0,
            "a flicker bank needs a record"
        );
        let period = 1.0 / sample_rate_hz;
        let top = TOP_POLE_FRACTION * sample_rate_hz;
        let bottom = BOTTOM_POLE_FRACTION * sample_rate_hz / samples as f64;
        let step = f64::from(POLES_PER_DECADE);
        let mut poles_hz = Vec::new();
        let mut j = 0u32;
        loop {
            let f = top * libm::pow(10.0, -f64::from(j) / step);
            poles_hz.push(f);
            if f <= bottom {
                break;
            }
            j += 1;
        }
        let sigma = libm::sqrt(LN_10 / step / PI);
        let mut phi = Vec::with_capacity(poles_hz.len());
        let mut drive = Vec::with_capacity(poles_hz.len());
        for &f in &poles_hz {
            let a = TAU * f * period;
            phi.push(libm::exp(-a));
            // √(1 − φ²) without cancellation for the slow poles.
            drive.push(sigma * libm::sqrt(-libm::expm1(-2.0 * a)));
        }
        FlickerBank {
            sample_rate_hz,
            poles_hz,
            phi,
            drive,
            sigma,
        }
    }

    /// The poles' corner frequencies f_j (Hz), highest first.
    pub fn poles_hz(&self) -> &[f64] {
        &self.poles_hz
    }

    /// The bank's exact one-sided PSD at `f_hz` for coefficient `b` (°/s): the sum of the
    /// sampled AR(1) spectra 2T σ_j² (1 − φ_j²)/(1 − 2φ_j cos 2πfT + φ_j²), in (°/s)²/Hz.
    pub fn psd(&self, b: f64, f_hz: f64) -> f64 {
        let t = 1.0 / self.sample_rate_hz;
        let c = libm::cos(TAU * f_hz * t);
        let s2 = self.sigma * self.sigma;
        let sum: f64 = self
            .phi
            .iter()
            .map(|&p| 2.0 * t * s2 * (1.0 - p * p) / (1.0 - 2.0 * p * c + p * p))
            .sum();
        b * b * sum
    }

    /// The bank's exact overlapping Allan variance at cluster size `m` for coefficient `b`
    /// (°/s), in (°/s)²: the sum of [`ar1_allan_variance`] over the poles.
    pub fn allan_variance(&self, b: f64, m: usize) -> f64 {
        let t = 1.0 / self.sample_rate_hz;
        let s2 = self.sigma * self.sigma;
        let sum: f64 = self
            .poles_hz
            .iter()
            .map(|&f| ar1_allan_variance(s2, TAU * f * t, m))
            .sum();
        b * b * sum
    }
}

/// The flicker noise of an array's gyros while a record is simulated: one bank of
/// processes per gyro with B > 0, held for B = 1 and scaled at the output.
#[derive(Clone, Debug)]
pub(crate) struct FlickerState {
    bank: FlickerBank,
    /// (gyro, B in °/s) for each gyro with flicker, in gyro order.
    gyros: Vec<(usize, f64)>,
    /// The processes, gyro-major: `gyros.len() × poles`.
    x: Vec<f64>,
    /// The current flicker rate of every gyro (0 for those without), °/s.
    now: Vec<f64>,
}

impl FlickerState {
    /// The start of the record: each process drawn from its stationary law, gyro by gyro
    /// and pole by pole. `None` (and no draws) when no gyro has flicker.
    pub(crate) fn start(
        b: &[f64],
        sample_rate_hz: f64,
        samples: usize,
        rng: &mut SimRng,
    ) -> Option<FlickerState> {
        let gyros: Vec<(usize, f64)> = b
            .iter()
            .enumerate()
            .filter(|(_, &b)| b > 0.0)
            .map(|(i, &b)| (i, b))
            .collect();
        if gyros.is_empty() {
            return None;
        }
        let bank = FlickerBank::new(sample_rate_hz, samples);
        let x: Vec<f64> = (0..gyros.len() * bank.poles_hz.len())
            .map(|_| {
                let z: f64 = StandardNormal.sample(rng);
                bank.sigma * z
            })
            .collect();
        let mut state = FlickerState {
            now: vec![0.0; b.len()],
            bank,
            gyros,
            x,
        };
        state.sum();
        Some(state)
    }

    /// The flicker rate of each gyro at the current sample (°/s).
    pub(crate) fn now(&self) -> &[f64] {
        &self.now
    }

    /// Steps every process to the next sample, gyro by gyro and pole by pole.
    pub(crate) fn advance(&mut self, rng: &mut SimRng) {
        let poles = self.bank.phi.len();
        for chunk in self.x.chunks_exact_mut(poles) {
            for ((x, &phi), &drive) in chunk.iter_mut().zip(&self.bank.phi).zip(&self.bank.drive) {
                let z: f64 = StandardNormal.sample(rng);
                *x = phi * *x + drive * z;
            }
        }
        self.sum();
    }

    fn sum(&mut self) {
        let poles = self.bank.phi.len();
        for (&(i, b), chunk) in self.gyros.iter().zip(self.x.chunks_exact(poles)) {
            self.now[i] = b * chunk.iter().sum::<f64>();
        }
    }
}

/// The Allan variance of cluster means of m samples of a stationary AR(1) series with
/// variance `variance` and coefficient φ = e^(−a): with y's autocovariance σ²φ^|l|,
///
/// σ²(m) = Var(ȳ_k) − Cov(ȳ_k, ȳ_{k+m}) = (σ²/m²)·Σ_{i,j<m} (φ^|i−j| − φ^(m+j−i))
///       = (σ²/m²)·[m(1 + φ)/(1 − φ) − φ(1 − φᵐ)(3 − φᵐ)/(1 − φ)²],
///
/// the discrete form of IEEE Std 952's exponentially correlated noise
/// (2σ²τc/τ)·[1 − (τc/2τ)(3 − 4e^(−τ/τc) + e^(−2τ/τc))].
///
/// The closed form's two terms cancel to a relative 3/(ma)² when τ = mT is short against
/// the correlation time; there (ma ≤ [`SERIES_BELOW`]) the double sum's Taylor series in a
/// is used instead: Σ_{n=1}^{8} (−a)ⁿ/n!·P_n(m), with the exact polynomials
/// P_n(m) = Σ_{i,j<m} (|i−j|ⁿ − (m+j−i)ⁿ). Either way the relative error is below 10⁻¹².
///
/// # Panics
/// If `m` is 0.
pub fn ar1_allan_variance(variance: f64, a: f64, m: usize) -> f64 {
    assert!(m > 0, "a cluster has at least one sample");
    let m = m as f64;
    if a * m <= SERIES_BELOW {
        return variance / (m * m) * ar1_series(a, m);
    }
    let phi = libm::exp(-a);
    let one_minus_phi = -libm::expm1(-a);
    let phi_m = libm::exp(-a * m);
    let one_minus_phi_m = -libm::expm1(-a * m);
    let first = m * (1.0 + phi) / one_minus_phi;
    let second = phi * one_minus_phi_m * (3.0 - phi_m) / (one_minus_phi * one_minus_phi);
    variance / (m * m) * (first - second)
}

/// Below this m·a, [`ar1_allan_variance`] sums its series (truncation error ~ (ma)⁸/9!·…)
/// rather than the closed form (cancellation error ~ 3ε/(ma)²).
pub(crate) const SERIES_BELOW: f64 = 0.05;

/// Σ_{n=1}^{8} (−a)ⁿ/n!·P_n(m): m²·σ²(m)/σ² of an AR(1) series for small m·a.
fn ar1_series(a: f64, m: f64) -> f64 {
    let m2 = m * m;
    let m4 = m2 * m2;
    let p = [
        -m * (2.0 * m2 + 1.0) / 3.0,
        -m4,
        -m * (21.0 * m4 - 5.0 * m2 - 1.0) / 15.0,
        -m4 * (2.0 * m2 - 1.0),
        -m * (2.0 * m2 - 1.0) * (31.0 * m4 - 9.0 * m2 - 1.0) / 21.0,
        -m4 * (9.0 * m4 - 10.0 * m2 + 3.0) / 2.0,
        -m * (635.0 * m4 * m4 - 930.0 * m4 * m2 + 441.0 * m4 - 50.0 * m2 - 6.0) / 90.0,
        -m4 * (34.0 * m4 * m2 - 63.0 * m4 + 42.0 * m2 - 10.0) / 3.0,
    ];
    // Horner in a: Σ cₙ aⁿ with cₙ = (−1)ⁿ P_n/n!.
    let mut acc = 0.0;
    let mut factorial = [1.0; 8];
    for n in 1..8 {
        factorial[n] = factorial[n - 1] * (n as f64 + 1.0);
    }
    for n in (0..8).rev() {
        let sign = if n % 2 == 0 { -1.0 } else { 1.0 };
        acc = acc * a + sign * p[n] / factorial[n];
    }
    acc * a
}

#[cfg(test)]
mod tests {
    use super::*;

    /// σ² of the flicker floor for B = 1.
    const FLOOR: f64 = 2.0 * core::f64::consts::LN_2 / PI;

    /// Records from 10² to 10⁷ samples at a few rates.
    fn banks() -> Vec<(f64, usize, FlickerBank)> {
        let mut out = Vec::new();
        for &rate in &[1.0, 10.0, 200.0] {
            for &samples in &[100usize, 3_600, 36_000, 1_000_000, 10_000_000] {
                out.push((rate, samples, FlickerBank::new(rate, samples)));
            }
        }
        out
    }

    #[test]
    fn ar1_allan_variance_matches_the_double_sum() {
        // The closed form against Σ_{i,j} R(i − j) − R(m + j − i) over the two clusters.
        for &a in &[40.0, 1.2, 0.1, 0.02, 1e-3, 1e-5, 1e-9] {
            let phi: f64 = libm::exp(-a);
            for m in (1..=12usize).chain([40, 150]) {
                // φ^|d| − φ^(m+d) for d = j − i, summed by d with its (m − |d|) pairs, as
                // ±φ^lo·(1 − φ^(hi−lo)) so that −expm1 keeps the small differences exact.
                let mut sum = 0.0;
                for d in -(m as i64 - 1)..=(m as i64 - 1) {
                    let pairs = (m as i64 - d.abs()) as f64;
                    let (near, far) = (d.abs(), m as i64 + d);
                    let (lo, hi) = (near.min(far), near.max(far));
                    let sign = if near <= far { 1.0 } else { -1.0 };
                    sum += sign * pairs * phi.powi(lo as i32) * -libm::expm1(-a * (hi - lo) as f64);
                }
                let direct = sum / (m * m) as f64;
                let closed = ar1_allan_variance(1.0, a, m);
                assert!(
                    (closed / direct - 1.0).abs() < 1e-12,
                    "a {a} m {m}: {closed} vs {direct}"
                );
            }
        }
    }

    #[test]
    fn ar1_allan_variance_approaches_ieee_952s_markov_curve() {
        // τc = 1000 T: the sampled curve is within 0.2 % of the continuous one.
        let tc = 1000.0;
        for &m in &[100usize, 500, 1890, 5000, 20000] {
            let u = m as f64 / tc;
            let ieee =
                2.0 / u * (1.0 - (3.0 - 4.0 * libm::exp(-u) + libm::exp(-2.0 * u)) / (2.0 * u));
            let sampled = ar1_allan_variance(1.0, 1.0 / tc, m);
            assert!(
                (sampled / ieee - 1.0).abs() < 2e-3,
                "m {m}: {sampled} vs {ieee}"
            );
        }
    }

    #[test]
    fn pole_sum_ripple_matches_poisson() {
        // The continuous sum Σ F(u − jh) over many poles, against π/(2h)·(1 ± 2 sech(π²/h)).
        let h = LN_10 / f64::from(POLES_PER_DECADE);
        let bound = 2.0 / libm::cosh(PI * PI / h);
        let mut worst: f64 = 0.0;
        for step in 0..200 {
            let u = h * f64::from(step) / 200.0;
            let s: f64 = (-60..=60)
                .map(|j| 0.5 / libm::cosh(u - f64::from(j) * h))
                .sum();
            worst = worst.max((s / (PI / (2.0 * h)) - 1.0).abs());
        }
        assert!(
            worst <= bound * 1.01 && worst > bound * 0.9,
            "{worst} vs {bound}"
        );
        assert!(bound < 8e-4, "{bound}");
    }

    #[test]
    fn psd_follows_b2_over_pi_f_in_the_band() {
        for (rate, samples, bank) in banks() {
            let lo = rate / samples as f64;
            let hi = rate / 100.0;
            for k in 0..=40 {
                let f = lo * libm::pow(hi / lo, f64::from(k) / 40.0);
                let ratio = bank.psd(1.0, f) * PI * f;
                assert!(
                    (ratio - 1.0).abs() < 0.01,
                    "{rate} Hz {samples}: f {f} ratio {ratio}"
                );
            }
            for k in 0..=20 {
                let f = hi * libm::pow(rate / 20.0 / hi, f64::from(k) / 20.0);
                let ratio = bank.psd(1.0, f) * PI * f;
                assert!(
                    (ratio - 1.0).abs() < 0.03,
                    "{rate} Hz {samples}: f {f} ratio {ratio}"
                );
            }
            for k in 0..=20 {
                let f = rate / 20.0 * libm::pow(10.0, f64::from(k) / 20.0);
                let ratio = bank.psd(1.0, f) * PI * f;
                assert!(
                    (0.92..1.17).contains(&ratio),
                    "{rate} Hz {samples}: f {f} ratio {ratio}"
                );
            }
        }
    }

    #[test]
    fn allan_deviation_floor_is_0_664_b() {
        for (rate, samples, bank) in banks() {
            let mut m = 2usize;
            while m <= samples / 2 {
                let ratio = libm::sqrt(bank.allan_variance(1.0, m) / FLOOR);
                assert!(
                    (ratio - 1.0).abs() < 0.015,
                    "{rate} Hz {samples}: m {m} ratio {ratio}"
                );
                m = (m as f64 * 1.5).ceil() as usize;
            }
            let at_one = libm::sqrt(bank.allan_variance(1.0, 1) / FLOOR);
            assert!((1.07..1.09).contains(&at_one), "{at_one}");
        }
    }

    #[test]
    fn poles_span_the_record() {
        for (rate, samples, bank) in banks() {
            let p = bank.poles_hz();
            assert_eq!(p[0], rate / 4.0);
            let bottom = rate / samples as f64 / 100.0;
            assert!(p[p.len() - 1] <= bottom && p[p.len() - 2] > bottom);
            let decades = libm::log10(25.0 * samples as f64);
            assert_eq!(p.len() as f64, libm::ceil(2.0 * decades) + 1.0, "{samples}");
            for w in p.windows(2) {
                assert!((w[0] / w[1] / libm::sqrt(10.0) - 1.0).abs() < 1e-12);
            }
        }
    }
}
