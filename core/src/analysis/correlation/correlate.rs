//! One method's RRW correlation of a record, assembled once for `gyroarray correlate` and the
//! run analysis alike ([`estimate_rrw`]): the estimate, the paper method's bootstrap errors
//! and the verdict on the RRW from each channel's own noise analysis.

use crate::analysis::allan::TauGrid;
use crate::analysis::identify::{FitPlan, Term};
use crate::analysis::measure;
use crate::analysis::summary::{summarize, ChannelSummary};

use super::*;

/// One method's RRW correlation of a record.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Correlated {
    /// The method.
    pub(crate) method: CorrelationMethod,
    /// The channels, in the matrix's order.
    pub(crate) names: Vec<String>,
    /// The estimate, or why the record gives none (a channel with no drift to correlate).
    #[serde(flatten)]
    pub estimate: Estimated<Estimate>,
}

/// How many replicas the paper method's bootstrap simulates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BootstrapRuns {
    /// This many (`gyroarray correlate`).
    Exactly(usize),
    /// As many as [`bootstrap_runs_within_budget`] allows for the record (the run analysis);
    /// none, and the estimate says why, above the budget.
    WithinBudget,
}

/// The bootstrap's first seed (its replicas take this seed, the next, …): one choice, so a
/// record gets the same errors wherever it is estimated.
pub(crate) const BOOTSTRAP_SEED: u64 = 1;

/// The RRW correlation of `record` by `method`, the paper method's errors from
/// `bootstrap_runs` replicas (seeds [`BOOTSTRAP_SEED`], …), checked by [`require_channel_rrw`]:
/// [`estimate_rrw`] on each channel's noise analysis over the whole τ range.
///
/// # Errors
/// Fewer than 8 bootstrap runs, or a refusal other than no drift (too few channels).
pub fn correlate(
    record: &Record,
    method: CorrelationMethod,
    bootstrap_runs: usize,
) -> Result<Correlated, CorrelationError> {
    if method == CorrelationMethod::Paper && bootstrap_runs < MIN_BOOTSTRAP_RUNS {
        return Err(CorrelationError::BootstrapRuns(bootstrap_runs));
    }
    let plan = measure::plan_of(record);
    let summaries = crate::par::map_indexed(record.gyros(), |i| {
        summarize(record.channel(i), &TauGrid::Octave, &plan)
            .map_err(|e| format!("{}: {e}", record.names()[i]))
    })
    .into_iter()
    .collect::<Result<Vec<_>, String>>();
    let estimate = estimate_rrw(
        record,
        method,
        summaries
            .as_ref()
            .map(|all| all.iter().collect())
            .map_err(String::as_str),
        &plan,
        BootstrapRuns::Exactly(bootstrap_runs),
    );
    let estimate = match estimate {
        Ok(e) => Estimated::Estimate(e),
        // No drift to correlate is an answer about the record, not bad input.
        Err(e @ (CorrelationError::NoRrw { .. } | CorrelationError::NoDrift { .. })) => {
            Estimated::Failed(e.to_string())
        }
        Err(e) => return Err(e),
    };
    Ok(Correlated {
        method,
        names: record.names().to_vec(),
        estimate,
    })
}

/// The RRW correlation of `record` by `method` on the fit `plan` of its octave curves
/// ([`measure::plan_of`]), with each channel's noise analysis `summaries` (in the record's
/// order; or why there are none): the paper method on their Allan curves with its bootstrap
/// errors from `runs` replicas (seeds [`BOOTSTRAP_SEED`], …) on their ARW and RRW, and
/// [`require_channel_rrw`] on their RRW. `gyroarray correlate` and the run analysis both
/// come here, so on one record they agree.
///
/// # Errors
/// As [`paper_method`] or [`allan_method`].
pub(crate) fn estimate_rrw(
    record: &Record,
    method: CorrelationMethod,
    summaries: Result<Vec<&ChannelSummary>, &str>,
    plan: &FitPlan,
    runs: BootstrapRuns,
) -> Result<Estimate, CorrelationError> {
    let mut e = match (method, &summaries) {
        (CorrelationMethod::Allan, _) => allan_method_with(record, plan)?,
        (CorrelationMethod::Paper, Ok(all)) => {
            let curves: Vec<_> = all.iter().map(|s| &s.allan).collect();
            paper_method_on(record, &curves, plan)?
        }
        (CorrelationMethod::Paper, Err(_)) => paper_method_with(record, plan)?,
    };
    if method == CorrelationMethod::Paper {
        match (&summaries, runs) {
            (Err(why), _) => e.std_err_basis = format!("not computed: {why}"),
            (Ok(all), BootstrapRuns::Exactly(n)) => {
                bootstrap_with(record, &mut e, all.iter().copied(), plan, n, BOOTSTRAP_SEED)
            }
            (Ok(all), BootstrapRuns::WithinBudget) => {
                match bootstrap_runs_within_budget(record.gyros() * record.len()) {
                    Some(n) => {
                        bootstrap_with(record, &mut e, all.iter().copied(), plan, n, BOOTSTRAP_SEED)
                    }
                    None => {
                        e.std_err_basis = format!(
                            "not computed in this analysis: its bootstrap would simulate more than {} values",
                            crate::format::number(BOOTSTRAP_BUDGET_VALUES as f64, 2)
                        )
                    }
                }
            }
        }
    }
    if let Ok(all) = &summaries {
        require_channel_rrw(&mut e, record.names(), all.iter().copied());
    }
    Ok(e)
}

/// [`bootstrap_paper_method`] of `est` on each channel's identified ARW and RRW (`summaries`,
/// in the record's order); where it cannot run, `est.std_err_basis` says why.
fn bootstrap_with<'a>(
    record: &Record,
    est: &mut Estimate,
    summaries: impl IntoIterator<Item = &'a ChannelSummary>,
    plan: &FitPlan,
    runs: usize,
    seed: u64,
) {
    let terms = record
        .names()
        .iter()
        .zip(summaries)
        .map(|(name, s)| {
            let arw = s.best.get(Term::AngleRandomWalk).ok_or_else(|| {
                format!("{name}'s ARW is not resolved, so the bootstrap has no model to simulate")
            })?;
            let rrw = s.best.get(Term::RateRandomWalk).map(|r| r.value);
            Ok((arw.value, rrw))
        })
        .collect::<Result<Vec<_>, String>>();
    let done = terms.and_then(|terms| {
        bootstrap_paper_method(record, est, &terms, plan, runs, seed).map_err(|e| e.to_string())
    });
    if let Err(why) = done {
        est.std_err_basis = format!("not computed: {why}");
    }
}
