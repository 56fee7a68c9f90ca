//! An array model identified from a record, so the fusion filter can run on a user's own log:
//! each gyro's ARW and RRW from its Allan curve ([`crate::analysis::summary`]), and the RRW correlation
//! from the Allan covariance ([`crate::analysis::correlation::allan_method`]).

use crate::analysis::correlation::{CorrelationError, Estimate};
use crate::analysis::identify::{NoiseTerms, Term};
#[cfg(test)]
use crate::analysis::summary::SummaryError;
use crate::model::config::{ArrayConfig, Correlation, FilterConfig, PerGyro};
use crate::model::{ArrayModel, ModelError};
use crate::record::Record;

/// Why no fusion model could be identified.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub(crate) enum FitError {
    /// A channel's Allan analysis failed.
    #[cfg(test)]
    #[error("{channel}: {error}")]
    Summary {
        /// Channel name.
        channel: String,
        /// What failed.
        error: SummaryError,
    },
    /// A channel's ARW or RRW is not resolved, so the filter has no model for it.
    #[error(
        "{channel}: its {term} is not resolved by the Allan analysis, so the filter has no model for it (a longer record usually resolves the rate random walk)"
    )]
    Unresolved {
        /// Channel name.
        channel: String,
        /// The angle or the rate random walk.
        term: Term,
    },
    /// The correlation could not be estimated.
    #[error(transparent)]
    Correlation(CorrelationError),
    /// The identified terms do not make a valid model (e.g. the estimated correlation matrix
    /// is not positive definite).
    #[error("identified model: {0}")]
    Model(ModelError),
}

/// The term a typed RRW stands in for (a pattern below).
const RRW: Term = Term::RateRandomWalk;

/// A channel's (ARW, RRW), or which one is not resolved.
fn terms_of(name: &str, t: &NoiseTerms) -> Result<(f64, f64), FitError> {
    let value = |term| match t.get(term) {
        Some(e) => Ok(e.value),
        None => Err(FitError::Unresolved {
            channel: name.to_string(),
            term,
        }),
    };
    Ok((value(Term::AngleRandomWalk)?, value(Term::RateRandomWalk)?))
}

/// [`config_from_terms`] where a channel whose RRW is not resolved takes `typed_rrw`
/// (°/h/√h, the user's or a datasheet's), and, when the correlation could then not be
/// estimated, the RRW correlation is taken as 0. Returns the config and what was assumed, in
/// words (always that the white noise is uncorrelated: the identified model has no ARW
/// correlation).
///
/// # Errors
/// An unresolved ARW; an unresolved RRW without `typed_rrw`; a failed correlation estimate
/// when no RRW was typed.
pub(crate) fn completed_config(
    record: &Record,
    terms: &[(&str, &NoiseTerms)],
    correlation: Option<Result<&Estimate, &CorrelationError>>,
    sqrt_q_omega_deg_h_rt_s: f64,
    typed_rrw: Option<f64>,
) -> Result<(ArrayConfig, Vec<String>), FitError> {
    let mut assumed = vec!["the gyros' white noise (ARW) is taken as uncorrelated".to_string()];
    let mut typed_for = Vec::new();
    let (arw, rrw): (Vec<f64>, Vec<f64>) = terms
        .iter()
        .map(|(name, t)| match (terms_of(name, t), typed_rrw) {
            (Err(FitError::Unresolved { term: RRW, .. }), Some(k)) => {
                let arw = t
                    .get(Term::AngleRandomWalk)
                    .expect("only the RRW is missing")
                    .value;
                typed_for.push(name.to_string());
                Ok((arw, k))
            }
            (r, _) => r,
        })
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    if let (false, Some(k)) = (typed_for.is_empty(), typed_rrw) {
        assumed.push(format!(
            "the RRW of {} is not resolved by the record: {k} °/h/√h as typed",
            typed_for.join(", ")
        ));
    }
    let rrw_correlation = match correlation {
        Some(Ok(est)) => {
            let (m, note) = est.for_model();
            assumed.extend(note);
            Correlation::Matrix(m)
        }
        Some(Err(e)) if typed_for.is_empty() => return Err(FitError::Correlation(e.clone())),
        Some(Err(_)) => {
            assumed
                .push("the RRW correlation cannot be estimated from the record: taken as 0".into());
            Correlation::Constant(0.0)
        }
        None => Correlation::Constant(0.0),
    };
    let config = ArrayConfig {
        sample_rate_hz: record.sample_rate_hz(),
        duration_s: record.duration_s(),
        seed: 0,
        gyros: record.gyros(),
        arw_deg_rt_h: PerGyro::Each(arw),
        rrw_deg_h_rt_h: PerGyro::Each(rrw),
        rrw_correlation,
        arw_correlation: Correlation::Constant(0.0),
        bias_instability_deg_h: PerGyro::Shared(0.0),
        gauss_markov_sigma_deg_h: PerGyro::Shared(0.0),
        gauss_markov_time_s: PerGyro::Shared(0.0),
        rate_ramp_deg_h2: PerGyro::Shared(0.0),
        constant_bias_deg_h: PerGyro::Shared(0.0),
        angle_quantization_deg: PerGyro::Shared(0.0),
        quantization_deg_s: PerGyro::Shared(0.0),
        range_deg_s: None,
        input: Default::default(),
        filter: FilterConfig {
            sqrt_q_omega_deg_h_rt_s,
        },
    };
    Ok((config, assumed))
}

/// [`completed_config`] validated into a model, with what was assumed.
///
/// # Errors
/// As [`completed_config`], or a config the model refuses.
pub(crate) fn model_from_terms(
    record: &Record,
    terms: &[(&str, &NoiseTerms)],
    correlation: Option<Result<&Estimate, &CorrelationError>>,
    sqrt_q_omega_deg_h_rt_s: f64,
    typed_rrw: Option<f64>,
) -> Result<(ArrayModel, Vec<String>), FitError> {
    let (cfg, assumed) = completed_config(
        record,
        terms,
        correlation,
        sqrt_q_omega_deg_h_rt_s,
        typed_rrw,
    )?;
    Ok((
        ArrayModel::new(&cfg, usize::MAX).map_err(FitError::Model)?,
        assumed,
    ))
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::analysis::allan::TauGrid;
    use crate::analysis::identify::FitPlan;
    use crate::analysis::summary::summarize;
    use crate::sim::simulate;

    /// The config identified from `record`, with `sqrt_q_omega_deg_h_rt_s` for the filter. One
    /// channel gets no correlation; several get the Allan-covariance estimate.
    pub(crate) fn identified_config(
        record: &Record,
        sqrt_q_omega_deg_h_rt_s: f64,
    ) -> Result<ArrayConfig, FitError> {
        let mut summaries = Vec::with_capacity(record.gyros());
        let plan = FitPlan::for_record(record.len(), record.period_s(), &TauGrid::Octave);
        for (name, y) in record.series() {
            let s = summarize(y, &TauGrid::Octave, &plan).map_err(|error| FitError::Summary {
                channel: name.to_string(),
                error,
            })?;
            // A term left unresolved fails here, before the correlation is estimated.
            terms_of(name, &s.best)?;
            summaries.push(s);
        }
        let correlation =
            (record.gyros() > 1).then(|| crate::analysis::correlation::allan_method(record));
        let terms: Vec<(&str, &NoiseTerms)> = record
            .names()
            .iter()
            .zip(&summaries)
            .map(|(n, s)| (n.as_str(), &s.best))
            .collect();
        config_from_terms(
            record,
            &terms,
            correlation.as_ref().map(Result::as_ref),
            sqrt_q_omega_deg_h_rt_s,
        )
    }

    /// The config of a record whose channels were identified as `terms` (name and noise terms,
    /// one per channel, in order), with the Allan-covariance `correlation` estimate (`None` for
    /// one channel). A channel's missing ARW or RRW is reported before a failed correlation.
    pub(crate) fn config_from_terms(
        record: &Record,
        terms: &[(&str, &NoiseTerms)],
        correlation: Option<Result<&Estimate, &CorrelationError>>,
        sqrt_q_omega_deg_h_rt_s: f64,
    ) -> Result<ArrayConfig, FitError> {
        completed_config(record, terms, correlation, sqrt_q_omega_deg_h_rt_s, None).map(|(c, _)| c)
    }

    /// [`identified_config`] validated into a model (no record-size limit: the record exists).
    pub(crate) fn identified_model(
        record: &Record,
        sqrt_q_omega_deg_h_rt_s: f64,
    ) -> Result<ArrayModel, FitError> {
        let cfg = identified_config(record, sqrt_q_omega_deg_h_rt_s)?;
        ArrayModel::new(&cfg, usize::MAX).map_err(FitError::Model)
    }

    #[test]
    fn recovers_the_simulated_array_within_its_uncertainty() {
        let mut c = crate::model::presets::table1(0.3);
        c.gyros = 3;
        c.duration_s = 7200.0;
        c.arw_deg_rt_h = PerGyro::Each(vec![0.1, 0.2, 0.4]);
        let rec = simulate(&c.validate().unwrap());
        let fitted = identified_config(&rec, 11_500.0).unwrap();
        let PerGyro::Each(arw) = &fitted.arw_deg_rt_h else {
            panic!()
        };
        // ARW from 72 000 samples: relative standard error well under 1 %; allow 5 %.
        for (got, want) in arw.iter().zip([0.1, 0.2, 0.4]) {
            assert!((got / want - 1.0).abs() < 0.05, "ARW {got} vs {want}");
        }
        let PerGyro::Each(rrw) = &fitted.rrw_deg_h_rt_h else {
            panic!()
        };
        // RRW from a 2 h record: the fit's standard error is about 5–10 %; allow 30 %.
        for got in rrw {
            assert!((got / 600.0 - 1.0).abs() < 0.3, "RRW {got}");
        }
        // Every simulated ρ = 0.3 within 5 of the Allan-covariance estimate's standard errors.
        let Correlation::Matrix(rho) = &fitted.rrw_correlation else {
            panic!("{:?}", fitted.rrw_correlation)
        };
        let se = crate::analysis::correlation::allan_method(&rec)
            .unwrap()
            .std_err
            .unwrap();
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            let (got, se) = (rho[i][j], se[i][j]);
            assert!(
                se > 0.0 && (got - 0.3).abs() < 5.0 * se,
                "ρ{i}{j} {got} ± {se}"
            );
        }
        assert!(identified_model(&rec, 11_500.0).is_ok());
    }

    #[test]
    fn white_noise_alone_has_no_rrw_to_fuse() {
        let mut c = crate::model::presets::table1(0.0);
        c.gyros = 2;
        c.duration_s = 600.0;
        c.rrw_deg_h_rt_h = PerGyro::Shared(0.0);
        let rec = simulate(&c.validate().unwrap());
        let e = identified_config(&rec, 11_500.0).unwrap_err();
        let rrw = matches!(e, FitError::Unresolved { term: RRW, .. });
        assert!(rrw, "{e}");
    }

    /// An RRW correlation the analysis calls not resolved gives the model no correlation: the
    /// identified config takes the drifts as independent, and its assumptions say why.
    #[test]
    fn an_unresolved_correlation_gives_the_model_independent_drifts() {
        let mut c = crate::model::presets::table1(0.3);
        c.gyros = 3;
        c.duration_s = 3600.0;
        let rec = simulate(&c.validate().unwrap());
        let plan = FitPlan::for_record(rec.len(), rec.period_s(), &TauGrid::Octave);
        let summaries: Vec<_> = rec
            .series()
            .map(|(_, y)| summarize(y, &TauGrid::Octave, &plan).unwrap())
            .collect();
        let terms: Vec<(&str, &NoiseTerms)> = rec
            .names()
            .iter()
            .zip(&summaries)
            .map(|(n, s)| (n.as_str(), &s.best))
            .collect();
        let mut est = crate::analysis::correlation::allan_method(&rec).unwrap();
        assert!(est.usable_for_model(), "{est:?}");
        let (used, _) = completed_config(&rec, &terms, Some(Ok(&est)), 11_500.0, None).unwrap();
        let Correlation::Matrix(m) = &used.rrw_correlation else {
            panic!("{:?}", used.rrw_correlation)
        };
        assert!(m[1][0] != 0.0, "a usable estimate is the model's: {m:?}");
        est.resolved = false;
        est.unresolved_reason = Some("gyro_2 resolves no RRW".into());
        let (cfg, assumed) =
            completed_config(&rec, &terms, Some(Ok(&est)), 11_500.0, None).unwrap();
        let identity: Vec<Vec<f64>> = (0..3)
            .map(|i| (0..3).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
            .collect();
        assert_eq!(cfg.rrw_correlation, Correlation::Matrix(identity));
        assert!(
            assumed
                .iter()
                .any(|a| a.contains("not resolved (gyro_2 resolves no RRW)")
                    && a.contains("independent")),
            "{assumed:?}"
        );
    }
}
