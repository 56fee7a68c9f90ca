//! The plan of a whole array: every output planned ([`plan_in`]), and the record that meets
//! the precision on all of them.

use serde::Serialize;

use super::{plan_in, Plan, PlanCache, PlanError, PlanTerm, Target, BASIS_RHO, BASIS_TERMS};
use crate::analysis::identify::TauRange;
use crate::catalogue::Catalogue;
use crate::format::{sig, Cell, Table};
use crate::model::ArrayModel;

/// A record-length plan for every output of an array.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ArrayPlan {
    /// The term planned for.
    pub(crate) term: PlanTerm,
    /// What it is, in words.
    pub label: &'static str,
    /// The standard error asked for: relative for N, B and K, absolute for ρ.
    pub precision: f64,
    /// Sample rate of the planned record, Hz (the model's).
    pub sample_rate_hz: f64,
    /// The τ range the noise terms are fitted over (open ends: every τ).
    pub tau_range: TauRange,
    /// Each output's plan: each gyro, then the combined output (N, B, K); each pair (ρ).
    pub outputs: Vec<Plan>,
    /// The shortest record that meets the precision on every output planned (the longest of
    /// their lengths), s; `None` when an output has none.
    pub duration_s: Option<f64>,
    /// Its samples.
    pub samples: Option<usize>,
    /// The output that needs it.
    pub longest: Option<String>,
    /// How the standard errors are predicted, in words.
    pub basis: &'static str,
    /// What holds for the whole plan: outputs not planned and why, a τ range that does not
    /// apply (each output's own notes are in its plan).
    pub notes: Vec<String>,
    /// The answer in words.
    pub text: String,
}

/// Checks `range`: each end finite and positive, the lower below the upper.
fn check_range(range: TauRange) -> Result<(), PlanError> {
    let ok = |v: Option<f64>| v.is_none_or(|t| t.is_finite() && t > 0.0);
    let ordered = match (range.min_s, range.max_s) {
        (Some(lo), Some(hi)) => lo < hi,
        _ => true,
    };
    if ok(range.min_s) && ok(range.max_s) && ordered {
        Ok(())
    } else {
        Err(PlanError::TauRange {
            min: range.min_s.unwrap_or(f64::NAN),
            max: range.max_s.unwrap_or(f64::NAN),
        })
    }
}

/// The shortest static record of `model` (at its sample rate) whose analysis estimates
/// `term` to standard error `precision` on every output (each gyro and the combined output
/// for N, B and K; each pair for ρ), fitting the noise terms over `range` (see the module
/// docs of [`super`]). An output whose model has no such term is left out, with a note.
///
/// # Errors
/// A precision outside (0, 1), a τ range that is not one, ρ of a one-gyro model, a term no
/// output has.
pub fn plan(
    model: &ArrayModel,
    term: PlanTerm,
    precision: f64,
    range: TauRange,
) -> Result<ArrayPlan, PlanError> {
    if !(precision > 0.0 && precision < 1.0) {
        return Err(PlanError::Precision(precision));
    }
    check_range(range)?;
    let n = model.gyros();
    let targets: Vec<Target> = match term {
        PlanTerm::Rho if n < 2 => return Err(PlanError::OneGyro(n)),
        PlanTerm::Rho => (0..n)
            .flat_map(|i| (0..i).map(move |j| Target::Pair(i, j)))
            .collect(),
        _ => (0..n)
            .map(Target::Gyro)
            .chain((n >= 2).then_some(Target::Combined))
            .collect(),
    };
    let mut cache = PlanCache::default();
    let (mut outputs, mut notes, mut refused) = (Vec::new(), Vec::new(), None);
    for t in targets {
        match plan_in(model, term, t, precision, range, &mut cache) {
            Ok(p) => outputs.push(p),
            Err(e @ PlanError::NoTerm { .. }) => {
                notes.push(format!("{}: not planned ({e})", t.name()));
                refused.get_or_insert(e);
            }
            Err(e) => return Err(e),
        }
    }
    if let (true, Some(e)) = (outputs.is_empty(), refused) {
        return Err(e);
    }
    if term == PlanTerm::Rho && range != TauRange::default() {
        notes.push("the τ range does not apply to ρ: the analysis estimates the correlation over every τ of the Allan covariances".into());
    }
    let longest = outputs
        .iter()
        .map(|p| p.samples.map(|s| (s, p)))
        .collect::<Option<Vec<_>>>()
        .and_then(|v| {
            // The first of the longest: equal gyros name gyro 1.
            v.into_iter()
                .min_by_key(|(s, _)| std::cmp::Reverse(*s))
                .map(|(_, p)| p)
        });
    let text = answer(term, precision, model.sample_rate_hz(), longest, &outputs);
    Ok(ArrayPlan {
        term,
        label: term.label(),
        precision,
        sample_rate_hz: model.sample_rate_hz(),
        tau_range: range,
        duration_s: longest.and_then(|p| p.duration_s),
        samples: longest.and_then(|p| p.samples),
        longest: longest.map(|p| p.output.clone()),
        outputs,
        basis: if term == PlanTerm::Rho {
            BASIS_RHO
        } else {
            BASIS_TERMS
        },
        notes,
        text,
    })
}

/// The answer in words.
fn answer(
    term: PlanTerm,
    precision: f64,
    rate_hz: f64,
    longest: Option<&Plan>,
    outputs: &[Plan],
) -> String {
    let what = match term {
        PlanTerm::Rho => "RRW correlation ρ of every pair".to_string(),
        _ => format!(
            "{} of every output",
            term.label().split(" (").next().unwrap_or("")
        ),
    };
    let wanted = if term.relative() {
        format!("{} %", sig(100.0 * precision, 3))
    } else {
        format!("± {}", sig(precision, 3))
    };
    match longest.and_then(|p| Some((p, p.duration_s?))) {
        Some((p, d)) => format!(
            "To estimate the {what} ({}) to {wanted} (one standard error), record at least {} s ({} h) at {} Hz: {} needs the longest.",
            outputs.len(),
            sig(d, 4),
            sig(d / 3600.0, 3),
            crate::format::number(rate_hz, 6),
            p.output
        ),
        None => {
            let none: Vec<&str> = outputs
                .iter()
                .filter(|p| p.samples.is_none())
                .map(|p| p.output.as_str())
                .collect();
            format!(
                "No record length up to the planner's limit reaches this precision for {}.",
                none.join(", ")
            )
        }
    }
}

impl ArrayPlan {
    /// Table "plan": each output's value, record length, samples and predicted standard
    /// error.
    pub fn table(&self) -> Table {
        let unit = self.outputs.first().map_or("", |p| p.unit);
        let with_unit = |h: &str| {
            if unit.is_empty() {
                h.to_string()
            } else {
                format!("{h} ({unit})")
            }
        };
        let mut t = Table::new(&[
            "output".to_string(),
            with_unit("value"),
            "record needed (s)".to_string(),
            "samples".to_string(),
            with_unit("predicted standard error"),
        ])
        .captioned(
            "Each output's shortest record for the precision asked, and its predicted standard error there",
        );
        for p in &self.outputs {
            t.row(vec![
                Cell::text(p.output.clone()),
                Cell::number(p.value),
                p.duration_s
                    .map_or_else(|| Cell::text("none found"), Cell::number),
                Cell::maybe(p.samples.map(|s| s as f64)),
                Cell::maybe(p.std_err),
            ]);
        }
        t
    }
}
