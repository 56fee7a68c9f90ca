//! What the page's units passport calls: the accelerometer record of a file read for the
//! analysis (in the worker), and the passport view of a run's model with the form's choices
//! (on the main thread: no Allan analysis, only conversions).

use gyroarray::io::choose::{self, ColumnChoice, ColumnRef};
use gyroarray::io::input::{LoadOptions, Loaded};
use gyroarray::io::log::{Quantity, Sensor};
use gyroarray::record::Record;
use wasm_bindgen::prelude::*;

use crate::views::passport::{passport_view, PassportSource, ViewOptions};

/// The accelerometer channel the passport pairs with the first gyro of the file `loaded`
/// was read from ([`choose::on_axis_of`]), in m/s²: the one the same pass read
/// ([`Loaded::accelerometers`], taken out of `loaded`), else read again by `load` with `opts`
/// for that channel alone, in the file's units; `Ok(None)` when the file lists no
/// accelerometer channel, so a gyro-only file is read once.
pub fn accel_record(
    loaded: &mut Loaded,
    opts: &LoadOptions,
    load: impl FnOnce(&LoadOptions) -> Result<Loaded, String>,
) -> Result<Option<Record>, String> {
    if let Some(r) = loaded.accelerometers.take() {
        return Ok(Some(r));
    }
    let channels = &loaded.report.channels;
    let accels: Vec<&str> = channels
        .iter()
        .filter(|c| c.quantity == Quantity::Acceleration)
        .map(|c| c.name.as_str())
        .collect();
    // The record's first gyro (the order chosen, not the file's).
    let gyro = loaded.record.names().first().map_or("", String::as_str);
    let Some(k) = choose::on_axis_of(gyro, accels.iter().copied()) else {
        return Ok(None);
    };
    let accel = LoadOptions {
        sensor: Sensor::Accelerometer,
        columns: ColumnChoice::Listed(vec![ColumnRef::Name(accels[k].to_string())]),
        units: None,
        with_accelerometers: false,
        ..opts.clone()
    };
    load(&accel).map(|l| Some(l.record))
}

/// The passport of `source` (a run view's `passport`, as JSON) with the form's `options`
/// (JSON [`ViewOptions`]: `show` "record" or "datasheet", `datasheet` a datasheet file's
/// text, `rate_hz`, `conservative`): JSON [`crate::views::passport::PassportView`], whose
/// `errors` name the field a message is for.
#[wasm_bindgen(js_name = passportView)]
pub fn passport_view_json(source: &str, options: &str) -> Result<String, JsError> {
    let source: PassportSource =
        serde_json::from_str(source).map_err(|e| JsError::new(&format!("passport source: {e}")))?;
    let options: ViewOptions = serde_json::from_str(options)
        .map_err(|e| JsError::new(&format!("passport options: {e}")))?;
    Ok(serde_json::to_string(&passport_view(&source, &options)).expect("views serialize"))
}
