//! Record-length planner: how long a static log must be to estimate a noise term to a
//! given precision, before any data are taken.
//!
//! The answer uses the estimators the analysis itself uses, on the model's own expected
//! curves, so that the predicted standard error is the one the analysis will report:
//! - ARW N, bias instability B and RRW K of gyro 1: the identify fit ([`fit`]) of the
//!   expected Allan curve of a record of n samples ([`model_curve`]: the model's σ(τ) on the
//!   octave grid, with Greenhall's EDF for the model's dominant term at each τ). On the exact
//!   curve the fit returns the model's terms, and its standard errors are those of the
//!   weighted least squares, (AᵀΣ⁻¹A)⁻¹ with the Allan estimates' covariance across τ.
//! - ρ between gyros 1 and 2: the Allan-covariance method ([`allan_method_on`]) on the pair's
//!   expected Allan covariance curves R/τ + Qτ/3 (plus each gyro's own terms on its
//!   variance), with its analytic standard error (Isserlis' theorem, the delta method).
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
use crate::analysis::identify::{fit, FitPlan, NoiseTerms, Term, SIGNIFICANCE};
use crate::catalogue::{name_traits, Catalogue};
use crate::model::ArrayModel;
use crate::units;

pub mod resolution;

/// The term to plan for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlanTerm {
    /// Angle random walk N of gyro 1, °/√h (relative precision).
    Arw,
    /// Bias instability B of gyro 1, °/h (relative precision).
    BiasInstability,
    /// Rate random walk K of gyro 1, °/h^1.5 (relative precision).
    Rrw,
    /// RRW correlation ρ between gyros 1 and 2 (absolute precision).
    Rho,
}

impl Catalogue for PlanTerm {
    const KIND: &'static str = "term";
    const ALL: &'static [PlanTerm] = &[
        PlanTerm::Arw,
        PlanTerm::BiasInstability,
        PlanTerm::Rrw,
        PlanTerm::Rho,
    ];

    fn name(self) -> &'static str {
        match self {
            PlanTerm::Arw => "arw",
            PlanTerm::BiasInstability => "bi",
            PlanTerm::Rrw => "rrw",
            PlanTerm::Rho => "rho",
        }
    }

    fn label(self) -> &'static str {
        match self {
            PlanTerm::Arw => "angle random walk N of gyro 1 (relative standard error)",
            PlanTerm::BiasInstability => "bias instability B of gyro 1 (relative standard error)",
            PlanTerm::Rrw => "rate random walk K of gyro 1 (relative standard error)",
            PlanTerm::Rho => "RRW correlation ρ of gyros 1 and 2 (absolute standard error)",
        }
    }
}

name_traits!(PlanTerm);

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
        what: &'static str,
    },
    /// ρ needs two gyros.
    #[error("term rho: the model has {0} gyro; a correlation needs at least 2")]
    OneGyro(usize),
}

/// The most samples a planned record may have (2³¹: a length every build can index).
pub(crate) const MAX_SAMPLES: usize = 1 << 31;

/// The one-sided 95 % normal quantile.
const Z95_ONE_SIDED: f64 = 1.644_853_626_951_472_2;

/// Shortest record tried.
const MIN_SAMPLES: usize = 64;

/// A record-length plan.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Plan {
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

const BASIS_TERMS: &str = "the identify fit's standard error on the model's expected Allan curve (octave τ grid, Greenhall's EDF for the dominant term at each τ, the estimates' covariance across τ)";
const BASIS_RHO: &str = "the Allan-covariance method's analytic standard error on the model's expected Allan covariances of gyros 1 and 2 (octave τ grid, Isserlis' theorem, the delta method)";

/// Gyro `i`'s terms as a power-law Allan variance model (internal units).
fn power_law(model: &ArrayModel, i: usize) -> PowerLawModel {
    let q = model.angle_quantization()[i];
    let b = model.bias_instability()[i];
    let r = model.rate_ramp()[i];
    PowerLawModel {
        quantization: 3.0 * q * q,
        white: model.arw()[i] * model.arw()[i],
        flicker: 2.0 * core::f64::consts::LN_2 / core::f64::consts::PI * b * b,
        random_walk: model.rrw()[i] * model.rrw()[i] / 3.0,
        ramp: r * r / 2.0,
    }
}

/// The standard error of `term` that the analysis of a static record of `samples` samples
/// of `model` would report, in the term's unit; `None` where the estimator would not resolve
/// the term at that length (or the record is too short for its grid).
#[cfg(test)]
pub(crate) fn predicted_std_err(model: &ArrayModel, term: PlanTerm, samples: usize) -> Option<f64> {
    predicted_std_err_in(model, term, samples, &mut PlanCache::default())
}

/// What the planner keeps between the lengths it tries and the terms it plans for, for one
/// model: the fit plans' integrals (by τ₀), and each length's fitted terms (the same fit
/// serves ARW, bias instability and RRW). The results are the same bits as without it.
#[derive(Debug, Default)]
pub(crate) struct PlanCache {
    integrals: PairIntegrals,
    /// The model the fits are of: gyro 1's power-law coefficients and τ₀, as bits.
    model: Option<([u64; 5], u64)>,
    /// The fitted terms at each length (`None`: no fit).
    fits: BTreeMap<usize, Option<NoiseTerms>>,
}

/// [`predicted_std_err`], with what `cache` keeps.
fn predicted_std_err_in(
    model: &ArrayModel,
    term: PlanTerm,
    samples: usize,
    cache: &mut PlanCache,
) -> Option<f64> {
    let t0 = model.period_s();
    let grid = TauGrid::Octave;
    if term == PlanTerm::Rho {
        let plan = FitPlan::for_record_in(samples, t0, &grid, &mut cache.integrals);
        if plan.cluster_sizes().is_empty() {
            return None;
        }
        return rho_std_err(model, samples, &plan);
    }
    let own = power_law(model, 0);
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
    );
    if cache.model != Some(key) {
        cache.model = Some(key);
        cache.fits.clear();
    }
    let terms = match cache.fits.get(&samples) {
        Some(terms) => terms,
        None => {
            let plan = FitPlan::for_record_in(samples, t0, &grid, &mut cache.integrals);
            let terms = (!plan.cluster_sizes().is_empty())
                .then(|| model_curve(&own, samples, t0, &grid).ok())
                .flatten()
                .and_then(|curve| fit(&curve, &plan).ok())
                .map(|(terms, _)| terms);
            cache.fits.entry(samples).or_insert(terms)
        }
    };
    terms.as_ref()?.get(term.term()?).map(|e| e.std_err)
}

/// The Allan-covariance estimator's standard error of ρ₁₂ on the pair's expected curves.
fn rho_std_err(model: &ArrayModel, samples: usize, plan: &FitPlan) -> Option<f64> {
    let t0 = model.period_s();
    let r = model.arw_covariance();
    let q = model.rrw_covariance();
    let own: Vec<PowerLawModel> = (0..2).map(|i| power_law(model, i)).collect();
    let ms = plan.cluster_sizes();
    let curve = |i: usize, j: usize| {
        let tau_s: Vec<f64> = ms.iter().map(|&m| m as f64 * t0).collect();
        let value = tau_s
            .iter()
            .map(|&t| {
                // The white and RRW parts from the covariances (their correlation
                // included); each gyro's other terms on its own variance only.
                let mut v = r[(i, j)] / t + q[(i, j)] * t / 3.0;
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
/// `term` to standard error `precision` (see the module docs).
///
/// # Errors
/// A precision outside (0, 1), a term the model does not have, ρ of a one-gyro model.
pub fn plan(model: &ArrayModel, term: PlanTerm, precision: f64) -> Result<Plan, PlanError> {
    plan_in(model, term, precision, &mut PlanCache::default())
}

/// [`plan`], with what `cache` keeps ([`PlanCache`]): the search tries some thirty lengths,
/// whose octave grids share most pairs of cluster sizes, and the terms of one model try the
/// same lengths.
pub(crate) fn plan_in(
    model: &ArrayModel,
    term: PlanTerm,
    precision: f64,
    cache: &mut PlanCache,
) -> Result<Plan, PlanError> {
    if !(precision > 0.0 && precision < 1.0) {
        return Err(PlanError::Precision(precision));
    }
    let value = match term {
        PlanTerm::Arw => units::arw_from_internal(model.arw()[0]),
        PlanTerm::BiasInstability => units::bias_from_internal(model.bias_instability()[0]),
        PlanTerm::Rrw => units::rrw_from_internal(model.rrw()[0]),
        PlanTerm::Rho => {
            if model.gyros() < 2 {
                return Err(PlanError::OneGyro(model.gyros()));
            }
            model.rrw_correlation()[(1, 0)]
        }
    };
    let zero = |what| PlanError::NoTerm { term, what };
    match term {
        PlanTerm::Arw if value == 0.0 => return Err(zero("ARW of gyro 1")),
        PlanTerm::BiasInstability if value == 0.0 => {
            return Err(zero("bias instability of gyro 1"))
        }
        PlanTerm::Rrw if value == 0.0 => return Err(zero("RRW of gyro 1")),
        PlanTerm::Rho if model.rrw()[0] == 0.0 || model.rrw()[1] == 0.0 => {
            return Err(zero("RRW of gyro 1 or 2 (ρ correlates the RRW)"))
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
    let mut meets =
        |n: usize| predicted_std_err_in(model, term, n, cache).filter(|&se| se <= needed);
    let gyros_used = if term == PlanTerm::Rho { 2 } else { 1 };
    if model.gauss_markov_sigma()[..gyros_used]
        .iter()
        .any(|&s| s > 0.0)
    {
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
