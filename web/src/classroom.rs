//! Section 8's exercises, for the page: the catalogue, each exercise's answer for the current
//! settings (at once for the theory; the worker calls the Monte Carlo and log answers), the
//! check of a student's responses, and a new seed for each student from the browser's
//! random source (`getrandom`'s `wasm_js` backend, `crypto.getRandomValues`).

use wasm_bindgen::prelude::*;

use crate::error;
use crate::views::exercises;

/// The exercises as JSON `[{"name", "title", "goal", "minutes", "source"}, …]`.
#[wasm_bindgen]
pub fn exercises() -> String {
    crate::json(&exercises::catalogue())
}

/// The answer of exercise `name` for section 1's config `config` (JSON): its question, parts
/// (expected values, tolerances, hints) and worked steps, as JSON. For the exercises whose
/// `source` is `settings`.
#[wasm_bindgen(js_name = exerciseAnswer)]
pub fn exercise_answer(name: &str, config: &str) -> Result<String, JsError> {
    exercises::settings_answer(name, config)
        .map(|a| crate::json(&a))
        .map_err(error)
}

/// The estimator-spread exercise's answer: the Monte Carlo of `config` over `runs` seeds.
#[wasm_bindgen(js_name = exerciseSpreadAnswer)]
pub fn exercise_spread_answer(config: &str, runs: usize) -> Result<String, JsError> {
    exercises::spread_answer(config, runs)
        .map(|a| crate::json(&a))
        .map_err(error)
}

/// The real-log exercise's answer for the log `bytes` named `file`, with √q_ω `sqrt_q_omega` (none: the core's default).
#[cfg(feature = "logs")]
#[wasm_bindgen(js_name = exerciseLogAnswer)]
pub fn exercise_log_answer(
    bytes: &[u8],
    file: &str,
    sqrt_q_omega: Option<f64>,
) -> Result<String, JsError> {
    exercises::log_answer(bytes, file, sqrt_q_omega)
        .map(|a| crate::json(&a))
        .map_err(error)
}

/// The verdict on `responses` (JSON: part key → text) for `answer` (an answer's JSON as the
/// functions above gave it): `{"right", "parts": [{"key", "right", "message"}], "text"}`.
#[wasm_bindgen(js_name = exerciseCheck)]
pub fn exercise_check(answer: &str, responses: &str) -> Result<String, JsError> {
    exercises::check(answer, responses)
        .map(|v| crate::json(&v))
        .map_err(error)
}

/// A seed for a student's own record, drawn from the browser's cryptographic random source
/// (a 32-bit number, short enough to read out and exact in a URL).
#[wasm_bindgen(js_name = newSeed)]
pub fn new_seed() -> Result<u32, JsError> {
    getrandom::u32().map_err(|e| error(format!("no random source: {e}")))
}
