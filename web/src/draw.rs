//! Drawing on the page's canvases (main thread): data arrives as typed arrays.

use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::charts::{self, style::Role};

fn area(
    canvas: HtmlCanvasElement,
) -> Result<DrawingArea<CanvasBackend, plotters::coord::Shift>, JsError> {
    let backend = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| JsError::new("canvas: no 2D drawing context"))?;
    Ok(backend.into_drawing_area())
}

/// Draws gyro rate series (Figure 5): `data` holds `labels.len()` channels of equal length
/// back to back; `roles` names each one's role ("gyro", "kalman", "optimal", "mean").
#[wasm_bindgen(js_name = drawTimeseries)]
pub fn draw_timeseries(
    canvas: HtmlCanvasElement,
    title: &str,
    t0_s: f64,
    dt_s: f64,
    data: &[f64],
    labels: Vec<String>,
    roles: Vec<String>,
) -> Result<(), JsError> {
    let n = labels.len();
    if n == 0 || data.len() % n != 0 || roles.len() != n {
        return Err(JsError::new(
            "timeseries: data, labels and roles do not match",
        ));
    }
    let len = data.len() / n;
    let mut gyro = 0;
    let series: Vec<(&str, &[f64], Role)> = (0..n)
        .map(|i| {
            let role = match roles[i].as_str() {
                "kalman" => Role::Kalman,
                "optimal" => Role::Optimal,
                "mean" => Role::Mean,
                _ => {
                    gyro += 1;
                    Role::Gyro(gyro - 1)
                }
            };
            (labels[i].as_str(), &data[i * len..(i + 1) * len], role)
        })
        .collect();
    let area = area(canvas)?;
    area.fill(&WHITE)
        .map_err(|e| JsError::new(&e.to_string()))?;
    charts::timeseries::draw_timeseries(&area, title, t0_s, dt_s, &series)
        .map_err(|e| JsError::new(&e.to_string()))?;
    area.present().map_err(|e| JsError::new(&e.to_string()))
}
