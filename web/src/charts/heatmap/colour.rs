//! The heatmap's colours: the diverging scale and the text colour that reads on a cell.

use plotters::style::{RGBColor, WHITE};

use crate::charts::style;

/// Colours of the diverging scale at −1, −0.5, 0, 0.5, 1 (ColorBrewer RdBu).
const SCALE: [(f64, (u8, u8, u8)); 5] = [
    (-1.0, (0x21, 0x66, 0xAC)),
    (-0.5, (0x92, 0xC5, 0xDE)),
    (0.0, (0xF7, 0xF7, 0xF7)),
    (0.5, (0xF4, 0xA5, 0x82)),
    (1.0, (0xB2, 0x18, 0x2B)),
];

/// Fill of a cell whose value is not finite.
pub(super) const MISSING: RGBColor = RGBColor(0xBB, 0xBB, 0xBB);

/// Colour of `v` on the diverging scale; values outside [−1, 1] take the end colours.
pub fn diverging_color(v: f64) -> RGBColor {
    if !v.is_finite() {
        return MISSING;
    }
    let v = v.clamp(-1.0, 1.0);
    let k = SCALE
        .windows(2)
        .position(|w| v <= w[1].0)
        .unwrap_or(SCALE.len() - 2);
    let ((a, ca), (b, cb)) = (SCALE[k], SCALE[k + 1]);
    let t = (v - a) / (b - a);
    let mix = |x: u8, y: u8| (f64::from(x) + t * (f64::from(y) - f64::from(x))).round() as u8;
    RGBColor(mix(ca.0, cb.0), mix(ca.1, cb.1), mix(ca.2, cb.2))
}

/// White or dark text, whichever contrasts more with `bg` (WCAG relative luminance).
pub(super) fn text_color(bg: RGBColor) -> RGBColor {
    let lin = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let l = 0.2126 * lin(bg.0) + 0.7152 * lin(bg.1) + 0.0722 * lin(bg.2);
    // Contrast with white (1.05 / (l + 0.05)) beats contrast with black above l ≈ 0.18.
    if l < 0.18 {
        WHITE
    } else {
        style::INK
    }
}
