//! What a record resolves, in the planner's terms: for ARW, bias instability and RRW of one
//! analysed channel, the relative standard error it has, or that it is not resolved, and the
//! record length [`plan`](super::plan) predicts for a relative standard error of
//! [`TARGET_PRECISION`].
//!
//! The planner needs a model: the channel's own terms (the fit where it resolves them, else
//! the read-out). A term the record does not resolve takes the largest value its Allan curve
//! allows (it cannot lie above the curve): K ≤ σ(τ_last)·√(3/τ_last) from the last point,
//! B ≤ σ_min/0.664 from the minimum, N ≤ σ(τ₀)·√τ₀ from the first; the planned length is then
//! the shortest that could resolve it, and a smaller term needs longer.

use serde::Serialize;

use super::{plan_in, PlanCache, PlanTerm, Target};
use crate::analysis::identify::TauRange;
use crate::analysis::identify::Term;
use crate::analysis::summary::ChannelSummary;
use crate::format::sig;
use crate::model::config::{ArrayConfig, PerGyro};
use crate::model::presets::table1;
use crate::units;

/// The relative standard error the plans are made for.
pub(crate) const TARGET_PRECISION: f64 = 0.1;

/// IEEE 952's Allan floor of flicker noise, σ_min = 0.664·B.
const FLICKER_FLOOR: f64 = 0.664;

/// One term: resolved or not, and the log that would give [`TARGET_PRECISION`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TermResolution {
    /// The term.
    pub(crate) term: PlanTerm,
    /// Its relative standard error in this record, if the record resolves it.
    pub(crate) relative_std_err: Option<f64>,
    /// The value planned for, in the term's unit: the estimate, or the curve's bound on an
    /// unresolved term.
    pub(crate) planned_value: f64,
    /// Record length the planner predicts for [`TARGET_PRECISION`], s; `None` when no length
    /// up to its limit reaches it.
    pub(crate) duration_s: Option<f64>,
    /// All of it in words.
    pub text: String,
}

fn name(term: PlanTerm) -> &'static str {
    match term {
        PlanTerm::Arw => "ARW",
        PlanTerm::BiasInstability => "bias instability",
        PlanTerm::Rrw => "RRW",
        PlanTerm::Rho => "ρ",
    }
}

fn hours(s: f64) -> String {
    if s < 60.0 {
        format!("{} s", sig(s, 2))
    } else if s < 3600.0 {
        format!("{} min", sig(s / 60.0, 2))
    } else {
        format!("{} h", sig(s / 3600.0, 2))
    }
}

/// ARW, bias instability and RRW of the channel `s` (a record at `sample_rate_hz`): what it
/// resolves and the log length for [`TARGET_PRECISION`] (see the module docs).
pub fn resolution(s: &ChannelSummary, sample_rate_hz: f64) -> Vec<TermResolution> {
    let best = &s.best;
    let curve = &s.allan;
    let (Some(&t0), Some(&tl)) = (curve.tau_s.first(), curve.tau_s.last()) else {
        return Vec::new();
    };
    let (s0, sl) = (curve.adev[0], curve.adev[curve.adev.len() - 1]);
    let estimate = |term: PlanTerm| term.term().and_then(|t| best.get(t));
    let bound = [
        (
            PlanTerm::Arw,
            units::arw_from_internal(s0 * libm::sqrt(t0)),
            "from the curve's first point",
        ),
        (
            PlanTerm::BiasInstability,
            s.bias_drift_deg_h / FLICKER_FLOOR,
            "from the curve's minimum",
        ),
        (
            PlanTerm::Rrw,
            units::rrw_from_internal(sl * libm::sqrt(3.0 / tl)),
            "from the curve's last point",
        ),
    ];
    let planned: Vec<f64> = bound
        .iter()
        .map(|&(term, b, _)| estimate(term).map_or(b, |e| e.value))
        .collect();
    let mut config: ArrayConfig = table1(0.0);
    config.gyros = 1;
    config.sample_rate_hz = sample_rate_hz;
    config.duration_s = curve.tau_s.last().copied().unwrap_or(1.0) * 4.0;
    let shared = |v: f64| PerGyro::Shared(v);
    config.arw_deg_rt_h = shared(planned[0]);
    config.bias_instability_deg_h = shared(planned[1]);
    config.rrw_deg_h_rt_h = shared(planned[2]);
    let value = |term| best.get(term).map_or(0.0, |e| e.value);
    config.angle_quantization_deg = shared(value(Term::Quantization));
    config.rate_ramp_deg_h2 = shared(value(Term::RateRamp));
    let Ok(model) = config.validate() else {
        return Vec::new();
    };
    let target = format!("±{} %", sig(100.0 * TARGET_PRECISION, 2));
    // The three searches try the same lengths of one model: they share the fits.
    let mut cache = PlanCache::default();
    bound
        .iter()
        .zip(&planned)
        .map(|(&(term, _, whence), &value)| {
            let p = plan_in(
                &model,
                term,
                Target::Gyro(0),
                TARGET_PRECISION,
                TauRange::default(),
                &mut cache,
            )
            .ok();
            let duration_s = p.as_ref().and_then(|p| p.duration_s);
            let unit = term.unit();
            let would = match duration_s {
                Some(d) => format!("a log of ≈ {} would give {target}", hours(d)),
                None => format!("no log up to the planner's limit gives {target}"),
            };
            let estimate = estimate(term);
            let relative_std_err = estimate.map(|e| e.std_err / e.value.abs());
            let text = match (estimate, relative_std_err) {
                (Some(e), Some(r)) => format!(
                    "{}: resolved, {} {unit} to ±{} %; {would}",
                    name(term),
                    sig(e.value, 3),
                    sig(100.0 * r, 2)
                ),
                _ => format!(
                    "{}: not resolved; if it were as large as the Allan curve allows ({} {unit}, {whence}), {would}, and a smaller one needs longer",
                    name(term),
                    sig(value, 3)
                ),
            };
            TermResolution {
                term,
                relative_std_err,
                planned_value: value,
                duration_s,
                text,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::allan::TauGrid;
    use crate::analysis::identify::FitPlan;
    use crate::analysis::plan::plan;
    use crate::analysis::summary::summarize;
    use crate::sim::simulate;

    #[test]
    fn a_short_log_resolves_the_arw_but_not_the_rrw_and_says_how_long_would() {
        // 20 min at 10 Hz of ARW 0.5 °/√h and RRW 3 °/h/√h: white noise dominates the curve.
        let mut c = table1(0.0);
        c.gyros = 1;
        c.duration_s = 1200.0;
        c.arw_deg_rt_h = PerGyro::Shared(0.5);
        c.rrw_deg_h_rt_h = PerGyro::Shared(3.0);
        let rec = simulate(&c.validate().unwrap());
        let y = rec.channel(0);
        let s = summarize(
            y,
            &TauGrid::Octave,
            &FitPlan::for_series(y, &TauGrid::Octave),
        )
        .unwrap();
        let r = resolution(&s, rec.sample_rate_hz());
        assert_eq!(r.len(), 3);
        let arw = &r[0];
        assert!(arw.relative_std_err.unwrap() < 0.1, "{}", arw.text);
        assert!(arw.text.starts_with("ARW: resolved"), "{}", arw.text);
        let rrw = &r[2];
        assert!(rrw.relative_std_err.is_none(), "{}", rrw.text);
        assert!(rrw.text.starts_with("RRW: not resolved"), "{}", rrw.text);
        // The bound lies above the true RRW, so the length planned for it is an underestimate
        // of what the true 3 °/h/√h needs, and far beyond this log.
        assert!(rrw.planned_value > 3.0, "{}", rrw.planned_value);
        let d = rrw.duration_s.unwrap();
        assert!(d > 1200.0, "{d}");
        let want = plan(
            &c.validate().unwrap(),
            PlanTerm::Rrw,
            TARGET_PRECISION,
            TauRange::default(),
        )
        .unwrap()
        .outputs[0]
            .duration_s
            .unwrap();
        assert!(d <= want * 1.01, "bound {d} s, truth {want} s");
    }
}
