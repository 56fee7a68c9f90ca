//! One channel's analysis in the paper's terms: its Allan curve, its identified noise terms,
//! and the "bias drift" the paper tabulates (the Allan minimum, °/h).

use crate::record::{OwnedSeries, Series};
use serde::Serialize;

use crate::analysis::allan::{
    allan_curve_owned, oadev, AllanCurve, AllanError, AllanOptions, Estimator, TauGrid,
};
use crate::analysis::identify::{
    identify_in, FitPlan, Identification, IdentifyError, NoiseTerms, TauRange, Term,
};
use crate::units;

/// Why a channel could not be summarized.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SummaryError {
    /// The Allan deviation could not be computed.
    #[error(transparent)]
    Allan(#[from] AllanError),
    /// The noise terms could not be identified.
    #[error(transparent)]
    Identify(#[from] IdentifyError),
}

/// The paper's read-outs and the fit, with the preferred value of each term.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ChannelSummary {
    /// Overlapping Allan deviation (°/s).
    pub allan: AllanCurve,
    /// Both identifications.
    pub noise: Identification,
    /// Preferred estimates: the fit where it resolves a term, else the paper's read-out;
    /// bias instability from the fit only, because the read-out B = σ_min/0.664 is the
    /// bias drift rescaled whether or not the curve has a flat floor (it stays in `noise`).
    pub best: NoiseTerms,
    /// The paper's "bias drift": the Allan minimum in °/h, and its τ (s).
    pub bias_drift_deg_h: f64,
    /// τ of the Allan minimum (s).
    pub bias_drift_tau_s: f64,
}

impl ChannelSummary {
    /// The fit's τ range and its verdict in words ([`Identification::verdict`]): "fit over
    /// τ = a to b s (n points): …", as `gyroarray identify` prints it and the run's notes
    /// carry it.
    pub fn fit_statement(&self) -> String {
        let tau = &self.noise.model.tau_s;
        match (tau.first(), tau.last()) {
            (Some(&a), Some(&b)) => format!(
                "fit over τ = {} to {} s ({} points): {}",
                crate::format::sig(a, 3),
                crate::format::sig(b, 3),
                tau.len(),
                self.noise.verdict()
            ),
            _ => self.noise.verdict(),
        }
    }
}

/// Allan deviation of `y` on `grid`, its noise terms and its minimum. `plan` is for series
/// like `y` ([`FitPlan::for_record`] of its length, period and `grid`), so the channels of one
/// record share it.
///
/// # Errors
/// The Allan deviation or the identification refused the channel ([`SummaryError`]).
///
/// # Panics
/// If `plan` does not serve the channel's Allan curve (see
/// [`crate::analysis::identify::fit`]).
pub(crate) fn summarize(
    y: Series<'_>,
    grid: &TauGrid,
    plan: &FitPlan,
) -> Result<ChannelSummary, SummaryError> {
    summarize_in(y, grid, plan, TauRange::default())
}

/// [`summarize`] with the fit over the τ of `range` ([`identify_in`]).
///
/// # Errors
/// As [`summarize`]; a range with fewer than 3 curve points.
///
/// # Panics
/// As [`summarize`].
pub(crate) fn summarize_in(
    y: Series<'_>,
    grid: &TauGrid,
    plan: &FitPlan,
    range: TauRange,
) -> Result<ChannelSummary, SummaryError> {
    summary_of(oadev(y, grid)?, plan, range)
}

/// [`summarize_in`] of a series given up: its Allan curve is summed in place.
pub(crate) fn summarize_owned(
    y: OwnedSeries,
    grid: &TauGrid,
    plan: &FitPlan,
    range: TauRange,
) -> Result<ChannelSummary, SummaryError> {
    let options = AllanOptions::default();
    summary_of(
        allan_curve_owned(Estimator::Overlapping, y, grid, &options)?,
        plan,
        range,
    )
}

fn summary_of(
    allan: AllanCurve,
    plan: &FitPlan,
    range: TauRange,
) -> Result<ChannelSummary, SummaryError> {
    let noise = identify_in(&allan, plan, range).map_err(SummaryError::Identify)?;
    // Each term the fit leaves out keeps the fit's reason, unless the read-out resolves it.
    let mut best = noise.fit.clone();
    for term in Term::ALL
        .into_iter()
        .filter(|&t| t != Term::BiasInstability)
    {
        if let (None, Some(e)) = (best.get(term), noise.readout.get(term)) {
            best.set(term, Ok(*e));
        }
    }
    let (k, min) = allan
        .adev
        .iter()
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |acc, (i, &v)| if v < acc.1 { (i, v) } else { acc },
        );
    Ok(ChannelSummary {
        bias_drift_deg_h: units::bias_from_internal(min),
        bias_drift_tau_s: allan.tau_s[k],
        allan,
        noise,
        best,
    })
}
