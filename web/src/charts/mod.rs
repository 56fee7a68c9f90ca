//! Charts of the gyroarray page, one module per figure of the paper.
//!
//! Every chart is a function generic over plotters' [`DrawingBackend`](plotters::prelude::DrawingBackend)
//! that takes a `&DrawingArea<DB, Shift>` and plain data (slices and small structs defined in the
//! chart's module). The page draws them with `plotters-canvas`; the tests draw them with
//! `plotters-svg`. No chart depends on another gyroarray crate.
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
pub mod freqresp;
pub mod heatmap;
pub mod psd;
pub mod residuals;
pub mod theory;
pub mod timeseries;

#[cfg(test)]
mod svg_probe;

use plotters::drawing::DrawingAreaErrorKind;

pub use style::Role;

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
    use super::svg_probe::render;
    use super::ChartError;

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
}
