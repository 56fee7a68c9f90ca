//! The models of a log or a run that a passport describes ([`Outputs`]): each gyro output
//! (each channel, then each combined output) from its Allan fit on the octave grid, and the
//! accelerometer on its axis (`a_RS_S_x` for `w_RS_S_x`; a combined output's is the first
//! channel's), else the first.

use serde::{Deserialize, Serialize};

use super::{ImuModel, Origin, Sensor, SensorModel};
use crate::analysis::allan::TauGrid;
use crate::analysis::identify::FitPlan;
use crate::analysis::run::{ChannelAnalysis, RunAnalysis};
use crate::analysis::summary::{summarize, ChannelSummary, SummaryError};
use crate::catalogue::Catalogue;
use crate::fusion::FusionMethod;
use crate::io::choose::on_axis_of;
use crate::io::log::Quantity;
use crate::io::report::ChannelFound;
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

/// The terms of one channel `y` of `sensor` (°/s or m/s²) and its Allan analysis.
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

/// Channel `k` of `rec`, identified as `sensor`.
fn identify_at(rec: &Record, sensor: Sensor, k: usize) -> Result<Identified, FromLogError> {
    let (name, y) = rec.series().nth(k).expect("a channel of the record");
    identify(sensor, name, y).map_err(|error| FromLogError {
        name: name.to_string(),
        error,
    })
}

/// The accelerometer channel of `accels` (m/s²) on the axis of the gyro channel `gyro`.
///
/// # Errors
/// The Allan analysis refused the channel.
pub fn log_accel(accels: &Record, gyro: &str) -> Result<Identified, FromLogError> {
    let k = on_axes(accels.names(), &[gyro])
        .first()
        .copied()
        .unwrap_or(0);
    identify_at(accels, Sensor::Accelerometer, k)
}

/// [`log_accel`] for each of the gyro channels `gyros`, each accelerometer once.
pub fn log_accels(accels: &Record, gyros: &[String]) -> Vec<Result<Identified, FromLogError>> {
    (on_axes(accels.names(), gyros).into_iter())
        .map(|k| identify_at(accels, Sensor::Accelerometer, k))
        .collect()
}

/// The accelerometer channels of a read's `channels` on the axes of `gyros`, each once.
pub fn accel_channels_for(channels: &[ChannelFound], gyros: &[String]) -> Vec<String> {
    let accels: Vec<&String> = (channels.iter())
        .filter(|c| c.quantity == Quantity::Acceleration)
        .map(|c| &c.name)
        .collect();
    let ks = on_axes(&accels, gyros);
    ks.into_iter().map(|k| accels[k].clone()).collect()
}

/// The indices of `names` [`on_axis_of`] each of `gyros`, each once, in order.
fn on_axes(names: &[impl AsRef<str>], gyros: &[impl AsRef<str>]) -> Vec<usize> {
    let mut ks: Vec<usize> = (gyros.iter())
        .filter_map(|g| on_axis_of(g.as_ref(), names.iter().map(AsRef::as_ref)))
        .collect();
    ks.sort_unstable();
    ks.dedup();
    ks
}

/// One gyro output a passport can describe: a channel, or a combined output of the array.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GyroOutput {
    /// What `gyroarray export --gyro` takes: the channel's name, or the method's (`kalman`).
    pub id: String,
    /// In words, for the page's choice.
    pub label: String,
    /// The channel on whose axis its accelerometer is: itself, or the array's first.
    pub axis_of: String,
    /// Its terms.
    pub model: SensorModel,
}

/// Every gyro output of an analysed log or run, and the accelerometers identified with it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Outputs {
    /// The record's name.
    pub origin: Origin,
    /// The record's rate (Hz).
    pub log_rate_hz: f64,
    /// Each channel, then each combined output.
    pub gyros: Vec<GyroOutput>,
    /// The accelerometers identified (none for a gyro-only log).
    pub accels: Vec<SensorModel>,
}

impl Outputs {
    /// The outputs of `run` ([`analyses`]), of the record `origin`, with `accels`; `None`
    /// when the run has no channel.
    pub fn of_run(origin: Origin, run: &RunAnalysis, accels: Vec<SensorModel>) -> Option<Outputs> {
        let first = run.channels.first()?.name.clone();
        let channels: Vec<&str> = run.channels.iter().map(|c| c.name.as_str()).collect();
        let gyros = (analyses(run).into_iter())
            .map(|(a, method)| match method {
                None => GyroOutput {
                    id: a.name.clone(),
                    label: a.name.clone(),
                    axis_of: a.name.clone(),
                    model: run_output(a),
                },
                Some(m) => {
                    let mut model = run_output(a);
                    model.missing.push(format!(
                        "the gyro terms are of the {}, the array's output from {}, for a filter fed the fused rate; the accelerometer is the one on {first}'s axis",
                        m.label(),
                        channels.join(", ")
                    ));
                    GyroOutput {
                        id: m.name().into(),
                        label: format!("the array: {}", m.label()),
                        axis_of: first.clone(),
                        model,
                    }
                }
            })
            .collect();
        Some(Outputs {
            origin,
            log_rate_hz: run.record.sample_rate_hz,
            gyros: with_others(gyros),
            accels,
        })
    }

    /// The index of the output `choice` names (its id, or its 1-based number).
    ///
    /// # Errors
    /// No output has that id or number.
    pub fn find(&self, choice: &str) -> Result<usize, String> {
        let choice = choice.trim();
        let by_number = choice.parse::<usize>().ok().and_then(|n| n.checked_sub(1));
        (self.gyros.iter().position(|g| g.id == choice))
            .or(by_number.filter(|&k| k < self.gyros.len()))
            .ok_or_else(|| {
                let ids: Vec<&str> = self.gyros.iter().map(|g| g.id.as_str()).collect();
                format!(
                    "gyro: '{choice}' is not an output of this record; give one of {} (or its number, 1 to {})",
                    ids.join(", "),
                    ids.len()
                )
            })
    }

    /// The model of output `k`: its terms and the accelerometer on its axis.
    ///
    /// # Panics
    /// If `k` is not an index of [`Outputs::gyros`].
    pub fn model(&self, k: usize) -> ImuModel {
        let g = &self.gyros[k];
        let gyro = g.model.clone();
        let accels = self.accels.iter().map(|a| a.channel.as_str());
        let accel = on_axis_of(&g.axis_of, accels).map(|i| self.accels[i].clone());
        ImuModel {
            origin: self.origin.clone(),
            gyro: Some(gyro),
            accel,
            log_rate_hz: Some(self.log_rate_hz),
        }
    }
}

/// `gyros`, each noting in its `missing` (so every file says it) the others, if any.
fn with_others(mut gyros: Vec<GyroOutput>) -> Vec<GyroOutput> {
    let ids: Vec<String> = gyros.iter().map(|g| g.id.clone()).collect();
    if ids.len() > 1 {
        for (k, g) in gyros.iter_mut().enumerate() {
            let mut others = ids.clone();
            others.remove(k);
            g.model.missing.push(format!(
                "the files describe one gyro output, {}; {} have files of their own ({})",
                g.id,
                others.join(", "),
                crate::format::Action::ChooseOne
            ));
        }
    }
    gyros
}

/// `run`'s gyro outputs: each channel, then each combined output with its method.
pub fn analyses(run: &RunAnalysis) -> Vec<(&ChannelAnalysis, Option<FusionMethod>)> {
    let combined = run.combined.iter().flat_map(|c| c.all());
    (run.channels.iter().map(|c| (c, None)))
        .chain(combined.map(|c| (&c.analysis, Some(c.method))))
        .collect()
}

/// The gyro terms of one output of a run, as [`identify`] gives them for its series.
fn run_output(a: &ChannelAnalysis) -> SensorModel {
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

    /// Three gyro axes of white noise plus a slow random walk, 50 Hz, 40 min; axis `k` has
    /// white noise (k + 1) times the first's, so that each axis has terms of its own.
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
        for (k, col) in cols.iter_mut().enumerate() {
            let mut b = 0.0;
            for _ in 0..n {
                b += 1e-5 * uniform();
                col.push(b + 0.01 * (k + 1) as f64 * uniform());
            }
        }
        let names = ["w_x", "w_y", "w_z"].map(String::from).to_vec();
        Record::new(f, names, cols).unwrap()
    }

    fn analysed(rec: &Record) -> RunAnalysis {
        let choice = ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: 11_500.0,
            typed_rrw_deg_h_rt_h: None,
        };
        run::analyse(rec, choice).unwrap()
    }

    /// The accelerometers of `rec`'s channels renamed a_x, a_y, a_z, in m/s².
    fn accels(rec: &Record) -> Record {
        let names = ["a_x", "a_y", "a_z"].map(String::from).to_vec();
        Record::new(50.0, names, rec.channels().to_vec()).unwrap()
    }

    #[test]
    fn every_channel_and_every_combined_output_can_be_exported_each_with_its_own_terms() {
        let rec = gyros();
        let run = analysed(&rec);
        let out = Outputs::of_run(Origin::Log("log.csv".into()), &run, Vec::new()).unwrap();
        let ids: Vec<&str> = out.gyros.iter().map(|g| g.id.as_str()).collect();
        let combined: Vec<&str> = (run.combined.as_ref().unwrap().all().into_iter())
            .map(|c| c.method.name())
            .collect();
        assert!(
            combined.contains(&"kalman") && combined.contains(&"mean"),
            "{combined:?}"
        );
        assert_eq!(ids, [&["w_x", "w_y", "w_z"][..], &combined].concat());
        // Each channel's model is the one `identify` gives for that channel's series, to the
        // bit, not the first channel's.
        for (k, (name, y)) in rec.series().enumerate() {
            let m = out.model(k);
            let g = m.gyro.as_ref().unwrap();
            let want = identify(Sensor::Gyro, name, y).unwrap().model;
            assert_eq!(g.white, want.white, "{name}");
            assert_eq!(g.random_walk, want.random_walk, "{name}");
            assert_eq!(g.channel, name);
            assert_eq!(m.log_rate_hz, Some(50.0));
            let note = g.missing.last().unwrap();
            assert!(
                note.starts_with(&format!("the files describe one gyro output, {name}; ")),
                "{note}"
            );
            for other in ids.iter().filter(|&&i| i != name) {
                assert!(note.contains(other), "{note}");
            }
        }
        // The axes differ, so a file of the second is not the first's.
        let white = |k: usize| out.model(k).gyro.unwrap().white.unwrap().value;
        assert!(white(1) > 1.5 * white(0), "{} {}", white(1), white(0));
        // The combined outputs: their run's terms, accelerometer on the first channel's axis.
        let kalman = out.find("kalman").unwrap();
        let k = run.combined.as_ref().unwrap().kalman.as_ref().unwrap();
        assert_eq!(out.gyros[kalman].model.white, run_output(&k.analysis).white);
        assert_eq!(out.gyros[kalman].axis_of, "w_x");
        assert_eq!(out.find("2"), Ok(1));
        assert_eq!(out.find("w_z"), Ok(2));
        let e = out.find("w_q").unwrap_err();
        assert!(
            e.contains("w_x, w_y, w_z, kalman") && e.contains("1 to"),
            "{e}"
        );
        assert!(out.find("0").is_err() && out.find(&format!("{}", ids.len() + 1)).is_err());
    }

    #[test]
    fn the_accelerometer_follows_the_gyros_axis() {
        let rec = gyros();
        let accels = accels(&rec);
        let a = log_accel(&accels, "w_z").unwrap();
        assert_eq!(a.model.channel, "a_z");
        assert_eq!(a.model.sensor, Sensor::Accelerometer);
        let names = rec.names().to_vec();
        let all: Vec<SensorModel> = (log_accels(&accels, &names).into_iter())
            .map(|a| a.unwrap().model)
            .collect();
        let channels: Vec<&str> = all.iter().map(|a| a.channel.as_str()).collect();
        assert_eq!(channels, ["a_x", "a_y", "a_z"]);
        let run = analysed(&rec);
        let out = Outputs::of_run(Origin::Log("log.csv".into()), &run, all.clone()).unwrap();
        for (k, g) in out.gyros.iter().enumerate() {
            let accel = out.model(k).accel.unwrap();
            let want = g.axis_of.replace("w_", "a_");
            assert_eq!(accel.channel, want, "{}", g.id);
            assert_eq!(Some(&accel), all.iter().find(|a| a.channel == want));
        }
        // Without accelerometers the model has none (the passport then marks placeholders).
        let bare = Outputs::of_run(Origin::Log("log.csv".into()), &run, Vec::new()).unwrap();
        assert_eq!(bare.model(1).accel, None);
    }

    #[test]
    fn a_single_output_has_no_other_to_name() {
        let run = analysed(&gyros());
        let out = Outputs::of_run(Origin::Log("log.csv".into()), &run, Vec::new()).unwrap();
        let mut one = out.gyros[0].clone();
        one.model.missing.pop();
        let alone = with_others(vec![one.clone()]);
        assert_eq!(alone, [one]);
    }
}
