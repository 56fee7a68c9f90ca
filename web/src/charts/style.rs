//! Palette, line looks and fonts shared by every chart.
//!
//! Single gyros are drawn thin in muted colours, so that the combined signals stand out: the
//! virtual gyro (Kalman filter) in strong red, the optimal linear combination in dark blue,
//! the plain mean in dark green, and theory as a dashed black line. Generic series (curves
//! for several ρ, entries of P and K) use a strong colour-blind-safe categorical palette
//! (Okabe–Ito).
//!
//! Font sizes are CSS pixels and chosen for a 900×420 canvas seen on a laptop or a projector.

use plotters::style::{FontDesc, FontFamily, FontStyle, RGBColor, ShapeStyle, TextStyle, BLACK};
use serde::{Deserialize, Serialize};

/// What a series is, which fixes its colour and line look; in JSON `{"gyro": 0}`, `"kalman"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// One component gyro of the array, numbered from 0 (colours cycle after 8).
    Gyro(usize),
    /// The virtual gyro: the Kalman filter's combined output.
    Kalman,
    /// The optimal linear combination (weights Q_b⁻¹1 / 1ᵀQ_b⁻¹1).
    Optimal,
    /// The plain mean of the gyros.
    Mean,
    /// A theoretical curve (drawn dashed black).
    Theory,
    /// A generic series, numbered from 0 (strong categorical colours, cycle after 8).
    Series(usize),
    /// A guide or reference line (thin, dashed, grey).
    Guide,
}

/// How a series' line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LineLook {
    /// Stroke colour.
    pub color: RGBColor,
    /// Stroke width in pixels.
    pub width: u32,
    /// Dashed instead of solid.
    pub dashed: bool,
}

/// Muted colours for single gyros.
pub const GYRO_COLORS: [RGBColor; 8] = [
    RGBColor(0x6F, 0x94, 0xBF), // steel blue
    RGBColor(0xD0, 0x9A, 0x5E), // tan
    RGBColor(0x7F, 0xB0, 0x7F), // sage
    RGBColor(0xA5, 0x8C, 0xC4), // lavender
    RGBColor(0xC4, 0x86, 0x86), // dusty rose
    RGBColor(0x6F, 0xB5, 0xB5), // muted teal
    RGBColor(0xB5, 0xB0, 0x6A), // olive
    RGBColor(0x9A, 0x9A, 0x9A), // grey
];

/// Strong categorical colours (Okabe–Ito without yellow, plus brown and grey).
pub const SERIES_COLORS: [RGBColor; 8] = [
    RGBColor(0x00, 0x72, 0xB2), // blue
    RGBColor(0xD5, 0x5E, 0x00), // vermillion
    RGBColor(0x00, 0x9E, 0x73), // bluish green
    RGBColor(0xCC, 0x79, 0xA7), // reddish purple
    RGBColor(0xE6, 0x9F, 0x00), // orange
    RGBColor(0x56, 0xB4, 0xE9), // sky blue
    RGBColor(0x8C, 0x56, 0x4B), // brown
    RGBColor(0x5F, 0x5F, 0x5F), // dark grey
];

/// The virtual gyro (Kalman), the same in every chart.
pub const KALMAN_COLOR: RGBColor = RGBColor(0xD6, 0x27, 0x28);
/// The optimal linear combination.
pub const OPTIMAL_COLOR: RGBColor = RGBColor(0x08, 0x45, 0x94);
/// The mean of the gyros.
pub const MEAN_COLOR: RGBColor = RGBColor(0x00, 0x6D, 0x2C);
/// Theory curves.
pub const THEORY_COLOR: RGBColor = BLACK;
/// Guide and reference lines.
pub const GUIDE_COLOR: RGBColor = RGBColor(0x55, 0x55, 0x55);

/// Major grid lines.
pub const GRID_BOLD: RGBColor = RGBColor(0xD9, 0xD9, 0xD9);
/// Minor grid lines (log axes).
pub const GRID_LIGHT: RGBColor = RGBColor(0xF0, 0xF0, 0xF0);
/// Axes, tick labels and annotations.
pub const INK: RGBColor = RGBColor(0x22, 0x22, 0x22);

/// Opacity of confidence bands.
pub const BAND_OPACITY: f64 = 0.18;

/// Font family: the browser's (or SVG viewer's) default sans-serif.
pub const FONT_FAMILY: &str = "sans-serif";
/// Chart title size (px).
pub const TITLE_PX: f64 = 18.0;
/// Axis description size (px); at least 14 on the page.
pub const AXIS_LABEL_PX: f64 = 16.0;
/// Tick label size (px); at least 12 on the page.
pub const TICK_PX: f64 = 13.0;
/// Legend text size (px).
pub const LEGEND_PX: f64 = 13.0;
/// Annotation size (px): guide-line labels, read-out levels, bandwidth.
pub const NOTE_PX: f64 = 13.0;

/// The line look of a role.
pub fn look(role: Role) -> LineLook {
    look_and_order(role).0
}

/// Drawing order of roles: lower first, so the combined signals end up on top.
pub(crate) fn z_order(role: Role) -> u8 {
    look_and_order(role).1
}

fn look_and_order(role: Role) -> (LineLook, u8) {
    let (color, width, dashed, z) = match role {
        Role::Gyro(i) => (GYRO_COLORS[i % GYRO_COLORS.len()], 1, false, 0),
        Role::Series(i) => (SERIES_COLORS[i % SERIES_COLORS.len()], 2, false, 1),
        Role::Mean => (MEAN_COLOR, 2, false, 2),
        Role::Optimal => (OPTIMAL_COLOR, 2, false, 3),
        Role::Kalman => (KALMAN_COLOR, 2, false, 4),
        Role::Theory => (THEORY_COLOR, 2, true, 5),
        Role::Guide => (GUIDE_COLOR, 1, true, 6),
    };
    let look = LineLook {
        color,
        width,
        dashed,
    };
    (look, z)
}

impl LineLook {
    /// The stroke style of this look.
    pub fn stroke(&self) -> ShapeStyle {
        ShapeStyle {
            color: self.color.into(),
            filled: false,
            stroke_width: self.width,
        }
    }
}

/// A text style of the chart family at `px` pixels in the ink colour.
pub fn font(px: f64) -> TextStyle<'static> {
    TextStyle::from(FontDesc::new(
        FontFamily::Name(FONT_FAMILY),
        px,
        FontStyle::Normal,
    ))
    .color(&INK)
}
