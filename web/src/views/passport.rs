//! The page's units passport: the noise model of the run shown (a log's first gyro and its
//! accelerometer, or a simulation's first gyro), or of a datasheet typed in; its terms and
//! every tool's fields as tables, one download per tool, and the datasheet's Allan curve
//! over the record's. The model, the numbers and the files are the core's
//! ([`gyroarray::passport`]), the same as `gyroarray export` writes.

use gyroarray::analysis::run::RunAnalysis;
use gyroarray::analysis::summary::ChannelSummary;
use gyroarray::passport::from_log::{self, json, FromLogError, Identified};
use gyroarray::passport::{
    datasheet, tables, tools, ImuModel, Origin, Passport, PassportError, PassportOptions, Sensor,
    SensorModel, Tool,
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
    /// The curve, in the chart's unit ([`chart_unit`]).
    pub curve: Curve,
}

/// What a run gives the passport: its model, the virtual gyro's terms, the curves, and
/// what to know. Sent to the page with the run's view and handed back to [`passport_view`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PassportSource {
    /// The model of the record; `None` when no channel gave terms (see `notes`).
    pub model: Option<ImuModel>,
    /// The Kalman virtual gyro's terms, when the run has a filter.
    pub virtual_gyro: Option<SensorModel>,
    /// The record's Allan curves of the model's channels.
    pub curves: Vec<RecordCurve>,
    /// What the user should know about the model (no accelerometer channel, a channel that
    /// gave no terms).
    pub notes: Vec<String>,
}

/// The unit the passport's chart shows a sensor's Allan deviation in, and the factor from
/// the record's unit (°/s, m/s²).
pub fn chart_unit(sensor: Sensor) -> (&'static str, f64) {
    match sensor {
        Sensor::Gyro => ("°/h", units::bias_from_internal(1.0)),
        Sensor::Accelerometer => ("m/s²", 1.0),
    }
}

fn record_curve(sensor: Sensor, label: &str, s: &ChannelSummary) -> RecordCurve {
    let role = match sensor {
        Sensor::Gyro => Role::Series(0),
        Sensor::Accelerometer => Role::Series(2),
    };
    let scale = chart_unit(sensor).1;
    RecordCurve {
        sensor,
        curve: super::figures::allan_curve(label.to_string(), role, &s.allan, scale, true),
    }
}

/// The passport source of a run of `what` (a simulation): its first gyro's terms, and the
/// virtual gyro's.
pub fn of_run(run: &RunAnalysis, what: &str) -> PassportSource {
    let Some(first) = run.channels.first() else {
        return PassportSource::default();
    };
    let gyro = from_log::run_output(first);
    let curves = vec![record_curve(
        Sensor::Gyro,
        &format!("{} (record)", first.name),
        &first.output.summary,
    )];
    PassportSource {
        model: Some(ImuModel {
            origin: Origin::Log(what.to_string()),
            gyro: Some(gyro),
            accel: None,
            log_rate_hz: Some(run.record.sample_rate_hz),
        }),
        virtual_gyro: virtual_gyro(run),
        curves,
        notes: Vec::new(),
    }
}

fn virtual_gyro(run: &RunAnalysis) -> Option<SensorModel> {
    let k = run.combined.as_ref()?.kalman.as_ref()?;
    Some(from_log::run_output(&k.analysis))
}

/// A log's accelerometer for the passport, identified before the gyros' run so that its
/// samples are not kept through it.
pub type LogAccel = Result<Option<Result<Identified, FromLogError>>, String>;

/// The accelerometer of `accels` (`Ok(None)`: the log has none, `Err`: why it could not be
/// read) paired with `gyros`' first channel, as `gyroarray export DATA` identifies it.
pub fn log_accel(accels: Result<Option<Record>, String>, gyros: &Record) -> LogAccel {
    let first = gyros.names().first().map_or("", String::as_str);
    accels.map(|a| a.map(|r| from_log::log_accel(&r, first)))
}

/// The passport source of the log `name`: `gyros` its record, `accel` ([`log_accel`]).
pub fn of_log(name: &str, gyros: &Record, accel: LogAccel, run: &RunAnalysis) -> PassportSource {
    // The run has analysed the record's first channel as `gyroarray export` does.
    let Some((gyro, _)) = from_log::log_gyro_of_run(gyros, run) else {
        return PassportSource::default();
    };
    let mut notes = Vec::new();
    let mut curves = vec![record_curve(
        Sensor::Gyro,
        &format!("{} (log)", gyro.model.channel),
        &gyro.summary,
    )];
    let accel = match accel {
        Ok(Some(a)) => match a {
            Ok(a) => {
                curves.push(record_curve(
                    Sensor::Accelerometer,
                    &format!("{} (log)", a.model.channel),
                    &a.summary,
                ));
                Some(a.model)
            }
            Err(e) => {
                notes.push(format!(
                    "The accelerometer {e}; the passport has the gyro's terms only."
                ));
                None
            }
        },
        Ok(None) => None,
        Err(e) => {
            notes.push(format!("No accelerometer terms: {e}."));
            None
        }
    };
    PassportSource {
        model: Some(from_log::log_model(name, gyros, gyro.model, accel)),
        virtual_gyro: virtual_gyro(run),
        curves,
        notes,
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
}

/// A file offered for download.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Download {
    /// A tool's name (as `--to` takes it), `passport`, or `virtual-kalibr`.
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
    /// The passport shown, as `gyroarray export --to passport --json` prints it.
    pub passport: Option<Passport>,
    /// Table "passport": each term in IEEE 952 and SI units, and per sample.
    pub terms: Option<Table>,
    /// Table "passport-tools": each tool's fields.
    pub tools: Option<Table>,
    /// One download per tool, the passport JSON, and the virtual gyro's Kalibr file.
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

    /// `tool`'s file of `p`, its placeholders named in `about`, before the download.
    fn of(p: &Passport, tool: Tool, id: &str, file: &str, label: &str) -> Self {
        let about = match p.tool(tool).placeholders() {
            Some(text) => format!("{} {text}", tool.about()),
            None => tool.about().to_string(),
        };
        Download::new(id, file, label, &about, tools::file(p, tool))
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
    let (model, default_rate) = match (shown, &sheet) {
        (Shown::Datasheet, Some(d)) => (Some(&d.model), d.rate_hz),
        _ => (source.model.as_ref(), None),
    };
    let popts = PassportOptions {
        rate_hz: opts.rate_hz.or(default_rate),
        conservative: opts.conservative,
    };
    let passport = model.and_then(|m| {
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
        for tool in Tool::ALL {
            downloads.push(Download::of(
                p,
                tool,
                tool.name(),
                tool.file_name(),
                tool.label(),
            ));
        }
        downloads.push(Download {
            mime: "application/json",
            ..Download::new("passport", "passport.json", "Passport JSON", "Every term and every tool's field with its unit and standard error, as gyroarray export --to passport --json prints it.", json(p))
        });
    }
    if let (Shown::Record, Some(v), Some(m)) = (shown, &source.virtual_gyro, &source.model) {
        let vm = ImuModel {
            gyro: Some(v.clone()),
            ..m.clone()
        };
        if let Ok(p) = Passport::new(&vm, &popts) {
            let d = Download::of(
                &p,
                Tool::Kalibr,
                "virtual-kalibr",
                "imu-virtual-gyro.yaml",
                "Kalibr imu.yaml of the virtual gyro",
            );
            downloads.push(Download {
                about: format!("The Kalman virtual gyro's terms in place of the first gyro's, for a filter fed the fused rate. {}", d.about),
                ..d
            });
        }
    }
    PassportView {
        shown,
        terms: passport.as_ref().map(tables::terms),
        tools: passport.as_ref().map(tables::tools),
        charts: charts(source, sheet.as_ref()),
        passport,
        downloads,
        caveats,
        errors,
    }
}

/// τ (s) for a datasheet's curve without a record: 0.01 s to 10⁴ s, 4 per decade.
fn default_taus() -> Vec<f64> {
    (0..=24)
        .map(|k: i32| libm::pow(10.0, -2.0 + f64::from(k) / 4.0))
        .collect()
}

/// One Allan chart per sensor that the record or the datasheet has: the record's curve with
/// its band, and the datasheet's implied curve √(N²/τ + (0.664·B)² + K²·τ/3) over it.
fn charts(
    source: &PassportSource,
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
        let record = source.curves.iter().find(|c| c.sensor == sensor);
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
