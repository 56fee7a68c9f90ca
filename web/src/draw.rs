//! Drawing chart specs on the page's canvases (main thread) and as SVG for export.

use plotters::prelude::*;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};
use plotters_canvas::CanvasBackend;
use plotters_svg::SVGBackend;
use wasm_bindgen::prelude::*;
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

use crate::charts::{csv, render, ChartSpec};

fn parse(spec_json: &str) -> Result<ChartSpec, JsError> {
    serde_json::from_str(spec_json).map_err(|e| crate::error(format!("chart spec: {e}")))
}

/// Draws a chart spec (JSON, see `charts::ChartSpec`) on `canvas`; returns its `PlotBox`es, flat.
#[wasm_bindgen(js_name = drawChart)]
pub fn draw_chart(canvas: HtmlCanvasElement, spec_json: &str) -> Result<Vec<i32>, JsError> {
    let spec = parse(spec_json)?;
    let area = Canvas::new(canvas)
        .ok_or_else(|| crate::error("canvas: no 2D drawing context"))?
        .into_drawing_area();
    let boxes = render(&area, &spec).map_err(crate::error)?;
    area.present().map_err(crate::error)?;
    Ok(boxes.concat())
}

/// plotters' canvas backend, its text measured by `measureText`, not by a `<span>` in the page.
struct Canvas {
    backend: CanvasBackend,
    context: CanvasRenderingContext2d,
}

#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct CanvasError(String);

type Drawn<T = ()> = Result<T, DrawingErrorKind<CanvasError>>;

fn cast<T, E: std::error::Error + Send + Sync>(r: Result<T, DrawingErrorKind<E>>) -> Drawn<T> {
    r.map_err(|e| match e {
        DrawingErrorKind::DrawingError(e) => {
            DrawingErrorKind::DrawingError(CanvasError(e.to_string()))
        }
        DrawingErrorKind::FontError(e) => DrawingErrorKind::FontError(e),
    })
}

impl Canvas {
    fn new(canvas: HtmlCanvasElement) -> Option<Self> {
        let context = canvas.get_context("2d").ok()??.dyn_into().ok()?;
        let backend = CanvasBackend::with_canvas_object(canvas)?;
        Some(Canvas { backend, context })
    }
}

impl DrawingBackend for Canvas {
    type ErrorType = CanvasError;

    fn get_size(&self) -> (u32, u32) {
        self.backend.get_size()
    }
    fn ensure_prepared(&mut self) -> Drawn {
        cast(self.backend.ensure_prepared())
    }
    fn present(&mut self) -> Drawn {
        cast(self.backend.present())
    }
    fn draw_pixel(&mut self, point: BackendCoord, color: BackendColor) -> Drawn {
        cast(self.backend.draw_pixel(point, color))
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Drawn {
        cast(self.backend.draw_line(from, to, style))
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Drawn {
        cast(
            self.backend
                .draw_rect(upper_left, bottom_right, style, fill),
        )
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Drawn {
        cast(self.backend.draw_path(path, style))
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Drawn {
        cast(self.backend.draw_circle(center, radius, style, fill))
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Drawn {
        cast(self.backend.fill_polygon(vert, style))
    }
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Drawn {
        cast(self.backend.draw_text(text, style, pos))
    }

    /// The text's width (rounded, as `offsetWidth` is) and its font's ascent plus descent.
    fn estimate_text_size<S: BackendTextStyle>(&self, text: &str, style: &S) -> Drawn<(u32, u32)> {
        self.context.set_font(&format!(
            "{} {}px {}",
            style.style().as_str(),
            style.size(),
            style.family().as_str()
        ));
        let m = self.context.measure_text(text).map_err(|e| {
            DrawingErrorKind::DrawingError(CanvasError(format!("measureText: {e:?}")))
        })?;
        let height = m.font_bounding_box_ascent() + m.font_bounding_box_descent();
        Ok((m.width().round() as u32, height.round() as u32))
    }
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
