//! The user's log file: its analysis (`analyseData`, `analyseFile`, both
//! [`crate::log_analysis::analyse_source`]).

use wasm_bindgen::prelude::*;

use crate::log_analysis::analyse_source;
use crate::refusal::Refusal;

/// Reads a user's file's bytes (CSV, EuRoC, `.npy`, MCAP, `.db3`, ROS bag or ULog), then analyses it
/// like a simulated run, with `options` as JSON (`DataOptions`: `name`, `rate_hz`,
/// `drop_rows`, `sqrt_q_omega`, `columns`, `units`, `typed_rrw`, `topics`, `tau_min`, `tau_max`: the noise terms' fit range). The filter runs
/// on a model identified from the record itself (each gyro's ARW and RRW from its Allan
/// curve, ρ from the Allan covariance), with the typed RRW for gyros whose RRW the log does
/// not resolve. Returns JSON `{"view": {...as analyse...}, "summary": {...table
/// "data-summary"...}, "read": {...what was read: format, channels found, rate, jitter, gaps,
/// notes...}, "lines": [...the same in words...], "channels": [...each channel found in
/// words...]}`, or `{"choose_topics": ...}` ([`crate::log_analysis`]) for a bag whose IMU topic
/// must be chosen, or `{"not_analysed": ...}`  for a file read whose
/// channels cannot be analysed; a file that cannot be read is an error, and the page keeps
/// what it had; an error thrown has the core's message and `kind`, the input at fault or null
/// ([`crate::refusal::Refusal`]).
#[wasm_bindgen(js_name = analyseData)]
pub fn analyse_data(bytes: &[u8], options: &str) -> Result<String, JsValue> {
    analyse_source(&mut &bytes[..], options, || ())
        .map(crate::page)
        .map_err(JsValue::from)
}

/// [`analyse_data`] of a file read a piece at a time: `read(offset, length)` returns a
/// `Uint8Array` of the file's bytes there (the worker's `FileReaderSync` over the `File`),
/// `size` is its length, and `progress(stage, fraction, words)`, if given, hears `("reading",
/// 0..1, words)` (bytes, rate, time left) and `("analysing", null, words)`. The module's
/// memory holds the samples and one piece of the file, never the whole file; the record and
/// the errors are those of `analyseData` of the same bytes. A file above the page's size
/// limit is refused before a byte is read ([`gyroarray::io::input::check_page_file_size`]).
#[wasm_bindgen(js_name = analyseFile)]
pub fn analyse_file(
    read: js_sys::Function,
    size: f64,
    options: &str,
    progress: Option<js_sys::Function>,
) -> Result<String, JsValue> {
    gyroarray::io::input::check_page_file_size(size as u64)
        .map_err(|e| JsValue::from(Refusal::from(e.to_string())))?;
    let file = crate::file_source::JsFile::new(read, size as usize, progress);
    analyse_source(&mut &file, options, || file.report_analysing())
        .map(crate::page)
        .map_err(JsValue::from)
}
