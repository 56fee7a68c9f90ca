//! Exercises that check themselves: for each [`Exercise`], a function ([`exercises`] for the
//! theory, [`filter`], [`measured`] for the Monte Carlo and a log)
//! computes its [`Answer`] for the settings at hand (the expected values with their
//! tolerances, a hint for a wrong response, and the worked answer as steps), and [`check`]
//! judges a student's responses against it. Nothing here is a stored answer: every number
//! comes from the theory, the filter, the Monte Carlo or the analysis of a log.

pub mod exercises;
pub mod filter;
pub mod measured;
#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

use crate::catalogue::catalogue;

pub use exercises::{pd_limit, rf_sqrt_n, table5_claim};
pub use filter::{bandwidth_arw, virtual_gyro_arw};
pub use measured::{estimator_spread, real_log, MC_PAIR, REAL_LOG_CHANNEL};

catalogue! {
    /// The exercises, in the order the page offers them.
    pub enum Exercise: "exercise" {
        PdLimit => "pd-limit", "How negative can ρ be?";
        RfSqrtN => "rf-sqrt-n", "Drift reduction against √N";
        EstimatorSpread => "estimator-spread", "How far does each estimator of ρ scatter?";
        BandwidthArw => "bandwidth-arw", "Bandwidth against ARW";
        RealLog => "real-log", "A real gyro's log";
        Table5Claim => "table5-claim", "Can correlation explain Table 5?";
    }
}

impl<'de> Deserialize<'de> for Exercise {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = String::deserialize(d)?;
        name.parse().map_err(serde::de::Error::custom)
    }
}

impl Exercise {
    /// What the student should be able to do afterwards.
    pub fn goal(self) -> &'static str {
        match self {
            Exercise::PdLimit => {
                "Derive from the correlation matrix's eigenvalues how negative a constant ρ \
                 may be for N gyros, and why no real array goes below it."
            }
            Exercise::RfSqrtN => {
                "Compute the drift reduction factor of eq. 27 and compare it with the √N of \
                 independent gyros."
            }
            Exercise::EstimatorSpread => {
                "Judge an estimator by its error over many records (bias and spread), not by \
                 one record's value."
            }
            Exercise::BandwidthArw => {
                "Tune the filter's √q_ω for a bandwidth and see what that does, and does not \
                 do, to the virtual gyro's angle random walk."
            }
            Exercise::RealLog => {
                "Read a real gyro's ARW off its Allan curve and tell which noise terms a short \
                 log can resolve."
            }
            Exercise::Table5Claim => {
                "Test a published claim against the model: which noise terms a negative drift \
                 correlation can improve beyond the white-noise bound, and what ρ the paper's \
                 bias-drift factor would need."
            }
        }
    }

    /// About how long it takes, in minutes.
    pub fn minutes(self) -> u32 {
        match self {
            Exercise::PdLimit => 5,
            Exercise::RfSqrtN => 10,
            Exercise::EstimatorSpread => 15,
            Exercise::BandwidthArw => 15,
            Exercise::RealLog => 10,
            Exercise::Table5Claim => 15,
        }
    }
}

/// How close a response must be to the expected number.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum Tolerance {
    /// |response − value| ≤ this fraction of |value|.
    Relative(f64),
    /// |response − value| ≤ this.
    Absolute(f64),
}

impl Tolerance {
    /// Whether `response` is within this tolerance of `value`.
    pub(crate) fn accepts(self, value: f64, response: f64) -> bool {
        let allowed = match self {
            Tolerance::Relative(r) => r * value.abs(),
            Tolerance::Absolute(a) => a,
        };
        (response - value).abs() <= allowed
    }
}

/// A known wrong answer and what to say to whoever gives it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mistake {
    /// The wrong value (matched with the part's tolerance).
    pub(crate) value: f64,
    /// The hint for it.
    pub(crate) hint: String,
}

/// One option of a choice.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Choice {
    /// Its stable name (the response the page sends).
    pub(crate) name: String,
    /// What the student reads.
    pub(crate) label: String,
}

/// What a part of an exercise expects.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Expected {
    /// A number.
    Number {
        /// The right value.
        value: f64,
        /// How close a response must be.
        tolerance: Tolerance,
        /// Known wrong values and their hints.
        mistakes: Vec<Mistake>,
    },
    /// One of the field's options.
    Choice {
        /// The name of the right one.
        correct: String,
    },
}

/// How a part is answered.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Input {
    /// A number typed.
    Number {
        /// Its unit ("" for a pure number).
        unit: String,
    },
    /// One of several options picked.
    Choice {
        /// The options.
        options: Vec<Choice>,
    },
}

/// What the student sees of one question of an exercise: the question and the field to
/// answer it in, known before the answer is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// Its key (the page's field name).
    pub key: String,
    /// The question, with the unit to answer in.
    pub(crate) label: String,
    /// How it is answered.
    pub(crate) input: Input,
}

/// One question of an exercise: its field, what it expects and the hint for a wrong response.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// What the student sees.
    #[serde(flatten)]
    pub field: Field,
    /// What it expects.
    pub expected: Expected,
    /// The hint for a wrong response that matches no known mistake.
    pub(crate) hint: String,
}

/// An exercise as it reads before the data it is answered from exist (section 7's Monte Carlo
/// not run, the sample log not loaded): the task and its fields, without the answer.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Preview {
    /// The task, and what to do first.
    pub(crate) question: String,
    /// Its fields.
    pub(crate) parts: Vec<Field>,
    /// In place of the worked answer.
    pub(crate) steps: Vec<String>,
}

/// The preview of an exercise answered from data ([`estimator_spread`], [`real_log`]); none
/// for those answered from the settings at once.
pub fn preview(exercise: Exercise) -> Option<Preview> {
    let (question, parts) = match exercise {
        Exercise::EstimatorSpread => (measured::spread_question(), measured::spread_fields()),
        Exercise::RealLog => (
            measured::real_log_question(None),
            measured::real_log_fields(None),
        ),
        _ => return None,
    };
    Some(Preview {
        question: format!("{question} The questions below are answered from it."),
        parts: parts.into(),
        steps: vec![
            "The worked answer appears once the exercise has been computed for your settings."
                .into(),
        ],
    })
}

/// An exercise's answer for the settings it was computed for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Answer {
    /// Which exercise.
    pub exercise: Exercise,
    /// The task, for these settings.
    pub(crate) question: String,
    /// Its parts.
    pub parts: Vec<Part>,
    /// The worked answer, step by step.
    pub steps: Vec<String>,
}

/// Why an exercise has no answer for the settings given.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct ClassroomError(pub String);

/// The verdict on one part.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub(crate) struct PartVerdict {
    /// The part's key.
    pub(crate) key: String,
    /// Whether the response was right.
    pub(crate) right: bool,
    /// What to tell the student: "right.", or what is missing or a hint.
    pub(crate) message: String,
}

/// The verdict on a set of responses.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// Every part right.
    pub right: bool,
    /// Each part's verdict, in the answer's order.
    pub(crate) parts: Vec<PartVerdict>,
    /// The verdict in words.
    pub(crate) text: String,
}

/// A typed number: decimal or e-notation, with "−" or "-", or a fraction "a/b".
pub(crate) fn parse_number(text: &str) -> Option<f64> {
    let t = text.trim().replace('\u{2212}', "-").replace(' ', "");
    if t.is_empty() {
        return None;
    }
    let v = match t.split_once('/') {
        Some((a, b)) => a.parse::<f64>().ok()? / b.parse::<f64>().ok()?,
        None => t.parse::<f64>().ok()?,
    };
    v.is_finite().then_some(v)
}

fn judge(part: &Part, response: Option<&str>) -> PartVerdict {
    let given = response.map(str::trim).unwrap_or("");
    let verdict = |right: bool, message: String| PartVerdict {
        key: part.field.key.clone(),
        right,
        message,
    };
    if given.is_empty() {
        return verdict(false, "no answer given.".into());
    }
    match &part.expected {
        Expected::Number {
            value,
            tolerance,
            mistakes,
            ..
        } => match parse_number(given) {
            None => verdict(
                false,
                format!("“{given}” is not a number. Hint: {}", part.hint),
            ),
            Some(x) if tolerance.accepts(*value, x) => verdict(true, "right.".into()),
            Some(x) => {
                let hint = mistakes
                    .iter()
                    .find(|m| tolerance.accepts(m.value, x))
                    .map_or(part.hint.as_str(), |m| m.hint.as_str());
                verdict(false, format!("Hint: {hint}"))
            }
        },
        Expected::Choice { correct } => {
            let options: &[Choice] = match &part.field.input {
                Input::Choice { options } => options,
                Input::Number { .. } => &[],
            };
            if !options.iter().any(|o| o.name == given) {
                verdict(false, "pick one of the options.".into())
            } else if given == correct {
                verdict(true, "right.".into())
            } else {
                verdict(false, format!("Hint: {}", part.hint))
            }
        }
    }
}

/// Judges `responses` (part key → what the student typed or picked) against `answer`.
pub fn check(answer: &Answer, responses: &[(String, String)]) -> Verdict {
    let parts: Vec<PartVerdict> = answer
        .parts
        .iter()
        .map(|p| {
            let r = responses
                .iter()
                .find(|(k, _)| *k == p.field.key)
                .map(|(_, v)| v.as_str());
            judge(p, r)
        })
        .collect();
    let right = parts.iter().all(|p| p.right);
    let wrong = parts.iter().filter(|p| !p.right).count();
    let text = if right {
        "Right! Compare your reasoning with the worked answer below.".to_string()
    } else if parts.len() == 1 {
        format!("Not yet: {}", parts[0].message)
    } else {
        format!(
            "Not yet: {wrong} of {} parts to revisit. {}",
            parts.len(),
            parts
                .iter()
                .enumerate()
                .map(|(i, p)| format!("({}) {}", (b'a' + i as u8) as char, p.message))
                .collect::<Vec<_>>()
                .join(" ")
        )
    };
    Verdict { right, parts, text }
}
