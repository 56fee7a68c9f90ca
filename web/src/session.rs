//! What the page's workers call: simulate and analyse a config or analyse a loaded file,
//! the paper's tables, the gain and theory figures, the Monte Carlo run, the CSV of a
//! simulated run, the presets, and the form's config checks. The catalogues (presets,
//! results), the theory's answers and the limits the page checks come from the core.

use gyroarray::analysis::run::{self, ModelChoice};
use gyroarray::catalogue::{self, Catalogue};
use gyroarray::fusion::theory;
use gyroarray::model::config::ArrayConfig;
use gyroarray::model::presets::Preset;
use gyroarray::model::{ModelError, MAX_GYROS, PAGE_MAX_RECORD_VALUES};
use gyroarray::reproduce::Reproduction;
use gyroarray::{analysis::correlation, io::csv, sim};

use crate::views;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

fn model_error(e: &ModelError) -> JsError {
    JsError::new(&e.to_string())
}

/// Checks a config for the page's form. Returns `""` when it is valid, otherwise JSON
/// `{"field": "...", "message": "..."}` naming the key so the page can show the message
/// beside that field.
#[wasm_bindgen(js_name = checkConfig)]
pub fn check_config(json: &str) -> String {
    match ArrayConfig::from_json(json).and_then(|c| c.validate_with_limit(PAGE_MAX_RECORD_VALUES)) {
        Ok(_) => String::new(),
        Err(e) => serde_json::json!({"field": e.field(), "message": e.to_string()}).to_string(),
    }
}

/// Panics on purpose, so the browser tests can check that the page survives a bug in the
/// module (the worker reports it and the next job gets a fresh instance). Only in the
/// test build (feature `test-exports`).
#[cfg(feature = "test-exports")]
#[wasm_bindgen(js_name = panicForTests)]
pub fn panic_for_tests() {
    panic!("deliberate panic (panicForTests)");
}

/// Every entry of catalogue `T` as JSON `[{"name", "label"}, …]`, in its order.
fn catalogue_json<T: Catalogue>() -> String {
    let entries: Vec<serde_json::Value> = T::ALL
        .iter()
        .map(|e| serde_json::json!({"name": e.name(), "label": e.label()}))
        .collect();
    serde_json::Value::Array(entries).to_string()
}

/// The built-in presets as JSON `[{"name", "label"}, …]`.
#[wasm_bindgen]
pub fn presets() -> String {
    catalogue_json::<Preset>()
}

/// The config JSON of a preset.
#[wasm_bindgen(js_name = presetConfig)]
pub fn preset_config(name: &str) -> Result<String, JsError> {
    let preset: Preset = catalogue::parse(name).map_err(js)?;
    Ok(preset.config().to_json())
}

/// The name of the preset whose config equals `json`'s (after the core's defaults are filled
/// in), or `""` when none does or `json` is not a config: the preset menu shows it.
#[wasm_bindgen(js_name = matchingPreset)]
pub fn matching_preset(json: &str) -> String {
    let Ok(config) = ArrayConfig::from_json(json) else {
        return String::new();
    };
    Preset::ALL
        .iter()
        .find(|p| p.config() == config)
        .map_or_else(String::new, |p| p.name().to_string())
}

/// The paper's results the page reproduces, as JSON `[{"name", "label"}, …]`: `name` is a
/// button's `data-preset`.
#[wasm_bindgen]
pub fn reproductions() -> String {
    catalogue_json::<Reproduction>()
}

/// Section 4's question: which constant ρ makes `gyros` gyros drift as little as `m`
/// uncorrelated ones (eq 27)? JSON `{"rho", "text"}`: ρ and the answer in words, beside the
/// positive-definite bound −1/(N−1); or `rho` null and the core's reason where no ρ does
/// (M ≤ 1, N < 2, N not a whole number of gyros).
#[wasm_bindgen(js_name = equivalentRho)]
pub fn equivalent_rho(gyros: f64, m: f64) -> String {
    use gyroarray::format::number;
    let answer = if !(gyros.fract() == 0.0 && (1.0..=MAX_GYROS as f64).contains(&gyros)) {
        Err(format!(
            "section 1's gyros N = {gyros}: an array has a whole number of gyros, 1 to {MAX_GYROS}"
        ))
    } else {
        let n = gyros as usize;
        theory::rho_for_equivalent_uncorrelated(n, m)
            .and_then(|rho| Ok((n, rho, theory::rho_range(n)?.lower)))
            .map_err(|e| e.to_string())
    };
    let v = match answer {
        Ok((n, rho, lower)) => {
            // Enough digits to tell ρ from the limit it approaches as M grows.
            let digits = 4
                + (lower.abs() / (rho - lower))
                    .log10()
                    .ceil()
                    .clamp(0.0, 11.0) as i32;
            serde_json::json!({
                "rho": rho,
                "text": format!(
                    "{n} gyros with ρ = {} drift as little as {} uncorrelated ones (eq. 27: \
                     ρ = (N/M − 1)/(N − 1); the limit is −1/(N−1) = {}).",
                    number(rho, digits),
                    number(m, 4),
                    number(lower, 4)
                ),
            })
        }
        Err(reason) => serde_json::json!({"rho": null, "text": format!("Not possible: {reason}.")}),
    };
    v.to_string()
}

/// The record-length planner's terms, as JSON `[{"name", "label"}]` (the core's catalogue).
#[wasm_bindgen(js_name = planTerms)]
pub fn plan_terms() -> String {
    use gyroarray::analysis::plan::PlanTerm;
    use gyroarray::Catalogue;
    let v: Vec<_> = PlanTerm::ALL
        .iter()
        .map(|t| serde_json::json!({"name": t.name(), "label": t.label()}))
        .collect();
    serde_json::Value::Array(v).to_string()
}

/// How long a static log of the model `json` must be to estimate `term` (a
/// [`gyroarray::analysis::plan::PlanTerm`] name) to standard error `precision`: the core's
/// `Plan` as JSON, with `text`, the answer in words.
#[wasm_bindgen(js_name = planRecord)]
pub fn plan_record(json: &str, term: &str, precision: f64) -> Result<String, JsError> {
    use gyroarray::analysis::plan::{plan, PlanTerm};
    use gyroarray::format::sig;
    let model = ArrayConfig::from_json(json)
        .and_then(|c| c.validate())
        .map_err(|e| model_error(&e))?;
    let term: PlanTerm = term.parse().map_err(js)?;
    let p = plan(&model, term, precision).map_err(js)?;
    let wanted = if term.relative() {
        format!("{} %", sig(100.0 * precision, 3))
    } else {
        format!("± {}", sig(precision, 3))
    };
    let text = match (p.duration_s, p.std_err) {
        (Some(d), Some(se)) => format!(
            "To estimate the {} ({} {}) to {wanted} (one standard error), record at least {} s ({} h) at {} Hz: the predicted standard error is then {} {}.",
            term.label().split(" (").next().unwrap_or(""),
            sig(p.value, 4),
            p.unit,
            sig(d, 4),
            sig(d / 3600.0, 3),
            p.sample_rate_hz,
            sig(se, 3),
            p.unit
        ),
        _ => "No record length up to the planner's limit reaches this precision.".to_string(),
    };
    let mut v = serde_json::to_value(&p).expect("plan serializes");
    v["text"] = serde_json::Value::String(text);
    Ok(v.to_string())
}

/// The run counts the Monte Carlo accepts, as JSON `{"min", "max"}`.
#[wasm_bindgen(js_name = monteCarloRuns)]
pub fn monte_carlo_runs() -> String {
    serde_json::json!({"min": correlation::MIN_RUNS, "max": correlation::MAX_RUNS}).to_string()
}

fn validated(json: &str) -> Result<gyroarray::model::ArrayModel, JsError> {
    ArrayConfig::from_json(json)
        .and_then(|c| c.validate_with_limit(PAGE_MAX_RECORD_VALUES))
        .map_err(|e| model_error(&e))
}

fn js(e: impl core::fmt::Display) -> JsError {
    JsError::new(&e.to_string())
}

fn json<T: serde::Serialize>(value: &T) -> String {
    serde_json::to_string(value).expect("views serialize")
}

/// Simulates `json` and analyses the run: the core's analysis, every chart spec and table of
/// the page, as JSON (see `views::PageView`).
#[wasm_bindgen]
pub fn analyse(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    let record = sim::simulate(&model);
    let run = run::analyse(&record, ModelChoice::Simulated(&model)).map_err(js)?;
    let mut view = views::page_view(&record, run).map_err(js)?;
    view.input_note = input_note(&model.config().input);
    Ok(self::json(&view))
}

/// The warning for an analysis of a record whose true rate moves: its motion is in every
/// Allan curve, noise term and density, which then measure more than the gyros' noise.
fn input_note(input: &gyroarray::model::config::InputProfile) -> Option<String> {
    use gyroarray::model::config::InputProfile as I;
    let what =
        match input {
            I::Zero => return None,
            I::Constant { .. } => return Some(
                "The true input rate ω is a constant, not zero: it shifts every output's mean, \
                 which Allan deviations and noise densities ignore, so the noise terms below are \
                 still the gyros' own."
                    .into(),
            ),
            I::Sine { .. } => "a sine",
            I::Step { .. } => "a step",
            I::Chirp { .. } => "a chirp",
        };
    Some(format!(
        "The true input rate ω(t) is {what}, not zero: its motion is in every output, so the \
         Allan curves, noise terms and noise densities below measure the input as well as the \
         gyros' noise. Set section 1's input kind to zero (a static test) to read the noise terms."
    ))
}

/// How the page reads a file: `analyseData`'s options, as JSON.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct DataOptions {
    /// The file's name (for the summary).
    name: String,
    /// Sample rate (Hz) for a file without time stamps.
    rate_hz: Option<f64>,
    /// Leave out rows with NaN or infinity and rows whose time does not increase.
    drop_rows: bool,
    /// √q_ω of the identified model's filter, °/h/√s.
    sqrt_q_omega: f64,
    /// The channels: names or 1-based numbers, comma-separated; empty: the default.
    columns: String,
    /// Their unit (`deg/s`, `rad/s`, `mdps`); empty: as the file says.
    units: String,
    /// RRW (°/h^1.5) for gyros whose RRW the log does not resolve.
    typed_rrw: Option<f64>,
    /// ROS bags and MCAP: the IMU topics, comma-separated; ULog: the groups; empty (or
    /// absent): the file's default.
    #[serde(default)]
    topics: String,
    /// Fit the noise terms only to the Allan points with τ ≥ this (s).
    #[serde(default)]
    tau_min: Option<f64>,
    /// Fit them only to the points with τ ≤ this (s).
    #[serde(default)]
    tau_max: Option<f64>,
}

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
    use gyroarray::io::input::load;
    let o = data_options(options)?;
    let opts = load_options(&o)?;
    let mut loaded = match load(bytes, &opts) {
        Ok(loaded) => loaded,
        Err(e) => {
            let csv = gyroarray::io::binlog::detect(bytes).is_none()
                && !bytes.starts_with(gyroarray::io::npy::MAGIC);
            let found = || {
                csv.then(|| gyroarray::io::input::csv_channels_from(&mut &bytes[..], &opts).ok())
                    .flatten()
            };
            return refused(&e, found);
        }
    };
    let accels = crate::passport::accel_record(&mut loaded, &opts, |a| {
        load(bytes, a).map_err(|e| e.to_string())
    });
    analysed(&o, &loaded, accels)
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
    use crate::file_source::JsFile;
    use gyroarray::io::binlog;
    use gyroarray::io::input::{load_binary_from, load_csv_from, load_npy_from, LoadFromError};
    use gyroarray::io::npy;
    let o = data_options(options)?;
    let opts = load_options(&o)?;
    let file = JsFile::new(read, size as usize, progress);
    let head = file
        .head(binlog::DETECT_LEN.max(npy::MAGIC.len()))
        .map_err(js)?;
    let binary = binlog::detect(&head).is_some();
    let npy = head.starts_with(npy::MAGIC);
    let load_with = |opts: &gyroarray::io::input::LoadOptions| {
        if binary {
            load_binary_from(file.reader(), opts)
        } else if npy {
            load_npy_from(&mut file.reader(), opts)
        } else {
            load_csv_from(&mut &file, opts)
        }
    };
    let mut loaded = match load_with(&opts) {
        Ok(loaded) => loaded,
        Err(LoadFromError::Load(e)) => {
            let found = || {
                (!binary && !npy)
                    .then(|| gyroarray::io::input::csv_channels_from(&mut &file, &opts).ok())
                    .flatten()
            };
            return refused(&e, found);
        }
        Err(LoadFromError::Io(e)) => return Err(js(e)),
    };
    let accels = crate::passport::accel_record(&mut loaded, &opts, |a| {
        load_with(a).map_err(|e| match e {
            LoadFromError::Load(e) => e.to_string(),
            LoadFromError::Io(e) => e.to_string(),
        })
    });
    file.report("analysing", None);
    analysed(&o, &loaded, accels)
}

fn data_options(options: &str) -> Result<DataOptions, JsError> {
    serde_json::from_str(options).map_err(|e| JsError::new(&format!("data options: {e}")))
}

fn load_options(o: &DataOptions) -> Result<gyroarray::io::input::LoadOptions, JsError> {
    use gyroarray::io::assemble::StampOrder;
    use gyroarray::io::binlog::TopicChoice;
    use gyroarray::io::csv::NonFinite;
    use gyroarray::io::input::LoadOptions;
    Ok(LoadOptions {
        non_finite: if o.drop_rows {
            NonFinite::DropRows
        } else {
            NonFinite::Reject
        },
        stamp_order: if o.drop_rows {
            StampOrder::DropRows
        } else {
            StampOrder::Refuse
        },
        columns: o.columns.parse().map_err(|e: String| JsError::new(&e))?,
        units: match o.units.trim() {
            "" => None,
            u => Some(u.parse().map_err(|e: String| JsError::new(&e))?),
        },
        topics: TopicChoice::from_list(&o.topics),
        // The passport's accelerometer channels, from the same pass over a CSV.
        with_accelerometers: true,
        ..LoadOptions::new(o.rate_hz, PAGE_MAX_RECORD_VALUES)
    })
}

/// The analysis of a loaded file, as [`analyse_data`] returns it; `accels` is the file's
/// accelerometer record, for the passport ([`crate::passport::accel_record`]).
fn analysed(
    o: &DataOptions,
    loaded: &gyroarray::io::input::Loaded,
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
    e: &gyroarray::io::input::LoadError,
    found: impl FnOnce() -> Option<Vec<gyroarray::io::report::ChannelFound>>,
) -> Result<String, JsError> {
    use gyroarray::io::csv::CsvError;
    use gyroarray::io::input::LoadError;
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
fn topic_question(e: &gyroarray::io::input::LoadError) -> Option<String> {
    use gyroarray::io::binlog::BinLogError;
    use gyroarray::io::input::LoadError;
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

/// One of the paper's results reproduced ([`reproductions`]), as JSON: `table1`, `table5`,
/// `tables2-4` give `{"charts": {}, "table": {...}}`, `fig2` and `fig11` their charts and a
/// table; `fig4` the settings of Figure 4 for section 4's form,
/// `{"figure4": {"rhos", "n_max"}}`.
#[wasm_bindgen]
pub fn reproduce(name: &str) -> Result<String, JsError> {
    use views::reproduce as r;
    let what: Reproduction = catalogue::parse(name).map_err(js)?;
    let table_only = |table| r::ReproductionView {
        charts: Default::default(),
        table,
    };
    let view = match what {
        Reproduction::Table1 => table_only(r::table1()),
        Reproduction::Table5 => table_only(r::table5()),
        Reproduction::Tables2To4 => table_only(r::tables2_4()),
        Reproduction::Figure2 => r::figure2().map_err(|e| JsError::new(&e))?,
        Reproduction::Figure11 => r::figure11().map_err(|e| JsError::new(&e))?,
        Reproduction::Figure4 => {
            return Ok(serde_json::json!({"figure4": {
                "rhos": theory::FIGURE4_RHOS,
                "n_max": gyroarray::reproduce::FIGURE4_N_MAX,
            }})
            .to_string())
        }
    };
    Ok(self::json(&view))
}

/// Figures 2 and 11 and the gain table for `json`'s filter, without simulating.
#[wasm_bindgen(js_name = gainViews)]
pub fn gain_views(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    views::gain_views(&model)
        .map(|v| self::json(&v))
        .map_err(|e| JsError::new(&e))
}

/// The what-if panel's step for `json`: Figures 2 and 11, the gain table, RF against N for
/// the array's ρ and the headline numbers (`views::WhatIfView`), without simulating.
#[wasm_bindgen(js_name = whatIf)]
pub fn what_if(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    views::what_if(&model)
        .map(|v| self::json(&v))
        .map_err(|e| JsError::new(&e))
}

/// Figure 4 for `rhos` and N up to `n_max`, and the table of where its curves stop.
#[wasm_bindgen(js_name = figure4)]
pub fn figure4(rhos: Vec<f64>, n_max: usize) -> Result<String, JsError> {
    views::figure4(&rhos, n_max)
        .map(|v| json(&v))
        .map_err(|e| JsError::new(&e))
}

/// Both correlation estimators over `runs` seeds of `json`'s array: table "monte-carlo".
#[wasm_bindgen(js_name = monteCarlo)]
pub fn monte_carlo(json: &str, runs: usize) -> Result<String, JsError> {
    let model = validated(json)?;
    let mc = correlation::monte_carlo(model.config(), runs).map_err(js)?;
    Ok(self::json(&views::monte_carlo(&mc, runs)))
}

/// Most values (samples × (gyros + 2): the time, each gyro and the true rate) a CSV export
/// of the page holds. At up to 25 bytes a value the text stays below the 2²⁹ characters a
/// browser holds as one string; a larger one would end in an allocation failure.
pub const PAGE_MAX_CSV_VALUES: usize = 20_000_000;

/// Simulates `json` (page record limit) and returns the record as CSV, byte-identical to
/// `gyroarray simulate` for the same config; a run whose CSV would pass
/// [`PAGE_MAX_CSV_VALUES`] is refused before simulating, with what to do instead.
#[wasm_bindgen(js_name = simulateCsv)]
pub fn simulate_csv(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    let values = model.samples().saturating_mul(model.gyros() + 2);
    if values > PAGE_MAX_CSV_VALUES {
        return Err(JsError::new(&format!(
            "this run's CSV would hold {values} values (the time, each gyro and the true rate \
             of every sample), more than the page writes as one file ({PAGE_MAX_CSV_VALUES}); \
             `gyroarray simulate --config CONFIG.json --out run.csv` writes the same bytes \
             (the config from \"Export config JSON\"), or shorten the run"
        )));
    }
    Ok(csv::to_csv(&sim::simulate(&model)))
}
