//! Drawing an [`XyChart`]: its shared x axis, each panel's y axis and legend, the layout of
//! the panels, and their bands, curves and marks.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::*;
use crate::charts::axis::{Axis, Bounds, Scale};
use crate::charts::frame::{self, Chart};
use crate::charts::style::{self, LineLook};
use crate::charts::timeseries::{decimate_minmax, envelope_runs};
use crate::charts::{ChartError, PlotBox};

/// Share of the height the first of stacked panels takes.
const FIRST_SHARE: f64 = 0.6;

/// Narrowest drawing area, px, whose panels are drawn side by side when asked to be.
const SIDE_BY_SIDE_MIN_PX: u32 = 600;

/// Checks that two slices that pair up point by point have the same length.
fn check_same_len(what: &str, label: &str, a: usize, b: usize) -> Result<(), ChartError> {
    if a == b {
        Ok(())
    } else {
        Err(ChartError::InvalidInput(format!(
            "{what} \"{label}\": {a} x values but {b} y values (they must pair up)"
        )))
    }
}

/// Checks that every curve's abscissae, values and band pair up, and that a step is usable.
fn check(chart: &XyChart) -> Result<(), ChartError> {
    for c in chart.panels.iter().flat_map(|p| &p.curves) {
        match &c.x {
            Abscissa::Values(x) => check_same_len("curve", &c.label, x.len(), c.y.len())?,
            Abscissa::Steps { first, step } => {
                if !(*step > 0.0 && step.is_finite() && first.is_finite()) {
                    return Err(ChartError::InvalidInput(format!(
                        "curve \"{}\": first x = {first}, step = {step} (the step must be \
                         positive, both finite)",
                        c.label
                    )));
                }
            }
        }
        if let Some((lo, hi)) = c.band() {
            check_same_len("band (lo)", &c.label, c.y.len(), lo.len())?;
            check_same_len("band (hi)", &c.label, c.y.len(), hi.len())?;
        }
    }
    Ok(())
}

/// The shared x axis: over every panel's drawable points and slope guides.
fn x_axis(chart: &XyChart, max_ticks: usize) -> Axis {
    let scale = chart.x.scale();
    let mut xb = Bounds::new(scale);
    for p in &chart.panels {
        let ys = p.y.scale();
        for c in &p.curves {
            match c.x {
                // A time series spans its record, gaps included.
                Abscissa::Steps { .. } if c.valid(scale, ys).next().is_some() => {
                    xb.add(c.x_at(0));
                    xb.add(c.x_at(c.y.len() - 1));
                }
                Abscissa::Steps { .. } => {}
                Abscissa::Values(_) => c.valid(scale, ys).for_each(|(_, x, _)| xb.add(x)),
            }
        }
        // A guide's point, not a level's or a marker's.
        for m in p
            .marks
            .iter()
            .filter(|m| matches!(m.line, Line::Slope(s) if s != 0.0))
        {
            if ys.accepts(m.y) {
                xb.add(m.x);
            }
        }
    }
    let steps_only = chart
        .panels
        .iter()
        .flat_map(|p| &p.curves)
        .all(|c| matches!(c.x, Abscissa::Steps { .. }));
    match (chart.x.kind, xb.get()) {
        (AxisKind::Count, Some((lo, hi))) => Axis::linear(lo - 0.5, hi + 0.5, 16, 1.0),
        (AxisKind::Count, None) => Axis::linear(0.5, 10.5, 16, 1.0),
        // A record's time axis ends at its first and last samples.
        (AxisKind::Linear, Some((lo, hi))) if steps_only && hi > lo => {
            Axis::linear(lo, hi, max_ticks, 0.0)
        }
        _ => Axis::fit(&xb, max_ticks),
    }
}

/// A panel's y axis, legend and whether it has nothing to draw.
fn y_axis(p: &Panel, x: Scale, max_ticks: usize) -> (Axis, Vec<&Curve>, bool) {
    let ys = p.y.scale();
    let mut yb = Bounds::new(ys);
    let mut legend = Vec::new();
    let mut empty = true;
    for &i in &frame::draw_order(&p.curves, |c| c.role) {
        let c = &p.curves[i];
        let mut any = false;
        for (_, _, y) in c.valid(x, ys) {
            any = true;
            yb.add(y);
        }
        if let Some((lo, hi)) = c.band() {
            for k in (0..c.y.len()).filter(|&k| x.accepts(c.x_at(k))) {
                yb.add(lo[k]);
                yb.add(hi[k]);
            }
        }
        empty &= !any;
        if any && !c.label.is_empty() {
            legend.push(c);
        }
    }
    for m in p.marks.iter().filter(|m| m.line != Line::Vertical) {
        if x.accepts(m.x) {
            yb.add(m.y);
        }
    }
    if !empty {
        p.y.include.iter().for_each(|&v| yb.add(v));
    }
    (Axis::fit(&yb, max_ticks), legend, empty)
}

/// Draws the chart.
///
/// Points that an axis cannot show (non-finite, or ≤ 0 on a log axis) are skipped and a line
/// breaks there; a band is drawn where x, lo and hi are all valid; marks that cannot be
/// placed are skipped. A panel with no drawable curve point draws its frame and "no data"
/// (marks alone do not count as data).
///
/// # Errors
/// [`ChartError::InvalidInput`] if a curve's abscissae, values and band differ in length, or
/// its step is not positive and finite; [`ChartError::Backend`] if drawing fails.
pub fn draw_xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &XyChart,
) -> Result<Vec<PlotBox>, ChartError> {
    check(chart)?;
    let n = chart.panels.len();
    let (width, height) = area.dim_in_pixel();
    // Panels side by side need the width of two plots; on a phone they are stacked.
    let side = chart.layout == Layout::SideBySide && n > 1 && width >= SIDE_BY_SIDE_MIN_PX;
    let x = x_axis(chart, if side { 6 } else { 10 });
    // About one y tick per 65 px of the chart's height, so a short plot's labels do not touch.
    let most = (height / 65).clamp(3, 7) as usize;
    let y_ticks = |i: usize| match (side, n, i) {
        (true, _, _) | (false, 1, _) => most.min(6 + usize::from(!side)),
        (false, _, 0) => most.min(6),
        _ => most.min(4),
    };
    let axes: Vec<_> = (chart.panels.iter().enumerate())
        .map(|(i, p)| y_axis(p, x.scale, y_ticks(i)))
        .collect();
    let areas = if side {
        frame::title_strip(area, &chart.title, style::TITLE_PX)?.split_evenly((1, n))
    } else if n > 1 {
        // Panels meant to stand side by side each carry a legend: they share the height.
        let share = match chart.layout {
            Layout::SideBySide => 1.0 / n as f64,
            Layout::Stacked => FIRST_SHARE,
        };
        let h = (f64::from(height) * share).round() as u32;
        let (top, rest) = area.split_vertically(h);
        std::iter::once(top)
            .chain(rest.split_evenly((n - 1, 1)))
            .collect()
    } else {
        vec![area.clone()]
    };
    // Stacked panels share the width of the y label area, so their plots line up.
    let shared_y_px = (!side && n > 1).then(|| {
        axes.iter()
            .map(|(y, ..)| frame::y_label_area_px(y))
            .max()
            .unwrap_or(0)
    });
    let mut boxes = Vec::with_capacity(n);
    for (i, ((p, (y, legend, empty)), a)) in chart.panels.iter().zip(axes).zip(&areas).enumerate() {
        let first = !side && i == 0;
        let panel = frame::Panel {
            title: if first { &chart.title } else { &p.title },
            title_px: if side {
                style::AXIS_LABEL_PX
            } else {
                style::TITLE_PX
            },
            legend: if chart.layout == Layout::SideBySide || i == 0 {
                legend
            } else {
                Vec::new()
            },
            x: x.clone(),
            y,
            x_desc: if side || i + 1 == n {
                &chart.x.label
            } else {
                ""
            },
            y_desc: &p.y.label,
            empty,
            y_label_px: shared_y_px,
        };
        boxes.push(frame::draw_panel(a, panel, |ctx| draw_data(ctx, p))?);
    }
    Ok(boxes)
}

/// Bands, curves and marks of one panel.
fn draw_data<DB: DrawingBackend>(ctx: &mut Chart<'_, DB>, p: &Panel) -> Result<(), ChartError> {
    let (x, y) = frame::axes(ctx);
    let order = frame::draw_order(&p.curves, |c| c.role);
    for &i in &order {
        draw_band(ctx, &p.curves[i], &x, &y)?;
    }
    let width = ctx.plotting_area().dim_in_pixel().0 as usize;
    let longest = p.curves.iter().map(|c| c.y.len()).max().unwrap_or(0);
    for &i in &order {
        let c = &p.curves[i];
        let look = c.look();
        match c.x {
            Abscissa::Steps { first, step } => {
                // In u64: width·len passes a 32-bit usize (wasm32) for long series.
                let columns = (width as u64 * c.y.len() as u64)
                    .div_ceil(longest.max(1) as u64)
                    .max(1) as usize;
                let bins = decimate_minmax(&c.y, columns);
                for run in envelope_runs(&bins, |k| first + k * step) {
                    frame::draw_run(ctx, &run, look)?;
                }
            }
            Abscissa::Values(ref xs) => {
                let pts: Vec<_> = xs.iter().copied().zip(c.y.iter().copied()).collect();
                for run in frame::runs(&pts, &x, &y) {
                    if c.dots != Dots::Only {
                        frame::draw_run(ctx, &run, look)?;
                    }
                    if c.dots != Dots::None {
                        frame::draw_markers(ctx, &run, style::look(c.role))?;
                    }
                }
            }
        }
    }
    let mut verticals = 0;
    for m in &p.marks {
        draw_mark(ctx, m, &x, &y, &mut verticals)?;
    }
    Ok(())
}

/// The band as translucent polygons, one per run of valid points.
fn draw_band<DB: DrawingBackend>(
    ctx: &mut Chart<'_, DB>,
    c: &Curve,
    x: &Axis,
    y: &Axis,
) -> Result<(), ChartError> {
    let Some((lo, hi)) = c.band() else {
        return Ok(());
    };
    let (xs, ys) = (x.scale, y.scale);
    let valid = |k: usize| xs.accepts(c.x_at(k)) && ys.accepts(lo[k]) && ys.accepts(hi[k]);
    let fill = style::look(c.role).color.mix(style::BAND_OPACITY).filled();
    for run in frame::valid_runs(c.y.len(), valid) {
        let upper = run.clone().map(|j| (c.x_at(j), hi[j]));
        let lower = run.rev().map(|j| (c.x_at(j), lo[j]));
        let outline: Vec<(f64, f64)> = upper.chain(lower).collect();
        ctx.draw_series(std::iter::once(Polygon::new(outline, fill)))?;
    }
    Ok(())
}

fn draw_mark<DB: DrawingBackend>(
    ctx: &mut Chart<'_, DB>,
    m: &Mark,
    x: &Axis,
    y: &Axis,
    verticals: &mut i32,
) -> Result<(), ChartError> {
    let look = LineLook {
        width: 1,
        dashed: !m.solid,
        ..style::look(m.role)
    };
    let slope = match m.line {
        Line::Vertical if x.shows(m.x) => {
            frame::draw_run(ctx, &[(m.x, y.lo), (m.x, y.hi)], look)?;
            let (dx, h) = if x.fraction(m.x) > 0.7 {
                (-8, HPos::Right)
            } else {
                (6, HPos::Left)
            };
            let dy = 8 + 18 * *verticals;
            *verticals += 1;
            let anchor = Pos::new(h, VPos::Top);
            return frame::draw_note(ctx, &m.label, (m.x, m.y), (dx, dy), anchor, look.color);
        }
        Line::Slope(s) if x.scale.accepts(m.x) && y.scale.accepts(m.y) && s.is_finite() => s,
        _ => return Ok(()),
    };
    let point = |t: f64| (t, m.y * (t / m.x).powf(slope));
    let Some((a, b)) = frame::clip_line(x, y, point(x.lo), point(x.hi)) else {
        return Ok(());
    };
    frame::draw_run(ctx, &[a, b], look)?;
    let (at, offset, h) = match slope {
        s if s < 0.0 => (m.x, (8, -6), HPos::Left),
        s if s > 0.0 => (m.x, (-8, -6), HPos::Right),
        _ if x.fraction(m.x) > 0.5 => (x.hi, (-6, -3), HPos::Right),
        _ => (x.lo, (6, -3), HPos::Left),
    };
    let anchor = Pos::new(h, VPos::Bottom);
    frame::draw_note(ctx, &m.label, (at, m.y), offset, anchor, look.color)
}
