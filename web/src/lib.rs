//! # gyroarray-web
//!
//! The page's WebAssembly module: a thin wasm-bindgen layer over the `gyroarray` core
//! ([`charts`] are plain plotters functions, tested natively with the SVG backend and drawn
//! in the page with the canvas backend). Errors cross to JavaScript as `JsError` carrying
//! the core's message, in the page's words ([`page`]); a panic hook reports anything
//! unexpected to the page's console.
//!
//! Feature `test-exports` adds what only the browser tests call (`panicForTests`); the
//! page's build (`make wasm`) leaves it out, the test run's (`make wasm-test`) has it.

pub mod charts;
pub mod data_options;
pub mod log_analysis;
pub mod refusal;
pub mod views;

#[cfg(target_arch = "wasm32")]
pub mod classroom;
#[cfg(target_arch = "wasm32")]
pub mod draw;
#[cfg(all(target_arch = "wasm32", feature = "logs"))]
pub mod file_source;
#[cfg(target_arch = "wasm32")]
pub mod passport;
#[cfg(target_arch = "wasm32")]
pub mod session;

/// `text` in the page's words for what the user can do ([`gyroarray::format::Surface`]): every
/// export's JSON ([`json`]) and error ([`error`], [`refusal::Refusal`]) passes here.
pub fn page(text: String) -> String {
    match gyroarray::format::Surface::Page.render(&text) {
        std::borrow::Cow::Owned(words) => words,
        std::borrow::Cow::Borrowed(_) => text,
    }
}

/// `value` as an export's JSON, in the page's words ([`page`]).
#[cfg(target_arch = "wasm32")]
fn json<T: serde::Serialize>(value: &T) -> String {
    page(serde_json::to_string(value).expect("views serialize"))
}

/// The error an export throws: `e`'s message in the page's words ([`page`]).
#[cfg(target_arch = "wasm32")]
fn error(e: impl core::fmt::Display) -> wasm_bindgen::JsError {
    wasm_bindgen::JsError::new(&page(e.to_string()))
}
