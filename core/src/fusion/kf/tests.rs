#![allow(non_snake_case)]
// Index loops on purpose: the references here are written the obvious way.
#![allow(clippy::needless_range_loop)]

use super::testutil::*;
use super::*;
use crate::record::rec_of;
use crate::{fusion::freq, fusion::theory, units};
use proptest::prelude::*;

fn eye(n: usize) -> DMatrix<f64> {
    DMatrix::identity(n, n)
}

/// Figure 2's setting: ARW 0.1667 °/√h, RRW 600 °/h/√h, T = 0.01 s; N and q_ω are not stated
/// in the paper: N = 4, ρ = 0, √q_ω = 11,500 °/h/√s (the value of Section 5.2.2).
fn figure2_filter() -> FusionFilter {
    constant_rho_filter(
        4,
        0.0,
        units::rrw_to_internal(600.0),
        units::arw_to_internal(0.1667),
        units::q_omega_to_internal(11_500.0),
        0.01,
    )
}

#[test]
fn constructor_rejects_bad_input_with_named_fields() {
    let e = FusionFilter::new(eye(2), eye(3), 1.0, 0.1).unwrap_err();
    assert!(matches!(e, KfError::SizeMismatch { field: "r", .. }), "{e}");
    assert!(e.to_string().contains("r is 3×3: it must be 2×2"), "{e}");
    let e = FusionFilter::new(DMatrix::zeros(2, 3), eye(2), 1.0, 0.1).unwrap_err();
    assert!(matches!(e, KfError::NotSquare { field: "qb", .. }), "{e}");
    let e = FusionFilter::new(DMatrix::zeros(0, 0), eye(2), 1.0, 0.1).unwrap_err();
    assert_eq!(e, KfError::EmptyArray);
    let mut bad = eye(2);
    bad[(1, 0)] = f64::NAN;
    let e = FusionFilter::new(bad, eye(2), 1.0, 0.1).unwrap_err();
    assert!(
        matches!(
            e,
            KfError::NonFiniteEntry {
                field: "qb",
                row: 1,
                col: 0
            }
        ),
        "{e}"
    );
    for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = FusionFilter::new(eye(2), eye(2), v, 0.1).unwrap_err();
        assert!(e.to_string().starts_with("q_omega = "), "{e}");
        let e = FusionFilter::new(eye(2), eye(2), 1.0, v).unwrap_err();
        assert!(e.to_string().starts_with("period_s = "), "{e}");
    }
    let asym = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.2, 1.0]);
    let e = FusionFilter::new(eye(2), asym, 1.0, 0.1).unwrap_err();
    assert!(matches!(e, KfError::NotSymmetric { field: "r", .. }), "{e}");
    let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
    let e = FusionFilter::new(indefinite, eye(2), 1.0, 0.1).unwrap_err();
    assert_eq!(e, KfError::NotPositiveDefinite { field: "qb" });
    assert!(e.to_string().contains("Cholesky"), "{e}");
}

#[test]
fn initial_state_and_record_checks() {
    let f = FusionFilter::new(eye(2), eye(2), 1.0, 0.1).unwrap();
    let e = f
        .clone()
        .with_initial_state(DVector::zeros(2), DMatrix::zeros(3, 3))
        .unwrap_err();
    assert!(
        matches!(e, KfError::SizeMismatch { field: "x0", .. }),
        "{e}"
    );
    let mut p0 = eye(3);
    p0[(2, 2)] = -1.0;
    let e = f
        .clone()
        .with_initial_state(DVector::zeros(3), p0)
        .unwrap_err();
    assert!(
        matches!(e, KfError::NotPositiveSemidefinite { field: "P0", .. }),
        "{e}"
    );
    let gain = f.steady_gain_doubling().unwrap();
    let e = f.run_steady(&gain, &rec_of(&[vec![0.0; 3]])).unwrap_err();
    assert_eq!(
        e,
        KfError::ChannelCount {
            expected: 2,
            found: 1
        }
    );
    let e = f
        .run_steady(&eye(2), &rec_of(&[vec![0.0; 3], vec![0.0; 3]]))
        .unwrap_err();
    assert!(
        matches!(e, KfError::SizeMismatch { field: "gain", .. }),
        "{e}"
    );
}

#[test]
fn solver_options_and_non_convergence_are_reported() {
    let f = figure2_filter();
    let opts = SteadyStateOptions {
        max_iterations: 10,
        ..Default::default()
    };
    let e = f.steady_state(&opts).unwrap_err();
    assert!(
        matches!(e, KfError::NotConverged { iterations: 10, .. }),
        "{e}"
    );
    assert!(
        e.to_string().contains("did not converge in 10 iterations"),
        "{e}"
    );
    let opts = SteadyStateOptions {
        tolerance: 0.0,
        ..Default::default()
    };
    assert!(matches!(
        f.steady_state(&opts),
        Err(KfError::BadOption {
            field: "tolerance",
            ..
        })
    ));
}

/// The iterated limit of eqs (7)–(9) equals the doubling solver, within the iteration's own
/// error estimate (geometric convergence: remaining error ≈ c·r/(1−r)), ×10 for safety, and
/// never below 1e-10: the rounding floor of the iterated route, measured at 0.7–2.3e-11
/// (max-norm) against an 80-digit mpmath reference for the Table 1 settings (the doubling
/// solver was within 1e-15 of that reference).
#[test]
fn iterated_gain_equals_doubling() {
    let mut filters = vec![
        figure2_filter(),
        paper_522(600.0),
        constant_rho_filter(1, 0.0, 1e-3, 1e-2, 1.0, 0.01),
    ];
    for rho in [0.0, 0.2, -0.13, -0.142] {
        // Table 1: N = 8, T = 0.1 s, RRW 600, ARW 0.0833; √q_ω = 11,500 °/h/√s (chosen).
        filters.push(constant_rho_filter(
            8,
            rho,
            units::rrw_to_internal(600.0),
            units::arw_to_internal(0.0833),
            units::q_omega_to_internal(11_500.0),
            0.1,
        ));
    }
    let mut r = rng(11);
    for n in 2..=5 {
        let qb = random_spd(&mut r, n, 1e-4);
        let rr = random_spd(&mut r, n, 1e-3);
        filters.push(FusionFilter::new(qb, rr, 0.05, 0.01).unwrap());
    }
    for f in &filters {
        let s = f.steady_state(&SteadyStateOptions::default()).unwrap();
        let db = f.steady_gain_doubling().unwrap();
        let d = rel_diff(&s.gain, &db);
        let tol = (10.0 * s.error_estimate).max(1e-10);
        assert!(
            d <= tol,
            "N = {}: diff {d:e}, tol {tol:e}, it {}",
            f.n_gyros(),
            s.iterations
        );
        assert!(s.relative_change <= 1e-12);
    }
}

/// K_k of the time-varying run over a record (eqs 7–10 from P₀ = 0) tends to K_s from the
/// doubling solver; after 4× the iterations the iterated solver needed, the remaining gap is
/// below 1e-10 (convergence is geometric; 1e-10 is the rounding floor, see above).
#[test]
fn time_varying_gain_tends_to_steady_gain() {
    let f = constant_rho_filter(
        8,
        -0.13,
        units::rrw_to_internal(600.0),
        units::arw_to_internal(0.0833),
        units::q_omega_to_internal(11_500.0),
        0.1,
    );
    let it = f
        .steady_state(&SteadyStateOptions::default())
        .unwrap()
        .iterations;
    let cf = f.steady_gain_doubling().unwrap();
    let rec = vec![vec![0.0; 4 * it]; 8];
    let out = f.run_time_varying_full(&rec_of(&rec)).unwrap();
    assert!(
        rel_diff(&out.final_gain, &cf) < 1e-10,
        "{:e}",
        rel_diff(&out.final_gain, &cf)
    );
    assert!(out.omega.iter().all(|&w| w == 0.0));
}

/// The lean time-varying run gives the full run's ω̂, bit for bit, on a noisy record.
#[test]
fn time_varying_run_matches_the_full_run() {
    let f = constant_rho_filter(
        4,
        0.2,
        units::rrw_to_internal(600.0),
        units::arw_to_internal(0.0833),
        units::q_omega_to_internal(11_500.0),
        0.1,
    );
    let mut r = rng(5);
    let rec: Vec<Vec<f64>> = (0..4)
        .map(|_| (0..500).map(|_| 0.01 * normal(&mut r)).collect())
        .collect();
    let lean = f.run_time_varying(&rec_of(&rec)).unwrap();
    let full = f.run_time_varying_full(&rec_of(&rec)).unwrap().omega;
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&lean), bits(&full));
    assert!(lean.iter().any(|&w| w != 0.0));
}

/// Figure 2: P grows linearly along the unobservable mode while K converges. In the
/// coordinates of `steady_gain_doubling` ω is the unobservable coordinate c, and its
/// variance grows per step by d = q_ωT − K_c S K_cᵀ = T·q_ω D_vg/(q_ω + D_vg) (using
/// X(X+R_d)⁻¹X = Q_s and Sherman–Morrison): the common mode diffuses at the harmonic
/// combination of the rate model and the combined bias drift.
#[test]
fn covariance_grows_linearly_along_common_mode_while_gain_converges() {
    let f = figure2_filter();
    let opts = SteadyStateOptions {
        trace_len: 100_000,
        ..Default::default()
    };
    let s = f.steady_state(&opts).unwrap();
    assert_eq!(s.p_trace.len(), s.iterations);
    let n = f.n_gyros();
    let d_vg = theory::d_vg(f.qb()).unwrap();
    let q = f.q_omega();
    let d = f.period_s() * q * d_vg / (q + d_vg);
    let pw: Vec<f64> = s.p_trace.iter().map(|P| P[(n, n)]).collect();
    let last = pw.len() - 1;
    let inc = pw[last] - pw[last - 1];
    assert!((inc - d).abs() <= 1e-6 * d, "increment {inc:e} vs {d:e}");
    // Linear: the increment along u = [1…1, −1]/√(N+1) is constant at the end too.
    let u =
        DVector::from_fn(n + 1, |i, _| if i < n { 1.0 } else { -1.0 }) / libm::sqrt((n + 1) as f64);
    let along = |P: &DMatrix<f64>| (u.transpose() * P * &u)[(0, 0)];
    let (a2, a1, a0) = (
        along(&s.p_trace[last]),
        along(&s.p_trace[last - 1]),
        along(&s.p_trace[last - 2]),
    );
    assert!(
        ((a2 - a1) - (a1 - a0)).abs() <= 1e-6 * (a2 - a1),
        "{a0} {a1} {a2}"
    );
    // Linear over the whole second half: P_ωω(last) − P_ωω(last/2) = d·(last − last/2).
    let mid = last / 2;
    let growth = pw[last] - pw[mid];
    assert!(
        (growth - d * (last - mid) as f64).abs() <= 1e-6 * growth,
        "{growth:e}"
    );
    // Meanwhile K converged and its trace is bounded.
    assert!(s.relative_change <= 1e-12);
    let k_last = &s.k_trace[last];
    assert!(rel_diff(k_last, &s.gain) == 0.0);
    // The trace is optional and bounded by trace_len.
    let short = f
        .steady_state(&SteadyStateOptions {
            trace_len: 100,
            ..Default::default()
        })
        .unwrap();
    assert_eq!((short.p_trace.len(), short.k_trace.len()), (100, 100));
    assert_eq!(short.gain, s.gain);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]
    /// Eq (9) in Joseph form keeps P symmetric positive semidefinite: over 50 iterations from
    /// random SPD Q_b, R and random q_ω, T, asymmetry and the most negative eigenvalue stay
    /// below 1e-10·max|P| (rounding).
    #[test]
    fn covariance_stays_symmetric_psd(n in 1usize..=4, seed in any::<u64>()) {
        let mut r = rng(seed);
        let (sq, sr) = (log_uniform(&mut r, 1e-8, 1e2), log_uniform(&mut r, 1e-8, 1e2));
        let qb = random_spd(&mut r, n, sq);
        let rr = random_spd(&mut r, n, sr);
        let q = log_uniform(&mut r, 1e-6, 1e4);
        let t = log_uniform(&mut r, 1e-4, 1.0);
        let f = FusionFilter::new(qb, rr, q, t).unwrap();
        let mut P = DMatrix::zeros(n + 1, n + 1);
        for it in 1..=50 {
            P = f.covariance_step(&P, it).unwrap().P;
            let scale = P.amax();
            let asym = (&P - P.transpose()).amax();
            prop_assert!(asym <= 1e-10 * scale, "asymmetry {asym:e} at {it}");
            let sym = (&P + P.transpose()) * 0.5;
            let min = sym.symmetric_eigenvalues().min();
            prop_assert!(min >= -1e-10 * scale, "eigenvalue {min:e} at {it}");
        }
    }
}

/// Slow, obvious reference for eq (10): X̂_k = A X̂_(k−1) + K_s Z_k, A = I − K_sH, nalgebra.
fn reference_run(f: &FusionFilter, K: &DMatrix<f64>, ch: &[Vec<f64>]) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = f.n_gyros();
    let A = DMatrix::identity(n + 1, n + 1) - K * f.H();
    let mut x = f.x0().clone();
    let (mut w, mut b) = (Vec::new(), vec![Vec::new(); n]);
    for k in 0..ch[0].len() {
        let z = DVector::from_fn(n, |i, _| ch[i][k]);
        x = &A * &x + K * z;
        w.push(x[n]);
        for i in 0..n {
            b[i].push(x[i]);
        }
    }
    (w, b)
}

/// The fast kernels (specialised for N ≤ 16, generic above) agree with the reference to
/// rounding (1e-12 relative: different summation order), for N = 1 … 18.
#[test]
fn fast_steady_run_matches_reference() {
    let mut r = rng(5);
    for n in 1..=18 {
        let f = FusionFilter::new(
            random_spd(&mut r, n, 1e-3),
            random_spd(&mut r, n, 1e-2),
            0.1,
            0.01,
        )
        .unwrap()
        .with_initial_state(
            DVector::from_fn(n + 1, |_, _| normal(&mut r)),
            DMatrix::zeros(n + 1, n + 1),
        )
        .unwrap();
        let K = f.steady_gain_doubling().unwrap();
        let ch: Vec<Vec<f64>> = (0..n)
            .map(|_| (0..300).map(|_| normal(&mut r)).collect())
            .collect();
        let out = f.run_steady_with_biases(&K, &rec_of(&ch)).unwrap();
        let (w, b) = reference_run(&f, &K, &ch);
        let scale = w.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for k in 0..300 {
            assert!(
                (out.omega[k] - w[k]).abs() <= 1e-12 * scale,
                "N = {n}, k = {k}"
            );
            for i in 0..n {
                assert!(
                    (out.biases[i][k] - b[i][k]).abs() <= 1e-12 * scale,
                    "N = {n}"
                );
            }
        }
        assert_eq!(f.run_steady(&K, &rec_of(&ch)).unwrap(), out.omega);
    }
}

/// The specialised and generic kernels sum in the same order: bit-identical.
#[test]
fn fixed_and_dynamic_kernels_are_bit_identical() {
    let mut r = rng(6);
    let f = paper_522(600.0);
    let K = f.steady_gain_doubling().unwrap();
    let ch: Vec<Vec<f64>> = (0..4)
        .map(|_| (0..500).map(|_| normal(&mut r)).collect())
        .collect();
    let (mut w1, mut w2) = (vec![0.0; 500], vec![0.0; 500]);
    let (mut b1, mut b2) = (vec![vec![0.0; 500]; 4], vec![vec![0.0; 500]; 4]);
    let (mut x1, mut x2) = (vec![0.0; 4], vec![0.0; 4]);
    let (mut v1, mut v2) = (0.0, 0.0);
    run::fixed::<4>(&K, &mut x1, &mut v1, &ch, 0..500, &mut w1, &mut b1);
    run::dynamic(&K, &mut x2, &mut v2, &ch, 0..500, &mut w2, &mut b2);
    assert_eq!(w1, w2);
    assert_eq!(b1, b2);
}

/// Noise-free identical gyros, constant input c, x̂₀ = 0: ω̂ settles at G(1)·c, not c. The DC
/// gain is G(1) = q_ω/(q_ω + D_vg) < 1 (theory::kalman_dc_gain): with both the biases and
/// ω random walks, the filter attributes the fraction D_vg/(q_ω + D_vg) of a common step to
/// the common bias. With q_ω = D_vg here, G(1) = ½ exactly. After the transient the output
/// equals G(1)·c to 1e-9 relative (the transient decays geometrically; 5000 samples are
/// > 30 time constants of the slowest mode), and H x̂ = z (b̂_i = c − ω̂).
#[test]
fn constant_input_from_zero_start_settles_at_dc_gain() {
    let (n, rho, k) = (3, 0.2, 0.1);
    let d_vg = k * k * (1.0 + (n as f64 - 1.0) * rho) / n as f64;
    let f = constant_rho_filter(n, rho, k, 0.01, d_vg, 0.01);
    let K = f.steady_gain_doubling().unwrap();
    let g1 = theory::kalman_dc_gain(f.qb(), f.q_omega()).unwrap();
    assert!((g1 - 0.5).abs() < 1e-15);
    let c = 2.5;
    let out = f
        .run_steady_with_biases(&K, &rec_of(&vec![vec![c; 5000]; n]))
        .unwrap();
    let w = *out.omega.last().unwrap();
    assert!((w - g1 * c).abs() <= 1e-9 * c, "{w} vs {}", g1 * c);
    for b in &out.biases {
        assert!((b.last().unwrap() - (c - w)).abs() <= 1e-9 * c);
    }
}

/// Started at the true rate (x̂₀ = [0; c], P₀ = 0), noise-free constant data give innovations
/// exactly 0, so ω̂_k = c bit for bit at every sample (steady and time-varying). From x̂₀ = 0
/// the paper's filter instead settles at G(1)·c = (1 − 1.6e-7)·c (to 1e-9 relative after
/// 100,000 samples, > 20 slowest time constants).
#[test]
fn constant_input_is_reproduced_exactly_when_started_at_the_rate() {
    let c = 12.5;
    let f0 = paper_522(600.0);
    let K = f0.steady_gain_doubling().unwrap();
    let mut x0 = DVector::zeros(5);
    x0[4] = c;
    let f = f0
        .clone()
        .with_initial_state(x0, DMatrix::zeros(5, 5))
        .unwrap();
    let rec = vec![vec![c; 2000]; 4];
    assert!(f
        .run_steady(&K, &rec_of(&rec))
        .unwrap()
        .iter()
        .all(|&w| w == c));
    assert!(f
        .run_time_varying(&rec_of(&rec))
        .unwrap()
        .iter()
        .all(|&w| w == c));
    let out = f0
        .run_steady(&K, &rec_of(&vec![vec![c; 100_000]; 4]))
        .unwrap();
    let g1 = theory::kalman_dc_gain(f0.qb(), f0.q_omega()).unwrap();
    assert!(1.0 - g1 > 1e-7 && 1.0 - g1 < 2e-7, "{g1}");
    assert!((out.last().unwrap() - g1 * c).abs() <= 1e-9 * c);
}

/// A noise-free sinusoid slow relative to the bandwidth (f = 0.04 Hz, bandwidth ≈ 42 Hz):
/// after the transient ω̂_k = a·Im(G(e^{jθ})e^{jθk}) to 1e-9·a, with G from `freq` (the time
/// and frequency domains checked against each other). "Exact" means that: the output is
/// not the input, it lags by arg G ≈ −1e-3 rad, so |ω̂ − ω| ≤ a|1 − G| + 1e-9·a.
#[test]
fn slow_sinusoid_follows_the_frequency_response() {
    let f = constant_rho_filter(
        4,
        -0.1,
        units::rrw_to_internal(600.0),
        units::arw_to_internal(1.57),
        units::q_omega_to_internal(11_500.0),
        1.0 / 200.0,
    );
    let K = f.steady_gain_doubling().unwrap();
    let (a, fr, t) = (10.0, 0.04, f.period_s());
    let theta = 2.0 * core::f64::consts::PI * fr * t;
    let len = 60_000;
    let w: Vec<f64> = (0..len).map(|k| a * libm::sin(theta * k as f64)).collect();
    let out = f.run_steady(&K, &rec_of(&vec![w.clone(); 4])).unwrap();
    let g = freq::response(&K, t, fr).unwrap();
    let one_minus_g = libm::hypot(1.0 - g.re, g.im);
    for k in 2000..len {
        let (s, c) = (libm::sin(theta * k as f64), libm::cos(theta * k as f64));
        let expected = a * (g.re * s + g.im * c);
        assert!(
            (out[k] - expected).abs() <= 1e-9 * a,
            "k = {k}: {} vs {expected}",
            out[k]
        );
        assert!((out[k] - w[k]).abs() <= a * one_minus_g + 1e-9 * a);
    }
    assert!(one_minus_g < 2e-3 && one_minus_g > 1e-4, "{one_minus_g}");
}
