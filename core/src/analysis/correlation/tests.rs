use super::*;
use crate::analysis::identify::Term;
use crate::model::config::{ArrayConfig, Correlation, PerGyro};
use crate::sim::simulate;

const RHO: [[f64; 3]; 3] = [[1.0, 0.5, -0.3], [0.5, 1.0, 0.1], [-0.3, 0.1, 1.0]];

fn array(duration_s: f64, seed: u64) -> ArrayConfig {
    let mut c = crate::model::presets::table1(0.0);
    c.gyros = 3;
    c.duration_s = duration_s;
    c.seed = seed;
    c.arw_deg_rt_h = PerGyro::Shared(0.2);
    c.rrw_correlation = Correlation::Matrix(RHO.iter().map(|r| r.to_vec()).collect());
    c
}

#[test]
fn both_methods_give_a_unit_diagonal_symmetric_matrix() {
    let m = array(3600.0, 1).validate().unwrap();
    let rec = simulate(&m);
    for est in [paper_method(&rec).unwrap(), allan_method(&rec).unwrap()] {
        for i in 0..3 {
            assert_eq!(est.rrw_correlation[i][i], Some(1.0));
            for j in 0..3 {
                assert_eq!(est.rrw_correlation[i][j], est.rrw_correlation[j][i]);
            }
        }
    }
}

#[test]
fn the_paper_method_on_curves_already_computed_equals_its_own() {
    let m = array(3600.0, 5).validate().unwrap();
    let rec = simulate(&m);
    let plan = paper_method_plan(rec.len(), rec.period_s());
    let curves: Vec<_> = rec
        .series()
        .map(|(_, y)| {
            crate::analysis::allan::oadev(y, &crate::analysis::allan::TauGrid::Octave).unwrap()
        })
        .collect();
    let on = paper_method_on(&rec, &curves.iter().collect::<Vec<_>>(), &plan).unwrap();
    assert_eq!(on, paper_method_with(&rec, &plan).unwrap());
    // Another record's curves give another answer: the curves are what it reads.
    let other = simulate(&array(3600.0, 6).validate().unwrap());
    let others: Vec<_> = other
        .series()
        .map(|(_, y)| {
            crate::analysis::allan::oadev(y, &crate::analysis::allan::TauGrid::Octave).unwrap()
        })
        .collect();
    assert_ne!(
        paper_method_on(&rec, &others.iter().collect::<Vec<_>>(), &plan).unwrap(),
        on
    );
}

/// Over 8 seeds each, the Allan-covariance estimate's mean lands within 4 standard errors
/// of the mean (spread/√runs, plus a 0.02 allowance for the fit's small bias), and its
/// spread at 4× the record length is smaller: the estimator is consistent. The paper's
/// method is only required to run; its spread is what the page's Monte Carlo shows.
#[test]
#[allow(clippy::needless_range_loop)] // (i, j) index three matrices at once
fn allan_covariance_recovers_the_matrix_and_its_spread_shrinks_with_the_record() {
    let short = monte_carlo(&array(1800.0, 10), 8).unwrap();
    let long = monte_carlo(&array(7200.0, 20), 8).unwrap();
    assert_eq!((short.allan.runs, long.allan.runs), (8, 8));
    let mut spread_short = 0.0;
    let mut spread_long = 0.0;
    for i in 0..3 {
        for j in 0..i {
            let (m, s) = (long.allan.mean[i][j], long.allan.std[i][j]);
            assert!(
                (m - RHO[i][j]).abs() <= 4.0 * s / 8f64.sqrt() + 0.02,
                "ρ{i}{j}: {m} ± {s} vs {}",
                RHO[i][j]
            );
            spread_short += short.allan.std[i][j];
            spread_long += long.allan.std[i][j];
        }
    }
    // Expected ratio ≈ 1/2 (√4); require < 0.8 so that 8 runs cannot pass by chance alone
    // when the estimator is not consistent.
    assert!(
        spread_long < 0.8 * spread_short,
        "spread {spread_short} → {spread_long}"
    );
    assert!(short.paper.runs > 0);
}

#[test]
fn too_few_channels_and_runs_are_refused() {
    assert_eq!(
        allan_method(&crate::record::rec_of(&[vec![0.0; 100]])).unwrap_err(),
        CorrelationError::TooFewChannels(1)
    );
    assert_eq!(
        monte_carlo(&array(100.0, 1), 1).unwrap_err(),
        CorrelationError::Runs(1)
    );
    assert!(check_runs(MIN_RUNS).is_ok() && check_runs(MAX_RUNS).is_ok());
    assert_eq!(
        check_runs(MAX_RUNS + 1).unwrap_err().to_string(),
        "monte carlo: 1001 runs is not allowed; use 2 to 1000"
    );
}

#[test]
fn methods_by_name_run_their_estimator() {
    crate::catalogue::check_round_trip::<CorrelationMethod>();
    let rec = simulate(&array(1200.0, 3).validate().unwrap());
    assert_eq!(CorrelationMethod::Paper.estimate(&rec), paper_method(&rec));
    assert_eq!(CorrelationMethod::Allan.estimate(&rec), allan_method(&rec));
}

/// z-scores (ρ̂ − ρ)/se of every pair over `seeds` records of `array`, with each pair's
/// estimates, for `estimate` (which returns ρ̂ and se).
fn z_scores(
    duration_s: f64,
    seeds: u64,
    estimate: impl Fn(&Record) -> Estimate,
) -> (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let (mut z, mut values, mut errors) = (Vec::new(), vec![Vec::new(); 3], vec![Vec::new(); 3]);
    for seed in 0..seeds {
        let rec = simulate(&array(duration_s, 500 + seed).validate().unwrap());
        let e = estimate(&rec);
        let se = e.std_err.as_ref().expect("a standard error");
        let mut k = 0;
        for i in 0..3 {
            for j in 0..i {
                let rho = e.rho(i, j).expect("a valid estimate");
                z.push((rho - RHO[i][j]) / se[i][j]);
                values[k].push(rho);
                errors[k].push(se[i][j]);
                k += 1;
            }
        }
    }
    (z, values, errors)
}

/// Pairs whose 95 % interval holds the truth, over `seeds` records.
fn covered_by_intervals(
    duration_s: f64,
    seeds: u64,
    estimate: impl Fn(&Record) -> Estimate,
) -> usize {
    let mut covered = 0;
    for seed in 0..seeds {
        let rec = simulate(&array(duration_s, 500 + seed).validate().unwrap());
        let e = estimate(&rec);
        let iv = e.interval95.as_ref().expect("intervals");
        for i in 0..3 {
            for j in 0..i {
                covered += usize::from(iv[i][j][0] <= RHO[i][j] && RHO[i][j] <= iv[i][j][1]);
            }
        }
    }
    covered
}

fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt()
}

/// The Allan covariance's analytic errors: over 40 seeds × 3 pairs, the 95 % intervals
/// ρ̂ ± 1.96 se cover the truth in at least 90 % of cases (a calibrated se covers 95 %;
/// fewer than 108 of 120 has probability below 1 % then), and each pair's mean se is
/// within 0.7–1.4 of the spread of its estimates over the seeds.
#[test]
fn allan_method_standard_errors_cover_the_truth() {
    let (z, values, errors) = z_scores(3600.0, 40, |r| allan_method(r).unwrap());
    let covered = z.iter().filter(|z| z.abs() < 1.96).count();
    assert!(covered >= 108, "{covered} of {} covered", z.len());
    for (v, e) in values.iter().zip(&errors) {
        let ratio = e.iter().sum::<f64>() / e.len() as f64 / sd(v);
        assert!((0.7..1.4).contains(&ratio), "mean se / spread = {ratio}");
    }
}

/// The paper method's bootstrap intervals (Fisher's z), over 24 seeds × 3 pairs with 30
/// bootstrap runs each: they cover the truth in at least 90 % of cases (65 of 72; calibrated
/// intervals cover 68.4 on average, and fewer than 65 has probability about 3 %). Plain
/// ρ̂ ± 1.96 se covered 64 here: the estimates are bounded and far from normal.
#[test]
fn paper_method_bootstrap_errors_cover_the_truth() {
    let terms = [(0.2, Some(600.0)); 3];
    let covered = covered_by_intervals(3600.0, 24, |r| {
        let plan = paper_method_plan(r.len(), r.period_s());
        let mut e = paper_method_with(r, &plan).unwrap();
        bootstrap_paper_method(r, &mut e, &terms, &plan, 30, 9000).unwrap();
        e
    });
    assert!(covered >= 65, "{covered} of 72 covered");
}

#[test]
fn an_estimate_outside_the_unit_interval_is_invalid_and_the_nearest_definite_matrix_is_offered() {
    let rho = vec![
        vec![1.0, 1.3, 0.2],
        vec![1.3, 1.0, -0.4],
        vec![0.2, -0.4, 1.0],
    ];
    let e = Estimate::from_raw(rho, None, String::new(), None, None);
    assert_eq!(e.rho(1, 0), None);
    assert_eq!(e.rho(2, 0), Some(0.2));
    assert_eq!(e.invalid.len(), 1);
    assert!(
        e.invalid[0].reason.contains("not a correlation"),
        "{}",
        e.invalid[0].reason
    );
    assert!(!e.positive_definite);
    // Offered beside the estimate and simulated from, but no model's.
    let nearest = e.nearest_positive_definite.as_ref().unwrap();
    assert!(DMatrix::from_fn(3, 3, |i, j| nearest[i][j])
        .cholesky()
        .is_some());
    assert_eq!(&e.for_simulation(), nearest);
    let (m, note) = e.for_model();
    assert_eq!(m, identity(3));
    let note = note.unwrap();
    assert!(
        note.contains("1 entry is outside [−1, 1]") && note.contains("independent"),
        "{note}"
    );
    // A valid definite estimate is used as it is.
    let ok = Estimate::from_raw(
        vec![vec![1.0, 0.3], vec![0.3, 1.0]],
        None,
        String::new(),
        None,
        None,
    );
    assert!(ok.positive_definite && ok.for_model().1.is_none());
    assert_eq!(ok.for_model().0, vec![vec![1.0, 0.3], vec![0.3, 1.0]]);
}

#[test]
fn a_record_without_resolvable_rrw_is_not_resolved() {
    // Two minutes of three gyros with a weak RRW: the Allan covariance cannot tell Q from 0.
    let mut c = array(120.0, 4);
    c.rrw_deg_h_rt_h = PerGyro::Shared(30.0);
    let rec = simulate(&c.validate().unwrap());
    match allan_method(&rec) {
        Ok(e) => {
            assert!(!e.resolved, "{e:?}");
            assert!(e.unresolved_reason.unwrap().contains("no resolvable RRW"));
        }
        Err(CorrelationError::NoRrw { .. }) => {}
        Err(other) => panic!("{other}"),
    }
    let e = allan_method(&simulate(&array(3600.0, 4).validate().unwrap())).unwrap();
    assert!(e.resolved, "{:?}", e.unresolved_reason);
}

/// The verdict follows the channels' own analyses: an hour of three RRW-rich gyros keeps its
/// resolved estimate; the same estimate judged by channels that are white noise alone (no
/// RRW for identify to find) is not resolved, and the reason names the channel and quotes
/// identify's own words for its RRW.
#[test]
fn a_correlation_is_resolved_only_where_each_channel_resolves_its_rrw() {
    use crate::analysis::allan::TauGrid;
    use crate::analysis::summary::summarize;
    let rec = simulate(&array(3600.0, 4).validate().unwrap());
    let plan = paper_method_plan(rec.len(), rec.period_s());
    let summaries = |r: &Record| -> Vec<_> {
        r.series()
            .map(|(_, y)| summarize(y, &TauGrid::Octave, &plan).unwrap())
            .collect()
    };
    let mut est = allan_method_with(&rec, &plan).unwrap();
    assert!(est.resolved, "{:?}", est.unresolved_reason);
    require_channel_rrw(&mut est, rec.names(), &summaries(&rec));
    assert!(est.resolved, "{:?}", est.unresolved_reason);

    let mut white = array(3600.0, 5);
    white.rrw_deg_h_rt_h = PerGyro::Shared(0.0);
    let white = simulate(&white.validate().unwrap());
    let judged = summaries(&white);
    assert!(judged[0].best.get(Term::RateRandomWalk).is_none());
    require_channel_rrw(&mut est, rec.names(), &judged);
    assert!(!est.resolved);
    let why = est.unresolved_reason.unwrap();
    assert!(
        why.starts_with("gyro_1's own noise analysis resolves no RRW (rate random walk: "),
        "{why}"
    );
}

#[test]
fn correlate_bootstraps_the_paper_method_and_answers_no_drift_with_the_reason() {
    let rec = simulate(&array(3600.0, 9).validate().unwrap());
    let c = correlate(&rec, CorrelationMethod::Paper, 8).unwrap();
    assert_eq!(
        (c.method, c.names.as_slice()),
        (CorrelationMethod::Paper, rec.names())
    );
    let Estimated::Estimate(e) = &c.estimate else {
        panic!("{:?}", c.estimate)
    };
    assert!(
        e.std_err_basis.contains("over 8 records"),
        "{}",
        e.std_err_basis
    );
    assert_eq!(
        correlate(&rec, CorrelationMethod::Paper, 7).unwrap_err(),
        CorrelationError::BootstrapRuns(7)
    );
    // White noise alone: no RRW for the Allan covariance to correlate.
    let mut white = array(600.0, 2);
    white.rrw_deg_h_rt_h = PerGyro::Shared(0.0);
    let rec = simulate(&white.validate().unwrap());
    let c = correlate(&rec, CorrelationMethod::Allan, 8).unwrap();
    assert!(
        matches!(&c.estimate, Estimated::Failed(why) if why.contains("no positive RRW")),
        "{:?}",
        c.estimate
    );
}

fn identity(n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
        .collect()
}

/// The constant-ρ matrix has the eigenvalues 1 + (N − 1)ρ and 1 − ρ (docs/model.md §2): for
/// N = 3 and ρ = −0.6 every entry is a correlation but one eigenvalue is −0.2. Such an
/// estimate feeds no model: its drifts are taken as independent, so the optimal weights are
/// the closed form c_i = K_i⁻² / Σ_j K_j⁻² with D_vg = 1 / Σ_j K_j⁻² (§4 with a diagonal Q_b),
/// all inside [0, 1].
#[test]
fn a_matrix_with_a_negative_eigenvalue_feeds_no_model() {
    let rho = vec![
        vec![1.0, -0.6, -0.6],
        vec![-0.6, 1.0, -0.6],
        vec![-0.6, -0.6, 1.0],
    ];
    let e = Estimate::from_raw(rho, None, String::new(), None, None);
    assert!(e.invalid.is_empty() && e.resolved);
    assert!(!e.positive_definite && !e.usable_for_model());
    assert!(
        (e.smallest_eigenvalue + 0.2).abs() < 1e-12,
        "{}",
        e.smallest_eigenvalue
    );
    let (m, note) = e.for_model();
    assert_eq!(m, identity(3));
    let note = note.unwrap();
    assert!(
        note.contains("smallest eigenvalue -0.200") && note.contains("independent"),
        "{note}"
    );
    let k = [1.0, 2.0, 4.0];
    let qb = DMatrix::from_fn(3, 3, |i, j| k[i] * k[j] * m[i][j]);
    let c = crate::fusion::theory::optimal_weights(&qb).unwrap();
    let sum: f64 = k.iter().map(|k| k.powi(-2)).sum();
    for (ci, ki) in c.iter().zip(k) {
        assert!((ci - ki.powi(-2) / sum).abs() < 1e-12, "{c:?}");
    }
    let d = crate::fusion::theory::reduction_factors(&qb).unwrap().d_vg;
    assert!((d - 1.0 / sum).abs() < 1e-12, "{d}");
}

/// An estimate that is definite but not resolved (a channel resolves no RRW) feeds no model
/// either, and the reason says why.
#[test]
fn an_unresolved_estimate_feeds_no_model() {
    let mut e = Estimate::from_raw(
        vec![vec![1.0, 0.3], vec![0.3, 1.0]],
        None,
        String::new(),
        None,
        None,
    );
    assert!(e.usable_for_model());
    e.resolved = false;
    e.unresolved_reason = Some("gyro_2's own noise analysis resolves no RRW".into());
    let (m, note) = e.for_model();
    assert_eq!(m, identity(2));
    let note = note.unwrap();
    assert!(note.contains("not resolved (gyro_2's own"), "{note}");
}
