//! The theory's ARW reduction factor and its standard error, checked against a closed form,
//! a Monte Carlo of its inputs and the spread of its estimates over seeded records.

use super::*;
use crate::model::config::Correlation;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

const BOTH: [WhiteWeights; 2] = [WhiteWeights::Mean, WhiteWeights::Optimal];

fn std_err(s: Spread) -> f64 {
    match s {
        Spread::StdErr(se) => se,
        other => panic!("no standard error: {other:?}"),
    }
}

/// σ² on the diagonal, ρσ² off it (eq 26's form for the white noise).
fn equicorrelated(n: usize, s2: f64, rho: f64) -> DMatrix<f64> {
    DMatrix::from_fn(n, n, |i, j| if i == j { s2 } else { rho * s2 })
}

/// The independent variances `diag` of R_ii and `off` of R_ij, i ≠ j, over the pairs.
fn independent_errors(n: usize, diag: f64, off: f64) -> DMatrix<f64> {
    let pairs = correlation::lower_pairs(n);
    DMatrix::from_diagonal(&DVector::from_iterator(
        pairs.len(),
        pairs.iter().map(|&(i, j)| if i == j { diag } else { off }),
    ))
}

/// Equicorrelated white noise: both combiners have RF = √(N/(1 + (N−1)ρ)) (eq 27's form;
/// the optimal weights are 1/N), and, with c = 1 + (N−1)ρ, ∂ln RF/∂R_ij = −1/(Nσ²c) for each
/// pair i ≠ j and ½(1/(Nσ²) − 1/(Nσ²c)) for each R_ii, for both (the optimum's envelope), so
/// se(RF) = RF·√(N(N−1)/2·v·a² + N·u·b²) for independent variances u of R_ii and v of R_ij.
#[test]
fn equicorrelated_white_noise_has_the_closed_form_rf_and_error() {
    for (n, rho) in [(2, 0.3), (5, 0.2), (8, -0.1)] {
        let s2: f64 = 2.0e-5;
        let (u, v) = ((0.02 * s2).powi(2), (0.01 * s2).powi(2));
        let w = WhiteCovariance {
            r: equicorrelated(n, s2, rho),
            errors: Ok(independent_errors(n, u, v)),
        };
        let nf = n as f64;
        let c = 1.0 + (nf - 1.0) * rho;
        let rf = (nf / c).sqrt();
        let a = 1.0 / (nf * s2 * c);
        let b = 0.5 * (1.0 / (nf * s2) - 1.0 / (nf * s2 * c));
        let se = rf * (nf * (nf - 1.0) / 2.0 * v * a * a + nf * u * b * b).sqrt();
        for k in BOTH {
            let got = w.arw_rf(k).unwrap();
            assert!(
                (got / rf - 1.0).abs() < 1e-12,
                "N {n} ρ {rho} {k:?}: {got} vs {rf}"
            );
            let got = std_err(w.arw_rf_spread(k));
            // Central differences are exact to O(h²): 1e-6 of the slope here.
            assert!(
                (got / se - 1.0).abs() < 1e-5,
                "N {n} ρ {rho} {k:?}: {got} vs {se}"
            );
        }
    }
}

/// A record whose R̂ is a sample covariance of `samples` white vectors has
/// Cov(R̂_ij, R̂_kl) = (R_ik R_jl + R_il R_jk)/samples (Isserlis). Drawing R̂'s entries from
/// that normal 20 000 times, the theory RF's spread is the delta method's error: the spread
/// is known to ±1/√(2·20000) = ±0.5 %, so five of those bound the ratio; the inputs' 1.5 %
/// errors leave second-order terms far below that.
#[test]
fn the_delta_method_error_is_the_spread_over_draws_of_the_inputs() {
    let arw = [1.0e-3, 1.5e-3, 2.2e-3];
    let corr = [[1.0, 0.3, -0.2], [0.3, 1.0, 0.1], [-0.2, 0.1, 1.0]];
    let r = DMatrix::from_fn(3, 3, |i, j| arw[i] * arw[j] * corr[i][j]);
    let samples = 10_000.0;
    let pairs = correlation::lower_pairs(3);
    let cov = DMatrix::from_fn(pairs.len(), pairs.len(), |a, b| {
        let ((i, j), (k, l)) = (pairs[a], pairs[b]);
        (r[(i, k)] * r[(j, l)] + r[(i, l)] * r[(j, k)]) / samples
    });
    let w = WhiteCovariance {
        r: r.clone(),
        errors: Ok(cov.clone()),
    };
    let chol = cov.clone().cholesky().unwrap().l();
    let mut rng = ChaCha8Rng::seed_from_u64(25);
    let draws = 20_000;
    for k in BOTH {
        let mut values = Vec::with_capacity(draws);
        for _ in 0..draws {
            let z = DVector::from_fn(pairs.len(), |_, _| StandardNormal.sample(&mut rng));
            let d = &chol * z;
            let mut rr = r.clone();
            for (p, &(i, j)) in pairs.iter().enumerate() {
                rr[(i, j)] += d[p];
                if i != j {
                    rr[(j, i)] += d[p];
                }
            }
            values.push(
                WhiteCovariance {
                    r: rr,
                    errors: Ok(cov.clone()),
                }
                .arw_rf(k)
                .unwrap(),
            );
        }
        let m = values.iter().sum::<f64>() / draws as f64;
        let sd =
            (values.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (draws as f64 - 1.0)).sqrt();
        let se = std_err(w.arw_rf_spread(k));
        let tol = 5.0 / (2.0 * draws as f64).sqrt();
        eprintln!("{k:?}: spread over draws {sd}, delta-method se {se}");
        assert!((sd / se - 1.0).abs() < tol, "{k:?}: spread {sd} vs se {se}");
    }
}

/// Three gyros with correlated, unequal white noise and a drift, simulated over 400 seeds:
/// the theory ARW RF from each record's Allan covariance (its R̂) spreads as its reported
/// standard error says. 400 seeds know a spread to ±1/√(2·399) = ±3.5 %; five of those
/// bound the ratio of the spread to the root-mean-square error.
#[test]
fn the_white_noise_theory_has_the_spread_of_its_estimates_across_seeds() {
    let mut c = crate::model::presets::table1(0.0);
    c.gyros = 3;
    c.duration_s = 1200.0;
    c.arw_deg_rt_h = PerGyro::Each(vec![0.4, 0.5, 0.7]);
    c.arw_correlation = Correlation::Constant(0.3);
    let seeds = 400;
    let mut plan = None;
    let mut got: Vec<[(f64, f64); 2]> = Vec::new();
    for seed in 0..seeds {
        c.seed = 2500 + seed;
        let rec = simulate(&c.validate().unwrap());
        let plan = plan.get_or_insert_with(|| measure::plan_of(&rec));
        let est = correlation::allan_method_with(&rec, plan).unwrap();
        let w = WhiteCovariance::from_allan(&est).unwrap();
        got.push(BOTH.map(|k| (w.arw_rf(k).unwrap(), std_err(w.arw_rf_spread(k)))));
    }
    let n = seeds as f64;
    for (idx, k) in BOTH.iter().enumerate() {
        let m = got.iter().map(|g| g[idx].0).sum::<f64>() / n;
        let sd = (got.iter().map(|g| (g[idx].0 - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let rms = (got.iter().map(|g| g[idx].1.powi(2)).sum::<f64>() / n).sqrt();
        let tol = 5.0 / (2.0 * (n - 1.0)).sqrt();
        eprintln!("{k:?}: RF {m}, spread {sd}, rms se {rms}");
        assert!(
            (sd / rms - 1.0).abs() < tol,
            "{k:?}: spread {sd} vs se {rms} (RF {m})"
        );
    }
}

/// Without the Allan covariance's errors the theory has none, and says why.
#[test]
fn a_white_noise_covariance_without_errors_has_no_spread() {
    let w = WhiteCovariance {
        r: equicorrelated(3, 1.0, 0.1),
        errors: Err("no errors here".into()),
    };
    assert_eq!(
        w.arw_rf_spread(WhiteWeights::Mean),
        Spread::Unknown("no errors here".into())
    );
}

/// The mean of independent gyros reduces their white noise by √N whatever their levels, so
/// with R diagonal and only its diagonal uncertain, the mean's theory is exact (no error
/// made of rounding, as √3 ± 3·10⁻¹⁴ once printed for PX4's three gyros); the optimum's,
/// which weighs the levels, keeps its error.
#[test]
fn a_theory_that_its_uncertain_inputs_do_not_move_is_exact() {
    let n = 3;
    let r = DMatrix::from_diagonal(&DVector::from_vec(vec![3.7e-5, 1.9e-4, 5.3e-6]));
    let w = WhiteCovariance {
        r,
        errors: Ok(independent_errors(n, 1e-12, 0.0)),
    };
    assert!((w.arw_rf(WhiteWeights::Mean).unwrap() - 3f64.sqrt()).abs() < 1e-14);
    assert_eq!(w.arw_rf_spread(WhiteWeights::Mean), Spread::Exact);
    assert!(std_err(w.arw_rf_spread(WhiteWeights::Optimal)) > 1e-6);
}
