//! Record-length planner: how long a static log must be to estimate a noise term to a
//! given precision, before any data are taken, for every output of the array ([`plan`]):
//! each gyro and the combined output for ARW, bias instability and RRW, each pair for ρ.
//!
//! The answer uses the estimators the analysis itself uses, on the model's own expected
//! curves, so that the predicted standard error is the one the analysis will report:
//! - ARW N, bias instability B and RRW K of an output: the identify fit ([`fit`]) of the
//!   expected Allan curve of a record of n samples ([`model_curve`]: the model's σ(τ) on the
//!   octave grid, with Greenhall's EDF for the model's dominant term at each τ), over the
//!   points in the τ range asked (as `analyse --tau-min/--tau-max` fits). On the exact
//!   curve the fit returns the model's terms, and its standard errors are those of the
//!   weighted least squares, (AᵀΣ⁻¹A)⁻¹ with the Allan estimates' covariance across τ. The
//!   combined output is the optimal combination cᵀy, c = Q_b⁻¹1/(1ᵀQ_b⁻¹1) (the Kalman
//!   virtual gyro's weights at low frequency, docs/model.md §4): its white and RRW variances
//!   are cᵀRc and cᵀQ_bc, its other terms the c-weighted sums of the gyros' (taken as
//!   independent; a rate ramp adds linearly).
//! - ρ of a pair: the Allan-covariance method ([`allan_method_on`]) on the pair's
//!   expected Allan covariance curves R/τ + Qτ/3 (plus each gyro's own terms on its
//!   variance), with its analytic standard error (Isserlis' theorem, the delta method). The
//!   analysis estimates ρ over every τ, so the τ range does not apply to it.
//!
//! The shortest record whose predicted standard error is at most the precision (relative
//! for N, B, K; absolute for ρ) is found by doubling the length and then bisecting to 0.5 %.
//! The octave grid gains a τ point at each doubling, so the error does not fall smoothly
//! with length; the answer is the first length found where it is met. Terms the power-law
//! model does not hold (a Gauss–Markov bias) are left out of the prediction, and the plan
//! says so.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::analysis::allan::{model_curve, AllanCovCurve, PowerLawModel, TauGrid};
use crate::analysis::correlation::allan_method_on;
use crate::analysis::identify::spectral::PairIntegrals;
use crate::analysis::identify::{fit_in, FitPlan, NoiseTerms, TauRange, Term, SIGNIFICANCE};
use crate::catalogue::{catalogue, Catalogue};
use crate::fusion::theory;
use crate::model::ArrayModel;
use crate::units;
use nalgebra::DVector;

mod array;
pub mod resolution;

pub use array::{plan, ArrayPlan};

catalogue! {
    /// The term to plan for.
    pub enum PlanTerm: "term" {
        Arw => "arw", "angle random walk N (relative standard error)";
        BiasInstability => "bi", "bias instability B (relative standard error)";
        Rrw => "rrw", "rate random walk K (relative standard error)";
        Rho => "rho", "RRW correlation ρ of a pair (absolute standard error)";
    }
}

impl PlanTerm {
    /// The noise term it is (`None` for ρ).
    pub(crate) fn term(self) -> Option<Term> {
        match self {
            PlanTerm::Arw => Some(Term::AngleRandomWalk),
            PlanTerm::BiasInstability => Some(Term::BiasInstability),
            PlanTerm::Rrw => Some(Term::RateRandomWalk),
            PlanTerm::Rho => None,
        }
    }

    /// The unit of the term's value.
    pub(crate) fn unit(self) -> &'static str {
        self.term().map_or("", Term::unit)
    }

    /// Whether the precision is relative to the value (else absolute).
    pub fn relative(self) -> bool {
        self != PlanTerm::Rho
    }
}

/// Why no plan could be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The precision is not in (0, 1).
    #[error("precision: {0} is not allowed; give a standard error between 0 and 1 (exclusive), e.g. 0.05 for 5 %")]
    Precision(f64),
    /// The model has no such term to estimate.
    #[error("term {term}: the model's {what} is zero; there is nothing to estimate")]
    NoTerm {
        /// The term's name.
        term: PlanTerm,
        /// What is zero, in words.
        what: String,
    },
    /// ρ needs two gyros.
    #[error("term rho: the model has {0} gyro; a correlation needs at least 2")]
    OneGyro(usize),
    /// The τ range is not a range of positive τ.
    #[error("tau range: τ from {min} s to {max} s is not a range; give 0 < tau-min < tau-max (s), or leave either open")]
    TauRange {
        /// Its lower end, s (NaN when open).
        min: f64,
        /// Its upper end, s (NaN when open).
        max: f64,
    },
}

/// Which output of the array a plan is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    /// Gyro i (0-based).
    Gyro(usize),
    /// The optimal combination of every gyro (see the module docs).
    Combined,
    /// The pair (i, j), i > j, for ρ.
    Pair(usize, usize),
}

impl Target {
    /// Its name for a reader (gyros counted from 1).
    pub(crate) fn name(self) -> String {
        match self {
            Target::Gyro(i) => format!("gyro {}", i + 1),
            Target::Combined => "combined (optimal weights)".into(),
            Target::Pair(i, j) => format!("gyros {}–{}", j + 1, i + 1),
        }
    }

    /// The gyros it draws on.
    fn gyros(self, n: usize) -> Vec<usize> {
        match self {
            Target::Gyro(i) => vec![i],
            Target::Combined => (0..n).collect(),
            Target::Pair(i, j) => vec![j, i],
        }
    }
}

/// The most samples a planned record may have (2³¹: a length every build can index).
pub(crate) const MAX_SAMPLES: usize = 1 << 31;

/// The one-sided 95 % normal quantile.
const Z95_ONE_SIDED: f64 = 1.644_853_626_951_472_2;

/// Shortest record tried.
const MIN_SAMPLES: usize = 64;

/// A record-length plan for one output.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Plan {
    /// The output planned for: `gyro 1`, …, `combined (optimal weights)`, or a pair
    /// `gyros 1–2` for ρ.
    pub output: String,
    /// The term planned for.
    pub(crate) term: PlanTerm,
    /// What it is, in words.
    pub label: &'static str,
    /// The term's value in the model, in `unit`.
    pub value: f64,
    /// Unit of `value` and `std_err` (empty for ρ).
    pub unit: &'static str,
    /// The standard error asked for: relative to `value` for N, B and K, absolute for ρ.
    pub precision: f64,
    /// Sample rate of the planned record, Hz (the model's).
    pub sample_rate_hz: f64,
    /// Shortest record found that meets `precision`, s; `None` when none up to
    /// [`MAX_SAMPLES`] does.
    pub duration_s: Option<f64>,
    /// Its samples.
    pub samples: Option<usize>,
    /// The predicted standard error at that length, in `unit`.
    pub std_err: Option<f64>,
    /// How the standard error is predicted, in words.
    pub basis: &'static str,
    /// What the user should know: terms left out of the prediction, why no length meets it.
    pub notes: Vec<String>,
}

const BASIS_TERMS: &str = "the identify fit's standard error on the model's expected Allan curve of each output, over the τ range asked (octave τ grid, Greenhall's EDF for the dominant term at each τ, the estimates' covariance across τ)";
const BASIS_RHO: &str = "the Allan-covariance method's analytic standard error on the model's expected Allan covariances of each pair (octave τ grid, Isserlis' theorem, the delta method)";

/// Gyro `i`'s terms as a power-law Allan variance model (internal units).
fn power_law(model: &ArrayModel, i: usize) -> PowerLawModel {
    output_model(model, Target::Gyro(i)).power_law()
}

/// An output's terms (internal units): ARW N, bias instability B, RRW K, angle quantization
/// Q, rate ramp R.
#[derive(Clone, Copy, Debug, PartialEq)]
struct OutputTerms {
    arw: f64,
    bi: f64,
    rrw: f64,
    quantization: f64,
    ramp: f64,
}

impl OutputTerms {
    fn power_law(&self) -> PowerLawModel {
        PowerLawModel {
            quantization: 3.0 * self.quantization * self.quantization,
            white: self.arw * self.arw,
            flicker: 2.0 * core::f64::consts::LN_2 / core::f64::consts::PI * self.bi * self.bi,
            random_walk: self.rrw * self.rrw / 3.0,
            ramp: self.ramp * self.ramp / 2.0,
        }
    }
}

/// The optimal combination's weights c = Q_b⁻¹1/(1ᵀQ_b⁻¹1); on the white-noise covariance
/// when the model has no RRW (Q_b = 0), the mean's 1/N if neither is definite.
fn combined_weights(model: &ArrayModel) -> DVector<f64> {
    let n = model.gyros();
    theory::optimal_weights(&model.rrw_covariance())
        .or_else(|_| theory::optimal_weights(&model.arw_covariance()))
        .unwrap_or_else(|_| DVector::from_element(n, 1.0 / n as f64))
}

/// The terms of output `target` (a gyro, or the combined output of the module docs).
fn output_model(model: &ArrayModel, target: Target) -> OutputTerms {
    match target {
        Target::Gyro(i) | Target::Pair(i, _) => OutputTerms {
            arw: model.arw()[i],
            bi: model.bias_instability()[i],
            rrw: model.rrw()[i],
            quantization: model.angle_quantization()[i],
            ramp: model.rate_ramp()[i],
        },
        Target::Combined => {
            let c = combined_weights(model);
            let quad = |m: &nalgebra::DMatrix<f64>| libm::sqrt((c.transpose() * m * &c)[(0, 0)]);
            let independent =
                |v: &[f64]| libm::sqrt(c.iter().zip(v).map(|(w, x)| (w * x).powi(2)).sum::<f64>());
            OutputTerms {
                arw: quad(&model.arw_covariance()),
                bi: independent(model.bias_instability()),
                rrw: quad(&model.rrw_covariance()),
                quantization: independent(model.angle_quantization()),
                ramp: c.iter().zip(model.rate_ramp()).map(|(w, r)| w * r).sum(),
            }
        }
    }
}

/// The standard error of `term` that the analysis of a static record of `samples` samples
/// of `model` would report, in the term's unit; `None` where the estimator would not resolve
/// the term at that length (or the record is too short for its grid).
#[cfg(test)]
pub(crate) fn predicted_std_err(model: &ArrayModel, term: PlanTerm, samples: usize) -> Option<f64> {
    let target = match term {
        PlanTerm::Rho => Target::Pair(1, 0),
        _ => Target::Gyro(0),
    };
    predicted_std_err_in(
        model,
        term,
        target,
        samples,
        TauRange::default(),
        &mut PlanCache::default(),
    )
}

/// What the planner keeps between the lengths it tries and the terms it plans for: the fit
/// plans' integrals (by τ₀), and each output's fitted terms at each length and τ range (the
/// same fit serves ARW, bias instability and RRW). The results are the same bits as without
/// it.
#[derive(Debug, Default)]
pub(crate) struct PlanCache {
    integrals: PairIntegrals,
    /// The fitted terms (`None`: no fit) by the output's power-law coefficients, τ₀, the τ
    /// range (as bits) and the length.
    fits: BTreeMap<FitKey, Option<NoiseTerms>>,
}

type FitKey = ([u64; 5], u64, [Option<u64>; 2], usize);

/// [`predicted_std_err`], with what `cache` keeps.
fn predicted_std_err_in(
    model: &ArrayModel,
    term: PlanTerm,
    target: Target,
    samples: usize,
    range: TauRange,
    cache: &mut PlanCache,
) -> Option<f64> {
    let t0 = model.period_s();
    let grid = TauGrid::Octave;
    if let Target::Pair(i, j) = target {
        let plan = FitPlan::for_record_in(samples, t0, &grid, &mut cache.integrals);
        if plan.cluster_sizes().is_empty() {
            return None;
        }
        return rho_std_err(model, (i, j), samples, &plan);
    }
    let own = output_model(model, target).power_law();
    let key = (
        [
            own.quantization,
            own.white,
            own.flicker,
            own.random_walk,
            own.ramp,
        ]
        .map(f64::to_bits),
        t0.to_bits(),
        [range.min_s, range.max_s].map(|v| v.map(f64::to_bits)),
        samples,
    );
    let terms = match cache.fits.get(&key) {
        Some(terms) => terms,
        None => {
            let plan = FitPlan::for_record_in(samples, t0, &grid, &mut cache.integrals);
            let terms = (!plan.cluster_sizes().is_empty())
                .then(|| model_curve(&own, samples, t0, &grid).ok())
                .flatten()
                .and_then(|curve| fit_in(&curve, &plan, range).ok())
                .map(|(terms, _)| terms);
            cache.fits.entry(key).or_insert(terms)
        }
    };
    terms.as_ref()?.get(term.term()?).map(|e| e.std_err)
}

/// The Allan-covariance estimator's standard error of ρ_ij on the pair's expected curves.
fn rho_std_err(
    model: &ArrayModel,
    (gi, gj): (usize, usize),
    samples: usize,
    plan: &FitPlan,
) -> Option<f64> {
    let t0 = model.period_s();
    let idx = [gj, gi];
    let (full_r, full_q) = (model.arw_covariance(), model.rrw_covariance());
    let r = |a: usize, b: usize| full_r[(idx[a], idx[b])];
    let q = |a: usize, b: usize| full_q[(idx[a], idx[b])];
    let own: Vec<PowerLawModel> = idx.iter().map(|&i| power_law(model, i)).collect();
    let ms = plan.cluster_sizes();
    let curve = |i: usize, j: usize| {
        let tau_s: Vec<f64> = ms.iter().map(|&m| m as f64 * t0).collect();
        let value = tau_s
            .iter()
            .map(|&t| {
                // The white and RRW parts from the covariances (their correlation
                // included); each gyro's other terms on its own variance only.
                let mut v = r(i, j) / t + q(i, j) * t / 3.0;
                if i == j {
                    let p = &own[i];
                    v += p.quantization / (t * t) + p.flicker + p.ramp * t * t;
                }
                v
            })
            .collect();
        AllanCovCurve {
            tau_s,
            m: ms.to_vec(),
            value,
            n_terms: ms.iter().map(|&m| samples + 1 - 2 * m).collect(),
        }
    };
    let curves = vec![vec![curve(0, 0)], vec![curve(1, 0), curve(1, 1)]];
    let est = allan_method_on(&curves, samples, 2, plan).ok()?;
    est.std_err.as_ref().map(|se| se[1][0])
}

/// The shortest static record of `model` (at its sample rate) whose analysis estimates
/// `term` of the output `output` to standard error `precision`, fitting over `range` (see
/// the module docs), with what `cache` keeps ([`PlanCache`]): the search tries some thirty
/// lengths, whose octave grids share most pairs of cluster sizes, and the terms of one
/// model try the same lengths.
///
/// # Errors
/// A precision outside (0, 1), a term the output does not have, ρ of a one-gyro model.
pub(crate) fn plan_in(
    model: &ArrayModel,
    term: PlanTerm,
    output: Target,
    precision: f64,
    range: TauRange,
    cache: &mut PlanCache,
) -> Result<Plan, PlanError> {
    if !(precision > 0.0 && precision < 1.0) {
        return Err(PlanError::Precision(precision));
    }
    let own = output_model(model, output);
    let value = match (term, output) {
        (PlanTerm::Rho, Target::Pair(i, j)) => model.rrw_correlation()[(i, j)],
        (PlanTerm::Rho, _) => return Err(PlanError::OneGyro(model.gyros())),
        (PlanTerm::Arw, _) => units::arw_from_internal(own.arw),
        (PlanTerm::BiasInstability, _) => units::bias_from_internal(own.bi),
        (PlanTerm::Rrw, _) => units::rrw_from_internal(own.rrw),
    };
    let name = output.name();
    let zero = |what: &str| PlanError::NoTerm {
        term,
        what: format!("{what} of {name}"),
    };
    match (term, output) {
        (PlanTerm::Arw, _) if value == 0.0 => return Err(zero("ARW")),
        (PlanTerm::BiasInstability, _) if value == 0.0 => return Err(zero("bias instability")),
        (PlanTerm::Rrw, _) if value == 0.0 => return Err(zero("RRW")),
        (PlanTerm::Rho, Target::Pair(i, j)) if model.rrw()[i] == 0.0 || model.rrw()[j] == 0.0 => {
            return Err(zero("RRW (which ρ correlates) of one gyro"))
        }
        _ => {}
    }
    let mut notes = Vec::new();
    let target = if term.relative() {
        precision * value.abs()
    } else {
        precision
    };
    // A term is reported only when its σ² coefficient is SIGNIFICANCE standard errors or
    // more; a length where that is a coin toss is no plan. The coefficient's relative error
    // is twice the value's, so the value's relative error must be at most
    // 1/(2(SIGNIFICANCE + z₉₅)) for the term to be resolved in 95 % of records.
    let resolvable = if term.relative() {
        value.abs() / (2.0 * (SIGNIFICANCE + Z95_ONE_SIDED))
    } else {
        f64::INFINITY
    };
    let needed = target.min(resolvable);
    if needed < target {
        notes.push(format!(
            "the length is set by resolving the term, not by the precision asked: {} is reported only at {SIGNIFICANCE} standard errors of its σ² coefficient or more, which 95 % of records of this length reach (a relative standard error of {} or less)",
            term.name(),
            crate::format::sig(resolvable / value.abs(), 3)
        ));
    }
    let mut meets = |n: usize| {
        predicted_std_err_in(model, term, output, n, range, cache).filter(|&se| se <= needed)
    };
    let gm = model.gauss_markov_sigma();
    if output.gyros(model.gyros()).iter().any(|&i| gm[i] > 0.0) {
        notes.push("the Gauss–Markov bias is not in the prediction (the planner models power-law noise only): a record long against its correlation time is assumed".into());
    }
    // Double until met, then bisect between the last failing and the first meeting length.
    let mut hi = MIN_SAMPLES;
    let mut found = meets(hi);
    while found.is_none() && hi < MAX_SAMPLES {
        hi = (hi * 2).min(MAX_SAMPLES);
        found = meets(hi);
    }
    let found = found.map(|mut se| {
        let mut lo = if hi == MIN_SAMPLES { hi } else { hi / 2 };
        while hi - lo > (hi / 200).max(1) {
            let mid = lo + (hi - lo) / 2;
            match meets(mid) {
                Some(s) => {
                    hi = mid;
                    se = s;
                }
                None => lo = mid,
            }
        }
        (hi, se)
    });
    if found.is_none() {
        notes.push(format!(
            "no record up to {MAX_SAMPLES} samples ({} s) reaches this precision: the estimator does not resolve the term, or its error falls too slowly; ask for a coarser precision",
            crate::format::number(MAX_SAMPLES as f64 * model.period_s(), 3)
        ));
    }
    Ok(Plan {
        output: name,
        term,
        label: term.label(),
        value,
        unit: term.unit(),
        precision,
        sample_rate_hz: model.sample_rate_hz(),
        duration_s: found.map(|(n, _)| n as f64 * model.period_s()),
        samples: found.map(|(n, _)| n),
        std_err: found.map(|(_, se)| se),
        basis: if term == PlanTerm::Rho {
            BASIS_RHO
        } else {
            BASIS_TERMS
        },
        notes,
    })
}

#[cfg(test)]
mod tests;
