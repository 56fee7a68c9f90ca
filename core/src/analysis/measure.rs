//! One output measured the paper's way (Allan deviation, noise terms, Allan minimum), the
//! mean over an array's gyros, and ratios of measured values, each with its standard error
//! and how it was obtained. The page's run analysis ([`super::run`]) and the reproductions
//! ([`crate::reproduce`]) both report these.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::AnalysisError;
use crate::analysis::allan::{oadev_edfs, AllanCurve, NoiseType, TauGrid};
use crate::analysis::identify::{Estimate, FitPlan, Method, TauRange, Term};
use crate::analysis::psd::level::NoiseDensity;
use crate::analysis::psd::{self, Psd, PsdError};
use crate::analysis::run::{RowTerm, RowTerms};
use crate::analysis::summary::{summarize_in, summarize_owned, ChannelSummary, SummaryError};
use crate::model::ArrayModel;
use crate::record::{OwnedSeries, Record, Series};

/// Which estimate a reported number is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub(crate) enum Basis {
    /// The weighted least-squares fit of the Allan variance model ([`crate::analysis::identify::fit`]).
    Fit,
    /// The paper's slope read-out ([`crate::analysis::identify::read_out`]), used where the fit does
    /// not resolve the term.
    Readout,
    /// The minimum of the Allan deviation curve (the paper's "bias drift").
    AllanMinimum,
    /// Welch PSD averaged over a flat band (noise density).
    Welch,
    /// A mean or ratio of numbers with different bases.
    Mixed,
}

impl Basis {
    fn of(e: &Estimate) -> Basis {
        match e.method {
            Method::WeightedFit => Basis::Fit,
            Method::SlopeReadout { .. } => Basis::Readout,
            Method::AllanMinimum { .. } => Basis::AllanMinimum,
        }
    }

    fn combine(self, other: Basis) -> Basis {
        if self == other {
            self
        } else {
            Basis::Mixed
        }
    }
}

/// A reported number, its standard error and how it was obtained.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Value {
    /// The number, in the unit of the field that holds it.
    pub value: f64,
    /// One standard error, same unit.
    pub(crate) std_err: f64,
    /// How it was obtained.
    pub(crate) basis: Basis,
}

impl Value {
    /// `self / other`, with first-order relative errors added in quadrature (the two taken
    /// as uncorrelated).
    pub(crate) fn ratio(&self, other: &Value) -> Value {
        let r = self.value / other.value;
        let rel = libm::hypot(self.std_err / self.value, other.std_err / other.value);
        Value {
            value: r,
            std_err: r * rel,
            basis: self.basis.combine(other.basis),
        }
    }
}

/// `a / b` by [`Value::ratio`] (a reduction factor), `None` unless both are resolved and `b`
/// is positive.
pub(crate) fn ratio_of(a: Option<&Value>, b: Option<&Value>) -> Option<Value> {
    match (a, b) {
        (Some(a), Some(b)) if b.value > 0.0 => Some(a.ratio(b)),
        _ => None,
    }
}

/// One output (a gyro or a combined signal) analysed as in the paper.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Output {
    /// Each row term ([`RowTerm`]): ARW and RRW by the fit where resolved, else the read-out
    /// (the RRW's error at least the random-walk-FM EDF's); the paper's "bias drift", the Allan
    /// minimum, ± σ_min/√(2ν), ν the smaller of the white-FM and random-walk-FM EDFs there
    /// (both terms are equal at the minimum of N²/τ + K²τ/3); the fit's bias instability; the
    /// Welch noise density over 10–40 % of Nyquist ([`psd::level`]).
    #[serde(flatten)]
    pub terms: RowTerms,
    /// τ of the Allan minimum, s.
    pub(crate) bias_drift_tau_s: f64,
    /// The Allan curve and both identifications.
    pub summary: ChannelSummary,
}

/// A noise-term estimate as a reported value.
pub(crate) fn value(e: &Estimate) -> Value {
    Value {
        value: e.value,
        std_err: e.std_err,
        basis: Basis::of(e),
    }
}

/// Relative standard error 1/√(2ν) of the overlapping Allan deviation at cluster size `m`
/// with `noise` dominant (first order from var(σ̂²)/σ⁴ = 2/ν), ν from [`oadev_edfs`].
fn rel_se(edf: &impl Fn(usize, NoiseType) -> f64, m: usize, noise: NoiseType) -> f64 {
    1.0 / libm::sqrt(2.0 * edf(m, noise))
}

/// An RRW read off the +½ line: its standard error is at least the one of the random-walk-FM
/// EDF at the τ used (the curve's interval there assumes the noise identified at that τ,
/// which need not be random-walk FM; the larger of the two is kept).
fn rrw_readout_se(
    v: Value,
    e: &Estimate,
    curve: &AllanCurve,
    edf: &impl Fn(usize, NoiseType) -> f64,
) -> Value {
    let Method::SlopeReadout { tau_s, .. } = e.method else {
        return v;
    };
    match curve.tau_s.iter().position(|&t| t == tau_s) {
        Some(k) => Value {
            std_err: v
                .std_err
                .max(v.value * rel_se(edf, curve.m[k], NoiseType::RandomWalkFm)),
            ..v
        },
        None => v,
    }
}

/// The τ grid of every output's Allan analysis.
const GRID: TauGrid = TauGrid::Octave;

/// The fit plan for [`analyse`] of records of `samples` samples at `period_s`: every gyro
/// and every combined output of such a record is fitted with it.
pub(crate) fn plan(samples: usize, period_s: f64) -> FitPlan {
    FitPlan::for_record(samples, period_s, &GRID)
}

/// [`plan`] for `record`, its gaps included: every channel and combined output of it is
/// fitted with it.
pub(crate) fn plan_of(record: &Record) -> FitPlan {
    FitPlan::for_series(record.channel(0), &GRID)
}

/// [`plan`] for the records `model` simulates.
pub(crate) fn plan_for(model: &ArrayModel) -> FitPlan {
    plan(model.samples(), model.period_s())
}

/// Allan deviation (octave grid), both identifications, the Allan minimum and the Welch noise
/// density of `y`, with `plan` from [`plan`] for its length and period.
pub fn analyse(y: Series<'_>, plan: &FitPlan) -> Result<Output, AnalysisError> {
    Ok(analyse_in(y, plan, TauRange::default())?.0)
}

/// [`analyse`] with the noise-term fit over the τ of `range` ([`summarize_in`]), and the
/// Welch PSD.
pub fn analyse_in(
    y: Series<'_>,
    plan: &FitPlan,
    range: TauRange,
) -> Result<(Output, Psd), AnalysisError> {
    let (spectrum, edf) = (spectrum_of(y), oadev_edfs(y));
    output_of(summarize_in(y, &GRID, plan, range), spectrum, &edf)
}

/// [`analyse_in`] of a series given up: its spectrum, then its Allan curve in place.
pub(crate) fn analyse_owned(
    y: OwnedSeries,
    plan: &FitPlan,
    range: TauRange,
) -> Result<(Output, Psd), AnalysisError> {
    let (spectrum, edf) = (spectrum_of(y.as_series()), oadev_edfs(y.as_series()));
    output_of(summarize_owned(y, &GRID, plan, range), spectrum, &edf)
}

/// The Welch PSD of `y` and its noise density.
fn spectrum_of(y: Series<'_>) -> Result<(Psd, NoiseDensity), PsdError> {
    let psd = psd::welch(y, None)?;
    let nd = psd::level::noise_density_with_error(y, &psd, None)?;
    Ok((psd, nd))
}

/// The output from a series' `summary`, [`spectrum_of`] and EDFs (errors in that order).
fn output_of(
    summary: Result<ChannelSummary, SummaryError>,
    spectrum: Result<(Psd, NoiseDensity), PsdError>,
    edf: &impl Fn(usize, NoiseType) -> f64,
) -> Result<(Output, Psd), AnalysisError> {
    let summary = summary?;
    let curve = &summary.allan;
    let k = curve
        .tau_s
        .iter()
        .position(|&t| t == summary.bias_drift_tau_s)
        .unwrap_or(0);
    let m = curve.m[k];
    let rel = rel_se(edf, m, NoiseType::WhiteFm).max(rel_se(edf, m, NoiseType::RandomWalkFm));
    let drift = summary.bias_drift_deg_h;
    let (psd, nd) = spectrum?;
    let best = |t: Term| summary.best.get(t);
    let terms = RowTerms(RowTerm::ALL.map(|t| match t {
        RowTerm::Arw | RowTerm::BiasInstability => best(t.term()?).map(value),
        RowTerm::Rrw => best(Term::RateRandomWalk).map(|e| rrw_readout_se(value(e), e, curve, edf)),
        RowTerm::BiasDrift => Some(Value {
            value: drift,
            std_err: drift * rel,
            basis: Basis::AllanMinimum,
        }),
        RowTerm::NoiseDensity => Some(Value {
            value: nd.value,
            std_err: nd.std_err,
            basis: Basis::Welch,
        }),
    }));
    let output = Output {
        terms,
        bias_drift_tau_s: summary.bias_drift_tau_s,
        summary,
    };
    Ok((output, psd))
}

/// Mean of per-gyro values. Standard error √(Σ_ij s_i s_j c_ij²)/n: for jointly Gaussian
/// records with correlation c_ij, quadratic (Allan-variance) estimates are correlated by
/// c_ij², carried to first order to the deviations.
pub(crate) fn mean_of(values: &[Option<Value>], corr: &DMatrix<f64>) -> Option<Value> {
    let v: Vec<Value> = values.iter().copied().collect::<Option<_>>()?;
    let first = v.first()?.basis;
    let n = v.len() as f64;
    let mut var = 0.0;
    for (i, a) in v.iter().enumerate() {
        for (j, b) in v.iter().enumerate() {
            let c = corr[(i, j)];
            var += a.std_err * b.std_err * c * c;
        }
    }
    Some(Value {
        value: v.iter().map(|x| x.value).sum::<f64>() / n,
        std_err: libm::sqrt(var) / n,
        basis: v.iter().fold(first, |b, x| b.combine(x.basis)),
    })
}

/// The single gyro: each term averaged over the array's gyros.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SingleGyro {
    /// Number of gyros averaged.
    pub(crate) gyros: usize,
    /// Each row term's mean (`None` if any gyro's is unresolved).
    #[serde(flatten)]
    pub(crate) terms: RowTerms,
    /// What the standard errors of the means assume about the gyros' correlation.
    pub std_err_basis: String,
}

impl SingleGyro {
    /// Each row term of `outputs` averaged ([`mean_of`]). With a model, the standard errors of
    /// the means carry the model's correlations between the gyros ([`RowTerm::correlation`]);
    /// without one they assume independent gyros, and say so.
    pub(crate) fn of<'a>(
        outputs: impl Iterator<Item = &'a Output> + Clone,
        model: Option<&ArrayModel>,
    ) -> SingleGyro {
        let n = outputs.clone().count();
        SingleGyro {
            gyros: n,
            terms: RowTerms(RowTerm::ALL.map(|t| {
                let values: Vec<Option<Value>> =
                    outputs.clone().map(|o| o.terms.get(t).copied()).collect();
                mean_of(&values, &t.correlation(model, n))
            })),
            std_err_basis: match model {
                Some(_) => "the model's ARW and RRW correlations between the gyros".into(),
                None => "independent gyros (there is no model of their correlation)".into(),
            },
        }
    }

    /// Analyses each channel of `record` with `plan` and averages with the correlations of
    /// `model`: each gyro's analysis and their mean.
    pub(crate) fn measure(
        record: &Record,
        model: &ArrayModel,
        plan: &FitPlan,
    ) -> Result<(Vec<Output>, SingleGyro), AnalysisError> {
        let gyros = record
            .series()
            .map(|(_, y)| analyse(y, plan))
            .collect::<Result<Vec<_>, _>>()?;
        let single = SingleGyro::of(gyros.iter(), Some(model));
        Ok((gyros, single))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::allan::testdata::white;
    use crate::record::Gap;

    // A series given up is analysed to the bit as the one borrowed, gaps included.
    #[test]
    fn owned_output_is_the_borrowed_one() {
        let y: Vec<f64> = white(20_000, 0.3, 7)
            .iter()
            .scan(0.0, |w, v| {
                *w += 1e-3 * v;
                Some(v + *w + 2.0)
            })
            .collect();
        let gaps = [Gap {
            at: 7_001,
            missing: 5,
        }];
        let borrowed = Series::at_rate("y", &y, 100.0)
            .unwrap()
            .with_gaps(&gaps)
            .unwrap();
        let plan = FitPlan::for_series(borrowed, &GRID);
        let a = analyse_in(borrowed, &plan, TauRange::default()).unwrap();
        let owned = OwnedSeries::new("y", y.clone(), 100.0)
            .unwrap()
            .with_gaps(&gaps)
            .unwrap();
        let b = analyse_owned(owned, &plan, TauRange::default()).unwrap();
        assert_eq!(format!("{a:?}"), format!("{b:?}"));
    }
}
