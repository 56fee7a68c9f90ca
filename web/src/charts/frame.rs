//! The frame every chart panel shares: title, a legend strip above the plot, axes with
//! labelled ticks and grid, lines split at skipped points, annotations, and the "no data"
//! caption.
//!
//! The legend is drawn outside the plotting area, as a row (or rows) of swatches and labels
//! between the title and the plot, so it never hides data.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::Axis;
use super::style::{self, font, LineLook, Role};
use super::xy::{Curve, Dots};
use super::ChartError;

/// A chart panel's plotting context.
pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<Axis, Axis>>;

/// What a panel shows around its data.
pub(crate) struct Panel<'a> {
    pub title: &'a str,
    pub title_px: f64,
    /// The curves in the legend: a line swatch (with a dot when the curve has dots) and the label.
    pub legend: Vec<&'a Curve>,
    pub x: Axis,
    pub y: Axis,
    pub x_desc: &'a str,
    pub y_desc: &'a str,
    /// Nothing drawable: write "no data" in the plotting area.
    pub empty: bool,
    /// Width of the y label area; `None` fits the y tick labels. Stacked panels pass the
    /// same width so their plotting areas line up.
    pub y_label_px: Option<u32>,
}

const MARGIN: u32 = 8;
const MARGIN_RIGHT: u32 = 22;
const LEGEND_ROW_PX: u32 = 20;
const SWATCH_PX: i32 = 24;

/// Draws the panel's title, legend and axes on `area`, then `plot`'s data; returns the plot's box.
pub(crate) fn draw_panel<DB, F>(
    area: &DrawingArea<DB, Shift>,
    panel: Panel<'_>,
    plot: F,
) -> Result<super::PlotBox, ChartError>
where
    DB: DrawingBackend,
    F: FnOnce(&mut Chart<'_, DB>) -> Result<(), ChartError>,
{
    let y_label_px = panel
        .y_label_px
        .unwrap_or_else(|| y_label_area_px(&panel.y));
    // Without an x description (a panel stacked above another) only tick labels need room.
    let x_label_px = if panel.x_desc.is_empty() {
        style::TICK_PX + 12.0
    } else {
        style::TICK_PX + style::AXIS_LABEL_PX + 20.0
    };
    let mut rest = title_strip(area, panel.title, panel.title_px)?;
    if !panel.legend.is_empty() {
        let left = (MARGIN + y_label_px) as i32;
        let rows = legend_rows(&rest, &panel.legend, left)?;
        let h = LEGEND_ROW_PX * rows.len() as u32 + 4;
        let (top, below) = rest.split_vertically(h);
        draw_legend(&top, &panel.legend, &rows)?;
        rest = below;
    }
    let mut chart = ChartBuilder::on(&rest)
        .margin(MARGIN)
        .margin_right(MARGIN_RIGHT)
        .x_label_area_size(x_label_px as u32)
        .y_label_area_size(y_label_px)
        .build_cartesian_2d(panel.x, panel.y)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_desc)
        .y_desc(panel.y_desc)
        .axis_desc_style(font(style::AXIS_LABEL_PX))
        .label_style(font(style::TICK_PX))
        .bold_line_style(style::GRID_BOLD)
        .light_line_style(style::GRID_LIGHT)
        .axis_style(style::INK)
        .draw()?;
    if panel.empty {
        no_data(&chart.plotting_area().strip_coord_spec())?;
    }
    plot(&mut chart)?;
    Ok(super::plot_box(chart.plotting_area()))
}

/// Writes "no data" in the middle of `area`.
pub(crate) fn no_data<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> Result<(), ChartError> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        "no data",
        (w as i32 / 2, h as i32 / 2),
        font(style::AXIS_LABEL_PX)
            .color(&style::GYRO_COLORS[7])
            .pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}

/// Writes `title` in a strip at the top of `area` and returns the area below it (`area`
/// itself for an empty title).
pub(crate) fn title_strip<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    px: f64,
) -> Result<DrawingArea<DB, Shift>, ChartError> {
    if title.is_empty() {
        return Ok(area.clone());
    }
    let (top, below) = area.split_vertically((px * 1.6).round() as u32);
    draw_title(&top, title, px)?;
    Ok(below)
}

/// Writes `title` centred in `area` (a strip above a panel).
fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    px: f64,
) -> Result<(), ChartError> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, h as i32 / 2 + 2),
        font(title_px(title, px, w)).pos(Pos::new(HPos::Center, VPos::Center)),
    ))?;
    Ok(())
}

/// Average advance of a sans-serif character, in em (a conservative estimate: the page has
/// no text metrics in the worker).
const EM_PER_CHAR: f64 = 0.56;

/// Smallest title text, px: below this a title is left to overflow rather than be unreadable.
const MIN_TITLE_PX: f64 = 10.0;

/// `px`, or less, down to [`MIN_TITLE_PX`], so that `title` fits in `width` pixels with a
/// margin on each side: a long title on a phone-width chart shrinks instead of being cut.
pub(crate) fn title_px(title: &str, px: f64, width: u32) -> f64 {
    let room = f64::from(width) - 8.0;
    let needed = EM_PER_CHAR * title.chars().count() as f64;
    if needed * px <= room {
        px
    } else {
        (room / needed).max(MIN_TITLE_PX)
    }
}

/// Width of the y label area: the widest tick label plus the rotated axis description.
pub(crate) fn y_label_area_px(y: &Axis) -> u32 {
    let widest = [y.lo, y.hi]
        .into_iter()
        .chain(plotters::coord::ranged1d::Ranged::key_points(y, 100usize))
        .map(|v| y.label(v).chars().count())
        .max()
        .unwrap_or(1);
    (widest as f64 * 0.6 * style::TICK_PX + style::AXIS_LABEL_PX + 22.0).round() as u32
}

/// Places legend entries in rows that fit the area's width, starting at `left` pixels.
/// Returns, for each row, the entries' x positions and indices.
fn legend_rows<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Curve],
    left: i32,
) -> Result<Vec<Vec<LegendItem>>, ChartError> {
    let (w, _) = area.dim_in_pixel();
    let right = w as i32 - MARGIN_RIGHT as i32;
    let style = font(style::LEGEND_PX);
    let text_px = |t: &str| area.estimate_text_size(t, &style).map(|(tw, _)| tw as i32);
    let mut rows: Vec<Vec<LegendItem>> = vec![Vec::new()];
    let mut x = left;
    for (i, e) in entries.iter().enumerate() {
        let width = SWATCH_PX + 6 + text_px(&e.label)?;
        let row_is_empty = rows.last().is_none_or(|r| r.is_empty());
        if x + width > right && !row_is_empty {
            rows.push(Vec::new());
            x = left;
        }
        // A label wider than the chart is broken at spaces into rows of its own.
        let room = right - x - SWATCH_PX - 6;
        let mut lines = vec![String::new()];
        for word in e.label.split(' ') {
            let last = lines.last_mut().expect("one line");
            let joined = if last.is_empty() {
                word.to_string()
            } else {
                format!("{last} {word}")
            };
            if text_px(&joined)? > room && !last.is_empty() {
                lines.push(word.to_string());
            } else {
                *last = joined;
            }
        }
        let wrapped = lines.len() > 1;
        for (k, text) in lines.into_iter().enumerate() {
            if k > 0 {
                rows.push(Vec::new());
            }
            if let Some(row) = rows.last_mut() {
                row.push(LegendItem {
                    x,
                    entry: i,
                    text,
                    swatch: k == 0,
                });
            }
        }
        if wrapped {
            rows.push(Vec::new());
            x = left;
        } else {
            x += width + 18;
        }
    }
    rows.retain(|r| !r.is_empty());
    Ok(rows)
}

/// One piece of a legend row: an entry's swatch and label, or a further line of its label.
struct LegendItem {
    x: i32,
    entry: usize,
    text: String,
    swatch: bool,
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[&Curve],
    rows: &[Vec<LegendItem>],
) -> Result<(), ChartError> {
    for (r, row) in rows.iter().enumerate() {
        let y = LEGEND_ROW_PX as i32 * r as i32 + LEGEND_ROW_PX as i32 / 2 + 2;
        for item in row {
            if item.swatch {
                draw_swatch(area, (item.x, y), entries[item.entry])?;
            }
            area.draw(&Text::new(
                item.text.clone(),
                (item.x + SWATCH_PX + 6, y),
                font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
            ))?;
        }
    }
    Ok(())
}

/// A legend swatch drawn with rectangles (never polylines, so data paths stay countable).
fn draw_swatch<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    (x, y): (i32, i32),
    e: &Curve,
) -> Result<(), ChartError> {
    let look = style::look(e.role);
    let half = (look.width as i32 + 1) / 2;
    let fill = look.color.filled();
    let pieces: &[(i32, i32)] = if e.dots == Dots::Only {
        &[]
    } else if look.dashed {
        &[(0, 6), (9, 15), (18, 24)]
    } else {
        &[(0, SWATCH_PX)]
    };
    for &(a, b) in pieces {
        area.draw(&Rectangle::new(
            [(x + a, y - half), (x + b, y + half)],
            fill,
        ))?;
    }
    if e.dots != Dots::None {
        area.draw(&Circle::new((x + SWATCH_PX / 2, y), 3, fill))?;
    }
    Ok(())
}

/// The panel's axes.
pub(crate) fn axes<DB: DrawingBackend>(chart: &Chart<'_, DB>) -> (Axis, Axis) {
    let cs = chart.as_coord_spec();
    (cs.x_spec().clone(), cs.y_spec().clone())
}

/// Splits points into runs of consecutive points that both axes can show.
pub(crate) fn runs(points: &[(f64, f64)], x: &Axis, y: &Axis) -> Vec<Vec<(f64, f64)>> {
    let shown = |&(px, py): &(f64, f64)| x.scale.accepts(px) && y.scale.accepts(py);
    let ranges = valid_runs(points.len(), |k| shown(&points[k]));
    ranges.into_iter().map(|r| points[r].to_vec()).collect()
}

/// The maximal ranges of consecutive indices below `len` where `valid` holds.
pub(crate) fn valid_runs(len: usize, valid: impl Fn(usize) -> bool) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < len {
        let start = k;
        while k < len && valid(k) {
            k += 1;
        }
        if k > start {
            out.push(start..k);
        }
        k += 1;
    }
    out
}

/// Draws one polyline (solid or dashed per `look`); a run of one point is drawn as a dot.
pub(crate) fn draw_run<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    run: &[(f64, f64)],
    look: LineLook,
) -> Result<(), ChartError> {
    match run {
        [] => {}
        [p] => {
            chart.draw_series(std::iter::once(Circle::new(*p, 2, look.color.filled())))?;
        }
        _ if look.dashed => {
            chart.draw_series(DashedLineSeries::new(
                run.iter().copied(),
                7,
                5,
                look.stroke(),
            ))?;
        }
        _ => {
            chart.draw_series(LineSeries::new(run.iter().copied(), look.stroke()))?;
        }
    }
    Ok(())
}

/// Draws dots of `look`'s colour at every point.
pub(crate) fn draw_markers<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    points: &[(f64, f64)],
    look: LineLook,
) -> Result<(), ChartError> {
    chart.draw_series(
        points
            .iter()
            .map(|&p| Circle::new(p, 3, look.color.filled())),
    )?;
    Ok(())
}

/// Writes `text` at data point `at`, shifted by `offset` pixels, with the given anchor.
pub(crate) fn draw_note<DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    text: &str,
    at: (f64, f64),
    offset: (i32, i32),
    anchor: Pos,
    color: RGBColor,
) -> Result<(), ChartError> {
    if text.is_empty() {
        return Ok(());
    }
    let pa = chart.plotting_area();
    let (bx, by) = pa.get_base_pixel();
    let (px, py) = chart.backend_coord(&at);
    pa.strip_coord_spec().draw(&Text::new(
        text.to_string(),
        (px - bx + offset.0, py - by + offset.1),
        font(style::NOTE_PX).color(&color).pos(anchor),
    ))?;
    Ok(())
}

/// Indices of `items` sorted by drawing order of their roles (stable).
pub(crate) fn draw_order<T>(items: &[T], role: impl Fn(&T) -> Role) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..items.len()).collect();
    idx.sort_by_key(|&i| style::z_order(role(&items[i])));
    idx
}

/// The part of the straight line through `a` and `b` (in axis fractions) inside the unit
/// square, as values; `None` if it misses the plotting area.
pub(crate) fn clip_line(
    x: &Axis,
    y: &Axis,
    a: (f64, f64),
    b: (f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (ax, ay) = (x.fraction(a.0), y.fraction(a.1));
    let (bx, by) = (x.fraction(b.0), y.fraction(b.1));
    let (dx, dy) = (bx - ax, by - ay);
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for (p, d) in [(ax, dx), (ay, dy)] {
        if d.abs() < 1e-15 {
            if !(0.0..=1.0).contains(&p) {
                return None;
            }
        } else {
            let (u, v) = ((0.0 - p) / d, (1.0 - p) / d);
            t0 = t0.max(u.min(v));
            t1 = t1.min(u.max(v));
        }
    }
    if !(t0.is_finite() && t1.is_finite()) || t0 >= t1 {
        return None;
    }
    let at = |t: f64| (x.at_fraction(ax + t * dx), y.at_fraction(ay + t * dy));
    Some((at(t0), at(t1)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::render;

    /// The start chart's title on a phone (352 px): drawn smaller so its estimated width fits,
    /// where at the full title size it ran past both edges; a short title keeps its size.
    #[test]
    fn a_long_title_shrinks_to_the_chart_width() {
        let title = "Drift reduction factor against the number of gyros";
        let full = style::TITLE_PX;
        assert!(EM_PER_CHAR * title.chars().count() as f64 * full > 344.0);
        let px = title_px(title, full, 352);
        assert!(px < full && px >= MIN_TITLE_PX);
        assert!(EM_PER_CHAR * title.chars().count() as f64 * px <= 344.0 + 1e-9);
        assert_eq!(title_px("Allan deviation", full, 352), full);
        let size = |t: &str| -> f64 {
            let svg = render((352, 40), |a| draw_title(a, t, full)).unwrap();
            svg.split("font-size=\"")
                .nth(1)
                .and_then(|s| s.split('"').next())
                .and_then(|s| s.trim_end_matches("px").parse().ok())
                .expect("a font size in the SVG")
        };
        // The SVG's size is the font's, a fixed multiple of px.
        let ratio = size(title) / size("Allan deviation");
        assert!((ratio - px / full).abs() < 0.02, "{ratio} vs {}", px / full);
    }
}
