//! The user's log file: its analysis (`analyseData`,
//! `analyseFile`), what the page is told when it must choose topics or channels, and the
//! units it offers.

use gyroarray::analysis::run::{self, ModelChoice};
use gyroarray::io::input::{self, LoadFromError, LogSource};
use wasm_bindgen::prelude::*;

use super::js;
use crate::data_options::DataOptions;
use crate::views;

/// Reads a user's file's bytes (CSV, EuRoC, `.npy`, MCAP, ROS bag or ULog), then analyses it
/// like a simulated run, with `options` as JSON (`DataOptions`: `name`, `rate_hz`,
/// `drop_rows`, `sqrt_q_omega`, `columns`, `units`, `typed_rrw`, `topics`, `tau_min`, `tau_max`: the noise terms' fit range). The filter runs
/// on a model identified from the record itself (each gyro's ARW and RRW from its Allan
/// curve, ρ from the Allan covariance), with the typed RRW for gyros whose RRW the log does
/// not resolve. Returns JSON `{"view": {...as analyse...}, "summary": {...table
/// "data-summary"...}, "read": {...what was read: format, channels found, rate, jitter, gaps,
/// notes...}, "lines": [...the same in words...], "channels": [...each channel found in
/// words...]}`, or `{"choose_topics": ...}` ([`topic_question`]) for a bag whose IMU topic
/// must be chosen, or `{"not_analysed": ...}` ([`not_analysed`]) for a file read whose
/// channels cannot be analysed; a file that cannot be read is an error, and the page keeps
/// what it had.
#[wasm_bindgen(js_name = analyseData)]
pub fn analyse_data(bytes: &[u8], options: &str) -> Result<String, JsError> {
    analyse_source(&mut &bytes[..], options, || ())
}

/// [`analyse_data`] of a file read a piece at a time: `read(offset, length)` returns a
/// `Uint8Array` of the file's bytes there (the worker's `FileReaderSync` over the `File`),
/// `size` is its length, and `progress(stage, fraction)`, if given, hears `("reading",
/// 0..1)` as the bytes pass and `("analysing", null)` once the record is read. The module's
/// memory holds the samples and one piece of the file, never the whole file; the record and
/// the errors are those of `analyseData` of the same bytes.
#[wasm_bindgen(js_name = analyseFile)]
pub fn analyse_file(
    read: js_sys::Function,
    size: f64,
    options: &str,
    progress: Option<js_sys::Function>,
) -> Result<String, JsError> {
    let file = crate::file_source::JsFile::new(read, size as usize, progress);
    analyse_source(&mut &file, options, || file.report("analysing", None))
}

/// [`analyse_data`] of the file in `source`; `on_read` is called once the record is read.
fn analyse_source<S: LogSource>(
    source: &mut S,
    options: &str,
    on_read: impl FnOnce(),
) -> Result<String, JsError> {
    let o = DataOptions::from_json(options).map_err(|e| JsError::new(&e))?;
    let opts = o.load_options().map_err(|e| JsError::new(&e))?;
    let mut loaded = match input::read(source, &opts) {
        Ok(loaded) => loaded,
        Err(LoadFromError::Load(e)) => {
            return refused(&e, || input::csv_channels_from(source, &opts).ok())
        }
        Err(LoadFromError::Io(e)) => return Err(js(e)),
    };
    let accels = crate::passport::accel_record(&mut loaded, &opts, |a| {
        input::read(source, a).map_err(|e| e.to_string())
    });
    on_read();
    analysed(&o, &loaded, accels)
}

/// The analysis of a loaded file, as [`analyse_data`] returns it; `accels` is the file's
/// accelerometer record, for the passport ([`crate::passport::accel_record`]).
fn analysed(
    o: &DataOptions,
    loaded: &input::Loaded,
    accels: Result<Option<gyroarray::record::Record>, String>,
) -> Result<String, JsError> {
    let record = &loaded.record;
    // The accelerometer's terms first, and its samples let go before the run.
    let accel = views::passport::log_accel(accels, record);
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: o.sqrt_q_omega,
        typed_rrw_deg_h_rt_h: o.typed_rrw,
    };
    let range = gyroarray::analysis::identify::TauRange {
        min_s: o.tau_min,
        max_s: o.tau_max,
    };
    let run = match run::analyse_in(record, choice, range) {
        Ok(run) => run,
        // The file was read but a channel cannot be analysed: its channels go back with the
        // error, so the page can list them to untick the one at fault (a constant channel,
        // say) instead of ending at the error.
        Err(e @ gyroarray::analysis::AnalysisError::Channel { .. }) => {
            let report = &loaded.report;
            return Ok(not_analysed(
                "analysis",
                &e.to_string(),
                &report.notes,
                &report.channels,
                report.channel_rates(),
            ));
        }
        Err(e) => return Err(js(e)),
    };
    let summary = views::data_summary(&o.name, loaded, &run);
    let mut view = views::page_view(record, run).map_err(js)?;
    view.passport = views::passport::of_log(&o.name, record, accel, &view.analysis);
    Ok(
        serde_json::json!({"view": view, "summary": summary, "read": loaded.report,
                          "lines": loaded.report.lines(),
                          "channels": loaded.report.channel_lines(),
                          "rates": loaded.report.channel_rates()})
        .to_string(),
    )
}

/// The answer to a file the reader refused: the topics to choose from ([`topic_question`]),
/// else, for an error another choice of channels can avoid (a bad value in a column, too
/// many values) and where `found()` gives the channels of a CSV's first lines, those with the
/// error ([`not_analysed`]), else the error.
fn refused(
    e: &input::LoadError,
    found: impl FnOnce() -> Option<Vec<gyroarray::io::report::ChannelFound>>,
) -> Result<String, JsError> {
    use gyroarray::io::csv::CsvError;
    use input::LoadError;
    if let Some(question) = topic_question(e) {
        return Ok(question);
    }
    let choice_helps = matches!(
        e,
        LoadError::Csv(
            CsvError::NotANumber { .. }
                | CsvError::NotFinite { .. }
                | CsvError::TooLarge { .. }
                | CsvError::Record(_)
        )
    );
    match if choice_helps { found() } else { None } {
        Some(found) => {
            let rates = vec![None; found.len()];
            Ok(not_analysed("read", &e.to_string(), &[], &found, rates))
        }
        None => Err(js(e)),
    }
}

/// What the page shows when a file's channels cannot be analysed as chosen (one of them
/// cannot be analysed, or the CSV was refused at a value of one): JSON
/// `{"not_analysed": {"stage": "read" | "analysis", "message": the core's error, "notes": the
/// read's notes, "read": {"channels": [...]}, "channels": [...in words...], "rates": [...]}}`,
/// so it can list the channels found to untick the one at fault.
fn not_analysed(
    stage: &str,
    message: &str,
    notes: &[String],
    found: &[gyroarray::io::report::ChannelFound],
    rates: Vec<Option<String>>,
) -> String {
    serde_json::json!({"not_analysed": {
        "stage": stage, "message": message, "notes": notes,
        "read": {"channels": found},
        "channels": gyroarray::io::report::channel_lines(found), "rates": rates}})
    .to_string()
}

/// What the page asks when a bag holds several IMU topics and none was chosen, or a chosen
/// one is not there: JSON `{"choose_topics": {"message": the core's error, "topics": [{"name",
/// "messages"}…]}}` (`messages` null where the error does not count them), so the page can
/// list the topics to tick instead of ending at the error. `None` for every other error.
fn topic_question(e: &input::LoadError) -> Option<String> {
    use gyroarray::io::binlog::BinLogError;
    use input::LoadError;
    let topics: Vec<serde_json::Value> = match e {
        LoadError::Binary(BinLogError::SeveralTopics { topics, .. }) => topics
            .iter()
            .map(|(name, n)| serde_json::json!({"name": name, "messages": n}))
            .collect(),
        LoadError::Binary(BinLogError::NoSuchTopic { imu_topics, .. })
            if !imu_topics.is_empty() =>
        {
            imu_topics
                .iter()
                .map(|name| serde_json::json!({"name": name, "messages": null}))
                .collect()
        }
        _ => return None,
    };
    Some(
        serde_json::json!({"choose_topics": {"message": e.to_string(), "topics": topics}})
            .to_string(),
    )
}

/// The angular-rate units the page offers, as JSON `[{"name", "label"}, …]`.
#[wasm_bindgen(js_name = rateUnits)]
pub fn rate_units() -> String {
    use gyroarray::io::log::Unit;
    let units: Vec<serde_json::Value> = Unit::RATES
        .iter()
        .map(|u| serde_json::json!({"name": u.name(), "label": u.label()}))
        .collect();
    serde_json::Value::Array(units).to_string()
}
