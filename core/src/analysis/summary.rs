//! One channel's analysis in the paper's terms: its Allan curve, its identified noise terms,
//! and the "bias drift" the paper tabulates (the Allan minimum, °/h).

use crate::record::Series;
use serde::Serialize;

use crate::analysis::allan::{oadev, AllanCurve, AllanError, TauGrid};
use crate::analysis::identify::{
    identify_in, Estimate, FitPlan, Identification, IdentifyError, NoiseTerms, TauRange,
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
            (Some(a), Some(b)) => format!(
                "fit over τ = {a} to {b} s ({} points): {}",
                tau.len(),
                self.noise.verdict()
            ),
            _ => self.noise.verdict(),
        }
    }
}

fn prefer(fit: Option<Estimate>, readout: Option<Estimate>) -> Option<Estimate> {
    fit.or(readout)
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
pub fn summarize(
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
pub fn summarize_in(
    y: Series<'_>,
    grid: &TauGrid,
    plan: &FitPlan,
    range: TauRange,
) -> Result<ChannelSummary, SummaryError> {
    let allan = oadev(y, grid).map_err(SummaryError::Allan)?;
    let noise = identify_in(&allan, plan, range).map_err(SummaryError::Identify)?;
    let (f, r) = (&noise.fit, &noise.readout);
    let mut best = NoiseTerms {
        quantization_deg: prefer(f.quantization_deg, r.quantization_deg),
        arw_deg_rt_h: prefer(f.arw_deg_rt_h, r.arw_deg_rt_h),
        bias_instability_deg_h: f.bias_instability_deg_h,
        rrw_deg_h_rt_h: prefer(f.rrw_deg_h_rt_h, r.rrw_deg_h_rt_h),
        rate_ramp_deg_h2: prefer(f.rate_ramp_deg_h2, r.rate_ramp_deg_h2),
        gauss_markov_sigma_deg_h: f.gauss_markov_sigma_deg_h,
        gauss_markov_time_s: f.gauss_markov_time_s,
        unresolved: Vec::new(),
        gauss_markov_unresolved: f.gauss_markov_unresolved,
    };
    // Why each term left out is missing: the fit's reason.
    best.unresolved = f
        .unresolved
        .iter()
        .filter(|u| best.get(u.term).is_none())
        .cloned()
        .collect();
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
