//! Noise density √PSD against frequency, log–log (paper, Figure 12), with optional
//! horizontal read-out levels (e.g. the white-noise level of each signal).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, LegendEntry, Panel};
use super::style::{self, LineLook, Role};
use super::{check_same_len, ChartError};
use serde::{Deserialize, Serialize};

/// One noise-density curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PsdCurve {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// What the curve is, which fixes its colour and line.
    pub role: Role,
    /// Frequencies in Hz (a DC bin at 0 Hz is skipped on the log axis).
    pub freq_hz: Vec<f64>,
    /// √PSD (one-sided) at each frequency, in the chart's unit.
    pub density: Vec<f64>,
}

/// A horizontal dashed read-out line with a label at its right end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Level {
    /// Height of the line, in the chart's unit.
    pub value: f64,
    /// Text written at the line's right end.
    pub label: String,
    /// Colour of the line and label (the role's colour; dashed in any case).
    pub role: Role,
}

/// Everything the noise-density chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PsdChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// Unit of the density, shown in the y label, e.g. "°/s/√Hz".
    pub unit: String,
    /// The curves, drawn in this order.
    pub curves: Vec<PsdCurve>,
    /// Read-out levels.
    #[serde(default)]
    pub levels: Vec<Level>,
}

/// Draws the noise-density chart.
///
/// Points with a non-positive or non-finite frequency or density are skipped (a line breaks
/// there); levels that are not positive and finite are skipped. With no drawable curve point
/// the frame and "no data" are drawn.
///
/// # Errors
/// [`ChartError::InvalidInput`] if a curve's `freq_hz` and `density` differ in length;
/// [`ChartError::Backend`] if drawing fails.
pub fn draw_psd<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &PsdChart,
) -> Result<(), ChartError> {
    for c in &chart.curves {
        check_same_len(
            "noise-density curve",
            &c.label,
            c.freq_hz.len(),
            c.density.len(),
        )?;
    }
    let order = frame::draw_order(&chart.curves, |c| c.role);
    let (mut xb, mut yb) = (Bounds::new(Scale::Log), Bounds::new(Scale::Log));
    let mut legend = Vec::new();
    for &i in &order {
        let c = &chart.curves[i];
        let mut any = false;
        for (&f, &d) in c.freq_hz.iter().zip(&c.density) {
            if Scale::Log.accepts(f) && Scale::Log.accepts(d) {
                any = true;
                xb.add(f);
                yb.add(d);
            }
        }
        if any && !c.label.is_empty() {
            legend.push(LegendEntry::new(&c.label, style::look(c.role)));
        }
    }
    let empty = xb.get().is_none();
    chart.levels.iter().for_each(|l| yb.add(l.value));
    let panel = Panel {
        title: chart.title.clone(),
        title_px: style::TITLE_PX,
        legend,
        x: Axis::fit(&xb, 10),
        y: Axis::fit(&yb, 7),
        x_desc: "frequency (Hz)".into(),
        y_desc: format!("noise density ({})", chart.unit),
        empty,
        y_label_px: None,
    };
    frame::draw_panel(area, panel, |ctx| {
        let (x, y) = frame::axes(ctx);
        for &i in &order {
            let c = &chart.curves[i];
            let pts = c.freq_hz.iter().copied().zip(c.density.iter().copied());
            for run in frame::runs(pts, &x, &y) {
                frame::draw_run(ctx, &run, style::look(c.role))?;
            }
        }
        for l in chart.levels.iter().filter(|l| y.shows(l.value)) {
            let look = LineLook {
                width: 1,
                dashed: true,
                ..style::look(l.role)
            };
            frame::draw_run(ctx, &[(x.lo(), l.value), (x.hi(), l.value)], look)?;
            let anchor = Pos::new(HPos::Right, VPos::Bottom);
            frame::draw_note(
                ctx,
                &l.label,
                (x.hi(), l.value),
                (-6, -3),
                anchor,
                look.color,
            )?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{
        assert_texts, count, count_long, render, render_ok, write_preview,
    };

    /// A white level plus a 1/f rise: density(f) = w·√(1 + (f_c/f)²).
    fn curve(w: f64, fc: f64) -> (Vec<f64>, Vec<f64>) {
        let f: Vec<f64> = (0..=500).map(|k| f64::from(k) * 0.2).collect();
        let d = f
            .iter()
            .map(|&f| w * (1.0 + (fc / f).powi(2)).sqrt())
            .collect();
        (f, d)
    }

    fn psd_curve(label: &str, role: Role, freq_hz: &[f64], density: &[f64]) -> PsdCurve {
        PsdCurve {
            label: label.into(),
            role,
            freq_hz: freq_hz.to_vec(),
            density: density.to_vec(),
        }
    }

    fn level(value: f64, label: &str, role: Role) -> Level {
        Level {
            value,
            label: label.into(),
            role,
        }
    }

    #[test]
    fn draws_curves_levels_and_labels() {
        let (f, g) = curve(0.040, 0.5);
        let (_, v) = curve(0.009, 0.2);
        let chart = PsdChart {
            title: "Noise density".into(),
            unit: "°/s/√Hz".into(),
            curves: vec![
                psd_curve("virtual gyro (Kalman)", Role::Kalman, &f, &v),
                psd_curve("gyro 1", Role::Gyro(0), &f, &g),
            ],
            levels: vec![
                level(0.040, "0.040 °/s/√Hz", Role::Gyro(0)),
                level(0.009, "0.009 °/s/√Hz", Role::Kalman),
            ],
        };
        let svg = render_ok(|a| draw_psd(a, &chart));
        write_preview("psd", &svg);
        assert_texts(
            &svg,
            &[
                "Noise density",
                "frequency (Hz)",
                "noise density (°/s/√Hz)",
                "gyro 1",
                "virtual gyro (Kalman)",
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
    fn edge_cases() {
        let empty = PsdChart {
            title: String::new(),
            unit: "°/s/√Hz".into(),
            curves: Vec::new(),
            levels: Vec::new(),
        };
        assert_texts(&render_ok(|a| draw_psd(a, &empty)), &["no data"]);
        let f = [0.0, 1.0, 2.0];
        let d = [1.0, 1.0, 1.0];
        let flat = PsdChart {
            curves: vec![psd_curve("flat", Role::Mean, &f, &d)],
            ..empty.clone()
        };
        let svg = render_ok(|a| draw_psd(a, &flat));
        assert_eq!(count(&svg, "polyline", style::MEAN_COLOR), 1);
        let negative = PsdChart {
            levels: vec![level(-1.0, "neg", Role::Theory)],
            ..empty.clone()
        };
        render_ok(|a| draw_psd(a, &negative));
        let bad = PsdChart {
            curves: vec![psd_curve("flat", Role::Mean, &f[..2], &d)],
            ..empty
        };
        let err = render((900, 420), |a| draw_psd(a, &bad));
        assert!(matches!(err, Err(ChartError::InvalidInput(_))));
    }
}
