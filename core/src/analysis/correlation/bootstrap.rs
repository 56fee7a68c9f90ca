//! Standard errors of the paper's method by a parametric bootstrap on the identified model.

use crate::analysis::identify::FitPlan;
use crate::model::config::{ArrayConfig, Correlation, PerGyro};
use crate::record::Record;
use crate::sim::simulate;

use super::*;

/// Estimates are kept within ±this before Fisher's z.
const FISHER_LIMIT: f64 = 0.999;

/// Bootstrap runs that must give an estimate of a pair for its standard error to be reported.
pub const MIN_BOOTSTRAP_RUNS: usize = 8;

/// Most values a run analysis simulates for the paper method's bootstrap.
pub const BOOTSTRAP_BUDGET_VALUES: usize = 3_000_000;
/// Bootstrap runs at most.
pub const BOOTSTRAP_RUNS: usize = 30;

/// Bootstrap runs for a record of `values` values (channels × samples) within
/// [`BOOTSTRAP_BUDGET_VALUES`]: up to [`BOOTSTRAP_RUNS`], `None` below 8.
pub fn bootstrap_runs_within_budget(values: usize) -> Option<usize> {
    let runs = (BOOTSTRAP_BUDGET_VALUES / values.max(1)).min(BOOTSTRAP_RUNS);
    (runs >= MIN_BOOTSTRAP_RUNS).then_some(runs)
}

/// Standard errors of the paper method's estimate `est` of `record` by a parametric
/// bootstrap: `runs` records of the same length and rate simulated (seeds `seed`,
/// `seed + 1`, …, on every core: [`crate::par`]) from the identified model — each channel's ARW and RRW (`terms`, °/√h and
/// °/h/√h) and `est`'s correlation (the nearest positive definite one if it is not) — and
/// estimated again; the standard error of ρ_ij is the spread of those estimates. Sets
/// `est.std_err` and `est.std_err_basis`, and `est.resolved` false when `terms` has no RRW for
/// a channel.
///
/// # Errors
/// The model cannot be built (a non-positive term), or `runs` is below 8.
pub fn bootstrap_paper_method(
    record: &Record,
    est: &mut Estimate,
    terms: &[(f64, Option<f64>)],
    plan: &FitPlan,
    runs: usize,
    seed: u64,
) -> Result<(), CorrelationError> {
    let n = record.gyros();
    if runs < MIN_BOOTSTRAP_RUNS {
        return Err(CorrelationError::BootstrapRuns(runs));
    }
    let Some(rrw) = terms.iter().map(|t| t.1).collect::<Option<Vec<f64>>>() else {
        let i = terms.iter().position(|t| t.1.is_none()).unwrap_or(0);
        est.resolved = false;
        est.unresolved_reason = Some(format!(
            "the RRW of channel {} is not resolved by its Allan analysis: the record holds no resolvable drift to correlate",
            i + 1
        ));
        est.std_err = None;
        est.std_err_basis = "not computed: there is no model of the drift to simulate".into();
        return Ok(());
    };
    let rho = est.for_simulation();
    // Every other key at its default (no other noise terms, zero input).
    let mut config = ArrayConfig::from_json(&format!(
        r#"{{"sample_rate_hz": {}, "duration_s": {}, "gyros": {n}}}"#,
        record.sample_rate_hz(),
        record.len() as f64 / record.sample_rate_hz()
    ))
    .map_err(CorrelationError::Model)?;
    config.arw_deg_rt_h = PerGyro::Each(terms.iter().map(|t| t.0).collect());
    config.rrw_deg_h_rt_h = PerGyro::Each(rrw);
    config.rrw_correlation = Correlation::Matrix(rho);
    // Replica k has its own seed, so the replicas run on every core and are taken in order.
    let replicas = crate::par::map_indexed(runs, |k| -> Result<_, CorrelationError> {
        let mut cfg = config.clone();
        cfg.seed = seed.wrapping_add(k as u64);
        let model =
            crate::model::ArrayModel::new(&cfg, usize::MAX).map_err(CorrelationError::Model)?;
        // A replica has the record's gaps, so its windows (and the plan) are the record's.
        let replica = simulate(&model)
            .with_gaps(record.gaps().to_vec())
            .map_err(CorrelationError::Record)?;
        Ok(paper_method_with(&replica, plan).ok())
    });
    let mut estimates = Vec::with_capacity(runs);
    for replica in replicas {
        if let Some(e) = replica? {
            estimates.push(e.rrw_correlation);
        }
    }
    let mut se = vec![vec![0.0; n]; n];
    let mut interval = vec![vec![[1.0, 1.0]; n]; n];
    let mut missing = false;
    let sd = |v: &[f64]| {
        let k = v.len() as f64;
        let m = v.iter().sum::<f64>() / k;
        libm::sqrt(v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0))
    };
    // Fisher's z with the estimates kept off ±1, where atanh diverges.
    let z = |r: f64| libm::atanh(r.clamp(-FISHER_LIMIT, FISHER_LIMIT));
    for i in 0..n {
        for j in 0..i {
            let v: Vec<f64> = estimates.iter().filter_map(|e| e[i][j]).collect();
            let (s, iv) = match est.rho(i, j) {
                Some(r) if v.len() >= MIN_BOOTSTRAP_RUNS => {
                    let zs: Vec<f64> = v.iter().map(|&x| z(x)).collect();
                    let sz = sd(&zs);
                    let (lo, hi) = (z(r) - Z95 * sz, z(r) + Z95 * sz);
                    (sd(&v), [libm::tanh(lo), libm::tanh(hi)])
                }
                _ => {
                    missing = true;
                    (f64::NAN, [f64::NAN, f64::NAN])
                }
            };
            se[i][j] = s;
            se[j][i] = s;
            interval[i][j] = iv;
            interval[j][i] = iv;
        }
    }
    est.interval95 = Some(interval);
    est.std_err_basis = format!(
        "parametric bootstrap: the spread of the estimate over {} records simulated from the identified model{}",
        estimates.len(),
        if missing { " (pairs with too few estimates have none)" } else { "" }
    );
    est.std_err = Some(se);
    Ok(())
}
