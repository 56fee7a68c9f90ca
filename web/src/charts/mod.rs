//! Charts of the gyroarray page, one module per figure of the paper.
//!
//! Every chart is a function generic over plotters' [`DrawingBackend`](plotters::prelude::DrawingBackend)
//! that takes a `&DrawingArea<DB, Shift>` and its chart's data: an owned, serializable struct
//! defined in the chart's module, one variant of [`ChartSpec`]. The worker builds the specs
//! (see [`crate::views`]) and sends them to the main thread as JSON; [`render`] draws one with
//! `plotters-canvas` on the page and with `plotters-svg` for the SVG export and the tests.
//! Long time series arrive already reduced to a min/max envelope ([`timeseries::envelope`]),
//! so neither the transfer nor the drawing grows with the record length.
//!
//! # Conventions
//! - Values arrive already in the unit they are displayed in; every axis label carries its unit
//!   (°/s for rates, s for time and τ, Hz for frequency; the Allan and noise-density charts take
//!   the unit string as a parameter).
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

pub mod allan;
pub mod covtrace;
mod csv;
pub mod freqresp;
pub mod heatmap;
pub mod psd;
pub mod residuals;
pub mod theory;
pub mod timeseries;

#[cfg(test)]
pub(crate) mod testutil;

use plotters::coord::Shift;
use plotters::drawing::DrawingAreaErrorKind;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

pub use csv::csv;
pub use style::Role;

/// A named series of values: a gyro's rate, an entry of P or K.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// What the series is, which fixes its colour and line.
    pub role: Role,
    /// The values.
    pub values: Vec<f64>,
}

/// Every chart the page draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ChartSpec {
    /// Rate against time (Figures 5–8).
    Timeseries(timeseries::TimeseriesChart),
    /// Allan deviation, log–log (Figures 9, 13).
    Allan(allan::AllanChart),
    /// Noise density, log–log (Figure 12).
    Psd(psd::PsdChart),
    /// Filter frequency response (Figure 11).
    Freqresp(freqresp::FreqRespChart),
    /// P(t) and K(t) (Figure 2).
    Covtrace(covtrace::CovTraceChart),
    /// RF against N (Figure 4).
    Theory(theory::TheoryChart),
    /// A fit's residuals in standard errors against τ, with the ±2 lines.
    Residuals(residuals::ResidualChart),
    /// A correlation matrix with its numbers.
    Heatmap(heatmap::HeatmapChart),
}

/// Draws `spec` on `area` (which it fills white first).
///
/// # Errors
/// The chart's own (see each `draw_*` function).
pub fn render<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    spec: &ChartSpec,
) -> Result<(), ChartError> {
    area.fill(&WHITE)?;
    match spec {
        ChartSpec::Timeseries(c) => timeseries::draw_timeseries(area, c),
        ChartSpec::Allan(c) => allan::draw_allan(area, c),
        ChartSpec::Psd(c) => psd::draw_psd(area, c),
        ChartSpec::Freqresp(c) => freqresp::draw_freqresp(area, c),
        ChartSpec::Covtrace(c) => covtrace::draw_covtrace(area, c),
        ChartSpec::Theory(c) => theory::draw_theory(area, c),
        ChartSpec::Residuals(c) => residuals::draw_residuals(area, c),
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

/// Checks that two slices that pair up point by point have the same length.
pub(crate) fn check_same_len(
    what: &str,
    label: &str,
    a: usize,
    b: usize,
) -> Result<(), ChartError> {
    if a == b {
        Ok(())
    } else {
        Err(ChartError::InvalidInput(format!(
            "{what} \"{label}\": {a} x values but {b} y values (they must pair up)"
        )))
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
        let specs = [
            r#"{"kind":"timeseries","title":"T","t0_s":0,"dt_s":0.1,"series":[{"label":"gyro 1","role":{"gyro":0},"values":[1,2,3]}]}"#,
            r#"{"kind":"allan","title":"A","unit":"°/h","curves":[{"label":"k","role":"kalman","tau_s":[1,2,4],"adev":[3,2,1],"lo":[2.5,1.5,0.5],"hi":[3.5,2.5,1.5]}],"guides":[{"slope":-0.5,"tau_s":1,"value":3,"label":"−½ ARW"}]}"#,
            r#"{"kind":"psd","title":"P","unit":"°/s/√Hz","curves":[{"label":"g","role":{"gyro":1},"freq_hz":[1,2,3],"density":[0.1,0.2,0.1]}],"levels":[{"value":0.1,"label":"0.1","role":"theory"}]}"#,
            r#"{"kind":"freqresp","title":"F","curves":[{"label":"K","role":"kalman","freq_hz":[1,10,100],"magnitude_db":[0,-1,-6],"bandwidth_hz":40}]}"#,
            r#"{"kind":"covtrace","title":"C","dt_s":0.01,"p_unit":"(°/s)²","p":[{"label":"P11","role":{"series":0},"values":[1,2,3]}],"k":[{"label":"K1","role":{"series":1},"values":[0.5,0.4,0.4]}]}"#,
            r#"{"kind":"theory","title":"Th","curves":[{"rho":-0.1,"n":[1,2,3],"rf":[1,1.5,1.9]}]}"#,
            r#"{"kind":"heatmap","title":"H","n":2,"values":[1,0.3,0.3,1],"decimals":2}"#,
            r#"{"kind":"residuals","title":"R","label":"g","role":{"gyro":0},"tau_s":[0.1,0.2,0.4],"residual_sigma":[0.5,-1,2.5]}"#,
        ];
        for json in specs {
            let spec: ChartSpec = serde_json::from_str(json).expect(json);
            let svg = render((640, 360), |a| super::render(a, &spec)).expect(json);
            let title = serde_json::from_str::<serde_json::Value>(json).unwrap()["title"].clone();
            assert!(texts(&svg).iter().any(|t| *t == title), "{json}: no title");
            assert_draws_data(&spec, json);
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
