//! Section 8's exercises: the catalogue the page builds them from, and each exercise's answer
//! for the page's current settings, computed by [`gyroarray::classroom`]. The theory
//! exercises answer at once (main thread); the Monte Carlo and the real log are the worker's
//! ([`spread_answer`], [`log_answer`]). The page keeps the answer it was given and sends it
//! back with the student's responses to [`check`], so checking never recomputes.

use gyroarray::analysis::correlation;
use gyroarray::analysis::run::{self, ModelChoice};
use gyroarray::classroom::{self, Answer, Exercise, Preview, Verdict};
use gyroarray::io::input::{load, LoadOptions};
use gyroarray::model::config::ArrayConfig;
use gyroarray::model::PAGE_MAX_RECORD_VALUES;
use gyroarray::Catalogue;
use serde::Serialize;

use super::Table;

/// What the page shows of an exercise before any answer: its name, title, goal and time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExerciseInfo {
    /// The stable name (`data-exercise`, `#ex=NAME`).
    pub name: &'static str,
    /// The title.
    pub title: &'static str,
    /// The learning goal.
    pub goal: &'static str,
    /// About how many minutes it takes.
    pub minutes: u32,
    /// Where the answer is computed: `settings` (at once, from section 1), `monte-carlo`
    /// (the worker, over section 7's runs) or `log` (the worker, from the sample log).
    pub source: &'static str,
    /// For an exercise answered from data, its task and fields before the run.
    pub preview: Option<Preview>,
}

/// Every exercise, in the page's order.
pub fn catalogue() -> Vec<ExerciseInfo> {
    Exercise::ALL
        .iter()
        .map(|&e| ExerciseInfo {
            name: e.name(),
            title: e.label(),
            goal: e.goal(),
            minutes: e.minutes(),
            source: match e {
                Exercise::EstimatorSpread => "monte-carlo",
                Exercise::RealLog => "log",
                _ => "settings",
            },
            preview: classroom::preview(e),
        })
        .collect()
}

fn model(config: &ArrayConfig) -> Result<gyroarray::model::ArrayModel, String> {
    config
        .validate_with_limit(PAGE_MAX_RECORD_VALUES)
        .map_err(|e| format!("section 1: {e}"))
}

/// The answer of exercise `name` for section 1's config `json`, for the exercises that need
/// no simulation.
///
/// # Errors
/// An unknown name, an exercise the worker answers, a config the exercise cannot use.
pub fn settings_answer(name: &str, json: &str) -> Result<Answer, String> {
    let exercise: Exercise = name
        .parse()
        .map_err(|e: gyroarray::catalogue::UnknownName| e.to_string())?;
    let config = ArrayConfig::from_json(json).map_err(|e| format!("section 1: {e}"))?;
    let answer = match exercise {
        // The limit is the point: a ρ beyond it must not stop the answer.
        Exercise::PdLimit => classroom::pd_limit(&config),
        Exercise::RfSqrtN => classroom::rf_sqrt_n(&model(&config)?),
        Exercise::BandwidthArw => classroom::bandwidth_arw(&model(&config)?),
        Exercise::Table5Claim => classroom::table5_claim(&model(&config)?),
        Exercise::EstimatorSpread | Exercise::RealLog => {
            return Err(format!("{name} is answered by the worker"))
        }
    };
    answer.map_err(|e| e.to_string())
}

/// The estimator-spread answer and the Monte Carlo table it was read from (section 7's).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpreadAnswer {
    /// The exercise's answer.
    pub answer: Answer,
    /// Table "monte-carlo" of the same runs.
    pub table: Table,
}

/// The estimator-spread answer: both estimators over `runs` seeds of section 1's config `json`.
///
/// # Errors
/// A config that does not validate, a run count outside the Monte Carlo's range, no estimate.
pub fn spread_answer(json: &str, runs: usize) -> Result<SpreadAnswer, String> {
    let config = ArrayConfig::from_json(json).map_err(|e| format!("section 1: {e}"))?;
    model(&config)?;
    let mc = correlation::monte_carlo(&config, runs).map_err(|e| e.to_string())?;
    let answer = classroom::estimator_spread(&mc, config.seed).map_err(|e| e.to_string())?;
    Ok(SpreadAnswer {
        answer,
        table: super::monte_carlo(&mc, runs),
    })
}

/// The real-log answer for the log `bytes` (named `file`), read and analysed as section 2
/// reads a file with the defaults (its channels, units and rate as the file says them) and a
/// filter of √q_ω `sqrt_q_omega` °/h/√s (none: the core's default).
///
/// # Errors
/// A file the readers refuse, an analysis that fails, an ARW not resolved.
pub fn log_answer(bytes: &[u8], file: &str, sqrt_q_omega: Option<f64>) -> Result<Answer, String> {
    let loaded = load(bytes, &LoadOptions::new(None, PAGE_MAX_RECORD_VALUES))
        .map_err(|e| format!("{file}: {e}"))?;
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: gyroarray::model::config::sqrt_q_omega_or_default(sqrt_q_omega),
        typed_rrw_deg_h_rt_h: None,
    };
    let r = run::analyse(&loaded.record, choice).map_err(|e| format!("{file}: {e}"))?;
    classroom::real_log(&r, file).map_err(|e| e.to_string())
}

/// The verdict on `responses` (JSON object: part key → text) for `answer` (JSON, as one of the
/// functions above returned it).
///
/// # Errors
/// Either JSON is not what the page sends.
pub fn check(answer: &str, responses: &str) -> Result<Verdict, String> {
    let answer: Answer = serde_json::from_str(answer)
        .map_err(|_| "the exercise's answer could not be read; reload the page".to_string())?;
    let map: serde_json::Map<String, serde_json::Value> = serde_json::from_str(responses)
        .map_err(|_| "the responses could not be read; reload the page".to_string())?;
    let pairs: Vec<(String, String)> = map
        .into_iter()
        .map(|(k, v)| (k, v.as_str().map_or_else(|| v.to_string(), str::to_string)))
        .collect();
    Ok(classroom::check(&answer, &pairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &[u8] = include_bytes!("../../../www/data/px4-sensor-combined-gyro.csv");

    #[test]
    fn every_exercise_answers_for_the_default_settings() {
        let json = gyroarray::model::presets::table1(-0.13).to_json();
        for info in catalogue() {
            let answer = match info.source {
                "settings" => settings_answer(info.name, &json),
                "monte-carlo" => {
                    let mut c = gyroarray::model::presets::table1(-0.13);
                    c.duration_s = 600.0;
                    spread_answer(&c.to_json(), 3).map(|s| s.answer)
                }
                _ => log_answer(SAMPLE, "sample.csv", None),
            }
            .unwrap_or_else(|e| panic!("{}: {e}", info.name));
            assert_eq!(answer.exercise.name(), info.name);
            assert!(!answer.parts.is_empty() && !answer.steps.is_empty());
            // The page's round trip: the answer as JSON back with nothing typed is not right.
            let v = check(&serde_json::to_string(&answer).unwrap(), "{}").unwrap();
            assert!(!v.right);
        }
    }

    #[test]
    fn the_sample_log_resolves_its_arw_but_not_its_rrw() {
        let a = log_answer(SAMPLE, "sample.csv", None).unwrap();
        let rrw = a
            .parts
            .iter()
            .find(|p| p.field.key == "rrw_resolved")
            .unwrap();
        assert!(
            matches!(&rrw.expected, classroom::Expected::Choice { correct, .. } if correct == "no")
        );
    }

    #[test]
    fn the_limit_is_answered_for_a_rho_beyond_it() {
        let mut c = gyroarray::model::presets::table1(-0.13);
        c.rrw_correlation = gyroarray::model::config::Correlation::Constant(-0.2);
        let a = settings_answer("pd-limit", &c.to_json()).unwrap();
        let v = check(
            &serde_json::to_string(&a).unwrap(),
            r#"{"rho": "-1/7", "n_max": "5"}"#,
        )
        .unwrap();
        assert!(v.right, "{v:?}");
        assert!(settings_answer("rf-sqrt-n", &c.to_json()).is_err());
    }
}
