use super::*;
use crate::fusion::kf::testutil::*;
use crate::fusion::kf::{FusionFilter, SteadyStateOptions};
use crate::fusion::theory;

fn random_filter(seed: u64, n: usize) -> FusionFilter {
    let mut r = rng(seed);
    let (sq, sr) = (
        log_uniform(&mut r, 1e-8, 1e-2),
        log_uniform(&mut r, 1e-6, 1e-2),
    );
    let qb = random_spd(&mut r, n, sq);
    let rr = random_spd(&mut r, n, sr);
    FusionFilter::new(
        qb,
        rr,
        log_uniform(&mut r, 1e-4, 1e2),
        log_uniform(&mut r, 1e-3, 0.1),
    )
    .unwrap()
}

/// The reduced N×N form equals the literal (N+1)-dimensional e_ωᵀ(I − Az⁻¹)⁻¹K_s1 away
/// from z = 1 (push-through identity): 1e-9 relative (the literal form is ill-conditioned
/// near z = 1, where I − Az⁻¹ becomes singular).
#[test]
fn reduced_form_equals_literal_formula() {
    for seed in 0..12 {
        let f = random_filter(seed, 1 + seed as usize % 5);
        let K = f.steady_gain_doubling().unwrap();
        let t = f.period_s();
        for frac in [1e-3, 0.01, 0.1, 0.37, 0.8, 1.0] {
            let fr = frac * 0.5 / t;
            let (a, b) = (
                response(&K, t, fr).unwrap(),
                response_full(&K, t, fr).unwrap(),
            );
            let d = libm::hypot(a.re - b.re, a.im - b.im) / libm::hypot(b.re, b.im);
            assert!(d <= 1e-9, "seed {seed}, f = {fr}: {a} vs {b}");
        }
        assert_eq!(
            response_full(&K, t, 0.0),
            Err(FreqError::Singular { f_hz: 0.0 })
        );
    }
}

/// DC gain of G (at f = 0 by the reduced form) equals the closed form
/// G(1) = q_ω/(q_ω + D_vg) of theory::kalman_dc_gain: 1e-9 relative. Proof in that function's
/// docs: G(1) = k_ω(HK_s)⁻¹1 and the DARE gives k_ω(HK_s)⁻¹ = q_ωT1ᵀQ_s⁻¹. The gain comes
/// from the iterated solver (the doubling solver builds K_c from this identity, so it would
/// not be an independent check).
#[test]
fn dc_gain_matches_closed_form() {
    for seed in 0..12 {
        let f = random_filter(100 + seed, 1 + seed as usize % 6);
        let K = f.steady_state(&SteadyStateOptions::default()).unwrap().gain;
        let g = response(&K, f.period_s(), 0.0).unwrap();
        let expected = theory::kalman_dc_gain(f.qb(), f.q_omega()).unwrap();
        assert!(
            (g.re - expected).abs() <= 1e-9 * expected && g.im == 0.0,
            "{g} vs {expected}"
        );
    }
}

/// Exact discrete answer for N = 1. With s = b + ω the filter is the scalar random walk
/// (Q = (q_b + q_ω)T, R_d = r/T, λ = Q/R_d): steady predicted variance x = λ/2 + √(λ²/4+λ)
/// (in units of R_d), gain k = x/(x+1), and G(z) = g₀k/(1 − (1−k)z⁻¹) with
/// g₀ = q_ω/(q_b + q_ω). |G|² = ½ gives cos θ = (1 + a² − 2g₀²k²)/(2a), a = 1 − k,
/// f = θ/(2πT). Gain from the iterated solver.
fn scalar_bandwidth(qb: f64, q: f64, r: f64, t: f64) -> f64 {
    let lambda = (qb + q) * t / (r / t);
    let x = 0.5 * lambda + libm::sqrt(0.25 * lambda * lambda + lambda);
    let k = x / (x + 1.0);
    let (a, g0) = (1.0 - k, q / (qb + q));
    let cos = (1.0 + a * a - 2.0 * g0 * g0 * k * k) / (2.0 * a);
    libm::acos(cos) / (2.0 * core::f64::consts::PI * t)
}

fn single_gyro_bandwidth(qb: f64, q: f64, r: f64, t: f64) -> f64 {
    let f = FusionFilter::new(
        DMatrix::from_element(1, 1, qb),
        DMatrix::from_element(1, 1, r),
        q,
        t,
    )
    .unwrap();
    let s = f.steady_state(&SteadyStateOptions::default()).unwrap();
    bandwidth_3db(&s.gain, t).unwrap()
}

/// N = 1 against the exact discrete scalar formula (1e-9 relative: solver convergence plus
/// bisection), for bandwidth/sample-rate ratios from 1e-3 to 0.3, including a g₀ well below
/// 1 (q_b = q_ω/4).
#[test]
fn single_gyro_bandwidth_matches_discrete_closed_form() {
    for (qb, q, r, t) in [
        (1e-6, 1.0, 1e-3, 0.01),
        (0.25, 1.0, 1e-2, 0.01),
        (1e-9, 10.2, 6.8e-4, 0.005),
    ] {
        let got = single_gyro_bandwidth(qb, q, r, t);
        let exact = scalar_bandwidth(qb, q, r, t);
        assert!((got - exact).abs() <= 1e-9 * exact, "{got} vs {exact}");
    }
}

/// N = 1 against continuous Kalman–Bucy. N = 1 is not degenerate for G: b and ω are not
/// separately observable, but s = b + ω is a scalar random walk (q_s = q_b + q_ω) observed in
/// white noise r, whose continuous steady filter is ŝ' = √(q_s/r)(y − ŝ): a first-order
/// low-pass with −3 dB at f_c = √(q_s/r)/(2π), scaled by g₀ = q_ω/q_s (here 1 − 1e-12).
/// Expanding the discrete formula in ε = 2πf_cT gives f_disc = f_c(1 + O(ε²)), so the
/// tolerance is ε² and halving T must divide the error by about 4.
#[test]
fn single_gyro_bandwidth_tends_to_kalman_bucy() {
    let (r, fc) = (1.0, 1.0);
    let q = (2.0 * core::f64::consts::PI * fc).powi(2) * r;
    let mut errors = Vec::new();
    for t in [1e-3, 5e-4] {
        let eps = 2.0 * core::f64::consts::PI * fc * t;
        let got = single_gyro_bandwidth(q * 1e-12, q, r, t);
        let err = (got - fc).abs() / fc;
        assert!(
            err <= eps * eps,
            "T = {t}: {got} Hz vs {fc} Hz, error {err:e} > ε² = {:e}",
            eps * eps
        );
        errors.push(err);
    }
    let ratio = errors[0] / errors[1];
    assert!((3.5..=4.5).contains(&ratio), "second order: ratio {ratio}");
}

/// Section 5.2.2 (Figure 11): N = 4, 200 Hz, ARW 1.57 °/√h, √q_ω = 11,500 °/h/√s, Table 2
/// correlation. The paper does not state the RRW: 600 °/h/√h (its simulation value) is used,
/// and the result moves by < 0.01 Hz for RRW from 6 to 6000 °/h/√h (asserted), because the
/// bandwidth is set by the common mode (q_ω against the averaged ARW), where Q_b is ~10⁻⁶ of
/// q_ω. We get 41.8 Hz; the paper reads "40 Hz" off its plot. A scalar estimate on the common
/// mode (q_ω observed with ARW²/4) gives the same 41.8 Hz. Possible reasons for the 4 %
/// gap: reading the plot, a rounded √q_ω, or a different discretisation in the paper
/// (e.g. R_d = R·T or a continuous-time design). Tolerance ±10 % (36–44 Hz).
#[test]
fn paper_section_522_bandwidth_near_40_hz() {
    let f = paper_522(600.0);
    let s = f.steady_state(&SteadyStateOptions::default()).unwrap();
    let bw = bandwidth_3db(&s.gain, f.period_s()).unwrap();
    let bw_cf: Vec<f64> = [6.0, 30.0, 600.0, 6000.0]
        .iter()
        .map(|&rrw| {
            let g = paper_522(rrw).steady_gain_doubling().unwrap();
            bandwidth_3db(&g, 1.0 / 200.0).unwrap()
        })
        .collect();
    println!(
        "Section 5.2.2: bandwidth {bw:.4} Hz ({} iterations); RRW 6/30/600/6000 → {bw_cf:.4?}",
        s.iterations
    );
    assert!((36.0..=44.0).contains(&bw), "{bw}");
    let spread = bw_cf.iter().cloned().fold(f64::MIN, f64::max)
        - bw_cf.iter().cloned().fold(f64::MAX, f64::min);
    assert!(spread < 0.01, "{spread}");
    let n = crate::units::arw_to_internal(1.57);
    let common = scalar_bandwidth(0.0, f.q_omega(), n * n / 4.0, f.period_s());
    assert!(
        (bw - common).abs() < 0.05,
        "{bw} vs common-mode estimate {common}"
    );
}

/// Grids and the response table are consistent; errors for bad inputs.
#[test]
fn response_table_and_errors() {
    let f = paper_522(600.0);
    let K = f.steady_gain_doubling().unwrap();
    let t = f.period_s();
    let grid = linear_grid(t, 101).unwrap();
    assert_eq!((grid[0], grid[100]), (0.0, 100.0));
    let lg = log_grid(t, 3.0, 4).unwrap();
    assert!((lg[0] - 0.1).abs() < 1e-15 && (lg[1] - 1.0).abs() < 1e-13 && lg[3] == 100.0);
    let fr = frequency_response(&K, t, &grid).unwrap();
    for i in 0..grid.len() {
        assert!((fr.magnitude_db[i] - 20.0 * libm::log10(fr.magnitude[i])).abs() < 1e-12);
    }
    assert!(fr.phase_rad[0] == 0.0 && fr.phase_rad[10] < 0.0);
    let bw = bandwidth_3db(&K, t).unwrap();
    assert!(
        response(&K, t, bw)
            .map(|g| libm::hypot(g.re, g.im))
            .unwrap()
            <= HALF_POWER
    );
    assert!(
        response(&K, t, bw * (1.0 - 1e-9))
            .map(|g| libm::hypot(g.re, g.im))
            .unwrap()
            > HALF_POWER
    );
    assert!(matches!(
        response(&K, t, 100.1),
        Err(FreqError::BadFrequency { .. })
    ));
    assert!(matches!(
        response(&K, 0.0, 1.0),
        Err(FreqError::BadPeriod { .. })
    ));
    assert!(matches!(
        response(&DMatrix::zeros(4, 4), t, 1.0),
        Err(FreqError::BadGain { .. })
    ));
    assert!(linear_grid(t, 1).is_err());
    // q_ω ≪ D_vg: DC gain below 1/√2.
    let low = FusionFilter::new(f.qb().clone(), f.r().clone(), 1e-9, t).unwrap();
    let e = bandwidth_3db(&low.steady_gain_doubling().unwrap(), t).unwrap_err();
    assert!(matches!(e, FreqError::DcGainBelowHalfPower { .. }), "{e}");
    // q_ω huge: |G| > 1/√2 up to Nyquist.
    let high = FusionFilter::new(f.qb().clone(), f.r().clone(), 1e9, t).unwrap();
    let e = bandwidth_3db(&high.steady_gain_doubling().unwrap(), t).unwrap_err();
    assert!(matches!(e, FreqError::NotReachedBelowNyquist { .. }), "{e}");
    assert!(e.to_string().contains("not reached below Nyquist"));
}

/// The Hessenberg form the grid and the bandwidth search use gives the LU solve's G to
/// 1e-12 relative, DC and Nyquist included, for arrays of 1 to 24 gyros.
#[test]
fn hessenberg_responses_equal_the_lu_solve() {
    for seed in 0..16 {
        let n = [1, 2, 3, 5, 8, 13, 16, 24][seed as usize % 8];
        let f = random_filter(100 + seed, n);
        let K = f.steady_gain_doubling().unwrap();
        let t = f.period_s();
        let mut many = Responses::new(&K, t).unwrap();
        for frac in [0.0, 1e-6, 1e-3, 0.01, 0.1, 0.37, 0.8, 1.0] {
            let fr = frac * 0.5 / t;
            let (a, b) = (many.at(fr).unwrap(), response(&K, t, fr).unwrap());
            let d = libm::hypot(a.re - b.re, a.im - b.im) / libm::hypot(b.re, b.im);
            assert!(d <= 1e-12, "seed {seed}, N = {n}, f = {fr}: {a} vs {b}");
        }
        assert!(matches!(
            many.at(0.6 / t),
            Err(FreqError::BadFrequency { .. })
        ));
    }
}
