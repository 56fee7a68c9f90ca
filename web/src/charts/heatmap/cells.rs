//! The text in the heatmap's cells: how values are written and at what size they fit.

use super::HeatmapChart;
use crate::charts::axis::typographic_minus;

/// How cell values are written: decimals, and whether "0.25" keeps its leading zero
/// (correlation tables often write ".25" when space is short).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct CellFormat {
    pub(super) decimals: usize,
    pub(super) leading_zero: bool,
}

/// The text of a cell.
pub(super) fn cell_text(v: f64, f: CellFormat) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    let d = f.decimals;
    let mut s = format!("{v:.d$}");
    if !f.leading_zero && d > 0 {
        if let Some(rest) = s.strip_prefix("0.") {
            s = format!(".{rest}");
        } else if let Some(rest) = s.strip_prefix("-0.") {
            s = format!("-.{rest}");
        }
    }
    typographic_minus(s)
}

/// Comfortable cell text size; smaller text first sheds decimals.
const COMFORTABLE_CELL_TEXT_PX: f64 = 10.0;

/// Cell text size for `chars` characters in a `cell_w`×`cell_h` cell.
fn text_px(chars: usize, cell_w: i32, cell_h: i32) -> f64 {
    let by_width = f64::from(cell_w) * 0.92 / (chars.max(1) as f64 * 0.58);
    (f64::from(cell_h) * 0.55).min(by_width).min(15.0)
}

/// The cell format, font size and cell width for cells `cell_h` tall that may widen up to
/// twice their height (and `max_w`) to fit their text. Prefers the requested decimals at a
/// comfortable size, then fewer decimals (down to 2), then no leading zero; failing all,
/// takes the format that gets the largest text.
pub(super) fn cell_format(chart: &HeatmapChart, cell_h: i32, max_w: i32) -> (CellFormat, f64, i32) {
    let lowest = chart.decimals.min(2);
    let mut candidates: Vec<CellFormat> = (lowest..=chart.decimals)
        .rev()
        .map(|decimals| CellFormat {
            decimals,
            leading_zero: true,
        })
        .collect();
    candidates.push(CellFormat {
        decimals: lowest,
        leading_zero: false,
    });
    let sized: Vec<(CellFormat, f64, i32)> = candidates
        .into_iter()
        .map(|f| {
            let chars = chart
                .values
                .iter()
                .map(|&v| cell_text(v, f).chars().count())
                .max()
                .unwrap_or(1);
            let want = (chars as f64 * 0.58 * COMFORTABLE_CELL_TEXT_PX / 0.92).ceil() as i32;
            let cell_w = want.clamp(cell_h, 2 * cell_h).min(max_w.max(cell_h));
            (f, text_px(chars, cell_w, cell_h), cell_w)
        })
        .collect();
    sized
        .iter()
        .copied()
        .find(|&(_, px, _)| px >= COMFORTABLE_CELL_TEXT_PX)
        .unwrap_or_else(|| {
            sized
                .iter()
                .copied()
                .fold(sized[0], |best, c| if c.1 > best.1 { c } else { best })
        })
}
