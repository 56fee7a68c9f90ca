//! What the page's workers call: simulate and analyse a config or analyse a loaded file
//! ([`log_file`]), the paper's tables, the gain and theory figures, the Monte Carlo run, the
//! CSV of a simulated run, the presets, and the form's config checks. The catalogues (presets,
//! results), the theory's answers and the limits the page checks come from the core.

use gyroarray::analysis::run::{self, ModelChoice};
use gyroarray::catalogue::{self, Catalogue};
use gyroarray::error_kind::ErrorKind;
use gyroarray::fusion::theory;
use gyroarray::model::config::{ArrayConfig, DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S};
use gyroarray::model::presets::Preset;
use gyroarray::model::{rho_range, MAX_GYROS, PAGE_MAX_RECORD_VALUES};
use gyroarray::reproduce::{Reproduction, FIGURE4_N_RANGE};
use gyroarray::{analysis::correlation, io::csv, sim};

use crate::{error, views};
use wasm_bindgen::prelude::*;

#[cfg(feature = "logs")]
mod log_file;
#[cfg(feature = "logs")]
pub use log_file::*;

#[wasm_bindgen(start)]
fn start() {
    console_error_panic_hook::set_once();
}

/// Checks a config for the page's form. Returns `""` when it is valid, otherwise JSON
/// `{"field": "...", "message": "..."}` naming the key so the page can show the message
/// beside that field.
#[wasm_bindgen(js_name = checkConfig)]
pub fn check_config(json: &str) -> String {
    match ArrayConfig::from_json(json).and_then(|c| c.validate_with_limit(PAGE_MAX_RECORD_VALUES)) {
        Ok(_) => String::new(),
        Err(e) => crate::json(&serde_json::json!({"field": e.field(), "message": e.to_string()})),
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
    crate::json(&entries)
}

/// The built-in presets as JSON `[{"name", "label"}, …]`.
#[wasm_bindgen]
pub fn presets() -> String {
    catalogue_json::<Preset>()
}

/// The config JSON of a preset.
#[wasm_bindgen(js_name = presetConfig)]
pub fn preset_config(name: &str) -> Result<String, JsError> {
    let preset: Preset = catalogue::parse(name).map_err(error)?;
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
            .map(|rho| (n, rho, rho_range(n).lower))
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
    crate::json(&v)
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
    crate::json(&v)
}

/// How long a static log of the model `json` must be to estimate `term` (a
/// [`gyroarray::analysis::plan::PlanTerm`] name) to standard error `precision` on every
/// output, fitting over τ from `tau_min` to `tau_max` (s; `None`: open): the core's
/// `ArrayPlan` as JSON, with `table`, its table "plan".
#[wasm_bindgen(js_name = planRecord)]
pub fn plan_record(
    json: &str,
    term: &str,
    precision: f64,
    tau_min: Option<f64>,
    tau_max: Option<f64>,
) -> Result<String, JsError> {
    use gyroarray::analysis::identify::TauRange;
    use gyroarray::analysis::plan::{plan, PlanTerm};
    let model = ArrayConfig::from_json(json)
        .and_then(|c| c.validate())
        .map_err(error)?;
    let term: PlanTerm = term.parse().map_err(error)?;
    let range = TauRange {
        min_s: tau_min,
        max_s: tau_max,
    };
    let p = plan(&model, term, precision, range).map_err(error)?;
    let mut v = serde_json::to_value(&p).expect("plan serializes");
    v["table"] = serde_json::to_value(p.table()).expect("table serializes");
    Ok(crate::json(&v))
}

#[derive(serde::Serialize)]
struct Range<T> {
    min: T,
    max: T,
}

/// The Monte Carlo's runs, Figure 4's largest N, the default √q_ω (°/h/√s) and ρ's bound
/// −1/(N−1) for `gyros` (`None` unless a whole number from 2 to [`MAX_GYROS`]).
#[derive(serde::Serialize)]
struct Limits {
    figure4_n: Range<usize>,
    sqrt_q_omega_deg_h_rt_s: f64,
    rho_lower: Option<f64>,
}

/// `x` with `digits` significant digits, thousands separated, as the core formats numbers
/// (`format::number`): the page's status lines.
#[wasm_bindgen(js_name = formatNumber)]
pub fn format_number(x: f64, digits: i32) -> String {
    gyroarray::format::number(x, digits)
}

/// A duration in ms as the core words it (`format::duration`): "850 ms", "1.2 s".
#[wasm_bindgen(js_name = formatDuration)]
pub fn format_duration(ms: f64) -> String {
    gyroarray::format::duration(ms)
}

/// The number typed into the page's input `name` (an [`ErrorKind`] name), read by the core's
/// rule for it ([`ErrorKind::read`]): the number, null when empty and allowed, or the
/// core's message thrown with the input's `kind`.
#[wasm_bindgen(js_name = readInput)]
pub fn read_input(name: &str, text: &str) -> Result<Option<f64>, JsValue> {
    let kind: ErrorKind = name
        .parse()
        .map_err(|e: gyroarray::catalogue::UnknownName| {
            crate::refusal::Refusal::from(e.to_string())
        })?;
    kind.read(text)
        .map_err(|m| crate::refusal::Refusal::new(Some(kind), m).into())
}

/// The limits and defaults the page's fields show, from the core: JSON of [`Limits`].
#[wasm_bindgen]
pub fn limits(gyros: Option<f64>) -> String {
    let n = gyros.filter(|g| g.fract() == 0.0 && (2.0..=MAX_GYROS as f64).contains(g));
    crate::json(&Limits {
        figure4_n: Range {
            min: *FIGURE4_N_RANGE.start(),
            max: *FIGURE4_N_RANGE.end(),
        },
        sqrt_q_omega_deg_h_rt_s: DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S,
        rho_lower: n.map(|n| rho_range(n as usize).lower),
    })
}

fn validated(json: &str) -> Result<gyroarray::model::ArrayModel, JsError> {
    ArrayConfig::from_json(json)
        .and_then(|c| c.validate_with_limit(PAGE_MAX_RECORD_VALUES))
        .map_err(error)
}

/// Simulates `json` and analyses the run: the core's analysis, every chart spec and table of
/// the page, as JSON (see `views::PageView`).
#[wasm_bindgen]
pub fn analyse(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    let record = sim::simulate(&model);
    let run = run::analyse(&record, ModelChoice::Simulated(&model)).map_err(error)?;
    let mut view = views::page_view(&record, run).map_err(error)?;
    view.input_note = input_note(&model.config().input);
    Ok(crate::json(&view))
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

/// One of the paper's results reproduced ([`reproductions`]), as JSON: `table1`, `table5`,
/// `tables2-4` give `{"charts": {}, "table": {...}}`, `fig2` and `fig11` their charts and a
/// table; `fig4` the settings of Figure 4 for section 4's form,
/// `{"figure4": {"rhos", "n_max"}}`.
#[wasm_bindgen]
pub fn reproduce(name: &str) -> Result<String, JsError> {
    use views::reproduce as r;
    let what: Reproduction = catalogue::parse(name).map_err(error)?;
    let table_only = |table| r::ReproductionView {
        charts: Default::default(),
        table,
    };
    let view = match what {
        Reproduction::Table1 => table_only(r::table1()),
        Reproduction::Table5 => table_only(r::table5()),
        Reproduction::Tables2To4 => table_only(r::tables2_4()),
        Reproduction::Figure2 => r::figure2().map_err(error)?,
        Reproduction::Figure11 => r::figure11().map_err(error)?,
        Reproduction::Figure4 => {
            return Ok(crate::json(&serde_json::json!({"figure4": {
                "rhos": theory::FIGURE4_RHOS,
                "n_max": gyroarray::reproduce::FIGURE4_N_MAX,
            }})))
        }
    };
    Ok(crate::json(&view))
}

/// Figures 2 and 11 and the gain table for `json`'s filter, without simulating.
#[wasm_bindgen(js_name = gainViews)]
pub fn gain_views(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    views::gain_views(&model)
        .map(|v| crate::json(&v))
        .map_err(error)
}

/// The what-if sliders for section 1's N `gyros` (see `views::what_if_sliders`), as JSON.
#[wasm_bindgen(js_name = whatIfSliders)]
pub fn what_if_sliders(gyros: Option<f64>) -> String {
    let n = gyros.filter(|g| g.fract() == 0.0 && *g >= 2.0 && *g <= MAX_GYROS as f64);
    crate::json(&views::what_if_sliders(n.map(|g| g as usize)))
}

/// The what-if panel's step for `json`: Figures 2 and 11, the gain table, RF against N for
/// the array's ρ and the headline numbers (`views::WhatIfView`), without simulating.
#[wasm_bindgen(js_name = whatIf)]
pub fn what_if(json: &str) -> Result<String, JsError> {
    let model = validated(json)?;
    views::what_if(&model)
        .map(|v| crate::json(&v))
        .map_err(error)
}

/// Figure 4 for `rhos` and N up to `n_max` (a whole number in
/// [`gyroarray::reproduce::FIGURE4_N_RANGE`]), and the table of where its curves stop; an
/// error thrown has `kind` `n_max` or `rhos`, the input at fault.
#[wasm_bindgen(js_name = figure4)]
pub fn figure4(rhos: Vec<f64>, n_max: f64) -> Result<String, JsValue> {
    views::figure4(&rhos, n_max)
        .map(|v| crate::json(&v))
        .map_err(|e| crate::refusal::Refusal::new(Some(e.kind()), e).into())
}

/// Both correlation estimators over `runs` seeds of `json`'s array: table "monte-carlo".
#[wasm_bindgen(js_name = monteCarlo)]
pub fn monte_carlo(json: &str, runs: usize) -> Result<String, JsError> {
    let model = validated(json)?;
    let mc = correlation::monte_carlo(model.config(), runs).map_err(error)?;
    Ok(crate::json(&views::monte_carlo(&mc, runs)))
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
        return Err(error(format!(
            "this run's CSV would hold {values} values (the time, each gyro and the true rate \
             of every sample), more than the page writes as one file ({PAGE_MAX_CSV_VALUES}); \
             `gyroarray simulate --config CONFIG.json --out run.csv` writes the same bytes \
             (the config from \"Export config JSON\"), or shorten the run"
        )));
    }
    Ok(csv::to_csv(&sim::simulate(&model)))
}

/// The angular-rate units the page offers, as JSON `[{"name", "label"}, …]`.
#[wasm_bindgen(js_name = rateUnits)]
pub fn rate_units() -> String {
    use gyroarray::io::log::Unit;
    let units: Vec<serde_json::Value> = Unit::RATES
        .iter()
        .map(|u| serde_json::json!({"name": u.name(), "label": u.label()}))
        .collect();
    crate::json(&units)
}
