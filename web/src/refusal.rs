//! An error the module throws to the page: the core's message and, where an input of the
//! page's forms mends it, that input's [`ErrorKind`], so the page shows the message beside
//! the input by the kind, never by the message's text.

use gyroarray::error_kind::ErrorKind;

/// A refusal: the message, and the input at fault if one is.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    /// The input at fault, if one is.
    pub kind: Option<ErrorKind>,
    /// The core's message.
    pub message: String,
}

impl Refusal {
    /// A refusal with `message` at input `kind`.
    pub fn new(kind: Option<ErrorKind>, message: impl core::fmt::Display) -> Refusal {
        Refusal {
            kind,
            message: message.to_string(),
        }
    }
}

/// A message that names no input.
impl From<String> for Refusal {
    fn from(message: String) -> Refusal {
        Refusal {
            kind: None,
            message,
        }
    }
}

/// The JS `Error` the page catches: `message`, and `kind`, the input's name or null.
#[cfg(target_arch = "wasm32")]
impl From<Refusal> for wasm_bindgen::JsValue {
    fn from(r: Refusal) -> wasm_bindgen::JsValue {
        let e = js_sys::Error::new(&crate::page(r.message));
        let kind = r.kind.map_or(wasm_bindgen::JsValue::NULL, |k| {
            gyroarray::Catalogue::name(k).into()
        });
        js_sys::Reflect::set(&e, &"kind".into(), &kind).expect("an Error takes a property");
        e.into()
    }
}
