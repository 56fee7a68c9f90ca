//! Tests of the noise identification on noise-free model curves and on simulated
//! records with known terms.
//!
//! Tolerances: the fit's z = (estimate − truth)/std_err was measured over 60 seeds per
//! scenario (white + RRW: rms 0.81 for N, 1.04 for K, max |z| 3.2; white: rms 1.01;
//! quantization: rms 0.97; ramp: rms 0.32, conservative), so |z| ≤ 4 is a 4-sigma
//! check. A term whose true value is 0 must be unresolved or have its σ² coefficient
//! within 4 standard errors of 0, i.e. value/std_err < 8 (since se(√c) = se(c)/(2√c)).

use super::*;
use crate::analysis::allan::testdata::{random_walk, white};
use crate::analysis::allan::{
    oadev, oadev_with, AllanOptions, EdfNoise, NoiseBasis, NoiseType, TauGrid,
};
#[allow(unused_imports)]
use crate::record::{ser, ser_at};
use crate::units;

const T: f64 = 0.1;

/// [`fit`] with a plan of the curve's own grid.
fn fit_own_plan(curve: &AllanCurve) -> Result<(NoiseTerms, FitSummary), IdentifyError> {
    fit(curve, &FitPlan::for_curve(curve)?)
}

fn arw() -> f64 {
    units::arw_to_internal(0.6)
}

fn rrw() -> f64 {
    units::rrw_to_internal(36.0)
}

/// White rate noise of ARW 0.6 °/√h plus, if `with_rrw`, a random walk of 36 °/h/√h.
fn record(len: usize, with_rrw: bool, seed: u64) -> Vec<f64> {
    let w = white(len, arw() / libm::sqrt(T), seed);
    if !with_rrw {
        return w;
    }
    let rw = random_walk(len, rrw() * libm::sqrt(T), 1000 + seed);
    w.iter().zip(&rw).map(|(a, b)| a + b).collect()
}

fn assert_z(terms: &NoiseTerms, term: Term, truth: f64) {
    let e = terms
        .get(term)
        .unwrap_or_else(|| panic!("{term} not resolved: {terms:?}"));
    let z = (e.value - truth) / e.std_err;
    assert!(
        z.abs() <= 4.0,
        "{term}: {} ± {} vs {truth} (z = {z})",
        e.value,
        e.std_err
    );
}

fn assert_absent(terms: &NoiseTerms, term: Term) {
    if let Some(e) = terms.get(term) {
        assert!(
            e.value / e.std_err < 8.0,
            "{term} spuriously resolved: {e:?}"
        );
    }
}

#[test]
fn noise_free_model_curve_is_recovered_exactly() {
    // σ(τ) straight from the model with all five terms: the fit must return them in
    // the paper's units (checks the basis and every unit conversion).
    let truth = [3e-3, 0.6, 5.0, 36.0, 10.0];
    let internal = [
        truth[0],
        units::arw_to_internal(truth[1]),
        units::bias_to_internal(truth[2]),
        units::rrw_to_internal(truth[3]),
        units::rate_ramp_to_internal(truth[4]),
    ];
    let m: Vec<usize> = (0..22).map(|k| 1usize << k).collect();
    let tau_s: Vec<f64> = m.iter().map(|&m| m as f64 * T).collect();
    let adev: Vec<f64> = tau_s
        .iter()
        .map(|&t| {
            libm::sqrt(
                Term::POWER_LAW
                    .iter()
                    .zip(internal)
                    .map(|(term, p)| p * p * term.basis(t))
                    .sum(),
            )
        })
        .collect();
    let curve = AllanCurve {
        lo: adev.iter().map(|a| 0.99 * a).collect(),
        hi: adev.iter().map(|a| 1.01 * a).collect(),
        // A record of 10¹⁴ samples: the weights' EDFs come from the windows.
        n_terms: vec![100_000_000_000_000; m.len()],
        edf: vec![1e6; m.len()],
        noise: vec![NoiseType::WhiteFm; m.len()],
        noise_basis: vec![NoiseBasis::Given; m.len()],
        tau_s,
        adev,
        m,
    };
    let (terms, summary) = fit_own_plan(&curve).unwrap();
    assert_eq!(summary.terms, 5);
    for (term, want) in Term::POWER_LAW.into_iter().zip(truth) {
        let got = terms.get(term).unwrap().value;
        assert!((got / want - 1.0).abs() < 1e-6, "{term}: {got} vs {want}");
    }
}

#[test]
fn fit_recovers_arw_and_rrw() {
    // 2·10⁵ samples at T = 0.1 s (5.6 h): N/K crossover at √3·N/K ≈ 104 s.
    for seed in 0..4 {
        let curve = oadev(ser(&record(200_000, true, seed), T), &TauGrid::Octave).unwrap();
        let (terms, summary) = fit_own_plan(&curve).unwrap();
        assert_z(&terms, Term::AngleRandomWalk, 0.6);
        assert_z(&terms, Term::RateRandomWalk, 36.0);
        assert_absent(&terms, Term::BiasInstability);
        assert_absent(&terms, Term::Quantization);
        assert_eq!(summary.points, 17);
    }
}

#[test]
fn paper_readouts_fall_in_their_intervals() {
    // Curves at 99.7 % confidence; B is the paper's σ_min/0.664 of the true curve,
    // σ_min = √(2NK/√3). Nominal miss rate 0.3 % per check, but the read-outs also
    // carry a small bias from the neighbouring terms: 2 misses in 180 checks over 60
    // seeds were measured, so ≤ 3 misses in these 60 checks (Poisson(0.7): P ≈ 0.5 %).
    let opts = AllanOptions {
        confidence: 0.997,
        noise: EdfNoise::Fixed(NoiseType::WhiteFm),
    };
    let sigma_min = libm::sqrt(2.0 * arw() * rrw() / libm::sqrt(3.0));
    let b = units::bias_from_internal(sigma_min / BIAS_INSTABILITY_FACTOR);
    let mut misses = 0;
    for seed in 0..20 {
        let curve = oadev_with(
            ser(&record(200_000, true, 100 + seed), T),
            &TauGrid::Octave,
            &opts,
        )
        .unwrap();
        let terms = read_out(&curve).unwrap();
        for (term, truth) in [
            (Term::AngleRandomWalk, 0.6),
            (Term::RateRandomWalk, 36.0),
            (Term::BiasInstability, b),
        ] {
            let e = terms
                .get(term)
                .unwrap_or_else(|| panic!("{term}: {terms:?}"));
            misses += usize::from(truth < e.lo || truth > e.hi);
        }
    }
    assert!(misses <= 3, "{misses} misses");
}

#[test]
fn pure_white_noise_leaves_rrw_unresolved() {
    for seed in 0..3 {
        let curve = oadev(ser(&record(200_000, false, 50 + seed), T), &TauGrid::Octave).unwrap();
        let (terms, _) = fit_own_plan(&curve).unwrap();
        assert_z(&terms, Term::AngleRandomWalk, 0.6);
        for term in [
            Term::Quantization,
            Term::BiasInstability,
            Term::RateRandomWalk,
            Term::RateRamp,
        ] {
            assert_absent(&terms, term);
        }
        let readout = read_out(&curve).unwrap();
        assert!(readout.get(Term::AngleRandomWalk).is_some());
    }
}

#[test]
fn fit_recovers_quantization_and_rate_ramp() {
    // Quantization: white angle noise x of std Q, rate (x_{k+1} − x_k)/T, σ² = 3Q²/τ²
    // exactly. Ramp: y = R·t, σ² = R²τ²/2 exactly. Both on top of the white noise.
    let q = arw() / libm::sqrt(3.0); // crossover with N at τ = 1 s
    let r = 3e-6; // °/s²: dominates above τ ≈ 500 s
    for seed in 0..2 {
        let x = white(100_001, q, 600 + seed);
        let w = record(100_000, false, 900 + seed);
        let yq: Vec<f64> = (0..100_000).map(|k| (x[k + 1] - x[k]) / T + w[k]).collect();
        let (terms, _) = fit_own_plan(&oadev(ser(&yq, T), &TauGrid::Octave).unwrap()).unwrap();
        assert_z(&terms, Term::Quantization, q);
        assert_z(&terms, Term::AngleRandomWalk, 0.6);
        let yr: Vec<f64> = w
            .iter()
            .enumerate()
            .map(|(k, v)| v + r * k as f64 * T)
            .collect();
        let (terms, _) = fit_own_plan(&oadev(ser(&yr, T), &TauGrid::Octave).unwrap()).unwrap();
        assert_z(&terms, Term::RateRamp, units::rate_ramp_from_internal(r));
        assert_z(&terms, Term::AngleRandomWalk, 0.6);
    }
}

#[test]
fn readout_reports_what_it_cannot_see() {
    // A pure −½ curve has no +½ region and its minimum at the last τ.
    let m: Vec<usize> = vec![1, 2, 4, 8];
    let tau_s: Vec<f64> = m.iter().map(|&m| m as f64).collect();
    let adev: Vec<f64> = tau_s.iter().map(|t| 1.0 / libm::sqrt(*t)).collect();
    let curve = AllanCurve {
        lo: adev.clone(),
        hi: adev.clone(),
        n_terms: vec![5; 4],
        edf: vec![10.0; 4],
        noise: vec![NoiseType::WhiteFm; 4],
        noise_basis: vec![NoiseBasis::Given; 4],
        tau_s,
        adev,
        m,
    };
    let t = read_out(&curve).unwrap();
    assert!(t.get(Term::AngleRandomWalk).is_some() && t.get(Term::RateRandomWalk).is_none());
    let reasons: Vec<String> = t.unresolved().map(|u| u.to_string()).collect();
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("rate random walk: no region of slope 0.5")),
        "{reasons:?}"
    );
    assert!(
        reasons
            .iter()
            .any(|r| r.contains("minimum is at the edge of the τ range (8 s)")),
        "{reasons:?}"
    );
}

#[test]
fn bad_curves_are_rejected_with_the_field() {
    let good = oadev(ser(&record(1000, false, 1), T), &TauGrid::Octave).unwrap();
    // The curve is checked before the plan is looked at.
    let plan = FitPlan::for_curve(&good).unwrap();
    let mut c = good.clone();
    c.adev[2] = 0.0;
    assert!(fit(&c, &plan)
        .unwrap_err()
        .to_string()
        .contains("adev[2] = 0"));
    let mut c = good.clone();
    c.edf.pop();
    assert!(read_out(&c)
        .unwrap_err()
        .to_string()
        .contains("edf has 8 entries but tau_s has 9"));
    let mut c = good.clone();
    c.tau_s[3] = c.tau_s[2];
    assert!(identify(&c, &plan)
        .unwrap_err()
        .to_string()
        .contains("tau_s[3] is not above tau_s[2]"));
    let mut c = good.clone();
    c.m[4] += 1;
    assert!(fit(&c, &plan)
        .unwrap_err()
        .to_string()
        .contains("tau_s[4]/m[4]"));
    assert!(FitPlan::for_curve(&c).is_err());
    let empty = AllanCurve {
        tau_s: vec![],
        m: vec![],
        adev: vec![],
        lo: vec![],
        hi: vec![],
        n_terms: vec![],
        edf: vec![],
        noise: vec![],
        noise_basis: vec![],
    };
    assert!(matches!(fit(&empty, &plan), Err(IdentifyError::EmptyCurve)));
}

#[test]
fn a_plan_for_the_record_serves_its_curves_and_fits_as_the_curves_own() {
    // Explicit τ starting above τ₀ give m[0] = 3, where τ/m need not give back τ₀ exactly.
    let grids = [
        TauGrid::Octave,
        TauGrid::PerDecade(5),
        TauGrid::Explicit(vec![0.3, 0.7, 2.9, 31.0]),
    ];
    for len in [3, 4, 1000, 4097] {
        for grid in &grids {
            let y = record(len, true, len as u64);
            let Ok(curve) = oadev(ser(&y, T), grid) else {
                assert_eq!(
                    FitPlan::for_record(len, T, grid),
                    FitPlan::default(),
                    "{len} {grid:?}"
                );
                continue;
            };
            let plan = FitPlan::for_record(len, T, grid);
            assert!(plan.serves(&curve), "{len} {grid:?}");
            assert_eq!(plan.cluster_sizes(), curve.m.as_slice());
            assert_eq!(plan, FitPlan::for_curve(&curve).unwrap(), "{len} {grid:?}");
            let other = FitPlan::for_record(len, 2.0 * T, grid);
            assert!(!other.serves(&curve), "{len} {grid:?}");
        }
    }
}

#[test]
fn a_fit_from_a_later_point_is_served_by_the_curve_s_plan() {
    // At τ₀ = 0.1 s, τ/m of m = 3 and of m = 4 differ in the last bit: a fit over the points
    // from the second up, and the search for a τ_min that fits, take τ₀ from other points.
    let curve = oadev(ser(&record(3000, true, 5), T), &TauGrid::PerDecade(10)).unwrap();
    assert_ne!(curve.tau_s[0] / 3.0, curve.tau_s[1] / 4.0);
    let plan = FitPlan::for_curve(&curve).unwrap();
    let range = TauRange {
        min_s: Some(curve.tau_s[1]),
        max_s: None,
    };
    assert!(identify_in(&curve, &plan, range).is_ok());
    assert!(identify(&curve, &plan).is_ok());
}

#[test]
fn one_plan_fits_every_channel_of_a_record_as_a_fresh_one_does() {
    let plan = FitPlan::for_record(20_000, T, &TauGrid::Octave);
    for seed in 0..3 {
        let curve = oadev(ser(&record(20_000, true, 70 + seed), T), &TauGrid::Octave).unwrap();
        let shared = fit(&curve, &plan).unwrap();
        assert_eq!(shared, fit_own_plan(&curve).unwrap(), "seed {seed}");
    }
}

#[test]
#[should_panic(expected = "fit plan for cluster sizes")]
fn a_plan_for_another_grid_is_a_bug() {
    let curve = oadev(ser(&record(1000, false, 2), T), &TauGrid::Octave).unwrap();
    let plan = FitPlan::for_record(1000, T, &TauGrid::Decade);
    let _ = fit(&curve, &plan);
}

#[test]
#[ignore]
fn explore_chi2() {
    for seed in 50..53 {
        let y = record(200_000, false, seed);
        let curve = oadev(ser(&y, T), &TauGrid::Octave).unwrap();
        let plan = FitPlan::for_curve(&curve).unwrap();
        let fits = super::fit::fit_models(&curve, &plan).unwrap();
        let f = &fits.five_term;
        eprintln!(
            "EXP seed {seed} chi2/dof {:.2} dof {}",
            f.summary.chi2_per_dof, f.summary.dof
        );
        for i in 0..curve.tau_s.len() {
            eprintln!(
                "EXP   m {:>6} edf {:>10.1} noise {:?} res {:+.2}",
                curve.m[i], curve.edf[i], curve.noise[i], f.curve.residual_sigma[i]
            );
        }
    }
}
