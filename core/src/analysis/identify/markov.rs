//! The first-order Gauss–Markov term of the fit: a bias with stationary variance σ² and
//! correlation time τc (GMWM's "GM" process; IEEE Std 952 Annex C's exponentially correlated
//! noise), which rises like a rate random walk for τ ≪ τc and falls like white rate noise for
//! τ ≫ τc. Real gyros show it as a bump on the Allan curve.
//!
//! The fit uses the Allan variance of the sampled process, an AR(1) series with
//! φ = e^(−τ₀/τc) ([`ar1_allan_variance`], exact for the simulator's Gauss–Markov bias), whose
//! limit for m ≫ 1 is IEEE 952's
//! σ²(τ) = (2σ²τc/τ)·[1 − (τc/2τ)(3 − 4e^(−τ/τc) + e^(−2τ/τc))]
//! (equivalently 2σ²τc²/τ²·(τ/τc − 3/2 + 2e^(−τ/τc) − ½e^(−2τ/τc))); [`ieee952_avar`] is that
//! form, for the tests.

use crate::sim::flicker::ar1_allan_variance;

/// Step in ln τc of the central difference [`avar_dlog_tau_c`].
const LOG_STEP: f64 = 1e-4;

/// Allan variance at cluster size `m` of a Gauss–Markov rate of unit variance sampled at
/// `tau0_s`, with correlation time `tau_c_s`.
pub(super) fn avar(m: usize, tau0_s: f64, tau_c_s: f64) -> f64 {
    ar1_allan_variance(1.0, tau0_s / tau_c_s, m)
}

/// ∂[`avar`]/∂ ln τc, by a central difference (relative error ~1e-8, far below what the
/// fit's covariance needs).
pub(super) fn avar_dlog_tau_c(m: usize, tau0_s: f64, tau_c_s: f64) -> f64 {
    let up = avar(m, tau0_s, tau_c_s * libm::exp(LOG_STEP));
    let down = avar(m, tau0_s, tau_c_s * libm::exp(-LOG_STEP));
    (up - down) / (2.0 * LOG_STEP)
}

/// IEEE Std 952's Allan variance of exponentially correlated rate noise of variance
/// `variance` and correlation time `tau_c_s`, at `tau_s` (the continuous-time form).
pub(crate) fn ieee952_avar(variance: f64, tau_c_s: f64, tau_s: f64) -> f64 {
    let x = tau_s / tau_c_s;
    2.0 * variance / (x * x) * (x - 1.5 + 2.0 * libm::exp(-x) - 0.5 * libm::exp(-2.0 * x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sampled_form_tends_to_ieee_952s_markov_curve() {
        // m ≫ 1 and τc ≫ τ₀: the sampled AR(1) curve is IEEE 952's continuous one to
        // O(1/m) and O(τ₀/τc). Its peak, 0.6175σ at τ = 1.89τc, is IEEE 952's figure.
        let tau0 = 0.01;
        let tau_c = 50.0;
        for &m in &[2_000usize, 10_000, 40_000, 200_000] {
            let tau = m as f64 * tau0;
            let got = avar(m, tau0, tau_c);
            let want = ieee952_avar(1.0, tau_c, tau);
            assert!((got / want - 1.0).abs() < 2e-3, "m {m}: {got} vs {want}");
        }
        let peak = (1..400)
            .map(|k| 0.01 * f64::from(k))
            .map(|x| (x, libm::sqrt(ieee952_avar(1.0, 1.0, x))))
            .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        assert!((peak.0 - 1.89).abs() < 0.011, "{peak:?}");
        assert!((peak.1 - 0.6175).abs() < 5e-4, "{peak:?}");
    }

    #[test]
    fn the_equivalent_forms_of_the_closed_form_agree() {
        // The brief's 2σ²τc²/τ²·(τ/τc − 3/2 + 2e^(−τ/τc) − ½e^(−2τ/τc)) and IEEE 952's
        // (2σ²τc/τ)[1 − (τc/2τ)(3 − 4e^(−τ/τc) + e^(−2τ/τc))] are the same function. Its
        // limits: white rate noise for τ ≫ τc (σ² → N²/τ with N² = 2σ²τc) and a rate random
        // walk for τ ≪ τc (σ² → K²τ/3 with K² = 2σ²/τc).
        for &x in &[0.01, 0.3, 1.0, 4.0, 30.0] {
            let ieee =
                2.0 / x * (1.0 - (3.0 - 4.0 * libm::exp(-x) + libm::exp(-2.0 * x)) / (2.0 * x));
            assert!((ieee952_avar(1.0, 1.0, x) / ieee - 1.0).abs() < 1e-9, "{x}");
        }
        assert!((ieee952_avar(1.0, 1.0, 1e4) / (2.0 / 1e4) - 1.0).abs() < 2e-4);
        assert!((ieee952_avar(1.0, 1.0, 1e-3) / (2.0 * 1e-3 / 3.0) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn the_derivative_matches_the_closed_form() {
        // d/d ln τc of IEEE 952's form at fixed τ, by a fine difference of the closed form.
        let (tau0, tau_c) = (0.01, 7.0);
        for &m in &[500usize, 3_000, 20_000] {
            let tau = m as f64 * tau0;
            let h = 1e-5;
            let want = (ieee952_avar(1.0, tau_c * libm::exp(h), tau)
                - ieee952_avar(1.0, tau_c * libm::exp(-h), tau))
                / (2.0 * h);
            let got = avar_dlog_tau_c(m, tau0, tau_c);
            assert!((got / want - 1.0).abs() < 5e-3, "m {m}: {got} vs {want}");
        }
    }
}
