//! A fit's residuals in standard errors against τ: (σ̂² − σ²_model)/sd at each Allan point,
//! on a log τ axis and a linear σ axis, with the ±2 lines a good fit stays mostly inside.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, LegendEntry, Panel};
use super::style::{self, LineLook, Role};
use super::{check_same_len, ChartError};
use serde::{Deserialize, Serialize};

/// Where most residuals of a model that fits lie: within ± this many standard errors.
pub const BAND_SIGMA: f64 = 2.0;

/// Everything the residual chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResidualChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// Legend text of the residuals.
    pub label: String,
    /// Which output they are of (its colour).
    pub role: Role,
    /// τ of each residual, s.
    pub tau_s: Vec<f64>,
    /// Residual at each τ, in standard errors.
    pub residual_sigma: Vec<f64>,
}

/// Draws the residuals as dots joined by a thin line, with dashed lines at ±[`BAND_SIGMA`]
/// and a solid one at 0. The σ axis spans at least ±3, so the ±2 lines are always in view.
///
/// Points with τ ≤ 0 or non-finite values are skipped; with none left the frame and "no
/// data" are drawn.
///
/// # Errors
/// [`ChartError::InvalidInput`] if `tau_s` and `residual_sigma` differ in length;
/// [`ChartError::Backend`] if drawing fails.
pub fn draw_residuals<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &ResidualChart,
) -> Result<(), ChartError> {
    check_same_len(
        "residuals",
        &chart.label,
        chart.tau_s.len(),
        chart.residual_sigma.len(),
    )?;
    let (mut xb, mut yb) = (Bounds::new(Scale::Log), Bounds::new(Scale::Linear));
    let points: Vec<(f64, f64)> = chart
        .tau_s
        .iter()
        .zip(&chart.residual_sigma)
        .filter(|(t, r)| Scale::Log.accepts(**t) && r.is_finite())
        .map(|(&t, &r)| (t, r))
        .collect();
    for &(t, r) in &points {
        xb.add(t);
        yb.add(r);
    }
    let empty = points.is_empty();
    yb.add(-(BAND_SIGMA + 1.0));
    yb.add(BAND_SIGMA + 1.0);
    let look = style::look(chart.role);
    let mut legend = Vec::new();
    if !empty && !chart.label.is_empty() {
        legend.push(LegendEntry {
            marker: true,
            ..LegendEntry::new(&chart.label, look)
        });
    }
    let panel = Panel {
        title: chart.title.clone(),
        title_px: style::TITLE_PX,
        legend,
        x: Axis::fit(&xb, 10),
        y: Axis::fit(&yb, 7),
        x_desc: "τ (s)".into(),
        y_desc: "residual (standard errors)".into(),
        empty,
        y_label_px: None,
    };
    frame::draw_panel(area, panel, |ctx| {
        let (x, _) = frame::axes(ctx);
        let grey = RGBColor(0x55, 0x55, 0x55);
        let guide = |dashed| LineLook {
            color: grey,
            width: 1,
            dashed,
        };
        frame::draw_run(ctx, &[(x.lo(), 0.0), (x.hi(), 0.0)], guide(false))?;
        for level in [BAND_SIGMA, -BAND_SIGMA] {
            frame::draw_run(ctx, &[(x.lo(), level), (x.hi(), level)], guide(true))?;
            let text = if level > 0.0 { "+2" } else { "−2" };
            let anchor = Pos::new(HPos::Right, VPos::Bottom);
            frame::draw_note(ctx, text, (x.hi(), level), (-6, -3), anchor, grey)?;
        }
        let thin = LineLook { width: 1, ..look };
        frame::draw_run(ctx, &points, thin)?;
        frame::draw_markers(ctx, &points, look)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{assert_texts, count, render, render_ok, write_preview};

    fn chart(role: Role, tau_s: &[f64], residual_sigma: &[f64]) -> ResidualChart {
        ResidualChart {
            title: String::new(),
            label: "x".into(),
            role,
            tau_s: tau_s.to_vec(),
            residual_sigma: residual_sigma.to_vec(),
        }
    }

    #[test]
    fn draws_the_residuals_and_the_two_sigma_lines() {
        let tau: Vec<f64> = (0..12).map(|k| 0.01 * 2f64.powi(k)).collect();
        let r: Vec<f64> = (0..12).map(|k| f64::from(k % 5) - 2.0 + 0.3).collect();
        let chart = ResidualChart {
            title: "gyro_1: residuals".into(),
            label: "gyro_1".into(),
            ..chart(Role::Gyro(0), &tau, &r)
        };
        let svg = render_ok(|a| draw_residuals(a, &chart));
        write_preview("residuals", &svg);
        assert_texts(
            &svg,
            &[
                "gyro_1: residuals",
                "τ (s)",
                "residual (standard errors)",
                "+2",
                "−2",
            ],
        );
        // One dot per point (and one in the legend).
        assert_eq!(count(&svg, "circle", style::GYRO_COLORS[0]), 13);
    }

    #[test]
    fn edge_cases() {
        let empty = chart(Role::Mean, &[], &[]);
        assert_texts(&render_ok(|a| draw_residuals(a, &empty)), &["no data"]);
        let tau = [0.0, 1.0, 2.0];
        let r = [1.0, f64::NAN, 50.0];
        let svg = render_ok(|a| draw_residuals(a, &chart(Role::Mean, &tau, &r)));
        // τ = 0 and NaN are skipped: two dots, and the legend's.
        assert_eq!(count(&svg, "circle", style::MEAN_COLOR), 3);
        let bad = render((900, 420), |a| {
            draw_residuals(a, &chart(Role::Mean, &tau[..2], &r))
        });
        assert!(matches!(bad, Err(ChartError::InvalidInput(_))));
    }
}
