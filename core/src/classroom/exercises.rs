//! The theory's exercises, answered from eqs. 26–28 for the settings given (the
//! positive-definite limit, the reduction factor against √N, Table 5's claim), and the small
//! builders every exercise's parts share.

use nalgebra::DMatrix;

use super::{
    Answer, Choice, ClassroomError, Exercise, Expected, Field, Input, Mistake, Part, Tolerance,
};
use crate::format::{number, sig};
use crate::fusion::theory;
use crate::model::config::{ArrayConfig, Correlation};
use crate::model::{ArrayModel, MAX_GYROS};
use crate::reproduce::{Table5Term, TheoryTerms, PAPER_TABLE5};

pub(super) fn err(text: impl Into<String>) -> ClassroomError {
    ClassroomError(text.into())
}

/// A part that asks for a number in `unit`; its label names the unit when it does not yet.
pub(super) fn number_part(
    key: &str,
    label: String,
    value: f64,
    tolerance: Tolerance,
    unit: &str,
    mistakes: Vec<Mistake>,
    hint: &str,
) -> Part {
    Part {
        field: number_field(key, label, unit),
        expected: Expected::Number {
            value,
            tolerance,
            mistakes,
        },
        hint: hint.into(),
    }
}

/// The field of a number in `unit` asked by `label`, the unit added before its closing colon
/// when the label does not name it.
pub(super) fn number_field(key: &str, label: String, unit: &str) -> Field {
    let label = match label.strip_suffix(':') {
        Some(question) if !unit.is_empty() && !label.contains(unit) => {
            format!("{question} ({unit}):")
        }
        _ => label,
    };
    Field {
        key: key.into(),
        label,
        input: Input::Number { unit: unit.into() },
    }
}

pub(super) fn mistake(value: f64, hint: &str) -> Mistake {
    Mistake {
        value,
        hint: hint.into(),
    }
}

/// A part that asks to pick one of `options` (name, label).
pub(super) fn choice_part(
    key: &str,
    label: String,
    options: &[(&str, &str)],
    correct: &str,
    hint: &str,
) -> Part {
    Part {
        field: choice_field(key, label, options),
        expected: Expected::Choice {
            correct: correct.into(),
        },
        hint: hint.into(),
    }
}

/// The field that asks `label` with `options` (name, label).
pub(super) fn choice_field(key: &str, label: String, options: &[(&str, &str)]) -> Field {
    let options = options.iter().map(|&(name, label)| Choice {
        name: name.into(),
        label: label.into(),
    });
    Field {
        key: key.into(),
        label,
        input: Input::Choice {
            options: options.collect(),
        },
    }
}

/// The positive-definite limit: the most negative constant ρ for the config's N gyros,
/// −1/(N−1) ([`crate::model::rho_range`]); and, when the config's ρ is a negative constant, the
/// largest array that ρ allows. The config need not be valid (a ρ beyond the limit is the
/// point of the exercise); only its N must be an array's.
///
/// # Errors
/// N below 2 or above [`MAX_GYROS`].
pub fn pd_limit(config: &ArrayConfig) -> Result<Answer, ClassroomError> {
    let n = config.gyros;
    if !(2..=MAX_GYROS).contains(&n) {
        return Err(err(format!(
            "this exercise needs an array of 2 to {MAX_GYROS} gyros: set gyros N in section 1 (it is {n})"
        )));
    }
    let lower = crate::model::rho_range(n).lower;
    let nf = n as f64;
    let mut parts = vec![number_part(
        "rho",
        format!("The most negative constant ρ that {n} gyros can have (the open bound):"),
        lower,
        Tolerance::Relative(0.005),
        "",
        vec![
            mistake(
                -1.0 / nf,
                "that is −1/N. Write the eigenvalue of the all-ones direction: the matrix times 1 is (1 + (N−1)ρ)·1.",
            ),
            mistake(
                -1.0,
                "ρ = −1 is the limit of a single pair only; with more gyros they cannot all be opposed to one another.",
            ),
            mistake(
                -lower,
                "check the sign: the bound is for negative ρ.",
            ),
        ],
        "the correlation matrix (1 − ρ)I + ρ11ᵀ has eigenvalues 1 + (N−1)ρ (once) and 1 − ρ (N−1 times): which reaches zero as ρ falls?",
    )];
    let mut steps = vec![
        format!(
            "The constant-ρ correlation matrix of eq. 26 is (1 − ρ)I + ρ11ᵀ. Its eigenvalues are \
             1 + (N−1)ρ, along 1 = (1, …, 1), and 1 − ρ, {} times, along every direction with zero sum.",
            n - 1
        ),
        "Positive definite means every eigenvalue > 0: 1 − ρ > 0 gives ρ < 1, and 1 + (N−1)ρ > 0 gives ρ > −1/(N−1).".into(),
        format!(
            "For N = {n}: ρ > −1/{} = {}. At the bound the sum of the gyros' drifts has zero \
             variance: every drift cancels in the sum, which no real array does.",
            n - 1,
            number(lower, 6)
        ),
    ];
    if let Correlation::Constant(rho) = config.rrw_correlation {
        if rho < 0.0 && rho > -1.0 {
            let largest = (2usize..)
                .take_while(|&m| 1.0 + (m as f64 - 1.0) * rho > 0.0)
                .last()
                .unwrap_or(1);
            parts.push(number_part(
                "n_max",
                format!("The largest number of gyros that can share section 1's ρ = {rho}:"),
                largest as f64,
                Tolerance::Absolute(1e-9),
                "gyros",
                vec![mistake(
                    largest as f64 + 1.0,
                    "at that N, 1 + (N−1)ρ is ≤ 0: the bound is strict.",
                )],
                "solve 1 + (N−1)ρ > 0 for N, then take the largest whole number that satisfies it strictly.",
            ));
            steps.push(format!(
                "For ρ = {rho}: 1 + (N−1)ρ > 0 needs N < 1 − 1/ρ = {}, so at most {largest} gyros.",
                number(1.0 - 1.0 / rho, 5)
            ));
        }
    }
    Ok(Answer {
        exercise: Exercise::PdLimit,
        question: format!(
            "Section 1 has N = {n} gyros, and it refuses a constant ρ that is too negative. Find \
             the limit from the correlation matrix, not by trying values."
        ),
        parts,
        steps,
    })
}

/// Drift reduction factor against √N: RF of the model's gyros with their RRW correlation
/// removed (√N for equal gyros) and with it (eq. 27, or 1/(1ᵀQ_b⁻¹1) for a matrix).
///
/// # Errors
/// A gyro without RRW (Q_b singular).
pub fn rf_sqrt_n(model: &ArrayModel) -> Result<Answer, ClassroomError> {
    let n = model.gyros();
    let qb = model.rrw_covariance();
    let uncorrelated = DMatrix::from_diagonal(&qb.diagonal());
    let th =
        |e: theory::TheoryError| err(format!("{e}; give every gyro a positive RRW in section 1"));
    let rf0 = theory::reduction_factors(&uncorrelated).map_err(th)?;
    let rf = theory::reduction_factors(&qb).map_err(th)?;
    let nf = n as f64;
    let constant = match model.config().rrw_correlation {
        Correlation::Constant(r) => Some(r),
        Correlation::Matrix(_) => None,
    };
    let rho_words = constant.map_or("section 1's correlation matrix".to_string(), |r| {
        format!("section 1's ρ = {r}")
    });
    let parts = vec![
        number_part(
            "rf0",
            format!("RF of the {n} gyros if their drifts were uncorrelated (ρ = 0):"),
            rf0.rf_vs_mean,
            Tolerance::Relative(0.01),
            "",
            vec![mistake(
                nf,
                "that is the ratio of variances; RF is the ratio of deviations (RRW), √(σ_b²/D_vg).",
            )],
            "with independent drifts the mean's variance is σ_b²/N.",
        ),
        number_part(
            "rf",
            format!("RF of the same gyros with {rho_words}:"),
            rf.rf_vs_mean,
            Tolerance::Relative(0.01),
            "",
            vec![
                mistake(
                    rf0.rf_vs_mean,
                    "that is the uncorrelated value: correlation changes the variance of the combination.",
                ),
                mistake(
                    rf.rf_vs_mean * rf.rf_vs_mean,
                    "that is RF², the number of uncorrelated gyros the array is worth; take the square root.",
                ),
            ],
            "eq. 27: D_vg = σ_b²(1 + (N−1)ρ)/N and RF = √(σ_b²/D_vg).",
        ),
    ];
    let mut steps = vec![
        format!(
            "Without correlation Q_b is diagonal and D_vg = 1/Σ(1/σ_i²); for equal gyros D_vg = σ_b²/N, \
             so RF = √N = {} for N = {n}.",
            sig(nf.sqrt(), 4)
        ),
        format!(
            "Here RF without correlation = {} (the gyros' own RRWs, their correlation removed).",
            sig(rf0.rf_vs_mean, 4)
        ),
    ];
    match constant {
        Some(r) => steps.push(format!(
            "With constant ρ = {r} (eq. 27): RF = √(N/(1 + (N−1)ρ)) = √({n}/{}) = {}.",
            sig(1.0 + (nf - 1.0) * r, 4),
            sig(rf.rf_vs_mean, 4)
        )),
        None => steps.push(format!(
            "With a correlation matrix: D_vg = 1/(1ᵀQ_b⁻¹1) and RF = √(mean σ_i²/D_vg) = {}.",
            sig(rf.rf_vs_mean, 4)
        )),
    }
    steps.push(format!(
        "So the array is worth RF² = {} uncorrelated gyros: {} than √N.",
        sig(rf.rf_vs_mean * rf.rf_vs_mean, 4),
        if rf.rf_vs_mean > rf0.rf_vs_mean * (1.0 + 1e-9) {
            "negative correlation does better"
        } else if rf.rf_vs_mean < rf0.rf_vs_mean * (1.0 - 1e-9) {
            "positive correlation does worse"
        } else {
            "no better and no worse"
        }
    ));
    Ok(Answer {
        exercise: Exercise::RfSqrtN,
        question: format!(
            "Section 1's {n} gyros are fused into one virtual gyro (q_ω → ∞). By how much does \
             the fusion reduce the drift (RRW) against one gyro?"
        ),
        parts,
        steps,
    })
}

/// The theory's reduction factors of `model` for ARW, bias drift and RRW (the ARW's is the
/// best linear combination's bound 1/√(1ᵀR⁻¹1), the bias drift's that of √(2NK/√3)).
fn theory_rfs(model: &ArrayModel) -> Result<(f64, f64, f64), ClassroomError> {
    let (s, v) = TheoryTerms::single_and_best(model).map_err(|e| {
        err(format!(
            "{e}; give every gyro a positive ARW and RRW in section 1"
        ))
    })?;
    Ok((
        s.arw_deg_rt_h / v.arw_deg_rt_h,
        s.bias_drift_deg_h / v.bias_drift_deg_h,
        s.rrw_deg_h_rt_h / v.rrw_deg_h_rt_h,
    ))
}

/// The paper's Table 5 claim, for section 1's array: which terms a drift correlation lifts
/// (found by removing the model's RRW correlation and comparing the theory's factors), and
/// the constant ρ that would give the paper's bias-drift factor of 4.69, whose Allan minimum
/// √(2NK/√3) gains √(RF_ARW·RF_RRW).
///
/// # Errors
/// A gyro without ARW or RRW, or no constant ρ reaching the paper's factor for this N.
pub fn table5_claim(model: &ArrayModel) -> Result<Answer, ClassroomError> {
    let n = model.gyros();
    let (arw_rf, bias_rf, rrw_rf) = theory_rfs(model)?;
    let lower = crate::model::rho_range(n).lower;
    // What a drift correlation can lift: the theory with ρ = 0 against a negative ρ halfway
    // to the limit.
    let with_rho = |rho: f64| {
        let mut c = model.config().clone();
        c.rrw_correlation = Correlation::Constant(rho);
        theory_rfs(&c.validate().map_err(|e| err(e.to_string()))?)
    };
    let (arw0, _, rrw0) = with_rho(0.0)?;
    let (arw_neg, _, rrw_neg) = with_rho(0.5 * lower)?;
    let lifts_white = arw_neg > arw0 * (1.0 + 1e-9);
    let lifts_drift = rrw_neg > rrw0 * (1.0 + 1e-9);
    let paper = |t: Table5Term| {
        PAPER_TABLE5
            .iter()
            .find(|p| p.term == t)
            .map_or(f64::NAN, |p| p.rf)
    };
    let paper_b = paper(Table5Term::BiasDrift);
    let needed_rrw_rf = paper_b * paper_b / arw_rf;
    let rho = theory::rho_for_equivalent_uncorrelated(n, needed_rrw_rf * needed_rrw_rf).map_err(
        |e| {
            err(format!(
                "for section 1's {n} gyros no constant ρ gives a bias-drift factor of {paper_b} ({e}); \
                 the experiment preset (4 gyros) is the paper's array"
            ))
        },
    )?;
    let naive = theory::rho_for_equivalent_uncorrelated(n, paper_b * paper_b).ok();
    let correct = match (lifts_white, lifts_drift) {
        (false, true) => "drift",
        (true, _) => "all",
        (false, false) => "none",
    };
    let mut mistakes = Vec::new();
    if let Some(r) = naive {
        mistakes.push(mistake(
            r,
            "that ρ makes the RRW's factor 4.69; the bias drift √(2NK/√3) gains only √(RF_ARW·RF_RRW).",
        ));
    }
    let parts = vec![
        choice_part(
            "which",
            format!(
                "In the model, which terms can a negative drift correlation lift above the white-noise bound {}?",
                sig(arw_rf, 3)
            ),
            &[
                ("all", "all four: noise density, ARW, bias drift and RRW"),
                ("drift", "the drift terms only: the RRW, and the bias drift through it"),
                ("none", "none of them"),
            ],
            correct,
            "ρ is the correlation of the RRW's driving noise (eq. 6); the white noise n is independent between gyros in the paper's model.",
        ),
        number_part(
            "rho",
            format!("The constant ρ that would give {n} gyros the paper's bias-drift factor {paper_b}:"),
            rho,
            Tolerance::Absolute(0.005),
            "",
            mistakes,
            "the Allan minimum is √(2NK/√3), so its factor is √(RF_ARW·RF_RRW): find the RRW factor it needs, then ρ from eq. 27, RF² = N/(1 + (N−1)ρ).",
        ),
    ];
    let steps = vec![
        format!(
            "The paper reads reduction factors of {}, {} and {} (noise density, ARW, bias drift) \
             with 4 gyros as the effect of negative correlations, above √4 = 2.",
            paper(Table5Term::NoiseDensity),
            paper(Table5Term::Arw),
            paper_b
        ),
        format!(
            "In the model the gyros' white noise has its own correlation (section 1's ARW \
             correlation), not ρ: the best combination's ARW factor, 1/√(1ᵀR⁻¹1) relative to one \
             gyro, is {} whatever ρ is. The drift's (RRW) factor, eq. 27/28, is {} with section \
             1's correlation, {} with ρ = 0 and {} with ρ = {}.",
            sig(arw_rf, 4),
            sig(rrw_rf, 4),
            sig(rrw0, 4),
            sig(rrw_neg, 4),
            number(0.5 * lower, 4)
        ),
        format!(
            "The bias drift (the Allan minimum √(2NK/√3)) gains √(RF_ARW·RF_RRW) = √({}·{}) = {}.",
            sig(arw_rf, 4),
            sig(rrw_rf, 4),
            sig(bias_rf, 4)
        ),
        format!(
            "A bias-drift factor of {paper_b} needs RF_RRW = {paper_b}²/{} = {}, i.e. RF² = {} \
             uncorrelated gyros' worth: ρ = (N/RF² − 1)/(N − 1) = {}, against the bound −1/(N−1) = {}.",
            sig(arw_rf, 4),
            sig(needed_rrw_rf, 4),
            sig(needed_rrw_rf * needed_rrw_rf, 4),
            number(rho, 4),
            number(lower, 4)
        ),
        "So negative correlations cannot explain the paper's white-noise factors above 2, and would \
         explain its bias drift only with a correlation close to the positive-definite limit."
            .into(),
    ];
    Ok(Answer {
        exercise: Exercise::Table5Claim,
        question: format!(
            "The paper credits negative correlations with Table 5's reduction factors of about 4.7 \
             from 4 gyros. Test the claim with the model for section 1's {n} gyros (the experiment \
             preset is the paper's array)."
        ),
        parts,
        steps,
    })
}
