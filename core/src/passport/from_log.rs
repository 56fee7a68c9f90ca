//! The model of a log, as `gyroarray export DATA` and the page build it: the terms of the
//! record's first gyro channel and of the accelerometer on the same axis, each from its
//! Allan fit on the octave grid; and the model of one output of an analysed run.
//!
//! A passport describes one gyro axis and one accelerometer axis. A record of several gyro
//! channels gives its first one's terms, and the passport says which were left out; the
//! accelerometer is the one whose name has the gyro's axis (`a_RS_S_x` for `w_RS_S_x`),
//! else the first.

use serde::Serialize;

use super::{ImuModel, Origin, Sensor, SensorModel};
use crate::analysis::allan::TauGrid;
use crate::analysis::identify::FitPlan;
use crate::analysis::run::{ChannelAnalysis, RunAnalysis};
use crate::analysis::summary::{summarize, ChannelSummary, SummaryError};
use crate::io::choose::on_axis_of;
use crate::record::{Record, Series};

/// A channel's terms and the Allan analysis they came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Identified {
    /// The terms.
    pub model: SensorModel,
    /// The channel's Allan curve, fit and minimum (in the record's unit).
    pub summary: ChannelSummary,
}

/// Why a log's channel gives no terms.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{name}: {error}")]
pub struct FromLogError {
    /// The channel.
    pub(crate) name: String,
    /// What the Allan analysis said.
    pub(crate) error: SummaryError,
}

/// The terms of one channel `y` of `sensor` (in its record's unit: °/s or m/s²) and its
/// Allan analysis (see [`super::identified`]).
///
/// # Errors
/// The Allan analysis refused the channel.
pub fn identify(sensor: Sensor, name: &str, y: Series<'_>) -> Result<Identified, SummaryError> {
    let plan = FitPlan::for_series(y, &TauGrid::Octave);
    let summary = summarize(y, &TauGrid::Octave, &plan)?;
    let model =
        SensorModel::from_terms(sensor, name, &summary.best, Some(summary.bias_drift_tau_s));
    Ok(Identified { model, summary })
}

/// The first channel of `rec`, or the one on the axis of the channel named `like`,
/// identified as `sensor`; and the names of the others.
fn identify_one(
    rec: &Record,
    sensor: Sensor,
    like: Option<&str>,
) -> Result<(Identified, Vec<String>), FromLogError> {
    let names = rec.names();
    let k = like
        .and_then(|l| on_axis_of(l, names.iter().map(String::as_str)))
        .unwrap_or(0);
    let (name, y) = rec.series().nth(k).expect("a record has a channel");
    let got = identify(sensor, name, y).map_err(|error| FromLogError {
        name: name.to_string(),
        error,
    })?;
    let others = names
        .iter()
        .enumerate()
        .filter(|&(i, _)| i != k)
        .map(|(_, n)| n.clone())
        .collect();
    Ok((got, others))
}

/// The gyro of a log: the first channel of `gyros` (a record of gyro channels in °/s). When
/// the record has more, the model says which were left out (in its `missing`, so every file
/// says it), and that text is returned too.
///
/// # Errors
/// The Allan analysis refused the channel.
pub fn log_gyro(gyros: &Record) -> Result<(Identified, Option<String>), FromLogError> {
    let (gyro, others) = identify_one(gyros, Sensor::Gyro, None)?;
    Ok(with_left_out(gyro, &others))
}

/// [`log_gyro`] of a record already analysed as `run`: its first channel's Allan analysis
/// is the run's (the same series and fit plan, see [`run_output`]), so it is not computed
/// twice. `None` when the run has no channel.
pub fn log_gyro_of_run(gyros: &Record, run: &RunAnalysis) -> Option<(Identified, Option<String>)> {
    let first = run.channels.first()?;
    let gyro = Identified {
        model: run_output(first),
        summary: first.output.summary.clone(),
    };
    let others: Vec<String> = gyros
        .names()
        .iter()
        .filter(|n| **n != first.name)
        .cloned()
        .collect();
    Some(with_left_out(gyro, &others))
}

/// `gyro` with the note that the `others` were left out, if any.
fn with_left_out(mut gyro: Identified, others: &[String]) -> (Identified, Option<String>) {
    if others.is_empty() {
        return (gyro, None);
    }
    let text = format!(
        "the files describe one gyro axis, {}; {} left out ({})",
        gyro.model.channel,
        others.join(", "),
        crate::format::Action::ChooseOne
    );
    gyro.model.missing.push(text.clone());
    (gyro, Some(text))
}

/// The accelerometer of a log: the channel of `accels` (accelerometer channels in m/s²) on
/// the axis of the gyro channel named `gyro` (the model's `channel`), else its first.
///
/// # Errors
/// The Allan analysis refused the channel.
pub fn log_accel(accels: &Record, gyro: &str) -> Result<Identified, FromLogError> {
    identify_one(accels, Sensor::Accelerometer, Some(gyro)).map(|(a, _)| a)
}

/// The model of the log `name` whose gyro record is `gyros`: `gyro` and `accel` from
/// [`log_gyro`] and [`log_accel`], at the gyros' rate.
pub fn log_model(
    name: &str,
    gyros: &Record,
    gyro: SensorModel,
    accel: Option<SensorModel>,
) -> ImuModel {
    ImuModel {
        origin: Origin::Log(name.to_string()),
        gyro: Some(gyro),
        accel,
        log_rate_hz: Some(gyros.sample_rate_hz()),
    }
}

/// The gyro terms of one output of an analysed run (a gyro, or a combined output such as
/// the virtual gyro): its Allan fit's preferred estimates, as [`identify`] gives them for the
/// same series and fit plan.
pub fn run_output(a: &ChannelAnalysis) -> SensorModel {
    let s = &a.output.summary;
    SensorModel::from_terms(Sensor::Gyro, &a.name, &s.best, Some(s.bias_drift_tau_s))
}

/// `v` as the JSON `gyroarray export --json` prints: pretty, ending in a newline.
pub fn json<T: Serialize>(v: &T) -> String {
    let mut s = serde_json::to_string_pretty(v).expect("a passport serializes");
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::run::{self, ModelChoice};

    /// Three gyro axes of white noise plus a slow random walk, 50 Hz, 40 min.
    fn gyros() -> Record {
        let (n, f) = (120_000usize, 50.0);
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut cols: Vec<Vec<f64>> = (0..3).map(|_| Vec::with_capacity(n)).collect();
        for col in cols.iter_mut() {
            let mut b = 0.0;
            for _ in 0..n {
                b += 1e-5 * uniform();
                col.push(b + 0.01 * uniform());
            }
        }
        let names = ["w_x", "w_y", "w_z"].map(String::from).to_vec();
        Record::new(f, names, cols).unwrap()
    }

    #[test]
    fn a_logs_gyro_is_its_first_channel_and_names_the_others() {
        let rec = gyros();
        let (g, note) = log_gyro(&rec).unwrap();
        assert_eq!(g.model.channel, "w_x");
        let note = note.unwrap();
        assert_eq!(
            note,
            format!(
                "the files describe one gyro axis, w_x; w_y, w_z left out ({})",
                crate::format::Action::ChooseOne
            )
        );
        assert_eq!(g.model.missing.last(), Some(&note));
        let m = log_model("log.csv", &rec, g.model, None);
        assert_eq!(m.log_rate_hz, Some(50.0));
        assert_eq!(m.origin, Origin::Log("log.csv".into()));
    }

    #[test]
    fn the_accelerometer_is_taken_on_the_gyros_axis() {
        let rec = gyros();
        let accels = Record::new(
            50.0,
            ["a_x", "a_y", "a_z"].map(String::from).to_vec(),
            rec.channels().to_vec(),
        )
        .unwrap();
        let mut gyro = log_gyro(&rec).unwrap().0.model;
        gyro.channel = "w_z".into();
        let a = log_accel(&accels, &gyro.channel).unwrap();
        assert_eq!(a.model.channel, "a_z");
        assert_eq!(a.model.sensor, Sensor::Accelerometer);
    }

    #[test]
    fn a_runs_first_gyro_has_the_terms_its_log_gives() {
        // The page builds the passport of a simulation from its run, and the CLI's from the
        // record: for the record's first channel the two must agree to the bit.
        let rec = gyros();
        let run = run::analyse(
            &rec,
            ModelChoice::Identify {
                sqrt_q_omega_deg_h_rt_s: 11_500.0,
                typed_rrw_deg_h_rt_h: None,
            },
        )
        .unwrap();
        let from_run = run_output(&run.channels[0]);
        let (from_log, _) = identify_one(&rec, Sensor::Gyro, None).unwrap();
        assert_eq!(from_run, from_log.model);
        assert!(from_run.white.is_some());
        let (of_run, note) = log_gyro_of_run(&rec, &run).unwrap();
        assert_eq!((of_run, note), log_gyro(&rec).unwrap());
    }
}
