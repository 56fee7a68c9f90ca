//! One method's RRW correlation of a record (`gyroarray correlate`), with each channel's own
//! noise analysis as the bootstrap's model and the verdict on the RRW.

use crate::analysis::allan::TauGrid;
use crate::analysis::identify::{FitPlan, Term};
use crate::analysis::summary::{summarize, ChannelSummary};

use super::*;

/// One method's RRW correlation of a record.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Correlated {
    /// The method.
    pub method: CorrelationMethod,
    /// The channels, in the matrix's order.
    pub names: Vec<String>,
    /// The estimate, or why the record gives none (a channel with no drift to correlate).
    #[serde(flatten)]
    pub estimate: Estimated<Estimate>,
}

/// The RRW correlation of `record` by `method`, the paper method's errors from
/// `bootstrap_runs` replicas (seeds 1, 2, …), checked by [`require_channel_rrw`].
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
    let plan = paper_method_plan(record.len(), record.period_s());
    let summaries = record
        .series()
        .map(|(name, y)| summarize(y, &TauGrid::Octave, &plan).map_err(|e| format!("{name}: {e}")))
        .collect::<Result<Vec<_>, String>>();
    let estimate = match method {
        CorrelationMethod::Allan => allan_method_with(record, &plan),
        CorrelationMethod::Paper => paper_method_with(record, &plan).map(|mut e| {
            match &summaries {
                Ok(all) => bootstrap_with(record, &mut e, all, &plan, bootstrap_runs, 1),
                Err(why) => e.std_err_basis = format!("not computed: {why}"),
            }
            e
        }),
    };
    let estimate = match estimate {
        Ok(mut e) => {
            if let Ok(all) = &summaries {
                require_channel_rrw(&mut e, record.names(), all);
            }
            Estimated::Estimate(e)
        }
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

/// [`bootstrap_paper_method`] of `est` on each channel's identified ARW and RRW (`summaries`,
/// in the record's order); where it cannot run, `est.std_err_basis` says why.
pub(crate) fn bootstrap_with<'a>(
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
