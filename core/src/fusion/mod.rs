//! Fusing the array into one virtual gyro: the Kalman filter of eqs (3)–(10) ([`kf`]), the
//! three combiners over a record ([`combine`]), the filter's frequency response ([`freq`])
//! and the theory of Section 4 ([`theory`]).
//!
//! This module turns a validated array model into its fusion filter and summarises it: the
//! steady-state gain, the iteration count, the bandwidth, the weights of the optimal
//! combination and the theory's drift figures. The CLI's `gain` and `fuse` and the page use
//! it, so they report the same numbers.

pub mod combine;
pub mod freq;
pub mod kf;
pub mod theory;

use nalgebra::DMatrix;
use serde::Serialize;

use crate::catalogue::catalogue;
use crate::model::ArrayModel;
use crate::record::Record;
use crate::units;
use combine::{CombineError, Combiner};
use freq::FreqError;
use kf::{FusionFilter, KfError, SteadyStateMethod, SteadyStateOptions};
use theory::TheoryError;

/// Why a model could not be fused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FusionError {
    /// A noise term the filter needs is zero for some gyro.
    #[error(
        "{field}: gyro {gyro} has 0; the fusion filter models every gyro with white noise (ARW) and a random-walk bias (RRW), so both must be positive"
    )]
    MissingTerm {
        /// The config key.
        field: &'static str,
        /// 1-based gyro.
        gyro: usize,
    },
    /// The filter refused its inputs.
    #[error("filter: {0}")]
    Kf(#[from] KfError),
    /// The frequency response could not be computed.
    #[error("frequency response: {0}")]
    Freq(#[from] FreqError),
    /// The theory could not be evaluated.
    #[error("theory: {0}")]
    Theory(#[from] TheoryError),
    /// A combiner refused the record.
    #[error("combiner: {0}")]
    Combine(#[from] CombineError),
}

/// The filter of eqs (3)–(10) for `model`: Q_b and R from its RRW and ARW covariances, q_ω
/// from its filter section, x̂₀ = 0 and P₀ = 0.
pub(crate) fn filter_for(model: &ArrayModel) -> Result<FusionFilter, FusionError> {
    for (field, values) in [
        ("arw_deg_rt_h", model.arw()),
        ("rrw_deg_h_rt_h", model.rrw()),
    ] {
        if let Some(i) = values.iter().position(|&v| v <= 0.0) {
            return Err(FusionError::MissingTerm { field, gyro: i + 1 });
        }
    }
    Ok(FusionFilter::new(
        model.rrw_covariance(),
        model.arw_covariance(),
        model.q_omega(),
        model.period_s(),
    )?)
}

catalogue! {
    /// The ways to fuse a record into one virtual gyro, by name: the Kalman virtual gyro with
    /// its steady-state gain (eq 10, from the doubling solver) or the time-varying K_k (eqs
    /// 7–10), the optimal linear combination c = Q_b⁻¹1/(1ᵀQ_b⁻¹1), the plain mean.
    pub enum FusionMethod: "method" {
        Kalman => "kalman", "Kalman virtual gyro, steady-state gain";
        KalmanTimeVarying => "kalman-tv", "Kalman virtual gyro, time-varying gain";
        Optimal => "olc", "optimal linear combination";
        Mean => "mean", "mean of the gyros";
    }
}

impl FusionMethod {
    /// The combiner that runs this method.
    pub fn combiner(self) -> Combiner {
        match self {
            FusionMethod::Kalman => Combiner::Kalman(SteadyStateMethod::Doubling),
            FusionMethod::KalmanTimeVarying => Combiner::KalmanTimeVarying,
            FusionMethod::Optimal => Combiner::Optimal,
            FusionMethod::Mean => Combiner::Mean,
        }
    }
}

/// Runs `method` over `record` with the filter of `model`.
pub fn fuse(
    model: &ArrayModel,
    method: Combiner,
    record: &Record,
) -> Result<Vec<f64>, FusionError> {
    let filter = filter_for(model)?;
    Ok(combine::combine(method, &filter, record)?)
}

/// What `gyroarray gain` reports.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GainReport {
    /// Steady-state gain K_s, (N+1) rows × N, from the doubling solver; row N is ω's.
    pub gain: Vec<Vec<f64>>,
    /// Passes of eqs (7)–(9) until the relative change of K fell below `tolerance`; `None`
    /// when it had not within [`SteadyStateOptions::max_iterations`] (an estimated model with
    /// a slow filter: `gain` is the doubling solver's either way).
    pub(crate) iterations: Option<usize>,
    /// The iteration cap.
    pub(crate) max_iterations: usize,
    /// The stopping tolerance of the iteration.
    pub tolerance: f64,
    /// Largest |K_iterated − K_doubling| over all entries, when the iteration converged.
    pub(crate) iterated_vs_doubling: Option<f64>,
    /// −3 dB bandwidth of the common-input response (Hz), if reached below Nyquist.
    pub bandwidth_hz: Option<f64>,
    /// DC gain of the common-input response, q_ω/(q_ω + D_vg).
    pub dc_gain: f64,
    /// Optimal linear combination weights c = Q_b⁻¹1/(1ᵀQ_b⁻¹1).
    pub weights: Vec<f64>,
    /// Virtual gyro RRW predicted by theory, √D_vg, °/h/√h.
    pub rrw_vg_deg_h_rt_h: f64,
    /// Drift reduction factor against the mean single gyro, √(mean σ_b²/D_vg).
    pub rf: f64,
    /// P_k and K_k for the first `trace_len` iterations (Figure 2), if asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace: Option<Trace>,
}

/// Figure 2: the filter's covariance and gain over the first iterations.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Trace {
    /// Time of each iteration, k·T (s).
    pub(crate) time_s: Vec<f64>,
    /// Diagonal of P_k, one row per iteration ((°/s)²).
    pub p_diag: Vec<Vec<f64>>,
    /// P_k's entry between b_1 and ω, one per iteration ((°/s)²).
    pub p_b1_omega: Vec<f64>,
    /// ω-row of K_k, one row per iteration.
    pub k_omega: Vec<Vec<f64>>,
    /// b_1-row of K_k, one row per iteration.
    pub k_b1: Vec<Vec<f64>>,
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

impl GainReport {
    /// Figure 2's caption: how far its trace of P and K goes, at period `period_s` (s).
    pub fn trace_caption(&self, period_s: f64) -> String {
        let steps = self.trace.as_ref().map_or(0, |t| t.time_s.len());
        format!(
            "Figure 2: diagonal of P(t) and the ω-row of K(t) over the first {} ({} s at T = {period_s} s).",
            crate::format::count(steps, "step", "steps"),
            crate::format::sig(steps as f64 * period_s, 3)
        )
    }

    /// Figure 11's caption: the −3 dB point of the response to a common rate, or its absence.
    pub fn response_caption(bandwidth_hz: Option<f64>) -> String {
        let tail = bandwidth_hz.map_or_else(
            || "which stays above −3 dB up to Nyquist: no −3 dB point to mark.".to_string(),
            |b| format!("with its −3 dB point at {} Hz.", crate::format::sig(b, 3)),
        );
        format!("Figure 11: response of ω̂ to a rate common to all gyros, {tail}")
    }

    /// The iteration count in words: "1234", or that it did not converge within the cap.
    pub fn iterations_text(&self) -> String {
        self.iterations.map_or_else(
            || {
                format!(
                    "more than {} (not converged; the gain is the doubling solver's)",
                    self.max_iterations
                )
            },
            |n| n.to_string(),
        )
    }
}

/// The steady-state filter of a model without the iteration of eqs (7)–(9): its gain from
/// the doubling solver and what follows from it, for views that must be quick (the page's
/// what-if sliders). Each field equals [`GainReport`]'s of the same name.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SteadySummary {
    /// Steady-state gain K_s, (N+1) rows × N; row N is ω's.
    pub gain: Vec<Vec<f64>>,
    /// −3 dB bandwidth of the common-input response (Hz), if reached below Nyquist.
    pub bandwidth_hz: Option<f64>,
    /// DC gain q_ω/(q_ω + D_vg).
    pub dc_gain: f64,
    /// Virtual gyro RRW predicted by theory, √D_vg, °/h/√h.
    pub rrw_vg_deg_h_rt_h: f64,
    /// Drift reduction factor against the mean single gyro.
    pub rf: f64,
}

/// Computes the [`SteadySummary`] of `model`. Its `bandwidth_hz` is `None` also where the
/// DC gain itself is below −3 dB (a slider can reach such a filter; `dc_gain` tells).
pub fn steady_summary(model: &ArrayModel) -> Result<SteadySummary, FusionError> {
    let filter = filter_for(model)?;
    let gain = filter.steady_gain_doubling()?;
    let bandwidth_hz = match freq::bandwidth_below_nyquist(&gain, model.period_s()) {
        Err(FreqError::DcGainBelowHalfPower { .. }) => None,
        b => b?,
    };
    let qb = model.rrw_covariance();
    let rf = theory::reduction_factors(&qb)?;
    Ok(SteadySummary {
        gain: rows(&gain),
        bandwidth_hz,
        dc_gain: theory::kalman_dc_gain(&qb, model.q_omega())?,
        rrw_vg_deg_h_rt_h: units::rrw_from_internal(libm::sqrt(rf.d_vg)),
        rf: rf.rf_vs_mean,
    })
}

/// Computes the [`GainReport`] of `model`, with traces of the first `trace_len` iterations.
pub fn gain_report(model: &ArrayModel, trace_len: usize) -> Result<GainReport, FusionError> {
    let filter = filter_for(model)?;
    let opts = SteadyStateOptions {
        trace_len,
        ..SteadyStateOptions::default()
    };
    let iterated = match filter.steady_state(&opts) {
        Ok(it) => Some(it),
        Err(KfError::NotConverged { .. }) => None,
        Err(e) => return Err(e.into()),
    };
    let gain = filter.steady_gain_doubling()?;
    let diff = iterated.as_ref().map(|it| {
        it.gain
            .iter()
            .zip(gain.iter())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    });
    let bandwidth_hz = freq::bandwidth_below_nyquist(&gain, model.period_s())?;
    let qb = model.rrw_covariance();
    let rf = theory::reduction_factors(&qb)?;
    let n = model.gyros();
    let trace = iterated
        .as_ref()
        .filter(|_| trace_len > 0)
        .map(|iterated| Trace {
            time_s: (1..=iterated.p_trace.len())
                .map(|k| k as f64 * model.period_s())
                .collect(),
            p_diag: iterated
                .p_trace
                .iter()
                .map(|p| p.diagonal().iter().copied().collect())
                .collect(),
            k_omega: iterated
                .k_trace
                .iter()
                .map(|k| k.row(n).iter().copied().collect())
                .collect(),
            p_b1_omega: iterated.p_trace.iter().map(|p| p[(0, n)]).collect(),
            k_b1: iterated
                .k_trace
                .iter()
                .map(|k| k.row(0).iter().copied().collect())
                .collect(),
        });
    Ok(GainReport {
        gain: rows(&gain),
        iterations: iterated.as_ref().map(|it| it.iterations),
        max_iterations: opts.max_iterations,
        tolerance: opts.tolerance,
        iterated_vs_doubling: diff,
        bandwidth_hz,
        dc_gain: theory::kalman_dc_gain(&qb, model.q_omega())?,
        weights: theory::optimal_weights(&qb)?.iter().copied().collect(),
        rrw_vg_deg_h_rt_h: units::rrw_from_internal(libm::sqrt(rf.d_vg)),
        rf: rf.rf_vs_mean,
        trace,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Catalogue;

    #[test]
    fn method_names_parse() {
        crate::catalogue::check_round_trip::<FusionMethod>();
        let combiners: Vec<Combiner> = FusionMethod::ALL.iter().map(|m| m.combiner()).collect();
        for (i, c) in combiners.iter().enumerate() {
            assert!(!combiners[..i].contains(c), "two methods run {c:?}");
        }
    }
}
