//! The exercises on measured data: the Monte Carlo of both correlation estimators and the
//! analysis of a real log.

use super::exercises::{choice_field, err, mistake, number_field};
use super::{Answer, ClassroomError, Exercise, Expected, Field, Part, Tolerance};
use crate::analysis::correlation::MonteCarlo;
use crate::analysis::run::{RowTerm, RunAnalysis};
use crate::format::{number, sig};

/// The pair of gyros (0-based, i < j) whose ρ the Monte Carlo exercise asks about.
pub const MC_PAIR: (usize, usize) = (0, 1);

/// The channel of the log the real-log exercise asks about (0-based).
pub const REAL_LOG_CHANNEL: usize = 0;

/// The estimator spread: over `mc`'s runs (seeds from `seed` on), which estimator of ρ for the pair [`MC_PAIR`] lands
/// nearer the truth (root-mean-square error √(bias² + spread²)), and the paper method's RMS
/// error.
///
/// # Errors
/// Fewer than two gyros, or a method that gave no estimate of the pair.
pub fn estimator_spread(mc: &MonteCarlo, seed: u64) -> Result<Answer, ClassroomError> {
    let (i, j) = MC_PAIR;
    if mc.truth.len() <= j {
        return Err(err("this exercise needs at least 2 gyros in section 1"));
    }
    let truth = mc.truth[j][i];
    let rms = |s: &crate::analysis::correlation::Spread| {
        let bias = s.mean[j][i] - truth;
        (
            bias,
            s.std[j][i],
            libm::sqrt(bias * bias + s.std[j][i] * s.std[j][i]),
        )
    };
    let (pb, ps, prms) = rms(&mc.paper);
    let (ab, aspread, arms) = rms(&mc.allan);
    if !(prms.is_finite() && arms.is_finite()) {
        return Err(err(
            "the Monte Carlo gave no estimate of ρ12 for one of the methods: lengthen section 1's record so the drift shows",
        ));
    }
    let pair = pair_name();
    let better = if arms <= prms { "allan" } else { "paper" };
    let [better_field, rms_field] = spread_fields();
    let parts = vec![
        Part {
            field: better_field,
            expected: Expected::Choice {
                correct: better.into(),
            },
            hint: "compare √(bias² + spread²) of the two, with bias = mean − truth.".into(),
        },
        Part {
            field: rms_field,
            expected: Expected::Number {
                value: prms,
                tolerance: Tolerance::Relative(0.05),
                mistakes: vec![
                    mistake(
                        ps,
                        "that is the spread alone: add the bias (mean − truth) in quadrature.",
                    ),
                    mistake(
                        pb.abs(),
                        "that is the bias alone: add the spread in quadrature.",
                    ),
                ],
            },
            hint: "RMS error = √((mean − truth)² + spread²), from the Monte Carlo table's row."
                .into(),
        },
    ];
    let steps = vec![
        format!(
            "The Monte Carlo simulated section 1's array once per seed from {seed} on and estimated ρ \
             each time ({} estimates by the paper's method, {} by the Allan covariance); the truth is {pair} = {}.",
            mc.paper.runs,
            mc.allan.runs,
            number(truth, 4)
        ),
        format!(
            "Paper method: bias {} and spread {}, so RMS error √({}² + {}²) = {}.",
            number(pb, 3),
            number(ps, 3),
            number(pb, 3),
            number(ps, 3),
            number(prms, 3)
        ),
        format!(
            "Allan covariance: bias {} and spread {}, RMS error {}.",
            number(ab, 3),
            number(aspread, 3),
            number(arms, 3)
        ),
        format!(
            "One record's estimate is one draw from these spreads: trust {}, whose error is {} times smaller.",
            if better == "allan" {
                "the Allan covariance"
            } else {
                "the paper's method"
            },
            sig(prms.max(arms) / prms.min(arms), 3)
        ),
    ];
    Ok(Answer {
        exercise: Exercise::EstimatorSpread,
        question: spread_question(),
        parts,
        steps,
    })
}

/// A real log: the ARW of its channel [`REAL_LOG_CHANNEL`], as the analysis reads it off the
/// Allan curve, and whether the log resolves that gyro's RRW.
///
/// # Errors
/// The channel's ARW is not resolved.
pub fn real_log(run: &RunAnalysis, file: &str) -> Result<Answer, ClassroomError> {
    let c = run
        .channels
        .get(REAL_LOG_CHANNEL)
        .ok_or_else(|| err(format!("{file} has no gyro channel")))?;
    let arw = c.output.terms.get(RowTerm::Arw).ok_or_else(|| {
        err(format!(
            "the analysis does not resolve the ARW of {}",
            c.name
        ))
    })?;
    let rrw = c.output.terms.get(RowTerm::Rrw);
    let duration = run.record.duration_s;
    let sigma1 = 60.0 * arw.value;
    let [arw_field, rrw_field] = real_log_fields(Some((&c.name, duration)));
    let parts = vec![
        Part {
            field: arw_field,
            expected: Expected::Number {
                value: arw.value,
                tolerance: Tolerance::Relative(0.1),
                mistakes: vec![
                    mistake(sigma1, "that is σ(1 s) in °/h; the ARW in °/√h is σ(1 s) in °/h divided by 60."),
                    mistake(arw.value / 60.0, "divide σ(1 s) in °/h by 60 once, not twice."),
                ],
            },
            hint: "on the −½ slope of the Allan curve, N = σ(τ)·√τ; at τ = 1 s read σ in °/h and divide by 60 (√h = 60 √s).".into(),
        },
        Part {
            field: rrw_field,
            expected: Expected::Choice {
                correct: if rrw.is_some() { "yes" } else { "no" }.into(),
            },
            hint: "the RRW shows as a +½ slope at long τ: does the Allan curve of this log reach one?".into(),
        },
    ];
    let steps = vec![
        format!(
            "The log {file}: {} samples at {} Hz, {} s.",
            number(run.record.samples as f64, 6),
            sig(run.record.sample_rate_hz, 5),
            sig(duration, 3)
        ),
        format!(
            "The Allan curve of {} falls as τ^−½: σ(1 s) ≈ {} °/h, so N = σ(1 s)·√(1 s) = {} °/h·√s = {} °/√h \
             (the analysis: {} ± {} °/√h).",
            c.name,
            sig(sigma1, 3),
            sig(sigma1, 3),
            sig(arw.value, 3),
            sig(arw.value, 4),
            sig(arw.std_err, 2)
        ),
        match rrw {
            Some(k) => format!(
                "The curve turns up as τ^+½ within the log: RRW {} ± {} °/h/√h.",
                sig(k.value, 3),
                sig(k.std_err, 2)
            ),
            None => format!(
                "A log of {} s has no +½ slope in its Allan curve: a MEMS gyro's RRW shows at τ of \
                 minutes or more, so the analysis cannot resolve it. A log of hours would; until \
                 then a datasheet's RRW can stand in for the filter's.",
                sig(duration, 2)
            ),
        },
    ];
    Ok(Answer {
        exercise: Exercise::RealLog,
        question: real_log_question(Some(&c.name)),
        parts,
        steps,
    })
}

/// The pair [`MC_PAIR`] as the questions name it ("ρ12").
fn pair_name() -> String {
    format!("ρ{}{}", MC_PAIR.0 + 1, MC_PAIR.1 + 1)
}

/// The estimator-spread exercise's task.
pub(super) fn spread_question() -> String {
    format!(
        "Run section 7's Monte Carlo for section 1's array (your seed) and read the row of {}.",
        pair_name()
    )
}

/// The estimator-spread exercise's fields: which estimator is better, and the paper method's
/// RMS error.
pub(super) fn spread_fields() -> [Field; 2] {
    let pair = pair_name();
    [
        choice_field(
            "better",
            format!("Which estimator of {pair} lands nearer the truth over the runs?"),
            &[
                ("paper", "the paper's method (eqs. 12–17)"),
                ("allan", "the Allan covariance"),
            ],
        ),
        number_field(
            "rms",
            format!("The paper method's root-mean-square error of {pair}:"),
            "",
        ),
    ]
}

/// The real-log exercise's task, about channel `name` (none: the log is not loaded yet).
pub(super) fn real_log_question(name: Option<&str>) -> String {
    let curve = name.map_or("its first gyro channel".into(), |n| n.to_string());
    format!("Load the sample log into section 2 with the button, then read section 5's Allan curve of {curve}.")
}

/// The real-log exercise's fields, about channel `name` of a log of `duration` s (none: the
/// log is not loaded yet): its ARW, and whether the log resolves its RRW.
pub(super) fn real_log_fields(about: Option<(&str, f64)>) -> [Field; 2] {
    let (arw, rrw) = match about {
        Some((name, duration)) => (
            format!("The ARW of channel {name} (°/√h):"),
            format!(
                "Does this {}-second log resolve the RRW of {name}?",
                sig(duration, 2)
            ),
        ),
        None => (
            "The ARW of the log's first gyro channel (°/√h):".to_string(),
            "Does the log resolve the RRW of its first gyro channel?".to_string(),
        ),
    };
    [
        number_field("arw", arw, "°/√h"),
        choice_field("rrw_resolved", rrw, &[("yes", "yes"), ("no", "no")]),
    ]
}
