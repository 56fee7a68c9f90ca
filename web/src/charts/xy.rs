//! The x–y chart every line figure of the paper is drawn with: curves against a shared
//! abscissa in one or more panels, each axis linear, logarithmic or a count, with optional
//! confidence bands, dots, and marks (slope guides, horizontal levels, vertical markers).
//! A figure is only the data its view builds: Allan deviation (Figures 9, 13), noise density
//! (12), frequency response with its phase below (11), P and K side by side (2), RF against
//! N (4), rates against time (5) and a fit's residuals.
//!
//! Curves sampled at a regular step ([`Abscissa::Steps`], a time series) are decimated to the
//! plot's pixel columns: each column shows the minimum and the maximum of its samples
//! ([`decimate_minmax`]), so the drawing cost is O(pixels) whatever the length, and no spike
//! is lost.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, Chart};
use super::style::{self, LineLook, Role};
use super::timeseries::{decimate_minmax, envelope_runs};
use super::ChartError;

/// How an axis places its values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AxisKind {
    /// Linear.
    Linear,
    /// Logarithmic: values ≤ 0 are skipped.
    Log,
    /// Whole numbers (a count such as N), ticks at least 1 apart, the range ± ½ beyond.
    Count,
}

/// An axis: its kind, its label (with the unit) and its CSV column name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AxisSpec {
    /// How values are placed.
    pub kind: AxisKind,
    /// The axis label, e.g. "τ (s)".
    pub label: String,
    /// The column name of these values in the chart's CSV, e.g. "tau_s".
    pub column: String,
    /// Values the range spans whenever the panel has data (0 for RF, ±3 for residuals).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub include: Vec<f64>,
}

impl AxisSpec {
    /// An axis of `kind` labelled `label`, written as column `column`.
    pub fn new(kind: AxisKind, label: &str, column: &str) -> Self {
        AxisSpec {
            kind,
            label: label.into(),
            column: column.into(),
            include: Vec::new(),
        }
    }

    /// The same axis, its range spanning `values` too.
    pub fn including(self, values: &[f64]) -> Self {
        AxisSpec {
            include: values.to_vec(),
            ..self
        }
    }

    fn scale(&self) -> Scale {
        match self.kind {
            AxisKind::Log => Scale::Log,
            AxisKind::Linear | AxisKind::Count => Scale::Linear,
        }
    }
}

/// A curve's abscissae.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Abscissa {
    /// One x per value.
    Values(Vec<f64>),
    /// Value `k` at `first + k·step` (a time series: drawn decimated).
    Steps {
        /// x of the first value.
        first: f64,
        /// Spacing, positive.
        step: f64,
    },
}

/// Dots at a curve's points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dots {
    /// A line only.
    #[default]
    None,
    /// A dot at each point on the line.
    OnLine,
    /// A dot at each point, joined by a thin line.
    OnThinLine,
}

/// One curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Curve {
    /// Legend text and CSV column (empty: no legend entry).
    pub label: String,
    /// What the curve is, which fixes its colour and line.
    pub role: Role,
    /// The abscissae.
    pub x: Abscissa,
    /// The values, in the unit of the panel's y axis.
    pub y: Vec<f64>,
    /// Lower confidence limit at each point (empty: no band), drawn with `hi` as a
    /// translucent area.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lo: Vec<f64>,
    /// Upper confidence limit at each point.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub hi: Vec<f64>,
    /// Number of terms behind each value (for the CSV; not drawn).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub n: Vec<usize>,
    /// Dots at the points.
    #[serde(default)]
    pub dots: Dots,
}

impl Curve {
    /// A curve through the points (`x[k]`, `y[k]`).
    pub fn new(label: impl Into<String>, role: Role, x: Vec<f64>, y: Vec<f64>) -> Self {
        Curve {
            label: label.into(),
            role,
            x: Abscissa::Values(x),
            y,
            lo: Vec::new(),
            hi: Vec::new(),
            n: Vec::new(),
            dots: Dots::None,
        }
    }

    /// A time series: value `k` of `y` at `first + k·step`.
    pub fn steps(label: impl Into<String>, role: Role, first: f64, step: f64, y: Vec<f64>) -> Self {
        Curve {
            x: Abscissa::Steps { first, step },
            ..Curve::new(label, role, Vec::new(), y)
        }
    }

    /// x of value `k`.
    pub fn x_at(&self, k: usize) -> f64 {
        match &self.x {
            Abscissa::Values(x) => x[k],
            Abscissa::Steps { first, step } => first + k as f64 * step,
        }
    }

    /// Every value's x.
    pub fn xs(&self) -> Vec<f64> {
        (0..self.y.len()).map(|k| self.x_at(k)).collect()
    }

    fn band(&self) -> Option<(&[f64], &[f64])> {
        (!self.lo.is_empty()).then_some((&self.lo, &self.hi))
    }

    fn look(&self) -> LineLook {
        let look = style::look(self.role);
        match self.dots {
            Dots::OnThinLine => LineLook { width: 1, ..look },
            _ => look,
        }
    }

    /// The points both scales accept.
    fn valid(&self, x: Scale, y: Scale) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        (0..self.y.len())
            .map(|k| (k, self.x_at(k), self.y[k]))
            .filter(move |&(_, a, b)| x.accepts(a) && y.accepts(b))
    }
}

/// Which way a mark's line runs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Line {
    /// Straight, of log–log slope `s` (0: horizontal on any axis).
    Slope(f64),
    /// Vertical, over the plot's height.
    Vertical,
}

/// A thin dashed line over the data through (`x`, `y`): a slope guide labelled at that point
/// (−½ for angle random walk, +½ for rate random walk), a level labelled above the end of
/// the line nearer `x`, or a vertical marker labelled beside it below `y` (a bandwidth).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mark {
    /// Which way the line runs.
    pub line: Line,
    /// x of the point.
    pub x: f64,
    /// y of the point.
    pub y: f64,
    /// The label (empty: none).
    pub label: String,
    /// The colour ([`Role::Guide`]: grey).
    pub role: Role,
    /// Solid instead of dashed.
    #[serde(default)]
    pub solid: bool,
}

impl Mark {
    /// A dashed mark.
    pub fn new(line: Line, x: f64, y: f64, label: impl Into<String>, role: Role) -> Self {
        Mark {
            line,
            x,
            y,
            label: label.into(),
            role,
            solid: false,
        }
    }
}

/// One panel: a y axis, its curves and marks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    /// Title above the panel (empty: none; a single panel takes the chart's).
    #[serde(default)]
    pub title: String,
    /// The y axis.
    pub y: AxisSpec,
    /// The curves, drawn in order of their roles.
    pub curves: Vec<Curve>,
    /// Lines over the data.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub marks: Vec<Mark>,
}

impl Panel {
    /// A panel of `curves` on `y`, untitled, without marks.
    pub fn new(y: AxisSpec, curves: Vec<Curve>) -> Self {
        Panel {
            title: String::new(),
            y,
            curves,
            marks: Vec::new(),
        }
    }
}

/// Where the panels of a chart go.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Layout {
    /// One above the other, the first taller, the x label under the last only.
    #[default]
    Stacked,
    /// Side by side, each with its own title and legend under the chart's title.
    SideBySide,
}

/// Everything an x–y chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct XyChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// The abscissa, shared by the panels.
    pub x: AxisSpec,
    /// The panels.
    pub panels: Vec<Panel>,
    /// Where the panels go.
    #[serde(default)]
    pub layout: Layout,
    /// The figure's caption, for the page's figcaption (empty: the page keeps its own).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
}

impl XyChart {
    /// A chart of one panel.
    pub fn single(
        title: &str,
        x: AxisSpec,
        y: AxisSpec,
        curves: Vec<Curve>,
        marks: Vec<Mark>,
    ) -> Self {
        XyChart {
            title: title.into(),
            x,
            panels: vec![Panel {
                marks,
                ..Panel::new(y, curves)
            }],
            layout: Layout::Stacked,
            caption: String::new(),
        }
    }
}

/// Share of the height the first of stacked panels takes.
const FIRST_SHARE: f64 = 0.6;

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
/// Narrowest drawing area, px, whose panels are drawn side by side when asked to be.
const SIDE_BY_SIDE_MIN_PX: u32 = 600;

/// its step is not positive and finite; [`ChartError::Backend`] if drawing fails.
pub fn draw_xy<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &XyChart,
) -> Result<(), ChartError> {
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
        frame::draw_panel(a, panel, |ctx| draw_data(ctx, p))?;
    }
    Ok(())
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
                    frame::draw_run(ctx, &run, look)?;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{
        assert_texts, count, count_long, gyro_like, render, render_ok, texts, write_preview,
    };

    fn log(label: &str) -> AxisSpec {
        AxisSpec::new(AxisKind::Log, label, "v")
    }

    fn lin(label: &str) -> AxisSpec {
        AxisSpec::new(AxisKind::Linear, label, "v")
    }

    /// ARW + RRW model curve σ(τ) = √(N²/τ + K²τ/3) in °/h, with ±20 % / ±25 % limits.
    fn model(label: &str, role: Role, n: f64, k: f64, band: bool) -> Curve {
        let tau: Vec<f64> = (0..40)
            .map(|i| 0.1 * 10f64.powf(f64::from(i) / 10.0))
            .collect();
        let adev: Vec<f64> = tau
            .iter()
            .map(|t| (n * n / t + k * k * t / 3.0).sqrt())
            .collect();
        Curve {
            lo: if band {
                adev.iter().map(|s| s * 0.8).collect()
            } else {
                Vec::new()
            },
            hi: if band {
                adev.iter().map(|s| s * 1.25).collect()
            } else {
                Vec::new()
            },
            ..Curve::new(label, role, tau, adev)
        }
    }

    fn allan(curves: Vec<Curve>, marks: Vec<Mark>) -> XyChart {
        XyChart::single(
            "Allan deviation",
            log("τ (s)"),
            log("Allan deviation (°/h)"),
            curves,
            marks,
        )
    }

    #[test]
    fn draws_curves_bands_guides_and_labels() {
        let chart = allan(
            vec![
                model("virtual gyro (Kalman)", Role::Kalman, 25.0, 4.0, true),
                model("gyro 1", Role::Gyro(0), 100.0, 20.0, true),
                model("theory", Role::Theory, 25.0, 4.0, false),
            ],
            vec![
                Mark::new(Line::Slope(-0.5), 1.0, 100.0, "−½ ARW", Role::Guide),
                Mark::new(Line::Slope(0.5), 3.0, 20.0, "+½ RRW", Role::Guide),
            ],
        );
        let svg = render_ok(|a| draw_xy(a, &chart));
        write_preview("allan", &svg);
        assert_texts(
            &svg,
            &[
                "Allan deviation",
                "τ (s)",
                "Allan deviation (°/h)",
                "gyro 1",
                "theory",
                "virtual gyro (Kalman)",
                "−½ ARW",
                "+½ RRW",
                "1",
                "10",
            ],
        );
        assert_eq!(count(&svg, "polyline", style::KALMAN_COLOR), 1);
        assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[0]), 1);
        assert_eq!(count(&svg, "polygon", style::KALMAN_COLOR), 1);
        assert_eq!(count(&svg, "polygon", style::GYRO_COLORS[0]), 1);
        assert!(
            count(&svg, "polyline", style::THEORY_COLOR) > 3,
            "theory is dashed"
        );
        assert!(
            count(&svg, "polyline", style::GUIDE_COLOR) > 4,
            "two dashed guides"
        );
    }

    #[test]
    fn skipped_points_and_bad_input() {
        let empty = allan(Vec::new(), Vec::new());
        assert_texts(&render_ok(|a| draw_xy(a, &empty)), &["no data"]);
        let tau = vec![0.0, -1.0, 1.0, 2.0, f64::NAN, 4.0];
        let s = vec![1.0, 1.0, 5.0, 0.0, 3.0, 5.0];
        let with = |c: Curve| allan(vec![c], Vec::new());
        let g = |tau: &[f64], s: &[f64]| Curve::new("g", Role::Gyro(2), tau.to_vec(), s.to_vec());
        let svg = render_ok(|a| draw_xy(a, &with(g(&tau, &s))));
        // Only (1, 5) and (4, 5) survive, separately: two dots, no polyline.
        assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[2]), 0);
        assert_eq!(count(&svg, "circle", style::GYRO_COLORS[2]), 2);
        render_ok(|a| draw_xy(a, &with(g(&tau[2..3], &s[2..3]))));
        let err = render((900, 420), |a| draw_xy(a, &with(g(&tau[..3], &s))));
        assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("\"g\"")));
        let short_band = Curve {
            lo: s[..5].to_vec(),
            hi: s.clone(),
            ..g(&tau, &s)
        };
        let err = render((900, 420), |a| draw_xy(a, &with(short_band)));
        assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("band (lo)")));
        let marks = vec![
            Mark::new(Line::Slope(-0.5), -1.0, 3.0, "a", Role::Guide),
            Mark::new(Line::Slope(0.5), 1.0, f64::NAN, "b", Role::Guide),
            Mark::new(Line::Slope(0.0), 1.0, -1.0, "neg", Role::Theory),
        ];
        let svg = render_ok(|a| draw_xy(a, &allan(Vec::new(), marks)));
        assert_texts(&svg, &["no data"]);
        assert!(
            !texts(&svg).iter().any(|t| t == "neg"),
            "a level a log axis cannot show"
        );
        let bad_step = Curve::steps("t", Role::Gyro(0), 0.0, 0.0, vec![1.0; 5]);
        let chart = XyChart::single("", lin("t"), lin("y"), vec![bad_step], Vec::new());
        let err = render((900, 420), |a| draw_xy(a, &chart));
        assert!(matches!(err, Err(ChartError::InvalidInput(_))));
    }

    /// A white level plus a 1/f rise: density(f) = w·√(1 + (f_c/f)²), from a DC bin.
    fn density(label: &str, role: Role, w: f64, fc: f64) -> Curve {
        let f: Vec<f64> = (0..=500).map(|k| f64::from(k) * 0.2).collect();
        let d = f
            .iter()
            .map(|&f| w * (1.0 + (fc / f).powi(2)).sqrt())
            .collect();
        Curve::new(label, role, f, d)
    }

    #[test]
    fn draws_levels_labelled_at_their_ends() {
        let chart = XyChart::single(
            "Noise density",
            log("frequency (Hz)"),
            log("noise density (°/s/√Hz)"),
            vec![
                density("virtual gyro (Kalman)", Role::Kalman, 0.009, 0.2),
                density("gyro 1", Role::Gyro(0), 0.040, 0.5),
            ],
            vec![
                Mark::new(
                    Line::Slope(0.0),
                    100.0,
                    0.040,
                    "0.040 °/s/√Hz",
                    Role::Gyro(0),
                ),
                Mark::new(
                    Line::Slope(0.0),
                    100.0,
                    0.009,
                    "0.009 °/s/√Hz",
                    Role::Kalman,
                ),
            ],
        );
        let svg = render_ok(|a| draw_xy(a, &chart));
        write_preview("psd", &svg);
        assert_texts(
            &svg,
            &[
                "Noise density",
                "frequency (Hz)",
                "0.040 °/s/√Hz",
                "0.009 °/s/√Hz",
            ],
        );
        // One curve each (the DC bin is skipped, not a break), plus the dashes of the levels.
        assert_eq!(count_long(&svg, style::KALMAN_COLOR, 3), 1);
        assert_eq!(count_long(&svg, style::GYRO_COLORS[0], 3), 1);
        assert!(count(&svg, "polyline", style::KALMAN_COLOR) > 5);
        assert!(count(&svg, "polyline", style::GYRO_COLORS[0]) > 5);
    }

    #[test]
    fn a_time_series_is_decimated_to_one_path_per_series() {
        let g1 = gyro_like(100_000, 1, 0.05, 0.002);
        let g2 = gyro_like(100_000, 2, 0.05, 0.002);
        let kf: Vec<f64> = g1
            .iter()
            .zip(&g2)
            .map(|(a, b)| 0.5 * (a + b) * 0.3)
            .collect();
        let s = |label: &str, role, y: &[f64]| Curve::steps(label, role, 0.0, 0.01, y.to_vec());
        let curves = vec![
            s("virtual gyro (Kalman)", Role::Kalman, &kf),
            s("gyro 1", Role::Gyro(0), &g1),
            s("gyro 2", Role::Gyro(1), &g2),
        ];
        let chart = XyChart::single(
            "Combined output",
            lin("time (s)"),
            lin("rate (°/s)"),
            curves,
            Vec::new(),
        );
        let svg = render_ok(|a| draw_xy(a, &chart));
        write_preview("timeseries", &svg);
        assert_texts(
            &svg,
            &[
                "Combined output",
                "rate (°/s)",
                "time (s)",
                "gyro 2",
                "0",
                "900",
            ],
        );
        assert_eq!(count(&svg, "polyline", style::KALMAN_COLOR), 1);
        assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[0]), 1);
        assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[1]), 1);
        // Decimated: at most two points per pixel column.
        let longest = svg
            .split("<polyline")
            .skip(1)
            .map(|p| p.split("points=\"").nth(1).unwrap_or("").split(' ').count())
            .max()
            .unwrap_or(0);
        assert!(longest <= 2 * 900 + 2, "{longest} points in one polyline");
        // The time axis ends at the last sample, 999.99 s: no padded tick beyond.
        assert!(
            !texts(&svg).iter().any(|t| t == "1100" || t == "−100"),
            "{:?}",
            texts(&svg)
        );
        let mixed = vec![1.0, f64::NAN, f64::INFINITY, 2.0, 3.0];
        for y in [
            vec![f64::NAN; 10],
            vec![2.5],
            vec![1.0; 50],
            mixed.clone(),
            Vec::new(),
        ] {
            let c = vec![s("g", Role::Gyro(0), &y)];
            render_ok(|a| draw_xy(a, &XyChart::single("t", lin("t"), lin("y"), c, Vec::new())));
        }
        let c = vec![s("g", Role::Gyro(0), &mixed)];
        let svg =
            render_ok(|a| draw_xy(a, &XyChart::single("", lin("t"), lin("y"), c, Vec::new())));
        assert_eq!(
            count(&svg, "polyline", style::GYRO_COLORS[0]),
            1,
            "1.0 alone is a dot"
        );
    }

    fn side_by_side(p: Vec<Curve>, k: Vec<Curve>) -> XyChart {
        let panel = |title: &str, curves| Panel {
            title: title.into(),
            y: lin(title),
            curves,
            marks: Vec::new(),
        };
        XyChart {
            title: "Covariance and gain".into(),
            x: lin("time (s)"),
            panels: vec![panel("(a) P", p), panel("(b) K", k)],
            layout: Layout::SideBySide,
            caption: String::new(),
        }
    }

    #[test]
    fn panels_side_by_side_each_have_a_title_a_legend_and_no_data() {
        let t = |label: &str, i, y: Vec<f64>| Curve::steps(label, Role::Series(i), 0.01, 0.01, y);
        let rise: Vec<f64> = (0..100)
            .map(|k| 1e-3 * (1.0 + 0.02 * f64::from(k)))
            .collect();
        let fall: Vec<f64> = (0..100)
            .map(|k| 0.25 - 0.2 * (-f64::from(k) / 10.0).exp())
            .collect();
        let chart = side_by_side(
            vec![t("P(ω,ω)", 0, rise.clone()), t("P(b₁,b₁)", 1, rise)],
            vec![t("K(ω,1)", 0, fall.clone()), t("K(b₁,1)", 1, fall)],
        );
        let svg = render_ok(|a| draw_xy(a, &chart));
        write_preview("covtrace", &svg);
        assert_texts(
            &svg,
            &["Covariance and gain", "(a) P", "(b) K", "P(ω,ω)", "K(b₁,1)"],
        );
        assert_eq!(texts(&svg).iter().filter(|t| *t == "time (s)").count(), 2);
        assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[0]), 2);
        assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[1]), 2);
        let svg = render_ok(|a| draw_xy(a, &side_by_side(Vec::new(), Vec::new())));
        assert_eq!(texts(&svg).iter().filter(|t| *t == "no data").count(), 2);
    }

    /// On a phone's width panels meant to stand side by side are stacked, each with its own
    /// legend, and a legend label wider than the chart is broken into lines.
    #[test]
    fn a_narrow_chart_stacks_its_side_by_side_panels_and_wraps_long_labels() {
        let t = |label: &str, i, y: Vec<f64>| Curve::steps(label, Role::Series(i), 0.01, 0.01, y);
        let y: Vec<f64> = (0..50).map(f64::from).collect();
        let long = "mean of gyros (under virtual gyro (Kalman), within 3 %)";
        let chart = side_by_side(vec![t(long, 0, y.clone())], vec![t("K(ω,1)", 1, y.clone())]);
        let svg = crate::charts::testutil::render((340, 480), |a| draw_xy(a, &chart)).unwrap();
        let words = texts(&svg);
        assert!(words.iter().all(|w| w != long), "{words:?}");
        let pieces: Vec<_> = words
            .iter()
            .filter(|w| long.contains(w.as_str()) && w.len() > 3)
            .collect();
        assert!(pieces.len() >= 2, "{words:?}");
        assert_eq!(
            pieces
                .iter()
                .map(|w| w.as_str())
                .collect::<Vec<_>>()
                .join(" "),
            long
        );
        assert!(words.iter().any(|w| w == "K(ω,1)"), "{words:?}");
        let wide = crate::charts::testutil::render((960, 480), |a| draw_xy(a, &chart)).unwrap();
        assert!(
            texts(&wide).iter().any(|w| w == long),
            "one line where it fits"
        );
        // Stacked: the second panel's legend below the first panel; side by side, beside it.
        let y_of = |svg: &str, text: &str| -> f64 {
            let t = svg
                .split("<text")
                .find(|t| {
                    let inner = t.split_once('>').map(|(_, r)| r.split("</text>").next());
                    inner.flatten().map(str::trim) == Some(text)
                })
                .unwrap();
            t.split("y=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap()
                .parse()
                .unwrap()
        };
        let first = pieces[0].as_str();
        assert!(y_of(&svg, "K(ω,1)") - y_of(&svg, first) > 150.0);
        assert!((y_of(&wide, "K(ω,1)") - y_of(&wide, long)).abs() < 1.0);
    }

    /// Stacked panels: the legend and title over the first, the x label under the last only.
    #[test]
    fn stacked_panels_share_the_abscissa() {
        let f: Vec<f64> = (0..300)
            .map(|k| 0.1 * 10f64.powf(f64::from(k) / 100.0))
            .collect();
        let mag = f
            .iter()
            .map(|f| -10.0 * (1.0 + (f / 40.0f64).powi(2)).log10())
            .collect();
        let ph = f.iter().map(|f| -(f / 40.0).atan().to_degrees()).collect();
        let panel = |y, curve, marks| Panel {
            title: String::new(),
            y,
            curves: vec![curve],
            marks,
        };
        let marks = vec![Mark::new(
            Line::Vertical,
            40.0,
            -3.0,
            "at 40 Hz",
            Role::Kalman,
        )];
        let chart = XyChart {
            title: "Response".into(),
            x: log("frequency (Hz)"),
            panels: vec![
                panel(
                    lin("magnitude (dB)"),
                    Curve::new("G", Role::Kalman, f.clone(), mag),
                    marks,
                ),
                panel(
                    lin("phase (°)"),
                    Curve::new("G", Role::Kalman, f, ph),
                    Vec::new(),
                ),
            ],
            layout: Layout::Stacked,
            caption: String::new(),
        };
        let svg = render_ok(|a| draw_xy(a, &chart));
        write_preview("freqresp", &svg);
        let t = texts(&svg);
        for (text, n) in [
            ("frequency (Hz)", 1),
            ("G", 1),
            ("Response", 1),
            ("at 40 Hz", 1),
            ("phase (°)", 1),
        ] {
            assert_eq!(t.iter().filter(|s| *s == text).count(), n, "{text}: {t:?}");
        }
        assert_eq!(
            count_long(&svg, style::KALMAN_COLOR, 3),
            2,
            "magnitude and phase"
        );
        assert!(
            count(&svg, "polyline", style::KALMAN_COLOR) > 4,
            "dashed marker line"
        );
    }

    #[test]
    fn a_count_axis_has_whole_ticks_and_dots_at_every_point() {
        let curve = |i: usize, n: usize| Curve {
            dots: Dots::OnLine,
            ..Curve::new(
                format!("c{i}"),
                Role::Series(i),
                (1..=n).map(|n| n as f64).collect(),
                vec![1.5; n],
            )
        };
        let n = AxisSpec::new(AxisKind::Count, "N (count)", "N");
        let chart = XyChart::single(
            "RF",
            n,
            lin("RF (×)").including(&[0.0]),
            vec![curve(0, 10), curve(1, 4)],
            Vec::new(),
        );
        let svg = render_ok(|a| draw_xy(a, &chart));
        write_preview("theory", &svg);
        for (i, n) in [(0, 10), (1, 4)] {
            let color = style::SERIES_COLORS[i];
            assert_eq!(count(&svg, "polyline", color), 1, "curve {i}");
            assert_eq!(
                count(&svg, "circle", color),
                n + 1,
                "dots of curve {i} + legend"
            );
        }
        let t = texts(&svg);
        assert!(
            t.iter().any(|s| s == "0") && t.iter().any(|s| s == "10"),
            "{t:?}"
        );
        assert!(
            !t.iter()
                .any(|s| s.contains('.') && s.parse::<f64>().is_ok_and(|v| v > 1.9)),
            "{t:?}"
        );
    }
}
