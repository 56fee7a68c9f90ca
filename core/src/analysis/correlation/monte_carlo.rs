//! Both methods over many seeds of a known array: each estimate's mean and spread.

use crate::model::config::ArrayConfig;
use crate::sim::simulate;
use serde::Serialize;

use super::*;

/// Mean and sample standard deviation of each ρ_ij over the runs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Spread {
    /// Mean of ρ_ij.
    pub(crate) mean: Vec<Vec<f64>>,
    /// Sample standard deviation of ρ_ij (n − 1 in the denominator).
    pub(crate) std: Vec<Vec<f64>>,
    /// Runs that gave an estimate (a run can fail, e.g. when no drift is resolved).
    pub(crate) runs: usize,
}

/// Both methods over many seeds of one array.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MonteCarlo {
    /// The RRW correlation the array was simulated with.
    pub(crate) truth: Vec<Vec<f64>>,
    /// The paper's method.
    pub(crate) paper: Spread,
    /// The Allan-covariance method.
    pub(crate) allan: Spread,
}

/// Mean and spread of each entry over the estimates where it is a correlation.
fn spread(estimates: &[Vec<Vec<Option<f64>>>], n: usize) -> Spread {
    let mut mean = vec![vec![f64::NAN; n]; n];
    let mut std = vec![vec![f64::NAN; n]; n];
    for i in 0..n {
        for j in 0..n {
            let v: Vec<f64> = estimates.iter().filter_map(|e| e[i][j]).collect();
            if v.is_empty() {
                continue;
            }
            let k = v.len() as f64;
            let m = v.iter().sum::<f64>() / k;
            let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (k - 1.0).max(1.0);
            mean[i][j] = m;
            std[i][j] = libm::sqrt(var);
        }
    }
    Spread {
        mean,
        std,
        runs: estimates.len(),
    }
}

/// Whether [`monte_carlo`] accepts `runs`: [`MIN_RUNS`] to [`MAX_RUNS`].
///
/// # Errors
/// [`CorrelationError::Runs`] outside that range.
pub fn check_runs(runs: usize) -> Result<(), CorrelationError> {
    if (MIN_RUNS..=MAX_RUNS).contains(&runs) {
        Ok(())
    } else {
        Err(CorrelationError::Runs(runs))
    }
}

/// Simulates `config` with seeds `config.seed`, `config.seed + 1`, … for `runs` records and
/// estimates the RRW correlation with both methods each time (the runs on every core:
/// [`crate::par`]).
///
/// # Errors
/// A run count outside [`MIN_RUNS`]..=[`MAX_RUNS`] ([`check_runs`]), an invalid config.
pub fn monte_carlo(config: &ArrayConfig, runs: usize) -> Result<MonteCarlo, CorrelationError> {
    check_runs(runs)?;
    let model = config.validate().map_err(CorrelationError::Model)?;
    // Every run has the same length and period, so one plan serves them all.
    let plan = paper_method_plan(model.samples(), model.period_s());
    let n = check(&vec![Vec::new(); model.gyros()])?;
    let truth = (0..n)
        .map(|i| (0..n).map(|j| model.rrw_correlation()[(i, j)]).collect())
        .collect();
    // Run k has its own seed, so the runs go on every core and are taken in order.
    let estimates = crate::par::map_indexed(runs, |k| -> Result<_, CorrelationError> {
        let mut cfg = config.clone();
        cfg.seed = config.seed.wrapping_add(k as u64);
        let m = cfg.validate().map_err(CorrelationError::Model)?;
        let rec = simulate(&m);
        Ok((paper_method_with(&rec, &plan).ok(), allan_method(&rec).ok()))
    });
    let (mut paper, mut allan) = (Vec::new(), Vec::new());
    for run in estimates {
        let (p, a) = run?;
        paper.extend(p.map(|e| e.rrw_correlation));
        allan.extend(a.map(|e| e.rrw_correlation));
    }
    Ok(MonteCarlo {
        truth,
        paper: spread(&paper, n),
        allan: spread(&allan, n),
    })
}
