//! The page's units passport: the model of a gyro output of the run shown, or of a datasheet
//! typed in, as tables, one download per tool, and the datasheet's Allan curve over the
//! record's; all the core's ([`gyroarray::passport`]), as `gyroarray export` writes them.

use gyroarray::analysis::run::RunAnalysis;
use gyroarray::analysis::summary::ChannelSummary;
use gyroarray::passport::from_log::{self, json, FromLogError, Identified, Outputs};
use gyroarray::passport::{
    datasheet, tables, tools, ImuModel, Origin, Passport, PassportError, PassportOptions, Sensor,
    Tool,
};
use gyroarray::record::Record;
use gyroarray::units;
use serde::{Deserialize, Serialize};

use crate::charts::xy::Curve;
use crate::charts::Role;
use gyroarray::format::Table;

/// A record's Allan curve, for the chart the datasheet's curve is drawn over.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordCurve {
    /// The sensor the curve is of.
    pub sensor: Sensor,
    /// The model's channel it is of.
    pub channel: String,
    /// The curve, in the chart's unit ([`chart_unit`]).
    pub curve: Curve,
}

/// What a run gives the passport, sent with its view and handed back to [`passport_view`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PassportSource {
    /// The record's gyro outputs and accelerometers; `None` when no channel gave terms.
    pub outputs: Option<Outputs>,
    /// The record's Allan curves: each gyro output's and each accelerometer's.
    pub curves: Vec<RecordCurve>,
    /// What to know (no accelerometer channel, one that gave no terms).
    pub notes: Vec<String>,
}

/// The unit of the passport's chart of a sensor, and the factor from the record's (°/s, m/s²).
pub fn chart_unit(sensor: Sensor) -> (&'static str, f64) {
    match sensor {
        Sensor::Gyro => ("°/h", units::bias_from_internal(1.0)),
        Sensor::Accelerometer => ("m/s²", 1.0),
    }
}

fn record_curve(sensor: Sensor, channel: &str, what: &str, s: &ChannelSummary) -> RecordCurve {
    let role = match sensor {
        Sensor::Gyro => Role::Series(0),
        Sensor::Accelerometer => Role::Series(2),
    };
    let scale = chart_unit(sensor).1;
    let label = format!("{channel} ({what})");
    RecordCurve {
        sensor,
        channel: channel.to_string(),
        curve: super::figures::allan_curve(label, role, &s.allan, scale, true),
    }
}

/// The passport source of `run` of the record `origin` (`what` in the curves' labels).
fn of_outputs(
    origin: Origin,
    what: &str,
    run: &RunAnalysis,
    accels: Vec<Identified>,
) -> PassportSource {
    let curve =
        |sensor, (channel, s): (&str, &ChannelSummary)| record_curve(sensor, channel, what, s);
    let gyros = from_log::analyses(run)
        .into_iter()
        .map(|(a, _)| (a.name.as_str(), &a.output.summary));
    let mut curves: Vec<RecordCurve> = gyros.map(|g| curve(Sensor::Gyro, g)).collect();
    let a = accels
        .iter()
        .map(|a| (a.model.channel.as_str(), &a.summary));
    curves.extend(a.map(|a| curve(Sensor::Accelerometer, a)));
    let accels = accels.into_iter().map(|a| a.model).collect();
    PassportSource {
        outputs: Outputs::of_run(origin, run, accels),
        curves,
        notes: Vec::new(),
    }
}

/// The passport source of a run of `what` (a simulation): each of its gyro outputs.
pub fn of_run(run: &RunAnalysis, what: &str) -> PassportSource {
    of_outputs(Origin::Log(what.to_string()), "record", run, Vec::new())
}

/// A log's accelerometers, identified before the run so their samples are not kept through it.
pub type LogAccel = Result<Option<Vec<Result<Identified, FromLogError>>>, String>;

/// The accelerometers of `accels` (`Ok(None)`: none, `Err`: why not read) on `gyros`' axes.
pub fn log_accel(accels: Result<Option<Record>, String>, gyros: &Record) -> LogAccel {
    accels.map(|a| a.map(|r| from_log::log_accels(&r, gyros.names())))
}

/// The passport source of the log `name` analysed as `run` ([`log_accel`]).
pub fn of_log(name: &str, accel: LogAccel, run: &RunAnalysis) -> PassportSource {
    let mut notes = Vec::new();
    let accels = match accel {
        Ok(Some(list)) => (list.into_iter())
            .filter_map(|a| {
                a.map_err(|e| {
                    notes.push(format!(
                        "The accelerometer {e}; the passport of a gyro on its axis has the gyro's terms only."
                    ));
                })
                .ok()
            })
            .collect(),
        Ok(None) => Vec::new(),
        Err(e) => {
            notes.push(format!("No accelerometer terms: {e}."));
            Vec::new()
        }
    };
    PassportSource {
        notes,
        ..of_outputs(Origin::Log(name.to_string()), "log", run, accels)
    }
}

/// Which model the tables and files show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shown {
    /// The run's.
    #[default]
    Record,
    /// The datasheet's.
    Datasheet,
}

/// The passport form's choices, as JSON from the page.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViewOptions {
    /// Which model the tables and files show.
    #[serde(default)]
    pub show: Shown,
    /// A datasheet file's text (see [`datasheet`]), as the form built it; `None`: none typed.
    #[serde(default)]
    pub datasheet: Option<String>,
    /// The filter's rate (Hz); `None`: the log's (the datasheet's).
    #[serde(default)]
    pub rate_hz: Option<f64>,
    /// The conservative level; `None`: the estimates.
    #[serde(default)]
    pub conservative: Option<f64>,
    /// The gyro output's index in the source; the first when out of range.
    #[serde(default)]
    pub gyro: usize,
}

/// A file offered for download.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Download {
    /// A tool's name (as `--to` takes it), or `passport`.
    pub id: String,
    /// The file's name.
    pub file: String,
    /// The button's text: what it exports.
    pub label: String,
    /// What the file is for, in one sentence.
    pub about: String,
    /// Its MIME type.
    pub mime: &'static str,
    /// Its text.
    pub text: String,
}

/// A message for one field of the page's forms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FieldError {
    /// `rate`, `conservative`, `datasheet`, or a datasheet field (`gyro.angle_random_walk`).
    pub field: String,
    /// The core's message.
    pub message: String,
}

/// What the passport part of the page shows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PassportView {
    /// Which model is shown (the record's when the datasheet was asked for but is not valid).
    pub shown: Shown,
    /// The record's gyro outputs, in words.
    pub gyros: Vec<String>,
    /// The one chosen.
    pub gyro: usize,
    /// The passport shown, as `gyroarray export --to passport --json` prints it.
    pub passport: Option<Passport>,
    /// Table "passport": each term in IEEE 952 and SI units, and per sample.
    pub terms: Option<Table>,
    /// Table "passport-tools": each tool's fields.
    pub tools: Option<Table>,
    /// One download per tool and the passport JSON, each named by the model it is of.
    pub downloads: Vec<Download>,
    /// What to keep in mind: the source's notes, then the passport's caveats.
    pub caveats: Vec<String>,
    /// The record's and the datasheet's Allan curves, one chart per sensor.
    pub charts: super::Charts<&'static str>,
    /// What is wrong with the form, by field.
    pub errors: Vec<FieldError>,
}

impl Download {
    /// A text file `file` offered as "`label` (`file`)".
    fn new(id: &str, file: &str, label: &str, about: &str, text: String) -> Self {
        Download {
            id: id.into(),
            file: file.into(),
            label: format!("{label} ({file})"),
            about: about.into(),
            mime: "text/plain",
            text,
        }
    }

    /// `tool`'s file of `p` (the model of `what`), its placeholders named in `about`.
    fn of(p: &Passport, tool: Tool, what: &str) -> Self {
        let about = match p.tool(tool).placeholders() {
            Some(text) => format!("{} {text}", tool.about()),
            None => tool.about().to_string(),
        };
        let file = tool.file_name_of(what);
        Download::new(
            tool.name(),
            &file,
            tool.label(),
            &about,
            tools::file(p, tool),
        )
    }
}

fn field_error(e: &PassportError) -> FieldError {
    let field = match e {
        PassportError::BadRate(_) => "rate",
        PassportError::BadLevel(_) => "conservative",
        PassportError::Empty => "datasheet",
    };
    FieldError {
        field: field.into(),
        message: e.to_string(),
    }
}

/// The datasheet's model and rate, or the message for its field.
fn read_datasheet(text: &str) -> Result<datasheet::Datasheet, FieldError> {
    datasheet::read(text).map_err(|e| FieldError {
        field: e.field().map_or("datasheet", |f| f).to_string(),
        message: e.to_string(),
    })
}

/// The passport view of `source` with the form's `opts`.
pub fn passport_view(source: &PassportSource, opts: &ViewOptions) -> PassportView {
    let mut errors = Vec::new();
    let sheet = match opts.datasheet.as_deref() {
        Some(text) => read_datasheet(text).map_err(|e| errors.push(e)).ok(),
        None => {
            if opts.show == Shown::Datasheet {
                errors.push(FieldError {
                    field: "datasheet".into(),
                    message: "datasheet: type at least one gyro or accelerometer figure".into(),
                });
            }
            None
        }
    };
    let shown = match (&sheet, opts.show) {
        (Some(_), Shown::Datasheet) => Shown::Datasheet,
        _ => Shown::Record,
    };
    let outputs = source.outputs.as_ref();
    let gyros: Vec<String> = outputs.map_or_else(Vec::new, |o| {
        o.gyros.iter().map(|g| g.label.clone()).collect()
    });
    let gyro = if opts.gyro < gyros.len() {
        opts.gyro
    } else {
        0
    };
    let (model, what, default_rate) = match (shown, &sheet, outputs) {
        (Shown::Datasheet, Some(d), _) => (Some(d.model.clone()), sheet_name(d), d.rate_hz),
        (_, _, Some(o)) => (Some(o.model(gyro)), o.gyros[gyro].id.clone(), None),
        _ => (None, String::new(), None),
    };
    let popts = PassportOptions {
        rate_hz: opts.rate_hz.or(default_rate),
        conservative: opts.conservative,
    };
    let passport = model.as_ref().and_then(|m| {
        Passport::new(m, &popts)
            .map_err(|e| errors.push(field_error(&e)))
            .ok()
    });
    let mut caveats = if shown == Shown::Record {
        source.notes.clone()
    } else {
        Vec::new()
    };
    let mut downloads = Vec::new();
    if let Some(p) = &passport {
        caveats.extend(p.caveats.iter().cloned());
        downloads.extend(Tool::ALL.map(|tool| Download::of(p, tool, &what)));
        let file = tools::tagged("passport.json", &what);
        downloads.push(Download {
            mime: "application/json",
            ..Download::new("passport", &file, "Passport JSON", "Every term and every tool's field with its unit and standard error, as gyroarray export --to passport --json prints it.", json(p))
        });
    }
    let record = outputs.map(|o| o.model(gyro));
    PassportView {
        shown,
        gyros,
        gyro,
        terms: passport.as_ref().map(tables::terms),
        tools: passport.as_ref().map(tables::tools),
        charts: charts(source, record.as_ref(), sheet.as_ref()),
        passport,
        downloads,
        caveats,
        errors,
    }
}

/// The datasheet's name, for its files' names.
fn sheet_name(d: &datasheet::Datasheet) -> String {
    match &d.model.origin {
        Origin::Datasheet(n) if !n.is_empty() => format!("datasheet-{n}"),
        _ => "datasheet".into(),
    }
}

/// τ (s) for a datasheet's curve without a record: 0.01 s to 10⁴ s, 4 per decade.
fn default_taus() -> Vec<f64> {
    (0..=24)
        .map(|k: i32| libm::pow(10.0, -2.0 + f64::from(k) / 4.0))
        .collect()
}

/// One Allan chart per sensor: the chosen output's curve with its band, and the datasheet's
/// √(N²/τ + (0.664·B)² + K²·τ/3) over it.
fn charts(
    source: &PassportSource,
    record: Option<&ImuModel>,
    sheet: Option<&datasheet::Datasheet>,
) -> super::Charts<&'static str> {
    let mut out = super::Charts::default();
    for (id, sensor, title) in [
        ("passport-gyro", Sensor::Gyro, "Gyro Allan deviation"),
        (
            "passport-accel",
            Sensor::Accelerometer,
            "Accelerometer Allan deviation",
        ),
    ] {
        let (unit, k) = chart_unit(sensor);
        let channel = record.and_then(|m| match sensor {
            Sensor::Gyro => m.gyro.as_ref(),
            Sensor::Accelerometer => m.accel.as_ref(),
        });
        let record = channel.and_then(|m| {
            (source.curves.iter()).find(|c| c.sensor == sensor && c.channel == m.channel)
        });
        let model = sheet.and_then(|d| match sensor {
            Sensor::Gyro => d.model.gyro.as_ref(),
            Sensor::Accelerometer => d.model.accel.as_ref(),
        });
        let mut curves: Vec<Curve> = record.map(|c| c.curve.clone()).into_iter().collect();
        if let Some(m) =
            model.filter(|m| m.white.or(m.bias_instability).or(m.random_walk).is_some())
        {
            let tau_s = record.map_or_else(default_taus, |c| c.curve.xs());
            let name = match &sheet.map(|d| &d.model.origin) {
                Some(Origin::Datasheet(n)) => n.clone(),
                _ => String::new(),
            };
            let adev = tau_s.iter().map(|&t| m.adev(t) * k).collect();
            let label = format!("datasheet ({name})");
            curves.push(Curve::new(label, Role::Theory, tau_s, adev));
        }
        if curves.is_empty() {
            continue;
        }
        let chart = super::figures::allan_chart(title, unit, curves, Vec::new());
        out.put(id, chart);
    }
    out
}

#[cfg(test)]
#[path = "passport_tests.rs"]
mod tests;
