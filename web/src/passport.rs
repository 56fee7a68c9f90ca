//! What the page's units passport calls, on the main thread: conversions only (the Allan
//! analyses come with the run, [`crate::log_analysis::accel_record`]).

use wasm_bindgen::prelude::*;

use crate::views::passport::{passport_view, PassportSource, ViewOptions};

/// The passport of `source` (a run view's `passport`, as JSON) with the form's `options`
/// (JSON [`ViewOptions`]): JSON [`crate::views::passport::PassportView`], whose `errors`
/// name the field a message is for.
#[wasm_bindgen(js_name = passportView)]
pub fn passport_view_json(source: &str, options: &str) -> Result<String, JsError> {
    let source: PassportSource =
        serde_json::from_str(source).map_err(|e| crate::error(format!("passport source: {e}")))?;
    let options: ViewOptions = serde_json::from_str(options)
        .map_err(|e| crate::error(format!("passport options: {e}")))?;
    Ok(crate::json(&passport_view(&source, &options)))
}
