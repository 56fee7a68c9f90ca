//! Traces of the filter's covariance P and gain K against time (paper,
//! Figure 2): two panels side by side, several named entries each. P grows without bound
//! along the unobservable common mode while K settles; both panels share the abscissa.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, LegendEntry, Panel};
use super::style;
use super::timeseries::{decimate_minmax, envelope_runs, time_axis};
use super::{ChartError, Series};
use serde::{Deserialize, Serialize};

/// Everything the P/K chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CovTraceChart {
    /// Title above the panels (empty: none).
    pub title: String,
    /// Sample period, s: sample `i` is step `i + 1` of the recursion, at `(i + 1)·dt_s`.
    pub dt_s: f64,
    /// Unit of the covariance entries, e.g. "(°/s)²".
    pub p_unit: String,
    /// Covariance entries (e.g. "P ω,ω"), drawn in the left panel.
    pub p: Vec<Series>,
    /// Gain entries (dimensionless), drawn in the right panel.
    pub k: Vec<Series>,
    /// The figure's caption, for the page's figcaption (empty: the page keeps its own).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
}

/// Draws P (left) and K (right) against time.
///
/// Long traces are decimated to the pixel columns like [`super::timeseries`]. Non-finite
/// values are skipped; a panel with nothing to draw shows "no data".
///
/// # Errors
/// [`ChartError::InvalidInput`] if `dt_s` is not positive and finite;
/// [`ChartError::Backend`] if drawing fails.
pub fn draw_covtrace<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &CovTraceChart,
) -> Result<(), ChartError> {
    let dt = chart.dt_s;
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(ChartError::InvalidInput(format!(
            "P/K traces: dt = {dt} s (it must be positive and finite)"
        )));
    }
    let longest = chart
        .p
        .iter()
        .chain(&chart.k)
        .map(|t| t.values.len())
        .max()
        .unwrap_or(0);
    let mut area = area.clone();
    if !chart.title.is_empty() {
        let h = (style::TITLE_PX * 1.6).round() as u32;
        let (top, below) = area.split_vertically(h);
        frame::draw_title(&top, &chart.title, style::TITLE_PX)?;
        area = below;
    }
    let (left, right) = area.split_horizontally(area.dim_in_pixel().0 / 2);
    let x = time_axis(dt, dt, longest, 6);
    let p_desc = format!("P ({})", chart.p_unit);
    draw_traces(&left, "(a) covariance P", &chart.p, &x, &p_desc, dt)?;
    draw_traces(&right, "(b) gain K", &chart.k, &x, "K (dimensionless)", dt)
}

fn draw_traces<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
    traces: &[Series],
    x: &Axis,
    y_desc: &str,
    dt: f64,
) -> Result<(), ChartError> {
    let order = frame::draw_order(traces, |t| t.role);
    let mut yb = Bounds::new(Scale::Linear);
    let mut legend = Vec::new();
    for &i in &order {
        let t = &traces[i];
        yb.add_all(&t.values);
        if t.values.iter().any(|v| v.is_finite()) && !t.label.is_empty() {
            legend.push(LegendEntry::new(&t.label, style::look(t.role)));
        }
    }
    let longest = traces.iter().map(|t| t.values.len()).max().unwrap_or(0);
    let panel = Panel {
        title: title.to_string(),
        title_px: style::AXIS_LABEL_PX,
        legend,
        x: x.clone(),
        y: Axis::fit(&yb, 6),
        x_desc: "time (s)".into(),
        y_desc: y_desc.to_string(),
        empty: yb.get().is_none(),
        y_label_px: None,
    };
    frame::draw_panel(area, panel, |ctx| {
        let width = ctx.plotting_area().dim_in_pixel().0 as usize;
        for &i in &order {
            let t = &traces[i];
            // In u64: width·len passes a 32-bit usize (wasm32) for long series.
            let columns = (width as u64 * t.values.len() as u64)
                .div_ceil(longest.max(1) as u64)
                .max(1) as usize;
            let bins = decimate_minmax(&t.values, columns);
            for run in envelope_runs(&bins, |k| dt + k * dt) {
                frame::draw_run(ctx, &run, style::look(t.role))?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{assert_texts, count, render, render_ok, write_preview};
    use crate::charts::Role;

    fn trace(label: &str, i: usize, values: Vec<f64>) -> Series {
        Series {
            label: label.into(),
            role: Role::Series(i),
            values,
        }
    }

    #[test]
    fn draws_both_panels_with_labels() {
        let n = 100;
        let p_ww: Vec<f64> = (0..n).map(|k| 1e-3 * (1.0 + 0.02 * f64::from(k))).collect();
        let p_b1: Vec<f64> = (0..n)
            .map(|k| 0.8e-3 * (1.0 + 0.02 * f64::from(k)))
            .collect();
        let k_w: Vec<f64> = (0..n)
            .map(|k| 0.25 - 0.2 * (-f64::from(k) / 10.0).exp())
            .collect();
        let k_b: Vec<f64> = (0..n)
            .map(|k| 0.15 * (-f64::from(k) / 10.0).exp() - 0.1)
            .collect();
        let chart = CovTraceChart {
            title: "Covariance and gain of the filter".into(),
            dt_s: 0.01,
            p_unit: "(°/s)²".into(),
            p: vec![trace("P(ω,ω)", 0, p_ww), trace("P(b₁,b₁)", 1, p_b1)],
            k: vec![trace("K(ω,1)", 0, k_w), trace("K(b₁,1)", 1, k_b)],
            caption: String::new(),
        };
        let svg = render_ok(|a| draw_covtrace(a, &chart));
        write_preview("covtrace", &svg);
        assert_texts(
            &svg,
            &[
                "Covariance and gain of the filter",
                "(a) covariance P",
                "(b) gain K",
                "P ((°/s)²)",
                "K (dimensionless)",
                "time (s)",
                "P(ω,ω)",
                "K(b₁,1)",
            ],
        );
        assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[0]), 2);
        assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[1]), 2);
    }

    #[test]
    fn edge_cases() {
        let none = CovTraceChart {
            title: String::new(),
            dt_s: 1.0,
            p_unit: "(°/s)²".into(),
            p: Vec::new(),
            k: Vec::new(),
            caption: String::new(),
        };
        let svg = render_ok(|a| draw_covtrace(a, &none));
        assert_eq!(
            svg.matches(">\nno data\n<").count() + svg.matches(">no data<").count(),
            2
        );
        let traces = vec![
            trace("a", 0, vec![3.0]),
            trace("b", 1, vec![2.0; 10]),
            trace("c", 2, vec![f64::NAN, 1.0, f64::NEG_INFINITY]),
        ];
        let some = CovTraceChart {
            k: traces[..1].to_vec(),
            p: traces,
            ..none.clone()
        };
        render_ok(|a| draw_covtrace(a, &some));
        let bad = CovTraceChart { dt_s: -1.0, ..none };
        assert!(matches!(
            render((900, 420), |a| draw_covtrace(a, &bad)),
            Err(ChartError::InvalidInput(_))
        ));
    }
}
