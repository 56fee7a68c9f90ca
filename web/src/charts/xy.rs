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

use serde::{Deserialize, Serialize};

use super::axis::Scale;
use super::style::{self, LineLook, Role};

mod draw;
pub use draw::draw_xy;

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
    /// A dot at each point, without a line.
    Only,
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
    /// How many samples `y` is the min/max envelope of (`None`: `y` are the samples).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub envelope_of: Option<usize>,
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
            envelope_of: None,
        }
    }

    /// The curve, its values the envelope of `samples` samples where they are fewer.
    pub fn enveloping(self, samples: usize) -> Self {
        Curve {
            envelope_of: (samples > self.y.len()).then_some(samples),
            ..self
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

#[cfg(test)]
mod tests;
