//! Drawing chart specs on the page's canvases (main thread) and as SVG for export.

use plotters::prelude::*;
use plotters_canvas::CanvasBackend;
use plotters_svg::SVGBackend;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

use crate::charts::{csv, render, ChartSpec};

fn parse(spec_json: &str) -> Result<ChartSpec, JsError> {
    serde_json::from_str(spec_json).map_err(|e| crate::error(format!("chart spec: {e}")))
}

/// Draws a chart spec (JSON, see `charts::ChartSpec`) on `canvas`; returns its `PlotBox`es, flat.
#[wasm_bindgen(js_name = drawChart)]
pub fn draw_chart(canvas: HtmlCanvasElement, spec_json: &str) -> Result<Vec<i32>, JsError> {
    let spec = parse(spec_json)?;
    let backend = CanvasBackend::with_canvas_object(canvas)
        .ok_or_else(|| crate::error("canvas: no 2D drawing context"))?;
    let area = backend.into_drawing_area();
    let boxes = render(&area, &spec).map_err(crate::error)?;
    area.present().map_err(crate::error)?;
    Ok(boxes.concat())
}

/// The same chart as an SVG document of `width` × `height` pixels.
#[wasm_bindgen(js_name = chartSvg)]
pub fn chart_svg(spec_json: &str, width: u32, height: u32) -> Result<String, JsError> {
    let spec = parse(spec_json)?;
    let mut svg = String::new();
    {
        let area = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        render(&area, &spec).map_err(crate::error)?;
        area.present().map_err(crate::error)?;
    }
    Ok(svg)
}

/// The data the chart plots, as CSV text (see `charts::csv`).
#[wasm_bindgen(js_name = chartCsv)]
pub fn chart_csv(spec_json: &str) -> Result<String, JsError> {
    Ok(csv(&parse(spec_json)?))
}

/// A result table (JSON of `gyroarray::format::Table`, as the page received it) as CSV text.
#[wasm_bindgen(js_name = tableCsv)]
pub fn table_csv(table_json: &str) -> Result<String, JsError> {
    let table: gyroarray::format::Table =
        serde_json::from_str(table_json).map_err(|e| crate::error(format!("table: {e}")))?;
    Ok(table.csv())
}
