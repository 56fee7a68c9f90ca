//! The run's combined outputs: the mean, the optimal combination and the Kalman filter over
//! the record, the white-noise covariance they fall back on without a model, and why a filter
//! is not shown when it cannot be designed.

use super::*;
use crate::analysis::measure::ratio_of;
use crate::record::OwnedSeries;

/// The white-noise (ARW) covariance R of the channels, (°/√s)², when there is no model: the
/// Allan covariance's estimate where it succeeded and is positive definite, with its analytic
/// errors, else each channel's identified ARW² on the diagonal, with the errors of the ARWs
/// (the gyros' white noise taken as independent, exactly, which `assumed` then says). `None`
/// when a channel's ARW is not resolved.
pub(super) fn white_covariance(
    channels: &[ChannelAnalysis],
    allan: Option<Result<&Estimate, &CorrelationError>>,
    assumed: &mut Vec<String>,
) -> Option<WhiteCovariance> {
    let n = channels.len();
    if let Some(w) = allan
        .and_then(|a| a.ok())
        .and_then(WhiteCovariance::from_allan)
    {
        return Some(w);
    }
    let arw: Vec<(f64, f64)> = channels
        .iter()
        .map(|c| {
            c.output.terms.get(RowTerm::Arw).map(|v| {
                (
                    units::arw_to_internal(v.value),
                    units::arw_to_internal(v.std_err),
                )
            })
        })
        .collect::<Option<_>>()?;
    assumed.push(
        "the gyros' white noise is taken as independent (its covariance could not be estimated)"
            .into(),
    );
    // se(N²) = 2N se(N); the zeros off the diagonal are assumed, so exact.
    let pairs = correlation::lower_pairs(n);
    let var: Vec<f64> = pairs
        .iter()
        .map(|&(i, j)| {
            if i == j {
                (2.0 * arw[i].0 * arw[i].1).powi(2)
            } else {
                0.0
            }
        })
        .collect();
    Some(WhiteCovariance {
        r: DMatrix::from_fn(n, n, |i, j| if i == j { arw[i].0 * arw[i].0 } else { 0.0 }),
        errors: Ok(DMatrix::from_diagonal(&DVector::from_vec(var))),
    })
}

/// Why the Kalman virtual gyro of `model` is not shown when its filter refused the model
/// (`e`), in words for a reader: a DC gain below 1/√2 with the √q_ω that would lift it above.
pub(super) fn why_no_filter(e: &FusionError, model: &ArrayModel) -> String {
    let head = "The Kalman virtual gyro is not available";
    let FusionError::Freq(FreqError::DcGainBelowHalfPower { dc_gain }) = e else {
        return format!("{head}: its filter cannot be designed for this model ({e}).");
    };
    // G(1) = q_ω/(q_ω + D_vg) (docs/model.md §4) reaches 1/√2 at q_ω = D_vg/(√2 − 1).
    let lift = theory::reduction_factors(&model.rrw_covariance())
        .map(|rf| {
            let q = rf.d_vg / (core::f64::consts::SQRT_2 - 1.0);
            format!(
                "; a √q_ω above {} °/h/√s gives it a −3 dB bandwidth",
                crate::format::sig(units::q_omega_from_internal(q), 3)
            )
        })
        .unwrap_or_default();
    format!(
        "{head}: with this model the filter passes only {} % of a constant rate (DC gain {}, below the −3 dB level 1/√2 ≈ 0.707), so it has no bandwidth and its output would not follow the rate. The rate model's noise √q_ω = {} °/h/√s is too small for the drift of the model's gyros{lift}. The mean and the optimal combination do not depend on it and are shown.",
        crate::format::sig(100.0 * dc_gain, 2),
        crate::format::sig(*dc_gain, 2),
        crate::format::sig(units::q_omega_from_internal(model.q_omega()), 3),
    )
}

/// The combiners over `record`: with a model, the mean, the optimal combination (Q_b) and,
/// when its filter could be designed (`gain`), the Kalman filter; without one, the mean and
/// the optimal combination on the white-noise covariance `white`, if known.
pub(super) fn combined(
    record: &Record,
    model: Option<(&ArrayModel, Option<&GainReport>)>,
    white: Option<&WhiteCovariance>,
    estimated: Option<&EstimatedModel>,
    single: &SingleGyro,
    plan: &FitPlan,
    range: TauRange,
) -> Result<Combiners, AnalysisError> {
    let rate = record.sample_rate_hz();
    let n = record.gyros();
    // The output of `method` analysed, with its theory RFs (RRW, ARW) and their spreads, set
    // against the measured RFs ([`checks::versus_theory`]).
    let analyse_output = |method: FusionMethod,
                          label: &str,
                          series: Vec<f64>,
                          rrw: (Option<f64>, Spread),
                          arw: (Option<f64>, Spread)| {
        let envelope = crate::record::envelope(&series, crate::record::ENVELOPE_BUCKETS);
        let y = OwnedSeries::new(label, series, rate)?.with_gaps(record.gaps())?;
        let analysis = channel_analysis(label, measure::analyse_owned(y, plan, range))?;
        let factor = |r: Reduction, (theory, spread): (Option<f64>, Spread)| {
            let t = r.term();
            let measured = ratio_of(single.terms.get(t), analysis.output.terms.get(t));
            let versus_theory = checks::versus_theory(
                &analysis.name,
                r.in_words()[0],
                measured.as_ref(),
                theory,
                &spread,
            );
            ReductionFactor {
                measured,
                theory,
                theory_std_err: spread.std_err(),
                versus_theory,
            }
        };
        Ok::<_, AnalysisError>(CombinedAnalysis {
            method,
            combiner: method.combiner(),
            rf: ReductionFactors {
                drift: factor(Reduction::Drift, rrw),
                white: factor(Reduction::White, arw),
            },
            analysis,
            worse_than_mean: Vec::new(),
            envelope,
        })
    };
    let mean_weights = DVector::from_element(n, 1.0 / n as f64);
    match model {
        Some((model, gain)) => {
            let (qb, r) = (model.rrw_covariance(), model.arw_covariance());
            let c = theory::optimal_weights(&qb)?;
            let g = theory::kalman_dc_weights(&qb, model.q_omega())?;
            let q_omega = model.q_omega();
            let run = |method: FusionMethod, label: &str, rrw: f64, w: &DVector<f64>| {
                let (rf, arw) = match estimated {
                    Some(e) => (
                        e.spread(|m| theory_rfs(method, m, q_omega).0),
                        e.spread(|m| theory_rfs(method, m, q_omega).1),
                    ),
                    None => (Spread::Exact, Spread::Exact),
                };
                let series = fusion::fuse(model, method.combiner(), record)?;
                analyse_output(
                    method,
                    label,
                    series,
                    (Some(rrw), rf),
                    (Some(arw_rf(&r, w)), arw),
                )
            };
            let rf = theory::reduction_factors(&qb)?.rf_vs_mean;
            let kalman = match gain {
                Some(gain) => Some(run(
                    FusionMethod::Kalman,
                    "virtual gyro (Kalman)",
                    gain.rf,
                    &g,
                )?),
                None => None,
            };
            Ok(Combiners {
                kalman,
                kalman_not_available: None,
                olc: Some(run(FusionMethod::Optimal, "optimal combination", rf, &c)?),
                olc_basis: OlcBasis::RrwCovariance,
                mean: run(
                    FusionMethod::Mean,
                    "mean of gyros",
                    theory::mean_reduction_factor(&qb),
                    &mean_weights,
                )?,
            })
        }
        None => {
            let weighted = |w: &DVector<f64>| {
                combine::weighted_sum(w.as_slice(), record).map_err(FusionError::from)
            };
            let no_rrw = || (None, Spread::Exact);
            let theory_of = |k: WhiteWeights| match white {
                Some(w) => (w.arw_rf(k), w.arw_rf_spread(k)),
                None => no_rrw(),
            };
            let mean = analyse_output(
                FusionMethod::Mean,
                "mean of gyros",
                weighted(&mean_weights)?,
                no_rrw(),
                theory_of(WhiteWeights::Mean),
            )?;
            let olc = match white {
                Some(w) => Some(analyse_output(
                    FusionMethod::Optimal,
                    "optimal combination (white noise)",
                    weighted(&theory::optimal_weights(&w.r)?)?,
                    no_rrw(),
                    theory_of(WhiteWeights::Optimal),
                )?),
                None => None,
            };
            Ok(Combiners {
                mean,
                olc,
                olc_basis: OlcBasis::WhiteNoiseCovariance,
                kalman: None,
                kalman_not_available: None,
            })
        }
    }
}
