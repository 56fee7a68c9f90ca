//! The whole analysis of a run, as one value that the page draws and `gyroarray analyse`
//! prints: every channel's Allan curve, noise terms and noise density; the single gyro (each
//! term averaged over the array); the three combiners over the same record (the plain mean,
//! the optimal linear combination and the Kalman virtual gyro) with their reduction factors
//! measured and in theory; the filter's gain; and both estimates of the RRW correlation.
//!
//! Every reported term is a [`Value`]: the number, its standard error and how it was
//! obtained ([`super::measure`]). Nothing here formats numbers or knows about charts.
//!
//! ```
//! use gyroarray::analysis::run::{analyse, ModelChoice, Reduction};
//! let mut config = gyroarray::model::presets::table1(-0.1);
//! config.gyros = 3;
//! config.duration_s = 1200.0;
//! let model = config.validate().unwrap();
//! let record = gyroarray::sim::simulate(&model);
//! let run = analyse(&record, ModelChoice::Simulated(&model)).unwrap();
//! assert_eq!(run.channels.len(), 3);
//! let combined = run.combined.as_ref().unwrap();
//! let kalman = combined.kalman.as_ref().unwrap();
//! assert!(kalman.rf.get(Reduction::Drift).theory.unwrap() > 1.0);
//! ```

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::array_fit;
use super::correlation::{
    self, BootstrapRuns, CorrelationError, CorrelationMethod, Estimate, Estimated,
};
use super::identify::{FitPlan, TauRange};
pub use super::measure::SingleGyro;
use super::measure::{self, Output, Value};
use super::motion::{self, NotStatic};
use super::psd::Psd;
use super::spikes::{self, Spikes};
use super::AnalysisError;
use crate::fusion::combine::{self, Combiner};
use crate::fusion::freq::FreqError;
use crate::fusion::{self, theory, FusionError, FusionMethod, GainReport};
use crate::model::config::ArrayConfig;
use crate::model::ArrayModel;
use crate::record::{Record, Series};
use crate::units;
use nalgebra::{DMatrix, DVector};

pub mod range;
pub(crate) use range::TauRangeError;

pub mod checks;
mod combiners;
mod row_terms;
pub mod tables;
mod theory_rf;
mod types;

pub use row_terms::{RowTerm, RowTerms};

use theory_rf::{
    arw_rf, estimated_model, theory_rfs, EstimatedModel, Spread, WhiteCovariance, WhiteWeights,
};
pub use types::*;

/// Allan curve (octave grid), noise terms (fitted over `range`), Allan minimum and Welch noise
/// density of `y`, with the record's fit `plan`.
fn analyse_channel(
    name: &str,
    y: Series<'_>,
    plan: &FitPlan,
    range: TauRange,
) -> Result<ChannelAnalysis, AnalysisError> {
    channel_analysis(name, measure::analyse_in(y, plan, range))
}

/// The channel `name` from its output and PSD (or its error, named).
fn channel_analysis(
    name: &str,
    analysed: Result<(Output, Psd), AnalysisError>,
) -> Result<ChannelAnalysis, AnalysisError> {
    let (output, psd) = analysed.map_err(|error| AnalysisError::Channel {
        name: name.to_string(),
        error: Box::new(error),
    })?;
    Ok(ChannelAnalysis {
        name: name.to_string(),
        noise_density_check: checks::noise_density_check(name, &output.terms, &psd),
        output,
        psd,
    })
}

/// The combiners over `record` with the model it was simulated from and that model's filter
/// `gain` (the reproductions'), every output fitted with `plan` over every τ.
pub(crate) fn simulated_combiners(
    record: &Record,
    model: &ArrayModel,
    gain: &GainReport,
    single: &SingleGyro,
    plan: &FitPlan,
) -> Result<Combiners, AnalysisError> {
    let model = Some((model, Some(gain)));
    combiners::combined(record, model, None, None, single, plan, TauRange::default())
}

/// The model of `choice` for `record` and what was assumed, or why there is none (a note).
fn choose_model(
    record: &Record,
    choice: ModelChoice<'_>,
    channels: &[ChannelAnalysis],
    allan: Option<Result<&Estimate, &CorrelationError>>,
) -> Result<(ArrayModel, ModelSource, Vec<String>), String> {
    match choice {
        ModelChoice::Simulated(m) => Ok((m.clone(), ModelSource::Simulated, Vec::new())),
        ModelChoice::Given(m) => Ok((m.clone(), ModelSource::Given, Vec::new())),
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s,
            typed_rrw_deg_h_rt_h,
        } => {
            let terms: Vec<_> = channels
                .iter()
                .map(|c| (c.name.as_str(), &c.output.summary.best))
                .collect();
            array_fit::model_from_terms(
                record,
                &terms,
                allan,
                sqrt_q_omega_deg_h_rt_s,
                typed_rrw_deg_h_rt_h,
            )
            .map(|(m, assumed)| (m, ModelSource::Identified, assumed))
            .map_err(|e| format!("No Kalman filter: {e}"))
        }
    }
}

/// Analyses `record` (see the module docs), with the filter's model from `choice`: [`analyse_in`]
/// over every τ.
///
/// # Errors
/// As [`analyse_in`].
pub fn analyse(record: &Record, choice: ModelChoice<'_>) -> Result<RunAnalysis, AnalysisError> {
    analyse_in(record, choice, TauRange::default())
}

/// Analyses `record` (see the module docs), with the filter's model from `choice` and every
/// output's noise terms fitted over the Allan points in `range` (the range `gyroarray identify
/// --tau-min/--tau-max` fits; the read-outs, the Allan minimum and the correlation estimates
/// use the whole curve). An identified model is built from the terms of that fit.
///
/// Notes, in this order: the channels that do not look static ([`motion::check`]), the
/// spikes and what removing them changes ([`spikes`]), the fit's verdict ([`crate::analysis::summary::ChannelSummary::fit_statement`])
/// of every channel and of the Kalman virtual gyro whose model does not fit, every row's
/// cross-checks that fail ([`checks`]: its noise density against its Allan terms, the optimal
/// combination above the mean), the terms not
/// resolved for the first channel and for the Kalman virtual gyro, the correlation estimates that failed, why there is no fusion, and, for a
/// record with gaps, how they were handled (every estimate uses the gap-free stretches; the
/// combiners' rule is [`combine::ACROSS_GAPS`]).
///
/// # Errors
/// A τ range that does not fit the record's Allan curve ([`TauRangeError`], naming the
/// field), a channel or a combined output that cannot be analysed (too short a record, a
/// constant channel), or a model the filter refuses.
pub fn analyse_in(
    record: &Record,
    choice: ModelChoice<'_>,
    range: TauRange,
) -> Result<RunAnalysis, AnalysisError> {
    let rate = record.sample_rate_hz();
    // The channels, the combined outputs and the paper method's channel analyses are all
    // octave curves of series of this length, period and gaps: one fit plan serves every fit.
    let plan = measure::plan_of(record);
    let taus: Vec<f64> = plan
        .cluster_sizes()
        .iter()
        .map(|&m| m as f64 * record.period_s())
        .collect();
    range::check(range, &taus)?;
    // One channel at a time (each on every core), so one cumulative sum exists beside the record.
    let channels: Vec<ChannelAnalysis> = (0..record.gyros())
        .map(|i| analyse_channel(&record.names()[i], record.channel(i), &plan, range))
        .collect::<Result<_, _>>()?;
    let differences: Vec<Option<(f64, f64)>> = crate::par::map_indexed(record.gyros(), |i| {
        spikes::difference_scale(record.channel(i))
    });
    let spikes = spikes::find_all(record, &differences)
        .map(|found| Spikes::new(record, &found, &channels, &plan, range, &analyse_channel));
    let estimates = (record.gyros() >= 2).then(|| {
        let summaries = || Ok(channels.iter().map(|c| &c.output.summary).collect());
        let estimate = |method| {
            correlation::estimate_rrw(
                record,
                method,
                summaries(),
                &plan,
                BootstrapRuns::WithinBudget,
            )
        };
        crate::par::join(
            || estimate(CorrelationMethod::Paper),
            || estimate(CorrelationMethod::Allan),
        )
    });
    let allan = estimates.as_ref().map(|(_, a)| a.as_ref());
    let (model, mut no_kalman) = match choose_model(record, choice, &channels, allan) {
        Ok((m, source, assumed)) => (Some((m, source, assumed)), None),
        Err(note) => (None, Some(note)),
    };
    let single = SingleGyro::of(
        channels.iter().map(|c| &c.output),
        model.as_ref().map(|(m, _, _)| m),
    );
    // A filter that cannot be designed costs only the filter: the combiners that need no
    // filter still run on the model.
    let gain = match &model {
        Some((m, _, _)) => match fusion::gain_report(m, GAIN_TRACE_LEN) {
            Ok(g) => Some(g),
            Err(e) => {
                no_kalman = Some(combiners::why_no_filter(&e, m));
                None
            }
        },
        None => None,
    };
    let mut fusion_notes: Vec<String> = no_kalman.iter().cloned().collect();
    // One channel without a model has nothing to combine; with a model it still gets the
    // filter (a one-gyro virtual gyro low-passes its gyro).
    let combined = if record.gyros() < 2 && model.is_none() {
        None
    } else {
        let mut assumed = Vec::new();
        let white = match &model {
            Some(_) => None,
            None => combiners::white_covariance(&channels, allan, &mut assumed),
        };
        let estimated = match &model {
            Some((m, ModelSource::Identified, _)) => estimated_model(&channels, m.config(), allan),
            _ => None,
        };
        let mut c = combiners::combined(
            record,
            model.as_ref().map(|(m, _, _)| (m, gain.as_ref())),
            white.as_ref(),
            estimated.as_ref(),
            &single,
            &plan,
            range,
        )?;
        if c.kalman.is_none() {
            c.kalman_not_available = no_kalman.clone();
        }
        if let Combiners {
            olc: Some(olc),
            mean,
            olc_basis,
            ..
        } = &mut c
        {
            let source = model.as_ref().map(|(_, s, _)| *s);
            olc.worse_than_mean = checks::versus_mean(olc, mean, *olc_basis, source);
        }
        if model.is_none() {
            fusion_notes.push(match c.olc {
                Some(_) => "Without a model of the drift the mean and the optimal combination on the white-noise covariance are shown; type an RRW (a datasheet's) to run the Kalman filter.".into(),
                None => "Without a model only the mean of the gyros is shown (a gyro's ARW is not resolved either).".into(),
            });
            fusion_notes.extend(assumed);
        }
        Some(c)
    };
    let correlation = estimates.map(|(paper, allan)| {
        let est = |r: Result<Estimate, CorrelationError>| match r {
            Ok(e) => Estimated::Estimate(e),
            Err(e) => Estimated::Failed(e.to_string()),
        };
        CorrelationAnalysis {
            truth: match choice {
                ModelChoice::Simulated(m) => Some(matrix_rows(m.rrw_correlation())),
                _ => None,
            },
            paper: est(paper),
            allan: est(allan),
        }
    });
    // The first thing to know: a record in motion breaks the analysis's premise.
    let not_static: Vec<NotStatic> = channels
        .iter()
        .zip(record.series().zip(&differences))
        .filter_map(|(c, ((name, y), d))| motion::check(name, y, &c.psd, *d))
        .collect();
    let mut notes: Vec<String> = not_static.iter().map(|n| n.statement.clone()).collect();
    notes.extend(spikes.iter().map(|s| s.statement.clone()));
    let kalman = combined
        .as_ref()
        .and_then(|c| c.kalman.as_ref())
        .map(|k| ("virtual gyro", &k.analysis.output));
    // A fit that had to start above the shortest τ: what the record says of a filter.
    for (c, (_, y)) in channels.iter().zip(record.series()) {
        let moving = not_static.iter().any(|n| n.channel == c.name);
        if !(moving || c.output.summary.noise.whole_curve.is_empty()) {
            notes.extend(checks::output_filter(&c.name, y));
        }
    }
    for (name, o) in channels
        .iter()
        .map(|c| (c.name.as_str(), &c.output))
        .chain(kalman)
    {
        let noise = &o.summary.noise;
        if !noise.fit_summary.adequate || !noise.whole_curve.is_empty() {
            notes.push(format!("{name}: {}", o.summary.fit_statement()));
        }
    }
    // Every row's cross-checks: its noise density against its Allan terms, and the optimal
    // combination against the mean.
    let rows = combined
        .iter()
        .flat_map(|c| c.all())
        .map(|c| &c.analysis)
        .chain(&channels);
    notes.extend(rows.filter_map(|r| r.noise_density_check.as_ref()?.statement.clone()));
    // Every reduction factor measured against its theory, where they do not agree.
    let versus = combined
        .iter()
        .flat_map(|c| c.all())
        .flat_map(|c| Reduction::ALL.map(|r| c.rf.get(r).versus_theory.as_ref()))
        .flatten();
    notes.extend(versus.filter_map(|v| v.statement.clone()));
    if let Some(olc) = combined.as_ref().and_then(|c| c.olc.as_ref()) {
        notes.extend(olc.worse_than_mean.iter().map(|w| w.reason.clone()));
    }
    let watched = channels
        .first()
        .map(|c| (c.name.as_str(), &c.output))
        .into_iter()
        .chain(kalman);
    for (name, o) in watched {
        notes.extend(o.summary.best.unresolved().map(|u| format!("{name}: {u}")));
    }
    if let Some(c) = &correlation {
        for (method, e) in [("paper method", &c.paper), ("Allan covariance", &c.allan)] {
            match e {
                Estimated::Failed(reason) => notes.push(reason.clone()),
                Estimated::Estimate(est) => {
                    if let Some(why) = &est.unresolved_reason {
                        notes.push(format!("correlation ({method}): not resolved: {why}"));
                    }
                    for p in &est.invalid {
                        notes.push(format!(
                            "correlation ({method}): {}–{}: {}",
                            record.names()[p.j],
                            record.names()[p.i],
                            p.reason
                        ));
                    }
                    if est.resolved && !est.positive_definite {
                        notes.push(format!(
                            "correlation ({method}): the estimated matrix is not positive definite (smallest eigenvalue {:.3}); the nearest positive definite correlation matrix is offered beside it, but neither feeds a filter or a combination's weights",
                            est.smallest_eigenvalue,
                        ));
                    }
                }
            }
        }
    }
    if let Some((_, _, assumed)) = &model {
        notes.extend(assumed.iter().map(|a| format!("Filter model: {a}.")));
    }
    notes.extend(fusion_notes);
    notes.extend(gap_note(record, combined.as_ref()));
    Ok(RunAnalysis {
        record: RecordFacts {
            names: record.names().to_vec(),
            gyros: record.gyros(),
            samples: record.len(),
            sample_rate_hz: rate,
            duration_s: record.duration_s(),
        },
        channels,
        not_static,
        spikes,
        single,
        model: model.map(|(m, source, assumed)| ModelUsed {
            source,
            config: m.config().clone(),
            assumed,
        }),
        combined,
        gain,
        correlation,
        notes,
    })
}

/// What the gaps of `record` changed, if it has any.
fn gap_note(record: &Record, combined: Option<&Combiners>) -> Option<String> {
    let gaps = record.gaps();
    if gaps.is_empty() {
        return None;
    }
    let missing: usize = gaps.iter().map(|g| g.missing).sum();
    let stretches = gaps.len() + 1;
    let longest = record.stretches().map(|r| r.len()).max().unwrap_or(0);
    let mut note = format!(
        "The record has {}, {} missing: its {stretches} gap-free stretches (the longest {longest} samples) were analysed, the Allan deviations and covariances from the windows inside one stretch and the spectra from the segments inside one",
        crate::format::count(gaps.len(), "gap", "gaps"),
        crate::format::count(missing, "sample", "samples"),
    );
    if let Some(c) = combined {
        note.push_str("; ");
        note.push_str(match c.kalman {
            Some(_) => combine::ACROSS_GAPS,
            None => combine::ACROSS_GAPS_LINEAR,
        });
    }
    note.push('.');
    Some(note)
}

fn matrix_rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

#[cfg(test)]
mod tests;
