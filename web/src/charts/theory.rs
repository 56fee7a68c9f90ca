//! Drift reduction factor RF against the number of gyros N for several constant correlation
//! factors ρ (paper, Figure 4, eq. 27: RF = √(N / (1 + (N−1)ρ))). Each curve may stop early,
//! where the correlation matrix stops being positive definite (N < 1 + 1/|ρ| for ρ < 0).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{typographic_minus, Axis, Bounds, Scale};
use super::frame::{self, LegendEntry, Panel};
use super::style::{self, Role};
use super::{check_same_len, ChartError};
use serde::{Deserialize, Serialize};

/// RF at integer N for one ρ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RfCurve {
    /// The constant correlation factor; the legend reads "ρ = −0.1".
    pub rho: f64,
    /// Numbers of gyros.
    pub n: Vec<usize>,
    /// Drift reduction factor at each N.
    pub rf: Vec<f64>,
}

/// Everything the RF chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TheoryChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// One curve per ρ.
    pub curves: Vec<RfCurve>,
}

/// Draws RF against N, one line with a dot at each integer N per ρ (colours
/// `Role::Series(i)` for the i-th curve).
///
/// Non-finite RF values are skipped (the line breaks there). With no drawable point the frame
/// and "no data" are drawn.
///
/// # Errors
/// [`ChartError::InvalidInput`] if a curve's `n` and `rf` differ in length;
/// [`ChartError::Backend`] if drawing fails.
pub fn draw_theory<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &TheoryChart,
) -> Result<(), ChartError> {
    let curves = &chart.curves;
    let labels: Vec<String> = curves.iter().map(|c| rho_label(c.rho)).collect();
    for (c, label) in curves.iter().zip(&labels) {
        check_same_len("RF curve", label, c.n.len(), c.rf.len())?;
    }
    let (mut xb, mut yb) = (Bounds::new(Scale::Linear), Bounds::new(Scale::Linear));
    let mut legend = Vec::new();
    for (i, (c, label)) in curves.iter().zip(&labels).enumerate() {
        let mut any = false;
        for (&n, &rf) in c.n.iter().zip(&c.rf) {
            if rf.is_finite() {
                any = true;
                xb.add(n as f64);
                yb.add(rf);
            }
        }
        if any {
            let mut entry = LegendEntry::new(label, style::look(Role::Series(i)));
            entry.marker = true;
            legend.push(entry);
        }
    }
    let empty = xb.get().is_none();
    if !empty {
        yb.add(0.0);
    }
    let x = match xb.get() {
        Some((lo, hi)) => Axis::linear(lo - 0.5, hi + 0.5, 16, 1.0),
        None => Axis::linear(0.5, 10.5, 16, 1.0),
    };
    let panel = Panel {
        title: chart.title.clone(),
        title_px: style::TITLE_PX,
        legend,
        x,
        y: Axis::fit(&yb, 7),
        x_desc: "number of gyros N (count)".into(),
        // Short: the rotated description must fit a phone-height panel; the title says the rest.
        y_desc: "RF (×)".into(),
        empty,
        y_label_px: None,
    };
    frame::draw_panel(area, panel, |ctx| {
        let (x, y) = frame::axes(ctx);
        for (i, c) in curves.iter().enumerate() {
            let look = style::look(Role::Series(i));
            let pts = c.n.iter().map(|&n| n as f64).zip(c.rf.iter().copied());
            for run in frame::runs(pts, &x, &y) {
                frame::draw_run(ctx, &run, look)?;
                frame::draw_markers(ctx, &run, look)?;
            }
        }
        Ok(())
    })
}

/// "ρ = −0.1", "ρ = 0", "ρ = 0.3".
fn rho_label(rho: f64) -> String {
    let v = if rho == 0.0 { 0.0 } else { rho };
    typographic_minus(format!("ρ = {v}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{assert_texts, count, render, render_ok, write_preview};

    /// Eq. 27 up to `n_max`, stopping where 1 + (N−1)ρ ≤ 0.
    fn eq27(rho: f64, n_max: usize) -> (Vec<usize>, Vec<f64>) {
        (1..=n_max)
            .filter(|&n| 1.0 + (n as f64 - 1.0) * rho > 0.0)
            .map(|n| (n, (n as f64 / (1.0 + (n as f64 - 1.0) * rho)).sqrt()))
            .unzip()
    }

    #[test]
    fn labels() {
        assert_eq!(rho_label(-0.1), "ρ = −0.1");
        assert_eq!(rho_label(-0.0), "ρ = 0");
        assert_eq!(rho_label(0.3), "ρ = 0.3");
        assert_eq!(rho_label(-0.142), "ρ = −0.142");
    }

    fn chart(title: &str, curves: Vec<RfCurve>) -> TheoryChart {
        TheoryChart {
            title: title.into(),
            curves,
        }
    }

    #[test]
    fn draws_one_line_and_dots_per_rho() {
        let rhos = [-0.1, -0.05, 0.0, 0.1, 0.3];
        let curves: Vec<RfCurve> = rhos
            .iter()
            .map(|&rho| {
                let (n, rf) = eq27(rho, 10);
                RfCurve { rho, n, rf }
            })
            .collect();
        let svg = render_ok(|a| draw_theory(a, &chart("Drift reduction", curves.clone())));
        write_preview("theory", &svg);
        assert_texts(
            &svg,
            &[
                "Drift reduction",
                "number of gyros N (count)",
                "RF (×)",
                "ρ = −0.1",
                "ρ = −0.05",
                "ρ = 0",
                "ρ = 0.1",
                "ρ = 0.3",
                "1",
                "10",
            ],
        );
        for (i, c) in curves.iter().enumerate() {
            let color = style::SERIES_COLORS[i];
            assert_eq!(count(&svg, "polyline", color), 1, "curve {i}");
            assert_eq!(
                count(&svg, "circle", color),
                c.n.len() + 1,
                "dots of curve {i} + legend"
            );
        }
    }

    #[test]
    fn short_and_bad_curves() {
        let svg = render_ok(|a| draw_theory(a, &chart("", Vec::new())));
        assert_texts(&svg, &["no data"]);
        let curve = |rho, n: &[usize], rf: &[f64]| RfCurve {
            rho,
            n: n.to_vec(),
            rf: rf.to_vec(),
        };
        let one = vec![curve(0.0, &[4], &[2.0])];
        render_ok(|a| draw_theory(a, &chart("", one)));
        let gaps = vec![curve(-0.5, &[1, 2, 3], &[1.0, f64::INFINITY, f64::NAN])];
        render_ok(|a| draw_theory(a, &chart("", gaps)));
        let bad = chart("", vec![curve(0.1, &[1, 2], &[1.0])]);
        let err = render((900, 420), |a| draw_theory(a, &bad));
        assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("ρ = 0.1")));
    }
}
