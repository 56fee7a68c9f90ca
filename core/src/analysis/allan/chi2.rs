//! Regularized incomplete gamma function and chi-squared quantiles, used for the
//! confidence intervals of Allan deviations (NIST SP 1065 §5.3, eq. 45).
//!
//! Everything is computed with `libm`, so results are bit-identical natively and in
//! WebAssembly.

/// Relative accuracy the series and continued fraction iterate to.
const EPS: f64 = 1e-15;
/// Smallest magnitude allowed in the Lentz continued fraction (avoids division by zero).
const FPMIN: f64 = 1e-300;

/// Iteration budget: both expansions need O(√a) terms near x ≈ a.
fn max_iterations(a: f64) -> usize {
    1000 + (20.0 * libm::sqrt(a)) as usize
}

/// `exp(−x + a·ln x − ln Γ(a))`, the common prefactor of P and Q.
fn prefactor(a: f64, x: f64) -> f64 {
    libm::exp(-x + a * libm::log(x) - libm::lgamma(a))
}

/// Series for P(a, x) (Abramowitz & Stegun 6.5.29), good for x < a + 1.
fn p_series(a: f64, x: f64) -> f64 {
    let mut ap = a;
    let mut term = 1.0 / a;
    let mut sum = term;
    for _ in 0..max_iterations(a) {
        ap += 1.0;
        term *= x / ap;
        sum += term;
        if term.abs() < sum.abs() * EPS {
            break;
        }
    }
    sum * prefactor(a, x)
}

/// Continued fraction for Q(a, x) (A&S 6.5.31, modified Lentz), good for x ≥ a + 1.
fn q_continued_fraction(a: f64, x: f64) -> f64 {
    let mut b = x + 1.0 - a;
    let mut c = 1.0 / FPMIN;
    let mut d = 1.0 / b;
    let mut h = d;
    for i in 1..max_iterations(a) {
        let an = -(i as f64) * (i as f64 - a);
        b += 2.0;
        d = an * d + b;
        if d.abs() < FPMIN {
            d = FPMIN;
        }
        c = b + an / c;
        if c.abs() < FPMIN {
            c = FPMIN;
        }
        d = 1.0 / d;
        let delta = d * c;
        h *= delta;
        if (delta - 1.0).abs() < EPS {
            break;
        }
    }
    prefactor(a, x) * h
}

/// Regularized lower incomplete gamma function P(a, x) = γ(a, x)/Γ(a) (A&S 6.5.1).
///
/// Returns NaN unless `a > 0` and `x ≥ 0` are finite.
///
/// ```
/// use gyroarray::analysis::allan::chi2::gamma_p;
/// // P(1, x) = 1 − e^(−x)
/// assert!((gamma_p(1.0, 2.0) - (1.0 - (-2.0f64).exp())).abs() < 1e-14);
/// ```
pub fn gamma_p(a: f64, x: f64) -> f64 {
    if !(a > 0.0 && a.is_finite() && x >= 0.0 && x.is_finite()) {
        return f64::NAN;
    }
    if x == 0.0 {
        0.0
    } else if x < a + 1.0 {
        p_series(a, x)
    } else {
        1.0 - q_continued_fraction(a, x)
    }
}

/// Regularized upper incomplete gamma function Q(a, x) = 1 − P(a, x) (A&S 6.5.2),
/// computed directly in the upper tail so it keeps its relative accuracy there.
///
/// Returns NaN unless `a > 0` and `x ≥ 0` are finite.
pub(crate) fn gamma_q(a: f64, x: f64) -> f64 {
    if !(a > 0.0 && a.is_finite() && x >= 0.0 && x.is_finite()) {
        return f64::NAN;
    }
    if x == 0.0 {
        1.0
    } else if x < a + 1.0 {
        1.0 - p_series(a, x)
    } else {
        q_continued_fraction(a, x)
    }
}

/// Chi-squared probability density with `nu` degrees of freedom at `x > 0`.
fn chi2_pdf(x: f64, nu: f64) -> f64 {
    let a = 0.5 * nu;
    0.5 * libm::exp((a - 1.0) * libm::log(0.5 * x) - 0.5 * x - libm::lgamma(a))
}

/// Rough standard-normal quantile (A&S 26.2.23, |error| < 4.5e-4), used only as a
/// starting point for the Newton iteration in [`chi2_quantile`].
fn normal_quantile_rough(p: f64) -> f64 {
    let tail = if p < 0.5 { p } else { 1.0 - p };
    let t = libm::sqrt(-2.0 * libm::log(tail));
    let num = 2.515_517 + t * (0.802_853 + t * 0.010_328);
    let den = 1.0 + t * (1.432_788 + t * (0.189_269 + t * 0.001_308));
    let z = t - num / den;
    if p < 0.5 {
        -z
    } else {
        z
    }
}

/// Starting guess: Wilson–Hilferty, or the small-x expansion P(a, x) ≈ x^a/(a Γ(a))
/// where Wilson–Hilferty goes non-positive (small ν, small p).
fn initial_guess(p: f64, nu: f64) -> f64 {
    let h = 2.0 / (9.0 * nu);
    let cube = 1.0 - h + normal_quantile_rough(p) * libm::sqrt(h);
    if cube > 0.1 {
        return nu * cube * cube * cube;
    }
    let a = 0.5 * nu;
    2.0 * libm::exp((libm::log(p) + libm::log(a) + libm::lgamma(a)) / a)
}

/// Signed distance of the CDF at `x` from the target, increasing in `x`; uses the
/// upper tail for p > ½ to keep precision there.
fn cdf_residual(x: f64, p: f64, nu: f64) -> f64 {
    let a = 0.5 * nu;
    if p > 0.5 {
        (1.0 - p) - gamma_q(a, 0.5 * x)
    } else {
        gamma_p(a, 0.5 * x) - p
    }
}

/// Quantile of the chi-squared distribution with `nu` (real, > 0) degrees of freedom:
/// the x with P(ν/2, x/2) = p.
///
/// Wilson–Hilferty start, then safeguarded Newton steps on the regularized incomplete
/// gamma function (bisection inside the bracket whenever a step would leave it), to a
/// relative change below 1e-15. Returns NaN unless `0 < p < 1` and `nu > 0` is finite.
///
/// ```
/// use gyroarray::analysis::allan::chi2::chi2_quantile;
/// // Tabulated: χ²₀.₉₅(10) = 18.307
/// assert!((chi2_quantile(0.95, 10.0) - 18.307_038).abs() < 1e-6);
/// ```
pub fn chi2_quantile(p: f64, nu: f64) -> f64 {
    if !(p > 0.0 && p < 1.0 && nu > 0.0 && nu.is_finite()) {
        return f64::NAN;
    }
    let (mut lo, mut hi) = (0.0_f64, f64::INFINITY);
    let mut x = initial_guess(p, nu);
    for _ in 0..200 {
        let f = cdf_residual(x, p, nu);
        if f == 0.0 {
            return x;
        }
        if f < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let mut next = x - f / chi2_pdf(x, nu);
        if !(next > lo && next < hi) {
            next = if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * x
            };
        }
        if (next - x).abs() <= 1e-15 * x {
            return next;
        }
        x = next;
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Percentage points from standard tables (A&S Table 26.8; NIST/SEMATECH
    /// e-Handbook §1.3.6.7.4): (ν, p, χ²_p(ν), half a unit in the last printed digit).
    const TABLE: &[(f64, f64, f64, f64)] = &[
        (1.0, 0.95, 3.841459, 5e-7),
        (1.0, 0.99, 6.634897, 5e-7),
        (1.0, 0.05, 0.003932140, 5e-10),
        (1.0, 0.01, 0.0001570879, 5e-11),
        (5.0, 0.95, 11.070498, 5e-7),
        (5.0, 0.05, 1.145476, 5e-7),
        (5.0, 0.975, 12.832502, 5e-7),
        (5.0, 0.025, 0.8312116, 5e-8),
        (10.0, 0.95, 18.307038, 5e-7),
        (10.0, 0.05, 3.940299, 5e-7),
        (10.0, 0.975, 20.483177, 5e-7),
        (10.0, 0.025, 3.246973, 5e-7),
        (10.0, 0.5, 9.341818, 5e-7),
        (30.0, 0.95, 43.772972, 5e-7),
        (30.0, 0.05, 18.492661, 5e-7),
        (100.0, 0.95, 124.342113, 5e-7),
        (100.0, 0.05, 77.929465, 5e-7),
        (100.0, 0.99, 135.806723, 5e-7),
        (100.0, 0.01, 70.064895, 5e-7),
    ];

    #[test]
    fn quantiles_match_tables() {
        for &(nu, p, want, tol) in TABLE {
            let got = chi2_quantile(p, nu);
            assert!((got - want).abs() <= tol, "nu {nu} p {p}: {got} vs {want}");
        }
    }

    #[test]
    fn two_degrees_of_freedom_closed_form() {
        // χ²(2) is exponential with mean 2: quantile = −2 ln(1 − p).
        for i in 1..100 {
            let p = f64::from(i) / 100.0;
            let want = -2.0 * (1.0 - p).ln();
            let got = chi2_quantile(p, 2.0);
            assert!((got - want).abs() <= 1e-13 * want, "p {p}: {got} vs {want}");
        }
    }

    #[test]
    fn incomplete_gamma_closed_forms() {
        for &x in &[1e-4_f64, 0.01, 0.3, 1.0, 2.5, 7.0, 20.0, 60.0] {
            let e = (-x).exp();
            // P(1, x) = 1 − e^−x; P(3, x) = 1 − e^−x (1 + x + x²/2); P(½, x) = erf √x.
            assert!((gamma_p(1.0, x) - (1.0 - e)).abs() < 1e-14, "x {x}");
            let p3 = 1.0 - e * (1.0 + x + 0.5 * x * x);
            assert!((gamma_p(3.0, x) - p3).abs() < 1e-14, "x {x}");
            assert!(
                (gamma_p(0.5, x) - libm::erf(x.sqrt())).abs() < 1e-14,
                "x {x}"
            );
            assert!((gamma_q(1.0, x) - e).abs() <= 1e-13 * e, "x {x}");
        }
    }

    #[test]
    fn large_nu_agrees_with_wilson_hilferty() {
        // Wilson–Hilferty's relative error falls like ν^(−3/2)·… ; at ν ≥ 1e4 it is
        // far below 1e-5, so this checks the iteration for large ν.
        for &nu in &[1e4, 3e5, 2e6] {
            for &(p, z) in &[(0.158_655_253_931_457, -1.0), (0.841_344_746_068_543, 1.0)] {
                let h = 2.0 / (9.0 * nu);
                let wh = nu * (1.0 - h + z * libm::sqrt(h)).powi(3);
                let got = chi2_quantile(p, nu);
                assert!(
                    (got - wh).abs() <= 1e-5 * wh,
                    "nu {nu} p {p}: {got} vs {wh}"
                );
            }
        }
    }

    #[test]
    fn invalid_arguments_give_nan() {
        assert!(chi2_quantile(0.0, 3.0).is_nan());
        assert!(chi2_quantile(1.0, 3.0).is_nan());
        assert!(chi2_quantile(0.5, 0.0).is_nan());
        assert!(chi2_quantile(0.5, f64::NAN).is_nan());
        assert!(gamma_p(-1.0, 1.0).is_nan());
        assert!(gamma_q(1.0, -1.0).is_nan());
    }
}
