//! Gyro noise terms from an Allan deviation curve (IEEE Std 952-1997 Annex C; paper
//! §5; docs/model.md §5):
//!
//! σ²(τ) = 3Q²/τ² + N²/τ + (2 ln 2/π) B² + K²τ/3 + R²τ²/2
//!
//! with quantization Q, angle random walk N, bias instability B, rate random walk K
//! and rate ramp R. Two estimates are offered:
//! - [`read_out`], the paper's method: N on the −½-slope line at τ = 1 s, K on the
//!   +½-slope line at τ = 3 s, B = σ_min/0.664;
//! - [`fit`], a generalized non-negative least-squares fit of the model over all τ (or a
//!   τ range the user chooses, [`TauRange`]), the better estimate, with a test of whether
//!   the model fits; where the five terms do not, the fit tries them with a first-order
//!   Gauss–Markov term (σ, τc), as GMWM does.
//!
//! Values are reported in the paper's units (converted with [`crate::units`]):
//! Q in ° (σ in °/s times τ in s), N in °/√h, B in °/h, K in °/h/√h, R in °/h².
//! The terms are keyed by [`Term`]; one that the data do not determine has no estimate, and
//! [`NoiseTerms::unresolved`] says why; nothing is invented.

#[cfg(test)]
mod coverage;
mod fit;
mod gls;
pub mod markov;
mod noise_terms;
mod plan;
mod readout;
mod reason;
pub(crate) mod spectral;
mod term;
#[cfg(test)]
mod tests;

pub use fit::{fit, FitSummary, ModelCurve};
pub(crate) use fit::{ADEQUACY, SIGNIFICANCE};
pub(crate) use noise_terms::NoiseTerms;
pub use plan::FitPlan;
pub use readout::read_out;
pub(crate) use reason::{Reason, Unresolved};
pub use term::{Estimate, Method, Term, BIAS_INSTABILITY_FACTOR};

use crate::analysis::allan::AllanCurve;
use crate::format::Action;
use serde::{Deserialize, Serialize};

/// Both estimates of the noise terms.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Identification {
    /// The paper's read-outs (N, B, K only).
    pub(crate) readout: NoiseTerms,
    /// The weighted least-squares fit of the model reported ([`fit`]).
    pub(crate) fit: NoiseTerms,
    /// Diagnostics of that fit.
    pub fit_summary: FitSummary,
    /// Its Allan deviation at the fitted τ, with band and residuals.
    pub model: ModelCurve,
    /// Every model tried, the five-term model first.
    pub(crate) models_tried: Vec<FitSummary>,
    /// The τ range fitted.
    pub(crate) tau_range: TauRange,
    /// When no model fits: the smallest τ from which the five-term model does (the fit's
    /// range cut from below), if any.
    pub suggested_tau_min_s: Option<f64>,
    /// When no range was asked for and no model fits the whole curve: those models, tried
    /// first; the fit is then over the range the rule of [`identify_in`] chose.
    pub(crate) whole_curve: Vec<FitSummary>,
}

impl Identification {
    /// Which model fits, or that none does, in words.
    pub fn verdict(&self) -> String {
        let quality = |s: &FitSummary| {
            if s.dof == 0 {
                format!("{} has no degree of freedom left to test it", s.model)
            } else {
                format!(
                    "{} {} (χ²/dof = {}, {} % limit {}, {} dof)",
                    s.model,
                    if s.adequate { "fits" } else { "does not fit" },
                    crate::format::sig(s.chi2_per_dof, 3),
                    ADEQUACY * 100.0,
                    crate::format::sig(s.chi2_limit_per_dof, 3),
                    s.dof
                )
            }
        };
        let mut text = self
            .models_tried
            .iter()
            .map(quality)
            .collect::<Vec<_>>()
            .join("; ");
        if let (Some(t), false) = (self.tau_range.min_s, self.whole_curve.is_empty()) {
            let whole: Vec<_> = self.whole_curve.iter().map(quality).collect();
            text = format!(
                "over the whole curve {}, so the fit starts at τ = {} s, the shortest τ from \
                 which the five-term model fits (what lies below is most often the sensor's \
                 own output filter): {text}",
                whole.join(" and "),
                crate::format::sig(t, 3),
            );
        }
        if self.models_tried.len() == 1 && !self.models_tried[0].adequate {
            text.push_str("; no Gauss–Markov term improves it");
        }
        if !self.fit_summary.adequate {
            text.push_str("; no fitted term is resolved");
            match self.suggested_tau_min_s {
                Some(t) => text.push_str(&format!(
                    "; the five-term model fits the points from τ = {} s up (fit from there: {})",
                    crate::format::sig(t, 3),
                    Action::FitFrom(t),
                )),
                None => text.push_str(&format!(
                    "; no τ range cut from below fits either (choose one: {})",
                    Action::ChooseRange
                )),
            }
        }
        text
    }
}

/// The τ range a fit uses (s); `None` ends are open.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TauRange {
    /// Smallest τ fitted, s.
    pub min_s: Option<f64>,
    /// Largest τ fitted, s.
    pub max_s: Option<f64>,
}

impl TauRange {
    fn contains(&self, tau_s: f64) -> bool {
        self.min_s.is_none_or(|lo| tau_s >= lo) && self.max_s.is_none_or(|hi| tau_s <= hi)
    }

    /// Indices of the points of `curve` inside the range.
    fn inside(&self, curve: &AllanCurve) -> Result<Vec<usize>, IdentifyError> {
        let keep: Vec<usize> = (0..curve.tau_s.len())
            .filter(|&i| self.contains(curve.tau_s[i]))
            .collect();
        if keep.len() < 3 {
            return Err(IdentifyError::EmptyRange {
                points: keep.len(),
                first_s: curve.tau_s.first().copied().unwrap_or(f64::NAN),
                last_s: curve.tau_s.last().copied().unwrap_or(f64::NAN),
            });
        }
        Ok(keep)
    }
}

/// The points `keep` of `curve`.
fn pick(curve: &AllanCurve, keep: &[usize]) -> AllanCurve {
    let f = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<_>>();
    AllanCurve {
        tau_s: f(&curve.tau_s),
        m: keep.iter().map(|&i| curve.m[i]).collect(),
        adev: f(&curve.adev),
        lo: f(&curve.lo),
        hi: f(&curve.hi),
        n_terms: keep.iter().map(|&i| curve.n_terms[i]).collect(),
        edf: f(&curve.edf),
        noise: keep.iter().map(|&i| curve.noise[i]).collect(),
        noise_basis: keep.iter().map(|&i| curve.noise_basis[i]).collect(),
    }
}

/// [`fit`] of the points of `curve` inside `range` (`plan` the whole curve's), as
/// [`identify_in`] fits them.
///
/// # Errors
/// A range with fewer than 3 points, or as [`fit`].
pub(crate) fn fit_in(
    curve: &AllanCurve,
    plan: &FitPlan,
    range: TauRange,
) -> Result<(NoiseTerms, FitSummary), IdentifyError> {
    let keep = range.inside(curve)?;
    fit(&pick(curve, &keep), &plan.subset(&keep))
}

/// Points the fit keeps at least when it looks for a shorter range that fits.
const SUGGESTION_MIN_POINTS: usize = 6;

/// The smallest τ from which the five-term model fits `curve` (on the points from there
/// up), if one leaves at least [`SUGGESTION_MIN_POINTS`] points; for a user whose model does
/// not fit because of what happens at short τ (a sensor's internal filter).
fn suggest_tau_min(curve: &AllanCurve, plan: &FitPlan) -> Option<f64> {
    let n = curve.tau_s.len();
    (1..n.saturating_sub(SUGGESTION_MIN_POINTS - 1)).find_map(|k| {
        let keep: Vec<usize> = (k..n).collect();
        let sub = pick(curve, &keep);
        let fits = fit::fit_models_five(&sub, &plan.subset(&keep)).ok()?;
        fits.summary.adequate.then_some(curve.tau_s[k])
    })
}

/// Why a curve cannot be analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// The curve has no point.
    #[error("allan curve: no τ point; compute it over a longer record")]
    EmptyCurve,
    /// A field of the curve has a different length from `tau_s`.
    #[error(
        "allan curve: {field} has {len} entries but tau_s has {expected}; all fields need one entry per τ"
    )]
    LengthMismatch {
        /// Field name.
        field: &'static str,
        /// Its length.
        len: usize,
        /// Length of `tau_s`.
        expected: usize,
    },
    /// A value is not finite and positive.
    #[error(
        "allan curve: {field}[{index}] = {value}; it must be finite and > 0 (a zero Allan deviation means a constant record)"
    )]
    InvalidValue {
        /// Field name.
        field: &'static str,
        /// Index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// `tau_s[index]/m[index]` differs from the sample period τ₀ = `tau_s[0]/m[0]`,
    /// or m is 0.
    #[error(
        "allan curve: tau_s[{index}]/m[{index}] is not the sample period tau_s[0]/m[0] (or m is 0); τ must be m·τ0"
    )]
    InconsistentTau {
        /// Index of the first inconsistent point.
        index: usize,
    },
    /// A τ range keeps fewer than 3 curve points.
    #[error(
        "tau range: {points} Allan curve point(s) inside it, at least 3 needed; the curve runs from τ = {first_s} s to {last_s} s"
    )]
    EmptyRange {
        /// Points inside.
        points: usize,
        /// First τ of the curve, s.
        first_s: f64,
        /// Last τ, s.
        last_s: f64,
    },
    /// `tau_s` is not strictly increasing.
    #[error(
        "allan curve: tau_s[{index}] is not above tau_s[{}]; τ must be strictly increasing",
        .index - 1
    )]
    TauNotIncreasing {
        /// Index of the first τ not above its predecessor.
        index: usize,
    },
}

/// Checks that `curve` has consistent, finite, positive entries and increasing τ,
/// and returns its sample period τ₀ = τ/m.
pub(crate) fn check_curve(curve: &AllanCurve) -> Result<f64, IdentifyError> {
    let n = curve.tau_s.len();
    if n == 0 {
        return Err(IdentifyError::EmptyCurve);
    }
    let fields: [(&'static str, &[f64]); 5] = [
        ("tau_s", &curve.tau_s),
        ("adev", &curve.adev),
        ("lo", &curve.lo),
        ("hi", &curve.hi),
        ("edf", &curve.edf),
    ];
    for (field, v) in fields {
        if v.len() != n {
            return Err(IdentifyError::LengthMismatch {
                field,
                len: v.len(),
                expected: n,
            });
        }
        if let Some((index, &value)) = v
            .iter()
            .enumerate()
            .find(|(_, x)| !(x.is_finite() && **x > 0.0))
        {
            return Err(IdentifyError::InvalidValue {
                field,
                index,
                value,
            });
        }
    }
    if let Some(index) = (1..n).find(|&i| curve.tau_s[i] <= curve.tau_s[i - 1]) {
        return Err(IdentifyError::TauNotIncreasing { index });
    }
    if curve.m.len() != n {
        return Err(IdentifyError::LengthMismatch {
            field: "m",
            len: curve.m.len(),
            expected: n,
        });
    }
    let tau0 = curve.tau_s[0] / curve.m[0].max(1) as f64;
    let off = |i: usize| !same_tau0(curve.tau_s[i] / curve.m[i] as f64, tau0);
    if let Some(index) = (0..n).find(|&i| curve.m[i] == 0 || off(i)) {
        return Err(IdentifyError::InconsistentTau { index });
    }
    Ok(tau0)
}

/// Whether two τ₀ (τ/m of two curve points; τ = m·τ₀ rounds) are one, to 1e-9 relative.
pub(crate) fn same_tau0(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b
}

/// The paper's read-outs and the weighted fit of one Allan curve, with `plan` for its grid.
///
/// τ₀ is not needed: the curve carries its τ values.
///
/// # Errors
/// See [`IdentifyError`].
///
/// # Panics
/// If `plan` does not serve `curve` (see [`fit`]).
pub fn identify(curve: &AllanCurve, plan: &FitPlan) -> Result<Identification, IdentifyError> {
    identify_in(curve, plan, TauRange::default())
}

/// [`identify`] with the fit over the points of `range` (the read-outs use the whole
/// curve). A range that leaves points out gets its own plan; `plan` serves the whole curve.
///
/// # Errors
/// See [`IdentifyError`]; [`IdentifyError::EmptyRange`] for a range with fewer than 3 points.
///
/// # Panics
/// If `plan` does not serve `curve` (see [`fit`]).
pub(crate) fn identify_in(
    curve: &AllanCurve,
    plan: &FitPlan,
    range: TauRange,
) -> Result<Identification, IdentifyError> {
    let readout = read_out(curve)?;
    let tau0 = check_curve(curve)?;
    assert!(
        plan.serves_checked(curve, tau0),
        "fit plan for cluster sizes {:?} at τ₀ = {} s used on a curve with {:?} at {} s",
        plan.m,
        plan.tau0_s,
        curve.m,
        tau0
    );
    let keep = range.inside(curve)?;
    let (sub, sub_plan) = (pick(curve, &keep), plan.subset(&keep));
    let fits = fit::fit_models(&sub, &sub_plan)?;
    let models_tried: Vec<FitSummary> = std::iter::once(fits.five_term.summary)
        .chain(fits.gauss_markov.as_ref().map(|g| g.summary))
        .collect();
    let suggested_tau_min_s = if fits.chosen().summary.adequate {
        None
    } else {
        suggest_tau_min(&sub, &sub_plan)
    };
    // The rule for a range nobody chose: when no model fits the whole curve, the fit starts
    // at the shortest τ from which the five-term model fits, if that keeps two thirds of the
    // curve's points (a filter shows at short τ; a cut that drops more hides what it drops).
    let kept = |t: f64| 3 * sub.tau_s.iter().filter(|&&u| u >= t).count() >= 2 * sub.tau_s.len();
    if let (true, Some(t)) = (
        range == TauRange::default(),
        suggested_tau_min_s.filter(|&t| kept(t)),
    ) {
        let cut = TauRange {
            min_s: Some(t),
            max_s: None,
        };
        let mut id = identify_in(curve, plan, cut)?;
        id.whole_curve = models_tried;
        return Ok(id);
    }
    let chosen = fits.chosen().clone();
    Ok(Identification {
        readout,
        fit: chosen.terms,
        fit_summary: chosen.summary,
        model: chosen.curve,
        models_tried,
        tau_range: range,
        suggested_tau_min_s,
        whole_curve: Vec::new(),
    })
}
