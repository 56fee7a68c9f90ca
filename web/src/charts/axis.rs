//! One coordinate type for every chart axis: linear or logarithmic, with its own tick
//! positions and tick labels, chosen at run time.
//!
//! Ticks on a linear axis are multiples of 1, 2 or 5 × 10ᵏ. Ticks on a log axis are the
//! decades (thinned when there are many), or 1-2-5 values when the range spans less than
//! two decades; the other integer multiples of each decade are minor grid lines. Labels are
//! plain decimals between 10⁻³ and 10⁵ and powers of ten (`10⁻⁶`, `2×10⁻⁶`) outside.

use std::ops::Range;

use plotters::coord::ranged1d::{KeyPointHint, NoDefaultFormatting, Ranged, ValueFormatter};

/// Linear or logarithmic axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Scale {
    Linear,
    Log,
}

impl Scale {
    /// Whether a value can be placed on an axis of this scale.
    pub(crate) fn accepts(self, v: f64) -> bool {
        v.is_finite() && (self == Scale::Linear || v > 0.0)
    }
}

/// Running minimum and maximum of the values an axis must show.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    scale: Scale,
    lo: f64,
    hi: f64,
}

impl Bounds {
    pub(crate) fn new(scale: Scale) -> Self {
        Bounds {
            scale,
            lo: f64::INFINITY,
            hi: f64::NEG_INFINITY,
        }
    }

    /// Takes `v` into account if the scale accepts it.
    pub(crate) fn add(&mut self, v: f64) {
        if self.scale.accepts(v) {
            self.lo = self.lo.min(v);
            self.hi = self.hi.max(v);
        }
    }

    /// The accepted extremes, if any value was accepted.
    pub(crate) fn get(&self) -> Option<(f64, f64)> {
        (self.lo <= self.hi).then_some((self.lo, self.hi))
    }
}

/// An axis: its range, scale, major ("bold") and minor ("light") ticks.
#[derive(Debug, Clone)]
pub(crate) struct Axis {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) scale: Scale,
    bold: Vec<f64>,
    light: Vec<f64>,
    /// Linear axes: the major tick step, which fixes the decimals of the labels.
    step: f64,
}

impl Axis {
    /// An axis covering `bounds` (padded), or a unit range when there is nothing to show.
    /// `max_ticks` bounds the number of labelled ticks of a linear axis.
    pub(crate) fn fit(bounds: &Bounds, max_ticks: usize) -> Axis {
        match (bounds.scale, bounds.get()) {
            (Scale::Linear, Some((lo, hi))) => {
                let (lo, hi) = pad_linear(lo, hi);
                Axis::linear(lo, hi, max_ticks, 0.0)
            }
            (Scale::Linear, None) => Axis::linear(0.0, 1.0, max_ticks, 0.0),
            (Scale::Log, Some((lo, hi))) => {
                let (lo, hi) = pad_log(lo, hi);
                Axis::log(lo, hi)
            }
            (Scale::Log, None) => Axis::log(1.0, 10.0),
        }
    }

    /// A linear axis from `lo` to `hi` (`lo < hi`, both finite) whose tick step is at least
    /// `min_step` (use 1 for counts).
    pub(crate) fn linear(lo: f64, hi: f64, max_ticks: usize, min_step: f64) -> Axis {
        let step = nice_step((hi - lo) / max_ticks.max(1) as f64).max(min_step);
        let first = (lo / step).ceil() as i64;
        let last = (hi / step).floor() as i64;
        let bold = (first..=last).map(|k| k as f64 * step).collect();
        Axis {
            lo,
            hi,
            scale: Scale::Linear,
            bold,
            light: Vec::new(),
            step,
        }
    }

    /// A logarithmic axis from `lo` to `hi` (`0 < lo < hi`, both finite).
    pub(crate) fn log(lo: f64, hi: f64) -> Axis {
        let (bold, light) = log_ticks(lo, hi);
        Axis {
            lo,
            hi,
            scale: Scale::Log,
            bold,
            light,
            step: 0.0,
        }
    }

    /// Position of `v` along the axis: 0 at `lo`, 1 at `hi` (log-linear on a log axis).
    pub(crate) fn fraction(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
            Scale::Log => (v / self.lo).ln() / (self.hi / self.lo).ln(),
        }
    }

    /// The value at position `f` (inverse of [`Axis::fraction`]).
    pub(crate) fn at_fraction(&self, f: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.lo + f * (self.hi - self.lo),
            Scale::Log => self.lo * (self.hi / self.lo).powf(f),
        }
    }

    /// Whether `v` can be drawn on this axis and lies within its range.
    pub(crate) fn shows(&self, v: f64) -> bool {
        self.scale.accepts(v) && v >= self.lo && v <= self.hi
    }

    /// The labelled tick values.
    #[cfg(test)]
    pub(crate) fn ticks(&self) -> &[f64] {
        &self.bold
    }

    /// The label of tick value `v`.
    pub(crate) fn label(&self, v: f64) -> String {
        match self.scale {
            Scale::Linear => format_linear(v, self.step, self.lo.abs().max(self.hi.abs())),
            Scale::Log => format_log(v),
        }
    }
}

impl Ranged for Axis {
    type FormatOption = NoDefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let px = f64::from(limit.0) + self.fraction(*value) * f64::from(limit.1 - limit.0);
        // `as` saturates; the clamp keeps wild values from overflowing later pixel arithmetic.
        px.round().clamp(-1.0e6, 1.0e6) as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

impl ValueFormatter<f64> for Axis {
    fn format_ext(&self, value: &f64) -> String {
        self.label(*value)
    }
}

/// The smallest 1, 2 or 5 × 10ᵏ that is at least `raw` (`raw > 0`).
pub(crate) fn nice_step(raw: f64) -> f64 {
    if !(raw > 0.0 && raw.is_finite()) {
        return 1.0;
    }
    one_two_five_at_or_above(raw, 1e-9)
}

/// Pads a linear range by 5 % on each side. A range narrower than a millionth of its values
/// (one value, or a converged quantity whose last digits wobble with rounding) gets ±5 % of
/// the value, or ±1 around zero, so rounding noise is not blown up to fill the plot.
pub(crate) fn pad_linear(lo: f64, hi: f64) -> (f64, f64) {
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    if span <= scale * 1e-6 {
        let half = if scale > 0.0 { 0.05 * scale } else { 1.0 };
        (lo - half, hi + half)
    } else {
        (lo - 0.05 * span, hi + 0.05 * span)
    }
}

/// Widens a positive range to the neighbouring 1, 2 or 5 × 10ᵏ values; a single value gets
/// the values on either side.
pub(crate) fn pad_log(lo: f64, hi: f64) -> (f64, f64) {
    let mut a = one_two_five_at_or_below(lo);
    let mut b = one_two_five_at_or_above(hi, 1e-12);
    if a >= b {
        a = one_two_five_at_or_below(lo * 0.999);
        b = one_two_five_at_or_above(hi * 1.001, 1e-12);
    }
    (a, b)
}

fn one_two_five_at_or_below(v: f64) -> f64 {
    let decade = 10f64.powf(v.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&c| c <= v * (1.0 + 1e-12))
        .unwrap_or(decade)
}

/// The smallest 1, 2 or 5 × 10ᵏ at least `v` (`v > 0`), within a relative `tolerance`.
fn one_two_five_at_or_above(v: f64, tolerance: f64) -> f64 {
    let decade = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * decade)
        .find(|&c| c >= v * (1.0 - tolerance))
        .unwrap_or(10.0 * decade)
}

/// Major and minor ticks of a log axis on `[lo, hi]`.
fn log_ticks(lo: f64, hi: f64) -> (Vec<f64>, Vec<f64>) {
    let inside = |v: &f64| *v >= lo * (1.0 - 1e-9) && *v <= hi * (1.0 + 1e-9);
    let e0 = lo.log10().floor() as i32;
    let e1 = hi.log10().ceil() as i32;
    let with_multiples = |ms: &[f64]| -> Vec<f64> {
        (e0..=e1)
            .flat_map(|e| ms.iter().map(move |m| m * 10f64.powi(e)))
            .filter(inside)
            .collect()
    };
    let decades = with_multiples(&[1.0]);
    let every_integer = || with_multiples(&[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0]);
    let one_two_five = with_multiples(&[1.0, 2.0, 5.0]);
    let bold = match decades.len() {
        4.. => decades
            .iter()
            .copied()
            .step_by(decades.len().div_ceil(8))
            .collect(),
        _ if one_two_five.len() >= 2 => one_two_five,
        _ => every_integer(),
    };
    let light = if decades.len() <= 7 {
        every_integer()
    } else {
        decades
    };
    let light = light
        .into_iter()
        .filter(|v| !bold.iter().any(|b| (b / v - 1.0).abs() < 1e-9))
        .collect();
    (bold, light)
}

/// Writes an exponent in superscript digits.
fn superscript(e: i32) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let digits = e.unsigned_abs().to_string();
    let digits = digits.bytes().map(|b| DIGITS[usize::from(b - b'0')]);
    (e < 0).then_some('⁻').into_iter().chain(digits).collect()
}

/// Replaces the ASCII hyphen of a formatted number by a typographic minus sign.
pub(crate) fn typographic_minus(s: String) -> String {
    s.replace('-', "−")
}

/// Decimals needed to write multiples of `step` exactly (for 1, 2, 5 × 10ᵏ steps).
fn decimals_for(step: f64) -> usize {
    if step >= 1.0 {
        0
    } else {
        (-step.log10() - 1e-9).ceil().max(0.0) as usize
    }
}

/// Label of a linear tick `v`, given the tick step and the largest magnitude on the axis.
fn format_linear(v: f64, step: f64, magnitude: f64) -> String {
    if v.abs() < step * 1e-6 {
        return "0".to_string();
    }
    if (1e-3..1e5).contains(&magnitude) {
        return typographic_minus(format!("{:.*}", decimals_for(step), v));
    }
    let e = magnitude.log10().floor() as i32;
    let scale = 10f64.powi(e);
    let mantissa = format!("{:.*}", decimals_for(step / scale), v / scale);
    typographic_minus(format!("{mantissa}×10{}", superscript(e)))
}

/// Label of a log tick `v` (a 1…9 multiple of a power of ten).
fn format_log(v: f64) -> String {
    let e = v.log10().floor() as i32;
    let m = (v / 10f64.powi(e)).round();
    if (-3..=4).contains(&e) {
        format!("{:.*}", e.min(0).unsigned_abs() as usize, v)
    } else if m == 1.0 {
        format!("10{}", superscript(e))
    } else {
        format!("{m}×10{}", superscript(e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(0.9), 1.0);
        assert_eq!(nice_step(1.0), 1.0);
        assert_eq!(nice_step(1.1), 2.0);
        assert_eq!(nice_step(3.0), 5.0);
        assert_eq!(nice_step(7.0), 10.0);
        assert!((nice_step(0.013) - 0.02).abs() < 1e-15);
    }

    #[test]
    fn linear_ticks_lie_inside_and_are_few() {
        for &(lo, hi) in &[(0.0, 1.0), (-3.2, 7.9), (1e-7, 3e-6), (1234.0, 1250.0)] {
            let a = Axis::linear(lo, hi, 7, 0.0);
            assert!(!a.ticks().is_empty() && a.ticks().len() <= 8, "{lo}..{hi}");
            assert!(a.ticks().iter().all(|&t| t >= lo && t <= hi));
        }
    }

    #[test]
    fn linear_labels() {
        let a = Axis::linear(-1.0, 1.0, 4, 0.0);
        let labels: Vec<String> = a.ticks().iter().map(|&t| a.label(t)).collect();
        assert_eq!(labels, ["−1.0", "−0.5", "0", "0.5", "1.0"]);
        let p = Axis::linear(0.0, 3e-6, 6, 0.0);
        assert_eq!(p.label(1e-6), "1.0×10⁻⁶");
        let n = Axis::linear(0.5, 16.5, 10, 1.0);
        assert_eq!(n.label(4.0), "4");
    }

    #[test]
    fn log_ticks_are_decades_or_one_two_five() {
        let a = Axis::log(0.01, 1000.0);
        assert_eq!(a.ticks().len(), 6);
        let labels: Vec<String> = a.ticks().iter().map(|&t| a.label(t)).collect();
        assert_eq!(labels, ["0.01", "0.1", "1", "10", "100", "1000"]);
        let narrow = Axis::log(2.0, 20.0);
        let labels: Vec<String> = narrow.ticks().iter().map(|&t| narrow.label(t)).collect();
        assert_eq!(labels, ["2", "5", "10", "20"]);
        let tiny = Axis::log(1e-8, 1e-5);
        let labels: Vec<String> = tiny.ticks().iter().map(|&t| tiny.label(t)).collect();
        assert_eq!(labels, ["10⁻⁸", "10⁻⁷", "10⁻⁶", "10⁻⁵"]);
        assert_eq!(format_log(2e-6), "2×10⁻⁶");
        let wide = Axis::log(1e-10, 1e10);
        assert!(wide.ticks().len() <= 8);
    }

    #[test]
    fn padding_handles_single_values() {
        assert_eq!(pad_linear(0.0, 0.0), (-1.0, 1.0));
        let (lo, hi) = pad_linear(2.0, 2.0);
        assert!(lo < 2.0 && hi > 2.0);
        let (lo, hi) = pad_log(1.0, 1.0);
        assert!(lo < 1.0 && hi > 1.0);
        assert_eq!(pad_log(0.3, 40.0), (0.2, 50.0));
    }

    #[test]
    fn bounds_skip_what_the_scale_rejects() {
        let mut b = Bounds::new(Scale::Log);
        for v in [f64::NAN, -1.0, 0.0, 3.0, f64::INFINITY, 0.5] {
            b.add(v);
        }
        assert_eq!(b.get(), Some((0.5, 3.0)));
        let mut b = Bounds::new(Scale::Linear);
        b.add(f64::NAN);
        assert_eq!(b.get(), None);
    }

    #[test]
    fn map_is_monotone_on_both_scales() {
        for a in [Axis::linear(-2.0, 5.0, 7, 0.0), Axis::log(0.1, 100.0)] {
            assert_eq!(a.map(&a.lo, (0, 500)), 0);
            assert_eq!(a.map(&a.hi, (0, 500)), 500);
            assert_eq!(a.map(&a.at_fraction(0.5), (0, 500)), 250);
        }
    }
}
