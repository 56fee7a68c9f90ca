//! Charts of the gyroarray page, one module per figure of the paper.
//!
//! Every chart is a function generic over plotters' [`DrawingBackend`](plotters::prelude::DrawingBackend)
//! that takes a `&DrawingArea<DB, Shift>` and its chart's data: an owned, serializable struct,
//! one variant of [`ChartSpec`]: every line chart is an [`xy::XyChart`], a matrix a heatmap. The worker builds the specs
//! (see [`crate::views`]) and sends them to the main thread as JSON; [`render`] draws one with
//! `plotters-canvas` on the page and with `plotters-svg` for the SVG export and the tests.
//! Long time series arrive already reduced to a min/max envelope ([`timeseries::envelope`]),
//! so neither the transfer nor the drawing grows with the record length.
//!
//! # Conventions
//! - Values arrive already in the unit they are displayed in; every axis label carries its unit
//!   (°/s for rates, s for time and τ, Hz for frequency), written by the view that builds it.
//! - Colours and fonts come from [`style`]: a [`Role`] picks a series' colour, so the virtual
//!   gyro (Kalman) has the same colour in every chart.
//! - Series are drawn in order of their role (single gyros first, the virtual gyro and theory
//!   on top); the caller's order is kept within a role.
//!
//! # Bad data
//! - NaN and ±∞ values are skipped; a line is broken where a point is skipped. On a log axis,
//!   values ≤ 0 are skipped too (a PSD's DC bin, for example).
//! - A chart with nothing left to draw (no series, empty series, all values skipped) still
//!   draws its frame and axes, and writes "no data" in the plotting area; it returns `Ok`.
//! - A single point or all-equal values get a padded axis range (± 5 %, or ±1 around zero).
//! - Inconsistent input, which no skipping can fix (an `x` slice and a `y` slice of different
//!   lengths, a non-square matrix, a non-positive sample period), returns
//!   [`ChartError::InvalidInput`] with a message naming the offending series.
//!
//! # Fonts
//! Font sizes are in CSS pixels as the canvas backend uses them. plotters' SVG backend writes
//! `font-size = size / 1.24`, so the same chart's SVG text is about 20 % smaller than on the
//! page. Natively, with no font feature enabled, plotters estimates text extents with a crude
//! fixed-advance rule (`0.7 em` per byte of UTF-8), so legend boxes in SVG output are a little
//! wider than on the canvas, where the browser measures the text.

mod axis;
mod frame;
pub mod style;

mod csv;
pub mod heatmap;
pub mod timeseries;
pub mod xy;

#[cfg(test)]
pub(crate) mod testutil;

use plotters::coord::Shift;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

pub(crate) use axis::typographic_minus;
pub use csv::csv;
pub use style::Role;

/// Every chart the page draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ChartSpec {
    /// Curves against a shared abscissa, in one or more panels.
    Xy(xy::XyChart),
    /// A correlation matrix with its numbers.
    Heatmap(heatmap::HeatmapChart),
}

/// A panel's plotting area (a heatmap's grid) in backend pixels: left, top, right, bottom.
pub type PlotBox = [i32; 4];

pub(crate) fn plot_box<DB: DrawingBackend, X: plotters::coord::CoordTranslate>(
    area: &DrawingArea<DB, X>,
) -> PlotBox {
    let (x, y) = area.get_pixel_range();
    [x.start, y.start, x.end, y.end]
}

/// Draws `spec` on `area` (which it fills white first); returns each panel's [`PlotBox`].
///
/// # Errors
/// The chart's own (see each `draw_*` function).
pub fn render<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    spec: &ChartSpec,
) -> Result<Vec<PlotBox>, ChartError> {
    area.fill(&WHITE)?;
    match spec {
        ChartSpec::Xy(c) => xy::draw_xy(area, c),
        ChartSpec::Heatmap(c) => heatmap::draw_heatmap(area, c),
    }
}

/// Why a chart could not be drawn.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ChartError {
    /// The drawing backend failed (its message, as text).
    #[error("chart drawing failed: {0}")]
    Backend(String),
    /// The data cannot be drawn as given (what is wrong, and in which series).
    #[error("chart input is invalid: {0}")]
    InvalidInput(String),
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for ChartError {
    fn from(err: DrawingAreaErrorKind<E>) -> Self {
        ChartError::Backend(err.to_string())
    }
}

#[cfg(test)]
mod tests {
    use super::style::{self, font};
    use super::testutil::{assert_draws_data, render, texts};
    use super::{heatmap, ChartError, ChartSpec, Role};

    /// Natively, with no font feature, plotters measures text with its naive fallback: a
    /// width per UTF-8 byte, never an error. The legend layout relies on it.
    #[test]
    fn text_is_measured_without_a_font_feature() {
        render((200, 100), |area| {
            let (w, h) = area.estimate_text_size("τ (s)", &font(style::AXIS_LABEL_PX))?;
            assert!(w > 20 && h > 5, "{w}×{h}");
            let (w_ascii, _) = area.estimate_text_size("t (s)", &font(style::AXIS_LABEL_PX))?;
            assert!(w > w_ascii, "counts bytes: τ is two");
            Ok(())
        })
        .expect("measures");
    }

    #[test]
    fn fonts_are_large_enough_for_a_projector() {
        const { assert!(style::AXIS_LABEL_PX >= 14.0) };
        const { assert!(style::TICK_PX >= 12.0) };
        const { assert!(style::LEGEND_PX >= 12.0) };
    }

    #[test]
    fn errors_read_well() {
        let e = ChartError::InvalidInput("heatmap: 3 values for a 2×2 matrix".into());
        assert_eq!(
            e.to_string(),
            "chart input is invalid: heatmap: 3 values for a 2×2 matrix"
        );
        let e = ChartError::Backend("disk full".into());
        assert_eq!(e.to_string(), "chart drawing failed: disk full");
    }

    /// Every kind, read from JSON as the page sends it, draws its title and its data.
    #[test]
    fn every_kind_draws_its_data_from_json() {
        let tau = r#"{"kind":"log","label":"τ (s)","column":"tau_s"}"#;
        let lin = r#"{"kind":"linear","label":"y (u)","column":"y"}"#;
        let xy = |x: &str, panels: &str, extra: &str| {
            format!(r#"{{"kind":"xy","title":"X","x":{x},"panels":[{panels}]{extra}}}"#)
        };
        let panel = |y: &str, curves: &str, marks: &str| {
            format!(r#"{{"y":{y},"curves":[{curves}],"marks":[{marks}]}}"#)
        };
        let steps =
            r#"{"label":"g","role":{"gyro":0},"x":{"steps":{"first":0,"step":0.1}},"y":[1,2,3]}"#;
        let banded = r#"{"label":"k","role":"kalman","x":{"values":[1,2,4]},"y":[3,2,1],"lo":[2.5,1.5,0.5],"hi":[3.5,2.5,1.5],"n":[9,4,2]}"#;
        let dots = r#"{"label":"r","role":{"series":1},"x":{"values":[1,2,3]},"y":[1,1.5,1.9],"dots":"on_line"}"#;
        let slope = r#"{"line":{"slope":-0.5},"x":1,"y":3,"label":"−½ ARW","role":"guide"}"#;
        let level = r#"{"line":{"slope":0},"x":1,"y":2,"label":"l","role":"guide","solid":true}"#;
        let vertical = r#"{"line":"vertical","x":2,"y":2,"label":"v","role":"kalman"}"#;
        let count = r#"{"kind":"count","label":"N","column":"N"}"#;
        let specs = [
            xy(lin, &panel(lin, steps, ""), ""),
            xy(tau, &panel(tau, banded, slope), ""),
            xy(
                tau,
                &(panel(lin, banded, level) + "," + &panel(lin, dots, vertical)),
                "",
            ),
            xy(
                lin,
                &(panel(lin, steps, "") + "," + &panel(lin, steps, "")),
                r#","layout":"side_by_side","caption":"c""#,
            ),
            xy(count, &panel(lin, dots, ""), ""),
            r#"{"kind":"heatmap","title":"H","n":2,"values":[1,0.3,0.3,1],"decimals":2}"#
                .to_string(),
        ];
        for json in &specs {
            let spec: ChartSpec = serde_json::from_str(json).expect(json);
            let svg = render((640, 360), |a| super::render(a, &spec)).expect(json);
            let title = serde_json::from_str::<serde_json::Value>(json).unwrap()["title"].clone();
            assert!(texts(&svg).iter().any(|t| *t == title), "{json}: no title");
            assert_draws_data(&spec, json);
        }
    }

    /// `render` returns one plotting area per panel: inside the canvas, below the title and
    /// the legend, stacked panels one under the other; a heatmap's is its grid.
    #[test]
    fn render_returns_where_each_plot_is() {
        let lin = r#"{"kind":"linear","label":"y (u)","column":"y"}"#;
        let curve = r#"{"label":"g","role":{"gyro":0},"x":{"values":[1,2,3]},"y":[1,2,3]}"#;
        let panel = format!(r#"{{"y":{lin},"curves":[{curve}],"marks":[]}}"#);
        let stacked =
            format!(r#"{{"kind":"xy","title":"X","x":{lin},"panels":[{panel},{panel}]}}"#);
        let heatmap = r#"{"kind":"heatmap","title":"H","n":2,"values":[1,0.3,0.3,1],"decimals":2}"#;
        let (w, h) = (390, 480);
        for (json, panels) in [(stacked.as_str(), 2), (heatmap, 1)] {
            let spec: ChartSpec = serde_json::from_str(json).expect(json);
            let mut boxes = Vec::new();
            render((w, h), |a| {
                boxes = super::render(a, &spec)?;
                Ok(())
            })
            .expect(json);
            assert_eq!(boxes.len(), panels, "{json}");
            for &[x0, y0, x1, y1] in &boxes {
                assert!(
                    0 <= x0 && x0 < x1 && x1 <= w as i32 && y0 < y1 && y1 <= h as i32,
                    "{boxes:?}"
                );
                assert!(
                    f64::from(y0) >= style::TITLE_PX * 1.6,
                    "{json}: a plot under the title, {boxes:?}"
                );
            }
            assert!(boxes.windows(2).all(|b| b[0][3] <= b[1][1]), "{boxes:?}");
        }
    }

    #[test]
    fn a_heatmap_cell_without_a_value_round_trips_through_json_as_null() {
        let spec = ChartSpec::Heatmap(heatmap::HeatmapChart {
            title: "t".into(),
            n: 2,
            values: vec![1.0, f64::NAN, f64::NAN, 1.0],
            decimals: 2,
        });
        let json = serde_json::to_string(&spec).unwrap();
        assert!(json.contains("[1.0,null,null,1.0]"), "{json}");
        let back: ChartSpec = serde_json::from_str(&json).unwrap();
        let ChartSpec::Heatmap(h) = back else {
            panic!("a heatmap")
        };
        assert!(h.values[1].is_nan() && h.values[0] == 1.0);
    }

    #[test]
    fn roles_are_typed_in_the_json() {
        let json = serde_json::to_string(&[Role::Gyro(3), Role::Kalman, Role::Series(2)]);
        assert_eq!(json.unwrap(), r#"[{"gyro":3},"kalman",{"series":2}]"#);
        let err = serde_json::from_str::<Role>(r#""gyro:0""#).unwrap_err();
        assert!(err.to_string().contains("unknown variant"), "{err}");
    }
}
