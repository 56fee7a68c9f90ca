//! N×N correlation matrix as a heatmap with each value written in its cell (the paper's
//! Tables 2–4 drawn), on a diverging scale: −1 blue, 0 white, +1 red, with a colour bar.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::frame;
use super::style::{self, font};
use super::{plot_box, ChartError, PlotBox};
use serde::{Deserialize, Serialize};

mod cells;
mod colour;

use cells::{cell_format, cell_text, CellFormat};
pub use colour::diverging_color;
use colour::text_color;
#[cfg(test)]
use colour::MISSING;

/// The matrix to draw.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeatmapChart {
    /// Title above the matrix (empty: none).
    pub title: String,
    /// Matrix size N (rows = columns = gyros).
    pub n: usize,
    /// Row-major N×N values, normally correlations in [−1, 1]; a cell without a value (an
    /// estimate that is not a correlation) is NaN here and `null` in the JSON.
    #[serde(deserialize_with = "nullable_f64s")]
    pub values: Vec<f64>,
    /// Decimal places written in the cells (at most 6; 2–4 suit correlations).
    pub decimals: usize,
}

/// Numbers where `null` stands for NaN (serde_json writes NaN as `null`).
fn nullable_f64s<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    let v: Vec<Option<f64>> = Deserialize::deserialize(d)?;
    Ok(v.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect())
}

/// Text smaller than this is not written in the cells (the colours still show the values).
const MIN_CELL_TEXT_PX: f64 = 7.0;

/// Draws the heatmap in the largest grid that fits beside the colour bar (square cells, or
/// up to twice as wide as tall when the numbers need the room).
///
/// Cell font size shrinks with N; when the cells are too small for the requested decimals at
/// 10 px, fewer are written (down to 2), then without the leading zero (".25"), and when even
/// that would be under 7 px the numbers are left out. For N above 10, a canvas at least
/// 600 px tall keeps the numbers legible. Non-finite
/// values are drawn grey with "–". `n == 0` draws "no data".
///
/// # Errors
/// [`ChartError::InvalidInput`] if `values.len() != n·n` or `decimals > 6`;
/// [`ChartError::Backend`] if drawing fails.
pub fn draw_heatmap<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &HeatmapChart,
) -> Result<Vec<PlotBox>, ChartError> {
    let n = chart.n;
    if chart.values.len() != n * n {
        return Err(ChartError::InvalidInput(format!(
            "heatmap \"{}\": {} values for a {n}×{n} matrix (need {})",
            chart.title,
            chart.values.len(),
            n * n
        )));
    }
    if chart.decimals > 6 {
        return Err(ChartError::InvalidInput(format!(
            "heatmap \"{}\": {} decimals asked, at most 6 are written",
            chart.title, chart.decimals
        )));
    }
    let area = frame::title_strip(area, &chart.title, style::TITLE_PX)?;
    if n == 0 {
        frame::no_data(&area)?;
        return Ok(vec![plot_box(&area)]);
    }
    let (w, h) = area.dim_in_pixel();
    let layout = Layout::new(w as i32, h as i32, chart);
    draw_cells(&area, chart, &layout)?;
    draw_labels(&area, n, &layout)?;
    draw_color_bar(&area, &layout, n)?;
    let (left, top) = area.get_base_pixel();
    let (x0, y0) = (left + layout.x0, top + layout.y0);
    Ok(vec![[x0, y0, x0 + layout.width(n), y0 + layout.height(n)]])
}

/// Pixel geometry of the grid, and how its cells are written.
struct Layout {
    /// Top-left corner of the grid.
    x0: i32,
    y0: i32,
    cell_w: i32,
    cell_h: i32,
    format: CellFormat,
    /// Cell text size; below [`MIN_CELL_TEXT_PX`] no text is written.
    px: f64,
    /// Labels read "gyro i" (small N) or just "i" with an axis caption "gyro" (large N).
    long_labels: bool,
}

const BAR_RESERVE: i32 = 84;
const MARGIN: i32 = 8;

impl Layout {
    fn new(w: i32, h: i32, chart: &HeatmapChart) -> Self {
        let n = chart.n as i32;
        let long_labels = chart.n <= 8;
        let left = if long_labels { 64 } else { 48 };
        let bottom = if long_labels { 24 } else { 44 };
        let avail_w = w - left - BAR_RESERVE - 2 * MARGIN;
        let avail_h = h - bottom - 2 * MARGIN;
        let cell_h = (avail_w.min(avail_h) / n).max(1);
        let (format, px, cell_w) = cell_format(chart, cell_h, avail_w / n);
        let x0 = left + MARGIN + ((avail_w - cell_w * n) / 2).max(0);
        Layout {
            x0,
            y0: MARGIN,
            cell_w,
            cell_h,
            format,
            px,
            long_labels,
        }
    }

    fn width(&self, n: usize) -> i32 {
        self.cell_w * n as i32
    }

    fn height(&self, n: usize) -> i32 {
        self.cell_h * n as i32
    }
}

fn draw_cells<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &HeatmapChart,
    l: &Layout,
) -> Result<(), ChartError> {
    let n = chart.n;
    for r in 0..n {
        for c in 0..n {
            let v = chart.values[r * n + c];
            let (x, y) = (l.x0 + c as i32 * l.cell_w, l.y0 + r as i32 * l.cell_h);
            let corners = [(x, y), (x + l.cell_w, y + l.cell_h)];
            let fill = diverging_color(v);
            area.draw(&Rectangle::new(corners, fill.filled()))?;
            area.draw(&Rectangle::new(corners, style::GRID_BOLD.stroke_width(1)))?;
            if l.px >= MIN_CELL_TEXT_PX {
                area.draw(&Text::new(
                    cell_text(v, l.format),
                    (x + l.cell_w / 2, y + l.cell_h / 2),
                    font(l.px)
                        .color(&text_color(fill))
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))?;
            }
        }
    }
    Ok(())
}

fn draw_labels<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    n: usize,
    l: &Layout,
) -> Result<(), ChartError> {
    let px = style::TICK_PX.min(f64::from(l.cell_h) * 0.8).max(8.0);
    let (width, height) = (l.width(n), l.height(n));
    let step = label_step(n, l, px);
    for i in (0..n).filter(|&i| labelled(i + 1, step)) {
        let text = if l.long_labels {
            format!("gyro {}", i + 1)
        } else {
            format!("{}", i + 1)
        };
        area.draw(&Text::new(
            text.clone(),
            (l.x0 - 6, l.y0 + l.cell_h * i as i32 + l.cell_h / 2),
            font(px).pos(Pos::new(HPos::Right, VPos::Center)),
        ))?;
        area.draw(&Text::new(
            text,
            (l.x0 + l.cell_w * i as i32 + l.cell_w / 2, l.y0 + height + 5),
            font(px).pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
    }
    if !l.long_labels {
        area.draw(&Text::new(
            "gyro",
            (l.x0 + width / 2, l.y0 + height + 24),
            font(style::AXIS_LABEL_PX).pos(Pos::new(HPos::Center, VPos::Top)),
        ))?;
        area.draw(&Text::new(
            "gyro",
            (l.x0 - 30, l.y0 + height / 2),
            font(style::AXIS_LABEL_PX)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Center, VPos::Bottom)),
        ))?;
    }
    Ok(())
}

/// Steps between labelled gyros, smallest first: 1 labels every gyro.
const LABEL_STEPS: [usize; 10] = [1, 2, 4, 5, 8, 10, 16, 20, 25, 32];

/// The smallest step of [`LABEL_STEPS`] at which labels of `px` text do not run into one
/// another: along x the widest label (its digits at about 0.6 em each) plus a gap, along y
/// the text height plus a gap, must fit in `step` cells.
fn label_step(n: usize, l: &Layout, px: f64) -> usize {
    let chars = if l.long_labels {
        format!("gyro {n}").len()
    } else {
        n.to_string().len()
    };
    let need_x = 0.6 * px * chars as f64 + 4.0;
    let need_y = 1.1 * px;
    LABEL_STEPS
        .into_iter()
        .find(|&k| {
            let k_px = |cell: i32| f64::from(cell) * k as f64;
            k_px(l.cell_w) >= need_x && k_px(l.cell_h) >= need_y
        })
        .unwrap_or(n.max(1))
}

/// Whether gyro `g` (1-based) is labelled at `step`: its multiples, and gyro 1 when the
/// next label is at least 4 gyros away (so "1" never crowds "2").
fn labelled(g: usize, step: usize) -> bool {
    g % step == 0 || (g == 1 && (step == 1 || step >= 4))
}

/// A vertical bar from +1 (top) to −1 (bottom) right of the grid, with ticks.
fn draw_color_bar<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    l: &Layout,
    n: usize,
) -> Result<(), ChartError> {
    const STEPS: i32 = 64;
    let (_, h) = area.dim_in_pixel();
    let top = l.y0 + 22;
    let height = (l.height(n) - 22)
        .min(h as i32 - 2 * MARGIN - 60)
        .clamp(40, 320);
    let x = l.x0 + l.width(n) + 18;
    let width = 16;
    area.draw(&Text::new(
        "ρ",
        (x + width / 2, top - 6),
        font(style::AXIS_LABEL_PX).pos(Pos::new(HPos::Center, VPos::Bottom)),
    ))?;
    for s in 0..STEPS {
        let y_a = top + height * s / STEPS;
        let y_b = top + height * (s + 1) / STEPS;
        let v = 1.0 - 2.0 * (f64::from(s) + 0.5) / f64::from(STEPS);
        area.draw(&Rectangle::new(
            [(x, y_a), (x + width, y_b)],
            diverging_color(v).filled(),
        ))?;
    }
    area.draw(&Rectangle::new(
        [(x, top), (x + width, top + height)],
        style::INK.stroke_width(1),
    ))?;
    for (v, label) in [
        (1.0, "1"),
        (0.5, "0.5"),
        (0.0, "0"),
        (-0.5, "−0.5"),
        (-1.0, "−1"),
    ] {
        let y = top + ((1.0 - v) / 2.0 * f64::from(height)).round() as i32;
        area.draw(&PathElement::new(
            vec![(x + width, y), (x + width + 4, y)],
            style::INK.stroke_width(1),
        ))?;
        area.draw(&Text::new(
            label,
            (x + width + 7, y),
            font(style::TICK_PX).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{assert_texts, count, render, render_ok, texts, write_preview};

    /// The paper's Table 2 (measured RRW correlations of the four-gyro array, test 1).
    const TABLE2: [f64; 16] = [
        1.0, 0.2761, -0.4165, -0.0209, //
        0.2761, 1.0, -0.0800, 0.0295, //
        -0.4165, -0.0800, 1.0, 0.0864, //
        -0.0209, 0.0295, 0.0864, 1.0,
    ];

    #[test]
    fn cell_texts() {
        let f = |decimals, leading_zero| CellFormat {
            decimals,
            leading_zero,
        };
        assert_eq!(cell_text(-0.4165, f(4, true)), "−0.4165");
        assert_eq!(cell_text(-0.4165, f(2, false)), "−.42");
        assert_eq!(cell_text(0.0295, f(2, false)), ".03");
        assert_eq!(cell_text(1.0, f(2, false)), "1.00");
        assert_eq!(cell_text(f64::NAN, f(2, true)), "–");
    }

    #[test]
    fn scale_ends_and_middle() {
        assert_eq!(diverging_color(-1.0), RGBColor(0x21, 0x66, 0xAC));
        assert_eq!(diverging_color(0.0), RGBColor(0xF7, 0xF7, 0xF7));
        assert_eq!(diverging_color(1.0), RGBColor(0xB2, 0x18, 0x2B));
        assert_eq!(diverging_color(7.0), diverging_color(1.0));
        assert_eq!(diverging_color(f64::NAN), MISSING);
        assert_eq!(text_color(diverging_color(1.0)), WHITE);
        assert_eq!(text_color(diverging_color(-1.0)), WHITE);
        assert_eq!(text_color(diverging_color(0.1)), style::INK);
    }

    #[test]
    fn draws_table_2_with_numbers_and_labels() {
        let chart = HeatmapChart {
            title: "RRW correlation, test 1".into(),
            n: 4,
            values: TABLE2.to_vec(),
            decimals: 4,
        };
        let svg = render_ok(|a| draw_heatmap(a, &chart));
        write_preview("heatmap", &svg);
        assert_texts(
            &svg,
            &[
                "RRW correlation, test 1",
                "gyro 1",
                "gyro 4",
                "1.0000",
                "0.2761",
                "−0.4165",
                "−0.0209",
                "0.0864",
                "ρ",
                "−1",
                "1",
            ],
        );
        let diag = diverging_color(1.0);
        assert_eq!(count(&svg, "rect", diag), 4, "four diagonal cells");
        assert_eq!(
            texts(&svg).iter().filter(|t| *t == "gyro 2").count(),
            2,
            "row and column"
        );
    }

    #[test]
    fn sixteen_gyros_shorter_labels_and_fewer_decimals() {
        let n = 16;
        let values: Vec<f64> = (0..n * n)
            .map(|k| {
                if k / n == k % n {
                    1.0
                } else {
                    -0.06 + 0.001 * (k % 7) as f64
                }
            })
            .collect();
        let chart = HeatmapChart {
            title: "16 gyros".into(),
            n,
            values: values.clone(),
            decimals: 4,
        };
        let svg = render(SIZE_TALL, |a| draw_heatmap(a, &chart)).expect("renders");
        write_preview("heatmap16", &svg);
        assert_texts(&svg, &["16", "gyro", "1.0000", "−0.0590"]);
        let small = render_ok(|a| draw_heatmap(a, &chart));
        write_preview("heatmap16_small", &small);
        assert_texts(&small, &["16", "gyro", "1.000", "−0.059"]);
        assert!(!texts(&svg).iter().any(|t| t == "gyro 1"));
    }

    const SIZE_TALL: (u32, u32) = (900, 640);

    /// 64 gyros on a phone-width chart: the labels are thinned to a step at which they do not
    /// overlap (their widths at 0.6 em per digit against the cell pitch), and start from 1.
    #[test]
    fn sixty_four_gyros_on_a_phone_get_thinned_labels() {
        let n = 64;
        let values: Vec<f64> = (0..n * n)
            .map(|k| if k / n == k % n { 1.0 } else { -0.01 })
            .collect();
        let chart = HeatmapChart {
            title: "64 gyros".into(),
            n,
            values: values.clone(),
            decimals: 2,
        };
        for size in [(360u32, 420u32), (900, 640)] {
            let svg = render(size, |a| draw_heatmap(a, &chart)).expect("renders");
            write_preview(&format!("heatmap64_{}", size.0), &svg);
            let labels: Vec<usize> = texts(&svg)
                .iter()
                .filter_map(|t| t.parse::<usize>().ok())
                .filter(|&g| (1..=n).contains(&g))
                .collect();
            // Each label is drawn twice (row and column).
            let distinct: std::collections::BTreeSet<usize> = labels.iter().copied().collect();
            assert!(distinct.contains(&1), "{size:?}: {distinct:?}");
            let pitch = {
                let l = Layout::new(size.0 as i32, size.1 as i32 - 40, &chart);
                f64::from(l.cell_w)
            };
            let gaps: Vec<usize> = distinct
                .iter()
                .zip(distinct.iter().skip(1))
                .map(|(a, b)| b - a)
                .collect();
            let min_gap = *gaps.iter().min().unwrap();
            let last = *distinct.iter().next_back().unwrap();
            assert!(
                n - last < *gaps.iter().max().unwrap(),
                "{size:?}: {distinct:?}"
            );
            assert!(
                min_gap as f64 * pitch >= 0.6 * 8.0 * 2.0,
                "{size:?}: labels {distinct:?} at {pitch} px per cell overlap"
            );
            if size.0 == 360 {
                assert!(distinct.len() < 64, "thinned at phone width: {distinct:?}");
            }
        }
    }

    #[test]
    fn edge_cases() {
        let none = HeatmapChart {
            title: String::new(),
            n: 0,
            values: Vec::new(),
            decimals: 2,
        };
        assert_texts(&render_ok(|a| draw_heatmap(a, &none)), &["no data"]);
        let one = HeatmapChart {
            n: 1,
            values: vec![1.0],
            ..none.clone()
        };
        assert_texts(&render_ok(|a| draw_heatmap(a, &one)), &["1.00", "gyro 1"]);
        let nan = HeatmapChart {
            n: 2,
            values: vec![1.0, f64::NAN, f64::INFINITY, 1.0],
            ..none.clone()
        };
        assert_texts(&render_ok(|a| draw_heatmap(a, &nan)), &["–"]);
        let bad = HeatmapChart {
            n: 3,
            values: TABLE2.to_vec(),
            ..none.clone()
        };
        assert!(matches!(
            render((900, 420), |a| draw_heatmap(a, &bad)),
            Err(ChartError::InvalidInput(_))
        ));
        let too_fine = HeatmapChart {
            n: 4,
            values: TABLE2.to_vec(),
            decimals: 9,
            ..none.clone()
        };
        assert!(matches!(
            render((900, 420), |a| draw_heatmap(a, &too_fine)),
            Err(ChartError::InvalidInput(_))
        ));
    }
}
